#pragma once
/// @file nominal/trajectory.hpp
/// The nominal trajectory as the error equations consume it, and the
/// intervals between its events.
///
/// The error-matrix method needs, along the nominal: the attitude C_ib
/// (body to inertial), the specific force f_b and body rate w_b that the
/// instruments sense, and R, V for the gravity gradient and the injection
/// frame. A *trajectory* is any type that provides them (checked by
/// `is_trajectory_v` below, with a message by `check_trajectory`):
///
///     using Scalar = T;
///     Constants<T> constants;                 // data members
///     GravityModel gravity;
///     int g_sensitive_axis;                   // body axis loading the g-sensitive drifts, or own_axis
///     NavState<T> initial_state() const;      // C, R, V at the first event
///     std::vector<Event<T>> events() const;   // time order; first: start, last: injection
///     using Segment = ...;                    // what holds between two events
///     Segment segment(const Interval<T>&) const;
///     TrueOutputs<T> outputs(const Segment&, T t) const;   // w_b, f_b at t
///     TrueOutputs<T> peak_outputs(const Segment&) const;   // bounds of |w_b|, |f_b| per axis
///     std::vector<FlightPhase<T>> phases() const;         // named windows of the phase breakdown
///     std::vector<Impulse<T>> impulses() const;           // impulsive burns, at events (or a const& to them)
///
/// and, for a trajectory that gives its navigation state (a *given*
/// trajectory, `gives_state_v`: SampledTrajectory), also
///
///     TrajectoryPoint<T> state(const Segment&, T t) const; // C, R, V and w_b, f_b at t
///
/// and may give
///
///     std::vector<T> breakpoints() const;   // times where its interpolants' derivatives jump
///
/// (a sampled trajectory's sample times): the transition method's
/// quadrature (propagation/transition.hpp) takes its pieces between them.
///
/// Without state(), C, R and V are integrated from the outputs by eqs. 9
/// and 14 (the built-in vehicle, Mission). The propagation differs between
/// the two kinds through this trait alone.
///
/// f_b and w_b may jump only at events; inside an interval they are smooth,
/// so an integration step never straddles an event. V may jump at an event
/// too: an impulsive burn, whose specific force is a delta of integral
/// dv_b (docs/model.md section 5, the jump conditions).

#include "strapdown/errors.hpp"
#include "strapdown/nominal/gravity.hpp"
#include "strapdown/nominal/navigation.hpp"
#include "strapdown/types.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace strapdown {

/// The body axis whose specific force loads the g-sensitive drifts e1 and
/// e2 (a trajectory's g_sensitive_axis): 0-2 for x, y, z, or own_axis for
/// each gyro's own axis (gyro i reads f_i, as the diagonal of a
/// datasheet's G matrix). The memo's vehicle loads them along its thrust
/// axis x (docs/model.md section 4).
constexpr int own_axis = -1;
constexpr int thrust_axis = 0;

/// A time at which f_b or w_b may jump.
template <typename T>
struct Event {
  T time_s;
  std::string what;
};

/// A stretch between two consecutive distinct events. On a Timeline it also
/// says how it is stepped (see timeline.hpp).
template <typename T>
struct Interval {
  T begin_s = T(0);
  T end_s = T(0);
  // On a Timeline: full steps [first_step, first_step + steps) of the grid,
  // preceded (lead) and followed (tail) by a shortened step when an end of
  // the interval is off the grid.
  std::int64_t first_step = 0;
  std::int64_t steps = 0;
  bool lead = false;
  bool tail = false;
};

/// The true instrument inputs at a time: body rates and specific force.
template <typename T>
struct TrueOutputs {
  Vector3<T> w_b;  ///< rad/s
  Vector3<T> f_b;  ///< m/s^2
};

/// Everything a trajectory gives at one time.
template <typename T>
struct TrajectoryPoint {
  NavState<T> nav;
  TrueOutputs<T> outputs;
};

/// An impulsive burn at an event: the velocity change the accelerometers
/// sense, in body axes (the integral of f_b over the burn), and the
/// attitude it is sensed in (the burn's direction is held).
template <typename T>
struct Impulse {
  T time_s;
  Vector3<T> dv_b;  ///< m/s, body axes
  Matrix3<T> C_ib;
};

/// A named stretch of the flight (a stage's burn, or the time between two
/// events of an imported trajectory): the windows of the phase breakdown.
template <typename T>
struct FlightPhase {
  std::string name;
  T begin_s;
  T end_s;
};

/// Two event times closer than this, and not equal, are an error: no
/// integration step can be that short and mean anything.
constexpr double min_event_separation_s = 1e-9;

/// Whether two event times are the same event: equal up to the rounding of
/// sums of times (1e-12 relative).
template <typename T>
bool same_event(T a, T b) {
  return std::abs(b - a) <= T(1e-12) * std::max(T(1), std::abs(b));
}

/// The intervals between consecutive distinct events of `events` (sorted).
template <typename T>
std::vector<Interval<T>> intervals_between(const std::vector<Event<T>>& ev) {
  if (ev.size() < 2) throw TimelineError("a flight needs at least a start and an end");
  std::vector<Interval<T>> out;
  for (std::size_t k = 0; k + 1 < ev.size(); ++k) {
    const T a = ev[k].time_s, b = ev[k + 1].time_s;
    if (same_event(a, b)) continue;
    if (b - a < T(min_event_separation_s)) {
      std::ostringstream msg;
      msg.precision(15);
      msg << ev[k].what << " at t = " << a << " s and " << ev[k + 1].what << " at t = " << b
          << " s are closer than " << min_event_separation_s << " s but not the same event";
      throw TimelineError(msg.str());
    }
    Interval<T> iv;
    iv.begin_s = a;
    iv.end_s = b;
    out.push_back(iv);
  }
  if (out.empty()) throw TimelineError("the flight has zero length");
  return out;
}

/// The intervals between a trajectory's events.
template <typename Trajectory>
std::vector<Interval<typename Trajectory::Scalar>> event_intervals(const Trajectory& traj) {
  return intervals_between(traj.events());
}

/// The time of injection: the last event.
template <typename Trajectory>
typename Trajectory::Scalar injection_time_s(const Trajectory& traj) {
  return traj.events().back().time_s;
}

namespace detail {
template <typename, template <typename> class, typename = void>
struct detected : std::false_type {};
template <typename X, template <typename> class Op>
struct detected<X, Op, std::void_t<Op<X>>> : std::true_type {};

template <typename X>
using segment_of = decltype(std::declval<const X&>().segment(std::declval<const Interval<typename X::Scalar>&>()));
template <typename X>
using outputs_of = std::enable_if_t<std::is_same_v<
    decltype(std::declval<const X&>().outputs(std::declval<const typename X::Segment&>(), typename X::Scalar())),
    TrueOutputs<typename X::Scalar>>>;
template <typename X>
using peaks_of = std::enable_if_t<std::is_same_v<
    decltype(std::declval<const X&>().peak_outputs(std::declval<const typename X::Segment&>())),
    TrueOutputs<typename X::Scalar>>>;
template <typename X>
using state_of = std::enable_if_t<std::is_same_v<
    decltype(std::declval<const X&>().state(std::declval<const typename X::Segment&>(), typename X::Scalar())),
    TrajectoryPoint<typename X::Scalar>>>;
template <typename X>
using initial_of = std::enable_if_t<
    std::is_same_v<decltype(std::declval<const X&>().initial_state()), NavState<typename X::Scalar>>>;
template <typename X>
using events_of = std::enable_if_t<
    std::is_same_v<decltype(std::declval<const X&>().events()), std::vector<Event<typename X::Scalar>>>>;
template <typename X>
using impulses_of = std::enable_if_t<std::is_convertible_v<decltype(std::declval<const X&>().impulses()),
                                                           std::vector<Impulse<typename X::Scalar>>>>;
template <typename X>
using phases_of = std::enable_if_t<
    std::is_same_v<decltype(std::declval<const X&>().phases()), std::vector<FlightPhase<typename X::Scalar>>>>;
template <typename X>
using breakpoints_of = std::enable_if_t<
    std::is_same_v<std::decay_t<decltype(std::declval<const X&>().breakpoints())>, std::vector<typename X::Scalar>>>;
template <typename X>
using data_of = std::enable_if_t<std::is_same_v<decltype(X::constants), Constants<typename X::Scalar>> &&
                                 std::is_same_v<decltype(X::gravity), GravityModel> &&
                                 std::is_same_v<decltype(X::g_sensitive_axis), int>>;
}  // namespace detail

/// Whether X is a trajectory (the members listed at the top of this file).
template <typename X>
constexpr bool is_trajectory_v =
    detail::detected<X, detail::segment_of>::value && detail::detected<X, detail::outputs_of>::value &&
    detail::detected<X, detail::peaks_of>::value && detail::detected<X, detail::initial_of>::value &&
    detail::detected<X, detail::events_of>::value && detail::detected<X, detail::impulses_of>::value &&
    detail::detected<X, detail::phases_of>::value && detail::detected<X, detail::data_of>::value;

/// Whether trajectory X gives its navigation state at any time (state()),
/// rather than having it integrated from its outputs.
template <typename X>
constexpr bool gives_state_v = is_trajectory_v<X> && detail::detected<X, detail::state_of>::value;

/// The trajectory's breakpoints (sorted), none if it names none.
template <typename Trajectory>
std::vector<typename Trajectory::Scalar> trajectory_breakpoints(const Trajectory& traj) {
  if constexpr (detail::detected<Trajectory, detail::breakpoints_of>::value) return traj.breakpoints();
  else return {};
}

/// Fails to compile, with a message, unless X is a trajectory: called at
/// the entry of the propagation, so that a type that lacks a member is
/// named there and not deep inside a template.
template <typename X>
constexpr void check_trajectory() {
  static_assert(is_trajectory_v<X>,
                "not a trajectory: it needs Scalar, constants, gravity, g_sensitive_axis, initial_state(), events(), Segment, "
                "segment(Interval), outputs(Segment, t), peak_outputs(Segment), phases() and impulses() "
                "(strapdown/nominal/trajectory.hpp)");
}

}  // namespace strapdown
