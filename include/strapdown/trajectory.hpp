#pragma once
/// @file trajectory.hpp
/// The nominal trajectory as the error equations consume it, and the
/// intervals between its events.
///
/// The error-matrix method needs, along the nominal: the attitude C_ib
/// (body to inertial), the specific force f_b and body rate w_b that the
/// instruments sense, and R, V for the gravity gradient and the injection
/// frame. A *trajectory* is any type that provides them:
///
///     using Scalar = T;
///     static constexpr bool integrated;
///         // true: C, R, V come from integrating eqs. 9 and 14 with the
///         // outputs below (the built-in vehicle, Mission); false: they
///         // are given at any time by state() (SampledTrajectory)
///     Constants<T> constants;                 // data members
///     GravityModel gravity;
///     NavState<T> initial_state() const;      // C, R, V at the first event
///     std::vector<Event<T>> events() const;   // time order; first: start, last: injection
///     using Segment = ...;                    // what holds between two events
///     Segment segment(const Interval<T>&) const;
///     TrueOutputs<T> outputs(const Segment&, T t) const;   // w_b, f_b at t
///     TrajectoryPoint<T> state(const Segment&, T t) const; // given only: everything at t
///     TrueOutputs<T> peak_outputs(const Segment&) const;   // bounds of |w_b|, |f_b| per axis
///     std::vector<FlightPhase<T>> phases() const;         // named windows for --table phases
///     std::vector<Impulse<T>> impulses() const;           // impulsive burns, at events (or a const& to them)
///
/// f_b and w_b may jump only at events; inside an interval they are smooth,
/// so an integration step never straddles an event. V may jump at an event
/// too: an impulsive burn, whose specific force is a delta of integral
/// dv_b (docs/model.md section 5, the jump conditions).

#include "strapdown/gravity.hpp"
#include "strapdown/nominal.hpp"
#include "strapdown/types.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace strapdown {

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

/// Thrown when events cannot be laid out (two events closer than the
/// integration can resolve, no events) or a step grid is impossible.
struct TimelineError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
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

}  // namespace strapdown
