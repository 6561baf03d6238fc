#pragma once
/// @file analysis/validation.hpp
/// Evidence for the linear model from the same tool: the navigation
/// computer's nonlinear equations flown with erroneous instruments (see
/// IndicatedSystem), source by source against the error-matrix prediction,
/// and all sources at once with random coefficients (Monte Carlo).

#include "strapdown/analysis/budget.hpp"
#include "strapdown/propagation/nonlinear_flight.hpp"
#include "strapdown/parallel.hpp"
#include "strapdown/propagation/propagate.hpp"

#include <array>
#include <cmath>
#include <cstdint>
#include <random>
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

/// One Monte Carlo sample's injection errors (indicated minus true) in the
/// local frame at the true injection state, with the memo's orbit error and
/// the exact element differences; or in the inertial axes (components only).
using MonteCarloSample = ErrorColumns<double>;

/// A sample's coefficients from its stream: every configured deterministic
/// axis or element drawn from N(0, value^2), in budget order; random terms
/// are kept as given (their noise is drawn during the flight).
inline InstrumentErrorsd draw_errors(const InstrumentErrorsd& sigma, GaussianStream& normal) {
  InstrumentErrorsd out;
  out.correlation_s = sigma.correlation_s;
  for (Coefficient c : all_coefficients()) {
    if (is_random(c)) {
      out[c] = sigma[c];
      continue;
    }
    for (int axis = 0; axis < 3; ++axis) {
      if (info(c).shape == Shape::axes) {
        if (sigma[c](axis) != 0) out[c](axis) = sigma[c](axis) * normal();
        continue;
      }
      for (int j = 0; j < 3; ++j)
        if (sigma.matrix(c)(axis, j) != 0) out.matrix(c)(axis, j) = sigma.matrix(c)(axis, j) * normal();
    }
  }
  return out;
}

/// The coefficients of sample `index`, from a random stream of its own
/// seeded by (seed, index), so results do not depend on threads or order.
inline InstrumentErrorsd draw_errors(const InstrumentErrorsd& sigma, std::uint64_t seed, std::uint64_t index) {
  GaussianStream normal(seed, index);
  return draw_errors(sigma, normal);
}

/// Flies one sample of the nonlinear equations with every coefficient
/// drawn and every random term's noise, from the sample's own stream.
template <typename Trajectory>
MonteCarloSample monte_carlo_sample(const Trajectory& mission, const InstrumentErrorsd& sigma, std::uint64_t seed,
                                    std::uint64_t index, double step_s, Frame frame = Frame::local) {
  GaussianStream normal(seed, index);
  const InstrumentErrorsd drawn = draw_errors(sigma, normal);
  const IndicatedFlight<double> f = fly_indicated(mission, drawn, step_s, &normal);
  const Vector3d& r = f.truth.r_i;
  const Vector3d& v = f.truth.v_i;
  MonteCarloSample s;
  if (frame == Frame::inertial) {
    s.dv_m_s = f.indicated.v_i - v;
    s.dr_m = f.indicated.r_i - r;
    return s;
  }
  const Matrix3d L = injection_frame(r, v);
  s.dv_m_s = L * (f.indicated.v_i - v);
  s.dr_m = L * (f.indicated.r_i - r);
  // The memo's orbit error with the sample's signed components.
  s.E = memo_orbit_error_ratio(s.dv_m_s, s.dr_m, v.norm(), r.norm());
  s.dH_m = r.norm() * s.E;
  const double mu = mission.constants.mu_m3_s2;
  const Orbit<double> o = orbit(r, v, mu), oi = orbit(f.indicated.r_i, f.indicated.v_i, mu);
  s.da_m = oi.semi_major_axis_m - o.semi_major_axis_m;
  s.de = (oi.eccentricity_vector - o.eccentricity_vector).norm();
  s.dplane_rad = (oi.angular_momentum.normalized() - o.angular_momentum.normalized()).norm();
  return s;
}

/// Column by column a / b (0 where b is 0): the `ratio` row.
inline ErrorColumns<double> column_ratio(const ErrorColumns<double>& a, const ErrorColumns<double>& b) {
  ErrorColumns<double> r = a;
  for_each_column(r, b, [](double& x, double y) { x = y != 0 ? x / y : 0.0; });
  return r;
}

/// N samples and the sample RMS of every budget column.
struct MonteCarlo {
  std::vector<MonteCarloSample> samples;
  BudgetRowd rms;
};

template <typename Trajectory>
MonteCarlo monte_carlo(const Trajectory& mission, const InstrumentErrorsd& sigma, std::size_t n, std::uint64_t seed,
                       double step_s, unsigned threads = 0, const Progress& progress = {}, Frame frame = Frame::local) {
  MonteCarlo mc;
  mc.samples.resize(n);
  parallel_for(n, threads, [&](std::size_t i) {
    mc.samples[i] = monte_carlo_sample(mission, sigma, seed, i, step_s, frame);
  }, progress);
  BudgetRowd& acc = mc.rms;
  acc.group = Group::all;
  acc.coefficient = "rms";
  acc.total = true;
  for (const MonteCarloSample& s : mc.samples)  // in sample order: bit-identical sums
    detail::accumulate_squares(acc, s);
  const double inv_n = n > 0 ? 1.0 / double(n) : 0.0;
  for_each_column(acc, acc, [&](double& a, double) { a = std::sqrt(a * inv_n); });
  return mc;
}

}  // namespace strapdown
