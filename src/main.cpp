// strapdown_budget: the command-line front end. Parse flags, load the config,
// call the library, write one CSV table. No physics here.

#include "strapdown/strapdown.hpp"
#include "strapdown/export.hpp"
#include "strapdown/io/config.hpp"
#include "strapdown/io/csv.hpp"
#ifdef STRAPDOWN_HAVE_CVODE
#include "strapdown/cvode.hpp"
#endif

#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <sys/stat.h>
#include <unistd.h>

#ifndef STRAPDOWN_VERSION
#define STRAPDOWN_VERSION "unknown"
#endif

namespace {

constexpr const char* program = "strapdown_budget";

/// Exit statuses (documented in --help and the README).
enum Exit : int { ok = 0, usage_error = 2, config_error = 3, numerical_error = 4, output_error = 5 };

constexpr const char* usage_text =
    R"(usage: strapdown_budget [--table T] [--integrator rk4|cvode] [--step S] [OPTIONS] [-o FILE] CONFIG.yaml
       strapdown_budget --check CONFIG.yaml

Linear error budget of a strapdown inertial package at orbit injection
(NAL TM-225, the error-matrix method). Writes one CSV table to stdout or FILE.

  --table T         budget       per-coefficient injection errors and totals (memo Table 5; default)
                    sensitivity  the same per unit coefficient, no totals (memo Table 3)
                    per-source   signed errors per unit coefficient, every axis
                                 (random terms: 1-sigma per unit PSD root)
                    covariance   the 6x6 injection covariance of (dR, dV), SI,
                                 every term (deterministic ones as 1 sigma)
                    injection    the nominal injection state
                    orbit        the budget's rows as orbit-element changes at
                                 injection: da, dex, dey, di, draan, du,
                                 dperigee, dapogee (inertial elements)
                    targeting    the config's `targeting` solved: each free
                                 parameter and each orbit condition, before
                                 and after (every table flies the solved
                                 nominal)
                    validation   linear prediction against the nonlinear navigation
                                 equations, each source at 1, 10, 100, 1000 x its value
                    monte-carlo  every coefficient drawn from N(0, value^2), nonlinear
                                 flights: sample RMS against the linear budget
                    requirements instrument accuracy from the config's `requirements`
                                 tolerances: alone, balanced, and the spec's margin
                    phases       signed contribution of each coefficient during each
                                 stage burn and coast
                    history      RSS errors per coefficient over time (RK4)
                    trajectory   the nominal as trajectory CSV (the format a config's
                                 `trajectory: {file: ...}` reads): a sample every
                                 --every seconds and a repeated pair at each event
  --integrator I    rk4    fixed-step RK4 (default unless the config says cvode)
                    cvode  SUNDIALS CVODE, Adams, integration.rtol/atol of the
                           config (default 1e-10, 1e-12)
  --step S          RK4 step in seconds (default: the config's, else 0.01); a
                    step that would cross an event is shortened to end on it
  --frame F         local     error components vertical, horizontal, cross-track
                              at the nominal injection state, and the orbit
                              columns dH, E, da, de, dplane (default)
                    inertial  components on the inertial axes (dVx..dRz), no
                              orbit columns; for budget, sensitivity, per-source,
                              covariance, phases, history and monte-carlo (and
                              its samples)
  --samples N       monte-carlo: number of samples (default 1000)
  --seed S          monte-carlo: seed of the random streams (default 1); the
                    result is the same for a seed whatever the thread count
  --samples-out F   monte-carlo: also write every sample's errors to F (CSV)
  --threads T       validation, monte-carlo: threads (default: all cores)
  --every S         history, trajectory: interval in seconds (default 10 for
                    history, 0.1 for trajectory), whole RK4 steps
  -o FILE           write the table to FILE (created only on success)
  --check           validate CONFIG and print a one-line summary; no integration
  -h, --help        this text
  --version         the version

Exit status: 0 success, 2 usage error, 3 config error, 4 numerical failure
(non-finite state, trajectory below the surface), 5 cannot write the output.
On any failure nothing is written to stdout and FILE is left untouched.
)";

#ifdef STRAPDOWN_HAVE_CVODE
constexpr bool have_cvode = true;
#else
constexpr bool have_cvode = false;
#endif

struct Options {
  std::string table = "budget";
  std::optional<std::string> integrator;
  std::optional<double> step_s;
  std::size_t samples = 1000;
  std::uint64_t seed = 1;
  unsigned threads = 0;
  std::optional<double> every_s;
  std::optional<strapdown::Frame> frame;
  std::string output;
  std::string samples_out;
  std::string config;
  bool check = false;
};

[[noreturn]] void die(int status, const std::string& message) {
  std::cerr << program << ": " << message << "\n";
  std::exit(status);
}

[[noreturn]] void usage_failure(const std::string& message) {
  std::cerr << program << ": " << message << "\n"
            << "try '" << program << " --help'\n";
  std::exit(usage_error);
}

std::uint64_t whole_number(const std::string& flag, const std::string& v, std::uint64_t min) {
  char* end = nullptr;
  errno = 0;
  const unsigned long long x = std::strtoull(v.c_str(), &end, 10);
  if (v.empty() || v[0] == '-' || *end != '\0' || errno == ERANGE || x < min)
    usage_failure(flag + " needs a whole number >= " + std::to_string(min) + ", not '" + v + "'");
  return x;
}

double positive_seconds(const std::string& flag, const std::string& v) {
  char* end = nullptr;
  const double s = std::strtod(v.c_str(), &end);
  if (v.empty() || *end != '\0' || !(s > 0) || !std::isfinite(s))
    usage_failure(flag + " needs a positive number of seconds, not '" + v + "'");
  return s;
}

/// Progress on stderr, only once a run has taken more than a second.
strapdown::Progress progress_reporter(const std::string& what) {
  const auto start = std::chrono::steady_clock::now();
  const bool tty = ::isatty(2);
  return [=](std::size_t done, std::size_t total) {
    const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - start;
    if (elapsed.count() < 1.0) return;
    if (tty) {  // one line, rewritten in place
      std::cerr << "\r" << program << ": " << what << " " << done << "/" << total << std::flush;
      if (done == total) std::cerr << "\n";
    } else if (done == total) {  // a log gets one line
      std::cerr << program << ": " << what << " " << done << "/" << total << " in " << elapsed.count() << " s\n";
    }
  };
}

Options parse_args(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    std::string arg = argv[i];
    std::optional<std::string> inline_value;
    if (arg.rfind("--", 0) == 0 && arg.find('=') != std::string::npos) {
      inline_value = arg.substr(arg.find('=') + 1);
      arg = arg.substr(0, arg.find('='));
    }
    const auto value = [&]() -> std::string {
      if (inline_value) return *inline_value;
      if (i + 1 >= argc) usage_failure("option '" + arg + "' needs a value");
      return argv[++i];
    };
    if (arg == "-h" || arg == "--help") {
      std::cout << usage_text;
      std::exit(ok);
    } else if (arg == "--version") {
      std::cout << program << " " << STRAPDOWN_VERSION << "\n";
      std::exit(ok);
    } else if (arg == "--table") {
      o.table = value();
      if (o.table != "budget" && o.table != "sensitivity" && o.table != "per-source" &&
          o.table != "injection" && o.table != "validation" && o.table != "monte-carlo" &&
          o.table != "requirements" && o.table != "phases" && o.table != "history" && o.table != "trajectory" &&
          o.table != "covariance" && o.table != "orbit" && o.table != "targeting")
        usage_failure("unknown table '" + o.table +
                      "' (budget, sensitivity, per-source, covariance, injection, orbit, targeting, validation, monte-carlo, "
                      "requirements, phases, history, trajectory)");
    } else if (arg == "--integrator") {
      const std::string v = value();
      if (v != "rk4" && v != "cvode") usage_failure("unknown integrator '" + v + "' (rk4, cvode)");
      if (v == "cvode" && !have_cvode)
        usage_failure("integrator 'cvode' is not available: this build has no SUNDIALS");
      o.integrator = v;
    } else if (arg == "--step") {
      o.step_s = positive_seconds(arg, value());
    } else if (arg == "--every") {
      o.every_s = positive_seconds(arg, value());
    } else if (arg == "--frame") {
      const std::string v = value();
      if (v != "local" && v != "inertial") usage_failure("unknown frame '" + v + "' (local, inertial)");
      o.frame = v == "local" ? strapdown::Frame::local : strapdown::Frame::inertial;
    } else if (arg == "--samples") {
      o.samples = std::size_t(whole_number(arg, value(), 1));
    } else if (arg == "--seed") {
      o.seed = whole_number(arg, value(), 0);
    } else if (arg == "--threads") {
      o.threads = unsigned(whole_number(arg, value(), 1));
    } else if (arg == "--samples-out") {
      o.samples_out = value();
    } else if (arg == "--check") {
      o.check = true;
    } else if (arg == "-o" || arg == "--output") {
      o.output = value();
    } else if (!arg.empty() && arg[0] == '-' && arg != "-") {
      usage_failure("unknown option '" + arg + "'");
    } else {
      if (!o.config.empty()) usage_failure("more than one config file given");
      o.config = arg;
    }
  }
  if (o.config.empty()) usage_failure("no config file given");
  if (!o.samples_out.empty() && o.table != "monte-carlo") usage_failure("--samples-out needs --table monte-carlo");
  if (o.frame && (o.table == "injection" || o.table == "validation" || o.table == "requirements" ||
                  o.table == "trajectory" || o.table == "orbit" || o.table == "targeting"))
    usage_failure("--frame applies to budget, sensitivity, per-source, covariance, phases, history and monte-carlo, not to --table " +
                  o.table);
  return o;
}

/// Extra output beside the table (--samples-out), written only on success.
std::string samples_text;

/// `--table orbit`: dperigee and dapogee are linear in d|e| = (ex dex + ey
/// dey)/e, which means nothing once e is not well above the errors' de. Says
/// so on stderr with what does hold for a near-circular orbit.
void warn_near_circular(const strapdown::OrbitBudget<double>& ob) {
  using namespace strapdown;
  const OrbitRowd& total = ob.rows.back();
  const double e = std::hypot(ob.nominal(1), ob.nominal(2)), de = std::hypot(total.change(1), total.change(2));
  if (e >= 10 * de) return;
  std::cerr << program << ": warning: the injection orbit is near-circular (e = " << io::format_number(e)
            << ", not well above the errors' de = " << io::format_number(de)
            << "): dperigee and dapogee, linear in d|e|, are not meaningful; for a circular orbit their RMS is "
               "sqrt(da^2 + (a de)^2) = "
            << io::format_number(std::hypot(total.change(0), ob.nominal(0) * de) / 1e3) << " km (docs/csv.md)\n";
}

/// `step_s` is the RK4 step, already checked against the events, for the
/// tables that fly RK4 whatever the integrator (validation, monte-carlo,
/// history) and for `prop` when it is RK4.
template <typename Trajectory, typename Propagator>
std::string make_table(const Options& o, const strapdown::io::Config& cfg, const Trajectory& m,
                       const Propagator& prop, double step_s) {
  using namespace strapdown;
  const Frame frame = o.frame.value_or(Frame::local);
  if (o.table == "sensitivity") return io::budget_csv(sensitivity(m, cfg.instruments, prop, frame), frame);
  if (o.table == "per-source") return io::per_source_csv(per_source(m, cfg.instruments, prop, frame), frame);
  if (o.table == "orbit") {
    const OrbitBudget<double> ob = orbit_budget(m, cfg.instruments, prop);
    warn_near_circular(ob);
    return io::orbit_csv(ob.rows);
  }
  if (o.table == "covariance") return io::covariance_csv(injection_covariance(m, cfg.instruments, prop, frame), frame);
  if (o.table == "validation")
    return io::validation_csv(validation(m, cfg.instruments, prop, step_s, {1, 10, 100, 1000}, o.threads,
                                         progress_reporter("validation flights")));
  if (o.table == "monte-carlo") {
    const BudgetRowd linear = budget(m, cfg.instruments, prop, frame).back();  // a bad frame fails before the flights
    const MonteCarlo mc = monte_carlo(m, cfg.instruments, o.samples, o.seed, step_s, o.threads,
                                      progress_reporter("monte-carlo samples"), frame);
    if (!o.samples_out.empty()) samples_text = io::monte_carlo_samples_csv(mc.samples, frame);
    return io::monte_carlo_csv(mc.rms, linear, frame);
  }
  if (o.table == "requirements") {
    if (cfg.requirements.empty())
      throw io::ConfigError(cfg.path, 0, 0,
                            "--table requirements needs a 'requirements' section of tolerances, "
                            "e.g. requirements: {dVv_m_s: 5.0, dH_km: 5.0}");
    return io::requirements_csv(requirements(m, cfg.instruments, cfg.requirements, prop));
  }
  if (o.table == "phases") return io::phases_csv(phase_breakdown(m, cfg.instruments, prop, frame).rows, frame);
  if (o.table == "history") {
    try {
      return io::history_csv(history(m, cfg.instruments, step_s, o.every_s.value_or(10.0), frame), frame);
    } catch (const TimelineError& e) {
      usage_failure(std::string("--every: ") + e.what());
    }
  }
  if (o.table == "trajectory") {
    try {
      return io::trajectory_csv(sample_trajectory(m, step_s, o.every_s.value_or(0.1)));
    } catch (const TimelineError& e) {
      usage_failure(std::string("--every: ") + e.what());
    }
  }
  if (o.table == "injection") {
    const Propagationd p = prop(m, std::vector<Sourced>{});
    const auto s = summarize_injection(m.initial_state(), p.nominal, p.time_s, m.constants.mu_m3_s2,
                                       m.constants.earth_radius_m);
    std::optional<double> mass;
    if constexpr (std::is_same_v<Trajectory, Missiond>) mass = m.vehicle.final_mass_t();
    return io::injection_csv(s, mass, p.steps, p.integrator);
  }
  return io::budget_csv(budget(m, cfg.instruments, prop, frame), frame);
}

/// `--check`: what the config defines, without integrating.
std::string summary(const Options& o, const strapdown::io::Config& cfg) {
  using namespace strapdown;
  const std::string method = o.integrator.value_or(cfg.method);
  const std::size_t random = random_terms(cfg.instruments).size();
  const std::string random_text = random ? std::to_string(random) + " random terms, " : "";
  std::ostringstream s;
  if (cfg.trajectory) {
    const SampledTrajectoryd& tr = *cfg.trajectory;
    s << cfg.path << ": ok: trajectory " << cfg.trajectory_path
      << (cfg.attitude_path.empty() ? "" : " with " + cfg.attitude_path) << ", " << tr.samples().size() << " samples, "
      << io::format_number(tr.samples().front().t_s) << " to " << io::format_number(tr.samples().back().t_s)
      << " s, " << event_intervals(tr).size() + 1 << " events, " << (cfg.trajectory_derived ? "f and w derived, " : "")
      << name(tr.gravity) << " gravity, " << sources(cfg.instruments).size() << " sources, " << random_text << method;
  } else {
    s << cfg.path << ": ok: " << cfg.mission.vehicle.stages.size() << " stages, "
      << event_intervals(cfg.mission).size() + 1 << " events, " << cfg.mission.program.segments.size()
      << " rate segments, " << sources(cfg.instruments).size() << " sources, " << random_text << method;
  }
  if (method == "rk4") {
    const double step_s = o.step_s.value_or(cfg.step_s);
    io::check_step(cfg, step_s);
    const std::int64_t steps = cfg.trajectory ? make_timeline(*cfg.trajectory, step_s).total_steps()
                                              : make_timeline(cfg.mission, step_s).total_steps();
    s << " " << io::format_number(step_s) << " s (" << steps << " steps)";
  }
  s << ", injection at " << io::format_number(cfg.injection_time_s()) << " s";
  if (cfg.trajectory) {
    // Leave-one-out estimates of the interpolation (docs/config.md); with
    // f given, also how well it agrees with the velocities (with f derived
    // that agreement holds by construction and says nothing).
    const InterpolationEstimate<double> e =
        cfg.trajectory_estimate ? *cfg.trajectory_estimate : interpolation_estimate(cfg.trajectory->samples());
    const auto g3 = [](double x) {
      char b[32];
      std::snprintf(b, sizeof b, "%.3g", x);
      return std::string(b);
    };
    s << "; samples up to " << io::format_number(e.spacing_s) << " s apart"
      << (cfg.trajectory_velocity_derived ? " (velocities derived from positions)" : "")
      << "; leave-one-out errors: position " << g3(e.position_m) << " m, velocity " << g3(e.velocity_m_s)
      << " m/s, specific force " << g3(e.force_m_s2) << " m/s^2 at t = " << io::format_number(e.force_at_s)
      << " s, body rate " << g3(e.rate_rad_s) << " rad/s";
    if (cfg.trajectory_derived) s << " (force threshold " << g3(cfg.max_force_error_m_s2) << " m/s^2)";
    else {
      const AccelerationCheck<double> a = acceleration_check(*cfg.trajectory);
      s << "; largest |dV/dt - (C f + g)| " << io::format_number(a.largest_m_s2) << " m/s^2 at t = "
        << io::format_number(a.at_s) << " s";
    }
  }
  if (!cfg.requirements.empty()) s << ", " << cfg.requirements.size() << " tolerances";
  if (cfg.targeting)
    s << ", targeting " << cfg.targeting->orbit.condition_count() << " orbit conditions with "
      << cfg.targeting->free.size() << " free parameters (not solved by --check)";
  return s.str() + "\n";
}

/// The integrator the flags and the config ask for, about the targeted
/// nominal when the config has `targeting` (solved with RK4 at the step).
std::string run(const Options& o, const strapdown::io::Config& loaded) {
  strapdown::io::Config cfg = loaded;
  if (cfg.targeting) {
    const double step_s = o.step_s.value_or(cfg.step_s);
    strapdown::io::check_step(cfg, step_s);
    const strapdown::TargetingResult t = strapdown::target(cfg.mission, *cfg.targeting, step_s);
    if (o.table == "targeting") return strapdown::io::targeting_csv(t.rows);
    cfg.mission = t.mission;
  } else if (o.table == "targeting") {
    throw strapdown::io::ConfigError(cfg.path, 0, 0,
                                     "--table targeting needs a 'targeting' section, e.g. targeting: {orbit: "
                                     "{circular_altitude_km: 1000}, free: ['stages[3].burn_s', ...]}");
  }
  const std::string method = o.integrator.value_or(cfg.method);
#ifndef STRAPDOWN_HAVE_CVODE
  if (method == "cvode")
    throw strapdown::io::ConfigError(cfg.path, cfg.method_line, cfg.method_column,
                                     "integration.method 'cvode' is not available: this build has no SUNDIALS");
#endif
  const double step_s = o.step_s.value_or(cfg.step_s);
  const bool flies_rk4 = method == "rk4" || o.table == "validation" || o.table == "monte-carlo" ||
                         o.table == "history" || o.table == "trajectory" ||
                         !strapdown::random_terms(cfg.instruments).empty();  // their covariance is RK4
  if (flies_rk4) strapdown::io::check_step(cfg, step_s);
  const auto with = [&](const auto& propagator) {
    return cfg.trajectory ? make_table(o, cfg, *cfg.trajectory, propagator, step_s)
                          : make_table(o, cfg, cfg.mission, propagator, step_s);
  };
#ifdef STRAPDOWN_HAVE_CVODE
  if (method == "cvode") {
    strapdown::CvodePropagator cvode{cfg.rtol, cfg.atol};
    cvode.random_step_s = step_s;  // the random terms' covariance is RK4
    return with(cvode);
  }
#endif
  return with(strapdown::Rk4Propagatord{step_s});
}

/// Writes `text` to `path` through a temporary file in the same folder, so
/// an existing file is replaced only by a complete table.
void write_atomically(const std::string& path, const std::string& text) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::string tmpl = (dir / ("." + target.filename().string() + ".XXXXXX")).string();
  const int fd = ::mkstemp(tmpl.data());
  if (fd < 0) die(output_error, path + ": cannot create a file in " + dir.string());
  // mkstemp creates the file 0600 and the rename keeps that mode: give it
  // the mode any program's new file gets, 0666 less the user's umask.
  const mode_t mask = ::umask(0);
  ::umask(mask);
  ::fchmod(fd, 0666 & ~mask);
  ::close(fd);
  {
    std::ofstream out(tmpl, std::ios::binary | std::ios::trunc);
    out << text;
    out.close();
    if (!out) {
      std::remove(tmpl.c_str());
      die(output_error, path + ": write failed");
    }
  }
  std::error_code ec;
  fs::rename(tmpl, target, ec);
  if (ec) {
    std::remove(tmpl.c_str());
    die(output_error, path + ": cannot replace: " + ec.message());
  }
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse_args(argc, argv);
  std::string table;
  try {
    const strapdown::io::Config cfg = strapdown::io::load_config(o.config);
    for (const auto& w : cfg.warnings) std::cerr << program << ": " << w.text << "\n";
    table = o.check ? summary(o, cfg) : run(o, cfg);
  } catch (const strapdown::io::ConfigError& e) {
    die(config_error, e.what());
  } catch (const strapdown::TimelineError& e) {
    die(config_error, o.config + ": " + e.what());
  } catch (const strapdown::FrameError& e) {
    die(config_error, o.config + ": " + e.what());
  } catch (const strapdown::NumericalError& e) {
    die(numerical_error, o.config + ": " + e.what());
  } catch (const std::exception& e) {
    die(numerical_error, o.config + ": " + e.what());
  }
  if (!o.samples_out.empty()) write_atomically(o.samples_out, samples_text);
  if (o.output.empty() || o.output == "-") {
    std::cout << table;
    std::cout.flush();
    if (!std::cout) die(output_error, "cannot write to stdout");
  } else {
    write_atomically(o.output, table);
  }
  return ok;
}
