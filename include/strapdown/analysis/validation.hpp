#pragma once
/// @file analysis/validation.hpp
/// Evidence for the linear model from the same tool: the navigation
/// computer's nonlinear equations flown with erroneous instruments (see
/// IndicatedSystem), source by source against the error-matrix prediction.
/// All sources at once with random coefficients: analysis/monte_carlo.hpp.
/// With guidance the quantity checked is the true state's dispersion at
/// cutoff (analysis/dispersion.hpp) against the nonlinear guided flight.

#include "strapdown/analysis/budget.hpp"
#include "strapdown/analysis/dispersion.hpp"
#include "strapdown/analysis/guidance.hpp"
#include "strapdown/nominal/vehicle_dispersion.hpp"
#include "strapdown/propagation/nonlinear_flight.hpp"
#include "strapdown/parallel.hpp"
#include "strapdown/propagation/propagator.hpp"

#include <array>
#include <limits>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

namespace strapdown {

/// One source at `scale` times its configured value: the magnitudes of the
/// inertial errors at injection, linear and nonlinear.
struct ValidationRow {
  Sourced source;  ///< at its configured value (SI); unused for a vehicle row
  /// A vehicle dispersion's row (guided_validation): the term at its 1
  /// sigma, and its name `<stage>.<key>`.
  std::optional<VehicleDispersion> vehicle;
  std::string vehicle_name;
  double si_per_unit = 1;  ///< one config unit of the source's coefficient in SI
  double scale = 1;
  double linear_dr_m = 0, linear_dv_m_s = 0;
  double nonlinear_dr_m = 0, nonlinear_dv_m_s = 0;
  /// |nonlinear - linear| / |linear| on the 6-vector (dR in m, dV in m/s);
  /// 0 when both are zero (a scale factor on an axis that never turns).
  double rel_diff = 0;
};

namespace detail {
/// Fills r's scale and its linear and nonlinear magnitudes and difference.
inline void compare(ValidationRow& r, double scale, const Eigen::Matrix<double, 6, 1>& linear,
                    const Eigen::Matrix<double, 6, 1>& nonlinear) {
  r.scale = scale;
  r.linear_dr_m = linear.head<3>().norm();
  r.linear_dv_m_s = linear.tail<3>().norm();
  r.nonlinear_dr_m = nonlinear.head<3>().norm();
  r.nonlinear_dv_m_s = nonlinear.tail<3>().norm();
  const double diff = (nonlinear - linear).norm(), ref = linear.norm();
  r.rel_diff = ref > 0 ? diff / ref : (diff > 0 ? INFINITY : 0.0);
}

/// The true state at cutoff less the nominal's `end` (inertial dR, dV).
inline Eigen::Matrix<double, 6, 1> true_change(const GuidedFlight& f, const NavState<double>& end) {
  Eigen::Matrix<double, 6, 1> e;
  e << f.truth.r_i - end.r_i, f.truth.v_i - end.v_i;
  return e;
}
}  // namespace detail

/// Indicated minus true at injection, for an instrument package.
template <typename Trajectory>
Eigen::Matrix<double, 6, 1> nonlinear_error(const Trajectory& mission, const InstrumentErrorsd& errors,
                                                   double step_s) {
  const IndicatedFlight<double> f = fly_indicated(mission, errors, step_s);
  Eigen::Matrix<double, 6, 1> e;
  e << f.indicated.r_i - f.truth.r_i, f.indicated.v_i - f.truth.v_i;
  return e;
}

/// Every source with a non-zero value at each scale: the linear prediction
/// (scale times the error-matrix result, exact by linearity) against the
/// nonlinear equations flown with RK4 at step_s. Rows are source-major.
template <typename Trajectory, typename Propagator>
std::vector<ValidationRow> validation(const Trajectory& mission, const InstrumentErrorsd& errors,
                                      const Propagator& linear, double step_s,
                                      const std::vector<double>& scales = {1, 10, 100, 1000},
                                      unsigned threads = 0, const Progress& progress = {}) {
  const std::vector<Sourced> src = sources(errors);
  const Propagationd lin = linear(mission, src);
  std::vector<ValidationRow> rows(src.size() * scales.size());
  parallel_for(rows.size(), threads, [&](std::size_t i) {
    const std::size_t k = i / scales.size();
    const double scale = scales[i % scales.size()];
    InstrumentErrorsd one;
    one.at(src[k].coefficient, src[k].axis, src[k].input) = scale * src[k].value;
    Eigen::Matrix<double, 6, 1> l;
    l << scale * lin.errors[k].dr_i, scale * lin.errors[k].dv_i;
    const Eigen::Matrix<double, 6, 1> nl = nonlinear_error(mission, one, step_s);
    ValidationRow& r = rows[i];
    r.source = src[k];
    r.si_per_unit = si_per_unit(src[k].coefficient, mission.constants.g0_m_s2);
    detail::compare(r, scale, l, nl);
  }, progress);
  return rows;
}

/// The guided vehicle's validation: every source of `errors` with a
/// non-zero value, then every vehicle dispersion of `vd`, at each scale,
/// its linear true dispersion at cutoff (guided_dispersion, scaled)
/// against the nonlinear guided flight's (fly_guided with the source alone
/// at scale times its value, or the vehicle dispersed by scale sigmas; its
/// true state at its own cutoff less the error-free flight's), by RK4 at
/// step_s. Rows are source-major, the vehicle's last. A flight that does
/// not reach its cutoff (the law fails, or the propellant runs out) has
/// NaN nonlinear columns and rel_diff.
/// @param gn the guided nominal of `base` with guidance g at step_s
/// @param base the vehicle flown to the first guided cycle (the law's model)
/// @throws std::invalid_argument for a package with random terms
inline std::vector<ValidationRow> guided_validation(const GuidedNominal& gn, const Missiond& base, const Guidance& g,
                                                    const InstrumentErrorsd& errors,
                                                    const std::vector<VehicleDispersion>& vd, double step_s,
                                                    const std::vector<double>& scales = {1, 10, 100, 1000},
                                                    unsigned threads = 0, const Progress& progress = {}) {
  const std::vector<Sourced> src = sources(errors);
  const Dispersion d = guided_dispersion(gn, g, errors, step_s, 1.0, vd);
  const NavState<double> end = fly_truth(gn.mission, step_s);
  const std::size_t n = src.size() + vd.size();
  std::vector<ValidationRow> rows(n * scales.size());
  parallel_for(rows.size(), threads, [&](std::size_t i) {
    const std::size_t k = i / scales.size();
    const double scale = scales[i % scales.size()];
    ValidationRow& r = rows[i];
    InstrumentErrorsd one;
    Vehicled flown = base.vehicle;
    const SourceDispersion* linear;
    if (k < src.size()) {
      one.at(src[k].coefficient, src[k].axis, src[k].input) = scale * src[k].value;
      r.source = src[k];
      r.si_per_unit = si_per_unit(src[k].coefficient, base.constants.g0_m_s2);
      linear = &d.sources[k];
    } else {
      const VehicleDispersion& v = vd[k - src.size()];
      flown = dispersed_vehicle(base.vehicle, {v}, {scale});
      r.vehicle = v;
      r.vehicle_name = vehicle_source_name(base.vehicle, v);
      r.si_per_unit = vehicle_term_info(v.term).si_per_unit;
      linear = &d.vehicle[k - src.size()];
    }
    Eigen::Matrix<double, 6, 1> l, nl;
    l << scale * linear->truth.dr_i, scale * linear->truth.dv_i;
    nl.setConstant(std::numeric_limits<double>::quiet_NaN());
    try {
      const GuidedFlight f = fly_guided(gn, base, g, one, step_s, &flown);
      if (f.propellant_kg >= 0.0) nl = detail::true_change(f, end);
    } catch (const NumericalError&) {  // the law did not converge: no cutoff to compare
    }
    detail::compare(r, scale, l, nl);
  }, progress);
  return rows;
}

}  // namespace strapdown
