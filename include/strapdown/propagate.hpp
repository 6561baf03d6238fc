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
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <stdexcept>
#include <string>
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

/// A run of whole RK4 steps between two consecutive events, inside which the
/// thrust phase and the body rates do not change.
template <typename T>
struct Interval {
  std::int64_t first_step = 0;
  std::int64_t steps = 0;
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
/// non-finite number, or a nominal below the Earth's surface.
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
    msg.precision(17);
    msg << what << " at t = " << t << " s is not a whole number of " << step_s << " s steps";
    throw TimelineError(msg.str());
  }
  return static_cast<std::int64_t>(n);
}

/// Lays the mission's events on a grid of step_s.
template <typename T>
Timeline<T> make_timeline(const Mission<T>& m, T step_s) {
  if (!(step_s > T(0)) || !std::isfinite(step_s))
    throw TimelineError("the integration step must be a positive finite number of seconds");
  const std::vector<Phase<T>> phases = m.vehicle.phases();
  if (phases.empty()) throw TimelineError("the vehicle has no stages");
  std::vector<std::int64_t> events;
  for (const Phase<T>& p : phases) {
    const std::string name = "stage '" + m.vehicle.stages[p.stage].name + "' " +
                             (p.burning() ? "burn" : "coast");
    events.push_back(whole_steps(p.begin_s, step_s, name + " start"));
    events.push_back(whole_steps(p.end_s, step_s, name + " end"));
  }
  const std::int64_t end = events.back();
  for (const RateSegment<T>& s : m.program.segments) {
    for (T t : {s.from_s, s.to_s}) {
      const std::int64_t n = whole_steps(t, step_s, std::string("attitude-rate change"));
      if (n > 0 && n < end) events.push_back(n);
    }
  }
  std::sort(events.begin(), events.end());
  events.erase(std::unique(events.begin(), events.end()), events.end());

  Timeline<T> grid;
  grid.step_s = step_s;
  std::size_t phase = 0;
  for (std::size_t k = 0; k + 1 < events.size(); ++k) {
    Interval<T> iv;
    iv.first_step = events[k];
    iv.steps = events[k + 1] - events[k];
    const T mid = (static_cast<T>(events[k]) + static_cast<T>(iv.steps) / T(2)) * step_s;
    while (phase + 1 < phases.size() && mid >= phases[phase].end_s) ++phase;
    iv.phase = phases[phase];
    iv.w_b = m.program.rates_at(mid);
    grid.intervals.push_back(iv);
  }
  return grid;
}

/// Packed state vector used by the integrator: the nominal (C column-major,
/// R, V) followed by one block of the same shape per source (dC, dR, dV).
namespace layout {
constexpr Eigen::Index block = 15;

template <typename T>
NavState<T> nav_state(const T* p) {
  NavState<T> x;
  x.C_ib = Eigen::Map<const Matrix3<T>>(p);
  x.r_i = Eigen::Map<const Vector3<T>>(p + 9);
  x.v_i = Eigen::Map<const Vector3<T>>(p + 12);
  return x;
}
template <typename T>
void store(const Matrix3<T>& C, const Vector3<T>& r, const Vector3<T>& v, T* p) {
  Eigen::Map<Matrix3<T>>{p} = C;
  Eigen::Map<Vector3<T>>{p + 9} = r;
  Eigen::Map<Vector3<T>>{p + 12} = v;
}
template <typename T>
ErrorState<T> error_state(const T* p) {
  const NavState<T> x = nav_state(p);
  return {x.C_ib, x.r_i, x.v_i};
}
}  // namespace layout

/// Nominal plus every source at the end of a propagation.
template <typename T>
struct Propagation {
  T time_s = T(0);
  std::int64_t steps = 0;
  NavState<T> nominal;
  std::vector<ErrorState<T>> errors;  ///< one per source, in the order given
};
using Propagationd = Propagation<double>;

/// The ODE system of the error-matrix method for one interval: eqs. 9 and 14
/// for the nominal, eqs. 11, 12, 15 for each source, sharing one evaluation
/// of the nominal's rates and specific force.
template <typename T>
class ErrorMatrixSystem {
 public:
  using State = Eigen::Matrix<T, Eigen::Dynamic, 1>;

  ErrorMatrixSystem(const Mission<T>& mission, const std::vector<Source<T>>& sources)
      : mission_(mission), sources_(sources) {}

  void set_interval(const Interval<T>& iv) { interval_ = &iv; }

  void operator()(const State& x, State& dxdt, T t) const {
    const T mu = mission_.constants.mu_m3_s2;
    const T g0 = mission_.constants.g0_m_s2;
    const Vector3<T>& w_b = interval_->w_b;
    const Vector3<T> f_b(mission_.vehicle.thrust_acceleration(interval_->phase, t, g0), T(0), T(0));

    const NavState<T> nav = layout::nav_state(x.data());
    NavState<T> d;
    nominal_derivative(nav.C_ib, nav.r_i, nav.v_i, w_b, f_b, mu, d.C_ib, d.r_i, d.v_i);
    layout::store(d.C_ib, d.r_i, d.v_i, dxdt.data());

    for (std::size_t k = 0; k < sources_.size(); ++k) {
      const Eigen::Index offset = layout::block * static_cast<Eigen::Index>(k + 1);
      const ErrorState<T> e = layout::error_state(x.data() + offset);
      const OutputErrors<T> out = output_errors(sources_[k], w_b, f_b, g0);
      ErrorState<T> de;
      error_derivative(nav.C_ib, nav.r_i, w_b, f_b, mu, e.dC, e.dr_i, e.dv_i, out.dw_b, out.df_b,
                       de.dC, de.dr_i, de.dv_i);
      layout::store(de.dC, de.dr_i, de.dv_i, dxdt.data() + offset);
    }
  }

 private:
  const Mission<T>& mission_;
  const std::vector<Source<T>>& sources_;
  const Interval<T>* interval_ = nullptr;
};

/// Integrates the system over the whole timeline, interval by interval, so
/// that every step lies inside one thrust phase and one rate segment. The
/// first block of x must be a navigation state (see `layout`); integration
/// stops with NumericalError if it leaves the finite numbers or goes below
/// the Earth's surface.
template <typename T, typename System, typename Observer>
void integrate_timeline(const Timeline<T>& grid, System& sys, T earth_radius_m,
                        Eigen::Matrix<T, Eigen::Dynamic, 1>& x, Observer&& obs) {
  using State = Eigen::Matrix<T, Eigen::Dynamic, 1>;
  Rk4<State> stepper;
  const auto checked = [&](const State& xs, T t) {
    const T r = Eigen::Map<const Vector3<T>>(xs.data() + 9).norm();
    if (!std::isfinite(r)) {
      std::ostringstream msg;
      msg << "the state is not finite at t = " << t << " s";
      throw NumericalError(msg.str());
    }
    if (r < earth_radius_m * (T(1) - T(1e-12))) {
      std::ostringstream msg;
      msg << "the nominal trajectory goes below the Earth's surface at t = " << t
          << " s (altitude " << (r - earth_radius_m) << " m); raise the thrust or the elevation";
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
/// sees the packed state (see `layout`) after every step.
template <typename T, typename Observer>
Propagation<T> propagate(const Mission<T>& mission, const std::vector<Source<T>>& sources,
                         T step_s, Observer&& obs) {
  const Timeline<T> grid = make_timeline(mission, step_s);
  Eigen::Matrix<T, Eigen::Dynamic, 1> x =
      Eigen::Matrix<T, Eigen::Dynamic, 1>::Zero(layout::block * Eigen::Index(sources.size() + 1));
  const NavState<T> x0 = mission.launch();
  layout::store(x0.C_ib, x0.r_i, x0.v_i, x.data());

  ErrorMatrixSystem<T> sys(mission, sources);
  integrate_timeline(grid, sys, mission.constants.earth_radius_m, x, obs);

  Propagation<T> out;
  out.steps = grid.total_steps();
  out.time_s = grid.time_at(out.steps);
  out.nominal = layout::nav_state(x.data());
  for (std::size_t k = 0; k < sources.size(); ++k)
    out.errors.push_back(layout::error_state(x.data() + layout::block * Eigen::Index(k + 1)));
  return out;
}

template <typename T>
Propagation<T> propagate(const Mission<T>& mission, const std::vector<Source<T>>& sources,
                         T step_s) {
  return propagate(mission, sources, step_s, [](const auto&, T) {});
}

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
  using State = Eigen::Matrix<T, Eigen::Dynamic, 1>;

  IndicatedSystem(const Mission<T>& mission, const InstrumentErrors<T>& errors)
      : mission_(mission), errors_(errors) {}

  void set_interval(const Interval<T>& iv) { interval_ = &iv; }

  void operator()(const State& x, State& dxdt, T t) const {
    const T mu = mission_.constants.mu_m3_s2;
    const T g0 = mission_.constants.g0_m_s2;
    const Vector3<T>& w_b = interval_->w_b;
    const Vector3<T> f_b(mission_.vehicle.thrust_acceleration(interval_->phase, t, g0), T(0), T(0));
    const OutputErrors<T> out = output_errors(errors_, w_b, f_b, g0);
    const Vector3<T> w_meas = w_b + out.dw_b;
    const Vector3<T> f_meas = f_b + out.df_b;

    for (int k = 0; k < 2; ++k) {
      const T* in = x.data() + k * layout::block;
      const NavState<T> nav = layout::nav_state(in);
      NavState<T> d;
      nominal_derivative(nav.C_ib, nav.r_i, nav.v_i, k == 0 ? w_b : w_meas,
                         k == 0 ? f_b : f_meas, mu, d.C_ib, d.r_i, d.v_i);
      layout::store(d.C_ib, d.r_i, d.v_i, dxdt.data() + k * layout::block);
    }
  }

 private:
  const Mission<T>& mission_;
  const InstrumentErrors<T>& errors_;
  const Interval<T>* interval_ = nullptr;
};

/// Flies the nominal and the navigation computer's indicated trajectory.
template <typename T>
IndicatedFlight<T> fly_indicated(const Mission<T>& mission, const InstrumentErrors<T>& errors,
                                 T step_s) {
  const Timeline<T> grid = make_timeline(mission, step_s);
  Eigen::Matrix<T, Eigen::Dynamic, 1> x(2 * layout::block);
  const NavState<T> x0 = mission.launch();
  for (int k = 0; k < 2; ++k) layout::store(x0.C_ib, x0.r_i, x0.v_i, x.data() + k * layout::block);
  IndicatedSystem<T> sys(mission, errors);
  integrate_timeline(grid, sys, mission.constants.earth_radius_m, x, [](const auto&, T) {});
  return {layout::nav_state(x.data()), layout::nav_state(x.data() + layout::block)};
}

}  // namespace strapdown
