#pragma once
/// @file io/config.hpp
/// The configuration of docs/config.md as data (Config), and the reader
/// that builds it from YAML with errors that name the file, line, column
/// and key. The reader is compiled into strapdown::io (src/io/config*.cpp);
/// this header needs neither yaml-cpp nor the readers behind it.

#include "strapdown/analysis/aiding.hpp"
#include "strapdown/analysis/requirements.hpp"
#include "strapdown/analysis/target.hpp"
#include "strapdown/instruments/instrument_errors.hpp"
#include "strapdown/io/trajectory_csv.hpp"
#include "strapdown/nominal/guidance_law.hpp"
#include "strapdown/nominal/mission.hpp"
#include "strapdown/nominal/sampled.hpp"
#include "strapdown/nominal/vehicle_dispersion.hpp"
#include "strapdown/propagation/timeline.hpp"

#include <cstddef>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace strapdown {
struct GuidedNominal;  // analysis/guidance.hpp: the guided nominal once flown
}  // namespace strapdown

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
  /// `aiding:` (analysis/aiding.hpp): the sensors the filter takes in,
  /// and the instrument terms it estimates (none: flown unaided).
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

/// Checks that `config`'s flight at the RK4 step `step_s` is a sensible
/// number of steps.
/// @param config a config as parse_config returns it
/// @param step_s the RK4 step, s
/// @throws ConfigError for a step that is not a positive number, or a
/// flight of more than max_rk4_steps steps (at the trajectory's or the last
/// event's key)
void check_step(const Config& config, double step_s);

/// Most memory the single-precision Monte Carlo's record of the truth
/// (TruthTrack) may take, bytes.
constexpr double max_truth_track_bytes = 2.0 * 1024 * 1024 * 1024;

/// Checks that `integration.monte_carlo: single` can serve `config` at the
/// RK4 step `step_s`: point-mass gravity, and a record of the truth within
/// max_truth_track_bytes. Nothing to check for `double`.
/// @throws ConfigError at `integration.monte_carlo` otherwise
void check_monte_carlo_arithmetic(const Config& config, double step_s);

/// Checks that no two event times of the built-in vehicle are closer than
/// min_event_separation_s without being the same event. (Events need not
/// fall on the step grid: a step that would cross one is shortened to end
/// on it.)
/// @throws ConfigError at the later of the two keys otherwise
void check_events(const Config& config);

/// Deepest flow nesting ([ and {) a config may use. A config needs 3; the
/// cap keeps a hostile file from driving the parser's recursion.
constexpr int max_nesting = 32;

/// The gravity model a config names.
/// @param name point_mass or j2
/// @return the model, or none for another name
std::optional<GravityModel> gravity_model_named(const std::string& name);

/// The g-sensitive axis a config names.
/// @param name own, x, y or z
/// @return own_axis, 0, 1 or 2, or none for another name
std::optional<int> g_sensitive_axis_named(const std::string& name);

/// Parses a configuration from YAML text.
/// @param yaml_text the document (at most max_config_bytes)
/// @param name what messages call it (the file's name)
/// @param base_dir the folder relative file names in it resolve against
/// @return the config, in SI, with its warnings (Config::warnings)
/// @throws ConfigError at the file, line, column and key of the first
/// problem; InputError from the files it names
Config parse_config(const std::string& yaml_text, const std::string& name, const std::string& base_dir);

/// parse_config(yaml_text, name, the folder of `name`).
Config parse_config(const std::string& yaml_text, const std::string& name);

/// `cfg` with its instruments replaced. The nominal, integration and
/// requirements stay.
/// @param yaml_text the map of a config's `instruments` section, in the
/// config's units, or the name of a YAML file that holds it
/// @param name what messages call it
/// @param base_dir the folder that a file name in `yaml_text` resolves against
/// @throws ConfigError at the instruments' key
Config with_instruments(Config cfg, const std::string& yaml_text, const std::string& name,
                        const std::string& base_dir);

/// `cfg` flying the trajectory of `f` instead of its own nominal: the
/// built-in vehicle, its events, its targeting, guidance and vehicle
/// dispersions go; the constants, instruments, integration and
/// requirements stay.
/// @param f samples read from `name`, with the line of each for messages
/// @param model the gravity the samples are flown in
/// @param end_s injection, s (NaN: the last sample)
/// @param max_force_error the most uncertainty of a derived specific force, m/s^2
/// @param g_sensitive_axis as the config's trajectory.g_sensitive_axis
/// (own_axis, or 0, 1, 2 for x, y, z)
/// @throws ConfigError at the file's line for samples that cannot be
/// flown, and at `aiding` for a window of it outside the new flight;
/// OptionError("end_s") or OptionError("max_force_error_m_s2") for those
/// settings
Config with_trajectory(Config cfg, TrajectoryFile f, const std::string& name, GravityModel model,
                       double end_s = std::numeric_limits<double>::quiet_NaN(),
                       double max_force_error = default_max_force_error_m_s2, int g_sensitive_axis = own_axis);

/// Reads and parses a configuration file.
/// @param path the file; relative file names in it resolve against its folder
/// @throws InputError when the file cannot be read or is too large;
/// what parse_config throws
Config load_config(const std::string& path);

}  // namespace strapdown::io
