#pragma once
/// @file nonlinear_flight.hpp
/// The navigation computer's own nonlinear equations fed with the outputs
/// of an erroneous package, flown beside the true nominal: indicated minus
/// true is the exact error that the error-matrix method linearises. The
/// evidence behind --table validation and --table monte-carlo.

#include "strapdown/gravity.hpp"
#include "strapdown/instrument_errors.hpp"
#include "strapdown/layout.hpp"
#include "strapdown/nominal.hpp"
#include "strapdown/propagate.hpp"
#include "strapdown/rk4.hpp"
#include "strapdown/timeline.hpp"

#include <Eigen/Geometry>

#include <vector>

namespace strapdown {

/// True and indicated state of a flight whose navigation computer integrates
/// erroneous instrument outputs.
template <typename T>
struct IndicatedFlight {
  NavState<T> truth;
  NavState<T> indicated;
};

/// C' = C'[w + dw], R'' = C'(f + df) + g(R'), with dw and df from eqs. 2-7
/// at the true rates and specific force, beside the truth C' = C[w],
/// R'' = C f + g(R). Both are integrated from the trajectory's outputs, so
/// for a given (sampled) trajectory the truth is its outputs' integral.
template <typename Trajectory>
class IndicatedSystem {
 public:
  using T = typename Trajectory::Scalar;
  using State = Eigen::Matrix<T, 2 * layout::nav_block, 1>;  ///< true, then indicated

  IndicatedSystem(const Trajectory& traj, const InstrumentErrors<T>& errors)
      : traj_(traj), sources_(sources(errors)) {}

  /// Enters an interval: the package's output errors there as one map of
  /// the basis functions (the sum of its sources').
  void set_interval(const Interval<T>& iv) {
    segment_ = traj_.segment(iv);
    package_ = ChannelMap<T>{};
    for (const Source<T>& s : sources_) package_.add(input_of(s, traj_.constants), source_weights_in(s, traj_.constants, iv));
  }

  void operator()(const State& x, State& dxdt, T t) const {
    const TrueOutputs<T> in = traj_.outputs(segment_, t);
    const OutputErrors<T> e = package_(in.w_b, in.f_b);
    const TrueOutputs<T> measured{in.w_b + e.dw_b, in.f_b + e.df_b};
    for (int k = 0; k < 2; ++k) {
      const TrueOutputs<T>& o = k == 0 ? in : measured;
      const layout::NavMap<const T> nav(x.data() + k * layout::nav_block);
      nominal_derivative(nav, skew(o.w_b), o.f_b, gravity(traj_.gravity, traj_.constants, Vector3<T>(nav.r_i)).g_i,
                         layout::NavMap<T>(dxdt.data() + k * layout::nav_block));
    }
  }

 private:
  const Trajectory& traj_;
  std::vector<Source<T>> sources_;
  ChannelMap<T> package_;
  typename Trajectory::Segment segment_{};
};

/// Flies the nominal and the navigation computer's indicated trajectory
/// with RK4 at step_s. The computer starts from the misaligned attitude
/// C0 exp([phi]).
template <typename Trajectory>
IndicatedFlight<typename Trajectory::Scalar> fly_indicated(const Trajectory& traj,
                                                           const InstrumentErrors<typename Trajectory::Scalar>& errors,
                                                           typename Trajectory::Scalar step_s) {
  using T = typename Trajectory::Scalar;
  const Timeline<T> grid = make_timeline(traj, step_s);
  typename IndicatedSystem<Trajectory>::State x;
  const NavState<T> start = traj.initial_state();
  layout::store(start, x.data());
  NavState<T> indicated = start;
  const Vector3<T> phi = initial_attitude_error(errors);
  if (phi.norm() > T(0))
    indicated.C_ib = indicated.C_ib * Eigen::AngleAxis<T>(phi.norm(), phi.normalized()).toRotationMatrix();
  layout::store(indicated, x.data() + layout::nav_block);
  IndicatedSystem<Trajectory> sys(traj, errors);
  Rk4<typename IndicatedSystem<Trajectory>::State> stepper;
  integrate_timeline(grid, stepper, sys, surface_radius(traj), x, [](const auto&, T) {});
  return {layout::nav_state(x.data()), layout::nav_state(x.data() + layout::nav_block)};
}

}  // namespace strapdown
