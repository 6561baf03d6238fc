#pragma once
/// @file propagation/propagate.hpp
/// The driver: the nominal together with every source's error state,
/// integrated in one pass over the timeline (the memo's MAIN loop), and the
/// checks that a state is still a flight, shared by RK4 and CVODE.

#include "strapdown/errors.hpp"
#include "strapdown/propagation/error_system.hpp"
#include "strapdown/propagation/layout.hpp"
#include "strapdown/propagation/rk4.hpp"
#include "strapdown/propagation/timeline.hpp"
#include "strapdown/nominal/trajectory.hpp"

#include <Eigen/Core>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace strapdown {

/// Throws NumericalError unless the packed state x (its first block a
/// navigation state) is finite and its R above the Earth's surface, at t.
/// The one check that RK4 (after every step) and CVODE (at every event) use.
template <typename T>
void check_flight(const T* x, T t, T earth_radius_m) {
  const T r2 = Eigen::Map<const Vector3<T>>(x + 9).squaredNorm();
  if (!std::isfinite(r2)) {
    std::ostringstream msg;
    msg << "the state is not finite at t = " << t << " s";
    throw NumericalError(msg.str());
  }
  if (r2 < earth_radius_m * earth_radius_m * (T(1) - T(1e-12))) {
    std::ostringstream msg;
    msg << "the nominal trajectory goes below the Earth's surface at t = " << t << " s (altitude "
        << (std::sqrt(r2) - earth_radius_m) << " m)";
    throw NumericalError(msg.str());
  }
}

/// The radius below which a flight of `traj` is refused: the Earth's, for
/// the built-in vehicle (whose program could fly it into the ground) and a
/// given trajectory alike (whose interpolated positions could pass through
/// the Earth: a file in the wrong units or frame).
template <typename Trajectory>
typename Trajectory::Scalar surface_radius(const Trajectory& traj) {
  return traj.constants.earth_radius_m;
}

/// Throws NumericalError unless every number of x is finite (at the end).
template <typename State>
void check_finite(const State& x) {
  if (!x.allFinite()) throw NumericalError("the error states are not finite at injection");
}

/// What an observer of the driver (integrate_timeline) may hook. An
/// observer derives from this and defines the hooks it needs, which hide
/// these empty ones:
///   enter(iv, k, x)  interval k is entered: the system's inputs are set
///                    and the jump at its event (an impulsive burn) applied
///   step(x, t)       after every step, at its end t
///   leave(iv, x)     after the interval's last step
///   finish(x)        at injection
struct Observer {
  template <typename T, typename State>
  void enter(const Interval<T>&, std::size_t, const State&) {}
  template <typename State, typename T>
  void step(const State&, T) {}
  template <typename T, typename State>
  void leave(const Interval<T>&, const State&) {}
  template <typename State>
  void finish(const State&) {}
};

/// The checks that a state is still a flight, as an observer: after every
/// step, R finite and above the surface (check_flight); at injection,
/// every number finite (check_finite).
template <typename T>
struct FlightCheck : Observer {
  T surface_radius_m;
  explicit FlightCheck(T radius_m) : surface_radius_m(radius_m) {}
  template <typename State>
  void step(const State& x, T t) const { check_flight(x.data(), t, surface_radius_m); }
  template <typename State>
  void finish(const State& x) const { check_finite(x); }
};

/// A callable obs(x, t) as an observer of every step (held by reference
/// when F is an lvalue reference type).
template <typename F>
struct StepObserver : Observer {
  F f;
  explicit StepObserver(F f_) : f(std::forward<F>(f_)) {}
  template <typename State, typename T>
  void step(const State& x, T t) { f(x, t); }
};

/// An observer made of three callables: enter(iv, k, x), step(x, t) and
/// leave(iv, x) (`ignore` for a hook not needed).
template <typename Enter, typename Step, typename Leave>
struct Hooks : Observer {
  Enter on_enter;
  Step on_step;
  Leave on_leave;
  Hooks(Enter e, Step s, Leave l) : on_enter(std::move(e)), on_step(std::move(s)), on_leave(std::move(l)) {}
  template <typename T, typename State>
  void enter(const Interval<T>& iv, std::size_t k, const State& x) { on_enter(iv, k, x); }
  template <typename State, typename T>
  void step(const State& x, T t) { on_step(x, t); }
  template <typename T, typename State>
  void leave(const Interval<T>& iv, const State& x) { on_leave(iv, x); }
};
/// A hook that does nothing.
inline constexpr auto ignore = [](const auto&...) {};

/// Integrates interval iv of `grid` with `stepper`: its shortened lead
/// step, its full steps (at t = t0 + j h, as integrate_n_steps) and its
/// shortened tail step; after_step(x, t) after each.
template <typename T, typename Stepper, typename System, typename State, typename AfterStep>
void integrate_interval(const Timeline<T>& grid, const Interval<T>& iv, Stepper& stepper, System& sys, State& x,
                        AfterStep&& after_step) {
  const T t0 = grid.time_at(iv.first_step);
  if (iv.lead) {
    stepper.do_step(sys, x, iv.begin_s, t0 - iv.begin_s);
    after_step(x, t0);
  }
  integrate_n_steps(stepper, sys, x, t0, grid.step_s, static_cast<std::size_t>(iv.steps), after_step);
  if (iv.tail) {
    const T from = grid.full_end_s(iv);
    stepper.do_step(sys, x, from, iv.end_s - from);
    after_step(x, iv.end_s);
  }
}

/// Enters interval k of `intervals`: the system's inputs there, and at an
/// event (every interval but the first starts at one) what happens to the
/// state across it (System::at_event: an impulsive burn's jump).
template <typename T, typename System, typename State>
void enter_interval(const std::vector<Interval<T>>& intervals, std::size_t k, System& sys, State& x) {
  sys.set_interval(intervals[k]);
  if (k > 0) sys.at_event(x, intervals[k].begin_s);
}

/// The driver: integrates the system over the whole timeline, interval by
/// interval, so that every step lies inside one interval between events,
/// calling each observer's hooks (see Observer) in the order given. The
/// system enters each interval (set_interval) and is told of each event
/// (at_event); the stepper only steps it.
template <typename T, typename Stepper, typename System, typename State, typename... Observers>
void integrate_timeline(const Timeline<T>& grid, Stepper& stepper, System& sys, State& x, Observers&&... obs) {
  const auto after_step = [&]([[maybe_unused]] const State& xs, [[maybe_unused]] T t) { (obs.step(xs, t), ...); };
  for (std::size_t k = 0; k < grid.intervals.size(); ++k) {
    const Interval<T>& iv = grid.intervals[k];
    enter_interval(grid.intervals, k, sys, x);
    (obs.enter(iv, k, static_cast<const State&>(x)), ...);
    integrate_interval(grid, iv, stepper, sys, x, after_step);
    (obs.leave(iv, static_cast<const State&>(x)), ...);
  }
  (obs.finish(static_cast<const State&>(x)), ...);
}

/// Nominal plus every source at the end of a propagation.
template <typename T>
struct Propagation {
  T time_s = T(0);
  std::int64_t steps = 0;  ///< integrator steps taken
  const char* integrator = "rk4";
  NavState<T> nominal;
  std::vector<ErrorState<T>> errors;  ///< one per source, in the order given
};
using Propagationd = Propagation<double>;

/// The result from the packed state at the end.
template <typename T>
Propagation<T> propagation_from(const T* x, const Lanes& lanes, std::size_t sources, T time_s,
                                std::int64_t steps, const char* integrator) {
  Propagation<T> out;
  out.time_s = time_s;
  out.steps = steps;
  out.integrator = integrator;
  out.nominal = layout::nav_state(x);
  for (std::size_t k = 0; k < sources; ++k) out.errors.push_back(layout::error_state(x, lanes, k));
  return out;
}

/// Propagates the nominal and every source from the first event to
/// injection with RK4 at step_s. Each source starts from zero errors (eqs.
/// 24, 26). The observer sees the packed state (see `layout`) and the time
/// after every step.
template <typename Trajectory, typename Observer>
Propagation<typename Trajectory::Scalar> propagate(const Trajectory& traj,
                                                   const std::vector<Source<typename Trajectory::Scalar>>& sources,
                                                   typename Trajectory::Scalar step_s, Observer&& obs) {
  using T = typename Trajectory::Scalar;
  const Timeline<T> grid = make_timeline(traj, step_s);
  ErrorMatrixSystem<Trajectory> sys(traj, sources);
  Eigen::Matrix<T, Eigen::Dynamic, 1> x = initial_packed(traj, sources, sys.lanes());
  FusedRk4 stepper;
  integrate_timeline(grid, stepper, sys, x, FlightCheck<T>(surface_radius(traj)),
                     StepObserver<Observer>(std::forward<Observer>(obs)));
  return propagation_from(x.data(), sys.lanes(), sources.size(), grid.intervals.back().end_s, grid.total_steps(),
                          "rk4");
}

template <typename Trajectory>
Propagation<typename Trajectory::Scalar> propagate(const Trajectory& traj,
                                                   const std::vector<Source<typename Trajectory::Scalar>>& sources,
                                                   typename Trajectory::Scalar step_s) {
  return propagate(traj, sources, step_s, [](const auto&, auto) {});
}

/// The nominal trajectory alone.
template <typename Trajectory>
NavState<typename Trajectory::Scalar> propagate_nominal(const Trajectory& traj, typename Trajectory::Scalar step_s) {
  return propagate(traj, std::vector<Source<typename Trajectory::Scalar>>{}, step_s).nominal;
}

}  // namespace strapdown
