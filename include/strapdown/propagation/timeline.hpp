#pragma once
/// @file propagation/timeline.hpp
/// The integration grid: a fixed RK4 step laid over a trajectory's event
/// intervals. Full steps sit on the global grid k h; a step that would cross
/// an event is shortened to end on it, and the next starts there and ends
/// on the grid again. Events on the grid (the memo's case) give whole
/// steps only.

#include "strapdown/nominal/trajectory.hpp"

#include <cmath>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

namespace strapdown {

/// Default RK4 step of the memo's program (Appendix 3), s.
constexpr double default_step_s = 0.01;

/// How a propagation computes the deterministic sources' errors: from the
/// transition matrix and a quadrature of each source's forcing (the
/// default), or each source in a lane of its own in the RK4 pass (the
/// memo's way; the check the tests hold the other to).
enum class SourceMethod { transition, direct };

/// How a Monte Carlo flies its samples (`integration.monte_carlo`): each
/// sample's navigation state in double (the default), or its difference
/// from the truth in single precision (propagation/difference_flight.hpp).
enum class SampleArithmetic { double_precision, single_difference };

/// An event closer to a grid point than this fraction of a step is taken
/// as on it.
constexpr double grid_tolerance = 1e-6;

template <typename T>
struct Timeline {
  T step_s = T(0);
  std::vector<Interval<T>> intervals;

  /// Steps taken, shortened ones included.
  std::int64_t total_steps() const {
    std::int64_t n = 0;
    for (const Interval<T>& iv : intervals) n += iv.steps + iv.lead + iv.tail;
    return n;
  }
  T time_at(std::int64_t step) const { return static_cast<T>(step) * step_s; }
  /// Where the integration of interval iv leaves off after its full steps.
  T full_end_s(const Interval<T>& iv) const {
    return iv.steps > 0 || iv.lead ? time_at(iv.first_step + iv.steps) : iv.begin_s;
  }
};

/// Step index of time t; throws TimelineError unless t is a whole number of
/// steps (to grid_tolerance of a step).
template <typename T>
std::int64_t whole_steps(T t, T step_s, const std::string& what) {
  const T n = std::round(t / step_s);
  if (std::abs(t - n * step_s) > T(grid_tolerance) * step_s) {
    std::ostringstream msg;
    msg.precision(12);
    msg << what << " at t = " << t << " s is not a whole number of " << step_s << " s steps";
    throw TimelineError(msg.str());
  }
  return static_cast<std::int64_t>(n);
}

/// The step index of time t when t is on the grid (to grid_tolerance of a
/// step), else -1: the ends of shortened steps at events are not.
template <typename T>
std::int64_t grid_index(T t, T step_s) {
  const std::int64_t n = std::llround(t / step_s);
  return std::abs(t - T(n) * step_s) <= T(grid_tolerance) * step_s ? n : -1;
}

/// The intervals cut at each of `times` (increasing) that falls inside one
/// (not within same_event of its ends): each such time becomes an event
/// of the flight, where a system's at_event is told of it.
template <typename T>
std::vector<Interval<T>> split_intervals(const std::vector<Interval<T>>& intervals, const std::vector<T>& times) {
  std::vector<Interval<T>> out;
  std::size_t next = 0;
  for (const Interval<T>& iv : intervals) {
    Interval<T> piece = iv;
    for (; next < times.size() && (times[next] < iv.end_s || same_event(times[next], iv.end_s)); ++next) {
      const T t = times[next];
      if (t <= piece.begin_s || same_event(t, piece.begin_s) || same_event(t, iv.end_s)) continue;
      Interval<T> first = piece;
      first.end_s = t;
      out.push_back(first);
      piece.begin_s = t;
    }
    out.push_back(piece);
  }
  return out;
}

/// Lays the grid of step_s over the intervals.
template <typename T>
Timeline<T> make_timeline(std::vector<Interval<T>> intervals, T step_s) {
  if (!(step_s > T(0)) || !std::isfinite(step_s))
    throw TimelineError("the integration step must be a positive finite number of seconds");
  Timeline<T> grid;
  grid.step_s = step_s;
  for (Interval<T>& iv : intervals) {
    const T ka = std::round(iv.begin_s / step_s), kb = std::round(iv.end_s / step_s);
    const bool on_a = std::abs(iv.begin_s - ka * step_s) <= T(grid_tolerance) * step_s;
    const bool on_b = std::abs(iv.end_s - kb * step_s) <= T(grid_tolerance) * step_s;
    const T k0 = on_a ? ka : std::ceil(iv.begin_s / step_s);
    const T k1 = on_b ? kb : std::floor(iv.end_s / step_s);
    iv.first_step = static_cast<std::int64_t>(k0);
    if (k1 >= k0) {
      iv.steps = static_cast<std::int64_t>(k1 - k0);
      iv.lead = !on_a;
      iv.tail = !on_b;
    } else {  // no grid point inside: one shortened step from begin to end
      iv.steps = 0;
      iv.lead = false;
      iv.tail = true;
    }
    grid.intervals.push_back(iv);
  }
  return grid;
}

template <typename Trajectory>
Timeline<typename Trajectory::Scalar> make_timeline(const Trajectory& traj, typename Trajectory::Scalar step_s) {
  return make_timeline(event_intervals(traj), step_s);
}

}  // namespace strapdown
