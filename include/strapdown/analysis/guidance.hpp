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
#include "strapdown/nominal/vehicle.hpp"
#include "strapdown/pack.hpp"
#include "strapdown/propagation/nonlinear_flight.hpp"
#include "strapdown/propagation/timeline.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <type_traits>
#include <utility>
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
  double first_cycle_s = 0.0;  ///< the first guided cycle's start (the first guided ignition)
  SteeringPlan plan;       ///< the law's plan in force at cutoff
  /// The plan the law started from at the first cycle (its plane is the
  /// flight software's constant; fly_guided starts from it).
  SteeringPlan first_plan;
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

/// The intervals of m between t0 and t1, an interval across either cut
/// there (a dispersed vehicle's events are not the guidance clock's).
inline std::vector<Interval<double>> intervals_within(const Missiond& m, double t0, double t1) {
  std::vector<Interval<double>> out;
  for (Interval<double> iv : event_intervals(m)) {
    const bool inside = iv.begin_s >= t0 - 1e-9 && iv.end_s <= t1 + 1e-9;
    if (!inside && (iv.end_s <= t0 + 1e-9 || iv.begin_s >= t1 - 1e-9)) continue;
    if (!inside) {
      iv.begin_s = std::max(iv.begin_s, t0);
      iv.end_s = std::min(iv.end_s, t1);
    }
    out.push_back(iv);
  }
  if (out.empty()) throw std::logic_error("guided flight: no interval between two of its events");
  return out;
}

/// What lane l of sys's computers senses at t (the end of the interval it
/// flew last) of the thrust acceleration, over what m's vehicle model
/// gives there: |f_b| measured / (T g0 / m) (1 where the model has no
/// thrust, or where the sensed thrust is below half the model's: a
/// dispersed engine not yet lit, whose thrust the law then takes from the
/// model until it senses it). With no errors, exactly 1 (sqrt(a^2) is a).
template <typename T>
double sensed_thrust_scale(const IndicatedSystem<Missiond, T>& sys, const Missiond& m, double t, int l) {
  const typename IndicatedSystem<Missiond, T>::Measured f = sys.measured(t, 2);
  const double sensed = std::sqrt(lane(f.f[0], l) * lane(f.f[0], l) + lane(f.f[1], l) * lane(f.f[1], l) +
                                  lane(f.f[2], l) * lane(f.f[2], l));
  Interval<double> iv;
  iv.begin_s = iv.end_s = t - 1e-6;
  const double model = m.vehicle.thrust_acceleration(m.segment(iv).phase, t, m.constants.g0_m_s2);
  return model > 0.0 && sensed >= 0.5 * model ? sensed / model : 1.0;
}

/// A guided flight's end: the mission flown (the commanded rates, the
/// cutoff), every lane's state at cutoff, the plan in force.
template <typename T>
struct GuidanceLoop {
  Missiond mission;
  NavLanes<T> x;
  SteeringPlan plan, first_plan;
  int cycles = 0, solves = 0;
  double limit_s = 0.0;  ///< the last stage's burnout (the propellant limit)
  double first_cycle_s = 0.0;
};

/// Flies `base` with guidance g in the loop by RK4 at step_s, cycle by
/// cycle: the lanes of T are the navigation computers of IndicatedSystem
/// with packages `errors` (none: the truth), all flying the body rates the
/// law commands from lane `guided`'s navigated state and attitude (the
/// vehicle steers by its computed attitude: the truth's rates are the
/// commanded ones). One system flies the whole flight; the mission it
/// reads gains a rate segment per cycle and its cutoff as the law moves it.
/// With `unguided`, the state at the first guided cycle t_g is
/// unguided(mission, t_g) instead of this system's flight to t_g. With
/// `nominal_plan`, the law's plane is that plan's (the guided nominal's: a
/// constant of the flight software) and its first solve starts from it;
/// without, both come from the first cycle's state (initial_plan).
template <typename T>
GuidanceLoop<T> fly_guidance_loop(const Missiond& base, const Guidance& g, double step_s,
                                  const std::vector<const InstrumentErrorsd*>& errors, int guided,
                                  const std::function<NavLanes<T>(const Missiond&, double)>& unguided = {},
                                  const SteeringPlan* nominal_plan = nullptr, const Vehicled* flown = nullptr) {
  check_guided_stages(base.vehicle, g);
  GuidanceLoop<T> out;
  Missiond& m = out.mission;
  m = base;
  if (flown) m.vehicle = *flown;
  // The flight software's clock and model: base's vehicle (the law's
  // predictor, the thrust it senses against); the flight: m's.
  const std::vector<Phase<double>> phases = base.vehicle.phases();
  double t_g = 0.0;  // the first guided burn's start
  for (const Phase<double>& p : phases)
    if (p.burning() && p.stage == g.stages.front()) t_g = p.begin_s;
  const std::size_t last = g.stages.back();
  const double ignition = phases.back().begin_s;
  const double flown_ignition = m.vehicle.phases().back().begin_s;
  out.limit_s = m.vehicle.phases().back().end_s;
  out.first_cycle_s = t_g;
  std::vector<RateSegment<double>> kept;
  for (RateSegment<double> s : m.program.segments)
    if (s.from_s < t_g) {
      s.to_s = std::min(s.to_s, t_g);
      kept.push_back(s);
    }
  m.program.segments = kept;
  IndicatedSystem<Missiond, T> sys(m, errors);
  const double surface = std::is_same_v<T, double> ? surface_radius(m) : 0.0;
  const auto fly = [&](const NavLanes<T>& x, double t0, double t1) {
    return fly_system_from(sys, make_timeline(intervals_within(m, t0, t1), step_s), x, surface);
  };
  out.x = sys.initial_state();
  if (unguided) out.x = unguided(m, t_g);
  else if (t_g > 0.0) out.x = fly(out.x, 0.0, t_g);
  SteeringPlan& plan = out.plan;
  double thrust_scale = 1.0;  // none measured before the first guided cycle
  Eigen::Matrix3d jacobian = Eigen::Matrix3d::Zero();  // the law's last, for the next cycle's solve
  for (double tj = t_g;; tj += g.cycle_s) {
    const NavState<double> nav = nav_state(out.x, guided);
    const GuidedState s{tj, nav.r_i, nav.v_i, nav.C_ib.col(0), thrust_scale};
    if (out.cycles == 0) out.first_plan = plan = nominal_plan ? *nominal_plan : initial_plan(s, phases.back().end_s);
    const SteeringPlan before = plan;
    const double predictor_step_s = g.predictor_step_s;
    switch (law_solve(g, tj, plan.cutoff_s, out.cycles == 0)) {
      case LawSolve::steering: plan = solve_steering(base, plan, s, g, predictor_step_s, &jacobian); break;
      case LawSolve::terminal: plan = solve_terminal(base, plan, s, g, predictor_step_s); break;
      case LawSolve::cutoff: plan = solve_cutoff(base, plan, s, g, predictor_step_s); break;
    }
    out.solves += before.a != plan.a || before.b != plan.b || before.cutoff_s != plan.cutoff_s;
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
    m.vehicle.stages[last].cutoff_s = plan.cutoff_s - flown_ignition;
    out.x = fly(out.x, tj, end);
    if (end >= plan.cutoff_s) break;
    thrust_scale = sensed_thrust_scale(sys, base, end, guided);
  }
  m.program.segments.back().to_s = std::min(m.program.segments.back().to_s, plan.cutoff_s);
  return out;
}

}  // namespace detail

/// The guided nominal of `base` with guidance g, flown by RK4 at step_s
/// with perfect navigation (detail::fly_guidance_loop of the truth alone).
/// The guided stages' program segments are replaced by one rate segment
/// per cycle; the last stage's cutoff_s is set.
/// @throws std::invalid_argument for guided stages other than the last ones
/// or with a coast; TargetingError when the law does not converge or the
/// cutoff comes after the propellant runs out (naming the shortfall).
inline GuidedNominal guided_nominal(const Missiond& base, const Guidance& g, double step_s) {
  detail::GuidanceLoop<double> loop = detail::fly_guidance_loop<double>(base, g, step_s, {nullptr}, 0);
  GuidedNominal out;
  out.mission = std::move(loop.mission);
  out.cycles = loop.cycles;
  out.solves = loop.solves;
  out.cutoff_s = loop.plan.cutoff_s;
  out.first_cycle_s = loop.first_cycle_s;
  out.plan = loop.plan;
  out.first_plan = loop.first_plan;
  const Staged& stage = out.mission.vehicle.stages[g.stages.back()];
  out.margin_s = loop.limit_s - out.cutoff_s;
  out.margin_kg = (stage.mass_t(stage.cutoff_s) - stage.burnout_mass_t) * 1e3;
  const NavState<double> end = nav_state(loop.x, 0);
  out.residual = guidance_residual(end.r_i, end.v_i, g.target);
  if (out.margin_s < 0.0) {
    std::ostringstream msg;
    msg << "guidance: the guided nominal runs out of propellant " << -out.margin_s << " s before cutoff (stage '"
        << stage.name << "' burns out at " << loop.limit_s << " s, the target needs " << out.cutoff_s << " s)";
    throw TargetingError(msg.str());
  }
  return out;
}

/// The lanes of an unguided flight steered by the computed attitude: the
/// computer (lane 0) flies the program's rates exactly with the package's
/// accelerometer errors; the truth (lane 1) turns the other way by the
/// gyros' and the alignment's errors (their negation as its package: to
/// first order, the rates that make the computer's measured ones the
/// program's). The two packages, in that order.
inline std::array<InstrumentErrorsd, 2> steered_by_computer(const InstrumentErrorsd& errors) {
  std::array<InstrumentErrorsd, 2> out{errors, errors};
  for (Coefficient c : all_coefficients()) {
    const bool accelerometer = info(c).group == Group::accelerometer;
    InstrumentErrorsd& zero = accelerometer ? out[1] : out[0];
    zero[c].setZero();
    zero.matrix(c).setZero();
    if (!accelerometer) {
      out[1][c] = -errors[c];
      out[1].matrix(c) = -errors.matrix(c);
    }
  }
  return out;
}

/// The unguided flight of `m` from launch to t1 with the vehicle steered by
/// its computed attitude (steered_by_computer), by RK4 at step_s: lane 0
/// the computer, lane 1 the truth.
inline NavLanes<Pack<2>> fly_steered_by_computer(const Missiond& m, const InstrumentErrorsd& errors, double t1,
                                                 double step_s) {
  const std::array<InstrumentErrorsd, 2> packages = steered_by_computer(errors);
  IndicatedSystem<Missiond, Pack<2>> sys(m, {&packages[0], &packages[1]});
  return fly_system_from(sys, make_timeline(detail::intervals_within(m, 0.0, t1), step_s), sys.initial_state(), 0.0);
}

/// A guided flight with a navigation computer in the loop: the true
/// vehicle and its computer at cutoff, and when that is.
struct GuidedFlight {
  NavState<double> truth, navigated;
  double cutoff_s = 0.0;
  double propellant_kg = 0.0;  ///< left in the last stage at cutoff (negative: the flight ran out)
  int cycles = 0;
};

/// Flies `base` with guidance g (the law solved every cycle from the
/// navigated state in the guided nominal's plane, the vehicle steering by
/// its computed attitude: on the unguided stages it flies the program so,
/// fly_steered_by_computer) and a
/// navigation computer whose package is `errors` (its deterministic
/// coefficients: a package with random terms is refused), by RK4 at step_s.
/// With `flown`, the vehicle flown is that one (a dispersed vehicle,
/// vehicle_dispersion.hpp), the law's model still base's.
/// @throws std::invalid_argument for random terms; what guided_nominal
/// throws but the propellant shortfall (the flight cuts off where the law
/// says, burnout or not: the propellant left is the caller's to check).
inline GuidedFlight fly_guided(const GuidedNominal& nominal, const Missiond& base, const Guidance& g,
                               const InstrumentErrorsd& errors, double step_s, const Vehicled* flown = nullptr);

inline GuidedFlight fly_guided(const Missiond& base, const Guidance& g, const InstrumentErrorsd& errors,
                               double step_s, const Vehicled* flown = nullptr) {
  return fly_guided(guided_nominal(base, g, step_s), base, g, errors, step_s, flown);
}

/// fly_guided about `nominal`, base's guided nominal with g at step_s
/// (guided_nominal's, flown once for many flights).
inline GuidedFlight fly_guided(const GuidedNominal& nominal, const Missiond& base, const Guidance& g,
                               const InstrumentErrorsd& errors, double step_s, const Vehicled* flown) {
  if (!random_terms(errors).empty())
    throw std::invalid_argument("fly_guided: the package's random terms are not flown (deterministic terms only)");
  // To the first guided cycle the vehicle flies its program by its computed
  // attitude (lanes: computer, truth); then the truth (lane 0) and the
  // computer (lane 1) turn at the law's commands.
  const auto unguided = [&](const Missiond& m, double t_g) {
    NavLanes<Pack<2>> x = IndicatedSystem<Missiond, Pack<2>>(m, {nullptr, &errors}).initial_state();
    if (t_g > 0.0) {
      const NavLanes<Pack<2>> y = fly_steered_by_computer(m, errors, t_g, step_s);
      for (std::size_t i = 0; i < x.size(); ++i) {
        lane(x[i], 0) = lane(y[i], 1);
        lane(x[i], 1) = lane(y[i], 0);
      }
    }
    return x;
  };
  const detail::GuidanceLoop<Pack<2>> loop =
      detail::fly_guidance_loop<Pack<2>>(base, g, step_s, {nullptr, &errors}, 1, unguided, &nominal.first_plan, flown);
  GuidedFlight out;
  out.truth = nav_state(loop.x, 0);
  out.navigated = nav_state(loop.x, 1);
  out.cutoff_s = loop.plan.cutoff_s;
  const Staged& last = loop.mission.vehicle.stages[g.stages.back()];
  out.propellant_kg = (last.mass_t(last.cutoff_s) - last.burnout_mass_t) * 1e3;
  out.cycles = loop.cycles;
  return out;
}

}  // namespace strapdown
