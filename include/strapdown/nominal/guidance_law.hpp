#pragma once
/// @file nominal/guidance_law.hpp
/// Closed-loop guidance of the built-in vehicle's last stages: a
/// linear-tangent predictor-corrector (docs/model.md section 9). The law
/// steers the thrust axis along
///   u(t) = (e1 + (a + b (t - t0)) e2) / |...|,
/// tan(pitch above e1) linear in time, in a plane fixed in inertial space at
/// the first guided cycle t0 (e1 the local horizontal downrange there, e2
/// the radial), and cuts the engine at t_c. The vehicle follows the law
/// cycle by cycle: at each cycle boundary t_j it turns its thrust axis at a
/// constant body rate (no roll) from where it points to u(t_j + cycle),
/// reaching it at the cycle's end, so its axis moves along the great circle
/// between the two (a slerp). Every cycle the law is solved again from the
/// navigated state: the predictor integrates the translational equations
///   R' = V,  V' = (T g0 / m(t)) d(t) + g(R)
/// to t_c with that very steering d(t), and Newton's method on (a, b, t_c),
/// by central differences of the predictor, drives the cutoff's radius,
/// speed and radial velocity onto the target's. Terminal phase: with less
/// than `terminal_s` to go the rate b is held (the radius's sensitivity to
/// a and b vanishes as t_go^2, so they would part from each other) and a
/// and the cutoff time are solved again, every cycle, for the target's
/// speed and radial speed; in the last cycle the cutoff time alone. Linear-tangent steering is the optimal thrust direction in a
/// uniform field (Bryson and Ho, Applied Optimal Control, sect. 2.7); the
/// round Earth's departure from it over a burn costs propellant, not the
/// hit, since the predictor is the flight's own equations.

#include "strapdown/errors.hpp"
#include "strapdown/nominal/gravity.hpp"
#include "strapdown/nominal/mission.hpp"
#include "strapdown/types.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace strapdown {

/// The state a guided stage steers to at cutoff (SI).
struct GuidanceTarget {
  double radius_m = 0.0;         ///< distance from the Earth's centre
  double speed_m_s = 0.0;        ///< inertial speed
  double flight_path_rad = 0.0;  ///< angle of the velocity above the local horizontal
  /// The radial velocity the target asks for, m/s.
  double radial_speed_m_s() const { return speed_m_s * std::sin(flight_path_rad); }
};

/// Which stages the guidance steers (indices into Vehicle::stages: the
/// vehicle's last ones, in firing order), to which target, how often.
struct Guidance {
  std::vector<std::size_t> stages;
  GuidanceTarget target;
  double cycle_s = 1.0;      ///< the law's update interval
  double terminal_s = 5.0;   ///< below this time to go, b is held (a and the cutoff still solved)
  int max_iterations = 50;   ///< Newton's iterations at one solve
  /// The predictor's RK4 step, at most (each cycle in equal steps): its
  /// error is taken up cycle by cycle as the time to go shrinks.
  double predictor_step_s = 1.0;
  /// Residuals at which a solution is taken: radius (m), speed and radial
  /// speed (m/s).
  double tolerance_m = 1e-3, tolerance_m_s = 1e-6;
};

/// Throws std::invalid_argument unless the guided stages are the vehicle's
/// last, in firing order, with no coast between or after them.
inline void check_guided_stages(const Vehicled& v, const Guidance& g) {
  if (g.stages.empty()) throw std::invalid_argument("guidance: no stage is guided");
  for (std::size_t k = 0; k < g.stages.size(); ++k)
    if (g.stages[k] != v.stages.size() - g.stages.size() + k)
      throw std::invalid_argument("guidance: the guided stages must be the vehicle's last ones, in firing order");
  for (std::size_t k : g.stages)
    if (v.stages[k].coast_s > 0.0)
      throw std::invalid_argument("guidance: a guided stage must not coast after its burn (stage '" +
                                  v.stages[k].name + "')");
  if (!(g.cycle_s > 0.0)) throw std::invalid_argument("guidance: the cycle must be a positive time");
}

/// The law's parameters: the plane (e1, e2), tan(pitch) = a + b (t - t0),
/// cutoff at cutoff_s.
struct SteeringPlan {
  Vector3d e1 = Vector3d::UnitX(), e2 = Vector3d::UnitZ();
  double t0 = 0.0;
  double a = 0.0, b = 0.0;
  double cutoff_s = 0.0;

  /// The thrust direction the law asks for at t (inertial, unit).
  Vector3d direction(double t) const { return (e1 + (a + b * (t - t0)) * e2).normalized(); }
};

/// A guided vehicle's state at a cycle boundary: time, position, velocity
/// and where its thrust axis points (inertial).
struct GuidedState {
  double t_s = 0.0;
  Vector3d r_i, v_i, x_i;
  /// The sensed specific force's magnitude over the vehicle model's thrust
  /// acceleration, at the end of the last cycle (1 without one): the
  /// predictor's thrust is scaled by it, as explicit guidance measures its
  /// acceleration (PEG's tau from the sensed a).
  double thrust_scale = 1.0;
};

/// The great circle from unit d0 to unit d1: its point a fraction s of the
/// way, (sin((1 - s) angle) d0 + sin(s angle) d1) / sin(angle). The angle
/// and its sine are taken once for the many points a cycle needs, and a
/// sine whose argument is 0, the angle or the other one's is not taken
/// again (the cycle's ends and middle: the same bits, fewer sines).
class Slerp {
 public:
  Slerp(const Vector3d& d0, const Vector3d& d1)
      : d0_(d0), d1_(d1), angle_(std::atan2(d0.cross(d1).norm(), d0.dot(d1))),
        sin_angle_(angle_ < 1e-12 ? 0.0 : std::sin(angle_)) {}
  Vector3d operator()(double s) const {
    if (angle_ < 1e-12) return d0_;
    const double x0 = (1.0 - s) * angle_, x1 = s * angle_;
    const double s0 = sine(x0), s1 = x1 == x0 ? s0 : sine(x1);
    return (s0 * d0_ + s1 * d1_) / sin_angle_;
  }

 private:
  double sine(double x) const { return x == angle_ ? sin_angle_ : x == 0.0 ? 0.0 : std::sin(x); }

  Vector3d d0_, d1_;
  double angle_, sin_angle_;
};

/// The point a fraction s of the way along the great circle from unit d0
/// to unit d1.
inline Vector3d slerp(const Vector3d& d0, const Vector3d& d1, double s) { return Slerp(d0, d1)(s); }

/// The cutoff's radius, speed and radial speed less the target's.
inline Vector3d guidance_residual(const Vector3d& r, const Vector3d& v, const GuidanceTarget& target) {
  return Vector3d(r.norm() - target.radius_m, v.norm() - target.speed_m_s,
                  r.dot(v) / r.norm() - target.radial_speed_m_s());
}

namespace detail {

/// The thrust acceleration of `vehicle` at t, its last stage's burn
/// extended past its propellant to t (so that the predictor is smooth in
/// t_c; a solution beyond the propellant is refused afterwards).
inline double guided_thrust(const Vehicled& vehicle, double t, double g0) {
  double begin = 0.0;
  for (std::size_t k = 0; k < vehicle.stages.size(); ++k) {
    const Staged& s = vehicle.stages[k];
    const bool last = k + 1 == vehicle.stages.size();
    if (t < begin + s.burn_s || last) return s.thrust_tf * g0 / s.mass_t(t - begin);
    begin += s.burn_s + s.coast_s;
    if (t < begin) return 0.0;
  }
  return 0.0;
}

}  // namespace detail

/// The state at the plan's cutoff of a vehicle guided by `plan` from s
/// (a cycle boundary), cycles of cycle_s, by RK4 of the translational
/// equations at most step_s per step (each cycle in equal steps).
/// Returns (R, V) in a 6-vector.
inline Vector6<double> predict_cutoff(const Missiond& m, const SteeringPlan& plan, const GuidedState& s,
                                      double cycle_s, double step_s) {
  Vector3d r = s.r_i, v = s.v_i, d0 = s.x_i;
  const double g0 = m.constants.g0_m_s2;
  const auto accel = [&](double t, const Vector3d& rr, const Vector3d& d) {
    Vector3d g;
    gravity_acceleration(m.gravity, m.constants, rr.data(), g.data());
    return Vector3d(s.thrust_scale * detail::guided_thrust(m.vehicle, t, g0) * d + g);
  };
  for (double tj = s.t_s; tj < plan.cutoff_s; tj += cycle_s) {
    const double end = std::min(tj + cycle_s, plan.cutoff_s);
    const Vector3d d1 = plan.direction(tj + cycle_s);
    const int n = std::max(1, int(std::ceil((end - tj) / step_s - 1e-9)));
    const double h = (end - tj) / n;
    const Slerp arc(d0, d1);
    const auto dir = [&](double t) { return arc((t - tj) / cycle_s); };
    for (int k = 0; k < n; ++k) {
      const double t = tj + k * h;
      const Vector3d a1 = accel(t, r, dir(t));
      const Vector3d r2 = r + h / 2 * v, v2 = v + h / 2 * a1;
      const Vector3d mid = dir(t + h / 2);
      const Vector3d a2 = accel(t + h / 2, r2, mid);
      const Vector3d r3 = r + h / 2 * v2, v3 = v + h / 2 * a2;
      const Vector3d a3 = accel(t + h / 2, r3, mid);
      const Vector3d r4 = r + h * v3, v4 = v + h * a3;
      const Vector3d a4 = accel(t + h, r4, dir(t + h));
      r += h / 6 * (v + 2 * (v2 + v3) + v4);
      v += h / 6 * (a1 + 2 * (a2 + a3) + a4);
    }
    d0 = d1;
  }
  Vector6<double> out;
  out.head<3>() = r;
  out.tail<3>() = v;
  return out;
}

/// The plan's residual at cutoff (guidance_residual of predict_cutoff).
inline Vector3d plan_residual(const Missiond& m, const SteeringPlan& plan, const GuidedState& s, const Guidance& g,
                              double step_s) {
  const Vector6<double> c = predict_cutoff(m, plan, s, g.cycle_s, step_s);
  return guidance_residual(c.head<3>(), c.tail<3>(), g.target);
}

/// Whether a residual is within the guidance's tolerances.
inline bool within_tolerance(const Vector3d& res, const Guidance& g) {
  return std::abs(res(0)) <= g.tolerance_m && std::abs(res(1)) <= g.tolerance_m_s &&
         std::abs(res(2)) <= g.tolerance_m_s;
}

/// Solves the law from s, starting from `plan`: Newton's method on (a, b,
/// t_c) with a central-difference Jacobian (steps 1e-6, 1e-8 /s, 1e-3 s)
/// and a halved step while the scaled residual (radius / 100 m, speeds in
/// m/s) does not fall. With `jacobian` (the previous cycle's, kept by the
/// caller; zero for none) the iterations start with it, as a chord method,
/// and fresh ones are taken from the first step that does not make the
/// residual fall to a quarter (within four halvings); the last one taken is
/// left there. The
/// solution is the same to the tolerances; the predictions per cycle fall
/// from about eight to two.
/// @throws TargetingError naming the residuals when it does not converge.
inline SteeringPlan solve_steering(const Missiond& m, SteeringPlan plan, const GuidedState& s, const Guidance& g,
                                   double step_s, Eigen::Matrix3d* jacobian = nullptr) {
  const auto set = [](SteeringPlan p, const Vector3d& x) {
    p.a = x(0);
    p.b = x(1);
    p.cutoff_s = x(2);
    return p;
  };
  const auto scaled = [](const Vector3d& r) { return Vector3d(r(0) / 100.0, r(1), r(2)).norm(); };
  Vector3d x(plan.a, plan.b, plan.cutoff_s);
  Vector3d res = plan_residual(m, plan, s, g, step_s);
  const Vector3d steps(1e-6, 1e-8, 1e-3);
  const auto fresh_jacobian = [&] {
    Eigen::Matrix3d J;
    for (int j = 0; j < 3; ++j) {
      Vector3d xp = x, xm = x;
      xp(j) += steps(j);
      xm(j) -= steps(j);
      J.col(j) = (plan_residual(m, set(plan, xp), s, g, step_s) - plan_residual(m, set(plan, xm), s, g, step_s)) /
                 (2 * steps(j));
    }
    return J;
  };
  bool kept = jacobian && !jacobian->isZero(0.0);  // a chord step with the caller's
  Eigen::Matrix3d J = kept ? *jacobian : Eigen::Matrix3d::Zero();
  for (int it = 0; it < g.max_iterations; ++it) {
    if (within_tolerance(res, g)) break;
    if (!kept) J = fresh_jacobian();
    const Vector3d dx = J.fullPivLu().solve(-res);
    double lambda = 1.0;
    bool fell = false, fast = false;
    for (int half = 0; half < (kept ? 4 : 30); ++half, lambda /= 2) {
      Vector3d xn = x + lambda * dx;
      xn(2) = std::max(xn(2), s.t_s + 1e-3);  // the cutoff after now
      const Vector3d rn = plan_residual(m, set(plan, xn), s, g, step_s);
      if (rn.allFinite() && scaled(rn) < scaled(res)) {
        fast = scaled(rn) < 0.25 * scaled(res);
        x = xn;
        res = rn;
        fell = true;
        break;
      }
    }
    if (!fell && kept) --it;  // the kept Jacobian failed: the same iteration with a fresh one
    kept = kept && fast;      // and a fresh one from here unless it is still converging fast
  }
  if (jacobian && !J.isZero(0.0)) *jacobian = J;
  if (within_tolerance(res, g)) return set(plan, x);
  std::ostringstream msg;
  msg << "guidance: the law does not reach the target from t = " << s.t_s << " s after " << g.max_iterations
      << " iterations (residuals: radius " << res(0) << " m, speed " << res(1) << " m/s, radial speed " << res(2)
      << " m/s); the target may be beyond the vehicle's reach";
  throw TargetingError(msg.str());
}

/// The terminal phase's solve from s: the steering held, the cutoff time
/// moved by Newton's method (a central difference of 1e-3 s) until the
/// predicted cutoff speed is the target's within tolerance_m_s; already
/// past it 1 ms from now (a cutoff that falls just after a cycle's start),
/// the cutoff then.
/// @throws TargetingError naming the speed residual when it does not converge.
inline SteeringPlan solve_cutoff(const Missiond& m, SteeringPlan plan, const GuidedState& s, const Guidance& g,
                                 double step_s) {
  const auto speed_residual = [&](double t_c) {
    SteeringPlan p = plan;
    p.cutoff_s = t_c;
    return plan_residual(m, p, s, g, step_s)(1);
  };
  double res = speed_residual(plan.cutoff_s);
  for (int it = 0; it < g.max_iterations && std::abs(res) > g.tolerance_m_s; ++it) {
    const double h = 1e-3;
    const double slope = (speed_residual(plan.cutoff_s + h) - speed_residual(plan.cutoff_s - h)) / (2 * h);
    if (!(slope > 0.0)) break;  // the speed no longer grows: no cutoff reaches it
    plan.cutoff_s = std::max(plan.cutoff_s - res / slope, s.t_s + 1e-3);
    res = speed_residual(plan.cutoff_s);
  }
  if (std::abs(res) <= g.tolerance_m_s) return plan;
  // Past the target's speed at the earliest cutoff (1 ms from now): cut
  // off then; the miss is at most the thrust acceleration times 1 ms.
  if (res > 0.0 && plan.cutoff_s <= s.t_s + 1e-3) return plan;
  std::ostringstream msg;
  msg << "guidance: the terminal phase from t = " << s.t_s << " s finds no cutoff at the target's speed (residual "
      << res << " m/s)";
  throw TargetingError(msg.str());
}

/// What the law solves at a cycle starting at t_s, its plan cutting off at
/// cutoff_s: the steering (a, b, t_c) at the first cycle and with more
/// than terminal_s to go; the terminal phase's (a, t_c) with more than a
/// cycle to go; else the cutoff t_c alone.
enum class LawSolve { steering, terminal, cutoff };
inline LawSolve law_solve(const Guidance& g, double t_s, double cutoff_s, bool first) {
  if (first || cutoff_s - t_s > g.terminal_s) return LawSolve::steering;
  return cutoff_s - t_s > g.cycle_s ? LawSolve::terminal : LawSolve::cutoff;
}

/// The terminal phase's solve from s with more than a cycle to go: the
/// rate b held, Newton's method on (a, t_c) (central differences of 1e-6
/// and 1e-3 s, the step halved while the residual does not fall) until
/// the predicted cutoff speed and radial speed are the target's within
/// tolerance_m_s. The radius is no longer steered: with t_go seconds left
/// it moves by the radial speed's change times t_go / 2 at most, while a
/// keeps what the law cannot see (a thrust misaligned in pitch) off the
/// radial speed. With a cycle or less to go (the vehicle would not turn
/// onto a new command before cutoff) the law solves the cutoff alone
/// (solve_cutoff; law_solve says which).
/// @throws TargetingError naming the residuals when it does not converge.
inline SteeringPlan solve_terminal(const Missiond& m, SteeringPlan plan, const GuidedState& s, const Guidance& g,
                                   double step_s) {
  const auto set = [&](const Eigen::Vector2d& x) {
    SteeringPlan p = plan;
    p.a = x(0);
    p.cutoff_s = x(1);
    return p;
  };
  const auto residual = [&](const Eigen::Vector2d& x) {
    return Eigen::Vector2d(plan_residual(m, set(x), s, g, step_s).tail<2>());
  };
  Eigen::Vector2d x(plan.a, plan.cutoff_s), res = residual(x);
  const Eigen::Vector2d steps(1e-6, 1e-3);
  for (int it = 0; it < g.max_iterations && res.cwiseAbs().maxCoeff() > g.tolerance_m_s; ++it) {
    Eigen::Matrix2d J;
    for (int j = 0; j < 2; ++j) {
      Eigen::Vector2d xp = x, xm = x;
      xp(j) += steps(j);
      xm(j) -= steps(j);
      J.col(j) = (residual(xp) - residual(xm)) / (2 * steps(j));
    }
    const Eigen::Vector2d dx = J.fullPivLu().solve(-res);
    bool fell = false;
    double lambda = 1.0;
    for (int half = 0; half < 30 && !fell; ++half, lambda /= 2) {
      Eigen::Vector2d xn = x + lambda * dx;
      xn(1) = std::max(xn(1), s.t_s + 1e-3);  // the cutoff after now
      const Eigen::Vector2d rn = residual(xn);
      if (rn.allFinite() && rn.norm() < res.norm()) x = xn, res = rn, fell = true;
    }
    if (!fell) break;
  }
  if (res.cwiseAbs().maxCoeff() <= g.tolerance_m_s) return set(x);
  std::ostringstream msg;
  msg << "guidance: the terminal phase from t = " << s.t_s << " s finds no cutoff at the target's speed and radial "
      << "speed (residuals " << res(0) << " m/s, " << res(1) << " m/s)";
  throw TargetingError(msg.str());
}

/// The law's first plan at the first guided cycle s: the plane of R and
/// the thrust axis there, the pitch held (b = 0), cutoff at the guided
/// stages' burnout `burnout_s`.
inline SteeringPlan initial_plan(const GuidedState& s, double burnout_s) {
  SteeringPlan p;
  p.e2 = s.r_i.normalized();
  Vector3d h = s.x_i - s.x_i.dot(p.e2) * p.e2;
  if (h.norm() < 1e-9 * s.x_i.norm()) h = s.v_i - s.v_i.dot(p.e2) * p.e2;  // the axis vertical: along V
  p.e1 = h.normalized();
  p.t0 = s.t_s;
  p.a = s.x_i.dot(p.e2) / s.x_i.dot(p.e1);
  p.b = 0.0;
  p.cutoff_s = burnout_s;
  return p;
}

}  // namespace strapdown
