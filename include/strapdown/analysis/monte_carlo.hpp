#pragma once
/// @file analysis/monte_carlo.hpp
/// All sources at once with random coefficients: samples of the navigation
/// computer's nonlinear equations (IndicatedSystem), each with every
/// configured coefficient drawn and every random term's noise, against the
/// linear budget. The samples share the nominal and its events, so they are
/// flown monte_carlo_lanes at a time side by side (Pack), and the truth once.
/// With aiding, each sample runs the aided filter in its loop
/// (AidedIndicatedSystem: the linear covariance's gains, its own
/// measurements and feedback; docs/model.md section 8).

#include "strapdown/analysis/budget.hpp"
#include "strapdown/pack.hpp"
#include "strapdown/parallel.hpp"
#include "strapdown/propagation/difference_flight.hpp"
#include "strapdown/propagation/nonlinear_flight.hpp"
#include "strapdown/random.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace strapdown {

/// One Monte Carlo sample's injection errors (indicated minus true) in the
/// local frame at the true injection state, with the memo's orbit error and
/// the exact element differences; or in the inertial axes (components only).
using MonteCarloSample = ErrorColumns<double>;

/// How many samples are flown side by side: eight doubles, two AVX2
/// vectors (four SSE2 ones). A sample's result does not depend on it.
constexpr int monte_carlo_lanes = 8;
/// How many samples the single-precision flights carry side by side
/// (floats: one AVX2 vector; docs/speed.md has 16 against 8).
constexpr int monte_carlo_single_lanes = 8;

/// A sample's coefficients from its stream: every configured deterministic
/// axis or element drawn from N(0, value^2), in budget order; random terms
/// are kept as given (their noise is drawn during the flight).
inline InstrumentErrorsd draw_errors(const InstrumentErrorsd& sigma, GaussianStream& normal) {
  InstrumentErrorsd out;
  out.correlation_s = sigma.correlation_s;
  for (Coefficient c : all_coefficients()) {
    if (is_random(c)) {
      out[c] = sigma[c];
      continue;
    }
    for (int axis = 0; axis < 3; ++axis) {
      if (info(c).shape == Shape::axes) {
        if (sigma[c](axis) != 0) out[c](axis) = sigma[c](axis) * normal();
        continue;
      }
      for (int j = 0; j < 3; ++j)
        if (sigma.matrix(c)(axis, j) != 0) out.matrix(c)(axis, j) = sigma.matrix(c)(axis, j) * normal();
    }
  }
  return out;
}

/// The coefficients of sample `index`, from a random stream of its own
/// seeded by (seed, index), so results do not depend on threads or order.
inline InstrumentErrorsd draw_errors(const InstrumentErrorsd& sigma, std::uint64_t seed, std::uint64_t index) {
  GaussianStream normal(seed, index);
  return draw_errors(sigma, normal);
}

/// A sample's errors from the true and indicated states at injection.
inline MonteCarloSample sample_errors(const NavState<double>& truth, const NavState<double>& indicated, double mu,
                                      Frame frame) {
  const Vector3d& r = truth.r_i;
  const Vector3d& v = truth.v_i;
  MonteCarloSample s;
  if (frame == Frame::inertial) {
    s.dv_m_s = indicated.v_i - v;
    s.dr_m = indicated.r_i - r;
    return s;
  }
  const Matrix3d L = injection_frame(r, v);
  s.dv_m_s = L * (indicated.v_i - v);
  s.dr_m = L * (indicated.r_i - r);
  // The memo's orbit error with the sample's signed components.
  s.E = memo_orbit_error_ratio(s.dv_m_s, s.dr_m, v.norm(), r.norm());
  s.dH_m = r.norm() * s.E;
  const Orbit<double> o = orbit(r, v, mu), oi = orbit(indicated.r_i, indicated.v_i, mu);
  s.da_m = oi.semi_major_axis_m - o.semi_major_axis_m;
  s.de = (oi.eccentricity_vector - o.eccentricity_vector).norm();
  s.dplane_rad = (oi.angular_momentum.normalized() - o.angular_momentum.normalized()).norm();
  return s;
}

/// A fingerprint of what a Monte Carlo's samples depend on besides their
/// seed and index: the true flight's state at injection (its bits: a
/// function of the whole nominal and of the step) and the package's
/// sources and random terms (coefficient, axis, value, window, tau), the
/// single-precision flights' mark where they are asked for, and the aiding
/// the samples' filter flies (its sensors, schedules and estimate list), by
/// 64-bit FNV-1a. Samples of one fingerprint, seed and step are samples of
/// one sequence, however they were split.
inline std::uint64_t monte_carlo_fingerprint(const NavState<double>& truth, const InstrumentErrorsd& sigma,
                                             double step_s,
                                             SampleArithmetic arithmetic = SampleArithmetic::double_precision,
                                             const Aiding& aiding = Aiding{}) {
  std::uint64_t h = 14695981039346656037ull;
  const auto bytes = [&](const void* p, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) h = (h ^ static_cast<const unsigned char*>(p)[i]) * 1099511628211ull;
  };
  const auto number = [&](double x) { bytes(&x, sizeof x); };
  const auto integer = [&](std::int64_t x) { bytes(&x, sizeof x); };
  number(step_s);
  for (const Vector3d& v : {Vector3d(truth.r_i), Vector3d(truth.v_i)})
    for (int i = 0; i < 3; ++i) number(v(i));
  for (int i = 0; i < 9; ++i) number(truth.C_ib.data()[i]);
  for (const Sourced& s : sources(sigma)) {
    integer(std::int64_t(s.coefficient));
    integer(s.axis);
    integer(s.input);
    for (double x : {s.value, s.window_begin_s, s.window_end_s}) number(x);
  }
  for (const RandomTerm<double>& t : random_terms(sigma)) {
    integer(std::int64_t(t.coefficient));
    integer(t.axis);
    for (double x : {t.value, t.tau_s}) number(x);
  }
  if (arithmetic == SampleArithmetic::single_difference) integer(0x73696e676c65 /* "single" */);
  const auto schedule = [&](const MeasurementSchedule& s) {
    number(s.interval_s);
    for (const auto& w : s.windows) number(w[0]), number(w[1]);
  };
  if (aiding.gnss) {
    integer(0x676e7373 /* "gnss" */);
    number(aiding.gnss->position_sigma_m);
    number(aiding.gnss->velocity_sigma_m_s);
    schedule(aiding.gnss->schedule);
  }
  if (aiding.star_tracker) {
    integer(0x73746172 /* "star" */);
    for (int i = 0; i < 3; ++i) number(aiding.star_tracker->sigma_rad(i));
    schedule(aiding.star_tracker->schedule);
  }
  if (aiding.any())
    for (Coefficient c : aiding.estimate) integer(std::int64_t(c));
  return h;
}

/// What every sample of an aided Monte Carlo shares: the filter's gains
/// along the nominal (aided_covariance), the trajectory's event intervals
/// cut at the update times (each update an event of the flight, after any
/// impulsive burn there), and the truth, flown on that grid, at each
/// update and at injection.
struct AidedSampling {
  AidedGains gains;
  std::vector<Interval<double>> intervals;
  std::vector<NavState<double>> truth_at_update;
  NavState<double> truth;  ///< at injection
};

/// The aided Monte Carlo's shared part for the package `sigma` (the
/// filter's) with `aiding`, flown by RK4 at step_s.
template <typename Trajectory>
AidedSampling aided_sampling(const Trajectory& traj, const InstrumentErrorsd& sigma, const Aiding& aiding,
                             double step_s) {
  AidedSampling a;
  a.gains = aided_covariance(traj, sigma, aiding, {}, step_s).gains;
  std::vector<double> times;
  for (const AidedUpdate& u : a.gains.updates) times.push_back(u.t_s);
  a.intervals = split_intervals(event_intervals(traj), times);
  // The truth entering each interval that begins at an update (after the
  // event's jump), and at injection.
  struct Record : Observer {
    const std::vector<double>& times;
    std::vector<NavState<double>>& out;
    Record(const std::vector<double>& t, std::vector<NavState<double>>& o) : times(t), out(o) {}
    void enter(const Interval<double>& iv, std::size_t k, const NavLanes<double>& x) {
      if (k > 0 && out.size() < times.size() && same_event(times[out.size()], iv.begin_s)) out.push_back(nav_state(x, 0));
    }
  } record(times, a.truth_at_update);
  IndicatedSystem<Trajectory, double> sys(traj, {nullptr});
  a.truth = nav_state(fly_system(sys, make_timeline(a.intervals, step_s), surface_radius(traj), record), 0);
  if (!times.empty() && same_event(times.back(), a.intervals.back().end_s))
    a.truth_at_update.push_back(a.truth);  // one at injection
  if (a.truth_at_update.size() != times.size())
    throw std::logic_error("aided_sampling: an update time is not an event of the split flight");
  return a;
}

/// The navigation computers of IndicatedSystem, each with the filter of
/// `aided` in the loop: an error-state Kalman filter whose covariance and
/// gains are the linear covariance's along the nominal (the Jacobians
/// about a sample's own estimate differ from the nominal's at second order
/// in its error: metres and arcseconds against the trajectory's
/// kilometres), and whose estimate is each sample's own. At each update
/// (an event of aided.intervals) each lane measures the truth plus noise
/// from its own aiding stream, takes dx = K (its navigation minus the
/// measurement) and feeds it back: C <- Exp(-psi) C, (R, V) -= Phi(t, 0) e,
/// each estimated source's value less its estimate (the package's output
/// compensated, LanePackages::compensate), each random state's estimate
/// subtracted from its channel's output (a Gauss-Markov estimate decaying
/// with its correlation time, held over a step as the noise is). The
/// filter's error state is then zero again.
template <typename Trajectory, typename T>
class AidedIndicatedSystem : public IndicatedSystem<Trajectory, T> {
  using Base = IndicatedSystem<Trajectory, T>;

 public:
  using State = typename Base::State;
  using Measured = typename Base::Measured;
  static constexpr int lanes = lanes_of<T>;

  AidedIndicatedSystem(const Trajectory& traj, const std::vector<const InstrumentErrorsd*>& errors,
                       NoiseStreams<T>* noise, NoiseStreams<T>& measurement, const AidedSampling& aided)
      : Base(traj, errors, noise),
        measurement_(measurement),
        aided_(aided),
        estimate_(aided.gains.random.size(), T(0)) {}

  /// At the event t: the trajectory's (an impulsive burn), then the
  /// update there if there is one.
  void at_event(State& x, double t) {
    Base::at_event(x, t);
    update_at(x, t);
  }

  /// At injection: the update there if there is one.
  void at_injection(State& x, double t) { update_at(x, t); }

  void begin_step(double h) {
    decay();
    pending_s_ = h;
    Base::begin_step(h);
  }

  /// The outputs less each random state's estimate on its channel.
  STRAPDOWN_INLINE Measured measured(double t, int k) const {
    Measured m = Base::measured(t, k);
    for (std::size_t r = 0; r < estimate_.size(); ++r) {
      const int c = aided_.gains.random[r].channel;
      (c < 3 ? m.w[c] : m.f[c - 3]) -= estimate_[r];
    }
    return m;
  }

 private:
  /// The update at t, if the next one is there: every lane's measurement,
  /// estimate and feedback.
  void update_at(State& x, double t) {
    const std::vector<AidedUpdate>& updates = aided_.gains.updates;
    if (next_ >= updates.size() || !same_event(updates[next_].t_s, t)) return;
    const AidedUpdate& u = updates[next_];
    const NavState<double>& truth = aided_.truth_at_update[next_];
    ++next_;
    decay();
    pending_s_ = 0.0;
    std::vector<T> noise(u.rows.size());
    for (T& n : noise) n = measurement_();
    bool compensated = false;
    for (int l = 0; l < lanes; ++l) compensated = update_lane(x, l, u, truth, noise) || compensated;
    if (compensated) this->refresh();
  }

  /// Lane l's update u against the truth there, its measurement noise
  /// lane l of `noise` (per row, unit variance): dx = K y with y its
  /// navigation minus the measurement, fed back; whether a source was
  /// compensated. (Inlined: its products then fuse as they did written out
  /// in update_at, so that a sample keeps its bits.)
  STRAPDOWN_INLINE bool update_lane(State& x, int l, const AidedUpdate& u, const NavState<double>& truth,
                                    const std::vector<T>& noise) {
    const AidedGains& g = aided_.gains;
    const std::size_t m = g.sources.size();
    NavState<double> nav = nav_state(x, l);
    const Eigen::VectorXd dx = u.K * innovation(u, nav, truth, noise, l);
    nav.C_ib = so3::exp(Vector3d(-dx.head<3>())) * nav.C_ib;
    const Vector6<double> d = u.phi * dx.segment<6>(3);
    nav.r_i -= d.head<3>();
    nav.v_i -= d.tail<3>();
    set_nav_state(x, l, nav);
    bool compensated = false;
    for (std::size_t s = 0; s < m; ++s)
      if (g.estimated[s] && dx(Eigen::Index(9 + s)) != 0.0) {
        this->compensate(l, g.sources[s], dx(Eigen::Index(9 + s)) * g.sources[s].value);
        compensated = true;
      }
    for (std::size_t r = 0; r < estimate_.size(); ++r) lane(estimate_[r], l) += dx(Eigen::Index(9 + m + r));
    return compensated;
  }

  /// The navigation state nav less the measurement of the truth (plus
  /// lane l of the rows' noise): position, velocity, and the attitude
  /// error about the body axes, C' C_nav = I + [theta] (to second order:
  /// its antisymmetric part).
  static STRAPDOWN_INLINE Eigen::VectorXd innovation(const AidedUpdate& u, const NavState<double>& nav,
                                                     const NavState<double>& truth, const std::vector<T>& noise,
                                                     int l) {
    const Matrix3d D = truth.C_ib.transpose() * nav.C_ib;
    const Vector3d theta = Vector3d(D(2, 1) - D(1, 2), D(0, 2) - D(2, 0), D(1, 0) - D(0, 1)) / 2.0;
    const Eigen::Index p = Eigen::Index(u.rows.size());
    Eigen::VectorXd y(p);
    for (Eigen::Index k = 0; k < p; ++k) {
      const MeasurementRow& row = u.rows[std::size_t(k)];
      const double n = row.sigma * lane(noise[std::size_t(k)], l);
      switch (row.kind) {
        case MeasurementRow::Kind::position: y(k) = nav.r_i(row.axis) - (truth.r_i(row.axis) + n); break;
        case MeasurementRow::Kind::velocity: y(k) = nav.v_i(row.axis) - (truth.v_i(row.axis) + n); break;
        case MeasurementRow::Kind::attitude: y(k) = theta(row.axis) - n; break;
      }
    }
    return y;
  }

  /// The Gauss-Markov estimates carried over the step just taken.
  void decay() {
    if (pending_s_ <= 0.0) return;
    for (std::size_t r = 0; r < estimate_.size(); ++r)
      if (const double tau = aided_.gains.random[r].tau_s; tau > 0.0) estimate_[r] *= std::exp(-pending_s_ / tau);
    pending_s_ = 0.0;
  }

  NoiseStreams<T>& measurement_;
  const AidedSampling& aided_;
  std::vector<T> estimate_;  ///< each random state's estimate, every lane
  std::size_t next_ = 0;     ///< the next update
  double pending_s_ = 0.0;   ///< the step the estimates have not decayed over
};

/// Flies the navigation computers of fly_navigation with the filter of
/// `aided` in the loop (AidedIndicatedSystem), the measurement noise from
/// `measurement`; an update at injection applied.
template <typename T, typename Trajectory>
NavLanes<T> fly_aided_navigation(const Trajectory& traj, const std::vector<const InstrumentErrorsd*>& errors,
                                 NoiseStreams<T>* streams, NoiseStreams<T>& measurement, const AidedSampling& aided,
                                 double step_s) {
  const Timeline<double> grid = make_timeline(aided.intervals, step_s);
  AidedIndicatedSystem<Trajectory, T> sys(traj, errors, streams, measurement, aided);
  return fly_system(sys, grid, 0.0);
}

namespace detail {

/// Every lane's navigation state.
template <typename T>
std::vector<NavState<double>> lane_states(const NavLanes<T>& x) {
  std::vector<NavState<double>> states;
  for (int l = 0; l < lanes_of<T>; ++l) states.push_back(nav_state(x, l));
  return states;
}

/// Samples first to first + count - 1 of the sequence of `seed`, `width`
/// at a time, each batch's drawn coefficients flown by fly(errors, start)
/// (its samples' navigation states at injection).
template <typename Fly>
std::vector<MonteCarloSample> samples_in_batches(std::size_t width, const NavState<double>& truth, double mu,
                                                 const InstrumentErrorsd& sigma, std::uint64_t seed,
                                                 std::uint64_t first, std::size_t count, unsigned threads,
                                                 const Progress& progress, Frame frame, Fly&& fly) {
  std::vector<MonteCarloSample> out(count);
  const std::size_t batches = (count + width - 1) / width;
  Progress in_samples;
  if (progress) in_samples = [&](std::size_t done, std::size_t) { progress(std::min(done * width, count), count); };
  parallel_for(batches, threads, [&](std::size_t b) {
    // A last batch that is not full flies the samples after `count` too
    // (in the sequence, as any other) and drops them.
    const std::uint64_t start = first + b * width;
    std::vector<InstrumentErrorsd> drawn(width);
    std::vector<const InstrumentErrorsd*> errors(width);
    for (std::size_t l = 0; l < width; ++l) {
      drawn[l] = draw_errors(sigma, seed, start + l);
      errors[l] = &drawn[l];
    }
    const std::vector<NavState<double>> x = fly(errors, start);
    for (std::size_t l = 0; l < width && b * width + l < count; ++l)
      out[b * width + l] = sample_errors(truth, x[l], mu, frame);
  }, in_samples);
  return out;
}

}  // namespace detail

/// Samples first to first + count - 1 of the sequence of `seed`, in order,
/// given the true state at injection (fly_truth): lanes_of<T> at a time,
/// each from its own streams (coefficients, then noise), so that a sample
/// is the same bits whatever its lane, its batch or the thread count. With
/// `single` (the truth's track, record_truth), each sample's difference
/// from the truth in single precision instead (difference_flight.hpp),
/// monte_carlo_single_lanes at a time: the same streams, other bits. With
/// `aided` (aided_sampling), each sample runs the filter in its loop, its
/// measurement noise from its own aiding stream (fly_aided_navigation),
/// and its errors are taken from aided->truth (`truth` is not used).
template <typename T = Pack<monte_carlo_lanes>, typename Trajectory>
std::vector<MonteCarloSample> monte_carlo_samples(const Trajectory& mission, const NavState<double>& truth,
                                                  const InstrumentErrorsd& sigma, std::uint64_t seed,
                                                  std::uint64_t first, std::size_t count, double step_s,
                                                  unsigned threads = 0, const Progress& progress = {},
                                                  Frame frame = Frame::local, const TruthTrack* single = nullptr,
                                                  const AidedSampling* aided = nullptr) {
  const double mu = mission.constants.mu_m3_s2;
  using Errors = std::vector<const InstrumentErrorsd*>;
  if (aided) {
    if (single) throw std::invalid_argument("the single-precision flights do not fly the aided filter");
    return detail::samples_in_batches(std::size_t(lanes_of<T>), aided->truth, mu, sigma, seed, first, count, threads,
                                      progress, frame, [&](const Errors& errors, std::uint64_t start) {
                                        NoiseStreams<T> noise(seed, start), measurement(seed, start, aiding_stream);
                                        return detail::lane_states(fly_aided_navigation<T>(
                                            mission, errors, &noise, measurement, *aided, step_s));
                                      });
  }
  if (single) {
    constexpr int N = monte_carlo_single_lanes;
    return detail::samples_in_batches(N, truth, mu, sigma, seed, first, count, threads, progress, frame,
                                      [&](const Errors& errors, std::uint64_t start) {
                                        NoiseStreams<Pack<N>> noise(seed, start);
                                        return fly_differences<N>(mission, *single, errors, &noise, step_s);
                                      });
  }
  return detail::samples_in_batches(std::size_t(lanes_of<T>), truth, mu, sigma, seed, first, count, threads, progress,
                                    frame, [&](const Errors& errors, std::uint64_t start) {
                                      NoiseStreams<T> noise(seed, start);
                                      return detail::lane_states(fly_navigation<T>(mission, errors, &noise, step_s));
                                    });
}

/// Flies sample `index` of the sequence of `seed`: the same bits as in
/// monte_carlo (flown in a batch of lanes as there, the lanes after it
/// dropped: a double alone is compiled into other fused multiply-adds).
template <typename Trajectory>
MonteCarloSample monte_carlo_sample(const Trajectory& mission, const InstrumentErrorsd& sigma, std::uint64_t seed,
                                    std::uint64_t index, double step_s, Frame frame = Frame::local) {
  return monte_carlo_samples(mission, fly_truth(mission, step_s), sigma, seed, index, 1, step_s, 1, {}, frame)[0];
}

/// Column by column a / b (0 where b is 0): the `ratio` row.
inline ErrorColumns<double> column_ratio(const ErrorColumns<double>& a, const ErrorColumns<double>& b) {
  ErrorColumns<double> r = a;
  for_each_column(r, b, [](double& x, double y) { x = y != 0 ? x / y : 0.0; });
  return r;
}

/// N samples and the sample RMS of every budget column.
struct MonteCarlo {
  std::vector<MonteCarloSample> samples;
  BudgetRowd rms;
};

/// The RMS of every column over the samples, summed in sample order (the
/// same bits whatever the threads).
inline BudgetRowd sample_rms(const std::vector<MonteCarloSample>& samples) {
  BudgetRowd acc;
  acc.group = Group::all;
  acc.coefficient = "rms";
  acc.total = true;
  for (const MonteCarloSample& s : samples) detail::accumulate_squares(acc, s);
  const double inv_n = samples.empty() ? 0.0 : 1.0 / double(samples.size());
  for_each_column(acc, acc, [&](double& a, double) { a = std::sqrt(a * inv_n); });
  return acc;
}

/// Samples 0 to n - 1 of the sequence of `seed` and their RMS.
template <typename Trajectory>
MonteCarlo monte_carlo(const Trajectory& mission, const InstrumentErrorsd& sigma, std::size_t n, std::uint64_t seed,
                       double step_s, unsigned threads = 0, const Progress& progress = {}, Frame frame = Frame::local) {
  MonteCarlo mc;
  mc.samples = monte_carlo_samples(mission, fly_truth(mission, step_s), sigma, seed, 0, n, step_s, threads,
                                   progress, frame);
  mc.rms = sample_rms(mc.samples);
  return mc;
}

}  // namespace strapdown
