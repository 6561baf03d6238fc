#pragma once
/// @file propagation/error_system.hpp
/// The ODE system of the error-matrix method (the memo's MAIN loop body):
/// the nominal (integrated, eqs. 9 and 14, or read from a given
/// trajectory) and every source's error state (eqs. 11, 12, 15) in one
/// packed state, with one evaluation of the nominal per RK4 stage shared
/// by all sources.

#include "strapdown/propagation/error_matrix.hpp"
#include "strapdown/nominal/gravity.hpp"
#include "strapdown/instruments/instrument_errors.hpp"
#include "strapdown/propagation/layout.hpp"
#include "strapdown/nominal/navigation.hpp"
#include "strapdown/nominal/trajectory.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <cstddef>
#include <utility>
#include <vector>

namespace strapdown {

/// Each source's output error (eqs. 2-7) is its value times one basis
/// function of one component of w_b or f_b, on one channel; the other
/// channels stay zero. Nothing is allocated per evaluation.
template <typename Trajectory>
class ErrorMatrixSystem {
 public:
  using T = typename Trajectory::Scalar;
  using State = Eigen::Matrix<T, Eigen::Dynamic, 1>;

  ErrorMatrixSystem(const Trajectory& traj, const std::vector<Source<T>>& sources)
      : ErrorMatrixSystem(traj, sources, source_lanes(traj, sources)) {}

  /// With the lanes given: a lane the caller starts from an initial error
  /// of its own carries a source of no input (covariance.hpp).
  ErrorMatrixSystem(const Trajectory& traj, const std::vector<Source<T>>& sources, Lanes lanes)
      : traj_(traj), sources_(sources), lanes_(std::move(lanes)) {
    check_trajectory<Trajectory>();
    using R = typename SourceInputs<T>::Row;
    inputs_.blocks = lanes_.total / lane_width;
    inputs_.attitude_blocks = lanes_.attitude / lane_width;
    inputs_.data.assign(inputs_.blocks * SourceInputs<T>::stride, T(0));
    for (std::size_t k = 0; k < sources.size(); ++k)
      if (const std::size_t l = lanes_.of[k]; l != Lanes::none) {
        const SourceInput in = input_of(sources[k], traj);
        input(l, R::in_x + std::size_t(in.input_axis)) = T(1);
        input(l, R::out_x + std::size_t(in.channel % 3)) = T(1);
      }
  }

  /// Enters an interval: a source outside its window has no input there.
  void set_interval(const Interval<T>& iv) {
    using R = typename SourceInputs<T>::Row;
    segment_ = traj_.segment(iv);
    have_last_ = false;  // at an event the values jump: the last step's end is the other side
    for (std::size_t k = 0; k < sources_.size(); ++k) {
      const std::size_t l = lanes_.of[k];
      if (l == Lanes::none) continue;
      const BasisWeights<T> w = source_weights_in(sources_[k], input_of(sources_[k], traj_), iv);
      input(l, R::one) = w.one;
      input(l, R::rate) = w.rate;
      input(l, R::force) = w.force;
      input(l, R::force2) = w.force2;
    }
  }

  /// At the event t, once the interval that starts there is entered: the
  /// jump of every source's error state across an impulsive burn at t
  /// (docs/model.md section 5), with the inputs of that interval. Over the
  /// burn the instruments sense dv_b: a source of force weight k on input
  /// axis j adds k dv_j to its output axis, as a change of theta (gyro) or
  /// of C^-1 dV (accelerometer); the attitude error turns the impulse,
  /// dV += C (theta_mid x dv_b) with theta_mid halfway through the burn. A
  /// given trajectory's nominal is stored as it is after the event.
  template <typename State>
  void at_event(State& x, T t) const {
    using R = typename SourceInputs<T>::Row;
    constexpr std::size_t W = lane_width;
    if constexpr (gives_state_v<Trajectory>) layout::store(traj_.state(segment_, t).nav, x.data());
    for (const Impulse<T>& imp : traj_.impulses()) {
      if (!same_event(imp.time_s, t)) continue;
      for (std::size_t b = 0; b < inputs_.blocks; ++b) {
        const T* in = inputs_.block(b);
        T* e = x.data() + layout::error_offset + b * block_size;
        for (std::size_t j = 0; j < W; ++j) {
          const T f_in = in[R::in_x * W + j] * imp.dv_b(0) + in[R::in_y * W + j] * imp.dv_b(1) + in[R::in_z * W + j] * imp.dv_b(2);
          const T q = in[R::force * W + j] * f_in;
          const Vector3<T> du(in[R::out_x * W + j] * q, in[R::out_y * W + j] * q, in[R::out_z * W + j] * q);
          Vector3<T> dv = Vector3<T>::Zero();
          if (b < inputs_.attitude_blocks) {
            const Vector3<T> theta(e[0 * W + j], e[1 * W + j], e[2 * W + j]);
            dv = imp.C_ib * (theta + du / T(2)).cross(imp.dv_b);
            for (int c = 0; c < 3; ++c) e[std::size_t(c) * W + j] += du(c);
          } else {
            dv = imp.C_ib * du;
          }
          for (int c = 0; c < 3; ++c) e[std::size_t(6 + c) * W + j] += dv(c);
        }
      }
    }
  }

  /// The nominal at stage state y (NavState or layout::NavMap) and time t:
  /// writes y' to dydt (eqs. 9, 14) and returns the nominal point that the
  /// sources' equations need. A given trajectory's point is its own, and
  /// y' its derivative there.
  template <typename Nav, typename NavOut>
  STRAPDOWN_INLINE NominalPoint<T> nominal_rates(const Nav& y, T t, NavOut&& dydt) const {
    if constexpr (!gives_state_v<Trajectory>) {
      const TrueOutputs<T> in = traj_.outputs(segment_, t);
      const Gravity<T> g = gravity(traj_.gravity, traj_.constants, Vector3<T>(y.r_i));
      nominal_derivative(y, in.w_b, in.f_b, g.g_i, dydt);
      return {Matrix3<T>(y.C_ib), g.gradient, in.w_b, in.f_b};
    } else {
      return given_point(traj_.state(segment_, t), dydt);
    }
  }

  /// The nominal's rates alone at y and t (no nominal point, no gravity
  /// gradient): what a pass without source lanes needs.
  template <typename Nav, typename NavOut>
  STRAPDOWN_INLINE void nominal_only_rates(const Nav& y, T t, NavOut&& dydt) const {
    static_assert(integrates_nominal, "nominal_only_rates: the nominal of this trajectory is given");
    const TrueOutputs<T> in = traj_.outputs(segment_, t);
    const Vector3<T> r = y.r_i;
    Vector3<T> g;
    gravity_acceleration(traj_.gravity, traj_.constants, r.data(), g.data());
    nominal_derivative(y, in.w_b, in.f_b, g, dydt);
  }

  /// The whole right-hand side. x and dxdt: any contiguous vectors of
  /// layout::size(lanes()) numbers.
  template <typename In, typename Out>
  void operator()(const In& x, Out& dxdt, T t) const {
    const NominalPoint<T> p = nominal_rates(layout::NavMap<const T>(x.data()), t, layout::NavMap<T>(dxdt.data()));
    std::fill(dxdt.data() + layout::nav_block, dxdt.data() + layout::error_offset, T(0));  // the padding
    error_derivative(p, inputs_, x.data() + layout::error_offset, dxdt.data() + layout::error_offset);
  }

  /// Whether the nominal is integrated from its outputs (a stepper takes
  /// its stages with nominal_rates) rather than read off the trajectory
  /// (nominal_points).
  static constexpr bool integrates_nominal = !gives_state_v<Trajectory>;

  /// A given trajectory's nominal at the four stages of the RK4 step from t
  /// to t + h (Rk4Stages), and in `end` its navigation state at t + h. A
  /// step starts where the last one ended (at the same time in 4 steps of
  /// 5; t0 + j h and (t0 + (j-1) h) + h can differ in the last bit): that
  /// evaluation of the interpolant is reused when the time is the same. The
  /// state is read from the interpolant, so no derivative is formed.
  STRAPDOWN_INLINE Rk4Stages<T> nominal_points(T t, T h, NavState<T>& end) const {
    static_assert(!integrates_nominal, "nominal_points: the nominal of this trajectory is integrated");
    const T h2 = h / T(2);
    const T end_s = t + h;
    const bool reuse = have_last_ && last_s_ == t;
    Rk4Stages<T> p;
    p[0] = given_point(reuse ? last_ : traj_.state(segment_, t));
    p[1] = given_point(traj_.state(segment_, t + h2));
    p[2] = p[1];
    last_ = traj_.state(segment_, end_s);
    last_s_ = end_s;
    have_last_ = true;
    p[3] = given_point(last_);
    end = last_.nav;
    return p;
  }

  /// Where each source sits in the packed state.
  const Lanes& lanes() const { return lanes_; }
  /// The sources' inputs in the current interval, by lane.
  const SourceInputs<T>& inputs() const { return inputs_; }
  const Trajectory& trajectory() const { return traj_; }

 private:
  /// A given trajectory's nominal point at s; with `dydt`, also the
  /// derivative of its navigation state there (eqs. 9, 14).
  STRAPDOWN_INLINE NominalPoint<T> given_point(const TrajectoryPoint<T>& s) const {
    return {s.nav.C_ib, gravity(traj_.gravity, traj_.constants, s.nav.r_i).gradient, s.outputs.w_b, s.outputs.f_b};
  }
  template <typename NavOut>
  STRAPDOWN_INLINE NominalPoint<T> given_point(const TrajectoryPoint<T>& s, NavOut&& dydt) const {
    const Gravity<T> g = gravity(traj_.gravity, traj_.constants, s.nav.r_i);
    nominal_derivative(s.nav, s.outputs.w_b, s.outputs.f_b, g.g_i, dydt);
    return {s.nav.C_ib, g.gradient, s.outputs.w_b, s.outputs.f_b};
  }

  /// Row r (see SourceInputs::Row) of lane l's inputs.
  T& input(std::size_t l, std::size_t r) { return inputs_.block(l / lane_width)[r * lane_width + l % lane_width]; }

  const Trajectory& traj_;
  const std::vector<Source<T>>& sources_;
  Lanes lanes_;
  SourceInputs<T> inputs_;
  typename Trajectory::Segment segment_{};
  // A given trajectory's point at the end of the last step (nominal_points).
  mutable TrajectoryPoint<T> last_{};
  mutable T last_s_ = T(0);
  mutable bool have_last_ = false;
};

/// Classical RK4 for a system split as the error-matrix method's is, in
/// the way Boost.Odeint's symplectic steppers take a system split in two: a
/// nominal, integrated by its rates (System::nominal_rates, on the packed
/// state's navigation block) or given at the stages (System::nominal_points
/// when !System::integrates_nominal), and the sources' linear error
/// equations about it, whose four stages each block of lanes takes at once
/// (error_rk4_step, on System::inputs). The stepper holds the method and
/// the system only evaluates. The arithmetic is Rk4's on the system's
/// operator() in another order (a test holds the two to 1e-12), in two
/// passes over the packed state where Rk4 sweeps it eight times.
struct FusedRk4 {
  /// RK4 on the packed state's navigation block: stage(i, y, t, k) writes
  /// the rates k at stage i's state y and time t.
  template <typename State, typename T, typename Stage>
  STRAPDOWN_INLINE static void nominal_step(State& x, T t, T h, Stage&& stage) {
    const T h2 = h / T(2);
    NavState<T> k1, k2, k3, k4;
    const NavState<T> x0 = layout::nav_state(x.data());
    stage(0, x0, t, k1);
    stage(1, advanced(x0, h2, k1), t + h2, k2);
    stage(2, advanced(x0, h2, k2), t + h2, k3);
    stage(3, advanced(x0, h, k3), t + h, k4);
    const T h6 = h / T(6);
    layout::store(NavState<T>{x0.C_ib + h6 * (k1.C_ib + T(2) * (k2.C_ib + k3.C_ib) + k4.C_ib),
                              x0.r_i + h6 * (k1.r_i + T(2) * (k2.r_i + k3.r_i) + k4.r_i),
                              x0.v_i + h6 * (k1.v_i + T(2) * (k2.v_i + k3.v_i) + k4.v_i)},
                  x.data());
  }

  template <typename System, typename State, typename T>
  void do_step(const System& sys, State& x, T t, T h) const {
    T* errors = x.data() + layout::error_offset;
    if constexpr (System::integrates_nominal) {
      if (sys.inputs().blocks == 0) {  // the nominal alone: no nominal points
        struct NominalOnly {  // a lambda's call is not always inlined, and its stages pass through memory
          const System& sys;
          STRAPDOWN_INLINE void operator()(int, const NavState<T>& y, T s, NavState<T>& k) const {
            sys.nominal_only_rates(y, s, k);
          }
        };
        nominal_step(x, t, h, NominalOnly{sys});
        return;
      }
      Rk4Stages<T> p;
      nominal_step(x, t, h, [&](int i, const NavState<T>& y, T s, NavState<T>& k) {
        p[std::size_t(i)] = sys.nominal_rates(y, s, k);
      });
      error_rk4_step(p, sys.inputs(), errors, h);
    } else {
      NavState<T> end;
      const Rk4Stages<T> p = sys.nominal_points(t, h, end);
      layout::store(end, x.data());
      error_rk4_step(p, sys.inputs(), errors, h);
    }
  }
};

}  // namespace strapdown
