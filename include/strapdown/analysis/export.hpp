#pragma once
/// @file analysis/export.hpp
/// Any nominal as samples (`--table trajectory`): one every `every_s`
/// seconds of the step grid, and a repeated pair at every event (the values
/// just before, then just after), so that the samples fly back as a
/// SampledTrajectory with the same events.

#include "strapdown/propagation/error_system.hpp"
#include "strapdown/propagation/propagate.hpp"
#include "strapdown/nominal/sampled.hpp"
#include "strapdown/propagation/timeline.hpp"

#include <Eigen/Geometry>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace strapdown {

/// The nominal of `traj` flown with RK4 at step_s (the built-in vehicle's
/// C, R, V integrated as for a budget), sampled every every_s (a whole
/// number of steps) and at every event.
template <typename Trajectory>
std::vector<TrajectorySample<typename Trajectory::Scalar>> sample_trajectory(const Trajectory& traj,
                                                                              typename Trajectory::Scalar step_s,
                                                                              typename Trajectory::Scalar every_s) {
  using T = typename Trajectory::Scalar;
  const std::int64_t stride = whole_steps(every_s, step_s, std::string("the sampling interval"));
  if (stride <= 0) throw TimelineError("the sampling interval must be at least one step");
  const Timeline<T> grid = make_timeline(traj, step_s);
  const std::vector<Source<T>> none;
  ErrorMatrixSystem<Trajectory> sys(traj, none);
  using State = Eigen::Matrix<T, Eigen::Dynamic, 1>;
  State x = initial_packed(traj, none, sys.lanes());
  std::vector<TrajectorySample<T>> out;
  typename Trajectory::Segment seg{};
  const auto record = [&](const State& packed, T t) {
    const NavState<T> nav = layout::nav_state(packed.data());
    TrajectorySample<T> s;
    s.t_s = t;
    s.r_i = nav.r_i;
    s.v_i = nav.v_i;
    s.q_ib = Eigen::Quaternion<T>(nav.C_ib).normalized();
    const TrueOutputs<T> o = traj.outputs(seg, t);
    s.f_b = o.f_b;
    s.w_b = o.w_b;
    out.push_back(s);
  };
  // The samples, as an observer of the driver: each interval's first
  // values (the start, or just after an event), its grid points every
  // `stride` steps, and its last values (just before an event, or
  // injection).
  const Interval<T>* now = nullptr;
  const auto enter = [&](const Interval<T>& iv, std::size_t, const State& packed) {
    now = &iv;
    seg = traj.segment(iv);
    record(packed, iv.begin_s);
  };
  const auto step = [&](const State& packed, T t) {
    const std::int64_t n = grid_index(t, step_s);
    const bool inside = t < now->end_s - T(grid_tolerance) * step_s;  // the end is recorded on leaving
    if (n >= 0 && inside && n % stride == 0) record(packed, t);
  };
  const auto leave = [&](const Interval<T>& iv, const State& packed) { record(packed, iv.end_s); };
  FusedRk4 stepper;
  integrate_timeline(grid, stepper, sys, x, FlightCheck<T>(surface_radius(traj)), Hooks(enter, step, leave));
  return out;
}

}  // namespace strapdown
