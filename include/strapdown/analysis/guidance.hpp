#pragma once
/// @file analysis/guidance.hpp
/// The guided nominal: the built-in vehicle flown with the guidance law of
/// nominal/guidance_law.hpp in the loop and perfect navigation, cycle by
/// cycle, its attitude program replaced on the guided stages by the body
/// rates the law commands and its last stage cut off where the law says
/// the target is reached. Every table then flies it as any nominal.

#include "strapdown/errors.hpp"
#include "strapdown/nominal/guidance_law.hpp"
#include "strapdown/nominal/mission.hpp"
#include "strapdown/propagation/nonlinear_flight.hpp"
#include "strapdown/propagation/timeline.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace strapdown {

/// The guided nominal and what its guidance found.
struct GuidedNominal {
  Missiond mission;        ///< the guided flight: the commanded rates, the cutoff
  double cutoff_s = 0.0;   ///< the time of cutoff (injection)
  double margin_s = 0.0;   ///< burn time left in the last stage at cutoff
  double margin_kg = 0.0;  ///< propellant left at cutoff
  Vector3d residual = Vector3d::Zero();  ///< of the flown cutoff: radius (m), speed, radial speed (m/s)
  int cycles = 0;          ///< guidance cycles flown
  int solves = 0;          ///< cycles at which Newton's method moved the plan
};

/// The body rates (no roll) that turn the thrust axis (body x) of C from
/// where it points to the inertial unit direction d in cycle_s.
inline Vector3d steering_rates(const Matrix3d& C, const Vector3d& d, double cycle_s) {
  const Vector3d d_b = C.transpose() * d;
  const Vector3d axis(0.0, -d_b(2), d_b(1));  // e_x x d_b
  const double s = axis.norm();
  if (s == 0.0) return Vector3d::Zero();
  return axis / s * (std::atan2(s, d_b(0)) / cycle_s);
}

namespace detail {

/// The intervals of m between t0 and t1 (events of m both).
inline std::vector<Interval<double>> intervals_within(const Missiond& m, double t0, double t1) {
  std::vector<Interval<double>> out;
  for (const Interval<double>& iv : event_intervals(m))
    if (iv.begin_s >= t0 - 1e-9 && iv.end_s <= t1 + 1e-9) out.push_back(iv);
  if (out.empty()) throw std::logic_error("guided_nominal: no interval between two of its events");
  return out;
}

/// The truth of m flown by RK4 at step_s from x at t0 to t1 (the flight
/// of fly_truth between two of its events, to the bit).
inline NavLanes<double> fly_truth_between(const Missiond& m, const NavLanes<double>& x, double t0, double t1,
                                          double step_s) {
  IndicatedSystem<Missiond, double> sys(m, {nullptr});
  return fly_system_from(sys, make_timeline(intervals_within(m, t0, t1), step_s), x, surface_radius(m));
}

}  // namespace detail

/// The guided nominal of `base` with guidance g, flown by RK4 at step_s.
/// The guided stages' program segments are replaced by one rate segment
/// per cycle; the last stage's cutoff_s is set.
/// @throws std::invalid_argument for guided stages other than the last ones
/// or with a coast; TargetingError when the law does not converge or the
/// cutoff comes after the propellant runs out (naming the shortfall).
inline GuidedNominal guided_nominal(const Missiond& base, const Guidance& g, double step_s) {
  check_guided_stages(base.vehicle, g);
  GuidedNominal out;
  Missiond& m = out.mission;
  m = base;
  const std::vector<Phase<double>> phases = m.vehicle.phases();
  double t_g = 0.0;  // the first guided burn's start
  for (const Phase<double>& p : phases)
    if (p.burning() && p.stage == g.stages.front()) t_g = p.begin_s;
  const std::size_t last = g.stages.back();
  const double ignition = phases.back().begin_s, limit = phases.back().end_s;
  std::vector<RateSegment<double>> kept;
  for (RateSegment<double> s : m.program.segments)
    if (s.from_s < t_g) {
      s.to_s = std::min(s.to_s, t_g);
      kept.push_back(s);
    }
  m.program.segments = kept;
  NavLanes<double> x = IndicatedSystem<Missiond, double>(m, {nullptr}).initial_state();
  if (t_g > 0.0) x = detail::fly_truth_between(m, x, 0.0, t_g, step_s);
  SteeringPlan plan;
  for (double tj = t_g;; tj += g.cycle_s) {
    const NavState<double> nav = nav_state(x, 0);
    const GuidedState s{tj, nav.r_i, nav.v_i, nav.C_ib.col(0)};
    if (out.cycles == 0) plan = initial_plan(s, limit);
    if (out.cycles == 0 || plan.cutoff_s - tj > g.terminal_s) {
      const SteeringPlan before = plan;
      plan = solve_steering(m, plan, s, g, std::max(step_s, 0.1 * g.cycle_s));
      out.solves += before.a != plan.a || before.b != plan.b || before.cutoff_s != plan.cutoff_s;
    }
    ++out.cycles;
    if (plan.cutoff_s <= ignition) {
      std::ostringstream msg;
      msg << "guidance: the law cuts off at " << plan.cutoff_s << " s, before stage '" << m.vehicle.stages[last].name
          << "' ignites (" << ignition << " s): guide fewer stages or aim higher";
      throw TargetingError(msg.str());
    }
    const double end = std::min(tj + g.cycle_s, plan.cutoff_s);
    const Vector3d w_b = steering_rates(nav.C_ib, plan.direction(tj + g.cycle_s), g.cycle_s);
    m.program.segments.push_back({tj, tj + g.cycle_s, w_b});
    m.vehicle.stages[last].cutoff_s = plan.cutoff_s - ignition;
    x = detail::fly_truth_between(m, x, tj, end, step_s);
    if (end >= plan.cutoff_s) break;
  }
  out.cutoff_s = plan.cutoff_s;
  m.program.segments.back().to_s = std::min(m.program.segments.back().to_s, out.cutoff_s);
  const Staged& stage = m.vehicle.stages[last];
  out.margin_s = limit - out.cutoff_s;
  out.margin_kg = (stage.mass_t(stage.cutoff_s) - stage.burnout_mass_t) * 1e3;
  const NavState<double> end = nav_state(x, 0);
  out.residual = guidance_residual(end.r_i, end.v_i, g.target);
  if (out.margin_s < 0.0) {
    std::ostringstream msg;
    msg << "guidance: the guided nominal runs out of propellant " << -out.margin_s
        << " s before cutoff (stage '" << stage.name << "' burns out at " << limit << " s, the target needs "
        << out.cutoff_s << " s)";
    throw TargetingError(msg.str());
  }
  return out;
}

}  // namespace strapdown
