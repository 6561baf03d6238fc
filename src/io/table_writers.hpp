#pragma once
// The table writers, each a function of a TableInput of any trajectory and
// propagator, and the checks they share; private to strapdown::io. The
// registry (table_registry.hpp) names them.

#include "strapdown/analysis/breakdown.hpp"
#include "strapdown/analysis/budget.hpp"
#include "strapdown/analysis/dispersion.hpp"
#include "strapdown/analysis/export.hpp"
#include "strapdown/analysis/guidance.hpp"
#include "strapdown/analysis/guided_monte_carlo.hpp"
#include "strapdown/analysis/monte_carlo.hpp"
#include "strapdown/analysis/requirements.hpp"
#include "strapdown/analysis/targeting.hpp"
#include "strapdown/analysis/validation.hpp"
#include "strapdown/errors.hpp"
#include "strapdown/io/csv.hpp"
#include "strapdown/io/samples.hpp"
#include "strapdown/io/tables.hpp"
#include "strapdown/io/trajectory_csv.hpp"
#include "strapdown/propagation/propagate.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

namespace strapdown::io {

/// Everything a writer flies: the config (instruments, requirements), the
/// nominal, the propagator of the budget tables, the RK4 step of the
/// tables that fly RK4 whatever the integrator, and the settings.
template <typename Trajectory, typename Propagator>
struct TableInput {
  const Config& config;
  const Trajectory& trajectory;
  const Propagator& propagator;
  double step_s;
  const TableSettings& settings;
};

/// The run line of a Monte Carlo of `config`'s instruments about `truth`
/// (fly_truth at step_s), its samples' filter flying `aiding`: what its
/// samples file records.
SampleRun sample_run(const Config& config, const NavState<double>& truth, std::uint64_t seed, double step_s,
                            Frame frame, const Aiding& aiding);

/// The aiding a table flies: the config's, none when the settings say off
/// (the settings' aiding off).
const Aiding& aiding_of(const Config& config, const TableSettings& settings);

/// Why table `name` cannot fly `aiding` (on a `guided` config or not), or
/// nothing when it can (it flies the filter, or does not depend on the
/// instruments).
const char* aiding_refusal(const std::string& name, const Aiding& aiding, bool guided = false);

/// Throws ConfigError at `aiding` when `config` has it and table `name`
/// cannot fly it (aiding_refusal), saying why.
void refuse_aiding(const Config& config, const std::string& name);

/// The truth's record for the single-precision Monte Carlo when `config`
/// asks for it (integration.monte_carlo: single), at the RK4 step step_s;
/// throws ConfigError where it cannot serve (check_monte_carlo_arithmetic).
template <typename Trajectory>
std::optional<TruthTrack> truth_track(const Config& config, const Trajectory& trajectory, double step_s) {
  if (config.integration.monte_carlo != SampleArithmetic::single_difference) return std::nullopt;
  check_monte_carlo_arithmetic(config, step_s);
  return record_truth(trajectory, step_s);
}

/// Throws ConfigError at integration.monte_carlo when a Monte Carlo of
/// `config` would fly `aiding` in single precision: the difference
/// flights do not carry the filter.
void check_aided_monte_carlo(const Config& config, const Aiding& aiding);

/// The part every sample of a Monte Carlo of `config` with `aiding`
/// shares (aided_sampling: the filter's gains, the truth at the updates);
/// none without aiding.
template <typename Trajectory>
std::shared_ptr<const AidedSampling> aided_sampling_of(const Config& config, const Trajectory& trajectory,
                                                       const Aiding& aiding, double step_s) {
  if (!aiding.any()) return nullptr;
  check_aided_monte_carlo(config, aiding);
  return std::make_shared<const AidedSampling>(aided_sampling(trajectory, config.instruments, aiding, step_s));
}

/// The vehicle's mass at injection, t; none for a trajectory without one.
template <typename T>
std::optional<double> injection_mass_t(const Mission<T>& m) { return m.vehicle.final_mass_t(); }
template <typename Trajectory>
std::optional<double> injection_mass_t(const Trajectory&) { return std::nullopt; }

/// The true dispersion of `config`'s deterministic coefficients on
/// `trajectory` (the flown nominal: with `guidance`, config.guided's), by
/// RK4 at step_s: through the guidance when the config has it, else open
/// loop.
/// @throws ConfigError at the instruments for random terms (not yet carried).
template <typename Trajectory>
Dispersion dispersion_of(const Config& config, const Trajectory& trajectory, double step_s) {
  if (!random_terms(config.instruments).empty())
    throw ConfigError(config.path, 0, 0,
                      "the dispersion table carries the deterministic coefficients only; this package has random "
                      "terms (not yet propagated through the guidance)");
  if constexpr (std::is_same_v<Trajectory, Missiond>) {
    if (config.guidance) {
      if (!config.guided) throw std::logic_error("dispersion_of: the guided nominal was not flown (shaped_config)");
      return guided_dispersion(*config.guided, *config.guidance, config.instruments, step_s, 1.0,
                               config.vehicle_dispersions);
    }
    Dispersion d = open_loop_dispersion(trajectory, config.instruments, step_s);
    d.vehicle = open_loop_vehicle_dispersions(trajectory, config.vehicle_dispersions, step_s);
    return d;
  } else {
    return open_loop_dispersion(trajectory, config.instruments, step_s);
  }
}

/// The dispersion table's rows of d for `config` (its vehicle rows with
/// the built-in vehicle's names).
template <typename Trajectory>
DispersionRows dispersion_rows_of(const Config& config, const Trajectory& trajectory, const Dispersion& d,
                                  Frame frame) {
  if constexpr (std::is_same_v<Trajectory, Missiond>)
    return dispersion_rows(trajectory, config.instruments, d, frame, &trajectory.vehicle, config.vehicle_dispersions);
  else
    return dispersion_rows(trajectory, config.instruments, d, frame);
}

/// Throws ConfigError when `config`'s package has random terms, which
/// table `name` with guidance does not carry yet.
void refuse_guided_random_terms(const Config& config, const std::string& name);

/// The vehicle a guided config's flights start from (fly_guided's base):
/// its guided nominal's, the last guided stage without the law's cutoff
/// (the program before the guided stages is the config's).
Missiond guided_base(const Config& config);

/// `--table validation` for flight f: each source's linear prediction
/// against the nonlinear flight at 1, 10, 100 and 1000 x. With guidance,
/// the true dispersion at cutoff against the nonlinear guided flight, the
/// vehicle dispersions included (guided_validation); else the navigation
/// error against the computer's equations (validation).
/// @throws ConfigError with guidance for a package with random terms.
template <typename Input>
TableOutput validation_table(const Input& f, TableNotes& notes) {
  const TableSettings& o = f.settings;
  const Config& c = f.config;
  const std::vector<double> scales{1, 10, 100, 1000};
  if constexpr (std::is_same_v<std::decay_t<decltype(f.trajectory)>, Missiond>) {
    if (c.guidance) {
      refuse_guided_random_terms(c, "validation");
      const std::vector<ValidationRow> rows =
          guided_validation(*c.guided, guided_base(c), *c.guidance, c.instruments, c.vehicle_dispersions, f.step_s,
                            scales, o.threads, o.progress_for("validation flights"));
      notes.validation_unfinished = std::size_t(
          std::count_if(rows.begin(), rows.end(), [](const ValidationRow& r) { return std::isnan(r.rel_diff); }));
      return TableOutput{validation_csv(rows)};
    }
  }
  return TableOutput{validation_csv(validation(f.trajectory, c.instruments, f.propagator, f.step_s, scales, o.threads,
                                               o.progress_for("validation flights")))};
}

/// `--table monte-carlo` of a guided config (config.guided flown): the
/// guided Monte Carlo (analysis/guided_monte_carlo.hpp) of the settings'
/// samples, its true error's RMS against the dispersion's all,total and
/// its navigation error's against the budget's; notes the samples out of
/// propellant.
/// @throws ConfigError for what it does not fly yet: samples files or a
/// shard, aiding, random terms.
TableOutput guided_monte_carlo_table(const Config& config, double step_s, const TableSettings& o,
                                            TableNotes& notes);

/// `--table monte-carlo` for flight f: the guided Monte Carlo for a guided
/// config (guided_monte_carlo_table), else the samples (flown, or read from
/// the settings' files) against the linear budget's all,total.
template <typename Input>
TableOutput monte_carlo_table(const Input& f, TableNotes& notes) {
  const TableSettings& o = f.settings;
  if constexpr (std::is_same_v<std::decay_t<decltype(f.trajectory)>, Missiond>)
    if (f.config.guidance) return guided_monte_carlo_table(f.config, f.step_s, o, notes);
  const Aiding& aiding = aiding_of(f.config, o);
  check_aided_monte_carlo(f.config, aiding);
  notes.vehicle_dispersions_not_drawn = !f.config.vehicle_dispersions.empty();
  // The linear budget first: a bad frame fails before the flights.
  const BudgetRowd linear =
      budget(f.trajectory, f.config.instruments, f.propagator, o.frame, aiding).back();
  const NavState<double> truth = fly_truth(f.trajectory, f.step_s);
  const SampleRun run = sample_run(f.config, truth, o.seed, f.step_s, o.frame, aiding);
  std::vector<MonteCarloSample> samples;
  if (!o.samples_in.empty() || !o.samples_read.empty()) {
    std::vector<SamplesFile> files = o.samples_read;
    for (const std::string& path : o.samples_in) files.push_back(read_samples_csv(path));
    samples = merge_samples(files, run);
  } else {
    const auto [first, end] = o.sample_range.value_or(std::pair<std::uint64_t, std::uint64_t>{0, o.samples});
    const std::optional<TruthTrack> track = truth_track(f.config, f.trajectory, f.step_s);
    const auto aided = aided_sampling_of(f.config, f.trajectory, aiding, f.step_s);
    samples = monte_carlo_samples(f.trajectory, truth, f.config.instruments, o.seed, first,
                                  std::size_t(end - first), f.step_s, o.threads,
                                  o.progress_for("monte-carlo samples"), o.frame,
                                  track ? &*track : nullptr, aided.get());
  }
  TableOutput out;
  if (o.want_samples)
    out.samples = monte_carlo_samples_csv(samples, run, o.sample_range ? o.sample_range->first : 0);
  // The RMS of the samples as their file holds them (samples.hpp).
  for (MonteCarloSample& x : samples) x = as_read_back(x, o.frame);
  out.table = monte_carlo_csv(sample_rms(samples), linear, o.frame);
  return out;
}

/// `--table dispersion` for flight f: the true dispersion's rows
/// (dispersion_of, dispersion_rows_of) with the cutoff's and the
/// propellant's changes.
template <typename Input>
TableOutput dispersion_table(const Input& f) {
  const Dispersion d = dispersion_of(f.config, f.trajectory, f.step_s);
  const DispersionRows r = dispersion_rows_of(f.config, f.trajectory, d, f.settings.frame);
  return TableOutput{dispersion_csv(r.rows, r.dtc_s, r.dprop_kg, f.settings.frame)};
}

/// `--table injection` for flight f: the nominal injection state, flown
/// by f's propagator without sources.
template <typename Input>
TableOutput injection_table(const Input& f) {
  using T = typename std::decay_t<decltype(f.trajectory)>::Scalar;
  const Propagation<T> p = as_propagator<T>(f.propagator)(f.trajectory, std::vector<Source<T>>{});
  const Constants<T>& k = f.trajectory.constants;
  const auto s =
      summarize_injection(f.trajectory.initial_state(), p.nominal, p.time_s, k.mu_m3_s2, k.earth_radius_m);
  return TableOutput{injection_csv(s, injection_mass_t(f.trajectory), p.steps, p.integrator)};
}

/// `--table orbit` for flight f: the budget as orbit-element changes,
/// noting a near-circular orbit.
template <typename Input>
TableOutput orbit_table(const Input& f, TableNotes& notes) {
  const OrbitBudget<double> ob =
      orbit_budget(f.trajectory, f.config.instruments, f.propagator, aiding_of(f.config, f.settings));
  notes.orbit = near_circular(ob);
  return TableOutput{orbit_csv(ob.rows)};
}

/// `--table requirements` for flight f: the allocations that meet the
/// config's tolerances on its requirement_basis(): the budget's navigation
/// error, or the true dispersion (dispersion_of, RK4 at the step), whose
/// vehicle rows are the vehicle's and leave the instruments the rest.
/// @throws ConfigError without tolerances, or at `requirements` when the
/// vehicle's dispersions alone reach one.
template <typename Input>
TableOutput requirements_table(const Input& f) {
  const Config& c = f.config;
  if (c.requirements.empty())
    throw ConfigError(c.path, 0, 0,
                      "the requirements table needs a 'requirements' section of tolerances, "
                      "e.g. requirements: {dVv_m_s: 5.0, dH_km: 5.0}");
  if (c.requirement_basis() == RequirementBasis::navigation)
    return TableOutput{requirements_csv(requirements(f.trajectory, c.instruments, c.requirements, f.propagator))};
  const Dispersion d = dispersion_of(c, f.trajectory, f.step_s);
  const DispersionRows rows = dispersion_rows_of(c, f.trajectory, d, Frame::local);
  try {
    return TableOutput{requirements_csv(requirements(c.instruments, rows.rows, c.requirements))};
  } catch (const InputError& e) {
    throw ConfigError(c.path, c.requirements_line, c.requirements_column, "requirements: " + e.message);
  }
}

/// `--table phases` for flight f: with guidance each coefficient's phases'
/// shares of the true dispersion (guided_phases, RK4 at the step); else
/// of the navigation error (phase_breakdown, through the filter with
/// aiding).
/// @throws ConfigError with guidance for random terms
template <typename Input>
TableOutput phases_table(const Input& f) {
  const Frame frame = f.settings.frame;
  if constexpr (std::is_same_v<std::decay_t<decltype(f.trajectory)>, Missiond>) {
    if (f.config.guidance) {
      refuse_guided_random_terms(f.config, "phases");
      return TableOutput{phases_csv(
          guided_phases(*f.config.guided, *f.config.guidance, f.config.instruments, f.step_s, frame).rows, frame)};
    }
  }
  return TableOutput{phases_csv(
      phase_breakdown(f.trajectory, f.config.instruments, f.propagator, frame, aiding_of(f.config, f.settings)).rows,
      frame)};
}

/// `--table history` for flight f, every `every` seconds (10 by default):
/// with guidance the true dispersion over time (guided_history); else the
/// navigation error, through the filter with aiding (aided_history) or not
/// (history).
/// @throws ConfigError with guidance for random terms
template <typename Input>
TableOutput history_table(const Input& f) {
  const Aiding& aiding = aiding_of(f.config, f.settings);
  const double every_s = f.settings.every_s.value_or(10.0);
  const Frame frame = f.settings.frame;
  if constexpr (std::is_same_v<std::decay_t<decltype(f.trajectory)>, Missiond>) {
    if (f.config.guidance) {
      refuse_guided_random_terms(f.config, "history");
      return TableOutput{history_csv(
          guided_history(*f.config.guided, *f.config.guidance, f.config.instruments, f.step_s, every_s, frame),
          frame)};
    }
  }
  return TableOutput{history_csv(aiding.any() ? aided_history(f.trajectory, f.config.instruments, aiding, f.step_s,
                                                              every_s, frame)
                                              : history(f.trajectory, f.config.instruments, f.step_s, every_s, frame),
                                 frame)};
}

}  // namespace strapdown::io
