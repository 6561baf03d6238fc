#pragma once
/// @file analysis/targeting.hpp
/// Targeting the built-in vehicle's nominal to an orbit: Newton's method on
/// chosen parameters of the flight (burn and coast times, program rates,
/// launch azimuth and elevation), with a central-difference Jacobian and,
/// when more parameters are free than there are conditions, the
/// least-squares step of least (scaled) length.

#include "strapdown/errors.hpp"
#include "strapdown/analysis/injection.hpp"
#include "strapdown/analysis/target.hpp"
#include "strapdown/nominal/mission.hpp"
#include "strapdown/propagation/propagator.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace strapdown {

/// A row of `--table targeting`: a free parameter, or a condition (its
/// achieved value before and after solving).
struct TargetingRow {
  std::string item;
  double initial = 0;
  double solved = 0;
  std::string unit;
};

struct TargetingResult {
  Missiond mission;                ///< the targeted nominal
  std::vector<TargetingRow> rows;  ///< free parameters, then conditions
  int iterations = 0;
};

// The functions of a Missiond below are templates of its scalar (double
// only) so that a translation unit that never targets does not compile
// them (the nominal's flight and the 4 x 4 solve; docs/speed.md).

/// The mission with the parameters x (output units) set: the stage times
/// move the later events, the program's segments keep their absolute times
/// and one reaching past the new injection is cut there (dropped when it
/// starts after it).
template <typename T>
Mission<T> with_free_values(const Mission<T>& base, const std::vector<FreeParameter>& free,
                            const Eigen::Matrix<typename Mission<T>::Scalar, Eigen::Dynamic, 1>& x) {
  static_assert(std::is_same_v<T, double>, "targeting is computed in double");
  Mission<T> m = base;
  for (std::size_t j = 0; j < free.size(); ++j) set_free_value(m, free[j], x(Eigen::Index(j)));
  const T end = m.vehicle.injection_time_s();
  std::vector<RateSegment<T>> kept;
  for (RateSegment<T> s : m.program.segments) {
    if (s.from_s >= end) continue;
    s.to_s = std::min(s.to_s, end);
    kept.push_back(s);
  }
  m.program.segments = kept;
  return m;
}

namespace detail {

/// One condition at an injection orbit: its `--table targeting` name,
/// unit and value there, its residual in metres (an inclination as a times
/// its error in rad) and whether it is within its tolerance.
struct Condition {
  const char* item;
  const char* unit;
  double value;
  double residual_m;
  bool within;
};

inline std::vector<Condition> conditions(const Targeting& t, const Elements<double>& el, double earth_radius_m) {
  const TargetOrbit& o = t.orbit;
  const auto in_metres = [&](const char* item, const char* unit, double value, double residual_m) {
    return Condition{item, unit, value, residual_m, std::abs(residual_m) <= t.tolerance_m};
  };
  const double a = el(0);
  std::vector<Condition> out;
  if (o.circular_altitude_m) {
    out.push_back(in_metres("circular_altitude_km", "km", (a - earth_radius_m) / 1e3,
                            a - earth_radius_m - *o.circular_altitude_m));
    out.push_back(in_metres("ex", "-", el(1), a * el(1)));
    out.push_back(in_metres("ey", "-", el(2), a * el(2)));
  } else {
    out.push_back(in_metres("perigee_altitude_km", "km", el(6) / 1e3, el(6) - *o.perigee_altitude_m));
    out.push_back(in_metres("apogee_altitude_km", "km", el(7) / 1e3, el(7) - *o.apogee_altitude_m));
  }
  if (o.inclination_rad) {
    const double di = el(3) - *o.inclination_rad;
    out.push_back({"inclination_deg", "deg", el(3) * units::deg_per_rad, a * di,
                   std::abs(di) * units::deg_per_rad <= t.tolerance_deg});
  }
  return out;
}

/// The conditions of a mission's nominal (RK4 at step_s), their residuals
/// in metres (entries past the conditions zero) and whether all hold.
struct Residual {
  ConditionVector metres = ConditionVector::Zero();
  bool within = false;
  std::vector<Condition> conditions;
};

template <typename T>
Residual residual(const Targeting& t, const Mission<T>& m, T step_s) {
  const NavState<T> x = propagate_nominal(m, step_s);
  const T re = m.constants.earth_radius_m;
  Residual r;
  r.conditions = conditions(t, orbit_elements(x.r_i, x.v_i, m.constants.mu_m3_s2, re), re);
  r.within = true;
  for (std::size_t k = 0; k < r.conditions.size(); ++k) {
    r.metres(Eigen::Index(k)) = r.conditions[k].residual_m;
    r.within = r.within && r.conditions[k].within;
  }
  if (!r.metres.allFinite()) r.within = false;
  return r;
}

/// The scale of a parameter in the least-length step (output units); its
/// central-difference step is 1e-4 of it.
inline double free_scale(FreeKind k) {
  switch (k) {
    case FreeKind::burn_s:
    case FreeKind::coast_s: return 1.0;
    case FreeKind::roll_rate:
    case FreeKind::pitch_rate:
    case FreeKind::yaw_rate: return 0.01;
    default: return 1.0;
  }
}

/// A trial point is admissible when its burns are positive, its coasts not
/// negative and its elevation inside (0, 180) deg; a flight that then falls
/// below the surface throws NumericalError (propagate).
template <typename T>
bool admissible(const Mission<T>& m) {
  for (const Staged& s : m.vehicle.stages)
    if (!(s.burn_s > 0) || !(s.coast_s >= 0)) return false;
  return m.elevation_rad > 0 && m.elevation_rad < units::pi;
}

}  // namespace detail

namespace detail {

/// Targeting's state and its two ends: the free parameters' values x and
/// scales, the residual there, and how a failure reads.
template <typename T>
struct TargetingRun {
  using VectorX = Eigen::Matrix<T, Eigen::Dynamic, 1>;
  const Mission<T>& base;
  const Targeting& t;
  T step_s;
  VectorX x, scale;
  Residual r;

  TargetingRun(const Mission<T>& base_, const Targeting& t_, T step_s_)
      : base(base_), t(t_), step_s(step_s_), x(Eigen::Index(t_.free.size())), scale(Eigen::Index(t_.free.size())) {
    for (Eigen::Index j = 0; j < x.size(); ++j) {
      x(j) = free_value(base, t.free[std::size_t(j)]);
      scale(j) = free_scale(t.free[std::size_t(j)].kind);
    }
    r = residual_at(x);
  }

  Residual residual_at(const VectorX& at) const { return residual(t, with_free_values(base, t.free, at), step_s); }
  bool admissible_at(const VectorX& at) const { return admissible(with_free_values(base, t.free, at)); }

  TargetingError failure(int iterations, const std::string& why) const {
    std::ostringstream s;
    s.precision(6);
    s << "targeting did not converge after " << iterations << " iterations (" << why << "): residual "
      << r.metres.norm() << " m (tolerances " << t.tolerance_m << " m, " << t.tolerance_deg << " deg)";
    return TargetingError(s.str());
  }
};

/// The Newton step of least scaled length at run.x: with the central-
/// difference Jacobian Js = J diag(scale) (steps 1e-4 of each parameter's
/// scale), the solution of Js q = -r closest to 0, q = Js' (Js Js')^-1
/// (-r), and dx = diag(scale) q. The c x c system is solved in a fixed
/// 4 x 4 one (identity past the conditions), so no dynamic-size product
/// appears.
template <typename T>
typename TargetingRun<T>::VectorX newton_step(const TargetingRun<T>& run, int it) {
  using Matrix4 = Eigen::Matrix<T, max_conditions, max_conditions>;
  using Conditions = Eigen::Matrix<T, max_conditions, 1>;
  const Eigen::Index n = run.x.size(), c = Eigen::Index(run.t.orbit.condition_count());
  std::vector<Conditions> Js(static_cast<std::size_t>(n));
  for (Eigen::Index j = 0; j < n; ++j) {
    const T h = T(1e-4) * run.scale(j);
    typename TargetingRun<T>::VectorX hi = run.x, lo = run.x;
    hi(j) += h;
    lo(j) -= h;
    if (!run.admissible_at(hi) || !run.admissible_at(lo))
      throw run.failure(it, run.t.free[std::size_t(j)].name + " at the edge of its range");
    try {
      Js[std::size_t(j)] = run.scale(j) * (run.residual_at(hi).metres - run.residual_at(lo).metres) / (2 * h);
    } catch (const NumericalError& e) {
      throw run.failure(it, std::string("a flight of the Jacobian failed: ") + e.what());
    }
  }
  Matrix4 A = Matrix4::Zero();
  for (const Conditions& col : Js) A += col * col.transpose();
  for (Eigen::Index k = c; k < max_conditions; ++k) A(k, k) = 1;
  const Conditions y = A.ldlt().solve(Conditions(-run.r.metres));
  typename TargetingRun<T>::VectorX dx(n);
  for (Eigen::Index j = 0; j < n; ++j) dx(j) = run.scale(j) * Js[std::size_t(j)].dot(y);
  if (!dx.allFinite()) throw run.failure(it, "the Jacobian is not finite or not of full rank");
  return dx;
}

/// Moves run.x along dx, the step halved (up to 30 times) until the
/// residual's norm falls; false when no step does.
template <typename T>
bool line_search(TargetingRun<T>& run, const typename TargetingRun<T>::VectorX& dx) {
  T lambda = 1;
  for (int halving = 0; halving < 30; ++halving, lambda /= 2) {
    const typename TargetingRun<T>::VectorX trial = run.x + lambda * dx;
    if (!run.admissible_at(trial)) continue;
    Residual rt;
    try {
      rt = run.residual_at(trial);
    } catch (const NumericalError&) {
      continue;  // the trial flight fell below the surface: a shorter step
    }
    if (rt.metres.allFinite() && rt.metres.norm() < run.r.metres.norm()) {
      run.x = trial;
      run.r = rt;
      return true;
    }
  }
  return false;
}

}  // namespace detail

/// Solves for the free parameters so that the nominal (RK4 at step_s)
/// injects into the target orbit. Newton with a central-difference
/// Jacobian (steps 1e-4 of each parameter's scale); the step is the
/// least-squares solution of least scaled length, halved (up to 30 times)
/// until the residual's norm falls.
/// @return the solved mission, its iterations, and each parameter and
/// condition before and after
/// @throws TargetingError after max_iterations or when no shorter step
/// helps; a parameter at the edge of its range or a failed flight is said
template <typename T>
TargetingResult target(const Mission<T>& base, const Targeting& t, T step_s) {
  static_assert(std::is_same_v<T, double>, "targeting is computed in double");
  detail::TargetingRun<T> run(base, t, step_s);
  const typename detail::TargetingRun<T>::VectorX x0 = run.x;
  const std::vector<detail::Condition> initial = run.r.conditions;
  if (!run.r.metres.allFinite()) throw run.failure(0, "the initial nominal gives no orbit");
  int it = 0;
  for (; !run.r.within; ++it) {
    if (it >= t.max_iterations) throw run.failure(it, "max_iterations reached");
    if (!detail::line_search(run, detail::newton_step(run, it)))
      throw run.failure(it + 1, "no step along the Newton direction lowers the residual");
  }
  TargetingResult out;
  out.mission = with_free_values(base, t.free, run.x);
  out.iterations = it;
  for (Eigen::Index j = 0; j < run.x.size(); ++j) {
    const FreeParameter& p = t.free[std::size_t(j)];
    out.rows.push_back({p.name, x0(j), run.x(j), free_unit(p.kind)});
  }
  for (std::size_t k = 0; k < run.r.conditions.size(); ++k) {
    const detail::Condition& c = run.r.conditions[k];
    out.rows.push_back({c.item, initial[k].value, c.value, c.unit});
  }
  return out;
}

}  // namespace strapdown
