#pragma once
/// @file propagate.hpp
/// The driver: the nominal together with every source's error state,
/// integrated in one pass over the timeline (the memo's MAIN loop), and the
/// checks that a state is still a flight, shared by RK4 and CVODE.

#include "strapdown/error_system.hpp"
#include "strapdown/layout.hpp"
#include "strapdown/rk4.hpp"
#include "strapdown/timeline.hpp"
#include "strapdown/trajectory.hpp"

#include <Eigen/Core>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace strapdown {

/// Thrown when the integration produces a state that is not a flight: a
/// non-finite number, or a nominal below the Earth's surface; or when an
/// adaptive integrator fails.
struct NumericalError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Default RK4 step of the memo's program (Appendix 3), s.
constexpr double default_step_s = 0.01;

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

/// Integrates interval iv of `grid` with `stepper`: its shortened lead
/// step, its full steps (at t = t0 + j h, as integrate_n_steps) and its
/// shortened tail step; obs(x, t) after each step, once the state is checked.
template <typename T, typename Stepper, typename System, typename State, typename Observer>
void integrate_interval(const Timeline<T>& grid, const Interval<T>& iv, Stepper& stepper, System& sys,
                        T earth_radius_m, State& x, Observer&& obs) {
  const auto checked = [&](const State& xs, T t) {
    check_flight(xs.data(), t, earth_radius_m);
    obs(xs, t);
  };
  const T t0 = grid.time_at(iv.first_step);
  if (iv.lead) {
    stepper.do_step(sys, x, iv.begin_s, t0 - iv.begin_s);
    checked(x, t0);
  }
  integrate_n_steps(stepper, sys, x, t0, grid.step_s, static_cast<std::size_t>(iv.steps), checked);
  if (iv.tail) {
    const T from = grid.full_end_s(iv);
    stepper.do_step(sys, x, from, iv.end_s - from);
    checked(x, iv.end_s);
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

/// Integrates the system over the whole timeline, interval by interval, so
/// that every step lies inside one interval between events.
template <typename T, typename Stepper, typename System, typename State, typename Observer>
void integrate_timeline(const Timeline<T>& grid, Stepper& stepper, System& sys, T earth_radius_m, State& x,
                        Observer&& obs) {
  for (std::size_t k = 0; k < grid.intervals.size(); ++k) {
    enter_interval(grid.intervals, k, sys, x);
    integrate_interval(grid, grid.intervals[k], stepper, sys, earth_radius_m, x, obs);
  }
  check_finite(x);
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
Propagation<T> propagation_from(const T* x, const layout::Lanes& lanes, std::size_t sources, T time_s,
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
  integrate_timeline(grid, stepper, sys, surface_radius(traj), x, obs);
  return propagation_from(x.data(), sys.lanes(), sources.size(), grid.intervals.back().end_s, grid.total_steps(),
                          "rk4");
}

template <typename Trajectory>
Propagation<typename Trajectory::Scalar> propagate(const Trajectory& traj,
                                                   const std::vector<Source<typename Trajectory::Scalar>>& sources,
                                                   typename Trajectory::Scalar step_s) {
  return propagate(traj, sources, step_s, [](const auto&, auto) {});
}

/// The fixed-step RK4 propagation as a propagator object: anything callable
/// as `p(trajectory, sources)` returning a Propagation can stand in for it
/// in the budget functions (CvodePropagator in cvode.hpp is the other one).
template <typename T>
struct Rk4Propagator {
  T step_s = T(default_step_s);
  template <typename Trajectory>
  Propagation<T> operator()(const Trajectory& traj, const std::vector<Source<T>>& sources) const {
    return propagate(traj, sources, step_s);
  }
};
using Rk4Propagatord = Rk4Propagator<double>;

/// The nominal trajectory alone.
template <typename Trajectory>
NavState<typename Trajectory::Scalar> propagate_nominal(const Trajectory& traj, typename Trajectory::Scalar step_s) {
  return propagate(traj, std::vector<Source<typename Trajectory::Scalar>>{}, step_s).nominal;
}

}  // namespace strapdown
