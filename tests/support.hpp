#pragma once
// Shared test fixtures: the memo's case loaded from configs/nominal.yaml
// (support_config.hpp, compiled once in support.cpp), and small hand-built
// missions for closed-form checks.

#include "support_config.hpp"
#include "strapdown/strapdown.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace test {

/// True in a build with AddressSanitizer (GCC's macro or clang's feature):
/// statistical tests then run at a reduced sample count, still asserting,
/// so that the sanitizer pass of .ci/run stays within its time.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool sanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool sanitized = true;
#else
constexpr bool sanitized = false;
#endif
#else
constexpr bool sanitized = false;
#endif

/// The RK4 step of a test's nonlinear flights: the config's, or 0.05 s in a
/// sanitizer build (ten times slower), where the assertions still hold:
/// they compare the linear and the nonlinear results at the same step.
inline double flight_step(double step_s) { return sanitized ? std::max(step_s, 0.05) : step_s; }

/// A source of `value` in its config unit (deg/h, g, ...: CoefficientInfo::unit),
/// taken to SI as the config reader takes it.
inline strapdown::Sourced source(strapdown::Coefficient c, int axis, double value,
                                 double g0 = strapdown::Constantsd{}.g0_m_s2) {
  return {c, axis, value * strapdown::si_per_unit(c, g0)};
}

/// A package given in config units, in SI (strapdown::from_config_units).
inline strapdown::InstrumentErrorsd in_si(const strapdown::InstrumentErrorsd& config_units,
                                          double g0 = strapdown::Constantsd{}.g0_m_s2) {
  return strapdown::from_config_units(config_units, g0);
}

/// One stage, no rotation, optionally no gravity: the closed-form test bed.
/// Burns `burn_s` seconds from total to burnout mass at thrust `thrust_tf`.
inline strapdown::Missiond one_stage(double elevation_deg, double total_t, double burnout_t,
                                     double thrust_tf, double burn_s, double mu) {
  strapdown::Missiond m;
  m.constants.mu_m3_s2 = mu;
  m.elevation_rad = elevation_deg * strapdown::units::rad_per_deg;
  m.vehicle.stages.push_back({"1", total_t, burnout_t, thrust_tf, 300.0, burn_s, 0.0});
  return m;
}

/// A linear budget's total row as the RMS a Monte Carlo's samples should
/// have: dH and E replaced by their exact RMS, the square root of the
/// quadratic form of the injection covariance `P` of (dR, dV) (inertial)
/// about `nominal` (E of the signed components, (dVv/V, 2 dVh/V + dRv/r),
/// is linear in (dR, dV)); the memo's formula from the 1-sigma values (the
/// budget's dH) adds two terms' magnitudes and is not an RMS.
inline strapdown::BudgetRowd expected_rms(strapdown::BudgetRowd linear, const strapdown::Matrix6<double>& P,
                                          const strapdown::NavState<double>& nominal) {
  using namespace strapdown;
  const Matrix3d L = local_frame(nominal.r_i, nominal.v_i);
  const double V = nominal.v_i.norm(), r = nominal.r_i.norm();
  Eigen::Matrix<double, 2, 6> J = Eigen::Matrix<double, 2, 6>::Zero();
  J.block<1, 3>(0, 3) = L.row(0) / V;
  J.block<1, 3>(1, 3) = 2 * L.row(1) / V;
  J.block<1, 3>(1, 0) = L.row(0) / r;
  linear.E = std::sqrt((J * P * J.transpose()).trace());
  linear.dH_m = r * linear.E;
  return linear;
}

/// A vehicle standing still on the surface of the non-rotating Earth for
/// `span_s`: R = (0, 0, Re), V = 0, body axes = inertial (x east, y north,
/// z up), f = -g (the ground holds it up), w = 0. Two samples suffice.
inline strapdown::SampledTrajectoryd standing_still(double span_s) {
  const strapdown::Constantsd k;
  std::vector<strapdown::TrajectorySampled> s(2);
  for (int i = 0; i < 2; ++i) {
    s[i].t_s = i * span_s;
    s[i].r_i << 0, 0, k.earth_radius_m;
    s[i].f_b << 0, 0, k.mu_m3_s2 / (k.earth_radius_m * k.earth_radius_m);
  }
  return strapdown::SampledTrajectoryd(s, k);
}

/// Largest relative difference of two budgets over every numeric entry.
/// An entry whose reference is below 1e-9 of its column's largest (a zero
/// of the model that rounding leaves at 1e-18) is compared against that
/// column's largest instead.
inline double budget_difference(const std::vector<strapdown::BudgetRowd>& a, const std::vector<strapdown::BudgetRowd>& b) {
  double worst = 0;
  for (std::size_t c = 0; c < strapdown::column_count; ++c) {
    double scale = 0;
    for (const strapdown::BudgetRowd& r : b) scale = std::max(scale, std::abs(strapdown::column_value(r, c)));
    for (std::size_t i = 0; i < b.size(); ++i) {
      const double x = strapdown::column_value(a[i], c), y = strapdown::column_value(b[i], c);
      const double ref = std::abs(y) > 1e-9 * scale ? std::abs(y) : scale;
      if (ref > 0) worst = std::max(worst, std::abs(x - y) / ref);
    }
  }
  return worst;
}

inline double relative(double a, double b) { return std::abs(a - b) / std::abs(b); }

/// Largest relative difference of the sources' theta, dR and dV in `other`
/// from those in `reference`, the same rule as budget_difference: an entry
/// below 1e-9 of its column's largest (a model zero) is compared against
/// that largest.
inline double propagation_difference(const strapdown::Propagationd& other, const strapdown::Propagationd& reference) {
  using V9 = Eigen::Matrix<double, 9, 1>;
  const auto entries = [](const strapdown::ErrorStated& e) {
    V9 y;
    y << e.theta_b, e.dr_i, e.dv_i;
    return y;
  };
  if (other.errors.size() != reference.errors.size()) return INFINITY;
  V9 largest = V9::Zero();
  for (const strapdown::ErrorStated& e : reference.errors) largest = largest.cwiseMax(entries(e).cwiseAbs());
  double worst = 0;
  for (std::size_t k = 0; k < reference.errors.size(); ++k) {
    const V9 a = entries(other.errors[k]), b = entries(reference.errors[k]);
    for (int c = 0; c < 9; ++c) {
      const double ref = std::abs(b(c)) > 1e-9 * largest(c) ? std::abs(b(c)) : largest(c);
      if (ref > 0) worst = std::max(worst, std::abs(a(c) - b(c)) / ref);
      else if (a(c) != 0) return INFINITY;
    }
  }
  return worst;
}

/// The package `e` with each coefficient c scaled by factor(c).
template <typename F>
strapdown::InstrumentErrorsd scaled(const strapdown::InstrumentErrorsd& e, F factor) {
  strapdown::InstrumentErrorsd out;
  for (strapdown::Coefficient c : strapdown::all_coefficients()) out[c] = e[c] * factor(c);
  return out;
}

/// The largest column / tolerance of `row` over `tol`; `which` gets its
/// column.
inline double worst_use(const strapdown::BudgetRowd& row, const std::vector<strapdown::Tolerance>& tol,
                        std::size_t* which = nullptr) {
  double worst = 0;
  for (const strapdown::Tolerance& t : tol) {
    const double use = strapdown::column_value(row, t.column) / t.value_si;
    if (use > worst) {
      worst = use;
      if (which) *which = t.column;
    }
  }
  return worst;
}

}  // namespace test
