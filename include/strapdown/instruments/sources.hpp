#pragma once
/// @file instruments/sources.hpp
/// The sources of the error budget (the memo's EACCEL subprogram): every
/// non-zero axis or element of a package's deterministic terms, how each
/// enters its output channel (eqs. 2-7: a value times one basis function of
/// one component of w_b or f_b), its weights in an interval, and the SIMD
/// lanes the propagation carries it in.

#include "strapdown/instruments/instrument_errors.hpp"
#include "strapdown/nominal/trajectory.hpp"
#include "strapdown/types.hpp"

#include <cstddef>
#include <limits>
#include <vector>

namespace strapdown {

/// One (coefficient, axis) pair, or for a 3x3 term one (output axis,
/// input axis) element: the unit of the error budget. A source
/// acts only inside its window [window_begin_s, window_end_s) (the whole
/// flight by default), which splits an error by flight phase; an alignment
/// error acts at launch, so it counts in the window that holds t = 0.
template <typename T>
struct Source {
  Coefficient coefficient = Coefficient::drift;
  int axis = 0;      ///< 0 = x (roll), 1 = y (pitch), 2 = z (yaw); a 3x3 term's output axis i
  T value = T(0);    ///< SI (InstrumentErrors)
  T window_begin_s = -std::numeric_limits<T>::infinity();
  T window_end_s = std::numeric_limits<T>::infinity();
  int input = -1;    ///< a 3x3 term's input axis j; -1 for a per-axis term

  bool active_on(T begin_s, T end_s) const { return begin_s >= window_begin_s && end_s <= window_end_s; }
  bool active_at_launch() const { return window_begin_s <= T(0) && T(0) < window_end_s; }
};
using Sourced = Source<double>;

/// The same source of a package whatever its value: coefficient, axis,
/// input axis and window.
template <typename T>
bool same_source(const Source<T>& a, const Source<T>& b) {
  return a.coefficient == b.coefficient && a.axis == b.axis && a.input == b.input &&
         a.window_begin_s == b.window_begin_s && a.window_end_s == b.window_end_s;
}

/// Every non-zero axis or element of a deterministic term, coefficient-major
/// (elements row-major): the sources the error-matrix method propagates.
/// Random terms are not sources: their injection error is a covariance
/// (covariance.hpp).
template <typename T>
std::vector<Source<T>> sources(const InstrumentErrors<T>& errors) {
  std::vector<Source<T>> out;
  for (Coefficient c : all_coefficients()) {
    if (is_random(c)) continue;
    for (int axis = 0; axis < 3; ++axis) {
      if (info(c).shape == Shape::axes) {
        if (errors[c](axis) != T(0)) out.push_back(Source<T>{c, axis, errors[c](axis)});
        continue;
      }
      for (int j = 0; j < 3; ++j)
        if (errors.matrix(c)(axis, j) != T(0)) {
          Source<T> s{c, axis, errors.matrix(c)(axis, j)};
          s.input = j;
          out.push_back(s);
        }
    }
  }
  return out;
}

/// Gyro-rate and specific-force output errors (body axes, SI).
template <typename T>
struct OutputErrors {
  Vector3<T> dw_b = Vector3<T>::Zero();  ///< rad/s
  Vector3<T> df_b = Vector3<T>::Zero();  ///< m/s^2
};

/// What multiplies a coefficient in eqs. 2-7: every term is
/// (value in SI) x (a function of one component of the true w_b or f_b),
/// added to one output channel.
enum class Basis {
  one,     ///< e0, bias: 1
  rate,    ///< kg:       w_j
  force,   ///< e1, eP, eS of the accelerometers: f_j
  force2,  ///< e2:       f_j^2
  initial, ///< misalignment: no output error, an initial attitude error
};

/// Where a term enters: output channel 0-2 are the gyro rates about x, y,
/// z; 3-5 the specific forces along x, y, z. `input_axis` j is the body axis
/// of w_b or f_b that the basis reads. The term is the coefficient's SI
/// value times the basis function.
struct SourceInput {
  int channel;
  int input_axis;
  Basis basis;
};

/// Eqs. 2-7, generalised to every axis, and a datasheet's terms, every
/// coefficient in SI (InstrumentErrors):
///   dw_i = e0_i + e1_i f_a + e2_i f_a^2 + kg_i w_i + m_ij w_j + G_ij f_j
///   df_i = bias_i + (pulse_i + ka_i) f_i + m_ij f_j + K2_i f_i^2
/// with f_a the specific force along `g_axis`, the body axis that loads the
/// g-sensitive drifts: the trajectory's g_sensitive_axis (the memo's vehicle
/// its thrust axis x; own_axis, the gyro's own axis i, as the diagonal of
/// a datasheet's G matrix). `input` is j for a 3x3 term. A random term
/// enters its own axis with basis one.
inline SourceInput source_input(Coefficient c, int axis, int g_axis, int input = -1) {
  const int loaded = g_axis == own_axis ? axis : g_axis;
  switch (c) {
    case Coefficient::drift: return {axis, axis, Basis::one};
    case Coefficient::g_drift: return {axis, loaded, Basis::force};
    case Coefficient::g2_drift: return {axis, loaded, Basis::force2};
    case Coefficient::gyro_scale_factor: return {axis, axis, Basis::rate};
    case Coefficient::bias: return {3 + axis, axis, Basis::one};
    case Coefficient::pulse_rebalance:
    case Coefficient::accel_scale_factor: return {3 + axis, axis, Basis::force};
    case Coefficient::misalignment: return {axis, axis, Basis::initial};
    case Coefficient::gyro_misalignment: return {axis, input, Basis::rate};
    case Coefficient::g_sensitivity: return {axis, input, Basis::force};
    case Coefficient::accel_misalignment: return {3 + axis, input, Basis::force};
    case Coefficient::second_order: return {3 + axis, axis, Basis::force2};
    case Coefficient::arw:
    case Coefficient::gyro_bias_instability:
    case Coefficient::rate_random_walk: return {axis, axis, Basis::one};
    case Coefficient::vrw:
    case Coefficient::accel_bias_instability: return {3 + axis, axis, Basis::one};
  }
  return {axis, axis, Basis::one};
}

/// How source s enters its channel, the g-sensitive drifts loaded along `g_axis`.
template <typename T>
SourceInput source_input(const Source<T>& s, int g_axis) {
  return source_input(s.coefficient, s.axis, g_axis, s.input);
}

/// True for a gyro-channel (or alignment) term: it drives the attitude error.
inline bool drives_attitude(const SourceInput& in) { return in.channel < 3; }

/// The value of a basis function at the true rates and specific force.
template <typename T>
T basis_value(Basis b, int input_axis, const Vector3<T>& w_b, const Vector3<T>& f_b) {
  switch (b) {
    case Basis::one: return T(1);
    case Basis::rate: return w_b(input_axis);
    case Basis::force: return f_b(input_axis);
    case Basis::force2: return f_b(input_axis) * f_b(input_axis);
    case Basis::initial: return T(0);
  }
  return T(0);
}

/// A term's SI factors on the four basis functions (1, w_j, f_j, f_j^2): the
/// form in which the propagation carries a source's input.
template <typename T>
struct BasisWeights {
  T one = T(0), rate = T(0), force = T(0), force2 = T(0);
  bool zero() const { return one == T(0) && rate == T(0) && force == T(0) && force2 == T(0); }
};

/// The weights of a term of `value` (SI).
template <typename T>
BasisWeights<T> basis_weights(const SourceInput& in, T v) {
  BasisWeights<T> k;
  switch (in.basis) {
    case Basis::one: k.one = v; break;
    case Basis::rate: k.rate = v; break;
    case Basis::force: k.force = v; break;
    case Basis::force2: k.force2 = v; break;
    case Basis::initial: break;
  }
  return k;
}

/// Adds one source's term of eqs. 2-7 to `out`: its value SI, w_b in
/// rad/s, f_b in m/s^2, the g-sensitive drifts loaded along `g_axis`.
template <typename T>
void add_output_error(const Source<T>& s, const Vector3<T>& w_b, const Vector3<T>& f_b, int g_axis,
                      OutputErrors<T>& out) {
  const SourceInput in = source_input(s, g_axis);
  const T term = s.value * basis_value(in.basis, in.input_axis, w_b, f_b);
  if (in.channel < 3) out.dw_b(in.channel) += term;
  else out.df_b(in.channel - 3) += term;
}

/// Output errors of one source (eqs. 2-7 with a single non-zero coefficient).
template <typename T>
OutputErrors<T> output_errors(const Source<T>& s, const Vector3<T>& w_b, const Vector3<T>& f_b,
                              int g_axis) {
  OutputErrors<T> out;
  add_output_error(s, w_b, f_b, g_axis, out);
  return out;
}

/// A package's output errors as one linear map of the basis functions, per
/// output channel (dw_b x, y, z, then df_b x, y, z):
///   out_c = one_c + rate_c . w_b + force_c . f_b + force2_c . (f_b o f_b)
/// (o: element by element). The nonlinear flight evaluates a whole package
/// with it at the cost of one source.
template <typename T>
struct ChannelMap {
  Eigen::Matrix<T, 6, 1> one = Eigen::Matrix<T, 6, 1>::Zero();
  Eigen::Matrix<T, 6, 3> rate = Eigen::Matrix<T, 6, 3>::Zero();
  Eigen::Matrix<T, 6, 3> force = Eigen::Matrix<T, 6, 3>::Zero();
  Eigen::Matrix<T, 6, 3> force2 = Eigen::Matrix<T, 6, 3>::Zero();

  void add(const SourceInput& in, const BasisWeights<T>& k) {
    one(in.channel) += k.one;
    rate(in.channel, in.input_axis) += k.rate;
    force(in.channel, in.input_axis) += k.force;
    force2(in.channel, in.input_axis) += k.force2;
  }

  OutputErrors<T> operator()(const Vector3<T>& w_b, const Vector3<T>& f_b) const {
    const Eigen::Matrix<T, 6, 1> o = one + rate * w_b + force * f_b + force2 * f_b.cwiseAbs2();
    OutputErrors<T> out;
    out.dw_b = o.template head<3>();
    out.df_b = o.template tail<3>();
    return out;
  }
};

/// Output errors of a whole instrument package's deterministic terms at once.
template <typename T>
OutputErrors<T> output_errors(const InstrumentErrors<T>& errors, const Vector3<T>& w_b,
                              const Vector3<T>& f_b, int g_axis) {
  OutputErrors<T> out;
  for (const Source<T>& s : sources(errors)) add_output_error(s, w_b, f_b, g_axis, out);
  return out;
}

/// Sources are computed lane_width at a time (eight doubles: one AVX-512
/// vector, two AVX2 ones), in blocks: block b holds lanes 8b to 8b + 7, and
/// component c of its lane j is element c * lane_width + j of the block
/// (c = 0-2 theta, 3-5 dR, 6-8 dV). Every address inside a block is then a
/// compile-time offset, and the loop over a block's lanes is one vector
/// operation per line with no remainder. Unused lanes stay zero.
constexpr std::size_t lane_width = 8;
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

/// How source s enters its channel (eqs. 2-7) on trajectory `traj`, whose
/// g_sensitive_axis loads the g-sensitive drifts.
template <typename Trajectory, typename T>
SourceInput input_of(const Source<T>& s, const Trajectory& traj) {
  return source_input(s, traj.g_sensitive_axis);
}

/// Source s's weights on the basis functions in interval iv (SI); zero
/// outside the source's window.
template <typename T>
BasisWeights<T> source_weights_in(const Source<T>& s, const SourceInput& in, const Interval<T>& iv) {
  if (!s.active_on(iv.begin_s, iv.end_s)) return {};
  return basis_weights(in, s.value);
}

/// Assigns the sources to lanes (see Lanes). A source is live if
/// it has an initial error, or some interval where its window is open and
/// its basis function can be non-zero (by the trajectory's peak outputs).
template <typename Trajectory>
Lanes source_lanes(const Trajectory& traj, const std::vector<Source<typename Trajectory::Scalar>>& sources) {
  using T = typename Trajectory::Scalar;
  std::vector<TrueOutputs<T>> peaks;
  std::vector<Interval<T>> intervals;
  if (!sources.empty()) {
    intervals = event_intervals(traj);
    for (const Interval<T>& iv : intervals) peaks.push_back(traj.peak_outputs(traj.segment(iv)));
  }
  std::vector<Impulse<T>> impulses;
  if (!sources.empty()) impulses = traj.impulses();
  const auto live = [&](const Source<T>& s) {
    const SourceInput in = input_of(s, traj);
    if (in.basis == Basis::initial) return s.value != T(0) && s.active_at_launch();
    // An impulsive burn is sensed by the force terms of the interval it starts.
    for (const Impulse<T>& imp : impulses)
      for (const Interval<T>& iv : intervals)
        if (same_event(iv.begin_s, imp.time_s) && source_weights_in(s, in, iv).force != T(0) &&
            imp.dv_b(in.input_axis) != T(0))
          return true;
    for (std::size_t i = 0; i < intervals.size(); ++i) {
      const BasisWeights<T> k = source_weights_in(s, in, intervals[i]);
      const T w = peaks[i].w_b(in.input_axis), f = peaks[i].f_b(in.input_axis);
      if (k.one != T(0) || (k.rate != T(0) && w != T(0)) || ((k.force != T(0) || k.force2 != T(0)) && f != T(0)))
        return true;
    }
    return false;
  };
  Lanes lanes;
  lanes.of.assign(sources.size(), Lanes::none);
  std::size_t next = 0;
  for (const bool kind : {true, false}) {
    for (std::size_t k = 0; k < sources.size(); ++k)
      if (drives_attitude(input_of(sources[k], traj)) == kind && live(sources[k])) lanes.of[k] = next++;
    next = (next + lane_width - 1) / lane_width * lane_width;
    if (kind) lanes.attitude = next;
  }
  lanes.total = next;
  return lanes;
}

}  // namespace strapdown
