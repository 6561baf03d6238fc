// The model's instances that strapdown::io compiles once (io/instances.hpp,
// whose extern declarations this file defines), but the aided filter's:
// src/io/instances_aided.cpp, beside this one.

#include "strapdown/io/instances.hpp"

namespace strapdown {

template NodeFlight<double> fly_with_nodes<Missiond>(const Missiond&, const std::vector<Sourced>&, SourceMethod,
    double, double, double, bool);
template std::vector<ErrorState<double>> transition_source_errors<Missiond>(const Missiond&,
    const std::vector<Sourced>&, const Lanes&, const std::vector<Interval<double>>&, const TransitionPass<double>&,
    const Matrix3<double>&);
template NodeFlight<double> fly_sources<Missiond>(const Missiond&, const std::vector<Sourced>&, SourceMethod, double,
    double, double);
template std::pair<Propagation<double>, RandomCovariance<double>> propagate_with_covariance<Missiond>(const Missiond&,
    const std::vector<Sourced>&, const InstrumentErrorsd&, double, double, SourceMethod);
template Propagation<double> propagate<Missiond>(const Missiond&, const std::vector<Sourced>&, double);
template NavState<double> propagate_nominal<Missiond>(const Missiond&, double);
template std::vector<BudgetRow<double>> budget_rows<Missiond, double>(const Missiond&, const InstrumentErrorsd&,
    const BudgetParts<double>&, Frame);
template AidedCovariance<double> aided_covariance<Missiond>(const Missiond&, const InstrumentErrorsd&, const Aiding&,
    const std::vector<Sourced>&, double, double, const std::vector<double>&);
template NavState<double> fly_truth<Missiond>(const Missiond&, double);
template AidedSampling aided_sampling<Missiond>(const Missiond&, const InstrumentErrorsd&, const Aiding&, double);
template std::vector<MonteCarloSample> monte_carlo_samples<Pack<monte_carlo_lanes>, Missiond>(const Missiond&,
    const NavState<double>&, const InstrumentErrorsd&, std::uint64_t, std::uint64_t, std::size_t, double, unsigned,
    const Progress&, Frame, const TruthTrack*, const AidedSampling*);

template NodeFlight<double> fly_with_nodes<SampledTrajectoryd>(const SampledTrajectoryd&, const std::vector<Sourced>&,
    SourceMethod, double, double, double, bool);
template std::vector<ErrorState<double>> transition_source_errors<SampledTrajectoryd>(const SampledTrajectoryd&,
    const std::vector<Sourced>&, const Lanes&, const std::vector<Interval<double>>&, const TransitionPass<double>&,
    const Matrix3<double>&);
template NodeFlight<double> fly_sources<SampledTrajectoryd>(const SampledTrajectoryd&, const std::vector<Sourced>&,
    SourceMethod, double, double, double);
template std::pair<Propagation<double>, RandomCovariance<double>> propagate_with_covariance<SampledTrajectoryd>(
    const SampledTrajectoryd&, const std::vector<Sourced>&, const InstrumentErrorsd&, double, double, SourceMethod);
template Propagation<double> propagate<SampledTrajectoryd>(const SampledTrajectoryd&, const std::vector<Sourced>&,
    double);
template NavState<double> propagate_nominal<SampledTrajectoryd>(const SampledTrajectoryd&, double);
template std::vector<BudgetRow<double>> budget_rows<SampledTrajectoryd, double>(const SampledTrajectoryd&,
    const InstrumentErrorsd&, const BudgetParts<double>&, Frame);
template AidedCovariance<double> aided_covariance<SampledTrajectoryd>(const SampledTrajectoryd&,
    const InstrumentErrorsd&, const Aiding&, const std::vector<Sourced>&, double, double, const std::vector<double>&);
template NavState<double> fly_truth<SampledTrajectoryd>(const SampledTrajectoryd&, double);
template AidedSampling aided_sampling<SampledTrajectoryd>(const SampledTrajectoryd&, const InstrumentErrorsd&,
    const Aiding&, double);
template std::vector<MonteCarloSample> monte_carlo_samples<Pack<monte_carlo_lanes>, SampledTrajectoryd>(
    const SampledTrajectoryd&, const NavState<double>&, const InstrumentErrorsd&, std::uint64_t, std::uint64_t,
    std::size_t, double, unsigned, const Progress&, Frame, const TruthTrack*, const AidedSampling*);

template std::vector<BudgetRow<double>> coefficient_rows<double>(const InstrumentErrorsd&,
    const std::vector<SourceImpact<double>>&, double, double, const Constants<double>&, Frame,
    const RandomCovariance<double>&, const std::vector<AidingNoise<double>>&);
template ErrorColumns<double> covariance_columns<double>(const Matrix6<double>&, const Vector3<double>&,
    const Vector3<double>&, double, Frame);
template TargetingResult target<double>(const Missiond&, const Targeting&, double);

}  // namespace strapdown
