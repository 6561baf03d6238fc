#pragma once
/// @file analysis/aided.hpp
/// Aided navigation in the linear covariance (docs/model.md section 8): the
/// navigation error with GNSS and star-tracker updates (analysis/aiding.hpp),
/// the deterministic terms named in `aiding.estimate` as filter states, the
/// other deterministic terms considered (Schmidt: carried, never updated),
/// every Gauss-Markov and rate-random-walk term a state, angle and velocity
/// random walk process noise. The design model is the truth model (eqs. 11,
/// 12, 15, as covariance.hpp writes them), so the filter is the optimal
/// consider filter for it; updates are in the Joseph form.
///
/// Coordinates. With psi = C theta the attitude error in inertial axes and
/// Phi(t, 0) the transition matrix of (dR, dV) (transition.hpp), the filter
/// carries e = Phi(t, 0)^-1 (dR, dV) in place of (dR, dV): then
///   psi' = C dw_b,  e' = E psi + z C df_b,  E = -z [a x],  z = Phi^-1 (0; I),
/// with no drift of its own, and GNSS measures dR = Phi_R(t) e, dV = Phi_V(t) e,
/// a star tracker theta_b = C' psi. Between measurement times the state
/// transition is the identity but for the nav rows (N, S, R below), each
/// accumulated node to node by the trapezoidal rule (second order: on the
/// memo's flight at 0.05 s about 1e-6 of each term, as covariance.hpp), and
/// the process noise of each random term the same way.
///
/// The per-source budget through the filter. With the gains K_k of the full
/// filter fixed, the error is linear in its causes: each deterministic
/// source's signed error, each random term's covariance and each sensor's
/// measurement noise are propagated separately through x_{k+1} =
/// (I - K H)(Phi x_k + g_k), and they add up to the filter's covariance. A
/// backward sweep of the map from each measurement interval to injection
/// (Gamma) gives them all in one pass.
///
/// Notation (one meaning each, in this file):
///   psi, e      the filter's nav states (3 + 6); a node's C, f_b, z, Phi
///   E           the coupling of e to psi, -z [a x] (a = C f_b; dv_i at a burn)
///   R, L        an interval's nav transition: psi <- R psi, e <- e + L psi
///   F           the forcing columns at a node (9 x cols)
///   W           the columns' nav since the measurement interval began; its
///               parts S (filter sources), X (external), Rr (random states)
///   D           the random states' decay; Q a random term's process noise
///   J           each source's nav at t0 per unit state (the alignment)
///   P           the filter's covariance; H, r the measurement matrix and
///               variances; K the Kalman gain (n x p)
///   Gamma       the map from after an interval's update to the nav at
///               injection (the backward sweep)
///   m, me, q    the filter's sources, the external ones, the random states

#include "strapdown/analysis/aiding.hpp"
#include "strapdown/analysis/covariance.hpp"
#include "strapdown/errors.hpp"
#include "strapdown/propagation/transition.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <string>
#include <type_traits>
#include <vector>

namespace strapdown {

/// One sensor's measurement noise share of the aided injection covariance.
template <typename T>
struct AidingNoise {
  std::string sensor;  ///< gnss | star_tracker
  Matrix6<T> covariance = Matrix6<T>::Zero();  ///< of (dR, dV), inertial, SI
  Vector3<T> value = Vector3<T>::Zero();       ///< its 1 sigma per axis (GNSS: of position), SI
  std::string unit;                            ///< the unit a table writes `value` in
  T si_per_unit = T(1);
};

/// One row of an update's measurement: what it measures, on which axis,
/// with which 1 sigma.
struct MeasurementRow {
  enum class Kind { position, velocity, attitude } kind = Kind::position;
  int axis = 0;        ///< inertial axis (position, velocity), body axis (attitude)
  double sigma = 0.0;  ///< SI: m, m/s, rad
};

/// One update of the filter along the nominal: its time, the rows it
/// measures and its gain on the filter's states (AidedGains), and Phi(t, 0)
/// (the filter's e to (dR, dV)).
struct AidedUpdate {
  double t_s = 0.0;
  std::vector<MeasurementRow> rows;
  Eigen::MatrixXd K;  ///< states x rows; a considered state's row zero
  Matrix6<double> phi;
};

/// The filter's gain sequence and what its states are, so that a flight
/// can run it: the states are psi (inertial attitude error, 3), e =
/// Phi(t, 0)^-1 (dR, dV) (6), the package's deterministic sources in the
/// order of sources() (estimated, or considered), then its Gauss-Markov
/// and rate-random-walk terms in the order of random_terms().
struct AidedGains {
  std::vector<Sourced> sources;
  std::vector<bool> estimated;
  /// A random term with a state of its own: its output channel (0-2 gyro,
  /// 3-5 accelerometer) and its correlation time (0: a random walk).
  struct RandomState {
    int channel = 0;
    double tau_s = 0.0;
  };
  std::vector<RandomState> random;
  std::vector<AidedUpdate> updates;
};

/// The aided injection error: the filter's covariance and its causes, each
/// through the filter's gains. They add up: total = sum of errors' y y' +
/// terms' covariances + noise's covariances.
template <typename T>
struct AidedCovariance {
  Matrix6<T> total = Matrix6<T>::Zero();  ///< of (dR, dV) at injection after the filter, inertial, SI
  std::vector<ErrorState<T>> errors;      ///< each reported source's signed error
  RandomCovariance<T> random;             ///< each random term's share
  std::vector<AidingNoise<T>> noise;      ///< each sensor's share (those configured)
  Propagation<T> flight;                  ///< the nominal flown (no errors); its nominal at injection
  std::size_t updates = 0;                ///< measurement times processed
  std::vector<T> update_times_s;          ///< those times
  AidedGains gains;                       ///< the gain at each of them
  /// The filter's covariance of (dR, dV) (inertial, SI) at the start, at
  /// each measurement time before and after its update, at each time asked
  /// for and at injection, with the nominal's R and V there.
  struct Epoch {
    T t_s;
    Vector3<T> r_i, v_i;
    Matrix6<T> covariance;
    bool updated;  ///< after an update at t_s
  };
  std::vector<Epoch> epochs;
};

/// Spacing of the aided filter's nodes, s (the RK4 step if longer): as the
/// random terms' covariance (covariance_quadrature_s).
constexpr double aided_node_spacing_s = covariance_quadrature_s;

namespace detail {

template <typename T>
using Matrix9 = Eigen::Matrix<T, 9, 9>;
template <typename T>
using MatrixX = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>;
template <typename T>
using VectorX = Eigen::Matrix<T, Eigen::Dynamic, 1>;
/// A random term's process noise over (psi, e, its own state): the last
/// row and column zero for a white term.
template <typename T>
using Matrix10 = Eigen::Matrix<T, 10, 10>;

/// The nominal at one node of the aided pass.
template <typename T>
struct AidedNode {
  T t = T(0);
  std::size_t interval = 0;
  Matrix3<T> C;
  Vector3<T> w_b, f_b;
  Eigen::Matrix<T, 6, 3> z;
  Matrix6<T> phi;  ///< Phi(t, 0)
  Vector3<T> r_i, v_i;
  bool gnss = false, star = false;  ///< measured here
  bool record = false;              ///< the covariance recorded here (AidedCovariance::epochs)
};

/// A forcing column of the filter's nav rows: a deterministic source (its
/// basis function times its weight in the interval) or a random state
/// (basis one, times its decay since the measurement interval began).
struct ForcingColumn {
  int channel = 0;  ///< 0-2 gyro, 3-5 accelerometer
  int input_axis = 0;
  Basis basis = Basis::one;
};

/// One random term of the filter: white (process noise on psi or e), or a
/// state of its own (Gauss-Markov, rate random walk).
template <typename T>
struct AidedRandom {
  bool gyro = true;
  int axis = 0;
  bool state = false;     ///< has a filter state (index `index` among the random states)
  std::size_t index = 0;
  T q = T(0);             ///< PSD of its white noise (of the state's driving noise)
  T tau = T(0);           ///< Gauss-Markov correlation time; 0: none (white or random walk)
  T prior = T(0);         ///< the state's initial variance (sigma^2 for Gauss-Markov)
};

/// What one measurement interval leaves for the sweep: the nav rows of
/// its transition (psi' = R psi, e' = e + L psi + S s + X x + Rr r), the
/// random states' decay, each random term's process noise, and the update
/// at its end.
template <typename T>
struct AidedInterval {
  Matrix3<T> R = Matrix3<T>::Identity();
  Eigen::Matrix<T, 6, 3> L = Eigen::Matrix<T, 6, 3>::Zero();
  MatrixX<T> S, X, Rr;    ///< 9 x (filter sources), (external sources), (random states)
  VectorX<T> D;           ///< random states' decay over the interval
  std::vector<Matrix10<T>> Q;  ///< per random term (Matrix10)
  bool update = false;
  MatrixX<T> H;           ///< p x 9
  MatrixX<T> K;           ///< n x p
  VectorX<T> r;           ///< measurement variances
  std::vector<int> sensor;  ///< per row: 0 gnss, 1 star tracker
  T t_end = T(0);
};

/// The nav block [[R, 0], [L, I]] as a 9 x 9 matrix.
template <typename T>
Matrix9<T> nav_block(const AidedInterval<T>& iv) {
  Matrix9<T> N = Matrix9<T>::Identity();
  N.template topLeftCorner<3, 3>() = iv.R;
  N.template block<6, 3>(3, 0) = iv.L;
  return N;
}

/// The prediction over a measurement interval: P <- Phi P Phi' + Q for the
/// filter's state (nav 9, m sources, q random states).
template <typename T>
void predict_covariance(MatrixX<T>& P, const AidedInterval<T>& iv, std::size_t m,
                          const std::vector<AidedRandom<T>>& random) {
  const Eigen::Index q = Eigen::Index(iv.D.size()), mm = Eigen::Index(m);
  const Matrix9<T> N = nav_block(iv);
  // A = Phi P: the nav rows mixed, the random rows decayed.
  MatrixX<T> A = P;
  A.topRows(9) = N * P.topRows(9);
  if (mm) A.topRows(9) += iv.S * P.middleRows(9, mm);
  if (q) {
    A.topRows(9) += iv.Rr * P.bottomRows(q);
    A.bottomRows(q) = iv.D.asDiagonal() * P.bottomRows(q);
  }
  // P = A Phi'.
  MatrixX<T> B = A;
  B.leftCols(9) = A.leftCols(9) * N.transpose();
  if (mm) B.leftCols(9) += A.middleCols(9, mm) * iv.S.transpose();
  if (q) {
    B.leftCols(9) += A.rightCols(q) * iv.Rr.transpose();
    B.rightCols(q) = A.rightCols(q) * iv.D.asDiagonal();
  }
  for (std::size_t t = 0; t < random.size(); ++t) {
    const Matrix10<T>& Qt = iv.Q[t];
    B.template topLeftCorner<9, 9>() += Qt.template topLeftCorner<9, 9>();
    if (random[t].state) {
      const Eigen::Index s = 9 + mm + Eigen::Index(random[t].index);
      B.block(0, s, 9, 1) += Qt.template block<9, 1>(0, 9);
      B.block(s, 0, 1, 9) += Qt.template block<1, 9>(9, 0);
      B(s, s) += Qt(9, 9);
    }
  }
  P = (B + B.transpose()) / T(2);
}

/// The Joseph update of P with the gain of the optimal consider filter
/// (rows of the considered states zero); the gain.
template <typename T>
MatrixX<T> joseph_update(MatrixX<T>& P, const MatrixX<T>& H, const VectorX<T>& r,
                         const std::vector<bool>& considered) {
  const MatrixX<T> Hh = H * P.topRows(9);                       // p x n
  MatrixX<T> S = Hh.leftCols(9) * H.transpose();
  S.diagonal() += r;
  const Eigen::LLT<MatrixX<T>> llt(S);
  MatrixX<T> K = llt.solve(Hh).transpose();                     // n x p
  for (std::size_t i = 0; i < considered.size(); ++i)
    if (considered[i]) K.row(Eigen::Index(9 + i)).setZero();
  const MatrixX<T> KHh = K * Hh;
  const MatrixX<T> next = P - KHh - KHh.transpose() + K * S * K.transpose();
  P = (next + next.transpose()) / T(2);
  return K;
}

/// One node-to-node step (of h, the nav's e += Lj psi) of a random term's
/// process noise Q since the measurement interval began: Q <- A Q A' + the
/// noise entering in the step by Simpson's rule, h q / 6 (b0 b0' + 4 bm
/// bm' + b1 b1') with b the noise's input at the step's start, middle and
/// end carried to its end (the trapezoidal rule here would be first order
/// in the noise's own cross terms: h^3 / 2 for h^3 / 3). A white term
/// writes the nav blocks out (A = [[I, 0], [Lj, I]]; a velocity random walk
/// never reaches psi); a state of its own takes the whole 10 x 10 step.
template <typename T>
void noise_step(Matrix10<T>& Q, const AidedRandom<T>& rt, const AidedNode<T>& a, const AidedNode<T>& b, T h,
                const Eigen::Matrix<T, 6, 3>& Ea, const Eigen::Matrix<T, 6, 3>& Eb) {
  const T tau = rt.tau;
  using V9 = Eigen::Matrix<T, 9, 1>;
  using M63 = Eigen::Matrix<T, 6, 3>;
  const T w = h / T(6) * rt.q;
  const M63 Lj = h / T(2) * (Ea + Eb);
  const Vector3<T> ca = a.C.col(rt.axis), cb = b.C.col(rt.axis), cm = (ca + cb) / T(2);
  if (!rt.state && !rt.gyro) {
    const Vector6<T> b0 = a.z * ca, b1 = b.z * cb, bm = (b0 + b1) / T(2);
    Q.template block<6, 6>(3, 3) += w * (b0 * b0.transpose() + T(4) * bm * bm.transpose() + b1 * b1.transpose());
    return;
  }
  if (!rt.state) {
    const Matrix3<T> Qpp = Q.template topLeftCorner<3, 3>();
    const M63 Qep = Q.template block<6, 3>(3, 0), LQ = Lj * Qpp;
    Q.template block<6, 6>(3, 3) += LQ * Lj.transpose() + Lj * Qep.transpose() + Qep * Lj.transpose();
    Q.template block<6, 3>(3, 0) += LQ;
    Q.template block<3, 6>(0, 3) = Q.template block<6, 3>(3, 0).transpose();
    // Fixed-size segments: GCC 12 takes the comma initializer's copy of a
    // 3-vector into a 9-vector for a read past its end (-Warray-bounds).
    V9 b0, bm, b1 = V9::Zero();
    b0.template head<3>() = ca;
    b0.template tail<6>() = Lj * ca;
    bm.template head<3>() = cm;
    bm.template tail<6>() = h / T(8) * ((Ea + T(3) * Eb) * cm);  // int from the middle to the end of E, E linear
    b1.template head<3>() = cb;
    Q.template topLeftCorner<9, 9>() +=
        w * (b0 * b0.transpose() + T(4) * bm * bm.transpose() + b1 * b1.transpose());
    return;
  }
  // The state's own column over a step of d from u (per unit state at u),
  // its rate c and the e's rate per unit state zc at the ends.
  const auto column = [&](T d, const Vector3<T>& c0, const Vector3<T>& c1, const Vector6<T>& zc0,
                          const Vector6<T>& zc1, const M63& E1, T decay) {
    V9 g = V9::Zero();
    if (rt.gyro) {
      const Vector3<T> p = d / T(2) * (c0 + decay * c1);
      g.template head<3>() = p;
      g.template tail<6>() = d / T(2) * (E1 * p);
    } else {
      g.template tail<6>() = d / T(2) * (zc0 + decay * zc1);
    }
    return g;
  };
  const T dr = tau > T(0) ? std::exp(-h / tau) : T(1), dh = tau > T(0) ? std::exp(-h / (T(2) * tau)) : T(1);
  const Vector6<T> zca = a.z * ca, zcb = b.z * cb, zcm = (zca + zcb) / T(2);
  // A = [[I, 0, g_p], [Lj, I, g_e], [0, 0, dr]], by its blocks: Q <- A Q,
  // then Q <- Q A'.
  const V9 g = column(h, ca, cb, zca, zcb, Eb, dr);
  const Vector3<T> gp = g.template head<3>();
  const Vector6<T> ge = g.template tail<6>();
  const Eigen::Matrix<T, 1, 10> s = Q.row(9);
  const Eigen::Matrix<T, 3, 10> p = Q.template topRows<3>();
  Q.template topRows<3>() += gp * s;
  Q.template middleRows<6>(3) += Lj * p + ge * s;
  Q.row(9) *= dr;
  const Eigen::Matrix<T, 10, 1> sc = Q.col(9);
  const Eigen::Matrix<T, 10, 3> pc = Q.template leftCols<3>();
  Q.template leftCols<3>() += sc * gp.transpose();
  Q.template middleCols<6>(3) += pc * Lj.transpose() + sc * ge.transpose();
  Q.col(9) *= dr;
  Eigen::Matrix<T, 10, 1> b0, bm;
  b0.template head<9>() = g;
  b0(9) = dr;
  bm.template head<9>() = column(h / T(2), cm, cb, zcm, zcb, Eb, dh);
  bm(9) = dh;
  Q += w * (b0 * b0.transpose() + T(4) * bm * bm.transpose());
  Q(9, 9) += w;
}

/// A time of the filter's and what happens there: a GNSS or star-tracker
/// measurement, the covariance recorded.
template <typename T>
struct MarkedTime {
  T t;
  bool gnss, star, record;
};

/// The measurement and record times in order, merged (times within
/// same_event of each other are one).
template <typename T>
std::vector<MarkedTime<T>> marked_times(const std::vector<T>& gnss, const std::vector<T>& star,
                                        const std::vector<T>& record) {
  using Time = MarkedTime<T>;
  std::vector<Time> times;
  for (const T t : gnss) times.push_back({t, true, false, false});
  for (const T t : star) times.push_back({t, false, true, false});
  for (const T t : record) times.push_back({t, false, false, true});
  std::stable_sort(times.begin(), times.end(), [](const Time& a, const Time& b) { return a.t < b.t; });
  std::vector<Time> merged;
  for (const Time& t : times) {
    if (!merged.empty() && same_event(merged.back().t, t.t)) {
      merged.back().gnss = merged.back().gnss || t.gnss;
      merged.back().star = merged.back().star || t.star;
      merged.back().record = merged.back().record || t.record;
    } else {
      merged.push_back(t);
    }
  }
  return merged;
}

/// The pass's nodes for the filter, with a node at each measurement time
/// (gnss, star: increasing): a time on a node marks the last node at it
/// (after an event there), one between two nodes of an interval gets a node
/// of its own, by the cubic through the four nearest of the interval.
template <typename T>
std::vector<AidedNode<T>> aided_nodes(const TransitionPass<T>& pass, const std::vector<T>& gnss,
                                      const std::vector<T>& star, const std::vector<T>& record) {
  const std::vector<TransitionNode<T>>& pn = pass.nodes;
  const auto node = [&](std::size_t i) {
    const TransitionNode<T>& a = pn[i];
    AidedNode<T> n;
    n.t = a.t;
    n.interval = a.interval;
    n.C = a.C;
    n.w_b = a.w_b;
    n.f_b = a.f_b;
    n.z = a.z;
    n.phi = pass.phi_at[i];
    n.r_i = a.r_i;
    n.v_i = a.v_i;
    return n;
  };
  const auto between = [&](std::size_t j, std::size_t lo, std::size_t hi, T t) {
    const std::size_t s0 = window_start(j, lo, hi, gravity_window);
    const std::size_t m = std::min(gravity_window, hi - lo + 1);
    T ts[quadrature_window], l[quadrature_window];
    for (std::size_t q = 0; q < m; ++q) ts[q] = pn[s0 + q].t;
    lagrange_basis(ts, m, t, l);
    AidedNode<T> out;
    out.t = t;
    out.interval = pn[j].interval;
    out.C.setZero();
    out.w_b.setZero();
    out.f_b.setZero();
    out.z.setZero();
    out.phi.setZero();
    out.r_i.setZero();
    out.v_i.setZero();
    for (std::size_t q = 0; q < m; ++q) {
      const TransitionNode<T>& a = pn[s0 + q];
      out.C += l[q] * a.C;
      out.w_b += l[q] * a.w_b;
      out.f_b += l[q] * a.f_b;
      out.z += l[q] * a.z;
      out.phi += l[q] * pass.phi_at[s0 + q];
      out.r_i += l[q] * a.r_i;
      out.v_i += l[q] * a.v_i;
    }
    return out;
  };
  const std::vector<MarkedTime<T>> times = marked_times(gnss, star, record);
  std::vector<AidedNode<T>> out;
  out.reserve(pn.size() + times.size());
  std::size_t lo = 0, hi = 0, next = 0;
  for (std::size_t i = 0; i < pn.size(); ++i) {
    if (i == 0 || pn[i].interval != pn[i - 1].interval) {
      lo = hi = i;
      while (hi + 1 < pn.size() && pn[hi + 1].interval == pn[i].interval) ++hi;
    } else {
      for (; next < times.size() && times[next].t < pn[i].t && !same_event(times[next].t, pn[i].t); ++next) {
        out.push_back(between(i - 1, lo, hi, times[next].t));
        out.back().gnss = times[next].gnss;
        out.back().star = times[next].star;
        out.back().record = times[next].record;
      }
    }
    out.push_back(node(i));
    const bool last_at_time = i + 1 == pn.size() || !same_event(pn[i + 1].t, pn[i].t);
    if (last_at_time)
      for (; next < times.size() && (same_event(times[next].t, pn[i].t) || times[next].t < pn[i].t); ++next) {
        out.back().gnss = out.back().gnss || times[next].gnss;
        out.back().star = out.back().star || times[next].star;
        out.back().record = out.back().record || times[next].record;
      }
  }
  return out;
}

}  // namespace detail

namespace detail {

/// The filter's states and forcing columns for a package and the sources a
/// budget reports. States: psi (3), e (6), the package's deterministic
/// sources (m; estimated, or considered), its Gauss-Markov and
/// rate-random-walk terms (q). Columns: those m sources, the reported
/// sources that are not states (me, external: carried, never estimated),
/// and the q random states.
template <typename T>
struct FilterStates {
  std::vector<Source<T>> src;     ///< the package's deterministic sources
  std::vector<bool> considered;   ///< per source: not in `aiding.estimate`
  std::vector<SourceInput> in;    ///< per source
  std::vector<Source<T>> ext;     ///< the external sources
  std::vector<SourceInput> in_ext;
  std::vector<std::size_t> state_of;     ///< per reported source: its state, or -1
  std::vector<std::size_t> external_of;  ///< per reported source: its external column, or -1
  RandomCovariance<T> rc;                ///< the random terms (their shares filled at the end)
  std::vector<AidedRandom<T>> random;    ///< per random term
  std::vector<AidedGains::RandomState> states;  ///< the random states, in index order
  std::size_t m = 0, me = 0, q = 0;
  std::vector<ForcingColumn> column;     ///< m + me + q
  std::vector<std::vector<T>> weight;    ///< per event interval, per column (a random state's: 1)

  std::size_t n() const { return 9 + m + q; }
  std::size_t cols() const { return m + me + q; }
};

/// The package's deterministic sources as states (considered unless
/// estimated) and each reported source's state or external column.
template <typename T>
void set_source_states(FilterStates<T>& s, const InstrumentErrors<T>& errors, const Aiding& aiding,
                       const std::vector<Sourced>& report, int g_axis) {
  s.src = sources(errors);
  s.m = s.src.size();
  s.considered.resize(s.m);
  s.in.resize(s.m);
  for (std::size_t i = 0; i < s.m; ++i) {
    s.considered[i] =
        std::find(aiding.estimate.begin(), aiding.estimate.end(), s.src[i].coefficient) == aiding.estimate.end();
    s.in[i] = source_input(s.src[i], g_axis);
  }
  s.state_of.assign(report.size(), std::size_t(-1));
  s.external_of.assign(report.size(), std::size_t(-1));
  for (std::size_t r = 0; r < report.size(); ++r) {
    for (std::size_t i = 0; i < s.m; ++i)
      if (same_source(s.src[i], report[r])) s.state_of[r] = i;
    if (s.state_of[r] == std::size_t(-1)) {
      s.external_of[r] = s.ext.size();
      s.ext.push_back(report[r]);
    }
  }
  s.me = s.ext.size();
  s.in_ext.resize(s.me);
  for (std::size_t i = 0; i < s.me; ++i) s.in_ext[i] = source_input(s.ext[i], g_axis);
}

/// Each random term as process noise (white) or a state of its own.
template <typename T>
void set_random_states(FilterStates<T>& s, const InstrumentErrors<T>& errors) {
  s.rc.terms = random_terms(errors);
  for (const RandomTerm<T>& t : s.rc.terms) {
    AidedRandom<T> a;
    a.gyro = source_input(t.coefficient, t.axis, own_axis).channel < 3;
    a.axis = t.axis;
    const Kind kind = info(t.coefficient).kind;
    a.state = kind == Kind::gauss_markov || kind == Kind::random_walk;
    a.q = kind == Kind::gauss_markov ? T(2) * t.value * t.value / t.tau_s : t.value * t.value;
    a.tau = kind == Kind::gauss_markov ? t.tau_s : T(0);
    a.prior = kind == Kind::gauss_markov ? t.value * t.value : T(0);
    if (a.state) {
      a.index = s.q++;
      s.states.push_back({a.gyro ? a.axis : 3 + a.axis, a.tau});
    }
    s.random.push_back(a);
  }
}

/// The forcing columns and each one's weight in each event interval.
template <typename T>
void set_columns(FilterStates<T>& s, const std::vector<Interval<T>>& intervals) {
  const std::size_t m = s.m, me = s.me;
  s.column.resize(s.cols());
  for (std::size_t i = 0; i < m; ++i) s.column[i] = {s.in[i].channel, s.in[i].input_axis, s.in[i].basis};
  for (std::size_t i = 0; i < me; ++i)
    s.column[m + i] = {s.in_ext[i].channel, s.in_ext[i].input_axis, s.in_ext[i].basis};
  for (const AidedRandom<T>& a : s.random)
    if (a.state) s.column[m + me + a.index] = {a.gyro ? a.axis : 3 + a.axis, a.axis, Basis::one};
  s.weight.assign(intervals.size(), std::vector<T>(s.cols(), T(1)));
  for (std::size_t k = 0; k < intervals.size(); ++k) {
    for (std::size_t i = 0; i < m; ++i)
      s.weight[k][i] = single_weight(source_weights_in(s.src[i], s.in[i], intervals[k]));
    for (std::size_t i = 0; i < me; ++i)
      s.weight[k][m + i] = single_weight(source_weights_in(s.ext[i], s.in_ext[i], intervals[k]));
  }
}

/// The filter's states for `errors` with `aiding`, reporting `report`.
template <typename T>
FilterStates<T> filter_states(const InstrumentErrors<T>& errors, const Aiding& aiding,
                              const std::vector<Sourced>& report, int g_axis, const std::vector<Interval<T>>& intervals) {
  FilterStates<T> s;
  set_source_states(s, errors, aiding, report, g_axis);
  set_random_states(s, errors);
  set_columns(s, intervals);
  return s;
}

/// What the backward sweep gives: Gamma (9 x n), the map from the state
/// after each interval's update to the nav at injection, as it stands at
/// the start; the external columns' nav at injection (9 x me); each random
/// term's and each sensor's share of the nav covariance at injection.
template <typename T>
struct Sweep {
  MatrixX<T> Gamma;
  MatrixX<T> ext;
  std::vector<Matrix9<T>> term;
  std::array<Matrix9<T>, 2> noise{Matrix9<T>::Zero(), Matrix9<T>::Zero()};  ///< gnss, star tracker
};

/// The aided filter along the nominal's nodes, in named steps: the prior
/// (set_prior), node to node the prediction of each measurement interval's
/// transition (cross_event, step), at its end the covariance's prediction
/// and the update by each sensor's measurement model (end_interval), then
/// the consider terms' shares through the gains (sweep) and the results in
/// injection's coordinates (finish). The notation is the file's.
template <typename T>
class AidedFilter {
 public:
  using Node = AidedNode<T>;
  using M63 = Eigen::Matrix<T, 6, 3>;
  using V9 = Eigen::Matrix<T, 9, 1>;

  AidedFilter(std::vector<Node> nodes, FilterStates<T> states, const std::vector<Interval<T>>& intervals,
              const std::vector<Impulse<T>>& impulses, const Aiding& aiding)
      : nd_(std::move(nodes)), s_(std::move(states)), intervals_(intervals), impulses_(impulses), aiding_(aiding) {
    result_.gains.sources = s_.src;
    for (std::size_t i = 0; i < s_.m; ++i) result_.gains.estimated.push_back(!s_.considered[i]);
    result_.gains.random = s_.states;
  }

  /// The forward pass over every node, then the sweep; the result for the
  /// reported sources `report`, the nominal flown `flight`.
  AidedCovariance<T> run(const std::vector<Sourced>& report, Propagation<T> flight) {
    set_prior();
    record(nd_.front(), false);
    cur_ = fresh();
    W_ = MatrixX<T>::Zero(9, Eigen::Index(s_.cols()));
    dpsi_.resize(3, Eigen::Index(s_.cols()));
    forcing(nd_.front(), cur_.D, F0_);
    for (std::size_t i = 1; i < nd_.size(); ++i) {
      const Node& a = nd_[i - 1];
      const Node& b = nd_[i];
      if (b.interval != a.interval) cross_event(a, b);
      else if (b.t > a.t) step(a, b);
      const bool last = i + 1 == nd_.size();
      if ((b.gnss || b.star || b.record) || last) end_interval(b, last);
    }
    finish(sweep(), report);
    s_.rc.nominal = flight.nominal;
    result_.random = std::move(s_.rc);
    result_.flight = std::move(flight);
    return std::move(result_);
  }

 private:
  /// The forcing of every column at node a (9 x cols), the random states
  /// decayed by `decay` (since the measurement interval began).
  void forcing(const Node& a, const VectorX<T>& decay, MatrixX<T>& F) const {
    const std::size_t m = s_.m, me = s_.me;
    F.setZero(9, Eigen::Index(s_.cols()));
    const M63 zC = a.z * a.C;
    for (std::size_t c = 0; c < s_.cols(); ++c) {
      const ForcingColumn& fc = s_.column[c];
      if (fc.basis == Basis::initial) continue;
      T v = s_.weight[a.interval][c] * basis_value(fc.basis, fc.input_axis, a.w_b, a.f_b);
      if (c >= m + me) v *= decay(Eigen::Index(c - m - me));
      if (v == T(0)) continue;
      if (fc.channel < 3) F.col(Eigen::Index(c)).template head<3>() = v * a.C.col(fc.channel);
      else F.col(Eigen::Index(c)).template tail<6>() = v * zC.col(fc.channel - 3);
    }
  }

  /// Source s's nav at t0 per unit state: psi(0) of an alignment source.
  V9 initial(const Source<T>& s, const SourceInput& i) const {
    V9 x = V9::Zero();
    if (i.basis == Basis::initial && s.active_at_launch()) x.template head<3>() = s.value * nd_.front().C.col(s.axis);
    return x;
  }

  /// The prior: psi(0) from the alignment sources (per unit state, J), the
  /// sources' states of unit variance, the Gauss-Markov states stationary.
  void set_prior() {
    const std::size_t m = s_.m, me = s_.me;
    J_ = MatrixX<T>::Zero(9, Eigen::Index(m + me));
    for (std::size_t i = 0; i < m; ++i) J_.col(Eigen::Index(i)) = initial(s_.src[i], s_.in[i]);
    for (std::size_t i = 0; i < me; ++i) J_.col(Eigen::Index(m + i)) = initial(s_.ext[i], s_.in_ext[i]);
    P_ = MatrixX<T>::Zero(Eigen::Index(s_.n()), Eigen::Index(s_.n()));
    if (m) {
      const MatrixX<T> Js = J_.leftCols(Eigen::Index(m));
      P_.topLeftCorner(9, 9) = Js * Js.transpose();
      P_.block(0, 9, 9, Eigen::Index(m)) = Js;
      P_.block(9, 0, Eigen::Index(m), 9) = Js.transpose();
      P_.block(9, 9, Eigen::Index(m), Eigen::Index(m)).setIdentity();
    }
    for (const AidedRandom<T>& a : s_.random)
      if (a.state) P_(Eigen::Index(9 + m + a.index), Eigen::Index(9 + m + a.index)) = a.prior;
  }

  /// The covariance of (dR, dV) at node a (updated: after an update there).
  void record(const Node& a, bool updated) {
    const Matrix6<T> Pm = a.phi * P_.template block<6, 6>(3, 3) * a.phi.transpose();
    result_.epochs.push_back({a.t, a.r_i, a.v_i, Matrix6<T>((Pm + Pm.transpose()) / T(2)), updated});
  }

  /// A measurement interval's transition before its first node step.
  AidedInterval<T> fresh() const {
    AidedInterval<T> iv;
    iv.S = MatrixX<T>::Zero(9, Eigen::Index(s_.m));
    iv.X = MatrixX<T>::Zero(9, Eigen::Index(s_.me));
    iv.Rr = MatrixX<T>::Zero(9, Eigen::Index(s_.q));
    iv.D = VectorX<T>::Ones(Eigen::Index(s_.q));
    iv.Q.assign(s_.random.size(), Matrix10<T>::Zero());
    return iv;
  }

  /// Across the event between nodes a and b: the attitude's jump, then each
  /// impulsive burn there.
  void cross_event(const Node& a, const Node& b) {
    const Matrix3<T> Rj = b.C * a.C.transpose();
    if (!(b.C == a.C)) {
      cur_.R = Rj * cur_.R;
      W_.topRows(3) = (Rj.lazyProduct(W_.topRows(3))).eval();
      Matrix10<T> Tm = Matrix10<T>::Identity();
      Tm.template topLeftCorner<3, 3>() = Rj;
      for (Matrix10<T>& Qt : cur_.Q) Qt = Tm * Qt * Tm.transpose();
    }
    for (const Impulse<T>& imp : impulses_)
      if (same_event(imp.time_s, intervals_[b.interval].begin_s)) cross_impulse(imp, b);
    forcing(b, cur_.D, F0_);
  }

  /// Across an impulsive burn at node b: e jumps by E psi with E = -z [dv_i x]
  /// (and each force column by its own forcing over the burn).
  void cross_impulse(const Impulse<T>& imp, const Node& b) {
    const Vector3<T> dv_i = imp.C_ib * imp.dv_b;
    const M63 Eb = -b.z * skew(dv_i);
    cur_.L += Eb * cur_.R;
    for (std::size_t c = 0; c < s_.cols(); ++c) {
      const ForcingColumn& fc = s_.column[c];
      if (c >= s_.m + s_.me || fc.basis != Basis::force) {
        W_.col(Eigen::Index(c)).template tail<6>() += Eb * W_.col(Eigen::Index(c)).template head<3>();
        continue;
      }
      const T du = s_.weight[b.interval][c] * imp.dv_b(fc.input_axis);
      Vector3<T> dpsi = Vector3<T>::Zero();
      if (fc.channel < 3) dpsi = du * imp.C_ib.col(fc.channel);
      auto w = W_.col(Eigen::Index(c));
      w.template tail<6>() += Eb * (w.template head<3>() + dpsi / T(2));
      if (fc.channel >= 3) w.template tail<6>() += du * (b.z * imp.C_ib.col(fc.channel - 3));
      w.template head<3>() += dpsi;
    }
    Matrix10<T> Tm = Matrix10<T>::Identity();
    Tm.template block<6, 3>(3, 0) = Eb;
    for (Matrix10<T>& Qt : cur_.Q) Qt = Tm * Qt * Tm.transpose();
  }

  /// The node step from a to b inside an event interval: the nav rows (L),
  /// the columns (W) by the trapezoidal rule, each random term's process
  /// noise and the random states' decay.
  void step(const Node& a, const Node& b) {
    const T h = b.t - a.t;
    const M63 Ea = -a.z * skew(Vector3<T>(a.C * a.f_b));
    const M63 Eb = -b.z * skew(Vector3<T>(b.C * b.f_b));
    const M63 Lj = h / T(2) * (Ea + Eb);
    VectorX<T> d = VectorX<T>::Ones(Eigen::Index(s_.q));
    for (std::size_t r = 0; r < s_.q; ++r)
      if (s_.states[r].tau_s > T(0)) d(Eigen::Index(r)) = std::exp(-h / s_.states[r].tau_s);
    const VectorX<T> D1 = cur_.D.cwiseProduct(d);
    forcing(b, D1, F1_);
    // Products by coefficients: a 6 x 3 by a 3 x cols block is too small
    // for the blocked product's packing. None without columns: a row block
    // of an empty matrix would offset its null data pointer.
    if (s_.cols() > 0) {
      dpsi_.noalias() = h / T(2) * (F0_.topRows(3) + F1_.topRows(3));
      W_.bottomRows(6) += Lj.lazyProduct(W_.topRows(3)) +
                          h / T(2) * (Eb.lazyProduct(dpsi_) + F0_.bottomRows(6) + F1_.bottomRows(6));
      W_.topRows(3) += dpsi_;
    }
    cur_.L += Lj * cur_.R;
    for (std::size_t t = 0; t < s_.random.size(); ++t) noise_step(cur_.Q[t], s_.random[t], a, b, h, Ea, Eb);
    cur_.D = D1;
    F0_ = F1_;
  }

  /// The measurement rows at node b: GNSS position (and velocity), star
  /// tracker attitude.
  AidedUpdate measurement_rows(const Node& b) const {
    AidedUpdate u;
    u.t_s = b.t;
    u.phi = b.phi;
    if (b.gnss) {
      const GnssAiding& g = *aiding_.gnss;
      for (int k = 0; k < 3; ++k) u.rows.push_back({MeasurementRow::Kind::position, k, g.position_sigma_m});
      if (g.velocity_sigma_m_s > 0)
        for (int k = 0; k < 3; ++k) u.rows.push_back({MeasurementRow::Kind::velocity, k, g.velocity_sigma_m_s});
    }
    if (b.star)
      for (int k = 0; k < 3; ++k)
        u.rows.push_back({MeasurementRow::Kind::attitude, k, aiding_.star_tracker->sigma_rad(k)});
    return u;
  }

  /// The measurement model of rows u at node b into the current interval:
  /// GNSS dR = Phi_R e, dV = Phi_V e; star tracker theta_b = C' psi; r the
  /// rows' variances.
  void measurement_model(const AidedUpdate& u, const Node& b) {
    const Eigen::Index p = Eigen::Index(u.rows.size());
    cur_.H = MatrixX<T>::Zero(p, 9);
    cur_.r = VectorX<T>(p);
    cur_.sensor.clear();
    for (Eigen::Index k = 0; k < p; ++k) {
      const MeasurementRow& row = u.rows[std::size_t(k)];
      switch (row.kind) {
        case MeasurementRow::Kind::position: cur_.H.row(k).template tail<6>() = b.phi.row(row.axis); break;
        case MeasurementRow::Kind::velocity: cur_.H.row(k).template tail<6>() = b.phi.row(3 + row.axis); break;
        case MeasurementRow::Kind::attitude: cur_.H.row(k).template head<3>() = b.C.col(row.axis).transpose(); break;
      }
      cur_.r(k) = row.sigma * row.sigma;
      cur_.sensor.push_back(row.kind == MeasurementRow::Kind::attitude ? 1 : 0);
    }
  }

  /// The measurement interval ends at node b: its transition, the
  /// covariance's prediction, the update if b is a measurement time.
  void end_interval(const Node& b, bool last) {
    cur_.S = W_.leftCols(Eigen::Index(s_.m));
    cur_.X = W_.middleCols(Eigen::Index(s_.m), Eigen::Index(s_.me));
    cur_.Rr = W_.rightCols(Eigen::Index(s_.q));
    cur_.t_end = b.t;
    predict_covariance(P_, cur_, s_.m, s_.random);
    record(b, false);
    if (b.gnss || b.star) {
      AidedUpdate u = measurement_rows(b);
      measurement_model(u, b);
      cur_.update = true;
      cur_.K = joseph_update(P_, cur_.H, cur_.r, s_.considered);
      u.K = cur_.K;
      result_.gains.updates.push_back(std::move(u));
      ++result_.updates;
      result_.update_times_s.push_back(b.t);
      record(b, true);
    }
    out_.push_back(std::move(cur_));
    if (!last) {
      cur_ = fresh();
      W_.setZero();
      forcing(b, cur_.D, F0_);
    }
  }

  /// The backward sweep over the intervals with the gains fixed: Gamma from
  /// injection back, each sensor's noise and each random term's process
  /// noise carried to injection, the external columns' nav.
  Sweep<T> sweep() const {
    const std::size_t m = s_.m, q = s_.q;
    Sweep<T> w;
    w.Gamma = MatrixX<T>::Zero(9, Eigen::Index(s_.n()));
    w.Gamma.leftCols(9).setIdentity();
    w.ext = MatrixX<T>::Zero(9, Eigen::Index(s_.me));
    w.term.assign(s_.random.size(), Matrix9<T>::Zero());
    MatrixX<T>& G = w.Gamma;
    for (std::size_t k = out_.size(); k-- > 0;) {
      const AidedInterval<T>& iv = out_[k];
      if (iv.update) {
        const MatrixX<T> GK = G * iv.K;  // 9 x p
        for (Eigen::Index r = 0; r < GK.cols(); ++r)
          w.noise[std::size_t(iv.sensor[std::size_t(r)])] += iv.r(r) * GK.col(r) * GK.col(r).transpose();
        G.leftCols(9) -= GK * iv.H;
      }
      for (std::size_t t = 0; t < s_.random.size(); ++t) {
        Eigen::Matrix<T, 9, 10> Gs = Eigen::Matrix<T, 9, 10>::Zero();
        Gs.template leftCols<9>() = G.leftCols(9);
        if (s_.random[t].state) Gs.col(9) = G.col(Eigen::Index(9 + m + s_.random[t].index));
        const Eigen::Matrix<T, 9, 10> GQ = Gs * iv.Q[t];
        w.term[t].noalias() += GQ * Gs.transpose();
      }
      if (s_.me) w.ext += G.leftCols(9) * iv.X;
      const Matrix9<T> N = nav_block(iv);
      const MatrixX<T> Gn = G.leftCols(9);
      G.leftCols(9) = Gn * N;
      if (m) G.middleCols(9, Eigen::Index(m)) += Gn * iv.S;
      if (q) G.rightCols(Eigen::Index(q)) = G.rightCols(Eigen::Index(q)) * iv.D.asDiagonal() + Gn * iv.Rr;
    }
    for (std::size_t t = 0; t < s_.random.size(); ++t)
      if (s_.random[t].state) {
        const V9 g = G.col(Eigen::Index(9 + m + s_.random[t].index));
        w.term[t] += s_.random[t].prior * g * g.transpose();
      }
    return w;
  }

  /// A nav covariance at injection in its coordinates: (dR, dV) = Phi(tf, 0) e.
  Matrix6<T> to_injection(const Matrix9<T>& M) const {
    const Node& end = nd_.back();
    const Matrix6<T> Pm = end.phi * M.template bottomRightCorner<6, 6>() * end.phi.transpose();
    return Matrix6<T>((Pm + Pm.transpose()) / T(2));
  }

  /// A nav error at injection: theta_b = C' psi, (dR, dV) = Phi(tf, 0) e.
  ErrorState<T> error_of(const V9& y) const {
    const Node& end = nd_.back();
    ErrorState<T> e;
    const Vector6<T> x = end.phi * y.template tail<6>();
    e.dr_i = x.template head<3>();
    e.dv_i = x.template tail<3>();
    e.theta_b = end.C.transpose() * y.template head<3>();
    e.dC = end.C * skew(e.theta_b);
    return e;
  }

  /// The filter's covariance and each cause's share at injection.
  void finish(const Sweep<T>& w, const std::vector<Sourced>& report) {
    const std::size_t m = s_.m;
    const MatrixX<T>& G = w.Gamma;
    result_.total = to_injection(P_.template topLeftCorner<9, 9>());
    for (std::size_t r = 0; r < report.size(); ++r) {
      V9 y;
      if (s_.state_of[r] != std::size_t(-1)) {
        const std::size_t i = s_.state_of[r];
        y = (G.leftCols(9) * J_.col(Eigen::Index(i)) + G.col(Eigen::Index(9 + i))) * (report[r].value / s_.src[i].value);
      } else {
        const std::size_t i = s_.external_of[r];
        y = w.ext.col(Eigen::Index(i)) + G.leftCols(9) * J_.col(Eigen::Index(m + i));
      }
      result_.errors.push_back(error_of(y));
    }
    for (std::size_t t = 0; t < s_.random.size(); ++t) s_.rc.terms[t].covariance = to_injection(w.term[t]);
    if (aiding_.gnss)
      result_.noise.push_back(
          {"gnss", to_injection(w.noise[0]), Vector3<T>::Constant(T(aiding_.gnss->position_sigma_m)), "m", T(1)});
    if (aiding_.star_tracker)
      result_.noise.push_back({"star_tracker", to_injection(w.noise[1]),
                               aiding_.star_tracker->sigma_rad.template cast<T>(), "arcsec",
                               T(units::rad_per_deg / 3600)});
  }

  const std::vector<Node> nd_;
  FilterStates<T> s_;
  const std::vector<Interval<T>>& intervals_;
  const std::vector<Impulse<T>>& impulses_;
  const Aiding& aiding_;
  AidedCovariance<T> result_;
  MatrixX<T> J_, P_;
  // The forward pass: the measurement interval being accumulated, its
  // columns' nav since it began (W), the forcing at the step's two ends and
  // the columns' attitude over a step; the intervals done.
  AidedInterval<T> cur_;
  MatrixX<T> W_, F0_, F1_, dpsi_;
  std::vector<AidedInterval<T>> out_;
};

/// aided_covariance after the nominal's flight `f` (its nodes, Phi at
/// each), for a trajectory whose g-sensitive axis is g_axis and whose
/// impulsive burns are `impulses`. Not a template of the trajectory, so
/// that a program compiles the filter once; a template of the scalar
/// (double only), so that a translation unit that never calls it compiles
/// none of it.
template <typename T>
AidedCovariance<T> aided_filter(NodeFlight<T> f, int g_axis, const std::vector<Impulse<T>>& impulses,
                                const InstrumentErrors<T>& errors, const Aiding& aiding,
                                const std::vector<Sourced>& report, const std::vector<T>& record_s) {
  static_assert(std::is_same_v<T, double>, "the aided filter is computed in double");
  const T t0 = f.pass.nodes.front().t, tf = f.pass.nodes.back().t;
  const auto times = [&](const auto& sensor) { return sensor ? sensor->schedule.times(t0, tf) : std::vector<T>{}; };
  AidedFilter<T> filter(aided_nodes(f.pass, times(aiding.gnss), times(aiding.star_tracker), record_s),
                        filter_states(errors, aiding, report, g_axis, f.intervals), f.intervals, impulses, aiding);
  return filter.run(report, std::move(f.propagation));
}

}  // namespace detail

/// The aided injection error of `errors` (the filter's package) with
/// `aiding`, flown by RK4 at step_s, nodes at most spacing_s apart: the
/// filter's covariance, and through its gains the signed error of each of
/// `report` (a source of `errors`, at any value, shares its filter state;
/// another is an error the filter does not know of, carried as considered),
/// each random term's covariance and each sensor's noise; with record_s,
/// the covariance at those times too (AidedCovariance::epochs). In double.
template <typename Trajectory>
AidedCovariance<double> aided_covariance(const Trajectory& traj, const InstrumentErrorsd& errors, const Aiding& aiding,
                                         const std::vector<Sourced>& report, double step_s,
                                         double spacing_s = aided_node_spacing_s,
                                         const std::vector<double>& record_s = {}) {
  static_assert(std::is_same_v<typename Trajectory::Scalar, double>, "the aided filter is computed in double");
  return detail::aided_filter(fly_with_nodes(traj, std::vector<Sourced>{}, SourceMethod::transition, step_s, 0.0,
                                             std::max(spacing_s, step_s), true),
                              traj.g_sensitive_axis, traj.impulses(), errors, aiding, report, record_s);
}

}  // namespace strapdown
