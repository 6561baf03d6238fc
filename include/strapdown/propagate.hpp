#pragma once
/// @file propagate.hpp
/// The mission (vehicle, attitude program, constants), its timeline of
/// integration intervals between events, and the propagation of the nominal
/// trajectory together with every source's error state in one integration
/// (the memo's MAIN loop). Also the navigation computer's own nonlinear
/// equations fed with erroneous instrument outputs, for cross-checks.

#include "strapdown/attitude_program.hpp"
#include "strapdown/error_matrix.hpp"
#include "strapdown/instrument_errors.hpp"
#include "strapdown/nominal.hpp"
#include "strapdown/rk4.hpp"
#include "strapdown/vehicle.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace strapdown {

/// Everything that defines the nominal flight.
template <typename T>
struct Mission {
  Constants<T> constants;
  T elevation_rad = T(0);  ///< launch elevation alpha0 (eq. 25)
  Vehicle<T> vehicle;
  AttitudeProgram<T> program;

  NavState<T> launch() const { return launch_state(elevation_rad, constants.earth_radius_m); }
};
using Missiond = Mission<double>;

/// A stretch between two consecutive events, inside which the thrust phase
/// and the body rates do not change. On a step grid it is a run of whole
/// RK4 steps.
template <typename T>
struct Interval {
  T begin_s = T(0);
  T end_s = T(0);
  std::int64_t first_step = 0;  ///< on a Timeline: step index of begin_s
  std::int64_t steps = 0;       ///< on a Timeline: number of steps
  Phase<T> phase;
  Vector3<T> w_b = Vector3<T>::Zero();
};

/// The integration grid: every event (burn start/end, coast end, rate
/// change) falls on a step boundary.
template <typename T>
struct Timeline {
  T step_s = T(0);
  std::vector<Interval<T>> intervals;
  std::int64_t total_steps() const {
    return intervals.empty() ? 0 : intervals.back().first_step + intervals.back().steps;
  }
  T time_at(std::int64_t step) const { return static_cast<T>(step) * step_s; }
};

/// Thrown when a mission cannot be laid on the requested step grid.
struct TimelineError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

/// Thrown when the integration produces a state that is not a flight: a
/// non-finite number, or a nominal below the Earth's surface; or when an
/// adaptive integrator fails.
struct NumericalError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Step index of event time t; throws TimelineError unless t is a whole
/// number of steps (to 1e-6 of a step).
template <typename T>
std::int64_t whole_steps(T t, T step_s, const std::string& what) {
  const T n = std::round(t / step_s);
  if (std::abs(t - n * step_s) > T(1e-6) * step_s) {
    std::ostringstream msg;
    msg.precision(12);
    msg << what << " at t = " << t << " s is not a whole number of " << step_s << " s steps";
    throw TimelineError(msg.str());
  }
  return static_cast<std::int64_t>(n);
}

/// A time at which the thrust phase or the body rates change.
template <typename T>
struct Event {
  T time_s;
  std::string what;
};

/// Every event from launch to injection, in time order: phase boundaries
/// and the rate changes strictly inside the flight.
template <typename T>
std::vector<Event<T>> events(const Mission<T>& m) {
  const std::vector<Phase<T>> phases = m.vehicle.phases();
  if (phases.empty()) throw TimelineError("the vehicle has no stages");
  std::vector<Event<T>> out;
  for (const Phase<T>& p : phases) {
    const std::string name =
        "stage '" + m.vehicle.stages[p.stage].name + "' " + (p.burning() ? "burn" : "coast");
    out.push_back({p.begin_s, name + " start"});
    out.push_back({p.end_s, name + " end"});
  }
  const T end = phases.back().end_s;
  for (const RateSegment<T>& s : m.program.segments)
    for (T t : {s.from_s, s.to_s})
      if (t > T(0) && t < end) out.push_back({t, "attitude-rate change"});
  std::stable_sort(out.begin(), out.end(),
                   [](const Event<T>& a, const Event<T>& b) { return a.time_s < b.time_s; });
  return out;
}

/// The intervals between consecutive distinct events, each with the phase
/// and rates at its midpoint (the grid fields are zero).
template <typename T>
std::vector<Interval<T>> event_intervals(const Mission<T>& m) {
  const std::vector<Event<T>> ev = events(m);
  const std::vector<Phase<T>> phases = m.vehicle.phases();
  std::vector<Interval<T>> out;
  std::size_t phase = 0;
  for (std::size_t k = 0; k + 1 < ev.size(); ++k) {
    const T a = ev[k].time_s, b = ev[k + 1].time_s;
    if (!(b - a > T(1e-9) * std::max(T(1), std::abs(b)))) continue;  // the same event twice
    Interval<T> iv;
    iv.begin_s = a;
    iv.end_s = b;
    const T mid = (a + b) / T(2);
    while (phase + 1 < phases.size() && mid >= phases[phase].end_s) ++phase;
    iv.phase = phases[phase];
    iv.w_b = m.program.rates_at(mid);
    out.push_back(iv);
  }
  return out;
}

/// Lays the mission's events on a grid of step_s; throws TimelineError
/// naming the first event that is not a whole number of steps.
template <typename T>
Timeline<T> make_timeline(const Mission<T>& m, T step_s) {
  if (!(step_s > T(0)) || !std::isfinite(step_s))
    throw TimelineError("the integration step must be a positive finite number of seconds");
  for (const Event<T>& e : events(m)) whole_steps(e.time_s, step_s, e.what);
  Timeline<T> grid;
  grid.step_s = step_s;
  grid.intervals = event_intervals(m);
  for (Interval<T>& iv : grid.intervals) {
    iv.first_step = whole_steps(iv.begin_s, step_s, std::string("event"));
    iv.steps = whole_steps(iv.end_s, step_s, std::string("event")) - iv.first_step;
  }
  return grid;
}

/// The true instrument inputs at time t inside an interval: the body rates
/// of the attitude program and the thrust-axis specific force.
template <typename T>
struct TrueOutputs {
  Vector3<T> w_b;  ///< rad/s
  Vector3<T> f_b;  ///< m/s^2
};

template <typename T>
STRAPDOWN_INLINE TrueOutputs<T> true_outputs(const Mission<T>& m, const Interval<T>& iv, T t) {
  return {iv.w_b, Vector3<T>(m.vehicle.thrust_acceleration(iv.phase, t, m.constants.g0_m_s2), T(0), T(0))};
}

/// The packed state vector used by the integrator: the nominal (C
/// column-major, R, V: 15 numbers), one number of padding, then the
/// sources' error states in blocks of lane_width lanes (see SourceInputs in
/// error_matrix.hpp, and Lanes below for which source is in which lane).
namespace layout {
constexpr Eigen::Index nav_block = 15;
/// Where the blocks begin: at 16 numbers (128 bytes), so that in Eigen's
/// aligned storage every block starts on a vector boundary.
constexpr Eigen::Index error_offset = 16;

template <typename T>
NavState<T> nav_state(const T* p) {
  NavState<T> x;
  x.C_ib = Eigen::Map<const Matrix3<T>>(p);
  x.r_i = Eigen::Map<const Vector3<T>>(p + 9);
  x.v_i = Eigen::Map<const Vector3<T>>(p + 12);
  return x;
}

template <typename T>
void store(const NavState<T>& x, T* p) {
  Eigen::Map<Matrix3<T>>{p} = x.C_ib;
  Eigen::Map<Vector3<T>>{p + 9} = x.r_i;
  Eigen::Map<Vector3<T>>{p + 12} = x.v_i;
}

/// Views of a navigation state inside a packed vector, without copies.
template <typename Scalar>
struct NavMap {
  using T = std::remove_const_t<Scalar>;
  using M = std::conditional_t<std::is_const_v<Scalar>, const Matrix3<T>, Matrix3<T>>;
  using V = std::conditional_t<std::is_const_v<Scalar>, const Vector3<T>, Vector3<T>>;
  explicit NavMap(Scalar* p) : C_ib(p), r_i(p + 9), v_i(p + 12) {}
  Eigen::Map<M> C_ib;
  Eigen::Map<V> r_i;
  Eigen::Map<V> v_i;
};

/// Where each source sits in the packed state (blocks of lane_width lanes,
/// see SourceInputs): gyro and alignment errors in lanes [0, attitude),
/// then accelerometer errors, each kind padded to whole blocks with lanes
/// that stay zero. A source with no input anywhere in the flight and no
/// initial error (a scale factor on an axis that never turns or is never
/// loaded, a value of 0) has zero errors throughout, its equations being
/// linear and homogeneous: it takes no lane.
struct Lanes {
  static constexpr std::size_t none = std::size_t(-1);
  std::vector<std::size_t> of;  ///< the lane of each source, or none
  std::size_t attitude = 0;     ///< lanes [0, attitude) carry theta
  std::size_t total = 0;
};

/// Index in the packed state of component c (0-8: theta, dR, dV) of lane l.
inline std::size_t index(std::size_t l, std::size_t c) {
  return std::size_t(error_offset) + l / lane_width * block_size + c * lane_width + l % lane_width;
}

/// Size of the packed state.
inline Eigen::Index size(const Lanes& lanes) {
  return error_offset + Eigen::Index(error_components * lanes.total);
}

/// Source k from a packed state: theta, dR, dV, and dC = C [theta].
template <typename T>
ErrorState<T> error_state(const T* packed, const Lanes& lanes, std::size_t k) {
  ErrorState<T> s;
  const std::size_t l = lanes.of.at(k);
  if (l == Lanes::none) return s;
  const auto e = [&](std::size_t c) { return packed[index(l, c)]; };
  s.theta_b << e(0), e(1), e(2);
  s.dr_i << e(3), e(4), e(5);
  s.dv_i << e(6), e(7), e(8);
  s.dC = Eigen::Map<const Matrix3<T>>(packed) * skew(s.theta_b);
  return s;
}
}  // namespace layout

/// Source s's output error in interval iv (eqs. 2-7; SI), as a quadratic in
/// the thrust acceleration; zero outside the source's window.
template <typename T>
Quadratic<T> source_input_in(const Mission<T>& mission, const Source<T>& s, const Interval<T>& iv) {
  if (!s.active_on(iv.begin_s, iv.end_s)) return {};
  const T value_si = s.value * T(info(s.coefficient).si_per_unit);
  return basis_in_thrust(source_input(s.coefficient, s.axis).basis, s.axis, iv.w_b, mission.constants.g0_m_s2) *
         value_si;
}

/// Assigns the sources to lanes (see layout::Lanes).
template <typename T>
layout::Lanes source_lanes(const Mission<T>& mission, const std::vector<Source<T>>& sources) {
  const std::vector<Interval<T>> intervals = sources.empty() ? std::vector<Interval<T>>{} : event_intervals(mission);
  const auto live = [&](const Source<T>& s) {
    if (source_input(s.coefficient, s.axis).basis == Basis::initial) return s.value != T(0) && s.active_at_launch();
    for (const Interval<T>& iv : intervals) {
      const Quadratic<T> q = source_input_in(mission, s, iv);
      if (q.c0 != T(0) || q.c1 != T(0) || q.c2 != T(0)) return true;
    }
    return false;
  };
  const auto attitude = [](const Source<T>& s) { return source_input(s.coefficient, s.axis).channel < 3; };
  layout::Lanes lanes;
  lanes.of.assign(sources.size(), layout::Lanes::none);
  std::size_t next = 0;
  for (const bool kind : {true, false}) {
    for (std::size_t k = 0; k < sources.size(); ++k)
      if (attitude(sources[k]) == kind && live(sources[k])) lanes.of[k] = next++;
    next = (next + lane_width - 1) / lane_width * lane_width;
    if (kind) lanes.attitude = next;
  }
  lanes.total = next;
  return lanes;
}

/// Default RK4 step of the memo's program (Appendix 3), s.
constexpr double default_step_s = 0.01;

/// The packed state at launch: the nominal of eqs. 22-25, every error zero
/// (eqs. 24, 26) except theta(0) = phi for an alignment source, so that
/// dC(0) = C0 [phi].
template <typename T>
Eigen::Matrix<T, Eigen::Dynamic, 1> launch_packed(const Mission<T>& mission, const std::vector<Source<T>>& sources,
                                                  const layout::Lanes& lanes) {
  Eigen::Matrix<T, Eigen::Dynamic, 1> x = Eigen::Matrix<T, Eigen::Dynamic, 1>::Zero(layout::size(lanes));
  layout::store(mission.launch(), x.data());
  for (std::size_t k = 0; k < sources.size(); ++k) {
    const Source<T>& s = sources[k];
    if (lanes.of[k] == layout::Lanes::none || source_input(s.coefficient, s.axis).basis != Basis::initial) continue;
    x(Eigen::Index(layout::index(lanes.of[k], std::size_t(s.axis)))) =
        s.value * T(info(s.coefficient).si_per_unit);
  }
  return x;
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

/// The ODE system of the error-matrix method for one interval: eqs. 9 and 14
/// for the nominal, eqs. 11, 12, 15 for every source, sharing one evaluation
/// of the nominal per RK4 stage. Each source's output error (eqs. 2-7) is
/// its value times one basis function on one channel, a quadratic in the
/// thrust acceleration inside an interval (basis_in_thrust); the other
/// channels stay zero. Nothing is allocated per evaluation.
template <typename T>
class ErrorMatrixSystem {
 public:
  using State = Eigen::Matrix<T, Eigen::Dynamic, 1>;

  ErrorMatrixSystem(const Mission<T>& mission, const std::vector<Source<T>>& sources)
      : mission_(mission), sources_(sources), lanes_(source_lanes(mission, sources)) {
    inputs_.blocks = lanes_.total / lane_width;
    inputs_.attitude_blocks = lanes_.attitude / lane_width;
    inputs_.data.assign(inputs_.blocks * SourceInputs<T>::stride, T(0));
    for (std::size_t k = 0; k < sources.size(); ++k)
      if (const std::size_t l = lanes_.of[k]; l != layout::Lanes::none)
        input(l, 3 + std::size_t(sources[k].axis)) = T(1);
  }

  /// Enters an interval: the rates are constant in it, and a source outside
  /// its window has no input there.
  void set_interval(const Interval<T>& iv) {
    interval_ = &iv;
    W_b_ = skew(iv.w_b);
    for (std::size_t k = 0; k < sources_.size(); ++k) {
      const std::size_t l = lanes_.of[k];
      if (l == layout::Lanes::none) continue;
      const Quadratic<T> q = source_input_in(mission_, sources_[k], iv);
      input(l, 0) = q.c0;
      input(l, 1) = q.c1;
      input(l, 2) = q.c2;
    }
  }

  /// Eqs. 9 and 14 for the nominal alone at stage state y (NavState or
  /// layout::NavMap) and time t: writes y' to dydt and returns the nominal
  /// point that the sources' equations need.
  template <typename Nav, typename NavOut>
  STRAPDOWN_INLINE NominalPoint<T> nominal_rates(const Nav& y, T t, NavOut&& dydt) const {
    const TrueOutputs<T> in = true_outputs(mission_, *interval_, t);
    const Gravity<T> g = point_mass_gravity(Vector3<T>(y.r_i), mission_.constants.mu_m3_s2);
    nominal_derivative(y, W_b_, in.f_b, g.g_i, dydt);
    return {Matrix3<T>(y.C_ib), g.gradient, in.w_b, in.f_b};
  }

  /// The whole right-hand side. x and dxdt: any contiguous vectors of
  /// layout::size(lanes()) numbers.
  template <typename In, typename Out>
  void operator()(const In& x, Out& dxdt, T t) const {
    const NominalPoint<T> p = nominal_rates(layout::NavMap<const T>(x.data()), t, layout::NavMap<T>(dxdt.data()));
    std::fill(dxdt.data() + layout::nav_block, dxdt.data() + layout::error_offset, T(0));  // the padding
    error_derivative(p, inputs_, x.data() + layout::error_offset, dxdt.data() + layout::error_offset);
  }

  /// Where each source sits in the packed state.
  const layout::Lanes& lanes() const { return lanes_; }
  /// The sources' inputs in the current interval, by lane.
  const SourceInputs<T>& inputs() const { return inputs_; }

 private:
  /// Row r (c0, c1, c2, axis x, y, z) of lane l's inputs.
  T& input(std::size_t l, std::size_t r) {
    return inputs_.block(l / lane_width)[r * lane_width + l % lane_width];
  }

  const Mission<T>& mission_;
  const std::vector<Source<T>>& sources_;
  layout::Lanes lanes_;
  SourceInputs<T> inputs_;
  const Interval<T>* interval_ = nullptr;
  Matrix3<T> W_b_ = Matrix3<T>::Zero();  ///< [w] of the current interval
};

/// Classical RK4 for ErrorMatrixSystem, fused: the method of Rk4 (a test
/// holds the two to 1e-12) in two passes per step where Rk4 sweeps the whole
/// packed state eight times. The nominal takes its four stages first, fixed
/// size on the stack, leaving the nominal point of each; then every source
/// takes its four stages at once (error_rk4_step).
template <typename T>
class ErrorMatrixRk4 {
 public:
  using State = Eigen::Matrix<T, Eigen::Dynamic, 1>;

  void do_step(ErrorMatrixSystem<T>& sys, State& x, T t, T h) {
    const T h2 = h / T(2);
    const NavState<T> x0 = layout::nav_state(x.data());
    NavState<T> k1, k2, k3, k4;
    Rk4Stages<T> p;
    p[0] = sys.nominal_rates(x0, t, k1);
    p[1] = sys.nominal_rates(advanced(x0, h2, k1), t + h2, k2);
    p[2] = sys.nominal_rates(advanced(x0, h2, k2), t + h2, k3);
    p[3] = sys.nominal_rates(advanced(x0, h, k3), t + h, k4);
    const T h6 = h / T(6);
    layout::store(NavState<T>{x0.C_ib + h6 * (k1.C_ib + T(2) * (k2.C_ib + k3.C_ib) + k4.C_ib),
                              x0.r_i + h6 * (k1.r_i + T(2) * (k2.r_i + k3.r_i) + k4.r_i),
                              x0.v_i + h6 * (k1.v_i + T(2) * (k2.v_i + k3.v_i) + k4.v_i)},
                  x.data());
    error_rk4_step(p, sys.inputs(), x.data() + layout::error_offset, h);
  }
};

/// Integrates the system over the whole timeline, interval by interval, so
/// that every step lies inside one thrust phase and one rate segment, with
/// `stepper` (Rk4, or ErrorMatrixRk4 for ErrorMatrixSystem). The first block
/// of x must be a navigation state (see `layout`); integration stops with
/// NumericalError if it leaves the finite numbers or goes below the Earth's
/// surface.
template <typename T, typename Stepper, typename System, typename State, typename Observer>
void integrate_timeline(const Timeline<T>& grid, Stepper& stepper, System& sys, T earth_radius_m, State& x,
                        Observer&& obs) {
  const T floor2 = earth_radius_m * earth_radius_m * (T(1) - T(1e-12));
  const auto checked = [&](const State& xs, T t) {
    const T r2 = Eigen::Map<const Vector3<T>>(xs.data() + 9).squaredNorm();
    if (!std::isfinite(r2)) {
      std::ostringstream msg;
      msg << "the state is not finite at t = " << t << " s";
      throw NumericalError(msg.str());
    }
    if (r2 < floor2) {
      std::ostringstream msg;
      msg << "the nominal trajectory goes below the Earth's surface at t = " << t
          << " s (altitude " << (std::sqrt(r2) - earth_radius_m) << " m); raise the thrust or the elevation";
      throw NumericalError(msg.str());
    }
    obs(xs, t);
  };
  for (const Interval<T>& iv : grid.intervals) {
    sys.set_interval(iv);
    integrate_n_steps(stepper, sys, x, grid.time_at(iv.first_step), grid.step_s,
                      static_cast<std::size_t>(iv.steps), checked);
  }
  if (!x.allFinite()) throw NumericalError("the error states are not finite at injection");
}

/// Propagates the nominal and every source from launch to injection with RK4
/// at step_s. Each source starts from zero errors (eqs. 24, 26). The observer
/// sees the packed state (see `layout`) and the time after every step.
template <typename T, typename Observer>
Propagation<T> propagate(const Mission<T>& mission, const std::vector<Source<T>>& sources,
                         T step_s, Observer&& obs) {
  const Timeline<T> grid = make_timeline(mission, step_s);
  ErrorMatrixSystem<T> sys(mission, sources);
  Eigen::Matrix<T, Eigen::Dynamic, 1> x = launch_packed(mission, sources, sys.lanes());
  ErrorMatrixRk4<T> stepper;
  integrate_timeline(grid, stepper, sys, mission.constants.earth_radius_m, x, obs);

  Propagation<T> out;
  out.steps = grid.total_steps();
  out.time_s = grid.time_at(out.steps);
  out.nominal = layout::nav_state(x.data());
  for (std::size_t k = 0; k < sources.size(); ++k)
    out.errors.push_back(layout::error_state(x.data(), sys.lanes(), k));
  return out;
}

template <typename T>
Propagation<T> propagate(const Mission<T>& mission, const std::vector<Source<T>>& sources,
                         T step_s) {
  return propagate(mission, sources, step_s, [](const auto&, T) {});
}

/// The fixed-step RK4 propagation as a propagator object: anything callable
/// as `p(mission, sources)` returning a Propagation can stand in for it in
/// the budget functions (CvodePropagator in cvode.hpp is the other one).
template <typename T>
struct Rk4Propagator {
  T step_s = T(default_step_s);
  Propagation<T> operator()(const Mission<T>& mission, const std::vector<Source<T>>& sources) const {
    return propagate(mission, sources, step_s);
  }
};
using Rk4Propagatord = Rk4Propagator<double>;

/// The nominal trajectory alone.
template <typename T>
NavState<T> propagate_nominal(const Mission<T>& mission, T step_s) {
  return propagate(mission, std::vector<Source<T>>{}, step_s).nominal;
}

/// True and indicated state of a flight whose navigation computer integrates
/// erroneous instrument outputs.
template <typename T>
struct IndicatedFlight {
  NavState<T> truth;
  NavState<T> indicated;
};

/// The navigation computer's nonlinear equations fed with the outputs of an
/// erroneous package: C' = C'[w + dw], R'' = C'(a + da) - mu R'/|R'|^3, with
/// dw and da from eqs. 2-7 at the true rates and specific force, integrated
/// beside the true nominal. Indicated minus true is the exact error that the
/// error-matrix method linearises.
template <typename T>
class IndicatedSystem {
 public:
  using State = Eigen::Matrix<T, 2 * layout::nav_block, 1>;  ///< true, then indicated

  IndicatedSystem(const Mission<T>& mission, const InstrumentErrors<T>& errors)
      : mission_(mission), sources_(sources(errors)) {}

  /// Enters an interval: the package's output errors there, per channel, as
  /// quadratics in the thrust acceleration (the sum of its sources').
  void set_interval(const Interval<T>& iv) {
    interval_ = &iv;
    outputs_.fill(Quadratic<T>{});
    for (const Source<T>& src : sources_) {
      outputs_[std::size_t(source_input(src.coefficient, src.axis).channel)] += source_input_in(mission_, src, iv);
    }
  }

  void operator()(const State& x, State& dxdt, T t) const {
    const T mu = mission_.constants.mu_m3_s2;
    const TrueOutputs<T> in = true_outputs(mission_, *interval_, t);
    const T a = in.f_b(0);
    const TrueOutputs<T> measured{
        in.w_b + Vector3<T>(outputs_[0](a), outputs_[1](a), outputs_[2](a)),
        in.f_b + Vector3<T>(outputs_[3](a), outputs_[4](a), outputs_[5](a))};
    for (int k = 0; k < 2; ++k) {
      const TrueOutputs<T>& o = k == 0 ? in : measured;
      const layout::NavMap<const T> nav(x.data() + k * layout::nav_block);
      nominal_derivative(nav, skew(o.w_b), o.f_b, point_mass_gravity(Vector3<T>(nav.r_i), mu).g_i,
                         layout::NavMap<T>(dxdt.data() + k * layout::nav_block));
    }
  }

 private:
  const Mission<T>& mission_;
  std::vector<Source<T>> sources_;
  std::array<Quadratic<T>, 6> outputs_{};  ///< dw_b x, y, z, df_b x, y, z in the current interval
  const Interval<T>* interval_ = nullptr;
};

/// Flies the nominal and the navigation computer's indicated trajectory.
template <typename T>
IndicatedFlight<T> fly_indicated(const Mission<T>& mission, const InstrumentErrors<T>& errors,
                                 T step_s) {
  const Timeline<T> grid = make_timeline(mission, step_s);
  typename IndicatedSystem<T>::State x;
  layout::store(mission.launch(), x.data());
  // The computer starts from the misaligned attitude C0 exp([phi]).
  NavState<T> indicated = mission.launch();
  const Vector3<T> phi = initial_attitude_error(errors);
  if (phi.norm() > T(0))
    indicated.C_ib = indicated.C_ib * Eigen::AngleAxis<T>(phi.norm(), phi.normalized()).toRotationMatrix();
  layout::store(indicated, x.data() + layout::nav_block);
  IndicatedSystem<T> sys(mission, errors);
  Rk4<typename IndicatedSystem<T>::State> stepper;
  integrate_timeline(grid, stepper, sys, mission.constants.earth_radius_m, x, [](const auto&, T) {});
  return {layout::nav_state(x.data()), layout::nav_state(x.data() + layout::nav_block)};
}

}  // namespace strapdown
