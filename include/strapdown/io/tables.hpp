#pragma once
/// @file io/tables.hpp
/// The table registry: every table a front end (the CLI, and the Python
/// package) can write, each named once with its help line, the options it
/// takes, whether it flies RK4 whatever the integrator, and its writer
/// from a flight to CSV. Usage, validation and dispatch all read it.

#include "strapdown/analysis/breakdown.hpp"
#include "strapdown/analysis/budget.hpp"
#include "strapdown/analysis/dispersion.hpp"
#include "strapdown/analysis/export.hpp"
#include "strapdown/analysis/guidance.hpp"
#include "strapdown/analysis/guided_monte_carlo.hpp"
#include "strapdown/analysis/requirements.hpp"
#include "strapdown/analysis/targeting.hpp"
#include "strapdown/analysis/monte_carlo.hpp"
#include "strapdown/io/samples.hpp"
#include "strapdown/analysis/validation.hpp"
#include "strapdown/instances.hpp"
#include "strapdown/errors.hpp"
#include "strapdown/io/config.hpp"
#include "strapdown/io/csv.hpp"
#include "strapdown/io/trajectory_csv.hpp"
#include "strapdown/parallel.hpp"
#ifdef STRAPDOWN_HAVE_CVODE
#include "strapdown/propagation/cvode.hpp"
#endif

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <sstream>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

namespace strapdown::io {

/// The options a table may take beyond the config and the integrator (the
/// CLI's flags of the same names).
enum TableOption : unsigned {
  frame_option = 1u << 0,        ///< frame: local or inertial components
  samples_option = 1u << 1,      ///< samples, seed, samples-out: the Monte Carlo's
  threads_option = 1u << 2,      ///< threads
  every_option = 1u << 3,        ///< every: an interval in seconds, whole RK4 steps
};

/// The values of those options for one table.
struct TableSettings {
  Frame frame = Frame::local;
  std::size_t samples = 1000;
  std::uint64_t seed = 1;
  unsigned threads = 0;            ///< 0: all cores
  std::optional<double> every_s;   ///< the table's default when empty
  bool want_samples = false;       ///< monte-carlo: also write every sample (TableOutput::samples)
  /// monte-carlo: fly samples [first, second) of the seed's sequence
  /// instead of 0 to samples - 1 (a shard).
  std::optional<std::pair<std::uint64_t, std::uint64_t>> sample_range;
  /// monte-carlo: no flights, the table of these samples files (samples.hpp)
  /// and of these samples already read (the Python package's).
  std::vector<std::string> samples_in;
  std::vector<SamplesFile> samples_read;
  /// false: fly the config unaided, as if it had no `aiding` (--aiding off).
  bool aiding = true;
  /// A progress reporter for a long run named `what`, or none.
  std::function<Progress(const char* what)> progress;

  Progress progress_for(const char* what) const { return progress ? progress(what) : Progress{}; }
};

/// What a table writes: its CSV, and for the Monte Carlo with
/// want_samples every sample's errors (CSV).
struct TableOutput {
  TableOutput(std::string table_ = {}, std::string samples_ = {})
      : table(std::move(table_)), samples(std::move(samples_)) {}
  std::string table;
  std::string samples;
};

/// Everything a writer flies: the config (instruments, requirements), the
/// nominal, the propagator of the budget tables, the RK4 step of the
/// tables that fly RK4 whatever the integrator, and the settings.
template <typename Trajectory, typename Propagator>
struct Flight {
  const Config& config;
  const Trajectory& trajectory;
  const Propagator& propagator;
  double step_s;
  const TableSettings& settings;
};

/// The run line of a Monte Carlo of `config`'s instruments about `truth`
/// (fly_truth at step_s), its samples' filter flying `aiding`: what its
/// samples file records.
inline SampleRun sample_run(const Config& config, const NavState<double>& truth, std::uint64_t seed, double step_s,
                            Frame frame, const Aiding& aiding) {
  return SampleRun{strapdown::version, seed, step_s, frame,
                   monte_carlo_fingerprint(truth, config.instruments, step_s, config.integration.monte_carlo, aiding)};
}

/// The aiding a table flies: the config's, none when the settings say off
/// (--aiding off).
inline const Aiding& aiding_of(const Config& config, const TableSettings& settings) {
  static const Aiding none;
  return settings.aiding ? config.aiding : none;
}

/// Why table `name` cannot fly `aiding` (on a `guided` config or not), or
/// nothing when it can (it flies the filter, or does not depend on the
/// instruments).
inline const char* aiding_refusal(const std::string& name, const Aiding& aiding, bool guided = false) {
  if (name == "requirements")
    return "the aided filter's gains depend on the instruments' priors, so the injection errors are not linear in "
           "the coefficients and the requirements table's scaling would not be honest";
  if (name == "validation") return "the validation table checks the unaided linear model against the nonlinear flight";
  if (name == "dispersion") return "the filter is not yet flown in the dispersion's guidance loop";
  if ((name == "history" || name == "phases") && guided)
    return "with guidance it is the true dispersion's, and the filter is not yet flown in its guidance loop";
  if (name == "phases" && !aiding.estimate.empty())
    return "an estimated term's error through the filter has no split by phase (the filter corrects it with "
           "what it learnt in every phase); with 'estimate' empty the phases of the considered terms add up";
  return nullptr;
}

/// Throws ConfigError at `aiding` when `config` has it and table `name`
/// cannot fly it (aiding_refusal), saying why.
inline void refuse_aiding(const Config& config, const std::string& name) {
  if (!config.aiding.any()) return;
  if (const char* why = aiding_refusal(name, config.aiding, config.guidance.has_value()))
    throw ConfigError(config.path, config.aiding.line, config.aiding.column,
                      "the " + name + " table cannot use 'aiding': " + why +
                          "; fly the config unaided (--aiding off) or remove 'aiding'");
}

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
inline void check_aided_monte_carlo(const Config& config, const Aiding& aiding) {
  if (aiding.any() && config.integration.monte_carlo == SampleArithmetic::single_difference)
    throw ConfigError(config.path, config.integration.monte_carlo_line, config.integration.monte_carlo_column,
                      "integration.monte_carlo: single does not fly the aided filter (its flights are differences "
                      "from the truth in single precision); use double, or fly the config unaided (--aiding off)");
}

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

/// The near-circular orbit's dperigee and dapogee: what the orbit table's
/// writer tells the user beside it (a front end decides how).
struct OrbitNote {
  double e = 0, de = 0;  ///< the nominal eccentricity and the errors' total de
  double circular_rms_km = 0;  ///< sqrt(da^2 + (a de)^2), what holds for a circular orbit
};

/// Whether `ob`'s orbit is near-circular (e not well above the errors' de:
/// under 10 de): dperigee and dapogee, linear in d|e| = (ex dex + ey
/// dey)/e, then mean nothing. With what does hold (docs/csv.md).
inline std::optional<OrbitNote> near_circular(const OrbitBudget<double>& ob) {
  const OrbitRowd& total = ob.rows.back();
  const double e = std::hypot(ob.nominal(1), ob.nominal(2)), de = std::hypot(total.change(1), total.change(2));
  if (e >= 10 * de) return std::nullopt;
  return OrbitNote{e, de, std::hypot(total.change(0), ob.nominal(0) * de) / 1e3};
}

/// The vehicle's mass at injection, t; none for a trajectory without one.
template <typename T>
std::optional<double> injection_mass_t(const Mission<T>& m) { return m.vehicle.final_mass_t(); }
template <typename Trajectory>
std::optional<double> injection_mass_t(const Trajectory&) { return std::nullopt; }

/// One entry of the registry.
template <typename Write>
struct TableSpec {
  const char* name;
  const char* help;   ///< lines separated by '\n', no options named
  unsigned options;   ///< TableOption flags
  bool flies_rk4;     ///< flown with RK4 at the step whatever the integrator
  Write write;        ///< write(flight, notes) -> TableOutput
};
template <typename Write>
TableSpec(const char*, const char*, unsigned, bool, Write) -> TableSpec<Write>;

/// Notes a writer leaves beside its table (a front end shows them).
struct TableNotes {
  std::optional<OrbitNote> orbit;
  /// The Monte Carlo's samples flew the nominal vehicle: the config's
  /// vehicle_dispersions were not drawn.
  bool vehicle_dispersions_not_drawn = false;
  /// A guided Monte Carlo's samples and how many ran out of propellant.
  std::optional<std::pair<std::size_t, std::size_t>> guided_samples;
  /// The guided validation's flights that did not reach cutoff (NaN rows).
  std::size_t validation_unfinished = 0;
};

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
inline void refuse_guided_random_terms(const Config& config, const std::string& name) {
  if (!random_terms(config.instruments).empty())
    throw ConfigError(config.path, 0, 0,
                      "the " + name + " table with guidance carries the deterministic coefficients only; this "
                      "package has random terms (not yet propagated through the guidance)");
}

/// The vehicle a guided config's flights start from (fly_guided's base):
/// its guided nominal's, the last guided stage without the law's cutoff
/// (the program before the guided stages is the config's).
inline Missiond guided_base(const Config& config) {
  Missiond base = config.guided->mission;
  base.vehicle.stages[config.guidance->stages.back()].cutoff_s = 0.0;
  return base;
}

/// `--table validation` for flight f: each source's linear prediction
/// against the nonlinear flight at 1, 10, 100 and 1000 x. With guidance,
/// the true dispersion at cutoff against the nonlinear guided flight, the
/// vehicle dispersions included (guided_validation); else the navigation
/// error against the computer's equations (validation).
/// @throws ConfigError with guidance for a package with random terms.
template <typename Flight>
TableOutput validation_table(const Flight& f, TableNotes& notes) {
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
inline TableOutput guided_monte_carlo_table(const Config& config, double step_s, const TableSettings& o,
                                            TableNotes& notes) {
  if (o.want_samples || o.sample_range || !o.samples_in.empty() || !o.samples_read.empty())
    throw ConfigError(config.path, config.guidance_line, config.guidance_column,
                      "the guided Monte Carlo does not yet write or read samples files, nor fly a shard: fly it "
                      "whole");
  if (o.aiding && config.aiding.any())
    throw ConfigError(config.path, config.aiding.line, config.aiding.column,
                      "the guided Monte Carlo does not yet fly the aided filter");
  if (!random_terms(config.instruments).empty())
    throw ConfigError(config.path, 0, 0,
                      "the guided Monte Carlo draws the deterministic coefficients only; this package has random "
                      "terms (not yet flown with the guidance)");
  const GuidedNominal& gn = *config.guided;
  const Missiond base = guided_base(config);
  const GuidedMonteCarlo mc =
      guided_monte_carlo(gn, base, *config.guidance, config.instruments, config.vehicle_dispersions, o.seed, 0,
                         o.samples, step_s, o.threads, o.progress_for("guided monte-carlo samples"), o.frame);
  notes.guided_samples = std::make_pair(mc.samples.size(), mc.out_of_propellant);
  const Dispersion d = dispersion_of(config, gn.mission, step_s);
  const DispersionRows dr = dispersion_rows_of(config, gn.mission, d, o.frame);
  const BudgetRowd nav = budget(gn.mission, config.instruments, Rk4Propagatord{step_s}, o.frame).back();
  return TableOutput{guided_monte_carlo_csv(mc.truth_rms, dr.rows.back(), mc.navigation_rms, nav, mc.dtc_rms_s,
                                            dr.dtc_s.back(), o.frame)};
}

/// `--table monte-carlo` for flight f: the guided Monte Carlo for a guided
/// config (guided_monte_carlo_table), else the samples (flown, or read from
/// the settings' files) against the linear budget's all,total.
template <typename Flight>
TableOutput monte_carlo_table(const Flight& f, TableNotes& notes) {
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
template <typename Flight>
TableOutput dispersion_table(const Flight& f) {
  const Dispersion d = dispersion_of(f.config, f.trajectory, f.step_s);
  const DispersionRows r = dispersion_rows_of(f.config, f.trajectory, d, f.settings.frame);
  return TableOutput{dispersion_csv(r.rows, r.dtc_s, r.dprop_kg, f.settings.frame)};
}

/// `--table injection` for flight f: the nominal injection state, flown
/// by f's propagator without sources.
template <typename Flight>
TableOutput injection_table(const Flight& f) {
  using T = typename std::decay_t<decltype(f.trajectory)>::Scalar;
  const Propagation<T> p = as_propagator<T>(f.propagator)(f.trajectory, std::vector<Source<T>>{});
  const Constants<T>& k = f.trajectory.constants;
  const auto s =
      summarize_injection(f.trajectory.initial_state(), p.nominal, p.time_s, k.mu_m3_s2, k.earth_radius_m);
  return TableOutput{injection_csv(s, injection_mass_t(f.trajectory), p.steps, p.integrator)};
}

/// `--table orbit` for flight f: the budget as orbit-element changes,
/// noting a near-circular orbit.
template <typename Flight>
TableOutput orbit_table(const Flight& f, TableNotes& notes) {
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
template <typename Flight>
TableOutput requirements_table(const Flight& f) {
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
template <typename Flight>
TableOutput phases_table(const Flight& f) {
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
template <typename Flight>
TableOutput history_table(const Flight& f) {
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

/// The registry, in the order the tables are listed. A writer takes a
/// Flight of any trajectory and propagator.
inline const auto& table_registry() {
  static const auto registry = std::make_tuple(
      TableSpec{"budget", "per-coefficient injection errors and totals (memo Table 5; default)", frame_option, false,
                [](const auto& f, TableNotes&) {
                  return TableOutput{budget_csv(budget(f.trajectory, f.config.instruments, f.propagator,
                                                       f.settings.frame, aiding_of(f.config, f.settings)),
                                                f.settings.frame)};
                }},
      TableSpec{"sensitivity", "the same per unit coefficient, no totals (memo Table 3)", frame_option, false,
                [](const auto& f, TableNotes&) {
                  return TableOutput{budget_csv(sensitivity(f.trajectory, f.config.instruments, f.propagator,
                                                            f.settings.frame, aiding_of(f.config, f.settings)),
                                                f.settings.frame)};
                }},
      TableSpec{"per-source",
                "signed errors per unit coefficient, every axis\n(random terms: 1-sigma per unit PSD root)",
                frame_option, false,
                [](const auto& f, TableNotes&) {
                  return TableOutput{per_source_csv(per_source(f.trajectory, f.config.instruments, f.propagator,
                                                               f.settings.frame, aiding_of(f.config, f.settings)),
                                                    f.settings.frame)};
                }},
      TableSpec{"covariance",
                "the 6x6 injection covariance of (dR, dV), SI,\nevery term (deterministic ones as 1 sigma)",
                frame_option, false,
                [](const auto& f, TableNotes&) {
                  return TableOutput{covariance_csv(injection_covariance(f.trajectory, f.config.instruments,
                                                                         f.propagator, f.settings.frame,
                                                                         aiding_of(f.config, f.settings)),
                                                    f.settings.frame)};
                }},
      TableSpec{"dispersion",
                "the true state's dispersion at injection per\ncoefficient, the vehicle steering by its computed\n"
                "attitude (with `guidance`: the law in the loop;\nwithout: open loop), and the cutoff's and the\n"
                "propellant's changes",
                frame_option, true,
                [](const auto& f, TableNotes&) { return dispersion_table(f); }},
      TableSpec{"injection", "the nominal injection state", 0u, false,
                [](const auto& f, TableNotes&) { return injection_table(f); }},
      TableSpec{"orbit",
                "the budget's rows as orbit-element changes at\ninjection: da, dex, dey, di, draan, du,\n"
                "dperigee, dapogee (inertial elements)",
                0u, false,
                [](const auto& f, TableNotes& notes) { return orbit_table(f, notes); }},
      TableSpec{"targeting",
                "the config's `targeting` solved: each free\nparameter and each orbit condition, before\n"
                "and after (every table flies the solved\nnominal)",
                0u, true, nullptr},  // solved before any flight (the front end's run)
      TableSpec{"validation",
                "linear prediction against the nonlinear navigation\nequations, each source at 1, 10, 100, 1000 x "
                "its value\n(with `guidance`: the true dispersion against the\nguided flight, vehicle terms "
                "included)",
                threads_option, true,
                [](const auto& f, TableNotes& notes) { return validation_table(f, notes); }},
      TableSpec{"monte-carlo",
                "every coefficient drawn from N(0, value^2), nonlinear\nflights: sample RMS against the linear "
                "budget",
                frame_option | samples_option | threads_option, true,
                [](const auto& f, TableNotes& notes) { return monte_carlo_table(f, notes); }},
      TableSpec{"requirements",
                "instrument accuracy from the config's `requirements`\ntolerances: alone, balanced, and the spec's "
                "margin\n(with `guidance`: on the true dispersion)",
                0u, false,
                [](const auto& f, TableNotes&) { return requirements_table(f); }},
      TableSpec{"phases",
                "signed contribution of each coefficient during each\nstage burn and coast (with `guidance`: to the "
                "true\ndispersion)",
                frame_option, false, [](const auto& f, TableNotes&) { return phases_table(f); }},
      TableSpec{"history", "RSS errors per coefficient over time (RK4); with aiding\nthe filter's 1 sigma before and after each update;\nwith `guidance` the true dispersion", frame_option | every_option, true,
                [](const auto& f, TableNotes&) { return history_table(f); }},
      TableSpec{"trajectory",
                "the nominal as trajectory CSV (the format a config's\n`trajectory: {file: ...}` reads): a sample "
                "every\n`every` seconds and a repeated pair at each event",
                every_option, true, [](const auto& f, TableNotes&) {
                  return TableOutput{trajectory_csv(sample_trajectory(f.trajectory, f.step_s,
                                                                      f.settings.every_s.value_or(0.1)))};
                }});
  return registry;
}

/// A registry entry without its writer.
struct TableInfo {
  std::string name;
  std::string help;
  unsigned options = 0;
  bool flies_rk4 = false;
};

/// Every table, in the registry's order.
STRAPDOWN_IO_INLINE std::vector<TableInfo> tables();

/// The table called `name`, or none.
STRAPDOWN_IO_INLINE std::optional<TableInfo> find_table(const std::string& name);

/// What `cfg` defines, in one line, without integrating (the CLI's
/// --check): the nominal, the sources and random terms, the integrator
/// (`method`, and with RK4 the step and its count), injection, and for a
/// given trajectory how far its interpolation can be trusted.
STRAPDOWN_IO_INLINE std::string config_summary(const Config& cfg, const std::string& method, double step_s);

/// A table's warnings as a front end shows them, one sentence each.
inline std::vector<std::string> warnings(const TableNotes& notes) {
  std::vector<std::string> out;
  if (const std::optional<OrbitNote>& n = notes.orbit)
    out.push_back("warning: the injection orbit is near-circular (e = " + format_brief(n->e) +
                  ", not well above the errors' de = " + format_brief(n->de) +
                  "): dperigee and dapogee, linear in d|e|, are not meaningful; for a circular orbit their RMS is "
                  "sqrt(da^2 + (a de)^2) = " + format_brief(n->circular_rms_km) + " km (docs/csv.md)");
  if (const auto& g = notes.guided_samples)
    out.push_back("guided Monte Carlo: " + std::to_string(g->second) + " of " + std::to_string(g->first) +
                  " samples ran out of propellant before cutoff" +
                  (g->second ? " (left out of the rows: past burnout the model would burn on)" : ""));
  if (notes.validation_unfinished)
    out.push_back("warning: " + std::to_string(notes.validation_unfinished) +
                  " guided validation flights did not reach cutoff (the law failed or the propellant ran out): "
                  "their nonlinear columns are nan");
  if (notes.vehicle_dispersions_not_drawn)
    out.push_back("warning: the Monte Carlo does not yet draw 'vehicle_dispersions': its samples fly the nominal "
                  "vehicle, and its rows are the navigation errors, which a vehicle dispersion moves at second order "
                  "only (the dispersion table carries them)");
  return out;
}

/// Writes table `name` (one the registry has, other than targeting) for
/// flight f; notes what the writer leaves beside it.
template <typename Trajectory, typename Propagator>
TableOutput write_table(const std::string& name, const Flight<Trajectory, Propagator>& f, TableNotes& notes) {
  std::optional<TableOutput> out;
  std::apply(
      [&](const auto&... t) {
        const auto one = [&](const auto& spec) {
          if constexpr (!std::is_same_v<std::decay_t<decltype(spec.write)>, std::nullptr_t>)
            if (!out && name == spec.name) out = spec.write(f, notes);
        };
        (one(t), ...);
      },
      table_registry());
  if (!out) throw std::invalid_argument("write_table: no writer for table '" + name + "'");
  return *out;
}

/// write_table's instances for the config's trajectories (Config::nominal)
/// and propagators, declared with `prefix` (empty: their explicit
/// instantiation; `extern`: compiled elsewhere). With
/// STRAPDOWN_SEPARATE_COMPILATION (docs/library.md) a file calling
/// make_table leaves them, the whole registry, to src/separate_tables.cpp
/// (RK4) and src/separate_tables_cvode.cpp.
#define STRAPDOWN_WRITE_TABLE_INSTANCE(prefix, Trajectory, Propagator) \
  prefix template TableOutput write_table<Trajectory, Propagator>(const std::string&,  \
                                                                  const Flight<Trajectory, Propagator>&, TableNotes&);
#define STRAPDOWN_WRITE_TABLE_RK4_INSTANCES(prefix)                            \
  STRAPDOWN_WRITE_TABLE_INSTANCE(prefix, Missiond, Rk4Propagatord)           \
  STRAPDOWN_WRITE_TABLE_INSTANCE(prefix, SampledTrajectoryd, Rk4Propagatord)
#define STRAPDOWN_WRITE_TABLE_CVODE_INSTANCES(prefix)                          \
  STRAPDOWN_WRITE_TABLE_INSTANCE(prefix, Missiond, CvodePropagator)          \
  STRAPDOWN_WRITE_TABLE_INSTANCE(prefix, SampledTrajectoryd, CvodePropagator)
#ifdef STRAPDOWN_SEPARATE_COMPILATION
STRAPDOWN_WRITE_TABLE_RK4_INSTANCES(extern)
#ifdef STRAPDOWN_HAVE_CVODE
STRAPDOWN_WRITE_TABLE_CVODE_INSTANCES(extern)
#endif
#endif

/// What a front end asks for: a table of the registry, the integrator and
/// the RK4 step (the config's when empty), and the table's settings.
struct TableRequest {
  std::string table = "budget";
  std::optional<std::string> integrator;  ///< rk4 | cvode
  std::optional<double> step_s;
  TableSettings settings;
};

/// The config's `targeting` solved with RK4 at `step_s`, or none for a
/// config without it.
inline std::optional<TargetingResult> solve_targeting(const Config& config, double step_s) {
  if (!config.targeting) return std::nullopt;
  check_step(config, step_s);
  return target(config.mission(), *config.targeting, step_s);
}

/// The config's `guidance` flown with RK4 at `step_s` (the guided nominal),
/// or none for a config without it.
/// @throws ConfigError at `guidance.target` when the law does not reach
/// the target or the propellant runs out before cutoff.
inline std::optional<GuidedNominal> solve_guidance(const Config& config, double step_s) {
  if (!config.guidance) return std::nullopt;
  check_step(config, step_s);
  try {
    return guided_nominal(config.mission(), *config.guidance, step_s);
  } catch (const TargetingError& e) {
    throw ConfigError(config.path, config.guidance_line, config.guidance_column, e.what());
  }
}

/// The config with the nominal its targeting or guidance makes (solved
/// with RK4 at step_s), or none when it flies its own.
inline std::optional<Config> shaped_config(const Config& config, double step_s) {
  std::optional<Config> out;
  if (const std::optional<TargetingResult> t = solve_targeting(config, step_s)) {
    out = config;
    out->mission() = t->mission;
  } else if (std::optional<GuidedNominal> g = solve_guidance(config, step_s)) {
    out = config;
    out->mission() = g->mission;
    out->guided = std::make_shared<const GuidedNominal>(std::move(*g));
  }
  return out;
}

/// The table `request` names for `config`: about the targeted nominal when
/// the config has `targeting` (solved with RK4 at the step), flown with the
/// request's integrator, else the config's. InputError (ConfigError at the
/// config's key where there is one; OptionError for an `every` the step grid
/// does not hold), NumericalError, or the table and its notes.
STRAPDOWN_IO_INLINE TableOutput make_table(const Config& config, const TableRequest& request, TableNotes& notes);

/// A Monte Carlo of a config made ready once, so that a front end can fly
/// its samples in blocks (the Python package does, to show progress and
/// stop between blocks): the nominal flown (the targeted one when the
/// config has `targeting`), the truth at injection and the run line. A
/// block of samples is the same bits as in one run of the monte-carlo
/// table (monte_carlo_samples).
struct MonteCarloRun {
  Config config;
  NavState<double> truth;
  SampleRun run;
  /// The truth's record for integration.monte_carlo: single (truth_track).
  std::shared_ptr<const TruthTrack> track;
  /// The filter every sample runs when the config has `aiding` (and the
  /// run flies it: aided_sampling_of).
  std::shared_ptr<const AidedSampling> aided;

  /// Samples first to first + count - 1 of the run's seed, on `threads`
  /// threads (0: all cores).
  std::vector<MonteCarloSample> fly(std::uint64_t first, std::size_t count, unsigned threads) const {
    return config.visit([&](const auto& trajectory) {
      return monte_carlo_samples(trajectory, truth, config.instruments, run.seed, first, count, run.step_s, threads, {},
                                 run.frame, track.get(), aided.get());
    });
  }
};

/// The Monte Carlo of `config` at the RK4 step `step_s` (the config's when
/// empty), with the filter in the loop when the config has `aiding` and
/// `aided` (false: --aiding off). Throws what make_table throws for the
/// monte-carlo table.
STRAPDOWN_IO_INLINE MonteCarloRun prepare_monte_carlo(const Config& config, std::optional<double> step_s,
                                                      std::uint64_t seed, Frame frame, bool aided = true);

// The definitions of the entry points above (STRAPDOWN_IO_INLINE, config.hpp).
#if STRAPDOWN_IO_DEFINED
STRAPDOWN_IO_INLINE std::vector<TableInfo> tables() {
  std::vector<TableInfo> out;
  std::apply([&](const auto&... t) { (out.push_back({t.name, t.help, t.options, t.flies_rk4}), ...); },
             table_registry());
  return out;
}

STRAPDOWN_IO_INLINE std::optional<TableInfo> find_table(const std::string& name) {
  for (const TableInfo& t : tables())
    if (t.name == name) return t;
  return std::nullopt;
}

namespace detail {
/// x to three significant digits (the summary's estimates and residuals).
inline std::string three_digits(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", x);
  return std::string(b);
}

/// The summary's part for an imported trajectory: the leave-one-out
/// estimates of the interpolation (docs/config.md); with f given, also how
/// well it agrees with the velocities (with f derived that agreement holds
/// by construction and says nothing).
inline void trajectory_summary(std::ostringstream& s, const Config& cfg) {
  const InterpolationEstimate<double> e =
      cfg.trajectory_estimate ? *cfg.trajectory_estimate : interpolation_estimate(cfg.trajectory()->samples());
  s << "; samples up to " << format_number(e.spacing_s) << " s apart"
    << (cfg.trajectory_velocity_derived ? " (velocities derived from positions)" : "")
    << "; leave-one-out errors: position " << three_digits(e.position_m) << " m, velocity "
    << three_digits(e.velocity_m_s) << " m/s, specific force " << three_digits(e.force_m_s2)
    << " m/s^2 at t = " << format_number(e.force_at_s) << " s, body rate " << three_digits(e.rate_rad_s) << " rad/s";
  if (cfg.trajectory_derived) {
    s << " (force threshold " << three_digits(cfg.max_force_error_m_s2) << " m/s^2)";
  } else {
    const AccelerationCheck<double> a = acceleration_check(*cfg.trajectory());
    s << "; largest |dV/dt - (C f + g)| " << format_number(a.largest_m_s2) << " m/s^2 at t = "
      << format_number(a.at_s) << " s";
  }
}

/// The summary's part for `aiding`: each sensor's measurements, the
/// sources estimated and considered.
inline void aiding_summary(std::ostringstream& s, const Config& cfg) {
  const double t0 = cfg.trajectory() ? cfg.trajectory()->samples().front().t_s : 0.0, tf = cfg.injection_time_s();
  s << ", aiding:";
  if (cfg.aiding.gnss) s << " gnss " << cfg.aiding.gnss->schedule.times(t0, tf).size() << " measurements";
  if (cfg.aiding.star_tracker)
    s << (cfg.aiding.gnss ? "," : "") << " star tracker " << cfg.aiding.star_tracker->schedule.times(t0, tf).size()
      << " measurements";
  std::size_t estimated = 0;
  for (const Source<double>& src : sources(cfg.instruments))
    estimated += std::count(cfg.aiding.estimate.begin(), cfg.aiding.estimate.end(), src.coefficient) > 0;
  s << ", " << estimated << " sources estimated, " << sources(cfg.instruments).size() - estimated << " considered";
}

/// The summary's part for the guided nominal g of cfg's guidance: cutoff,
/// cycles, margin and the flown cutoff's residuals.
inline void guidance_summary(std::ostringstream& s, const Config& cfg, const GuidedNominal& g) {
  std::string names;
  for (std::size_t k : cfg.guidance->stages) names += (names.empty() ? "" : ", ") + cfg.mission().vehicle.stages[k].name;
  s << ", guidance of stage" << (cfg.guidance->stages.size() > 1 ? "s " : " ") << names << ": cutoff at "
    << format_number(g.cutoff_s) << " s after " << g.cycles << " cycles of " << format_number(cfg.guidance->cycle_s)
    << " s (Newton moved the plan at " << g.solves << "), propellant margin " << format_number(g.margin_s) << " s ("
    << format_number(g.margin_kg) << " kg), cutoff residuals: radius " << three_digits(g.residual(0)) << " m, speed "
    << three_digits(g.residual(1)) << " m/s, radial speed " << three_digits(g.residual(2)) << " m/s";
}
}  // namespace detail

STRAPDOWN_IO_INLINE std::string config_summary(const Config& config, const std::string& method, double step_s) {
  // The guided nominal is flown for the check (its events and margin).
  const std::optional<GuidedNominal> guided = solve_guidance(config, step_s);
  Config guided_config;
  if (guided) {
    guided_config = config;
    guided_config.mission() = guided->mission;
  }
  const Config& cfg = guided ? guided_config : config;
  const std::size_t random = random_terms(cfg.instruments).size();
  const std::string random_text = random ? std::to_string(random) + " random terms, " : "";
  std::ostringstream s;
  if (cfg.trajectory()) {
    const SampledTrajectoryd& tr = *cfg.trajectory();
    s << cfg.path << ": ok: trajectory " << cfg.trajectory_path
      << (cfg.attitude_path.empty() ? "" : " with " + cfg.attitude_path) << ", " << tr.samples().size() << " samples, "
      << format_number(tr.samples().front().t_s) << " to " << format_number(tr.samples().back().t_s)
      << " s, " << event_intervals(tr).size() + 1 << " events, " << (cfg.trajectory_derived ? "f and w derived, " : "")
      << name(tr.gravity) << " gravity, " << sources(cfg.instruments).size() << " sources, " << random_text << method;
  } else {
    s << cfg.path << ": ok: " << cfg.mission().vehicle.stages.size() << " stages, "
      << event_intervals(cfg.mission()).size() + 1 << " events, " << cfg.mission().program.segments.size()
      << " rate segments, " << sources(cfg.instruments).size() << " sources, " << random_text << method;
  }
  if (method == "rk4") {
    check_step(cfg, step_s);
    const std::int64_t steps = cfg.visit([&](const auto& traj) { return make_timeline(traj, step_s).total_steps(); });
    s << " " << format_number(step_s) << " s (" << steps << " steps)";
  }
  s << ", injection at " << format_number(cfg.injection_time_s()) << " s";
  if (cfg.trajectory()) detail::trajectory_summary(s, cfg);
  if (!cfg.requirements.empty()) s << ", " << cfg.requirements.size() << " tolerances";
  if (cfg.aiding.any()) detail::aiding_summary(s, cfg);
  if (cfg.targeting)
    s << ", targeting " << cfg.targeting->orbit.condition_count() << " orbit conditions with "
      << cfg.targeting->free.size() << " free parameters (not solved by the check)";
  if (guided) detail::guidance_summary(s, cfg, *guided);
  if (!cfg.vehicle_dispersions.empty()) s << ", " << cfg.vehicle_dispersions.size() << " vehicle dispersions";
  return s.str() + "\n";
}

STRAPDOWN_IO_INLINE TableOutput make_table(const Config& config, const TableRequest& request, TableNotes& notes) {
  const std::optional<TableInfo> table = find_table(request.table);
  if (!table) throw std::invalid_argument("make_table: no table '" + request.table + "'");
  const double step_s = request.step_s.value_or(config.integration.step_s);
  if (request.settings.aiding) refuse_aiding(config, request.table);
  if (request.table == "targeting") {
    if (const std::optional<TargetingResult> t = solve_targeting(config, step_s)) return {targeting_csv(t->rows), {}};
    throw ConfigError(config.path, 0, 0,
                      "the targeting table needs a 'targeting' section, e.g. targeting: {orbit: "
                      "{circular_altitude_km: 1000}, free: ['stages[3].burn_s', ...]}");
  }
  const std::optional<Config> shaped = shaped_config(config, step_s);  // a copy only when the nominal changes
  const Config& cfg = shaped ? *shaped : config;
  const std::string method = request.integrator.value_or(cfg.integration.method);
#ifndef STRAPDOWN_HAVE_CVODE
  if (method == "cvode")
    throw ConfigError(cfg.path, cfg.integration.method_line, cfg.integration.method_column,
                      "integration.method 'cvode' is not available: this build has no SUNDIALS");
#endif
  // The random terms' covariance and the aided filter are RK4 whatever the integrator.
  if (method == "rk4" || table->flies_rk4 || !random_terms(cfg.instruments).empty() ||
      aiding_of(cfg, request.settings).any() ||
      (request.table == "requirements" && cfg.requirement_basis() == RequirementBasis::dispersion) ||
      (request.table == "phases" && cfg.guidance))
    check_step(cfg, step_s);
  const auto with = [&](const auto& propagator) {
    return cfg.visit([&](const auto& trajectory) {
      const Flight<std::decay_t<decltype(trajectory)>, std::decay_t<decltype(propagator)>> f{
          cfg, trajectory, propagator, step_s, request.settings};
      try {
        return write_table(request.table, f, notes);
      } catch (const TimelineError& e) {
        if (table->options & every_option) throw OptionError("every", e.what());
        throw;
      }
    });
  };
#ifdef STRAPDOWN_HAVE_CVODE
  if (method == "cvode") {
    CvodePropagator cvode{cfg.integration.rtol, cfg.integration.atol};
    cvode.covariance_step_s = step_s;
    return with(cvode);
  }
#endif
  return with(Rk4Propagatord{step_s, cfg.integration.sources});
}

STRAPDOWN_IO_INLINE MonteCarloRun prepare_monte_carlo(const Config& config, std::optional<double> step_s,
                                                      std::uint64_t seed, Frame frame, bool aided) {
  static const Aiding none;
  const Aiding& aiding = aided ? config.aiding : none;
  check_aided_monte_carlo(config, aiding);
  if (config.guidance)
    throw ConfigError(config.path, config.guidance_line, config.guidance_column,
                      "the sharded Monte Carlo (samples by parts, Dask) is not yet built for a guided config; its "
                      "monte-carlo table flies the guided Monte Carlo whole");
  const double h = step_s.value_or(config.integration.step_s);
  MonteCarloRun r{config, {}, {}, {}, {}};
  if (std::optional<Config> shaped = shaped_config(config, h)) r.config = std::move(*shaped);
  check_step(r.config, h);
  r.truth = r.config.visit([&](const auto& trajectory) { return fly_truth(trajectory, h); });
  r.run = sample_run(r.config, r.truth, seed, h, frame, aiding);
  r.config.visit([&](const auto& trajectory) {
    if (std::optional<TruthTrack> t = truth_track(r.config, trajectory, h))
      r.track = std::make_shared<const TruthTrack>(std::move(*t));
    r.aided = aided_sampling_of(r.config, trajectory, aiding, h);
  });
  return r;
}
#endif  // STRAPDOWN_IO_DEFINED

}  // namespace strapdown::io
