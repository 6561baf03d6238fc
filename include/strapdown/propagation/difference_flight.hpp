#pragma once
/// @file propagation/difference_flight.hpp
/// The Monte Carlo's flights in single precision (`integration.monte_carlo:
/// single`): each sample carries only its navigation-minus-truth
/// difference d = x - X (dC, dR, dV), in floats, and the truth is flown once
/// in double, its RK4 stages recorded (TruthTrack). The difference has a
/// small dynamic range (dR of metres to kilometres, where R needs double
/// precision), so single precision serves it, and twice as many lanes fit
/// in a vector.
///
/// RK4 of the difference is RK4 of the navigation equations minus RK4 of
/// the truth's, stage by stage: at stage i the computer's state is
/// Y_i + d_i (Y_i the truth's stage state), and its rates minus the
/// truth's are, exactly,
///   dC' = dC [w] + (C + dC) [dw],
///   dR' = dV,
///   dV' = dC f + (C + dC) df + g(R + dR) - g(R),
/// with w, f the true outputs and dw, df the package's errors (and noise).
/// The point mass's difference without cancellation: with
/// q = (2 R.dR + dR.dR)/|R|^2 and s = sqrt(1 + q),
///   a = (1 + q)^(-3/2) - 1 = -q (s^2 + s + 1) / ((s + 1) s^3),
///   g(R + dR) - g(R) = -(mu/r^2) a u - (mu/r^3)(1 + a) dR,  u = R/|R|.
/// A sample is the same whatever its lane, its batch or the thread count
/// (elementwise float arithmetic, its own streams); it differs from the
/// double flight of the same sample by the rounding of floats (the tests
/// give the bound).

#include "strapdown/propagation/nonlinear_flight.hpp"

#include <cstddef>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace strapdown {

/// The truth at one RK4 stage, as the difference's rates read it: C_ib
/// column-major, u = R/|R|, 1/|R|, mu/|R|^2, mu/|R|^3 (floats).
struct TruthStage {
  float C[9];
  float u[3];
  float inv_r, mu_r2, mu_r3;
  float pad_;
};

/// The true outputs at one stage time (the step's start, middle or end).
struct TruthOutputs {
  float w[3];
  float f[3];
  float pad_[2];
};

/// The truth's flight as the difference flights read it: for every RK4
/// step its four stages and three stage times, the truth's state before
/// each event, and its state at injection (the bits of fly_truth).
struct TruthTrack {
  std::vector<TruthStage> stages;     ///< four per step
  std::vector<TruthOutputs> outputs;  ///< three per step
  std::vector<NavState<double>> before_events;
  NavState<double> end;
};

/// Bytes a TruthTrack holds per RK4 step.
constexpr std::size_t truth_track_bytes_per_step = 4 * sizeof(TruthStage) + 3 * sizeof(TruthOutputs);

/// The truth's flight (IndicatedSystem with no package), recording what
/// the difference flights read: the truth before each event, the outputs
/// at each stage time and the state at each RK4 stage.
template <typename Trajectory>
class TruthRecorder : public IndicatedSystem<Trajectory, double> {
  using Base = IndicatedSystem<Trajectory, double>;

 public:
  using State = typename Base::State;
  using Measured = typename Base::Measured;

  TruthRecorder(const Trajectory& traj, TruthTrack& track)
      : Base(traj, {nullptr}), track_(track), mu_(traj.constants.mu_m3_s2) {}

  void at_event(State& x, double t) {
    track_.before_events.push_back(nav_state(x, 0));
    Base::at_event(x, t);
  }

  Measured measured(double t, int k) {
    const Measured m = Base::measured(t, k);
    TruthOutputs o{};
    for (int i = 0; i < 3; ++i) {
      o.w[i] = float(m.w[i]);
      o.f[i] = float(m.f[i]);
    }
    track_.outputs.push_back(o);
    return m;
  }

  template <typename Put>
  void rates(const State& x, const Measured& m, int stage, Put&& put) {
    TruthStage y{};
    for (int i = 0; i < 9; ++i) y.C[i] = float(x[std::size_t(i)]);
    const double r2 = x[9] * x[9] + x[10] * x[10] + x[11] * x[11];
    const double inv_r = 1.0 / std::sqrt(r2);
    for (int i = 0; i < 3; ++i) y.u[i] = float(x[std::size_t(9 + i)] * inv_r);
    y.inv_r = float(inv_r);
    y.mu_r2 = float(mu_ * inv_r * inv_r);
    y.mu_r3 = float(mu_ * inv_r * inv_r * inv_r);
    track_.stages.push_back(y);
    Base::rates(x, m, stage, std::forward<Put>(put));
  }

 private:
  TruthTrack& track_;
  double mu_;
};

/// Flies the truth with RK4 at step_s, as fly_truth does, and records its
/// track.
/// @throws std::invalid_argument for a gravity model other than the point
/// mass (the difference of J2 is not written out).
template <typename Trajectory>
TruthTrack record_truth(const Trajectory& traj, double step_s) {
  if (traj.gravity != GravityModel::point_mass)
    throw std::invalid_argument(
        "integration.monte_carlo: single supports the point-mass gravity only (this flight has " +
        std::string(name(traj.gravity)) + "); use double");
  const Timeline<double> grid = make_timeline(traj, step_s);
  TruthTrack track;
  const std::size_t steps = std::size_t(grid.total_steps());
  track.stages.reserve(4 * steps);
  track.outputs.reserve(3 * steps);
  TruthRecorder<Trajectory> sys(traj, track);
  track.end = nav_state(fly_system(sys, grid, surface_radius(traj)), 0);
  return track;
}

/// The differences x - X of the flights in the N float lanes of
/// Pack<N, float> (see the file's comment), lane l with package errors[l]
/// and its noise from lane l of `streams` (doubles, the same numbers as the
/// double flights draw), against the truth's recorded track.
template <typename Trajectory, int N>
class DifferenceSystem {
 public:
  using F = Pack<N, float>;
  using D = Pack<N, double>;
  using State = NavLanes<F>;  ///< dC, dR, dV
  static constexpr int lanes = N;

  /// The errors every lane's package makes at one stage time k.
  struct Measured {
    F e[6];
    int k;
  };

  DifferenceSystem(const Trajectory& traj, const TruthTrack& track,
                   const std::vector<const InstrumentErrorsd*>& errors, NoiseStreams<D>* streams)
      : traj_(traj), track_(track), packages_(errors) {
    if (const InstrumentErrorsd* noisy = LanePackages<F>::shared_random_terms(errors))
      noise_ = InstrumentNoise<D>(*noisy, streams);
    const NavState<double> start = traj.initial_state();
    for (int l = 0; l < N; ++l)
      set_difference(start_, l, initial_navigation(traj, LanePackages<double>::package(errors, l)), start);
  }

  /// Every lane's difference at the start: its computer's initial state
  /// (initial_navigation) less the truth's.
  const State& initial_state() const { return start_; }

  void set_interval(const Interval<double>& iv) {
    segment_ = traj_.segment(iv);
    packages_.set_interval(traj_, segment_, iv);
  }

  /// At the event t: each lane's computer (truth + d, in double) and the
  /// truth across each impulsive burn there (apply_impulse), the new
  /// difference rounded to floats.
  void at_event(State& x, double t) {
    NavState<double> truth = track_.before_events.at(event_++);
    for (const Impulse<double>& imp : traj_.impulses()) {
      if (!same_event(imp.time_s, t)) continue;
      NavState<double> after = truth;
      apply_impulse(after, ChannelMap<double>{}, imp.dv_b);
      for (int l = 0; l < lanes; ++l) {
        NavState<double> nav = indicated(truth, x, l);
        apply_impulse(nav, packages_.map(l), imp.dv_b);
        set_difference(x, l, nav, after);
      }
      truth = after;
    }
  }

  /// At injection: nothing happens to the computers.
  void at_injection(State&, double) const {}

  void begin_step(double h) {
    ++step_;
    if (!noise_.empty()) noise_.step(h);
  }

  STRAPDOWN_INLINE Measured measured(double /*t*/, int k) const {
    const TruthOutputs& o = track_.outputs[3 * step_ + std::size_t(k)];
    float basis[10];
    basis_functions(o.w, o.f, basis);
    Measured m;
    m.k = k;
    packages_.errors(basis, m.e);
    if (!noise_.empty())
      for (int c = 0; c < 6; ++c) m.e[c] += convert_lanes<F>(noise_.outputs()[std::size_t(c)]);
    return m;
  }

  template <typename Put>
  STRAPDOWN_INLINE void rates(const State& x, const Measured& m, int stage, Put&& put) const {
    const TruthStage& y = track_.stages[4 * step_ + std::size_t(stage)];
    const TruthOutputs& o = track_.outputs[3 * step_ + std::size_t(m.k)];
    const auto dC = [&](int i, int j) -> const F& { return x[std::size_t(i + 3 * j)]; };
    F Cn[9];  // the computer's C = C + dC
    for (int i = 0; i < 9; ++i) Cn[i] = y.C[i] + x[std::size_t(i)];
    const auto C = [&](int i, int j) -> const F& { return Cn[i + 3 * j]; };
    const float* w = o.w;
    const F* dw = m.e;
    for (int i = 0; i < 3; ++i) {  // dC [w] + (C + dC) [dw], column j of [w] being w x e_j
      put(std::size_t(i), (dC(i, 1) * w[2] - dC(i, 2) * w[1]) + (C(i, 1) * dw[2] - C(i, 2) * dw[1]));
      put(std::size_t(i + 3), (dC(i, 2) * w[0] - dC(i, 0) * w[2]) + (C(i, 2) * dw[0] - C(i, 0) * dw[2]));
      put(std::size_t(i + 6), (dC(i, 0) * w[1] - dC(i, 1) * w[0]) + (C(i, 0) * dw[1] - C(i, 1) * dw[0]));
    }
    const F* d = &x[9];
    const F ud = y.u[0] * d[0] + y.u[1] * d[1] + y.u[2] * d[2];
    const F dd = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    const F q = F(2.0f * y.inv_r) * ud + F(y.inv_r * y.inv_r) * dd;
    const F a = gravity_factor(q);
    const F ga = F(-y.mu_r2) * a, gd = F(-y.mu_r3) * (F(1.0f) + a);
    const float* f = o.f;
    const F* df = m.e + 3;
    for (int i = 0; i < 3; ++i) put(std::size_t(9 + i), x[std::size_t(12 + i)]);
    for (int i = 0; i < 3; ++i)
      put(std::size_t(12 + i), (dC(i, 0) * f[0] + dC(i, 1) * f[1] + dC(i, 2) * f[2]) +
                                   (C(i, 0) * df[0] + C(i, 1) * df[1] + C(i, 2) * df[2]) + (ga * y.u[i] + gd * d[i]));
  }

  /// a = (1 + q)^(-3/2) - 1, every lane: its binomial series to q^5 where
  /// every |q| <= series_q (the first term left out is below 2^-24 of a),
  /// else lane by lane in double.
  static STRAPDOWN_INLINE F gravity_factor(const F& q) {
    if ((q.a.abs() <= series_q).all())
      return q * (-1.5f + q * (1.875f + q * (-2.1875f + q * (2.4609375f + q * -2.70703125f))));
    F a;
    for (int l = 0; l < lanes; ++l) lane(a, l) = float(std::expm1(-1.5 * std::log1p(double(lane(q, l)))));
    return a;
  }
  /// Where the series of gravity_factor serves: 2.93 q^5 < 2^-24 * 1.5.
  static constexpr float series_q = 0.02f;

  /// Lane l's navigation state: the truth plus its difference, in double.
  static NavState<double> indicated(const NavState<double>& truth, const State& x, int l) {
    NavState<double> nav = truth;
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i) nav.C_ib(i, j) += double(lane(x[std::size_t(i + 3 * j)], l));
    for (int i = 0; i < 3; ++i) {
      nav.r_i(i) += double(lane(x[std::size_t(9 + i)], l));
      nav.v_i(i) += double(lane(x[std::size_t(12 + i)], l));
    }
    return nav;
  }

  /// Sets lane l of x to nav - truth, rounded to floats.
  static void set_difference(State& x, int l, const NavState<double>& nav, const NavState<double>& truth) {
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i) lane(x[std::size_t(i + 3 * j)], l) = float(nav.C_ib(i, j) - truth.C_ib(i, j));
    for (int i = 0; i < 3; ++i) {
      lane(x[std::size_t(9 + i)], l) = float(nav.r_i(i) - truth.r_i(i));
      lane(x[std::size_t(12 + i)], l) = float(nav.v_i(i) - truth.v_i(i));
    }
  }

 private:
  const Trajectory& traj_;
  const TruthTrack& track_;
  LanePackages<F> packages_;
  InstrumentNoise<D> noise_;
  typename Trajectory::Segment segment_{};
  std::size_t step_ = std::size_t(-1);  ///< the current step (begin_step counts them)
  std::size_t event_ = 0;
  State start_{};
};

/// Flies the differences of N float lanes (DifferenceSystem) against the
/// recorded truth, lane l with package errors[l] and its noise from lane l
/// of `streams`, each computer from the true initial state with its
/// attitude misaligned, C0 exp([phi]); returns every lane's navigation state at
/// injection (truth + d, in double).
template <int N, typename Trajectory>
std::vector<NavState<double>> fly_differences(const Trajectory& traj, const TruthTrack& track,
                                              const std::vector<const InstrumentErrorsd*>& errors,
                                              NoiseStreams<Pack<N, double>>* streams, double step_s) {
  using System = DifferenceSystem<Trajectory, N>;
  const Timeline<double> grid = make_timeline(traj, step_s);
  if (track.stages.size() != 4 * std::size_t(grid.total_steps()))
    throw std::invalid_argument("the truth's track was recorded at another step");
  System sys(traj, track, errors, streams);
  const typename System::State x = fly_system(sys, grid, 0.0);
  std::vector<NavState<double>> out;
  for (int l = 0; l < N; ++l) out.push_back(System::indicated(track.end, x, l));
  return out;
}

}  // namespace strapdown
