#pragma once
/// @file propagation/nonlinear_flight.hpp
/// The navigation computer's own nonlinear equations fed with the outputs
/// of an erroneous package, flown beside the true nominal: indicated minus
/// true is the exact error that the error-matrix method linearises. The
/// evidence behind --table validation and --table monte-carlo.

#include "strapdown/analysis/covariance.hpp"
#include "strapdown/nominal/gravity.hpp"
#include "strapdown/instruments/instrument_errors.hpp"
#include "strapdown/propagation/layout.hpp"
#include "strapdown/nominal/navigation.hpp"
#include "strapdown/propagation/propagate.hpp"
#include "strapdown/propagation/rk4.hpp"
#include "strapdown/nominal/sampled.hpp"
#include "strapdown/so3.hpp"
#include "strapdown/propagation/timeline.hpp"

#include <Eigen/Geometry>

#include <cmath>
#include <cstdint>
#include <random>
#include <stdexcept>
#include <vector>

namespace strapdown {

/// True and indicated state of a flight whose navigation computer integrates
/// erroneous instrument outputs.
template <typename T>
struct IndicatedFlight {
  NavState<T> truth;
  NavState<T> indicated;
};

/// A stream of N(0, 1) numbers of its own, seeded by (seed, index): a Monte
/// Carlo sample's coefficients and noise, the same whatever the threads.
class GaussianStream {
 public:
  GaussianStream(std::uint64_t seed, std::uint64_t index) {
    std::seed_seq seq{std::uint32_t(seed), std::uint32_t(seed >> 32), std::uint32_t(index), std::uint32_t(index >> 32)};
    rng_.seed(seq);
  }
  double operator()() { return normal_(rng_); }

 private:
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

/// The random terms' noise on the instrument outputs during one flight,
/// held constant over each RK4 step (zero-order hold): white noise of PSD
/// q as one sample of variance q/h per step of h; a Gauss-Markov bias by
/// its exact discretisation b' = e^(-h/tau) b + sigma sqrt(1 - e^(-2h/tau)) w,
/// from b(0) ~ N(0, sigma^2); a random walk b' = b + sqrt(q h) w from
/// b(0) = 0. A step holds the bias at its start.
template <typename T>
class InstrumentNoise {
 public:
  InstrumentNoise() = default;
  InstrumentNoise(const InstrumentErrors<T>& errors, GaussianStream* stream) : stream_(stream) {
    for (const RandomTerm<T>& t : random_terms(errors)) {
      const SourceInput in = source_input(t.coefficient, t.axis, own_axis);
      terms_.push_back({info(t.coefficient).kind, in.channel, t.value, t.tau_s, T(0), true});
    }
    if (!terms_.empty() && !stream_)
      throw std::invalid_argument("an instrument package with random terms needs a random stream to be flown");
  }

  bool empty() const { return terms_.empty(); }

  /// Draws the outputs' noise for the next step, of length h.
  void step(T h) {
    out_.setZero();
    for (Term& t : terms_) {
      T value = T(0);
      switch (t.kind) {
        case Kind::white: value = t.root * std::sqrt(T(1) / h) * T((*stream_)()); break;
        case Kind::gauss_markov:
          if (t.first) t.state = t.root * T((*stream_)());
          else t.state = std::exp(-t.last_h / t.tau) * t.state + t.root * std::sqrt(-std::expm1(T(-2) * t.last_h / t.tau)) * T((*stream_)());
          value = t.state;
          break;
        case Kind::random_walk:
          if (!t.first) t.state += t.root * std::sqrt(t.last_h) * T((*stream_)());
          value = t.state;
          break;
        case Kind::deterministic: break;
      }
      t.first = false;
      t.last_h = h;
      out_(t.channel) += value;
    }
  }

  /// dw_b (0-2) and df_b (3-5) during the current step, SI.
  const Eigen::Matrix<T, 6, 1>& outputs() const { return out_; }

 private:
  struct Term {
    Kind kind;
    int channel;
    T root;  ///< SI PSD root, or sigma
    T tau;
    T state;
    bool first;
    T last_h = T(0);
  };
  std::vector<Term> terms_;
  GaussianStream* stream_ = nullptr;
  Eigen::Matrix<T, 6, 1> out_ = Eigen::Matrix<T, 6, 1>::Zero();
};

/// C' = C'[w + dw], R'' = C'(f + df) + g(R'), with dw and df from eqs. 2-7
/// (and a datasheet's terms, noise included) at the true rates and specific
/// force, beside the truth C' = C[w], R'' = C f + g(R). Both are integrated
/// from the trajectory's outputs, so for a given (sampled) trajectory the
/// truth is its outputs' integral.
template <typename Trajectory>
class IndicatedSystem {
 public:
  using T = typename Trajectory::Scalar;
  using State = Eigen::Matrix<T, 2 * layout::nav_block, 1>;  ///< true, then indicated

  IndicatedSystem(const Trajectory& traj, const InstrumentErrors<T>& errors, GaussianStream* stream = nullptr)
      : traj_(traj), sources_(sources(errors)), noise_(errors, stream) {}

  /// Enters an interval: the package's output errors there as one map of
  /// the basis functions (the sum of its sources').
  void set_interval(const Interval<T>& iv) {
    segment_ = traj_.segment(iv);
    package_ = ChannelMap<T>{};
    for (const Source<T>& s : sources_) {
      const SourceInput in = input_of(s, traj_);
      package_.add(in, source_weights_in(s, in, iv));
    }
  }

  /// At the event t: across an impulsive burn there, the truth's velocity
  /// gains C dv_b and the computer's C' J (dv_b + df) with its attitude
  /// turned by dtheta = (its force terms) dv_b over the burn, J = int_0^1
  /// Exp(s dtheta) ds (the burn's direction held); R does not jump. The
  /// force^2 terms have no limit for an impulse and are left out, as in
  /// the linear jump (ErrorMatrixSystem::at_event).
  void at_event(State& x, T t) const {
    for (const Impulse<T>& imp : traj_.impulses()) {
      if (!same_event(imp.time_s, t)) continue;
      const Eigen::Matrix<T, 6, 1> e = package_.force * imp.dv_b;
      layout::NavMap<T> truth(x.data()), nav(x.data() + layout::nav_block);
      truth.v_i += Matrix3<T>(truth.C_ib) * imp.dv_b;
      const Vector3<T> dtheta = e.template head<3>();
      const Matrix3<T> K = skew(dtheta);
      const Matrix3<T> J = Matrix3<T>::Identity() + K / T(2) + K * K / T(6);  // dtheta is small
      nav.v_i += Matrix3<T>(nav.C_ib) * J * (imp.dv_b + e.template tail<3>());
      nav.C_ib = Matrix3<T>(nav.C_ib) * so3::exp(dtheta);
    }
  }

  /// Before a step of h: the noise held over it.
  void begin_step(T h) {
    if (!noise_.empty()) noise_.step(h);
  }

  void operator()(const State& x, State& dxdt, T t) const {
    const TrueOutputs<T> in = traj_.outputs(segment_, t);
    OutputErrors<T> e = package_(in.w_b, in.f_b);
    if (!noise_.empty()) {
      e.dw_b += noise_.outputs().template head<3>();
      e.df_b += noise_.outputs().template tail<3>();
    }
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
  InstrumentNoise<T> noise_;
  ChannelMap<T> package_;
  typename Trajectory::Segment segment_{};
};

/// RK4 on a system that holds something over each step (IndicatedSystem's
/// noise): tells it the step first.
template <typename State>
struct SteppedRk4 {
  Rk4<State> rk4;
  template <typename System, typename T>
  void do_step(System& sys, State& x, T t, T h) {
    sys.begin_step(h);
    rk4.do_step(sys, x, t, h);
  }
};

/// Flies the nominal and the navigation computer's indicated trajectory
/// with RK4 at step_s. The computer starts from the misaligned attitude
/// C0 exp([phi]). A package with random terms draws their noise from
/// `stream` (required then).
template <typename Trajectory>
IndicatedFlight<typename Trajectory::Scalar> fly_indicated(const Trajectory& traj,
                                                           const InstrumentErrors<typename Trajectory::Scalar>& errors,
                                                           typename Trajectory::Scalar step_s,
                                                           GaussianStream* stream = nullptr) {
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
  IndicatedSystem<Trajectory> sys(traj, errors, stream);
  SteppedRk4<typename IndicatedSystem<Trajectory>::State> stepper;
  integrate_timeline(grid, stepper, sys, x, FlightCheck<T>(surface_radius(traj)));
  return {layout::nav_state(x.data()), layout::nav_state(x.data() + layout::nav_block)};
}

}  // namespace strapdown
