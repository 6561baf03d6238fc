#pragma once
/// @file analysis/validation.hpp
/// Evidence for the linear model from the same tool: the navigation
/// computer's nonlinear equations flown with erroneous instruments (see
/// IndicatedSystem), source by source against the error-matrix prediction.
/// All sources at once with random coefficients: analysis/monte_carlo.hpp.

#include "strapdown/analysis/budget.hpp"
#include "strapdown/propagation/nonlinear_flight.hpp"
#include "strapdown/parallel.hpp"
#include "strapdown/propagation/propagator.hpp"

#include <array>
#include <cmath>
#include <vector>

namespace strapdown {

/// One source at `scale` times its configured value: the magnitudes of the
/// inertial errors at injection, linear and nonlinear.
struct ValidationRow {
  Sourced source;  ///< at its configured value (SI)
  double si_per_unit = 1;  ///< one config unit of the source's coefficient in SI
  double scale = 1;
  double linear_dr_m = 0, linear_dv_m_s = 0;
  double nonlinear_dr_m = 0, nonlinear_dv_m_s = 0;
  /// |nonlinear - linear| / |linear| on the 6-vector (dR in m, dV in m/s);
  /// 0 when both are zero (a scale factor on an axis that never turns).
  double rel_diff = 0;
};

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
    r.scale = scale;
    r.linear_dr_m = l.head<3>().norm();
    r.linear_dv_m_s = l.tail<3>().norm();
    r.nonlinear_dr_m = nl.head<3>().norm();
    r.nonlinear_dv_m_s = nl.tail<3>().norm();
    const double diff = (nl - l).norm(), ref = l.norm();
    r.rel_diff = ref > 0 ? diff / ref : (diff > 0 ? INFINITY : 0.0);
  }, progress);
  return rows;
}

}  // namespace strapdown
