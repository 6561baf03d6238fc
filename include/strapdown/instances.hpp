#pragma once
/// @file instances.hpp
/// The flights' instances that every program of this project shares, for
/// the config's two trajectories (the built-in Missiond and the sampled
/// SampledTrajectoryd, in double), written once by the macros below and
/// declared with `prefix` (empty: their explicit instantiation; `extern`:
/// compiled elsewhere). With STRAPDOWN_SEPARATE_COMPILATION (docs/library.md)
/// a file including the umbrella header or io/tables.hpp leaves them to
/// src/separate_flights.cpp. They are what the table registry's writers by
/// RK4 and by CVODE had in common (about three quarters of what each
/// instantiated, clang's -ftime-trace) and what the CLI, the tests and the
/// Python extension fly beside the registry: the transition pass and the
/// random terms' covariance, the nominal, the budget's rows, the aided
/// covariance, the Monte Carlo's samples and targeting.
///
/// A program that includes one header alone gets no declaration and
/// instantiates what it uses, as without the macro.

#include "strapdown/analysis/aided.hpp"
#include "strapdown/analysis/budget.hpp"
#include "strapdown/analysis/covariance.hpp"
#include "strapdown/analysis/monte_carlo.hpp"
#include "strapdown/analysis/targeting.hpp"
#include "strapdown/nominal/mission.hpp"
#include "strapdown/nominal/sampled.hpp"
#include "strapdown/propagation/nonlinear_flight.hpp"
#include "strapdown/propagation/propagate.hpp"
#include "strapdown/propagation/transition.hpp"

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

/// The instances for one trajectory type (Trajectory::Scalar is double).
#define STRAPDOWN_FLIGHT_INSTANCES(prefix, Trajectory)                                                             \
  prefix template NodeFlight<double> fly_with_nodes<Trajectory>(const Trajectory&, const std::vector<Sourced>&,   \
                                                                SourceMethod, double, double, double, bool);     \
  prefix template std::vector<ErrorState<double>> transition_source_errors<Trajectory>(                           \
      const Trajectory&, const std::vector<Sourced>&, const Lanes&, const std::vector<Interval<double>>&,         \
      const TransitionPass<double>&, const Matrix3<double>&);                                                     \
  prefix template NodeFlight<double> fly_sources<Trajectory>(const Trajectory&, const std::vector<Sourced>&,      \
                                                             SourceMethod, double, double, double);              \
  prefix template std::pair<Propagation<double>, RandomCovariance<double>> propagate_with_covariance<Trajectory>( \
      const Trajectory&, const std::vector<Sourced>&, const InstrumentErrorsd&, double, double, SourceMethod);    \
  prefix template Propagation<double> propagate<Trajectory>(const Trajectory&, const std::vector<Sourced>&,       \
                                                            double);                                              \
  prefix template NavState<double> propagate_nominal<Trajectory>(const Trajectory&, double);                      \
  prefix template std::vector<BudgetRow<double>> budget_rows<Trajectory, double>(                                 \
      const Trajectory&, const InstrumentErrorsd&, const BudgetParts<double>&, Frame);                            \
  prefix template AidedCovariance<double> aided_covariance<Trajectory>(                                           \
      const Trajectory&, const InstrumentErrorsd&, const Aiding&, const std::vector<Sourced>&, double, double,    \
      const std::vector<double>&);                                                                                \
  prefix template NavState<double> fly_truth<Trajectory>(const Trajectory&, double);                              \
  prefix template AidedSampling aided_sampling<Trajectory>(const Trajectory&, const InstrumentErrorsd&,           \
                                                           const Aiding&, double);                                \
  prefix template std::vector<MonteCarloSample> monte_carlo_samples<Pack<monte_carlo_lanes>, Trajectory>(         \
      const Trajectory&, const NavState<double>&, const InstrumentErrorsd&, std::uint64_t, std::uint64_t,          \
      std::size_t, double, unsigned, const Progress&, Frame, const TruthTrack*, const AidedSampling*);

/// The instances of the scalar alone, and targeting (of Missiond).
#define STRAPDOWN_SCALAR_INSTANCES(prefix)                                                                        \
  prefix template std::vector<BudgetRow<double>> coefficient_rows<double>(                                        \
      const InstrumentErrorsd&, const std::vector<SourceImpact<double>>&, double, double, const Constants<double>&, \
      Frame, const RandomCovariance<double>&, const std::vector<AidingNoise<double>>&);                           \
  prefix template ErrorColumns<double> covariance_columns<double>(const Matrix6<double>&, const Vector3<double>&,  \
                                                                  const Vector3<double>&, double, Frame);         \
  prefix template TargetingResult target<double>(const Missiond&, const Targeting&, double);

#ifdef STRAPDOWN_SEPARATE_COMPILATION
namespace strapdown {
STRAPDOWN_FLIGHT_INSTANCES(extern, Missiond)
STRAPDOWN_FLIGHT_INSTANCES(extern, SampledTrajectoryd)
STRAPDOWN_SCALAR_INSTANCES(extern)
}  // namespace strapdown
#endif
