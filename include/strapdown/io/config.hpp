#pragma once
/// @file io/config.hpp
/// Reads the YAML configuration of docs/config.md into a Mission and an
/// instrument package, with errors that name the file, line, column and key.
/// This is the only header that depends on yaml-cpp.

#include "strapdown/analysis/aiding.hpp"
#include "strapdown/analysis/columns.hpp"
#include "strapdown/analysis/guidance.hpp"
#include "strapdown/analysis/requirements.hpp"
#include "strapdown/analysis/target.hpp"
#include "strapdown/errors.hpp"
#include "strapdown/instruments/instrument_errors.hpp"
#include "strapdown/io/ccsds.hpp"
#include "strapdown/io/ephemeris.hpp"
#include "strapdown/io/format.hpp"
#include "strapdown/io/text_file.hpp"
#include "strapdown/io/trajectory_csv.hpp"
#include "strapdown/nominal/guidance_law.hpp"
#include "strapdown/nominal/mission.hpp"
#include "strapdown/nominal/sampled.hpp"
#include "strapdown/nominal/vehicle_dispersion.hpp"
#include "strapdown/propagation/difference_flight.hpp"
#include "strapdown/propagation/timeline.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iterator>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>
#include <vector>

/// The io functions a program calls whole (the config reader, the table
/// registry's entry points: STRAPDOWN_IO_INLINE) are inline, compiled in
/// every file that calls them. With STRAPDOWN_SEPARATE_COMPILATION
/// (docs/library.md) they are plain functions, defined in the one file
/// that also defines STRAPDOWN_IO_DEFINITIONS (this project's
/// src/separate_io.cpp); the other files see their declarations and none
/// of the readers behind them (STRAPDOWN_IO_DEFINED).
#ifdef STRAPDOWN_SEPARATE_COMPILATION
#define STRAPDOWN_IO_INLINE
#else
#define STRAPDOWN_IO_INLINE inline
#endif
#if !defined(STRAPDOWN_SEPARATE_COMPILATION) || defined(STRAPDOWN_IO_DEFINITIONS)
#define STRAPDOWN_IO_DEFINED 1
#else
#define STRAPDOWN_IO_DEFINED 0
#endif

namespace strapdown::io {

/// A warning with the same position format as ConfigError.
struct ConfigWarning {
  std::string text;
};

/// Where an event time was given, so a step that does not divide it can be
/// reported at its key.
struct EventKey {
  double time_s;
  int line;
  int column;
  std::string key;
};

/// The integrator a config asks for (`integration:`).
struct Integration {
  std::string method = "rk4";     ///< rk4 | cvode
  int method_line = 0;            ///< where `integration.method` was given (0: default)
  int method_column = 0;
  double step_s = default_step_s; ///< RK4 step
  /// How RK4 computes the deterministic sources: transition (the
  /// transition matrix and a quadrature of each source's forcing) or
  /// direct (each source in a lane of its own); docs/config.md.
  SourceMethod sources = SourceMethod::transition;
  /// The Monte Carlo's flights: each sample's navigation state in double
  /// (the default), or its difference from the truth in single precision
  /// (difference_flight.hpp; point-mass gravity only).
  SampleArithmetic monte_carlo = SampleArithmetic::double_precision;
  int monte_carlo_line = 0;  ///< where `integration.monte_carlo` was given (0: default)
  int monte_carlo_column = 0;
  double rtol = 1e-10;            ///< CVODE relative tolerance
  double atol = 1e-12;            ///< CVODE absolute tolerance
};

/// Everything a config file defines.
struct Config {
  std::string path;
  /// The folder that relative file names in the config resolve against:
  /// the config file's own (empty: the working directory).
  std::string base_dir;
  std::string title;
  /// The nominal flown: the built-in vehicle, or an imported trajectory
  /// (`trajectory:`).
  std::variant<Missiond, SampledTrajectoryd> nominal;
  InstrumentErrorsd instruments;
  /// `aiding:` (analysis/aiding.hpp): read and checked; the tables refuse
  /// it until the aided filter is built, unless flown unaided.
  Aiding aiding;
  Integration integration;
  std::vector<Tolerance> requirements;  ///< `requirements:`, SI; empty when absent
  /// `requirements.on`: what the tolerances bound; absent, the dispersion
  /// with `guidance` and the navigation error without (requirement_basis).
  std::optional<RequirementBasis> requirements_on;
  int requirements_line = 0, requirements_column = 0;  ///< where `requirements:` is
  /// `targeting:`, solved before any table (the front end) and not by the reader.
  std::optional<Targeting> targeting;
  /// `guidance:` (nominal/guidance_law.hpp), flown before any table (the
  /// front end: the guided nominal replaces the vehicle's), and where the
  /// section's target is in the file (for the errors of its solution).
  std::optional<Guidance> guidance;
  int guidance_line = 0, guidance_column = 0;
  /// The guided nominal once flown (the front end's, io/tables.hpp:
  /// shaped_config), whose plan the dispersion linearises; null before.
  std::shared_ptr<const GuidedNominal> guided;
  /// `vehicle_dispersions:` (nominal/vehicle_dispersion.hpp): the stages'
  /// 1-sigma terms, SI, in file order (an entry's keys in vehicle_terms()'
  /// order); the dispersion table's vehicle rows. Where the section is.
  std::vector<VehicleDispersion> vehicle_dispersions;
  int vehicle_dispersions_line = 0, vehicle_dispersions_column = 0;
  std::vector<EventKey> event_keys;
  std::vector<ConfigWarning> warnings;

  // What the config says of an imported trajectory.
  std::string trajectory_path;     ///< the CSV or OEM, as resolved (relative to the config's folder)
  std::string attitude_path;       ///< the attitude file, or "velocity"/"constant", for an ephemeris
  bool trajectory_derived = false; ///< f and w were derived from the samples
  bool trajectory_velocity_derived = false;  ///< the ephemeris gave positions only
  /// Leave-one-out estimate of the samples flown, when f and w were derived
  /// (the threshold needs it); config_summary computes it otherwise.
  std::optional<InterpolationEstimate<double>> trajectory_estimate;
  double max_force_error_m_s2 = 0;
  int trajectory_line = 0, trajectory_column = 0;

  /// The built-in vehicle (std::bad_variant_access for an imported nominal).
  const Missiond& mission() const { return std::get<Missiond>(nominal); }
  Missiond& mission() { return std::get<Missiond>(nominal); }
  /// The imported trajectory, or null for the built-in vehicle.
  const SampledTrajectoryd* trajectory() const { return std::get_if<SampledTrajectoryd>(&nominal); }
  /// f(nominal) for whichever trajectory the config flies.
  template <typename F>
  decltype(auto) visit(F&& f) const { return std::visit(std::forward<F>(f), nominal); }
  const Constantsd& constants() const {
    return visit([](const auto& traj) -> const Constantsd& { return traj.constants; });
  }
  /// The time of injection of whichever nominal the config flies.
  double injection_time_s() const { return visit([](const auto& traj) { return strapdown::injection_time_s(traj); }); }
  double start_time_s() const { return trajectory() ? trajectory()->samples().front().t_s : 0.0; }
  /// What the requirements' tolerances bound: `requirements.on`, else the
  /// true dispersion for a guided vehicle and the navigation error for any
  /// other.
  RequirementBasis requirement_basis() const {
    return requirements_on.value_or(guidance ? RequirementBasis::dispersion : RequirementBasis::navigation);
  }
};

/// Most RK4 steps a config may ask for (about a minute of budget time).
constexpr double max_rk4_steps = 1e8;

/// Largest config file accepted, bytes. A hand-written or generated config
/// is a few kB; the cap keeps a hostile file from exhausting memory.
constexpr std::size_t max_config_bytes = 1u << 20;

namespace detail {

inline std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

/// Validating reader over one YAML document.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const YAML::Node& at, const std::string& message) const {
    const YAML::Mark m = at.Mark();  // null_mark (line -1) when a node has no position
    throw ConfigError(file_, m.line >= 0 ? m.line + 1 : 0, m.line >= 0 ? m.column + 1 : 0, message);
  }

  std::string position(const YAML::Node& at) const {
    const YAML::Mark m = at.Mark();
    return Error::located(file_, m.line + 1, m.column + 1, "");
  }

  void expect_map(const YAML::Node& n, const std::string& key) const {
    if (!n.IsMap()) fail(n, "'" + key + "' must be a map of keys" + found(n));
  }

  void expect_list(const YAML::Node& n, const std::string& key) const {
    if (!n.IsSequence()) fail(n, "'" + key + "' must be a list" + found(n));
  }

  /// Rejects any key of map `n` (named `where`) that is not in `allowed`.
  void only_keys(const YAML::Node& n, const std::string& where,
                 const std::vector<std::string>& allowed) const {
    for (auto it = n.begin(); it != n.end(); ++it) {
      const YAML::Node key = it->first;
      if (!key.IsScalar()) fail(key, "keys of '" + where + "' must be plain names");
      const std::string k = key.Scalar();
      if (std::find(allowed.begin(), allowed.end(), k) != allowed.end()) continue;
      std::string msg = "unknown key '" + k + "' in '" + where + "'";
      std::string best;
      std::size_t best_d = 3;  // suggest only near misses
      for (const std::string& a : allowed) {
        const std::size_t d = edit_distance(k, a);
        if (d < best_d) best_d = d, best = a;
      }
      if (!best.empty()) msg += " (did you mean '" + best + "'?)";
      else {
        msg += "; valid keys:";
        for (const std::string& a : allowed) msg += " " + a;
      }
      fail(key, msg);
    }
  }

  YAML::Node require(const YAML::Node& map, const std::string& key, const std::string& where) const {
    const YAML::Node n = map[key];
    if (!n) fail(map, "missing required key '" + key + "' in '" + where + "'");
    return n;
  }

  /// A finite number at key path `key`.
  double number(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) fail(n, "'" + key + "' must be a number" + found(n));
    double x = 0;
    try {
      x = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(n, "'" + key + "' must be a number, not '" + n.Scalar() + "'");
    }
    if (!std::isfinite(x)) fail(n, "'" + key + "' must be finite, not '" + n.Scalar() + "'");
    return x;
  }

  /// A number in (0, max] (or [0, max] when zero is allowed); `unit` is
  /// for the message. The upper bounds keep absurd inputs (1e308 t) from
  /// turning into overflow deep inside the integration.
  double positive(const YAML::Node& n, const std::string& key, double max = 1e300,
                  const std::string& unit = "", bool zero_ok = false) const {
    const double x = number(n, key);
    if (zero_ok ? x < 0 : !(x > 0))
      fail(n, "'" + key + "' must be " + (zero_ok ? "non-negative" : "positive") + ", not " + format_number(x));
    if (x > max)
      fail(n, "'" + key + "' = " + format_number(x) + " is beyond the supported range (at most " +
                  format_number(max) + (unit.empty() ? "" : " " + unit) + ")");
    return x;
  }

  double non_negative(const YAML::Node& n, const std::string& key, double max = 1e300,
                      const std::string& unit = "") const {
    return positive(n, key, max, unit, true);
  }

  /// A number with |x| <= max.
  double magnitude(const YAML::Node& n, const std::string& key, double max, const std::string& unit) const {
    const double x = number(n, key);
    if (std::abs(x) > max)
      fail(n, "'" + key + "' = " + format_number(x) + " is beyond the supported range (|x| <= " +
                  format_number(max) + " " + unit + ")");
    return x;
  }

  std::string text(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) fail(n, "'" + key + "' must be a string" + found(n));
    return n.Scalar();
  }

  /// A 3x3 list of lists [[xx, xy, xz], [yx, yy, yz], [zx, zy, zz]], each
  /// |x| <= max; with `zero_diagonal`, xx, yy and zz must be 0.
  Matrix3d matrix3(const YAML::Node& n, const std::string& key, double max, const std::string& unit,
                   bool zero_diagonal) const {
    const std::string shape = "'" + key + "' must be a 3x3 list of lists [[xx, xy, xz], [yx, yy, yz], [zx, zy, zz]]";
    if (!n.IsSequence() || n.size() != 3)
      fail(n, shape + (n.IsSequence() ? ", not " + std::to_string(n.size()) + " rows" : found(n)));
    Matrix3d m;
    for (std::size_t i = 0; i < 3; ++i) {
      const YAML::Node row = n[i];
      if (!row.IsSequence() || row.size() != 3)
        fail(row, shape + "; row " + std::to_string(i) +
                      (row.IsSequence() ? " has " + std::to_string(row.size()) + " numbers" : found(row)));
      for (std::size_t j = 0; j < 3; ++j) {
        const std::string at = key + "[" + std::to_string(i) + "][" + std::to_string(j) + "]";
        m(Eigen::Index(i), Eigen::Index(j)) = magnitude(row[j], at, max, unit);
        if (zero_diagonal && i == j && m(Eigen::Index(i), Eigen::Index(j)) != 0)
          fail(row[j], "'" + at + "' is on the diagonal, which must be 0: a misalignment couples an axis to the "
                       "other two (an axis's own error is its scale factor)");
      }
    }
    return m;
  }

  /// Three numbers [x, y, z], each with |x| <= max.
  Vector3d axes(const YAML::Node& n, const std::string& key, double max, const std::string& unit) const {
    if (!n.IsSequence() || n.size() != 3)
      fail(n, "'" + key + "' must be a list of 3 numbers [x, y, z]" +
                  (n.IsSequence() ? ", not " + std::to_string(n.size()) : found(n)));
    Vector3d v;
    for (std::size_t i = 0; i < 3; ++i)
      v(Eigen::Index(i)) = magnitude(n[i], key + "[" + std::to_string(i) + "]", max, unit);
    return v;
  }

 private:
  static std::string found(const YAML::Node& n) {
    if (n.IsMap()) return ", not a map";
    if (n.IsSequence()) return ", not a list";
    if (n.IsNull()) return ", not empty";
    if (n.IsScalar()) return ", not '" + n.Scalar() + "'";
    return "";
  }

  std::string file_;
};

inline int line_of(const YAML::Node& n) { return n.Mark().line + 1; }

/// A file name given in `cfg`, resolved against its base_dir unless absolute.
inline std::string resolve_path(const Config& cfg, const std::string& name) {
  return std::filesystem::path(name).is_absolute() || cfg.base_dir.empty()
             ? name
             : (std::filesystem::path(cfg.base_dir) / name).string();
}

/// Largest |value| accepted per coefficient, config units: well past any
/// real instrument, inside the range where a linear model can mean anything.
inline double coefficient_limit(Coefficient c) {
  switch (c) {
    case Coefficient::drift:
    case Coefficient::g_drift:
    case Coefficient::g2_drift:
    case Coefficient::g_sensitivity:
    case Coefficient::gyro_bias_instability:
    case Coefficient::rate_random_walk: return 1e4;  // deg/h, deg/h/g, deg/h/g^2, deg/h/sqrt(h)
    case Coefficient::arw: return 1e3;               // deg/sqrt(h)
    case Coefficient::bias: return 1.0;              // g
    case Coefficient::second_order:
    case Coefficient::accel_bias_instability: return 1e6;  // ug/g^2, ug
    case Coefficient::vrw: return 1e3;               // m/s/sqrt(h)
    case Coefficient::misalignment: return 10.0;     // deg
    default: return 0.5;                             // scale factors, pulse rebalance, misalignments (rad)
  }
}
inline int column_of(const YAML::Node& n) { return n.Mark().column + 1; }

}  // namespace detail

/// Checks that every event time of `config` is a whole number of `step_s`
/// steps; throws ConfigError at the offending key otherwise.
inline void check_step(const Config& config, double step_s) {
  if (!(step_s > 0) || !std::isfinite(step_s))
    throw ConfigError(config.path, 0, 0,
                      "the integration step must be a positive number of seconds, not " +
                          format_number(step_s));
  const double span = config.injection_time_s() - config.start_time_s();
  const double steps = span / step_s;
  if (steps > max_rk4_steps) {
    const int line = config.trajectory() ? config.trajectory_line : config.event_keys.back().line;
    const int column = config.trajectory() ? config.trajectory_column : config.event_keys.back().column;
    throw ConfigError(config.path, line, column,
                      "the flight (" + format_number(span) + " s) would take " + format_number(std::round(steps)) +
                          " RK4 steps of " + format_number(step_s) + " s; the limit is " +
                          format_number(max_rk4_steps) + " (use a longer step, or cvode)");
  }
}

/// Most memory the single-precision Monte Carlo's record of the truth
/// (TruthTrack) may take, bytes.
constexpr double max_truth_track_bytes = 2.0 * 1024 * 1024 * 1024;

/// Checks that `integration.monte_carlo: single` can serve `config` at the
/// RK4 step `step_s`: point-mass gravity, and a record of the truth within
/// max_truth_track_bytes; throws ConfigError at the key otherwise.
inline void check_monte_carlo_arithmetic(const Config& config, double step_s) {
  if (config.integration.monte_carlo != SampleArithmetic::single_difference) return;
  const auto fail = [&](const std::string& why) {
    throw ConfigError(config.path, config.integration.monte_carlo_line, config.integration.monte_carlo_column,
                      "integration.monte_carlo: single " + why + "; use double");
  };
  const GravityModel g = config.visit([](const auto& traj) { return traj.gravity; });
  if (g != GravityModel::point_mass)
    fail(std::string("supports the point-mass gravity only (this flight's is ") + name(g) + ")");
  const double steps = (config.injection_time_s() - config.start_time_s()) / step_s;
  const double bytes = steps * double(truth_track_bytes_per_step);
  if (bytes > max_truth_track_bytes)
    fail("would record the truth's " + format_number(std::round(steps)) + " RK4 steps in " +
         format_number(std::round(bytes / 1048576.0)) + " MB, more than the " +
         format_number(max_truth_track_bytes / 1048576.0) + " MB allowed (use a longer step)");
}

/// Checks that no two event times of the built-in vehicle are closer than
/// min_event_separation_s without being the same event; throws ConfigError
/// at the later key otherwise. (Events need not fall on the step grid: a
/// step that would cross one is shortened to end on it.)
inline void check_events(const Config& config) {
  std::vector<EventKey> keys = config.event_keys;
  std::stable_sort(keys.begin(), keys.end(), [](const EventKey& a, const EventKey& b) { return a.time_s < b.time_s; });
  for (std::size_t k = 1; k < keys.size(); ++k) {
    const double a = keys[k - 1].time_s, b = keys[k].time_s;
    if (!same_event(a, b) && b - a < min_event_separation_s)
      throw ConfigError(config.path, keys[k].line, keys[k].column,
                        "'" + keys[k].key + "' at t = " + format_number(b) + " s and '" + keys[k - 1].key +
                            "' at t = " + format_number(a) + " s are closer than " +
                            format_number(min_event_separation_s) + " s but not the same event");
  }
}

/// Deepest flow nesting ([ and {) a config may use. A config needs 3; the
/// cap keeps a hostile file from driving the parser's recursion.
constexpr int max_nesting = 32;

namespace detail {
/// Line and column where flow nesting first exceeds `limit` (quotes and
/// comments skipped), or line 0.
inline std::pair<int, int> too_deep(const std::string& text, int limit) {
  int depth = 0, line = 1, column = 0;
  char quote = 0;
  bool comment = false;
  for (char ch : text) {
    ++column;
    if (ch == '\n') {
      ++line, column = 0, comment = false;
      continue;
    }
    if (comment) continue;
    if (quote) {
      if (ch == quote) quote = 0;
      continue;
    }
    if (ch == '\'' || ch == '"') quote = ch;
    else if (ch == '#') comment = true;
    else if (ch == '[' || ch == '{') {
      if (++depth > limit) return {line, column};
    } else if ((ch == ']' || ch == '}') && depth > 0) --depth;
  }
  return {0, 0};
}
}  // namespace detail

/// The gravity model a config names (point_mass, j2), or none.
inline std::optional<GravityModel> gravity_model_named(const std::string& name) {
  if (name == "point_mass") return GravityModel::point_mass;
  if (name == "j2") return GravityModel::j2;
  return std::nullopt;
}

/// The g-sensitive axis a config names (own: own_axis; x, y, z: 0, 1, 2),
/// or none.
inline std::optional<int> g_sensitive_axis_named(const std::string& name) {
  const std::pair<const char*, int> named[] = {{"own", own_axis}, {"x", 0}, {"y", 1}, {"z", 2}};
  for (const auto& [n, axis] : named)
    if (name == n) return axis;
  return std::nullopt;
}

/// Parses a configuration from YAML text; `name` is used in messages, and
/// relative file names in it resolve against `base_dir`.
STRAPDOWN_IO_INLINE Config parse_config(const std::string& yaml_text, const std::string& name,
                                        const std::string& base_dir);

/// Parses a configuration from YAML text; `name` is used in messages, and
/// relative file names in it resolve against name's folder.
STRAPDOWN_IO_INLINE Config parse_config(const std::string& yaml_text, const std::string& name);

/// `cfg` with its instruments replaced by `yaml_text`'s: the map of a
/// config's `instruments` section (or the name of a YAML file that holds
/// it, resolved against `base_dir`), in the config's units. `name` is
/// used in messages. The nominal, integration and requirements stay.
STRAPDOWN_IO_INLINE Config with_instruments(Config cfg, const std::string& yaml_text, const std::string& name,
                                            const std::string& base_dir);

/// `cfg` flying the trajectory of `f` (samples read from `name`, with the
/// line of each for messages) instead of its own nominal, in `model`'s
/// gravity: the built-in vehicle, its events, its targeting, guidance and
/// vehicle dispersions go; the
/// constants, instruments, integration and requirements stay. end_s:
/// injection (NaN: the last sample); g_sensitive_axis as the config's
/// trajectory.g_sensitive_axis (own_axis, or 0, 1, 2 for x, y, z). Throws
/// as install_trajectory, and ConfigError at `aiding` for a window of it
/// outside the new flight.
STRAPDOWN_IO_INLINE Config with_trajectory(Config cfg, TrajectoryFile f, const std::string& name, GravityModel model,
                                           double end_s = std::numeric_limits<double>::quiet_NaN(),
                                           double max_force_error = default_max_force_error_m_s2,
                                           int g_sensitive_axis = own_axis);

/// Reads and parses a configuration file.
STRAPDOWN_IO_INLINE Config load_config(const std::string& path);

#if STRAPDOWN_IO_DEFINED
namespace detail {
inline GravityModel gravity_model(const Reader& rd, const YAML::Node& n, const std::string& key) {
  const std::string g = rd.text(n, key);
  if (const std::optional<GravityModel> m = gravity_model_named(g)) return *m;
  rd.fail(n, "unknown " + key + " '" + g + "' (valid: point_mass, j2)");
}

/// The samples of `f` (read from cfg.trajectory_path, its lines for
/// messages) as the nominal `cfg` flies, with f and w derived where the
/// file leaves them out; `dvdt` and `w_given` are what an ephemeris gave.
/// Throws ConfigError at the file's line for samples that cannot be flown,
/// OptionError("end_s") for an end_s outside (first, last sample], and
/// OptionError("max_force_error_m_s2") when the derived specific force is
/// more uncertain than `max_force_error` (docs/config.md).
inline void install_trajectory(Config& cfg, TrajectoryFile f, GravityModel model, double end_s, double max_force_error,
                               std::vector<std::optional<Eigen::Vector3d>> dvdt = {},
                               std::vector<std::optional<Eigen::Vector3d>> w_given = {}) {
  cfg.trajectory_derived = !f.has_outputs;
  try {
    const Constantsd k = cfg.constants();
    if (f.has_outputs) cfg.nominal.emplace<SampledTrajectoryd>(std::move(f.samples), k, model, end_s);
    else
      cfg.nominal.emplace<SampledTrajectoryd>(
          SampledTrajectoryd::derived(std::move(f.samples), k, model, end_s, dvdt, w_given));
  } catch (const TrajectoryError& e) {
    throw ConfigError(cfg.trajectory_path, e.sample < f.lines.size() ? f.lines[e.sample] : 0, 1, e.text);
  } catch (const InputError& e) {
    throw OptionError("end_s", e.what());
  }
  // How far the interpolation can be trusted; a derived force beyond the
  // threshold is refused.
  cfg.max_force_error_m_s2 = max_force_error;
  cfg.trajectory_estimate.reset();
  if (!cfg.trajectory_derived) return;
  cfg.trajectory_estimate = interpolation_estimate(cfg.trajectory()->samples());
  const InterpolationEstimate<double>& est = *cfg.trajectory_estimate;
  if (est.force_m_s2 > max_force_error) {
    const std::size_t j = est.force_sample;
    const int line = j < f.lines.size() ? f.lines[j] : 0;
    std::ostringstream m;
    m.precision(3);
    m << "the specific force derived from " << cfg.trajectory_path << " is uncertain by about " << est.force_m_s2
      << " m/s^2 (leaving out the sample at t = " << est.force_at_s << " s";
    if (line > 0) m << ", line " << line;
    m << "; samples up to " << est.spacing_s << " s apart), more than trajectory.max_force_error_m_s2 = " << max_force_error
      << " m/s^2: give the trajectory more densely sampled or with accelerations, or raise the threshold";
    throw OptionError("max_force_error_m_s2", m.str());
  }
}

/// `trajectory: {file | ephemeris and attitude, gravity, end_s,
/// max_force_error_m_s2}`: the samples, read relative to the config's
/// folder, f and w derived when the files leave them out (an 11-column
/// CSV, or always for an ephemeris). `oem` and `aem` are older names of
/// `ephemeris` and `attitude`.
inline void read_trajectory(const Reader& rd, const YAML::Node& tr, Config& cfg) {
  rd.expect_map(tr, "trajectory");
  rd.only_keys(tr, "trajectory", {"file", "ephemeris", "attitude", "oem", "aem", "gravity", "end_s", "max_force_error_m_s2",
                                   "g_sensitive_axis"});
  cfg.trajectory_line = line_of(tr);
  cfg.trajectory_column = column_of(tr);
  auto resolve_node = [&](const YAML::Node& n, const std::string& key) {
    return resolve_path(cfg, rd.text(n, "trajectory." + key));
  };
  // ephemeris/oem and attitude/aem: one name each.
  const auto one_of = [&](const char* key, const char* alias) -> std::pair<YAML::Node, std::string> {
    if (tr[key] && tr[alias]) rd.fail(tr[alias], std::string("'trajectory.") + alias + "' is another name of 'trajectory." + key + "'; give one");
    return tr[key] ? std::make_pair(tr[key], std::string(key)) : std::make_pair(tr[alias], std::string(alias));
  };
  const auto [eph, eph_key] = one_of("ephemeris", "oem");
  const auto [att, att_key] = one_of("attitude", "aem");
  if (tr["file"] && (eph || att))
    rd.fail(eph ? eph : att, "'trajectory' takes either 'file' (a trajectory CSV) or 'ephemeris' and 'attitude', not both");
  if (!tr["file"] && !eph)
    rd.fail(att ? att : tr, "'trajectory' needs 'file' (a trajectory CSV) or 'ephemeris' (a CCSDS OEM or an STK .e) and 'attitude'");
  if (eph && !att)
    rd.fail(eph, "'trajectory." + eph_key + "' needs 'trajectory.attitude': an attitude file (AEM, STK .a), 'velocity' "
                 "(body x along V, y along R x V) or {constant: [qw, qx, qy, qz]} (body to inertial)");
  const GravityModel model = tr["gravity"] ? gravity_model(rd, tr["gravity"], "trajectory.gravity") : GravityModel::point_mass;
  double end_s = std::numeric_limits<double>::quiet_NaN();
  if (tr["end_s"]) end_s = rd.number(tr["end_s"], "trajectory.end_s");
  double max_force_error = default_max_force_error_m_s2;
  if (tr["max_force_error_m_s2"]) {
    max_force_error = rd.number(tr["max_force_error_m_s2"], "trajectory.max_force_error_m_s2");
    if (!(max_force_error > 0)) rd.fail(tr["max_force_error_m_s2"], "'trajectory.max_force_error_m_s2' must be positive");
  }
  TrajectoryFile f;
  std::vector<std::optional<Eigen::Vector3d>> dvdt, w_given;
  if (tr["file"]) {
    cfg.trajectory_path = resolve_node(tr["file"], "file");
    f = read_trajectory_csv(cfg.trajectory_path);
  } else {
    cfg.trajectory_path = resolve_node(eph, eph_key);
    EphemerisFile e = read_ephemeris_file(cfg.trajectory_path);
    cfg.trajectory_velocity_derived = e.velocity_derived;
    AttitudeEphemeris a;
    if (att.IsMap()) {
      rd.only_keys(att, "trajectory." + att_key, {"constant"});
      const YAML::Node c = att["constant"];
      if (!c) rd.fail(att, "'trajectory." + att_key + "' as a map takes 'constant: [qw, qx, qy, qz]'");
      if (!c.IsSequence() || c.size() != 4) rd.fail(c, "'trajectory." + att_key + ".constant' must be 4 numbers [qw, qx, qy, qz]");
      const Eigen::Quaterniond q(rd.number(c[0], "qw"), rd.number(c[1], "qx"), rd.number(c[2], "qy"), rd.number(c[3], "qz"));
      if (!(std::abs(q.norm() - 1.0) <= quaternion_norm_tolerance))
        rd.fail(c, "'trajectory." + att_key + ".constant' has norm " + format_number(q.norm()) + ", not 1 (to " +
                       format_number(quaternion_norm_tolerance) + ")");
      cfg.attitude_path = "constant";
      a = rule_attitude(e.orbit, cfg.trajectory_path, q.normalized());
    } else if (att.IsScalar() && att.Scalar() == "velocity") {
      cfg.attitude_path = "velocity";
      a = rule_attitude(e.orbit, cfg.trajectory_path, std::nullopt);
    } else {
      cfg.attitude_path = resolve_node(att, att_key);
      a = read_attitude_file(cfg.attitude_path);
    }
    MergedEphemeris m = merge_ephemerides(e.orbit, cfg.trajectory_path, a, cfg.attitude_path, end_s);
    f = std::move(m.file);
    dvdt = std::move(m.dvdt);
    w_given = std::move(m.w_b);
  }
  try {
    install_trajectory(cfg, std::move(f), model, end_s, max_force_error, dvdt, w_given);
  } catch (const OptionError& e) {
    if (e.option == "end_s") rd.fail(tr["end_s"] ? tr["end_s"] : tr, "'trajectory.end_s': " + e.message);
    rd.fail(tr["max_force_error_m_s2"] ? tr["max_force_error_m_s2"] : tr, e.message);
  }
  if (const YAML::Node a = tr["g_sensitive_axis"]) {
    const std::string v = rd.text(a, "trajectory.g_sensitive_axis");
    const std::optional<int> axis = g_sensitive_axis_named(v);
    if (!axis) rd.fail(a, "unknown trajectory.g_sensitive_axis '" + v + "' (valid: own, x, y, z)");
    std::get<SampledTrajectoryd>(cfg.nominal).g_sensitive_axis = *axis;
  }
}
}  // namespace detail

namespace detail {
/// YAML text as a document, refused when nested too deep or not YAML.
inline YAML::Node load_yaml(const std::string& yaml_text, const std::string& name) {
  if (const auto deep = too_deep(yaml_text, max_nesting); deep.first > 0)
    throw ConfigError(name, deep.first, deep.second,
                      "nested deeper than " + std::to_string(max_nesting) + " levels; a config needs 3");
  try {
    return YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(name, e.mark.line + 1, e.mark.column + 1, "not valid YAML: " + e.msg);
  } catch (const YAML::Exception& e) {
    throw ConfigError(name, 0, 0, std::string("not valid YAML: ") + e.what());
  }
}

/// `guidance: {stages: [names], target: {altitude_km, flight_path_angle_deg,
/// speed_m_s}, cycle_s}`: the stages the law steers (the vehicle's last
/// ones, with no coast), the cutoff's target (speed default circular at
/// the altitude) and the law's update interval (default 1 s).
inline Guidance read_guidance(const Reader& rd, const YAML::Node& gd, Config& cfg) {
  rd.expect_map(gd, "guidance");
  rd.only_keys(gd, "guidance", {"stages", "target", "cycle_s"});
  const Missiond& m = cfg.mission();
  Guidance g;
  const YAML::Node st = rd.require(gd, "stages", "guidance");
  rd.expect_list(st, "guidance.stages");
  if (st.size() == 0) rd.fail(st, "'guidance.stages' lists no stage");
  std::string names;
  for (const Staged& s : m.vehicle.stages) names += (names.empty() ? "" : ", ") + s.name;
  for (std::size_t i = 0; i < st.size(); ++i) {
    const std::string key = "guidance.stages[" + std::to_string(i) + "]";
    const std::string name = rd.text(st[i], key);
    std::size_t k = 0;
    while (k < m.vehicle.stages.size() && m.vehicle.stages[k].name != name) ++k;
    if (k == m.vehicle.stages.size()) rd.fail(st[i], "'" + key + "' names no stage: '" + name + "' (stages: " + names + ")");
    g.stages.push_back(k);
  }
  try {
    check_guided_stages(m.vehicle, g);
  } catch (const std::invalid_argument& e) {
    rd.fail(st, std::string(e.what()) + " (stages: " + names + ")");
  }
  const YAML::Node tg = rd.require(gd, "target", "guidance");
  rd.expect_map(tg, "guidance.target");
  rd.only_keys(tg, "guidance.target", {"altitude_km", "flight_path_angle_deg", "speed_m_s", "inclination_deg"});
  if (tg["inclination_deg"])
    rd.fail(tg["inclination_deg"], "'guidance.target.inclination_deg' is not supported: the law steers in the plane "
                                   "of its first cycle (no yaw steering); leave it out");
  const double mu = m.constants.mu_m3_s2;
  g.target.radius_m = m.constants.earth_radius_m +
                      rd.positive(rd.require(tg, "altitude_km", "guidance.target"), "guidance.target.altitude_km",
                                  1e5, "km") * 1e3;
  if (const YAML::Node f = tg["flight_path_angle_deg"])
    g.target.flight_path_rad = rd.magnitude(f, "guidance.target.flight_path_angle_deg", 60.0, "deg") * units::rad_per_deg;
  g.target.speed_m_s = tg["speed_m_s"] ? rd.positive(tg["speed_m_s"], "guidance.target.speed_m_s", 2e4, "m/s")
                                       : std::sqrt(mu / g.target.radius_m);
  if (const YAML::Node c = gd["cycle_s"]) g.cycle_s = rd.positive(c, "guidance.cycle_s", 100.0, "s");
  const YAML::Mark mark = tg.Mark();
  cfg.guidance_line = mark.line + 1;
  cfg.guidance_column = mark.column + 1;
  return g;
}

/// `vehicle_dispersions: [{stage: name, thrust_pct, isp_pct,
/// pitch_misalignment_deg, yaw_misalignment_deg}, ...]`: each entry's terms
/// (at least one) are 1-sigma sources of the dispersion table; a stage's
/// term may be given once.
inline std::vector<VehicleDispersion> read_vehicle_dispersions(const Reader& rd, const YAML::Node& vd,
                                                               const Missiond& m) {
  rd.expect_list(vd, "vehicle_dispersions");
  std::vector<std::string> keys{"stage"};
  for (VehicleTerm t : vehicle_terms()) keys.push_back(vehicle_term_info(t).key);
  std::string names;
  for (const Staged& s : m.vehicle.stages) names += (names.empty() ? "" : ", ") + s.name;
  std::vector<VehicleDispersion> out;
  for (std::size_t i = 0; i < vd.size(); ++i) {
    const std::string where = "vehicle_dispersions[" + std::to_string(i) + "]";
    const YAML::Node e = vd[i];
    rd.expect_map(e, where);
    rd.only_keys(e, where, keys);
    const YAML::Node st = rd.require(e, "stage", where);
    const std::string name = rd.text(st, where + ".stage");
    std::size_t k = 0;
    while (k < m.vehicle.stages.size() && m.vehicle.stages[k].name != name) ++k;
    if (k == m.vehicle.stages.size()) rd.fail(st, "'" + where + ".stage' names no stage: '" + name + "' (stages: " + names + ")");
    const std::size_t before = out.size();
    for (VehicleTerm t : vehicle_terms()) {
      const VehicleTermInfo info = vehicle_term_info(t);
      const YAML::Node x = e[info.key];
      if (!x) continue;
      const std::string key = where + "." + info.key;
      for (const VehicleDispersion& d : out)
        if (d.stage == k && d.term == t) rd.fail(x, "'" + key + "': stage '" + name + "' has its " + info.key + " already");
      const double max = t == VehicleTerm::thrust || t == VehicleTerm::isp ? 50.0 : 10.0;
      out.push_back({k, t, rd.non_negative(x, key, max, info.unit) * info.si_per_unit});
    }
    if (out.size() == before)
      rd.fail(e, "'" + where + "' gives no dispersion (valid: thrust_pct, isp_pct, pitch_misalignment_deg, "
                 "yaw_misalignment_deg)");
  }
  return out;
}

/// One `targeting.free` entry: `stages[K].burn_s` or `.coast_s`,
/// `attitude_program[K].roll_deg_s` (pitch, yaw), `launch.azimuth_deg` or
/// `launch.elevation_deg`; K counts from 0 in file order. `program_at`
/// maps a segment's file index to its place in Mission::program.
inline FreeParameter free_parameter(const Reader& rd, const YAML::Node& n, const std::string& key, const Config& cfg,
                                    const std::vector<std::size_t>& program_at) {
  const std::string name = rd.text(n, key);
  FreeParameter p;
  p.name = name;
  const std::string valid = " (valid: stages[K].burn_s, stages[K].coast_s, attitude_program[K].roll_deg_s, "
                            "pitch_deg_s or yaw_deg_s, launch.azimuth_deg, launch.elevation_deg)";
  if (name == "launch.elevation_deg") {
    p.kind = FreeKind::elevation;
    return p;
  }
  if (name == "launch.azimuth_deg") {
    if (!cfg.mission().site)
      rd.fail(n, "'" + key + "' frees launch.azimuth_deg, but the launch has no site: give launch.latitude_deg, "
                 "longitude_deg and azimuth_deg");
    p.kind = FreeKind::azimuth;
    return p;
  }
  const std::size_t open = name.find('['), close = name.find("].");
  if (open == std::string::npos || close == std::string::npos || close <= open + 1)
    rd.fail(n, "'" + key + "' = '" + name + "' is not a parameter" + valid);
  const std::string list = name.substr(0, open), index = name.substr(open + 1, close - open - 1),
                    field = name.substr(close + 2);
  if (index.find_first_not_of("0123456789") != std::string::npos || index.size() > 6)
    rd.fail(n, "'" + key + "' = '" + name + "': the index must be a whole number from 0");
  const std::size_t k = std::stoul(index);
  if (list == "stages") {
    const std::size_t count = cfg.mission().vehicle.stages.size();
    if (k >= count)
      rd.fail(n, "'" + key + "' = '" + name + "': the config has " + std::to_string(count) + " stages (0 to " +
                     std::to_string(count - 1) + ")");
    if (field != "burn_s" && field != "coast_s") rd.fail(n, "'" + key + "' = '" + name + "' is not a parameter" + valid);
    p.kind = field == "burn_s" ? FreeKind::burn_s : FreeKind::coast_s;
    p.index = k;
    return p;
  }
  if (list == "attitude_program") {
    if (k >= program_at.size())
      rd.fail(n, "'" + key + "' = '" + name + "': the config has " + std::to_string(program_at.size()) +
                     " attitude_program segments" +
                     (program_at.empty() ? "" : " (0 to " + std::to_string(program_at.size() - 1) + ")"));
    if (field == "roll_deg_s") p.kind = FreeKind::roll_rate;
    else if (field == "pitch_deg_s") p.kind = FreeKind::pitch_rate;
    else if (field == "yaw_deg_s") p.kind = FreeKind::yaw_rate;
    else rd.fail(n, "'" + key + "' = '" + name + "' is not a parameter" + valid);
    p.index = program_at[k];
    return p;
  }
  rd.fail(n, "'" + key + "' = '" + name + "' is not a parameter" + valid);
}

/// `targeting: {orbit: {...}, free: [...], tolerance_m, tolerance_deg,
/// max_iterations}` (docs/config.md).
inline Targeting read_targeting(const Reader& rd, const YAML::Node& tg, const Config& cfg,
                                const std::vector<std::size_t>& program_at) {
  rd.expect_map(tg, "targeting");
  rd.only_keys(tg, "targeting", {"orbit", "free", "tolerance_m", "tolerance_deg", "max_iterations"});
  Targeting t;
  const YAML::Node orbit = rd.require(tg, "orbit", "targeting");
  rd.expect_map(orbit, "targeting.orbit");
  rd.only_keys(orbit, "targeting.orbit",
               {"circular_altitude_km", "perigee_altitude_km", "apogee_altitude_km", "inclination_deg"});
  const double max_km = 1e6;
  if (const YAML::Node c = orbit["circular_altitude_km"]) {
    for (const char* other : {"perigee_altitude_km", "apogee_altitude_km"})
      if (orbit[other])
        rd.fail(orbit[other], std::string("'targeting.orbit' gives circular_altitude_km and ") + other +
                                  ": give either circular_altitude_km or perigee_altitude_km and apogee_altitude_km");
    t.orbit.circular_altitude_m = rd.positive(c, "targeting.orbit.circular_altitude_km", max_km, "km") * 1e3;
  } else {
    if (!orbit["perigee_altitude_km"] && !orbit["apogee_altitude_km"])
      rd.fail(orbit, "'targeting.orbit' must give circular_altitude_km, or perigee_altitude_km and apogee_altitude_km");
    const YAML::Node pe = rd.require(orbit, "perigee_altitude_km", "targeting.orbit");
    const YAML::Node ap = rd.require(orbit, "apogee_altitude_km", "targeting.orbit");
    t.orbit.perigee_altitude_m = rd.positive(pe, "targeting.orbit.perigee_altitude_km", max_km, "km") * 1e3;
    t.orbit.apogee_altitude_m = rd.positive(ap, "targeting.orbit.apogee_altitude_km", max_km, "km") * 1e3;
    if (*t.orbit.apogee_altitude_m < *t.orbit.perigee_altitude_m)
      rd.fail(ap, "'targeting.orbit.apogee_altitude_km' (" + format_number(*t.orbit.apogee_altitude_m / 1e3) +
                      ") is below perigee_altitude_km (" + format_number(*t.orbit.perigee_altitude_m / 1e3) + ")");
  }
  if (const YAML::Node i = orbit["inclination_deg"]) {
    const double deg = rd.number(i, "targeting.orbit.inclination_deg");
    if (deg < 0 || deg > 180) rd.fail(i, "'targeting.orbit.inclination_deg' must lie in [0, 180], not " + format_number(deg));
    t.orbit.inclination_rad = deg * units::rad_per_deg;
  }
  const YAML::Node free = rd.require(tg, "free", "targeting");
  rd.expect_list(free, "targeting.free");
  for (std::size_t i = 0; i < free.size(); ++i) {
    const std::string key = "targeting.free[" + std::to_string(i) + "]";
    const FreeParameter p = free_parameter(rd, free[i], key, cfg, program_at);
    for (const FreeParameter& q : t.free)
      if (q.name == p.name) rd.fail(free[i], "'" + key + "': " + p.name + " is listed twice");
    t.free.push_back(p);
  }
  if (t.free.size() < t.orbit.condition_count())
    rd.fail(free, "'targeting.free' lists " + std::to_string(t.free.size()) + " parameters; the orbit is " +
                      std::to_string(t.orbit.condition_count()) + " conditions (a circular orbit: a, ex, ey; or "
                      "perigee and apogee; and the inclination) and needs at least as many");
  if (tg["tolerance_m"]) t.tolerance_m = rd.positive(tg["tolerance_m"], "targeting.tolerance_m", 1e5, "m");
  if (tg["tolerance_deg"]) t.tolerance_deg = rd.positive(tg["tolerance_deg"], "targeting.tolerance_deg", 1.0, "deg");
  if (const YAML::Node mi = tg["max_iterations"]) {
    const double x = rd.positive(mi, "targeting.max_iterations", 1000.0);
    if (x != std::floor(x)) rd.fail(mi, "'targeting.max_iterations' must be a whole number, not " + format_number(x));
    t.max_iterations = int(x);
  }
  return t;
}

/// Other units a coefficient may be given in, beside its base key: the
/// key, its unit and the factor to the base unit.
struct UnitVariant {
  Coefficient coefficient;
  const char* key;
  const char* unit;
  double base_per_unit;
};
inline const std::vector<UnitVariant>& unit_variants() {
  constexpr double rad_per_arcsec = units::rad_per_deg / 3600.0;
  static const std::vector<UnitVariant> table = {
      {Coefficient::gyro_scale_factor, "scale_factor_ppm", "ppm", 1e-6},
      {Coefficient::gyro_misalignment, "misalignment_mrad", "mrad", 1e-3},
      {Coefficient::gyro_misalignment, "misalignment_urad", "urad", 1e-6},
      {Coefficient::gyro_misalignment, "misalignment_arcsec", "arcsec", rad_per_arcsec},
      {Coefficient::bias, "bias_mg", "mg", 1e-3},
      {Coefficient::bias, "bias_ug", "ug", 1e-6},
      {Coefficient::accel_scale_factor, "scale_factor_ppm", "ppm", 1e-6},
      {Coefficient::accel_misalignment, "misalignment_mrad", "mrad", 1e-3},
      {Coefficient::accel_misalignment, "misalignment_urad", "urad", 1e-6},
      {Coefficient::accel_misalignment, "misalignment_arcsec", "arcsec", rad_per_arcsec},
      // 1 ug/sqrt(Hz) = 9.80665e-6 m/s^2/sqrt(Hz) = 9.80665e-6 x 60 m/s/sqrt(h)
      {Coefficient::vrw, "vrw_ug_rt_hz", "ug/sqrt(Hz)", 9.80665e-6 * 60.0},
  };
  return table;
}

/// `instruments`: a map, or the path (relative to the config) of a YAML
/// file that holds the map; each coefficient in its base unit or one of
/// unit_variants(), not in two.
inline void read_instruments(const Reader& config_reader, const YAML::Node& node, Config& cfg) {
  YAML::Node ins = node;
  std::optional<Reader> file_reader;
  if (node.IsScalar()) {
    const std::string path = resolve_path(cfg, config_reader.text(node, "instruments"));
    ins = load_yaml(read_text_file(path, max_config_bytes, {"instruments file", "; an instruments file is a few kB", "YAML"}),
                    path);
    if (!ins || ins.IsNull()) throw ConfigError(path, 0, 0, "the file is empty; expected the instruments map (gyro, accelerometer)");
    file_reader.emplace(path);
  }
  const Reader& rd = file_reader ? *file_reader : config_reader;
  rd.expect_map(ins, "instruments");
  rd.only_keys(ins, "instruments", {"gyro", "accelerometer", info(Coefficient::misalignment).key});
  if (const YAML::Node v = ins[info(Coefficient::misalignment).key])
    cfg.instruments[Coefficient::misalignment] =
        rd.axes(v, std::string("instruments.") + info(Coefficient::misalignment).key,
                coefficient_limit(Coefficient::misalignment), info(Coefficient::misalignment).unit);
  for (const char* group : {"gyro", "accelerometer"}) {
    const YAML::Node g = ins[group];
    if (!g) continue;
    const std::string where = std::string("instruments.") + group;
    rd.expect_map(g, where);
    std::vector<std::string> keys;
    for (Coefficient c : all_coefficients())
      if (std::string(group_name(info(c).group)) == group) {
        keys.push_back(info(c).key);
        for (const UnitVariant& u : unit_variants())
          if (u.coefficient == c) keys.push_back(u.key);
      }
    keys.push_back("bias_correlation_s");
    rd.only_keys(g, where, keys);
    const Coefficient markov = std::string(group) == "gyro" ? Coefficient::gyro_bias_instability
                                                             : Coefficient::accel_bias_instability;
    for (Coefficient c : all_coefficients()) {
      if (std::string(group_name(info(c).group)) != group) continue;
      // The base key and every variant given for this coefficient.
      std::vector<UnitVariant> given;
      if (g[info(c).key]) given.push_back({c, info(c).key, info(c).unit, 1.0});
      for (const UnitVariant& u : unit_variants())
        if (u.coefficient == c && g[u.key]) given.push_back(u);
      if (given.empty()) continue;
      if (given.size() > 1)
        rd.fail(g[given[1].key], "'" + where + "." + given[1].key + "' and '" + where + "." + given[0].key +
                                     "' give the same term (" + group + " " + info(c).name +
                                     ") in two units: keep one");
      const UnitVariant& u = given.front();
      const YAML::Node v = g[u.key];
      const std::string key = where + "." + u.key;
      const double max = coefficient_limit(c) / u.base_per_unit;
      if (info(c).shape == Shape::matrix) {
        cfg.instruments.matrix(c) = u.base_per_unit * rd.matrix3(v, key, max, u.unit, c != Coefficient::g_sensitivity);
        continue;
      }
      cfg.instruments[c] = u.base_per_unit * rd.axes(v, key, max, u.unit);
      if (is_random(c))
        for (std::size_t i = 0; i < 3; ++i)
          if (cfg.instruments[c](Eigen::Index(i)) < 0)
            rd.fail(v[i], "'" + key + "[" + std::to_string(i) + "]' must be non-negative: it is " +
                              (info(c).kind == Kind::gauss_markov ? "a standard deviation" : "the root of a PSD") +
                              ", not " + format_number(v[i].as<double>()));
    }
    // A Gauss-Markov bias needs its correlation time, and only it uses one.
    const std::string markov_key = where + "." + info(markov).key, tau_key = where + ".bias_correlation_s";
    if (g[info(markov).key] && !g["bias_correlation_s"])
      rd.fail(g[info(markov).key], "'" + markov_key + "' needs '" + tau_key +
                                       "', the correlation time of each axis's Gauss-Markov bias (s)");
    if (const YAML::Node tau = g["bias_correlation_s"]) {
      if (!g[info(markov).key])
        rd.fail(tau, "'" + tau_key + "' is the correlation time of '" + markov_key + "', which is not given");
      const Vector3d t = rd.axes(tau, tau_key, 1e9, "s");
      for (std::size_t i = 0; i < 3; ++i)
        if (!(t(Eigen::Index(i)) > 0))
          rd.fail(tau[i], "'" + tau_key + "[" + std::to_string(i) + "]' must be positive, not " +
                              format_number(t(Eigen::Index(i))));
      cfg.instruments.tau(markov) = t;
    }
  }
}
}  // namespace detail

namespace detail {

/// `constants:` (docs/config.md), SI.
inline Constantsd read_constants(const Reader& rd, const YAML::Node& c) {
  Constantsd k;
  rd.expect_map(c, "constants");
  rd.only_keys(c, "constants", {"mu_m3_s2", "earth_radius_m", "g0_m_s2", "j2", "earth_rate_rad_s"});
  if (c["earth_rate_rad_s"]) k.earth_rate_rad_s = rd.magnitude(c["earth_rate_rad_s"], "constants.earth_rate_rad_s", 1e-2, "rad/s");
  if (c["j2"]) k.j2 = rd.magnitude(c["j2"], "constants.j2", 1.0, "");
  if (c["mu_m3_s2"]) k.mu_m3_s2 = rd.positive(c["mu_m3_s2"], "constants.mu_m3_s2", 1e22, "m^3/s^2");
  if (c["earth_radius_m"])
    k.earth_radius_m = rd.positive(c["earth_radius_m"], "constants.earth_radius_m", 1e9, "m");
  if (c["g0_m_s2"]) k.g0_m_s2 = rd.positive(c["g0_m_s2"], "constants.g0_m_s2", 1e3, "m/s^2");
  return k;
}

/// `integration:` (docs/config.md).
inline Integration read_integration(const Reader& rd, const YAML::Node& in) {
  Integration integration;
  rd.expect_map(in, "integration");
  rd.only_keys(in, "integration", {"method", "step_s", "sources", "monte_carlo", "rtol", "atol"});
  if (const YAML::Node m = in["method"]) {
    integration.method = rd.text(m, "integration.method");
    if (integration.method != "rk4" && integration.method != "cvode")
      rd.fail(m, "unknown integration.method '" + integration.method + "' (valid: rk4, cvode)");
    integration.method_line = line_of(m);
    integration.method_column = column_of(m);
  }
  if (in["step_s"]) integration.step_s = rd.positive(in["step_s"], "integration.step_s", 100.0, "s");
  if (const YAML::Node m = in["sources"]) {
    const std::string v = rd.text(m, "integration.sources");
    if (v != "transition" && v != "direct")
      rd.fail(m, "unknown integration.sources '" + v + "' (valid: transition, direct)");
    integration.sources = v == "direct" ? SourceMethod::direct : SourceMethod::transition;
  }
  if (const YAML::Node m = in["monte_carlo"]) {
    const std::string v = rd.text(m, "integration.monte_carlo");
    if (v != "double" && v != "single")
      rd.fail(m, "unknown integration.monte_carlo '" + v + "' (valid: double, single)");
    integration.monte_carlo = v == "single" ? SampleArithmetic::single_difference : SampleArithmetic::double_precision;
    integration.monte_carlo_line = line_of(m);
    integration.monte_carlo_column = column_of(m);
  }
  if (in["rtol"]) integration.rtol = rd.positive(in["rtol"], "integration.rtol", 1e-2);
  if (in["atol"]) integration.atol = rd.positive(in["atol"], "integration.atol", 1.0);
  return integration;
}

/// `launch:` of the built-in vehicle: gravity, site, elevation.
inline void read_launch(const Reader& rd, const YAML::Node& launch, Missiond& mission) {
  rd.expect_map(launch, "launch");
  rd.only_keys(launch, "launch",
               {"elevation_deg", "gravity", "latitude_deg", "longitude_deg", "azimuth_deg", "earth_rotation"});
  if (launch["gravity"]) mission.gravity = gravity_model(rd, launch["gravity"], "launch.gravity");
  if (launch["latitude_deg"] || launch["longitude_deg"] || launch["azimuth_deg"] || launch["earth_rotation"]) {
    LaunchSite<double> site;
    const auto angle = [&](const char* key, double lo, double hi) {
      const YAML::Node n = launch[key];
      const double deg = rd.number(n, std::string("launch.") + key);
      if (deg < lo || deg > hi)
        rd.fail(n, "'launch." + std::string(key) + "' must lie in [" + format_number(lo) + ", " + format_number(hi) +
                       "] degrees, not " + format_number(deg));
      return deg * units::rad_per_deg;
    };
    if (launch["latitude_deg"]) site.latitude_rad = angle("latitude_deg", -90.0, 90.0);
    if (launch["longitude_deg"]) site.longitude_rad = angle("longitude_deg", -360.0, 360.0);
    if (launch["azimuth_deg"]) site.azimuth_rad = angle("azimuth_deg", -360.0, 360.0);
    if (const YAML::Node r = launch["earth_rotation"]) {
      const std::string v = rd.text(r, "launch.earth_rotation");
      if (v != "true" && v != "false")
        rd.fail(r, "'launch.earth_rotation' must be true or false, not '" + v + "'");
      site.earth_rotation = v == "true";
    }
    mission.site = site;
  }
  const YAML::Node el = rd.require(launch, "elevation_deg", "launch");
  const double deg = rd.number(el, "launch.elevation_deg");
  if (!(deg > 0 && deg < 180))
    rd.fail(el, "'launch.elevation_deg' must lie in (0, 180) degrees above the launch horizontal, not " +
                    format_number(deg));
  mission.elevation_rad = deg * units::rad_per_deg;
}

/// `stages:` of the built-in vehicle, each burn end and coast end noted as
/// an event key.
inline void read_stages(const Reader& rd, const YAML::Node& stages, Missiond& mission, Config& cfg) {
  rd.expect_list(stages, "stages");
  if (stages.size() == 0) rd.fail(stages, "'stages' must list at least one stage");
  double t = 0;
  for (std::size_t i = 0; i < stages.size(); ++i) {
    const YAML::Node s = stages[i];
    const std::string where = "stages[" + std::to_string(i) + "]";
    rd.expect_map(s, where);
    rd.only_keys(s, where, {"name", "total_mass_t", "burnout_mass_t", "thrust_tf", "isp_s", "burn_s", "coast_s"});
    Staged st;
    st.name = s["name"] ? rd.text(s["name"], where + ".name") : std::to_string(i + 1);
    st.total_mass_t = rd.positive(rd.require(s, "total_mass_t", where), where + ".total_mass_t", 1e4, "t");
    const YAML::Node bo = rd.require(s, "burnout_mass_t", where);
    st.burnout_mass_t = rd.positive(bo, where + ".burnout_mass_t", 1e4, "t");
    if (st.burnout_mass_t >= st.total_mass_t)
      rd.fail(bo, "'" + where + ".burnout_mass_t' (" + format_number(st.burnout_mass_t) +
                      " t) must be less than total_mass_t (" + format_number(st.total_mass_t) + " t)");
    const YAML::Node thrust = rd.require(s, "thrust_tf", where);
    st.thrust_tf = rd.positive(thrust, where + ".thrust_tf", 1e5, "tf");
    const YAML::Node isp = rd.require(s, "isp_s", where);
    st.isp_s = rd.positive(isp, where + ".isp_s", 1e5, "s");
    const YAML::Node burn = rd.require(s, "burn_s", where);
    st.burn_s = rd.positive(burn, where + ".burn_s", 1e6, "s");
    if (s["coast_s"]) st.coast_s = rd.non_negative(s["coast_s"], where + ".coast_s", 1e6, "s");

    if (i == 0 && st.thrust_tf <= st.total_mass_t)
      rd.fail(thrust, "'" + where + ".thrust_tf' (" + format_number(st.thrust_tf) +
                          " tf) cannot lift the stage's " + format_number(st.total_mass_t) +
                          " t at launch (thrust-to-weight must exceed 1)");
    const double propellant = st.total_mass_t - st.burnout_mass_t;
    const double from_isp = st.propellant_from_isp_t();
    const double mismatch = std::abs(from_isp - propellant) / propellant;
    if (mismatch > 0.02) {
      std::ostringstream w;
      w.precision(4);
      w << rd.position(isp) << "warning: '" << where << ".isp_s': thrust x burn / isp gives "
        << from_isp << " t of propellant, the masses give " << propellant << " t ("
        << 100 * mismatch << " % apart); the masses are used";
      cfg.warnings.push_back({w.str()});
    }
    cfg.event_keys.push_back({t + st.burn_s, line_of(burn), column_of(burn), where + ".burn_s"});
    t += st.burn_s;
    if (st.coast_s > 0) {
      const YAML::Node c = s["coast_s"];
      cfg.event_keys.push_back({t + st.coast_s, line_of(c), column_of(c), where + ".coast_s"});
    }
    t += st.coast_s;
    mission.vehicle.stages.push_back(st);
  }
}

/// `attitude_program:`, sorted by start time into mission.program. Returns
/// each segment's place in the program, by its file index.
inline std::vector<std::size_t> read_program(const Reader& rd, const YAML::Node& prog, Missiond& mission, Config& cfg) {
  const double end_s = mission.vehicle.injection_time_s();
  rd.expect_list(prog, "attitude_program");
  std::vector<std::pair<RateSegment<double>, YAML::Node>> segs;
  for (std::size_t i = 0; i < prog.size(); ++i) {
    const YAML::Node s = prog[i];
    const std::string where = "attitude_program[" + std::to_string(i) + "]";
    rd.expect_map(s, where);
    rd.only_keys(s, where, {"from_s", "to_s", "roll_deg_s", "pitch_deg_s", "yaw_deg_s"});
    RateSegment<double> seg;
    const YAML::Node from = rd.require(s, "from_s", where);
    const YAML::Node to = rd.require(s, "to_s", where);
    seg.from_s = rd.non_negative(from, where + ".from_s", 1e7, "s");
    seg.to_s = rd.number(to, where + ".to_s");
    if (!(seg.to_s > seg.from_s))
      rd.fail(to, "'" + where + ".to_s' (" + format_number(seg.to_s) +
                      " s) must be later than from_s (" + format_number(seg.from_s) + " s)");
    if (seg.to_s > end_s * (1 + 1e-12))
      rd.fail(to, "'" + where + ".to_s' (" + format_number(seg.to_s) +
                      " s) extends past injection at " + format_number(end_s) + " s");
    const char* names[3] = {"roll_deg_s", "pitch_deg_s", "yaw_deg_s"};
    for (int a = 0; a < 3; ++a)
      if (s[names[a]])
        seg.w_b(a) = rd.magnitude(s[names[a]], where + "." + names[a], 360.0, "deg/s") * units::rad_per_deg;
    cfg.event_keys.push_back({seg.from_s, line_of(from), column_of(from), where + ".from_s"});
    cfg.event_keys.push_back({seg.to_s, line_of(to), column_of(to), where + ".to_s"});
    segs.push_back({seg, s});
  }
  std::vector<std::size_t> order(segs.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return segs[a].first.from_s < segs[b].first.from_s;
  });
  for (std::size_t j = 1; j < order.size(); ++j) {
    const auto& prev = segs[order[j - 1]];
    const auto& cur = segs[order[j]];
    if (cur.first.from_s < prev.first.to_s)
      rd.fail(cur.second, "attitude_program[" + std::to_string(order[j]) + "] [" +
                              format_number(cur.first.from_s) + ", " + format_number(cur.first.to_s) +
                              ") s overlaps attitude_program[" + std::to_string(order[j - 1]) + "] [" +
                              format_number(prev.first.from_s) + ", " + format_number(prev.first.to_s) + ") s");
  }
  for (std::size_t j : order) mission.program.segments.push_back(segs[j].first);
  std::vector<std::size_t> program_at(order.size());
  for (std::size_t j = 0; j < order.size(); ++j) program_at[order[j]] = j;
  return program_at;
}

/// `requirements:`: each tolerance in SI into cfg.requirements, and `on`.
inline void read_requirements(const Reader& rd, const YAML::Node& req, Config& cfg) {
  rd.expect_map(req, "requirements");
  std::vector<std::string> names{"on"};
  for (const ColumnInfo& c : columns()) names.push_back(c.name);
  rd.only_keys(req, "requirements", names);
  cfg.requirements_line = line_of(req);
  cfg.requirements_column = column_of(req);
  if (const YAML::Node on = req["on"]) {
    const std::string v = rd.text(on, "requirements.on");
    if (v == "navigation") cfg.requirements_on = RequirementBasis::navigation;
    else if (v == "dispersion") cfg.requirements_on = RequirementBasis::dispersion;
    else rd.fail(on, "unknown requirements.on '" + v + "' (valid: dispersion, the true state's; navigation, the "
                     "navigation error's)");
  }
  std::vector<Tolerance>& requirements = cfg.requirements;
  for (std::size_t c = 0; c < columns().size(); ++c)
    if (const YAML::Node v = req[columns()[c].name])
      requirements.push_back(
          {c, rd.positive(v, std::string("requirements.") + columns()[c].name, 1e12) * columns()[c].si_per_unit});
  if (requirements.empty()) rd.fail(req, "'requirements' must give at least one tolerance");
}
/// A schedule of `aiding.<sensor>` (interval_s, windows) inside the flight
/// [t0, tf].
inline MeasurementSchedule read_schedule(const Reader& rd, const YAML::Node& in, const std::string& where, double t0,
                                         double tf) {
  MeasurementSchedule s;
  s.interval_s = rd.positive(rd.require(in, "interval_s", where), where + ".interval_s", 1e6, "s");
  const YAML::Node ws = in["windows"];
  if (!ws) return s;
  const std::string key = where + ".windows";
  rd.expect_list(ws, key);
  if (ws.size() == 0) rd.fail(ws, "'" + key + "' is empty; leave it out for the whole flight");
  for (std::size_t i = 0; i < ws.size(); ++i) {
    const std::string k = key + "[" + std::to_string(i) + "]";
    const YAML::Node w = ws[i];
    if (!w.IsSequence() || w.size() != 2) rd.fail(w, "'" + k + "' must be [begin_s, end_s]");
    const double a = rd.number(w[0], k + "[0]"), b = rd.number(w[1], k + "[1]");
    if (!(b > a)) rd.fail(w, "'" + k + "' runs backwards or is empty: " + format_number(a) + " to " + format_number(b) + " s");
    if (a < t0 || b > tf)
      rd.fail(w, "'" + k + "' (" + format_number(a) + " to " + format_number(b) + " s) is outside the flight, " +
                     format_number(t0) + " to " + format_number(tf) + " s");
    if (!s.windows.empty() && a <= s.windows.back()[1])
      rd.fail(w, "'" + k + "' overlaps or precedes " + key + "[" + std::to_string(i - 1) +
                     "]: windows must be disjoint and in increasing time");
    s.windows.push_back({a, b});
  }
  return s;
}

/// `aiding:` (docs/config.md), for the flight [t0, tf] and the configured
/// instruments (what `estimate` may name).
inline Aiding read_aiding(const Reader& rd, const YAML::Node& in, double t0, double tf, const InstrumentErrorsd& ins) {
  Aiding a;
  rd.expect_map(in, "aiding");
  rd.only_keys(in, "aiding", {"gnss", "star_tracker", "estimate"});
  a.line = line_of(in);
  a.column = column_of(in);
  if (const YAML::Node g = in["gnss"]) {
    rd.expect_map(g, "aiding.gnss");
    rd.only_keys(g, "aiding.gnss", {"position_sigma_m", "velocity_sigma_m_s", "interval_s", "windows"});
    GnssAiding gnss;
    gnss.position_sigma_m =
        rd.positive(rd.require(g, "position_sigma_m", "aiding.gnss"), "aiding.gnss.position_sigma_m", 1e9, "m");
    if (const YAML::Node v = g["velocity_sigma_m_s"])
      gnss.velocity_sigma_m_s = rd.positive(v, "aiding.gnss.velocity_sigma_m_s", 1e6, "m/s");
    gnss.schedule = read_schedule(rd, g, "aiding.gnss", t0, tf);
    a.gnss = gnss;
  }
  if (const YAML::Node st = in["star_tracker"]) {
    rd.expect_map(st, "aiding.star_tracker");
    rd.only_keys(st, "aiding.star_tracker", {"sigma_arcsec", "interval_s", "windows"});
    StarTrackerAiding tracker;
    const YAML::Node sig = rd.require(st, "sigma_arcsec", "aiding.star_tracker");
    const Vector3d arcsec = rd.axes(sig, "aiding.star_tracker.sigma_arcsec", 1e6, "arcsec");
    for (int i = 0; i < 3; ++i)
      if (!(arcsec(i) > 0))
        rd.fail(sig[std::size_t(i)], "'aiding.star_tracker.sigma_arcsec[" + std::to_string(i) + "]' must be positive, not " +
                                          format_number(arcsec(i)));
    tracker.sigma_rad = arcsec * (units::rad_per_deg / 3600.0);
    tracker.schedule = read_schedule(rd, st, "aiding.star_tracker", t0, tf);
    a.star_tracker = tracker;
  }
  if (const YAML::Node es = in["estimate"]) {
    rd.expect_list(es, "aiding.estimate");
    for (std::size_t i = 0; i < es.size(); ++i) {
      const std::string name = rd.text(es[i], "aiding.estimate[" + std::to_string(i) + "]");
      const std::optional<Coefficient> c = estimate_coefficient(name);
      if (!c) {
        std::string valid;
        for (Coefficient k : all_coefficients())
          if (!is_random(k)) valid += (valid.empty() ? "" : ", ") + estimate_name(k);
        rd.fail(es[i], "'" + name + "' in aiding.estimate is not a deterministic instrument term (valid: " + valid +
                           "; gyro.drift, gyro.g_drift, gyro.g2_drift for e0, e1, e2; random terms are states anyway)");
      }
      if (!ins.configured(*c))
        rd.fail(es[i], "'" + name + "' in aiding.estimate is not configured in 'instruments' (its values are all 0)");
      if (std::find(a.estimate.begin(), a.estimate.end(), *c) != a.estimate.end())
        rd.fail(es[i], "'" + name + "' is named twice in aiding.estimate");
      a.estimate.push_back(*c);
    }
  }
  if (!a.any()) rd.fail(in, "'aiding' needs a sensor: gnss or star_tracker");
  return a;
}
}  // namespace detail

STRAPDOWN_IO_INLINE Config parse_config(const std::string& yaml_text, const std::string& name,
                                        const std::string& base_dir) {
  detail::Reader rd(name);
  Config cfg;
  cfg.path = name;
  cfg.base_dir = base_dir;
  const YAML::Node root = detail::load_yaml(yaml_text, name);
  if (!root || root.IsNull()) throw ConfigError(name, 0, 0, "the file is empty; expected a YAML map (see configs/nominal.yaml)");
  if (!root.IsMap()) rd.fail(root, "the document must be a map of sections (title, launch, stages, ...)");
  rd.only_keys(root, "top level",
               {"title", "constants", "launch", "integration", "stages", "attitude_program", "instruments",
                "requirements", "trajectory", "targeting", "aiding", "guidance", "vehicle_dispersions"});

  if (root["title"]) cfg.title = rd.text(root["title"], "title");
  Missiond mission;
  if (const YAML::Node c = root["constants"]) mission.constants = detail::read_constants(rd, c);
  if (const YAML::Node in = root["integration"]) cfg.integration = detail::read_integration(rd, in);

  if (const YAML::Node tr = root["trajectory"]) {
    if (root["guidance"])
      rd.fail(root["guidance"], "'guidance' steers the built-in vehicle; an imported trajectory (a config with "
                                "'trajectory') has no vehicle to steer");
    for (const char* vehicle_key : {"launch", "stages", "attitude_program", "targeting", "vehicle_dispersions"})
      if (root[vehicle_key])
        rd.fail(root[vehicle_key], std::string("'") + vehicle_key +
                                       "' describes the built-in vehicle; a config with 'trajectory' flies the "
                                       "imported nominal and must not have it");
    cfg.nominal = std::move(mission);  // read_trajectory takes the constants from it
    detail::read_trajectory(rd, tr, cfg);
  } else {
    detail::read_launch(rd, rd.require(root, "launch", "top level"), mission);
    detail::read_stages(rd, rd.require(root, "stages", "top level"), mission, cfg);
    std::vector<std::size_t> program_at;  // attitude_program's file index -> Mission::program's
    if (const YAML::Node prog = root["attitude_program"]) program_at = detail::read_program(rd, prog, mission, cfg);
    cfg.nominal = std::move(mission);
    if (const YAML::Node tg = root["targeting"]) cfg.targeting = detail::read_targeting(rd, tg, cfg, program_at);
    if (const YAML::Node gd = root["guidance"]) {
      if (cfg.targeting)
        rd.fail(gd, "'guidance' and 'targeting' both shape the nominal; give one (guidance steers in closed loop, "
                    "targeting solves the open-loop program)");
      cfg.guidance = detail::read_guidance(rd, gd, cfg);
    }
    if (const YAML::Node vd = root["vehicle_dispersions"]) {
      cfg.vehicle_dispersions = detail::read_vehicle_dispersions(rd, vd, cfg.mission());
      cfg.vehicle_dispersions_line = vd.Mark().line + 1;
      cfg.vehicle_dispersions_column = vd.Mark().column + 1;
    }
  }

  if (const YAML::Node ins = root["instruments"]) detail::read_instruments(rd, ins, cfg);
  // The file's units (instrument_errors.hpp: CoefficientInfo::unit) to SI.
  cfg.instruments = from_config_units(cfg.instruments, cfg.constants().g0_m_s2);
  if (const YAML::Node req = root["requirements"]) detail::read_requirements(rd, req, cfg);
  if (const YAML::Node aid = root["aiding"])
    cfg.aiding = detail::read_aiding(rd, aid, cfg.start_time_s(), cfg.injection_time_s(), cfg.instruments);

  check_events(cfg);
  if (cfg.integration.method == "rk4") check_step(cfg, cfg.integration.step_s);
  check_monte_carlo_arithmetic(cfg, cfg.integration.step_s);
  return cfg;
}

STRAPDOWN_IO_INLINE Config parse_config(const std::string& yaml_text, const std::string& name) {
  return parse_config(yaml_text, name, std::filesystem::path(name).parent_path().string());
}

STRAPDOWN_IO_INLINE Config with_instruments(Config cfg, const std::string& yaml_text, const std::string& name,
                                            const std::string& base_dir) {
  const YAML::Node node = detail::load_yaml(yaml_text, name);
  if (!node || node.IsNull()) throw ConfigError(name, 0, 0, "empty; expected the instruments map (gyro, accelerometer)");
  Config in;  // the reader's context: the name, the folder, the constants
  in.path = name;
  in.base_dir = base_dir;
  in.nominal = cfg.nominal;
  detail::read_instruments(detail::Reader(name), node, in);
  cfg.instruments = from_config_units(in.instruments, cfg.constants().g0_m_s2);
  return cfg;
}

STRAPDOWN_IO_INLINE Config with_trajectory(Config cfg, TrajectoryFile f, const std::string& name, GravityModel model,
                                           double end_s, double max_force_error, int g_sensitive_axis) {
  cfg.targeting.reset();
  cfg.guidance.reset();
  cfg.guided.reset();
  cfg.vehicle_dispersions.clear();
  cfg.event_keys.clear();
  cfg.trajectory_path = name;
  cfg.attitude_path.clear();
  cfg.trajectory_velocity_derived = false;
  cfg.trajectory_line = cfg.trajectory_column = 0;
  detail::install_trajectory(cfg, std::move(f), model, end_s, max_force_error);
  std::get<SampledTrajectoryd>(cfg.nominal).g_sensitive_axis = g_sensitive_axis;
  // The aiding windows, read against the config's own flight, against this one.
  const double t0 = cfg.trajectory()->samples().front().t_s, tf = cfg.injection_time_s();
  const auto check = [&](const MeasurementSchedule& s, const char* sensor) {
    for (std::size_t i = 0; i < s.windows.size(); ++i)
      if (s.windows[i][0] < t0 || s.windows[i][1] > tf)
        throw ConfigError(cfg.path, cfg.aiding.line, cfg.aiding.column,
                          std::string("aiding.") + sensor + ".windows[" + std::to_string(i) + "] (" +
                              format_number(s.windows[i][0]) + " to " + format_number(s.windows[i][1]) +
                              " s) is outside the flight of " + name + ", " + format_number(t0) + " to " +
                              format_number(tf) + " s");
  };
  if (cfg.aiding.gnss) check(cfg.aiding.gnss->schedule, "gnss");
  if (cfg.aiding.star_tracker) check(cfg.aiding.star_tracker->schedule, "star_tracker");
  return cfg;
}

STRAPDOWN_IO_INLINE Config load_config(const std::string& path) {
  return parse_config(read_text_file(path, max_config_bytes, {"config file", "; a config is a few kB", "YAML"}), path);
}
#endif  // STRAPDOWN_IO_DEFINED

}  // namespace strapdown::io
