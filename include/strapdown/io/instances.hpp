#pragma once
/// @file io/instances.hpp
/// The model's heaviest instances, compiled once in strapdown::io
/// (src/io/instances.cpp, src/io/instances_aided.cpp) and declared here:
/// a program that links strapdown::io and includes this header (io/tables.hpp
/// does) calls them instead of compiling its own. They are what the table
/// registry's writers by RK4 and by CVODE share, for the config's two
/// trajectories (Missiond and SampledTrajectoryd, in double): the
/// transition pass and the random terms' covariance, the nominal, the
/// budget's rows, the aided filter and covariance, the Monte Carlo's samples
/// and targeting. Compiled apart from the writers, each instance is one
/// function for every caller, the same code wherever it is called from.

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

namespace strapdown {

// The built-in vehicle.
extern template NodeFlight<double> fly_with_nodes<Missiond>(const Missiond&, const std::vector<Sourced>&,
    SourceMethod, double, double, double, bool);
extern template std::vector<ErrorState<double>> transition_source_errors<Missiond>(const Missiond&,
    const std::vector<Sourced>&, const Lanes&, const std::vector<Interval<double>>&, const TransitionPass<double>&,
    const Matrix3<double>&);
extern template NodeFlight<double> fly_sources<Missiond>(const Missiond&, const std::vector<Sourced>&, SourceMethod,
    double, double, double);
extern template std::pair<Propagation<double>, RandomCovariance<double>> propagate_with_covariance<Missiond>(
    const Missiond&, const std::vector<Sourced>&, const InstrumentErrorsd&, double, double, SourceMethod);
extern template Propagation<double> propagate<Missiond>(const Missiond&, const std::vector<Sourced>&, double);
extern template NavState<double> propagate_nominal<Missiond>(const Missiond&, double);
extern template std::vector<BudgetRow<double>> budget_rows<Missiond, double>(const Missiond&,
    const InstrumentErrorsd&, const BudgetParts<double>&, Frame);
extern template AidedCovariance<double> aided_covariance<Missiond>(const Missiond&, const InstrumentErrorsd&,
    const Aiding&, const std::vector<Sourced>&, double, double, const std::vector<double>&);
extern template NavState<double> fly_truth<Missiond>(const Missiond&, double);
extern template AidedSampling aided_sampling<Missiond>(const Missiond&, const InstrumentErrorsd&, const Aiding&,
    double);
extern template std::vector<MonteCarloSample> monte_carlo_samples<Pack<monte_carlo_lanes>, Missiond>(const Missiond&,
    const NavState<double>&, const InstrumentErrorsd&, std::uint64_t, std::uint64_t, std::size_t, double, unsigned,
    const Progress&, Frame, const TruthTrack*, const AidedSampling*);

// An imported trajectory.
extern template NodeFlight<double> fly_with_nodes<SampledTrajectoryd>(const SampledTrajectoryd&,
    const std::vector<Sourced>&, SourceMethod, double, double, double, bool);
extern template std::vector<ErrorState<double>> transition_source_errors<SampledTrajectoryd>(
    const SampledTrajectoryd&, const std::vector<Sourced>&, const Lanes&, const std::vector<Interval<double>>&,
    const TransitionPass<double>&, const Matrix3<double>&);
extern template NodeFlight<double> fly_sources<SampledTrajectoryd>(const SampledTrajectoryd&,
    const std::vector<Sourced>&, SourceMethod, double, double, double);
extern template std::pair<Propagation<double>, RandomCovariance<double>> propagate_with_covariance<SampledTrajectoryd>(
    const SampledTrajectoryd&, const std::vector<Sourced>&, const InstrumentErrorsd&, double, double, SourceMethod);
extern template Propagation<double> propagate<SampledTrajectoryd>(const SampledTrajectoryd&,
    const std::vector<Sourced>&, double);
extern template NavState<double> propagate_nominal<SampledTrajectoryd>(const SampledTrajectoryd&, double);
extern template std::vector<BudgetRow<double>> budget_rows<SampledTrajectoryd, double>(const SampledTrajectoryd&,
    const InstrumentErrorsd&, const BudgetParts<double>&, Frame);
extern template AidedCovariance<double> aided_covariance<SampledTrajectoryd>(const SampledTrajectoryd&,
    const InstrumentErrorsd&, const Aiding&, const std::vector<Sourced>&, double, double, const std::vector<double>&);
extern template NavState<double> fly_truth<SampledTrajectoryd>(const SampledTrajectoryd&, double);
extern template AidedSampling aided_sampling<SampledTrajectoryd>(const SampledTrajectoryd&, const InstrumentErrorsd&,
    const Aiding&, double);
extern template std::vector<MonteCarloSample> monte_carlo_samples<Pack<monte_carlo_lanes>, SampledTrajectoryd>(
    const SampledTrajectoryd&, const NavState<double>&, const InstrumentErrorsd&, std::uint64_t, std::uint64_t,
    std::size_t, double, unsigned, const Progress&, Frame, const TruthTrack*, const AidedSampling*);

// The scalar alone, and targeting of the built-in vehicle.
extern template std::vector<BudgetRow<double>> coefficient_rows<double>(const InstrumentErrorsd&,
    const std::vector<SourceImpact<double>>&, double, double, const Constants<double>&, Frame,
    const RandomCovariance<double>&, const std::vector<AidingNoise<double>>&);
extern template ErrorColumns<double> covariance_columns<double>(const Matrix6<double>&, const Vector3<double>&,
    const Vector3<double>&, double, Frame);
extern template TargetingResult target<double>(const Missiond&, const Targeting&, double);

// The aided filter (src/io/instances_aided.cpp).
extern template AidedCovariance<double> detail::aided_filter<double>(NodeFlight<double>, int,
    const std::vector<Impulse<double>>&, const InstrumentErrors<double>&, const Aiding&, const std::vector<Sourced>&,
    const std::vector<double>&);

}  // namespace strapdown
