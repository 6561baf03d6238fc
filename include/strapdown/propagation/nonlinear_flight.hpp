#pragma once
/// @file propagation/nonlinear_flight.hpp
/// The navigation computer's own nonlinear equations fed with the outputs
/// of an erroneous package, flown beside the true nominal: indicated minus
/// true is the exact error that the error-matrix method linearises. The
/// evidence behind --table validation and --table monte-carlo.

#include "strapdown/nominal/gravity.hpp"
#include "strapdown/instruments/instrument_errors.hpp"
#include "strapdown/instruments/noise.hpp"
#include "strapdown/instruments/sources.hpp"
#include "strapdown/propagation/layout.hpp"
#include "strapdown/nominal/navigation.hpp"
#include "strapdown/propagation/propagate.hpp"
#include "strapdown/propagation/rk4.hpp"
#include "strapdown/nominal/sampled.hpp"
#include "strapdown/pack.hpp"
#include "strapdown/random.hpp"
#include "strapdown/so3.hpp"
#include "strapdown/propagation/timeline.hpp"

#include <Eigen/Geometry>

#include <cmath>
#include <array>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <type_traits>
#include <utility>
#include <vector>

namespace strapdown {

/// True and indicated state of a flight whose navigation computer integrates
/// erroneous instrument outputs.
template <typename T>
struct IndicatedFlight {
  NavState<T> truth;
  NavState<T> indicated;
};

/// A navigation state of the flights in the lanes of T (double: one
/// flight; Pack<N>: N side by side): C_ib column-major, r_i, v_i, packed as
/// layout::store packs a NavState.
template <typename T>
using NavLanes = std::array<T, layout::nav_block>;

/// The navigation state in lane l of x.
template <typename T>
NavState<double> nav_state(const NavLanes<T>& x, int l) {
  double p[layout::nav_block];
  for (std::size_t i = 0; i < x.size(); ++i) p[i] = lane(x[i], l);
  return layout::nav_state(p);
}

/// Sets lane l of x to the navigation state s.
template <typename T>
void set_nav_state(NavLanes<T>& x, int l, const NavState<double>& s) {
  double p[layout::nav_block];
  layout::store(s, p);
  for (std::size_t i = 0; i < x.size(); ++i) lane(x[i], l) = p[i];
}

/// C' = C[w], R'' = C f + g(R) (eqs. 14, 9, 10), component by component,
/// for the flights in the lanes of T, each with its own w and f: put(i, d)
/// receives component i of the rates (put must not write x).
template <typename T, typename Put>
STRAPDOWN_INLINE void navigation_rates(const NavLanes<T>& x, const T (&w)[3], const T (&f)[3], GravityModel model,
                                       const Constantsd& k, Put&& put) {
  const auto C = [&](int i, int j) -> const T& { return x[std::size_t(i + 3 * j)]; };
  for (int i = 0; i < 3; ++i) {  // C [w]: column j of [w] is w x e_j
    put(std::size_t(i), C(i, 1) * w[2] - C(i, 2) * w[1]);
    put(std::size_t(i + 3), C(i, 2) * w[0] - C(i, 0) * w[2]);
    put(std::size_t(i + 6), C(i, 0) * w[1] - C(i, 1) * w[0]);
  }
  T g[3];
  gravity_acceleration(model, k, &x[9], g);  // by address: a copy of a Pack costs a stalled reload
  for (int i = 0; i < 3; ++i) put(std::size_t(9 + i), x[std::size_t(12 + i)]);
  for (int i = 0; i < 3; ++i) put(std::size_t(12 + i), (C(i, 0) * f[0] + C(i, 1) * f[1] + C(i, 2) * f[2]) + g[i]);
}

/// Every lane's package as weights on the basis functions 1, w_j, f_j,
/// f_j^2 of the true outputs, interval by interval: the output errors
/// (eqs. 2-7 and a datasheet's deterministic terms) of the flights in the
/// lanes of T, lane l with package errors[l] (none, or nullptr: no errors).
/// IndicatedSystem and DifferenceSystem share it.
template <typename T>
class LanePackages {
 public:
  static constexpr int lanes = lanes_of<T>;
  using Scalar = scalar_of_t<T>;

  LanePackages() = default;
  explicit LanePackages(const std::vector<const InstrumentErrorsd*>& errors) {
    for (int l = 0; l < lanes; ++l)
      if (const InstrumentErrorsd* e = package(errors, l)) sources_[std::size_t(l)] = sources(*e);
  }

  /// The package of lane l (nullptr: none).
  static const InstrumentErrorsd* package(const std::vector<const InstrumentErrorsd*>& errors, int l) {
    return std::size_t(l) < errors.size() ? errors[std::size_t(l)] : nullptr;
  }

  /// The package whose random terms every lane flies (nullptr: none has
  /// any). Every lane with a package must have the same random terms: a
  /// Monte Carlo draws only the deterministic coefficients.
  static const InstrumentErrorsd* shared_random_terms(const std::vector<const InstrumentErrorsd*>& errors) {
    const InstrumentErrorsd* noisy = nullptr;
    for (int l = 0; l < lanes; ++l)
      if (!noisy && package(errors, l) && !random_terms(*package(errors, l)).empty()) noisy = package(errors, l);
    if (!noisy) return nullptr;
    for (int l = 0; l < lanes; ++l)
      if (!package(errors, l) || !same_random_terms(*noisy, *package(errors, l)))
        throw std::invalid_argument("the flights side by side must share their random terms");
    return noisy;
  }

  /// Enters an interval of traj, whose segment is seg: each lane's package
  /// as one map of the basis functions (the sum of its sources'), and the
  /// entries that any lane has.
  template <typename Trajectory>
  void set_interval(const Trajectory& traj, const typename Trajectory::Segment& seg, const Interval<double>& iv) {
    for (int l = 0; l < lanes; ++l) {
      ChannelMap<double>& m = maps_[std::size_t(l)];
      m = ChannelMap<double>{};
      for (const Sourced& s : sources_[std::size_t(l)]) {
        const SourceInput in = input_of(s, traj);
        m.add(in, source_weights_in(s, in, iv));
      }
    }
    // A basis function that is zero all through the interval (by the
    // trajectory's peak outputs) adds exact zeros: left out.
    const TrueOutputs<double> peak = traj.peak_outputs(seg);
    const auto zero = [&](int b) { return b > 0 && (b < 4 ? peak.w_b(b - 1) : peak.f_b((b - 4) % 3)) == 0.0; };
    weights_.clear();
    basis_.clear();
    for (int c = 0; c < 6; ++c) {
      first_[std::size_t(c)] = weights_.size();
      for (int b = 0; b < 10; ++b) {
        if (zero(b)) continue;
        T k(0);
        bool any = false;
        for (int l = 0; l < lanes; ++l) {
          const ChannelMap<double>& m = maps_[std::size_t(l)];
          const double v = b == 0 ? m.one(c) : b < 4 ? m.rate(c, b - 1) : b < 7 ? m.force(c, b - 4) : m.force2(c, b - 7);
          lane(k, l) = Scalar(v);
          any = any || v != 0.0;
        }
        if (!any) continue;
        weights_.push_back(k);
        basis_.push_back(b);
      }
    }
    first_[6] = weights_.size();
  }

  /// Lane l's package less `delta` (SI) of source s (same_source; one the
  /// lane does not have is added at -delta): an estimate's compensation.
  /// It counts from the next set_interval.
  void compensate(int l, const Sourced& s, double delta) {
    std::vector<Sourced>& list = sources_[std::size_t(l)];
    for (Sourced& x : list)
      if (same_source(x, s)) {
        x.value -= delta;
        return;
      }
    list.push_back(s);
    list.back().value = -delta;
  }

  /// Lane l's map of the current interval.
  const ChannelMap<double>& map(int l) const { return maps_[std::size_t(l)]; }

  /// Every lane's output errors dw_b (0-2) and df_b (3-5) at the basis
  /// functions' values (1, w_b, f_b, f_b^2).
  STRAPDOWN_INLINE void errors(const Scalar (&basis)[10], T (&e)[6]) const {
    for (std::size_t c = 0; c < 6; ++c) {  // a register per channel, not a chain through memory
      T sum(0);
      for (std::size_t i = first_[c]; i < first_[c + 1]; ++i) sum += weights_[i] * basis[basis_[i]];
      e[c] = sum;
    }
  }

 private:
  std::array<std::vector<Sourced>, std::size_t(lanes)> sources_;
  std::array<ChannelMap<double>, std::size_t(lanes)> maps_;
  // The entries that some lane has, channel by channel: channel c's are
  // [first_[c], first_[c + 1]), each a basis function (0: 1, 1-3: w_j,
  // 4-6: f_j, 7-9: f_j^2) and every lane's weight on it.
  std::vector<T> weights_;
  std::vector<int> basis_;
  std::array<std::size_t, 7> first_{};
};

/// The basis functions 1, w_b, f_b, f_b^2 of true outputs.
template <typename S>
STRAPDOWN_INLINE void basis_functions(const S (&w)[3], const S (&f)[3], S (&basis)[10]) {
  basis[0] = S(1);
  for (int i = 0; i < 3; ++i) {
    basis[1 + i] = w[i];
    basis[4 + i] = f[i];
    basis[7 + i] = f[i] * f[i];
  }
}

/// Across an impulsive burn of dv_b, a computer whose package is `map`:
/// its velocity gains C' J (dv_b + df) with its attitude turned by dtheta =
/// (its force terms) dv_b over the burn, J = int_0^1 Exp(s dtheta) ds (the
/// burn's direction held); R does not jump. The force^2 terms have no limit
/// for an impulse and are left out, as in the linear jump
/// (ErrorMatrixSystem::at_event). With no package, the truth's C dv_b.
inline void apply_impulse(NavState<double>& nav, const ChannelMap<double>& map, const Vector3d& dv_b) {
  const Eigen::Matrix<double, 6, 1> e = map.force * dv_b;
  const Vector3d dtheta = e.head<3>();
  const Matrix3d K = skew(dtheta);
  const Matrix3d J = Matrix3d::Identity() + K / 2.0 + K * K / 6.0;  // dtheta is small
  nav.v_i += nav.C_ib * (J * (dv_b + e.tail<3>()));
  nav.C_ib = nav.C_ib * so3::exp(dtheta);
}

/// A navigation computer's state at the start: the true initial state with
/// its attitude misaligned, C0 exp([phi]), by the package's alignment
/// errors (none: the truth's).
template <typename Trajectory>
NavState<double> initial_navigation(const Trajectory& traj, const InstrumentErrorsd* errors) {
  NavState<double> s = traj.initial_state();
  const Vector3d phi = errors ? initial_attitude_error(*errors) : Vector3d::Zero();
  if (phi.norm() > 0.0) s.C_ib = s.C_ib * Eigen::AngleAxisd(phi.norm(), phi.normalized()).toRotationMatrix();
  return s;
}

/// The navigation computer's equations for the flights in the lanes of T,
/// each fed with the true outputs plus its own package's errors:
/// C' = C'[w + dw], R'' = C'(f + df) + g(R'), with dw and df from eqs. 2-7
/// (and a datasheet's terms, noise included) at the true rates and specific
/// force. A lane with no package flies the truth C' = C[w], R'' = C f + g(R),
/// from the trajectory's outputs (for a given, sampled trajectory the truth
/// is its outputs' integral). The true outputs depend on time alone, so all
/// lanes share them.
template <typename Trajectory, typename T = typename Trajectory::Scalar>
class IndicatedSystem {
 public:
  using State = NavLanes<T>;
  static constexpr int lanes = lanes_of<T>;

  /// Lane l flies errors[l] (none, or nullptr: the truth), the noise of
  /// the random terms from lane l of `streams` (needed when there are
  /// random terms). Every lane with a package must have the same random
  /// terms (LanePackages::shared_random_terms).
  IndicatedSystem(const Trajectory& traj, const std::vector<const InstrumentErrorsd*>& errors,
                  NoiseStreams<T>* streams = nullptr)
      : traj_(traj), packages_(errors) {
    static_assert(std::is_same_v<typename Trajectory::Scalar, double>, "the nonlinear flight is flown in double");
    if (const InstrumentErrorsd* noisy = LanePackages<T>::shared_random_terms(errors))
      noise_ = InstrumentNoise<T>(*noisy, streams);
    for (int l = 0; l < lanes; ++l)
      set_nav_state(start_, l, initial_navigation(traj, LanePackages<T>::package(errors, l)));
  }

  /// Every lane's computer at the start: the true initial state with its
  /// attitude misaligned by its package's alignment errors
  /// (initial_navigation).
  const State& initial_state() const { return start_; }

  /// Enters an interval (LanePackages::set_interval).
  void set_interval(const Interval<double>& iv) {
    interval_ = iv;
    segment_ = traj_.segment(iv);
    packages_.set_interval(traj_, segment_, iv);
  }

  /// Lane l's package less `delta` of source s from now on
  /// (LanePackages::compensate; call refresh after the last).
  void compensate(int l, const Sourced& s, double delta) { packages_.compensate(l, s, delta); }
  /// The current interval's maps again, after compensate.
  void refresh() { packages_.set_interval(traj_, segment_, interval_); }

  /// At the event t: each lane across an impulsive burn there
  /// (apply_impulse).
  void at_event(State& x, double t) const {
    for (const Impulse<double>& imp : traj_.impulses()) {
      if (!same_event(imp.time_s, t)) continue;
      for (int l = 0; l < lanes; ++l) {
        NavState<double> nav = nav_state(x, l);
        apply_impulse(nav, packages_.map(l), imp.dv_b);
        set_nav_state(x, l, nav);
      }
    }
  }

  /// At injection, t: nothing happens to the computers.
  void at_injection(State&, double) const {}

  /// Before a step of h: the noise held over it.
  void begin_step(double h) {
    if (!noise_.empty()) noise_.step(h);
  }

  /// Every lane's measured rates and specific force: the true outputs
  /// plus the package's errors (and the noise held over the step).
  struct Measured {
    T w[3];
    T f[3];
  };

  /// What every lane measures at t, the step's stage time `k` (0: its
  /// start, 1: its middle, 2: its end). The true outputs depend on t alone.
  STRAPDOWN_INLINE Measured measured(double t, int /*k*/) const {
    const TrueOutputs<double> in = traj_.outputs(segment_, t);
    const double w[3] = {in.w_b(0), in.w_b(1), in.w_b(2)}, f[3] = {in.f_b(0), in.f_b(1), in.f_b(2)};
    double basis[10];
    basis_functions(w, f, basis);
    T e[6];
    packages_.errors(basis, e);
    if (!noise_.empty())
      for (int c = 0; c < 6; ++c) e[c] += noise_.outputs()[std::size_t(c)];
    Measured m;
    for (int i = 0; i < 3; ++i) {
      m.w[i] = w[i] + e[i];
      m.f[i] = f[i] + e[3 + i];
    }
    return m;
  }

  /// Every lane's rates at x, RK4 stage `stage` (0-3), measuring m,
  /// component by component to put(i, d) (put must not write x).
  template <typename Put>
  STRAPDOWN_INLINE void rates(const State& x, const Measured& m, int /*stage*/, Put&& put) const {
    navigation_rates(x, m.w, m.f, traj_.gravity, traj_.constants, std::forward<Put>(put));
  }

 private:
  const Trajectory& traj_;
  LanePackages<T> packages_;
  InstrumentNoise<T> noise_;
  typename Trajectory::Segment segment_{};
  Interval<double> interval_{};
  State start_{};
};

/// Classical RK4 for IndicatedSystem: what the lanes measure taken once per
/// stage time (the middle one serving two stages), and the system told the
/// step first (the noise it holds over it). Each stage's rates go straight
/// into the next stage's state and into k1 or k2 + k3 (the last stage's
/// into the step's end), so that no more is stored: eight lanes' state is
/// 30 vectors, more than there are registers, and its stores and loads
/// are the step's cost (docs/speed.md). The arithmetic of Rk4 (rk4.hpp),
/// element by element, in its order.
struct IndicatedRk4 {
  template <typename System, typename State>
  void do_step(System& sys, State& x, double t, double h) const {
    using T = typename State::value_type;
    using S = scalar_of_t<T>;
    sys.begin_step(h);
    const S h2 = S(h / 2.0), h6 = S(h / 6.0), hs = S(h), two = S(2);
    const auto o1 = sys.measured(t, 0), o2 = sys.measured(t + h2, 1), o4 = sys.measured(t + h, 2);
    State y1, y2, k1, k23;
    sys.rates(x, o1, 0, [&](std::size_t i, const T& d) {
      k1[i] = d;
      y1[i] = x[i] + h2 * d;
    });
    sys.rates(y1, o2, 1, [&](std::size_t i, const T& d) {
      k23[i] = d;
      y2[i] = x[i] + h2 * d;
    });
    sys.rates(y2, o2, 2, [&](std::size_t i, const T& d) {
      k23[i] += d;
      y1[i] = x[i] + hs * d;
    });
    sys.rates(y1, o4, 3, [&](std::size_t i, const T& d) { x[i] += h6 * (k1[i] + two * k23[i] + d); });
  }
};

/// The checks of a navigation flight: with `surface_radius_m` set, R above
/// the surface after every step (check_flight; one lane only); at
/// injection, every lane finite.
template <typename T>
struct NavigationCheck : Observer {
  double surface_radius_m = 0.0;
  void step(const NavLanes<T>& x, double t) const {
    if constexpr (std::is_same_v<T, double>)
      if (surface_radius_m > 0.0) check_flight(x.data(), t, surface_radius_m);
  }
  void finish(const NavLanes<T>& x) const {
    for (const T& v : x)
      if (!all_finite(v)) throw NumericalError("the navigation state is not finite at injection");
  }
};

/// Checks that S is a nonlinear flight system in the lanes of
/// S::State::value_type, as fly_system steps it: a state S::State (a
/// NavLanes or the like, its components by [i]); set_interval(iv) on
/// entering an event interval; at_event(x, t) across an event (an
/// impulsive burn's jump) and at_injection(x, t) at the end; begin_step(h)
/// before each step; measured(t, k), the outputs at the step's stage time
/// k (0 start, 1 middle, 2 end), of type S::Measured; rates(x, m, stage,
/// put), the state's rates at RK4 stage `stage` given measured m,
/// component by component to put(i, d); initial_state(), the state at the
/// start.
template <typename S, typename = void>
struct is_flight_system : std::false_type {};

namespace detail {
/// A put(i, d) that discards what it is given (is_flight_system's check).
struct DiscardRates {
  template <typename V>
  void operator()(std::size_t, const V&) const {}
};
}  // namespace detail

template <typename S>
struct is_flight_system<
    S, std::void_t<typename S::State, typename S::Measured,
                   decltype(std::declval<S&>().set_interval(std::declval<const Interval<double>&>())),
                   decltype(std::declval<S&>().at_event(std::declval<typename S::State&>(), 0.0)),
                   decltype(std::declval<S&>().at_injection(std::declval<typename S::State&>(), 0.0)),
                   decltype(std::declval<S&>().begin_step(0.0)),
                   decltype(typename S::Measured(std::declval<S&>().measured(0.0, 0))),
                   decltype(std::declval<S&>().rates(std::declval<const typename S::State&>(),
                                                     std::declval<const typename S::Measured&>(), 0,
                                                     detail::DiscardRates{})),
                   decltype(typename S::State(std::declval<const S&>().initial_state()))>> : std::true_type {};

template <typename S>
inline constexpr bool is_flight_system_v = is_flight_system<S>::value;

/// The nonlinear flight driver (fly_system below) from the state x at the
/// grid's start: a flight flown in pieces (the guided nominal, cycle by
/// cycle).
template <typename System, typename... Observers>
typename System::State fly_system_from(System& sys, const Timeline<double>& grid, typename System::State x,
                                       double surface_radius_m, Observers&&... obs) {
  static_assert(is_flight_system_v<System>,
                "fly_system: the system lacks a member of a flight system (is_flight_system: State, Measured, "
                "set_interval, at_event, at_injection, begin_step, measured, rates, initial_state)");
  using Lane = typename System::State::value_type;
  NavigationCheck<Lane> check;
  check.surface_radius_m = surface_radius_m;
  IndicatedRk4 stepper;
  integrate_timeline(grid, stepper, sys, x, check, std::forward<Observers>(obs)...);
  sys.at_injection(x, grid.intervals.back().end_s);
  return x;
}

/// The nonlinear flight driver: flies `sys` from its initial state over
/// `grid` with IndicatedRk4 (integrate_timeline: sys enters each interval,
/// is told of each event, and at injection of the end), each step checked
/// by NavigationCheck (with surface_radius_m > 0, R above it: one lane
/// only) and seen by the observers `obs` (see Observer); returns the state
/// at injection. Every nonlinear flight of the library (the truth, the
/// navigation computers, their single-precision differences, the aided
/// filter in the loop) is a system flown by this one function.
/// @throws NumericalError when the state leaves the flight (NavigationCheck).
template <typename System, typename... Observers>
typename System::State fly_system(System& sys, const Timeline<double>& grid, double surface_radius_m,
                                  Observers&&... obs) {
  return fly_system_from(sys, grid, sys.initial_state(), surface_radius_m, std::forward<Observers>(obs)...);
}

/// Flies the navigation computer with RK4 at step_s for each lane of T,
/// lane l with package errors[l] (none: the truth) and its noise from
/// lane l of `streams`. Each computer starts from the true initial state with its
/// attitude misaligned, C0 exp([phi]). With surface_radius_m > 0 (the
/// truth's flight) R is checked against it after every step.
template <typename T, typename Trajectory>
NavLanes<T> fly_navigation(const Trajectory& traj, const std::vector<const InstrumentErrorsd*>& errors,
                           NoiseStreams<T>* streams, double step_s, double surface_radius_m = 0.0) {
  const Timeline<double> grid = make_timeline(traj, step_s);
  IndicatedSystem<Trajectory, T> sys(traj, errors, streams);
  return fly_system(sys, grid, surface_radius_m);
}

/// The true flight alone: the nominal integrated from the trajectory's
/// outputs with RK4 at step_s, as beside every indicated flight.
template <typename Trajectory>
NavState<double> fly_truth(const Trajectory& traj, double step_s) {
  return nav_state(fly_navigation<double>(traj, {nullptr}, nullptr, step_s, surface_radius(traj)), 0);
}

/// Flies the nominal and the navigation computer's indicated trajectory
/// with RK4 at step_s. The computer starts from the misaligned attitude
/// C0 exp([phi]). A package with random terms draws their noise from
/// `stream` (required then).
template <typename Trajectory>
IndicatedFlight<double> fly_indicated(const Trajectory& traj, const InstrumentErrorsd& errors, double step_s,
                                      NoiseStream* stream = nullptr) {
  IndicatedFlight<double> f;
  f.truth = fly_truth(traj, step_s);
  f.indicated = nav_state(fly_navigation<double>(traj, {&errors}, stream, step_s), 0);
  return f;
}

}  // namespace strapdown
