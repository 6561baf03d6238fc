#pragma once
/// @file analysis/monte_carlo.hpp
/// All sources at once with random coefficients: samples of the navigation
/// computer's nonlinear equations (IndicatedSystem), each with every
/// configured coefficient drawn and every random term's noise, against the
/// linear budget. The samples share the nominal and its events, so they are
/// flown monte_carlo_lanes at a time side by side (Pack), and the truth once.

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
/// (floats: one AVX2 vector; 16 lanes measured slower).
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
/// sources and random terms (coefficient, axis, value, window, tau), by
/// 64-bit FNV-1a, and the single-precision flights' mark where they are
/// asked for. Samples of one fingerprint, seed and step are samples of
/// one sequence, however they were split.
inline std::uint64_t monte_carlo_fingerprint(const NavState<double>& truth, const InstrumentErrorsd& sigma,
                                             double step_s,
                                             SampleArithmetic arithmetic = SampleArithmetic::double_precision) {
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
  return h;
}

namespace detail {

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
/// monte_carlo_single_lanes at a time: the same streams, other bits.
template <typename T = Pack<monte_carlo_lanes>, typename Trajectory>
std::vector<MonteCarloSample> monte_carlo_samples(const Trajectory& mission, const NavState<double>& truth,
                                                  const InstrumentErrorsd& sigma, std::uint64_t seed,
                                                  std::uint64_t first, std::size_t count, double step_s,
                                                  unsigned threads = 0, const Progress& progress = {},
                                                  Frame frame = Frame::local, const TruthTrack* single = nullptr) {
  const double mu = mission.constants.mu_m3_s2;
  using Errors = std::vector<const InstrumentErrorsd*>;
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
                                      const NavLanes<T> x = fly_navigation<T>(mission, errors, &noise, step_s);
                                      std::vector<NavState<double>> states;
                                      for (int l = 0; l < lanes_of<T>; ++l) states.push_back(nav_state(x, l));
                                      return states;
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
