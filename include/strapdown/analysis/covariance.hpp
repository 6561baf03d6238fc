#pragma once
/// @file analysis/covariance.hpp
/// Random instrument errors (angle and velocity random walk, bias
/// instability, rate random walk) as the linear covariance of the injection
/// error, along the same nominal and with the same error equations (eqs.
/// 11, 12, 15) as the memo's deterministic terms (docs/model.md section 5).
///
/// The method is the state-transition form, not P' = F P + P F' + G Q G'.
/// With psi = C theta the attitude error in inertial axes, eqs. 12 and 15
/// become psi' = C dw and dV' = psi x (C f) + C df + G dR, so the
/// position-velocity error x = (dR, dV) obeys x' = A x + (0, u) with
/// A = [0 I; G 0] and u the inertial acceleration error. A is Hamiltonian
/// (G, a gravity gradient, is symmetric), so its transition matrix Phi is
/// symplectic and Phi(s, 0)^-1 (0; I) = (-B'; A') with A = dR(s)/dR(0),
/// B = dR(s)/dV(0): the transition method's pass gives Phi(t, 0) at its
/// nodes (propagation/transition.hpp), and
///   x(tf) = Phi(tf, 0) eta,  eta = integral of z(s) u(s) ds,  z = (-B'; A').
/// An accelerometer process n on axis i gives u = C n: eta = int h n with
/// h = z C e_i. A gyro process gives u = -[C f] psi, psi = int C n: eta =
/// int h n with h = L C e_i, L(r) = int_r^tf -z [C f] ds. Then, for each
/// process of scalar h:
///   white, PSD q:        M = q int h h' ds
///   Gauss-Markov (sigma, tau), stationary from t = 0:
///                        M = int (h v' + v h') ds, v(s) = int_s^tf sigma^2 e^-(r-s)/tau h(r) dr
///   random walk, PSD q:  M = q int N N' ds, N(s) = int_s^tf h dr
/// and the injection covariance is Phi(tf, 0) M Phi(tf, 0)'. The forward
/// pass gives z, C and C f at nodes every covariance_quadrature_s (0.05 s)
/// and on both sides of each event; a backward sweep forms
/// L, v and N and the integrals by the trapezoidal rule (v exactly for h
/// linear between nodes).

#include "strapdown/analysis/columns.hpp"
#include "strapdown/propagation/error_system.hpp"
#include "strapdown/analysis/injection.hpp"
#include "strapdown/instruments/instrument_errors.hpp"
#include "strapdown/instruments/random_terms.hpp"
#include "strapdown/propagation/layout.hpp"
#include "strapdown/propagation/propagate.hpp"
#include "strapdown/propagation/transition.hpp"
#include "strapdown/propagation/timeline.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace strapdown {

/// Every random term's covariance, and the nominal at injection it was
/// computed about.
template <typename T>
struct RandomCovariance {
  std::vector<RandomTerm<T>> terms;
  NavState<T> nominal;

  /// The sum over the terms of coefficient c (all of them if c is absent).
  Matrix6<T> sum(Coefficient c) const {
    Matrix6<T> P = Matrix6<T>::Zero();
    for (const RandomTerm<T>& t : terms)
      if (t.coefficient == c) P += t.covariance;
    return P;
  }
  Matrix6<T> total() const {
    Matrix6<T> P = Matrix6<T>::Zero();
    for (const RandomTerm<T>& t : terms) P += t.covariance;
    return P;
  }
};

namespace detail {
/// What the backward sweep needs at one time of the forward pass.
template <typename T>
struct CovarianceNode {
  T t;
  Eigen::Matrix<T, 6, 3> z;  ///< Phi(t, 0)^-1 (0; I)
  Matrix3<T> C;              ///< C_ib
  Vector3<T> a;              ///< C f, the specific force in inertial axes
  Vector3<T> impulse = Vector3<T>::Zero();  ///< C dv_b of an impulsive burn at t (the node after it)
};

/// Weights of the ends of a step of length d on int_0^d e^-(r/tau) h(r) dr
/// for h linear from h0 (near) to h1 (far).
template <typename T>
void exponential_weights(T d, T tau, T& near, T& far) {
  if (!(d > T(0))) {
    near = far = T(0);
    return;
  }
  const T a = d / tau;
  const T i0 = -tau * std::expm1(-a);                        // int e^-(r/tau)
  const T i1 = tau * (-std::expm1(-a) - a * std::exp(-a)) / a;  // int e^-(r/tau) r/d
  far = i1;
  near = i0 - i1;
}
}  // namespace detail

/// Spacing of the quadrature nodes of random_covariance, s: the RK4 step
/// if longer. At 0.05 s the trapezoidal rule's error on the memo's flight
/// is below 1e-6 of each term (a test holds it to 1e-5 against every step).
constexpr double covariance_quadrature_s = 0.05;

namespace detail {
/// The backward sweep of random_covariance over the forward pass's nodes:
/// each term's M, and its covariance Phi(tf, 0) M Phi(tf, 0)'.
template <typename T>
void covariance_sweep(const std::vector<CovarianceNode<T>>& nodes, const Matrix6<T>& phi,
                      std::vector<RandomTerm<T>>& terms) {
  using Node = CovarianceNode<T>;
  using M63 = Eigen::Matrix<T, 6, 3>;
  // Per term: its process's state (v or N), its h at the later node and
  // its M (the step's exponentials kept while the step length repeats).
  struct Acc {
    Kind kind;
    bool gyro;
    Eigen::Index column;
    T q;  ///< PSD, or sigma^2
    T tau;
    Vector6<T> state = Vector6<T>::Zero();
    Vector6<T> h_next = Vector6<T>::Zero();
    Matrix6<T> M = Matrix6<T>::Zero();
    T d = T(-1), decay = T(0), near = T(0), far = T(0);
  };
  std::vector<Acc> acc;
  for (const RandomTerm<T>& t : terms) {
    const SourceInput in = source_input(t.coefficient, t.axis, own_axis);
    const T s = t.value;
    acc.push_back(Acc{info(t.coefficient).kind, in.channel < 3, Eigen::Index(t.axis), s * s, t.tau_s});
  }
  // M += a (x y' + y x'), column by column (vectorised by the compiler).
  const auto update = [](Matrix6<T>& M, T a, const Vector6<T>& x, const Vector6<T>& y) {
    T* m = M.data();
    for (int j = 0; j < 6; ++j) {
      const T axj = a * x(j), ayj = a * y(j);
      for (int i = 0; i < 6; ++i) m[6 * j + i] += x(i) * ayj + y(i) * axj;
    }
  };
  M63 L = M63::Zero(), K_next = M63::Zero();
  const std::size_t n = nodes.size();
  for (std::size_t k = n; k-- > 0;) {
    const Node& nd = nodes[k];
    const T d_next = k + 1 < n ? nodes[k + 1].t - nd.t : T(0);   // to the later node
    const T d_prev = k > 0 ? nd.t - nodes[k - 1].t : T(0);       // to the earlier one
    const T w = (d_next + d_prev) / T(2);                          // trapezoid weight of node k
    const M63 K = -nd.z * skew(nd.a);
    if (k + 1 < n) L += d_next / T(2) * (K + K_next);
    K_next = K;
    const M63 Ha = nd.z * nd.C, Hg = L * nd.C;
    for (Acc& a : acc) {
      const Vector6<T> h = a.gyro ? Vector6<T>(Hg.col(a.column)) : Vector6<T>(Ha.col(a.column));
      switch (a.kind) {
        case Kind::white: update(a.M, a.q * w / T(2), h, h); break;
        case Kind::gauss_markov:
          if (!(std::abs(d_next - a.d) <= T(1e-9) * a.d)) {  // steps of one length differ in the last bits
            a.d = d_next;
            a.decay = std::exp(-d_next / a.tau);
            detail::exponential_weights(d_next, a.tau, a.near, a.far);
          }
          a.state = a.decay * a.state + a.q * (a.near * h + a.far * a.h_next);
          update(a.M, w, h, a.state);
          break;
        case Kind::random_walk:
          a.state += d_next / T(2) * (h + a.h_next);
          update(a.M, a.q * w / T(2), a.state, a.state);
          break;
        case Kind::deterministic: break;
      }
      a.h_next = h;
    }
    // An impulsive burn at this node turns every earlier attitude error:
    // L = int -z [C f] gains -z [C dv_b] for the times before it.
    if (nd.impulse != Vector3<T>::Zero()) L += -nd.z * skew(nd.impulse);
  }
  for (std::size_t i = 0; i < acc.size(); ++i) {
    const Matrix6<T> P = phi * acc[i].M * phi.transpose();
    terms[i].covariance = (P + P.transpose()) / T(2);
  }
}
}  // namespace detail

/// The deterministic sources' propagation (fly_sources by `method`: as
/// propagate_by_transition or propagate gives it, to the bit when nothing
/// random is configured; with random terms the transition method's Phi
/// also passes through the covariance's nodes, which moves its last bits)
/// and the random terms' covariance of `errors`, from one RK4 pass at
/// step_s. The transition matrix is the transition method's
/// (transition.hpp); the covariance's nodes are quadrature_s apart (a whole
/// number of steps, at least one) and on both sides of each event.
template <typename Trajectory>
std::pair<Propagation<typename Trajectory::Scalar>, RandomCovariance<typename Trajectory::Scalar>>
propagate_with_covariance(const Trajectory& traj, const std::vector<Source<typename Trajectory::Scalar>>& sources,
                          const InstrumentErrors<typename Trajectory::Scalar>& errors,
                          typename Trajectory::Scalar step_s,
                          typename Trajectory::Scalar quadrature_s = typename Trajectory::Scalar(covariance_quadrature_s),
                          SourceMethod method = SourceMethod::transition) {
  using T = typename Trajectory::Scalar;
  using Node = detail::CovarianceNode<T>;
  RandomCovariance<T> random;
  random.terms = random_terms(errors);
  const bool any = !random.terms.empty();
  NodeFlight<T> f = fly_sources(traj, sources, method, step_s, any ? quadrature_s : T(0), T(node_spacing_s));
  if (!any) return {std::move(f.propagation), std::move(random)};
  // The covariance's nodes: the grid's, each burn at the node after it
  // (the first of the interval that it starts).
  std::vector<Node> nodes;
  std::size_t interval = 0;
  for (std::size_t i = 0; i < f.pass.nodes.size(); ++i) {
    const TransitionNode<T>& n = f.pass.nodes[i];
    if (!n.grid) continue;
    Node c;
    c.t = n.t;
    c.z = n.z;
    c.C = n.C;
    c.a = n.C * n.f_b;
    if (interval + 1 < f.pass.interval_first.size() && i == f.pass.interval_first[interval + 1]) {
      ++interval;
      for (const Impulse<T>& imp : traj.impulses())
        if (same_event(imp.time_s, n.t)) c.impulse += imp.C_ib * imp.dv_b;
    }
    nodes.push_back(c);
  }
  random.nominal = f.propagation.nominal;
  detail::covariance_sweep(nodes, f.pass.phi, random.terms);
  return {std::move(f.propagation), std::move(random)};
}

/// The injection covariance of every configured random term of `errors`
/// alone (propagate_with_covariance without sources); nothing is
/// integrated when none is configured. Terms are independent of each
/// other and between axes.
template <typename Trajectory>
RandomCovariance<typename Trajectory::Scalar> random_covariance(
    const Trajectory& traj, const InstrumentErrors<typename Trajectory::Scalar>& errors,
    typename Trajectory::Scalar step_s,
    typename Trajectory::Scalar quadrature_s = typename Trajectory::Scalar(covariance_quadrature_s)) {
  if (random_terms(errors).empty()) return {};
  return propagate_with_covariance(traj, {}, errors, step_s, quadrature_s).second;
}

/// A covariance of (dR, dV) taken from the inertial axes to the local
/// frame at the injection state r, v (FrameError where it is undefined).
template <typename T>
Matrix6<T> local_covariance(const Matrix6<T>& P, const Vector3<T>& r, const Vector3<T>& v) {
  Matrix6<T> R = Matrix6<T>::Zero();
  const Matrix3<T> L = injection_frame(r, v);
  R.template topLeftCorner<3, 3>() = L;
  R.template bottomRightCorner<3, 3>() = L;
  return R * P * R.transpose();
}

/// A covariance of (dR, dV) (inertial, SI) as 1-sigma table columns: the
/// components in `frame` are the roots of the diagonal; in the local frame
/// dH and E follow from those by the memo's formula, and da, de and dplane
/// are the 1-sigma (RMS, for the vectors) of their linear changes.
template <typename T>
ErrorColumns<T> covariance_columns(const Matrix6<T>& P, const Vector3<T>& r, const Vector3<T>& v, T mu,
                                   Frame frame) {
  ErrorColumns<T> out;
  const Matrix6<T> Pf = frame == Frame::local ? local_covariance(P, r, v) : P;
  const Vector6<T> sd = Pf.diagonal().cwiseMax(T(0)).cwiseSqrt();
  out.dr_m = sd.template head<3>();
  out.dv_m_s = sd.template tail<3>();
  if (frame == Frame::inertial) return out;
  out.E = memo_orbit_error_ratio(out.dv_m_s, out.dr_m, v.norm(), r.norm());
  out.dH_m = r.norm() * out.E;
  Eigen::Matrix<T, 1, 6> Ja;
  Eigen::Matrix<T, 3, 6> Je, Jn;
  for (int k = 0; k < 6; ++k) {
    Vector3<T> dr = Vector3<T>::Zero(), dv = Vector3<T>::Zero();
    (k < 3 ? dr : dv)(k % 3) = T(1);
    const OrbitDifferential<T> d = orbit_differential(r, v, dr, dv, mu);
    Ja(k) = d.da_m;
    Je.col(k) = d.de;
    Jn.col(k) = d.dn;
  }
  using std::sqrt;
  out.da_m = sqrt(std::max(T(0), T((Ja * P * Ja.transpose())(0, 0))));
  out.de = sqrt(std::max(T(0), T((Je * P * Je.transpose()).trace())));
  out.dplane_rad = sqrt(std::max(T(0), T((Jn * P * Jn.transpose()).trace())));
  return out;
}

/// The covariance of one deterministic error (dR, dV), taken as 1 sigma.
template <typename T>
Matrix6<T> outer_covariance(const Vector3<T>& dr_i, const Vector3<T>& dv_i) {
  Vector6<T> y;
  y << dr_i, dv_i;
  return y * y.transpose();
}

}  // namespace strapdown
