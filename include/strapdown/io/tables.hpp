#pragma once
/// @file io/tables.hpp
/// The table registry's front door: what a front end (the CLI, the Python
/// package) asks for and gets back. make_table flies any table of the
/// registry for a config and returns its CSV; the writers behind it are
/// compiled into strapdown::io (src/io/tables*.cpp).

#include "strapdown/analysis/budget.hpp"
#include "strapdown/io/config.hpp"
#include "strapdown/io/instances.hpp"
#include "strapdown/io/samples.hpp"
#include "strapdown/parallel.hpp"

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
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
  /// false: fly the config unaided, as if it had no `aiding`.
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

/// The near-circular orbit's dperigee and dapogee: what the orbit table's
/// writer tells the user beside it (a front end decides how).
struct OrbitNote {
  double e = 0, de = 0;  ///< the nominal eccentricity and the errors' total de
  double circular_rms_km = 0;  ///< sqrt(da^2 + (a de)^2), what holds for a circular orbit
};

/// Whether `ob`'s orbit is near-circular (e not well above the errors' de:
/// under 10 de): dperigee and dapogee, linear in d|e| = (ex dex + ey
/// dey)/e, then mean nothing. With what does hold (docs/csv.md).
std::optional<OrbitNote> near_circular(const OrbitBudget<double>& ob);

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

/// A registry entry without its writer.
struct TableInfo {
  std::string name;
  std::string help;
  unsigned options = 0;
  bool flies_rk4 = false;
};

/// Every table, in the registry's order.
std::vector<TableInfo> tables();

/// The table called `name`, or none.
std::optional<TableInfo> find_table(const std::string& name);

/// What `cfg` defines, in one line, without integrating (the CLI's
/// --check): the nominal, the sources and random terms, the integrator
/// (`method`, and with RK4 the step and its count), injection, and for a
/// given trajectory how far its interpolation can be trusted. A guided
/// config's nominal is flown for it (its cutoff and margin).
/// @param method rk4 or cvode
/// @param step_s the RK4 step, s
/// @return the line, with its line break
/// @throws ConfigError for a step the flight cannot take (check_step), or
/// a guided nominal that does not reach its target
std::string config_summary(const Config& cfg, const std::string& method, double step_s);

/// Whether this build flies CVODE (strapdown::io was built with SUNDIALS):
/// without it, make_table refuses the cvode integrator.
bool cvode_available();

/// A table's warnings as a front end shows them, one sentence each.
std::vector<std::string> warnings(const TableNotes& notes);

/// What a front end asks for: a table of the registry, the integrator and
/// the RK4 step (the config's when empty), and the table's settings.
struct TableRequest {
  std::string table = "budget";
  std::optional<std::string> integrator;  ///< rk4 | cvode
  std::optional<double> step_s;
  TableSettings settings;
};

/// The table `request` names for `config`: about the targeted or guided
/// nominal when the config has `targeting` or `guidance` (solved with RK4
/// at the step), flown with the request's integrator, else the config's.
/// @param notes what the writer leaves beside the table (warnings(notes))
/// @return the table's CSV (and the Monte Carlo's samples when asked)
/// @throws InputError: ConfigError at the config's key where there is one,
/// OptionError("every") for an interval the step grid does not hold;
/// NumericalError; std::invalid_argument for a table the registry has not
TableOutput make_table(const Config& config, const TableRequest& request, TableNotes& notes);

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
  std::vector<MonteCarloSample> fly(std::uint64_t first, std::size_t count, unsigned threads) const;
};

/// The Monte Carlo of `config` at the RK4 step `step_s` (the config's when
/// empty), with the filter in the loop when the config has `aiding` and
/// `aided` (false: flown unaided).
/// @param seed the run's seed: a block of samples is the same bits as in
/// one run of the monte-carlo table
/// @throws what make_table throws for the monte-carlo table, and
/// ConfigError at `guidance` for a guided config (its Monte Carlo is flown
/// whole, by the table)
MonteCarloRun prepare_monte_carlo(const Config& config, std::optional<double> step_s, std::uint64_t seed,
                                  Frame frame, bool aided = true);

}  // namespace strapdown::io
