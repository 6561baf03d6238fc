// The table registry's entry points (io/tables.hpp) and the checks its
// writers share (table_writers.hpp): make_table shapes the config's
// nominal (targeting, guidance) and calls the writer for its trajectory
// and integrator (write_table, table_registry.hpp).

#include "table_registry.hpp"

#include "strapdown/io/format.hpp"
#include "strapdown/version.hpp"

#include <algorithm>
#include <cstdio>
#include <sstream>

namespace strapdown::io {

namespace {

/// The config's `targeting` solved with RK4 at `step_s`, or none for a
/// config without it.
std::optional<TargetingResult> solve_targeting(const Config& config, double step_s) {
  if (!config.targeting) return std::nullopt;
  check_step(config, step_s);
  return target(config.mission(), *config.targeting, step_s);
}

/// The config's `guidance` flown with RK4 at `step_s` (the guided nominal),
/// or none for a config without it.
/// @throws ConfigError at `guidance.target` when the law does not reach
/// the target or the propellant runs out before cutoff.
std::optional<GuidedNominal> solve_guidance(const Config& config, double step_s) {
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
std::optional<Config> shaped_config(const Config& config, double step_s) {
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

/// x to three significant digits (the summary's estimates and residuals).
std::string three_digits(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", x);
  return std::string(b);
}

/// The summary's part for an imported trajectory: the leave-one-out
/// estimates of the interpolation (docs/config.md); with f given, also how
/// well it agrees with the velocities (with f derived that agreement holds
/// by construction and says nothing).
void trajectory_summary(std::ostringstream& s, const Config& cfg) {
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
void aiding_summary(std::ostringstream& s, const Config& cfg) {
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
void guidance_summary(std::ostringstream& s, const Config& cfg, const GuidedNominal& g) {
  std::string names;
  for (std::size_t k : cfg.guidance->stages) names += (names.empty() ? "" : ", ") + cfg.mission().vehicle.stages[k].name;
  s << ", guidance of stage" << (cfg.guidance->stages.size() > 1 ? "s " : " ") << names << ": cutoff at "
    << format_number(g.cutoff_s) << " s after " << g.cycles << " cycles of " << format_number(cfg.guidance->cycle_s)
    << " s (Newton moved the plan at " << g.solves << "), propellant margin " << format_number(g.margin_s) << " s ("
    << format_number(g.margin_kg) << " kg), cutoff residuals: radius " << three_digits(g.residual(0)) << " m, speed "
    << three_digits(g.residual(1)) << " m/s, radial speed " << three_digits(g.residual(2)) << " m/s";
}

}  // namespace

SampleRun sample_run(const Config& config, const NavState<double>& truth, std::uint64_t seed, double step_s,
                     Frame frame, const Aiding& aiding) {
  return SampleRun{strapdown::version, seed, step_s, frame,
                   monte_carlo_fingerprint(truth, config.instruments, step_s, config.integration.monte_carlo, aiding)};
}

const Aiding& aiding_of(const Config& config, const TableSettings& settings) {
  static const Aiding none;
  return settings.aiding ? config.aiding : none;
}

const char* aiding_refusal(const std::string& name, const Aiding& aiding, bool guided) {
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

void refuse_aiding(const Config& config, const std::string& name) {
  if (!config.aiding.any()) return;
  if (const char* why = aiding_refusal(name, config.aiding, config.guidance.has_value()))
    throw AidingError(config.path, config.aiding.line, config.aiding.column,
                      "the " + name + " table cannot use 'aiding': " + why +
                          "; fly the config unaided or remove 'aiding'");
}

void check_aided_monte_carlo(const Config& config, const Aiding& aiding) {
  if (aiding.any() && config.integration.monte_carlo == SampleArithmetic::single_difference)
    throw AidingError(config.path, config.integration.monte_carlo_line, config.integration.monte_carlo_column,
                      "integration.monte_carlo: single does not fly the aided filter (its flights are differences "
                      "from the truth in single precision); use double, or fly the config unaided");
}

void refuse_guided_random_terms(const Config& config, const std::string& name) {
  if (!random_terms(config.instruments).empty())
    throw ConfigError(config.path, 0, 0,
                      "the " + name + " table with guidance carries the deterministic coefficients only; this "
                      "package has random terms (not yet propagated through the guidance)");
}

Missiond guided_base(const Config& config) {
  Missiond base = config.guided->mission;
  base.vehicle.stages[config.guidance->stages.back()].cutoff_s = 0.0;
  return base;
}

TableOutput guided_monte_carlo_table(const Config& config, double step_s, const TableSettings& o,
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

std::optional<OrbitNote> near_circular(const OrbitBudget<double>& ob) {
  const OrbitRowd& total = ob.rows.back();
  const double e = std::hypot(ob.nominal(1), ob.nominal(2)), de = std::hypot(total.change(1), total.change(2));
  if (e >= 10 * de) return std::nullopt;
  return OrbitNote{e, de, std::hypot(total.change(0), ob.nominal(0) * de) / 1e3};
}

std::vector<std::string> warnings(const TableNotes& notes) {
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

bool cvode_available() {
#ifdef STRAPDOWN_HAVE_CVODE
  return true;
#else
  return false;
#endif
}

std::vector<MonteCarloSample> MonteCarloRun::fly(std::uint64_t first, std::size_t count, unsigned threads) const {
  return config.visit([&](const auto& trajectory) {
    return monte_carlo_samples(trajectory, truth, config.instruments, run.seed, first, count, run.step_s, threads, {},
                               run.frame, track.get(), aided.get());
  });
}

std::vector<TableInfo> tables() {
  std::vector<TableInfo> out;
  std::apply([&](const auto&... t) { (out.push_back({t.name, t.help, t.options, t.flies_rk4}), ...); },
             table_registry());
  return out;
}

std::optional<TableInfo> find_table(const std::string& name) {
  for (const TableInfo& t : tables())
    if (t.name == name) return t;
  return std::nullopt;
}



std::string config_summary(const Config& config, const std::string& method, double step_s) {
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
  if (cfg.trajectory()) trajectory_summary(s, cfg);
  if (!cfg.requirements.empty()) s << ", " << cfg.requirements.size() << " tolerances";
  if (cfg.aiding.any()) aiding_summary(s, cfg);
  if (cfg.targeting)
    s << ", targeting " << cfg.targeting->orbit.condition_count() << " orbit conditions with "
      << cfg.targeting->free.size() << " free parameters (not solved by the check)";
  if (guided) guidance_summary(s, cfg, *guided);
  if (!cfg.vehicle_dispersions.empty()) s << ", " << cfg.vehicle_dispersions.size() << " vehicle dispersions";
  return s.str() + "\n";
}

TableOutput make_table(const Config& config, const TableRequest& request, TableNotes& notes) {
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
      const TableInput<std::decay_t<decltype(trajectory)>, std::decay_t<decltype(propagator)>> f{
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

MonteCarloRun prepare_monte_carlo(const Config& config, std::optional<double> step_s, std::uint64_t seed,
                                  Frame frame, bool aided) {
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

}  // namespace strapdown::io
