#pragma once
/// @file nominal/sampled.hpp
/// A nominal trajectory that the user brings, as samples in time (from a
/// file or from arrays): position and velocity in an Earth-centred inertial
/// frame, the body-to-inertial attitude quaternion, and the specific force
/// and body rate the instruments sense (given, or derived from the other
/// samples). Events are times repeated on two consecutive samples.
///
/// Interpolation between samples k and k+1 (h apart, s = (t - t_k)/h):
///   R: cubic Hermite on R with V at both ends (fourth order);
///   V: cubic Hermite on V with A = C f + g(R) at both ends (fourth order);
///   C: C_k Exp(theta(s)), theta a cubic Hermite on the rotation vector with
///      theta(0) = 0, theta(1) = Log(C_k^T C_k+1), theta' = h w_k at s = 0 and
///      h Jr^-1(theta) w_k+1 at s = 1 (Jr the right Jacobian of SO(3)): exact
///      for a constant-rate rotation, fourth order otherwise;
///   f, w: the cubic through the four nearest samples between the same two
///      events (fewer where the run has fewer), fourth order.

#include "strapdown/errors.hpp"
#include "strapdown/nominal/gravity.hpp"
#include "strapdown/nominal/interpolation.hpp"
#include "strapdown/nominal/navigation.hpp"
#include "strapdown/so3.hpp"
#include "strapdown/nominal/trajectory.hpp"
#include "strapdown/types.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace strapdown {

/// One sample of a trajectory.
template <typename T>
struct TrajectorySample {
  T t_s = T(0);
  Vector3<T> r_i = Vector3<T>::Zero();         ///< position, Earth-centred inertial, m
  Vector3<T> v_i = Vector3<T>::Zero();         ///< velocity, m/s
  Eigen::Quaternion<T> q_ib = Eigen::Quaternion<T>::Identity();  ///< body to inertial: v_i = q v_b q*
  Vector3<T> f_b = Vector3<T>::Zero();         ///< specific force, body axes, m/s^2
  Vector3<T> w_b = Vector3<T>::Zero();         ///< body rate, body axes, rad/s
};
using TrajectorySampled = TrajectorySample<double>;

/// Largest |q| - 1 accepted in a sample's quaternion (which is then
/// normalised): a quaternion rounded to five decimals, as the CCSDS Blue
/// Book's own AEM example writes them, is off by up to about 2e-5; one off
/// by more than 1e-3 is not a rounded unit quaternion but a mistake.
constexpr double quaternion_norm_tolerance = 1e-3;

namespace detail {
/// Runs of samples between events: [begin, end) index ranges.
template <typename T>
std::vector<std::pair<std::size_t, std::size_t>> runs(const std::vector<TrajectorySample<T>>& s) {
  std::vector<std::pair<std::size_t, std::size_t>> out;
  std::size_t begin = 0;
  for (std::size_t i = 1; i < s.size(); ++i)
    if (s[i].t_s == s[i - 1].t_s) {
      out.push_back({begin, i});
      begin = i;
    }
  out.push_back({begin, s.size()});
  return out;
}

/// The derivative at t_j of the polynomial through value(m) at the (up to)
/// five samples m nearest j in the run [lo, hi) between two events: fourth
/// order in the spacing where five are at hand.
template <typename T, typename Value>
Vector3<T> sample_derivative(const std::vector<TrajectorySample<T>>& s, std::size_t j, std::size_t lo, std::size_t hi,
                             Value&& value) {
  const std::size_t first = window(j, 5, lo, hi), n = std::min<std::size_t>(5, hi - lo);
  std::vector<T> t;
  std::vector<Vector3<T>> y;
  for (std::size_t m = first; m < first + n; ++m) {
    t.push_back(s[m].t_s);
    y.push_back(value(m));
  }
  return lagrange_derivative(t, y, j - first);
}

/// dV/dt at sample j: the derivative at t_j of the polynomial through V at
/// the seven samples nearest j in its run (fewer where the run has fewer;
/// leaving j out when `skip`): sixth order in the spacing. From the
/// velocities alone, not a Hermite fit of R and V together: real files'
/// positions and velocities disagree at the millimetre level (measured on
/// tests/data/bradsease_LEO_10s.oem: 1.5 mm over 20 s), which a Hermite
/// second derivative amplifies a hundredfold at the end of a run.
template <typename T>
Vector3<T> velocity_derivative(const std::vector<TrajectorySample<T>>& s, std::size_t j, std::size_t lo,
                               std::size_t hi, bool skip = false) {
  std::vector<T> t;
  std::vector<Vector3<T>> v;
  for (std::size_t m : nearest(j, skip ? 6 : 7, lo, hi, skip)) t.push_back(s[m].t_s - s[j].t_s), v.push_back(s[m].v_i);
  return lagrange_derivative_at(t, v, T(0));
}
}  // namespace detail

/// Checks samples for a SampledTrajectory; throws TrajectoryError at the first
/// bad one. `outputs` says whether f_b and w_b are given (and so checked).
template <typename T>
void check_samples(const std::vector<TrajectorySample<T>>& s, bool outputs = true) {
  if (s.size() < 2) throw TrajectoryError(s.empty() ? 0 : s.size() - 1, "a trajectory needs at least two samples, not " + std::to_string(s.size()));
  for (std::size_t i = 0; i < s.size(); ++i) {
    const TrajectorySample<T>& x = s[i];
    const bool finite = std::isfinite(x.t_s) && x.r_i.allFinite() && x.v_i.allFinite() && x.q_ib.coeffs().allFinite() &&
                        (!outputs || (x.f_b.allFinite() && x.w_b.allFinite()));
    if (!finite) throw TrajectoryError(i, "a value is not finite");
    const T norm = x.q_ib.norm();
    if (std::abs(norm - T(1)) > T(quaternion_norm_tolerance)) {
      std::ostringstream m;
      m.precision(10);
      m << "the quaternion's norm is " << norm << ", not 1 (to " << quaternion_norm_tolerance << ")";
      throw TrajectoryError(i, m.str());
    }
    if (i == 0) continue;
    const T dt = x.t_s - s[i - 1].t_s;
    if (dt < T(0)) {
      std::ostringstream m;
      m.precision(15);
      m << "time goes backwards: " << x.t_s << " s after " << s[i - 1].t_s << " s";
      throw TrajectoryError(i, m.str());
    }
    if (dt == T(0)) {
      if (i == 1) throw TrajectoryError(i, "an event (a repeated time) at the first sample");
      if (i == s.size() - 1) throw TrajectoryError(i, "an event (a repeated time) at the last sample");
      if (s[i - 2].t_s == x.t_s) throw TrajectoryError(i, "a time appears on more than two consecutive samples");
      if (!((x.r_i - s[i - 1].r_i).norm() <= T(1e-6) * std::max(T(1), x.r_i.norm()))) {
        std::ostringstream m;
        m.precision(6);
        m << "the position jumps by " << (x.r_i - s[i - 1].r_i).norm() << " m at the event (a repeated time) t = " << x.t_s
          << " s between samples " << i - 1 << " and " << i << " (a velocity may jump there: an impulsive burn; a "
          << "position may not)";
        throw TrajectoryError(i, m.str());
      }
    } else if (dt < T(min_event_separation_s)) {
      std::ostringstream m;
      m.precision(15);
      m << "samples " << dt << " s apart (at least " << min_event_separation_s << " s, or a repeated time for an event)";
      throw TrajectoryError(i, m.str());
    }
  }
}

/// Derives f_b and w_b of every sample from the others: w from the attitude
/// (the derivative at t_k of the polynomial through the rotation vectors
/// Log(C_k^T C_j) of up to five samples j around k between the same events)
/// and f = C^T (dV/dt - g(R)) with dV/dt from the velocities of up to seven
/// samples (detail::velocity_derivative). Where `dvdt` holds a sample's
/// acceleration (an OEM may give it), that is used instead of the
/// derivative; where `w_given` holds a body rate (an attitude file may give
/// it), likewise.
template <typename T>
void derive_outputs(std::vector<TrajectorySample<T>>& s, const Constants<T>& k, GravityModel model,
                    const std::vector<std::optional<Vector3<T>>>& dvdt = {},
                    const std::vector<std::optional<Vector3<T>>>& w_given = {}) {
  check_samples(s, false);  // every run between events then has two samples or more
  for (const auto& [lo, hi] : detail::runs(s))
    for (std::size_t j = lo; j < hi; ++j) {
      const Eigen::Quaternion<T> qj = s[j].q_ib.normalized();
      s[j].w_b = j < w_given.size() && w_given[j] ? *w_given[j] : detail::sample_derivative(s, j, lo, hi, [&](std::size_t m) {
        return so3::log(Eigen::Quaternion<T>(qj.conjugate() * s[m].q_ib.normalized()));
      });
      const Vector3<T> a = j < dvdt.size() && dvdt[j] ? *dvdt[j] : detail::velocity_derivative(s, j, lo, hi);
      s[j].f_b = qj.toRotationMatrix().transpose() * (a - gravity(model, k, s[j].r_i).g_i);
    }
}

/// How well a trajectory's specific force and gravity model agree with its
/// own velocities: the largest |dV/dt - (C f + g(R))| over the samples, with
/// dV/dt differentiated from the samples as derive_outputs does.
template <typename T>
struct AccelerationCheck {
  T largest_m_s2 = T(0);
  T at_s = T(0);
};

/// A trajectory given by samples (see the file comment for interpolation).
template <typename T>
class SampledTrajectory {
 public:
  using Scalar = T;

  Constants<T> constants;
  GravityModel gravity = GravityModel::point_mass;
  /// Each gyro's g-sensitive drifts are those of the load along its own axis
  /// (the samples name no thrust axis); `trajectory.g_sensitive_axis`.
  int g_sensitive_axis = own_axis;

  /// Throws TrajectoryError for samples that cannot be flown (check_samples),
  /// and InputError for an end_s outside (first, last sample].
  /// end_s: injection; NaN means the last sample.
  SampledTrajectory(std::vector<TrajectorySample<T>> samples, const Constants<T>& k = {},
                    GravityModel model = GravityModel::point_mass,
                    T end_s = std::numeric_limits<T>::quiet_NaN())
      : constants(k), gravity(model), samples_(std::move(samples)) {
    check_samples(samples_);
    for (TrajectorySample<T>& x : samples_) x.q_ib.normalize();
    end_s_ = std::isnan(end_s) ? samples_.back().t_s : end_s;
    if (!(end_s_ > samples_.front().t_s && end_s_ <= samples_.back().t_s)) {
      std::ostringstream m;
      m.precision(15);
      m << "the injection time " << end_s_ << " s is outside the samples' span (" << samples_.front().t_s << ", "
        << samples_.back().t_s << "] s";
      throw InputError(m.str());
    }
    build();
    for (std::size_t i = 1; i < samples_.size(); ++i) {
      const TrajectorySample<T>& a = samples_[i - 1];
      const TrajectorySample<T>& b = samples_[i];
      if (b.t_s != a.t_s || !(b.t_s < end_s_) || b.v_i == a.v_i) continue;
      const Matrix3<T> C = a.q_ib.toRotationMatrix();
      impulses_.push_back({b.t_s, C.transpose() * (b.v_i - a.v_i), C});
    }
  }

  /// The same from samples without f_b and w_b: they are derived (derive_outputs).
  static SampledTrajectory derived(std::vector<TrajectorySample<T>> samples, const Constants<T>& k = {},
                                   GravityModel model = GravityModel::point_mass,
                                   T end_s = std::numeric_limits<T>::quiet_NaN(),
                                   const std::vector<std::optional<Vector3<T>>>& dvdt = {},
                                   const std::vector<std::optional<Vector3<T>>>& w_given = {}) {
    derive_outputs(samples, k, model, dvdt, w_given);
    return SampledTrajectory(std::move(samples), k, model, end_s);
  }

  const std::vector<TrajectorySample<T>>& samples() const { return samples_; }
  T end_s() const { return end_s_; }

  NavState<T> initial_state() const { return nav_of(samples_.front()); }

  /// The first sample, every event (a repeated time) before injection, and injection.
  std::vector<Event<T>> events() const {
    std::vector<Event<T>> out{{samples_.front().t_s, "the first sample"}};
    for (std::size_t i = 1; i < samples_.size(); ++i)
      if (samples_[i].t_s == samples_[i - 1].t_s && samples_[i].t_s < end_s_)
        out.push_back({samples_[i].t_s, "the event at sample " + std::to_string(i)});
    out.push_back({end_s_, "injection"});
    return out;
  }

  /// The pieces [first, last) between two events.
  struct Segment {
    std::size_t first = 0, last = 0;
  };

  Segment segment(const Interval<T>& iv) const {
    const auto lower = [&](T t) {
      return std::size_t(std::lower_bound(piece_t0_.begin(), piece_t0_.end(), t) - piece_t0_.begin());
    };
    Segment s;
    s.first = lower(iv.begin_s);
    s.last = lower(iv.end_s);  // pieces starting before the end
    if (s.last <= s.first) s.last = s.first + 1;
    return s;
  }

  STRAPDOWN_INLINE TrueOutputs<T> outputs(const Segment& seg, T t) const {
    const Piece& p = piece(seg, t);
    const T s = (t - p.t0) * p.inv_h;
    return {detail::horner(p.w, s), detail::horner(p.f, s)};
  }

  STRAPDOWN_INLINE TrajectoryPoint<T> state(const Segment& seg, T t) const {
    const Piece& p = piece(seg, t);
    const T s = (t - p.t0) * p.inv_h;
    TrajectoryPoint<T> x;
    x.nav.r_i = detail::horner(p.r, s);
    x.nav.v_i = detail::horner(p.v, s);
    x.nav.C_ib.noalias() = p.C0 * so3::exp(Vector3<T>(detail::horner(p.theta, s)));
    x.outputs = {detail::horner(p.w, s), detail::horner(p.f, s)};
    return x;
  }

  /// Bounds of |w_b| and |f_b| per axis: the largest over the samples
  /// that the segment's interpolants pass through.
  TrueOutputs<T> peak_outputs(const Segment& seg) const {
    TrueOutputs<T> m{Vector3<T>::Zero(), Vector3<T>::Zero()};
    for (std::size_t k = seg.first; k < seg.last && k < pieces_.size(); ++k)
      for (std::size_t j = pieces_[k].first_node; j < pieces_[k].first_node + pieces_[k].nodes; ++j) {
        m.w_b = m.w_b.cwiseMax(samples_[j].w_b.cwiseAbs());
        m.f_b = m.f_b.cwiseMax(samples_[j].f_b.cwiseAbs());
      }
    return m;
  }

  /// The velocity jumps at events before injection, as impulsive burns:
  /// dv_b = C^T (V+ - V-) with C the attitude just before.
  const std::vector<Impulse<T>>& impulses() const { return impulses_; }

  /// The sample times, where the interpolants' derivatives jump (sorted).
  const std::vector<T>& breakpoints() const { return piece_t0_; }

  /// The intervals between events, named by their times in seconds.
  std::vector<FlightPhase<T>> phases() const {
    std::vector<FlightPhase<T>> out;
    for (const Interval<T>& iv : intervals_between(events())) {
      std::ostringstream name;
      name.precision(12);
      name << iv.begin_s << "-" << iv.end_s << " s";
      out.push_back({name.str(), iv.begin_s, iv.end_s});
    }
    return out;
  }

 private:
  /// Interpolants of one sample interval, as power coefficients in s.
  struct Piece {
    T t0 = T(0), inv_h = T(0);
    Matrix3<T> C0;
    std::array<Vector3<T>, 4> r, v, theta, f, w;
    std::size_t first_node = 0, nodes = 0;  ///< the samples f and w pass through
  };

  static NavState<T> nav_of(const TrajectorySample<T>& x) { return {x.q_ib.toRotationMatrix(), x.r_i, x.v_i}; }

  STRAPDOWN_INLINE const Piece& piece(const Segment& seg, T t) const {
    // Samples are mostly evenly spaced: guess, then search if the guess misses.
    const std::size_t n = seg.last - seg.first;
    const T t_first = pieces_[seg.first].t0, t_last = pieces_[seg.last - 1].t0;
    std::size_t k = seg.first;
    if (n > 1 && t_last > t_first) {
      const T g = (t - t_first) / (t_last - t_first) * T(n - 1);
      k = seg.first + std::size_t(std::min(std::max(g, T(0)), T(n - 1)));
    }
    if (t < pieces_[k].t0 || (k + 1 < seg.last && t >= pieces_[k + 1].t0)) {
      const auto it = std::upper_bound(piece_t0_.begin() + std::ptrdiff_t(seg.first),
                                       piece_t0_.begin() + std::ptrdiff_t(seg.last), t);
      k = it == piece_t0_.begin() + std::ptrdiff_t(seg.first) ? seg.first : std::size_t(it - piece_t0_.begin()) - 1;
    }
    return pieces_[k];
  }

  void build() {
    std::vector<Vector3<T>> accel(samples_.size());
    for (std::size_t i = 0; i < samples_.size(); ++i) {
      const NavState<T> x = nav_of(samples_[i]);
      accel[i] = x.C_ib * samples_[i].f_b + strapdown::gravity(gravity, constants, x.r_i).g_i;
    }
    for (const auto& [lo, hi] : detail::runs(samples_)) {
      for (std::size_t a = lo; a + 1 < hi; ++a) {
        const std::size_t b = a + 1;
        const TrajectorySample<T>& sa = samples_[a];
        const TrajectorySample<T>& sb = samples_[b];
        const T h = sb.t_s - sa.t_s;
        Piece p;
        p.t0 = sa.t_s;
        p.inv_h = T(1) / h;
        p.C0 = sa.q_ib.toRotationMatrix();
        p.r = detail::hermite<Vector3<T>>(sa.r_i, h * sa.v_i, sb.r_i, h * sb.v_i);
        p.v = detail::hermite<Vector3<T>>(sa.v_i, h * accel[a], sb.v_i, h * accel[b]);
        const Vector3<T> phi = so3::log(Eigen::Quaternion<T>(sa.q_ib.conjugate() * sb.q_ib));
        p.theta = detail::hermite<Vector3<T>>(Vector3<T>::Zero(), h * sa.w_b, phi,
                                              h * so3::inverse_right_jacobian_times(phi, sb.w_b));
        const std::size_t first = detail::window(a, 4, lo, hi), n = std::min<std::size_t>(4, hi - lo);
        std::vector<T> s;
        std::vector<Vector3<T>> f, w;
        p.first_node = first;
        p.nodes = n;
        for (std::size_t j = first; j < first + n; ++j) {
          s.push_back((samples_[j].t_s - sa.t_s) / h);
          f.push_back(samples_[j].f_b);
          w.push_back(samples_[j].w_b);
        }
        p.f = detail::lagrange_coefficients(s, f);
        p.w = detail::lagrange_coefficients(s, w);
        pieces_.push_back(p);
        piece_t0_.push_back(p.t0);
      }
    }
  }

  std::vector<TrajectorySample<T>> samples_;
  T end_s_ = T(0);
  std::vector<Piece> pieces_;
  std::vector<T> piece_t0_;
  std::vector<Impulse<T>> impulses_;
};
using SampledTrajectoryd = SampledTrajectory<double>;
static_assert(gives_state_v<SampledTrajectoryd>, "a sampled trajectory gives its state at any time");

template <typename T>
AccelerationCheck<T> acceleration_check(const SampledTrajectory<T>& traj) {
  const std::vector<TrajectorySample<T>>& s = traj.samples();
  AccelerationCheck<T> out;
  for (const auto& [lo, hi] : detail::runs(s))
    for (std::size_t j = lo; j < hi; ++j) {
      const Vector3<T> a = detail::sample_derivative(s, j, lo, hi, [&](std::size_t m) { return s[m].v_i; });
      const Vector3<T> model = s[j].q_ib.toRotationMatrix() * s[j].f_b + gravity(traj.gravity, traj.constants, s[j].r_i).g_i;
      const T d = (a - model).norm();
      if (d > out.largest_m_s2) out = {d, s[j].t_s};
    }
  return out;
}

/// Default of the config's `trajectory.max_force_error_m_s2`: 1e-5 m/s^2,
/// about 1 ug. A derived specific force less accurate than that would be
/// sensed as a force the vehicle never felt, above the resolution of a
/// navigation-grade accelerometer (the HG9900 preset's bias is 25 ug);
/// docs/config.md.
constexpr double default_max_force_error_m_s2 = 1e-5;

/// How far the interpolation of a trajectory's samples can be trusted,
/// estimated from the samples themselves by leaving each one out: for each
/// sample j with a neighbour on each side between the same events, R and V
/// at t_j from the Hermite polynomial through R and V at the four nearest
/// other samples (degree 7, as an ephemeris is interpolated), dV/dt from the
/// six nearest others' velocities, f and w from the cubic through theirs (as
/// the trajectory interpolates them between samples), each against sample
/// j's own. The largest differences: an estimate, pessimistic by the
/// spacing's ratio (the left-out gap is twice the spacing), of the error
/// between samples.
template <typename T>
struct InterpolationEstimate {
  T position_m = T(0);
  T velocity_m_s = T(0);
  T force_m_s2 = T(0);    ///< the larger of dV/dt's and f's
  T rate_rad_s = T(0);
  T force_at_s = T(0);    ///< where force_m_s2 is largest
  std::size_t force_sample = 0;
  T spacing_s = T(0);     ///< the largest spacing of samples between events
  std::size_t checked = 0;  ///< samples left out (none in runs of two)
};

template <typename T>
InterpolationEstimate<T> interpolation_estimate(const std::vector<TrajectorySample<T>>& s) {
  InterpolationEstimate<T> out;
  for (const auto& [lo, hi] : detail::runs(s)) {
    for (std::size_t j = lo + 1; j < hi; ++j) out.spacing_s = std::max(out.spacing_s, s[j].t_s - s[j - 1].t_s);
    for (std::size_t j = lo + 1; j + 1 < hi; ++j) {
      std::vector<T> t, x;
      std::vector<Vector3<T>> r, v, f, w;
      for (std::size_t m : detail::nearest(j, 4, lo, hi, true)) {
        t.push_back(s[m].t_s);
        x.push_back(s[m].t_s - s[j].t_s);
        r.push_back(s[m].r_i), v.push_back(s[m].v_i), f.push_back(s[m].f_b), w.push_back(s[m].w_b);
      }
      const auto h = detail::hermite_at(t, r, v, s[j].t_s);
      // dV/dt at t_j without sample j (six others) against with it (seven).
      const T da = (detail::velocity_derivative(s, j, lo, hi, true) - detail::velocity_derivative(s, j, lo, hi)).norm();
      const T df = (detail::lagrange_coefficients(x, f)[0] - s[j].f_b).norm();
      const T dw = (detail::lagrange_coefficients(x, w)[0] - s[j].w_b).norm();
      out.position_m = std::max(out.position_m, (h[0] - s[j].r_i).norm());
      out.velocity_m_s = std::max(out.velocity_m_s, (h[1] - s[j].v_i).norm());
      out.rate_rad_s = std::max(out.rate_rad_s, dw);
      const T force = std::max(da, df);
      if (force > out.force_m_s2 || out.checked == 0) out.force_m_s2 = force, out.force_at_s = s[j].t_s, out.force_sample = j;
      ++out.checked;
    }
  }
  return out;
}

}  // namespace strapdown
