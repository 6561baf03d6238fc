#pragma once
/// @file propagation/transition.hpp
/// Every deterministic source's injection error from one transition matrix
/// and a quadrature of the source's forcing, instead of a lane of its own
/// in the RK4 pass (propagate.hpp, the *direct* propagation).
///
/// With phi = C theta the attitude error in inertial axes, eqs. 12 and 15
/// become phi' = C dw_b, dR' = dV and dV' = G dR - [a x] phi + C df_b
/// (a = C f_b): x = (dR, dV) obeys x' = A x + (0; u) with A = [0 I; G 0].
/// A is Hamiltonian (G, a gravity gradient, is symmetric), so its
/// transition matrix Phi is symplectic and z(t) = Phi(t, 0)^-1 (0; I) =
/// (-B'; A') with A = dR(t)/dR(0), B = dR(t)/dV(0). By variation of
/// constants, with the attitude's integral taken inside out,
///   (dR, dV)(tf) = Phi(tf, 0) eta,
///   eta = L(0) phi(0) + int (L C dw_b + z C df_b) dt,
///   L(t) = int_t^tf -z [a x] ds,
/// and phi(tf) = phi(0) + int C dw_b dt, theta(tf) = C(tf)' phi(tf).
///
/// The pass: the nominal alone is flown by RK4 on the timeline as before,
/// and nodes are stored every node_spacing_s (a whole number of steps) and
/// on both sides of each event: C, G, w_b, f_b. Phi is then integrated node
/// to node by RK4 (6 x 6, G at the midpoint by the cubic through the four
/// nearest nodes of the interval, or from a given trajectory itself), and
/// a backward sweep forms L and each integral with the quintic through six
/// nodes of the same piece (weights by three-point Gauss-Legendre, exact
/// for quintics): an error of order (spacing / time scale)^6. A piece is an
/// event interval, cut further at a given trajectory's breakpoints (its
/// samples, where the interpolants' derivatives jump); a given
/// trajectory's pieces get nodes of their own, at least three parts each.
///
/// Every source's term is its value times one basis function (1, w_j, f_j
/// or f_j^2) on one output axis, so the sweep integrates each (channel,
/// basis function) pair that some source needs once per interval: the cost
/// is that of the nominal and the nodes, and almost none per source.
/// An impulsive burn (docs/model.md section 5) enters as the direct
/// propagation's jump does: a gyro term of force weight k adds k dv_j to
/// theta and turns the burn with theta halfway through it, an
/// accelerometer term adds C k dv_j to dV.

#include "strapdown/nominal/gravity.hpp"
#include "strapdown/nominal/trajectory.hpp"
#include "strapdown/propagation/error_system.hpp"
#include "strapdown/propagation/layout.hpp"
#include "strapdown/propagation/propagate.hpp"
#include "strapdown/propagation/timeline.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace strapdown {

/// Spacing of the transition method's quadrature nodes, s: at most
/// node_spacing_s, and close enough that the attitude turns by at most
/// node_turn_rad between two nodes at the interval's peak rate (the
/// forcing, in inertial axes, turns with it); the RK4 step if longer. On
/// the memo's flight every entry is then within 5e-12 of the direct
/// propagation (its largest rate, 3.2 deg/s, turns 0.011 rad in 0.2 s;
/// 0.3 s gives 2e-11); a test holds them to 1e-9.
constexpr double node_spacing_s = 0.2;
constexpr double node_turn_rad = 0.012;

/// The quadrature's spacing in an interval whose body rates are at most
/// peak_w_b (per axis, rad/s).
template <typename T>
T quadrature_spacing(T spacing_s, const Vector3<T>& peak_w_b) {
  const T w = peak_w_b.norm();
  return w > T(0) ? std::min(spacing_s, T(node_turn_rad) / w) : spacing_s;
}

/// The nominal at one node of the pass.
template <typename T>
struct TransitionNode {
  T t = T(0);
  std::size_t interval = 0;  ///< the event interval it belongs to
  bool grid = false;         ///< on the step grid every `every` steps or at an interval's end (covariance.hpp)
  bool quadrature = false;   ///< a node of the sources' quadrature
  bool breakpoint = false;   ///< the trajectory's interpolants break here: a piece of the quadrature ends
  Matrix3<T> C;              ///< C_ib
  Matrix3<T> G;              ///< gravity gradient
  Vector3<T> w_b, f_b;
  Eigen::Matrix<T, 6, 3> z;  ///< Phi(t, 0)^-1 (0; I)
  Vector3<T> r_i, v_i;       ///< the nominal's position and velocity
};

/// The nodes of a pass and the transition matrix at its end.
template <typename T>
struct TransitionPass {
  std::vector<TransitionNode<T>> nodes;
  std::vector<std::size_t> interval_first;  ///< index of each event interval's first node
  Matrix6<T> phi = Matrix6<T>::Identity();  ///< Phi(tf, 0)
  bool keep_phi = false;               ///< also keep Phi(t, 0) at every node (phi_at), for the aided filter
  std::vector<Matrix6<T>> phi_at;      ///< Phi(t, 0) at each node when keep_phi
};

namespace detail {
/// Nodes of the quadrature's polynomial pieces (a quintic: its error is of
/// order (spacing / time scale)^6), and of the interpolation of G.
constexpr std::size_t quadrature_window = 6;
constexpr std::size_t gravity_window = 4;

/// The Lagrange basis of the m <= 6 nodes t[0..m) at s (zero past m).
template <typename T>
void lagrange_basis(const T* t, std::size_t m, T s, T (&l)[quadrature_window]) {
  for (std::size_t q = 0; q < quadrature_window; ++q) {
    l[q] = T(0);
    if (q >= m) continue;
    T v = T(1);
    for (std::size_t r = 0; r < m; ++r)
      if (r != q) v *= (s - t[r]) / (t[q] - t[r]);
    l[q] = v;
  }
}

/// The first of the (up to) `width` nodes of a run [lo, hi] (indices,
/// inclusive) that serve the sub-interval from node j to j + 1: as many
/// on each side as the run has.
inline std::size_t window_start(std::size_t j, std::size_t lo, std::size_t hi, std::size_t width) {
  if (hi - lo + 1 <= width) return lo;
  const std::size_t side = width / 2 - 1;
  return std::min(std::max(j, lo + side) - side, hi + 1 - width);
}

/// Weights on the window's m nodes t[0..m) of the integral from a to b of
/// the polynomial through them (three-point Gauss-Legendre: exact to
/// quintics).
template <typename T>
void interval_weights(const T* t, std::size_t m, T a, T b, T (&w)[quadrature_window]) {
  const T x[3] = {-std::sqrt(T(3) / T(5)), T(0), std::sqrt(T(3) / T(5))};
  const T g[3] = {T(5) / T(9), T(8) / T(9), T(5) / T(9)};
  for (T& v : w) v = T(0);
  for (int i = 0; i < 3; ++i) {
    T l[quadrature_window];
    lagrange_basis(t, m, (a + b) / T(2) + x[i] * (b - a) / T(2), l);
    for (std::size_t q = 0; q < quadrature_window; ++q) w[q] += g[i] * (b - a) / T(2) * l[q];
  }
}

/// interval_weights, kept while the nodes repeat their pattern (a run of
/// evenly spaced nodes): the same nodes relative to the window's first,
/// to 1e-11 of the sub-interval, give the same weights.
template <typename T>
struct WeightCache {
  std::size_t m = 0;
  T key[quadrature_window + 1] = {};
  T w[quadrature_window] = {};
  const T (&operator()(const T* t, std::size_t nodes, T a, T b))[quadrature_window] {
    T k[quadrature_window + 1];
    for (std::size_t r = 0; r < nodes; ++r) k[r] = t[r] - a;
    k[nodes] = b - a;
    bool same = nodes == m;
    for (std::size_t r = 0; same && r <= nodes; ++r) same = std::abs(k[r] - key[r]) <= T(1e-11) * k[nodes];
    if (!same) {
      m = nodes;
      std::copy(k, k + nodes + 1, key);
      interval_weights(t, nodes, a, b, w);
    }
    return w;
  }
};

/// Phi(t, 0) as its position rows P = (A B) and velocity rows V, stored
/// transposed (6 x 3: each column is six numbers, so that the products by
/// G run along them).
template <typename T>
struct TransitionRows {
  using M63 = Eigen::Matrix<T, 6, 3>;
  M63 Pt = (M63() << Matrix3<T>::Identity(), Matrix3<T>::Zero()).finished();
  M63 Vt = (M63() << Matrix3<T>::Zero(), Matrix3<T>::Identity()).finished();

  /// z = Phi^-1 (0; I) = (-B'; A'), Phi being symplectic.
  M63 inverse_velocity_columns() const {
    M63 z;
    z.template topRows<3>() = -Pt.template bottomRows<3>();
    z.template bottomRows<3>() = Pt.template topRows<3>();
    return z;
  }
  Matrix6<T> matrix() const {
    Matrix6<T> m;
    m << Pt.transpose(), Vt.transpose();
    return m;
  }

  /// One RK4 step of P' = V, V' = G P of length h, given G at its start,
  /// middle and end ((G P)' = P' G', G symmetric or not).
  void step(T h, const Matrix3<T>& G0, const Matrix3<T>& Gm, const Matrix3<T>& G1) {
    const T h2 = h / T(2);
    const M63 a1 = Pt * G0.transpose();
    const M63 P2 = Pt + h2 * Vt, V2 = Vt + h2 * a1;
    const M63 a2 = P2 * Gm.transpose();
    const M63 P3 = Pt + h2 * V2, V3 = Vt + h2 * a2;
    const M63 a3 = P3 * Gm.transpose();
    const M63 P4 = Pt + h * V3, V4 = Vt + h * a3;
    const M63 a4 = P4 * G1.transpose();
    Pt += h / T(6) * (Vt + T(2) * (V2 + V3) + V4);
    Vt += h / T(6) * (a1 + T(2) * (a2 + a3) + a4);
  }
};

/// A given trajectory's quadrature nodes in interval iv after its start:
/// the pieces between its breakpoints, each cut into equal parts no longer
/// than spacing_s and at least three; the flag says a piece ends there.
template <typename T>
std::vector<std::pair<T, bool>> piece_nodes(const Interval<T>& iv, const std::vector<T>& breaks, T spacing_s) {
  std::vector<T> ends;
  for (const T b : breaks)
    if (b > iv.begin_s && b < iv.end_s && !same_event(b, iv.begin_s) && !same_event(b, iv.end_s)) ends.push_back(b);
  ends.push_back(iv.end_s);
  std::vector<std::pair<T, bool>> out;
  T a = iv.begin_s;
  for (const T b : ends) {
    const T parts = std::max(T(3), std::ceil((b - a) / spacing_s * (T(1) - T(1e-9))));
    const std::int64_t m = std::int64_t(parts);
    for (std::int64_t i = 1; i < m; ++i) out.push_back({a + (b - a) * T(i) / parts, false});
    out.push_back({b, true});
    a = b;
  }
  return out;
}
}  // namespace detail

/// Phi(t, 0) at every node of `pass` (its z) and at the end (its phi): RK4
/// from node to node, G at the midpoint from a given trajectory itself, or
/// for an integrated nominal by the cubic through the four nearest nodes of
/// the interval.
template <typename Trajectory>
void transition_at_nodes(const Trajectory& traj, const std::vector<Interval<typename Trajectory::Scalar>>& intervals,
                         TransitionPass<typename Trajectory::Scalar>& pass) {
  using T = typename Trajectory::Scalar;
  std::vector<TransitionNode<T>>& nd = pass.nodes;
  detail::TransitionRows<T> Y;
  nd[0].z = Y.inverse_velocity_columns();
  pass.phi_at.clear();
  if (pass.keep_phi) {
    pass.phi_at.reserve(nd.size());
    pass.phi_at.push_back(Y.matrix());
  }
  std::vector<typename Trajectory::Segment> segments;
  if constexpr (gives_state_v<Trajectory>)
    for (const Interval<T>& iv : intervals) segments.push_back(traj.segment(iv));
  for (std::size_t n = 1; n < nd.size(); ++n) {
    const T h = nd[n].t - nd[n - 1].t;
    if (h > T(0)) {
      const T mid = (nd[n - 1].t + nd[n].t) / T(2);
      const std::size_t k = nd[n].interval;
      Matrix3<T> Gm;
      if constexpr (gives_state_v<Trajectory>) {
        Gm = gravity(traj.gravity, traj.constants, Vector3<T>(traj.state(segments[k], mid).nav.r_i)).gradient;
      } else {
        const std::size_t lo = pass.interval_first[k];
        const std::size_t hi = k + 1 < pass.interval_first.size() ? pass.interval_first[k + 1] - 1 : nd.size() - 1;
        const std::size_t s0 = detail::window_start(n - 1, lo, hi, detail::gravity_window);
        const std::size_t m = std::min(detail::gravity_window, hi - lo + 1);
        T t[detail::quadrature_window], l[detail::quadrature_window];
        for (std::size_t q = 0; q < m; ++q) t[q] = nd[s0 + q].t;
        detail::lagrange_basis(t, m, mid, l);
        Gm.setZero();
        for (std::size_t q = 0; q < m; ++q) Gm += l[q] * nd[s0 + q].G;
      }
      Y.step(h, nd[n - 1].G, Gm, nd[n].G);
    }
    nd[n].z = Y.inverse_velocity_columns();
    if (pass.keep_phi) pass.phi_at.push_back(Y.matrix());
  }
  pass.phi = Y.matrix();
}

/// The nominal (and, by `direct`, every source in its lane) flown by RK4
/// at step_s, with nodes: the sources' quadrature nodes quadrature_s apart
/// and the random terms' grid_s apart (covariance.hpp), either none when 0;
/// keep_phi keeps Phi(t, 0) at every node (TransitionPass::phi_at).
template <typename T>
struct NodeFlight {
  Propagation<T> propagation;
  TransitionPass<T> pass;
  std::vector<Interval<T>> intervals;  ///< the event intervals flown
};

template <typename Trajectory>
NodeFlight<typename Trajectory::Scalar> fly_with_nodes(const Trajectory& traj,
                                                       const std::vector<Source<typename Trajectory::Scalar>>& sources,
                                                       SourceMethod method, typename Trajectory::Scalar step_s,
                                                       typename Trajectory::Scalar quadrature_s,
                                                       typename Trajectory::Scalar grid_s, bool keep_phi = false) {
  using T = typename Trajectory::Scalar;
  using State = Eigen::Matrix<T, Eigen::Dynamic, 1>;
  using Node = TransitionNode<T>;
  constexpr bool given = gives_state_v<Trajectory>;
  const Timeline<T> grid = make_timeline(traj, step_s);
  Lanes lanes;
  if (method == SourceMethod::direct) lanes = source_lanes(traj, sources);
  else lanes.of.assign(sources.size(), Lanes::none);
  ErrorMatrixSystem<Trajectory> sys(traj, sources, lanes);
  State x = initial_packed(traj, sources, lanes);
  FusedRk4 stepper;
  NodeFlight<T> out;
  if (!(quadrature_s > T(0)) && !(grid_s > T(0))) {
    integrate_timeline(grid, stepper, sys, x, FlightCheck<T>(surface_radius(traj)));
  } else {
    TransitionPass<T>& pass = out.pass;
    pass.keep_phi = keep_phi;
    // Steps between nodes (at least one), 0 for none.
    const auto steps_of = [&](T s) {
      return s > T(0) ? std::max<std::int64_t>(1, std::int64_t(std::floor(s / step_s * (1 + 1e-9)))) : 0;
    };
    const std::int64_t every_grid = steps_of(grid_s);
    const bool quadrature = quadrature_s > T(0);
    // Each interval's quadrature spacing, and at most how many nodes are to
    // come (for a given trajectory an estimate: its pieces place the
    // quadrature's nodes).
    std::vector<T> spacings(grid.intervals.size(), T(0));
    std::size_t expected = 1;
    for (std::size_t i = 0; i < grid.intervals.size(); ++i) {
      const Interval<T>& iv = grid.intervals[i];
      const std::int64_t calls = iv.steps + iv.lead + iv.tail;
      expected += 2 + std::size_t(every_grid ? calls / every_grid : 0);
      if (!quadrature) continue;
      spacings[i] = quadrature_spacing(quadrature_s, traj.peak_outputs(traj.segment(iv)).w_b);
      const std::int64_t every = steps_of(spacings[i]);
      // An interval too short for a whole window has a node every step.
      expected += std::size_t(calls < std::int64_t(detail::quadrature_window - 1) * every ? calls : calls / every);
    }
    pass.nodes.reserve(expected);
    std::int64_t every_quad = 0;  // in the interval entered
    T spacing_s = T(0);
    const std::vector<T> breaks = trajectory_breakpoints(traj);
    std::vector<std::pair<T, bool>> pieces;  // a given trajectory's quadrature nodes in this interval
    std::size_t next = 0, k = 0;
    std::int64_t calls = 0, call = 0;
    const auto node_at = [&](const State& xs, T t) {
      NavState<T> unused;
      const NominalPoint<T> p = sys.nominal_rates(layout::NavMap<const T>(xs.data()), t, unused);
      Node n;
      n.t = t;
      n.interval = k;
      n.C = p.C_ib;
      n.G = p.G_i;
      n.w_b = p.w_b;
      n.f_b = p.f_b;
      const layout::NavMap<const T> nav(xs.data());
      n.r_i = nav.r_i;
      n.v_i = nav.v_i;
      return n;
    };
    const auto enter = [&](const Interval<T>& iv, std::size_t interval, const State& xs) {
      k = interval;
      calls = iv.steps + iv.lead + iv.tail;
      call = 0;
      pass.interval_first.push_back(pass.nodes.size());
      Node n = node_at(xs, iv.begin_s);
      n.grid = every_grid > 0;
      n.quadrature = quadrature;
      pass.nodes.push_back(n);
      if (!quadrature) return;
      spacing_s = spacings[interval];
      every_quad = steps_of(spacing_s);
      if constexpr (given) {
        pieces = detail::piece_nodes(iv, breaks, spacing_s);
        next = 0;
      }
    };
    const auto step = [&](const State& xs, T t) {
      ++call;
      bool quad = false, brk = false;
      if constexpr (given) {
        // A given trajectory's state is known at any time: its own nodes
        // between the steps' ends.
        for (; next < pieces.size() && pieces[next].first < t && !same_event(pieces[next].first, t); ++next) {
          Node n = node_at(xs, pieces[next].first);
          n.quadrature = true;
          n.breakpoint = pieces[next].second;
          pass.nodes.push_back(n);
        }
        if (next < pieces.size() && same_event(pieces[next].first, t)) {
          quad = true;
          brk = pieces[next++].second;
        }
      } else if (quadrature) {
        // The built-in vehicle's quadrature is on the step grid, every step
        // in an interval too short for a whole window.
        quad = call % every_quad == 0 || call == calls ||
               calls < std::int64_t(detail::quadrature_window - 1) * every_quad;
      }
      const bool on_grid = every_grid > 0 && (call % every_grid == 0 || call == calls);
      if (!on_grid && !quad) return;
      Node n = node_at(xs, t);
      n.grid = on_grid;
      n.quadrature = quad;
      n.breakpoint = brk;
      pass.nodes.push_back(n);
    };
    integrate_timeline(grid, stepper, sys, x, FlightCheck<T>(surface_radius(traj)), Hooks(enter, step, ignore));
    transition_at_nodes(traj, grid.intervals, pass);
  }
  out.propagation = propagation_from(x.data(), lanes, sources.size(), grid.intervals.back().end_s,
                                     grid.total_steps(), "rk4");
  out.intervals = grid.intervals;
  return out;
}

namespace detail {
/// A (channel, basis function) pair some source needs: its basis on input
/// axis j (basis_value), into output channel `channel`.
struct ForcingSlot {
  int channel;
  Basis basis;
  int input_axis;
  bool operator==(const ForcingSlot& o) const {
    return channel == o.channel && basis == o.basis && input_axis == o.input_axis;
  }
};

/// A source's one non-zero basis weight in an interval.
template <typename T>
T single_weight(const BasisWeights<T>& w) {
  return w.one + w.rate + w.force + w.force2;
}
}  // namespace detail

/// Every source's error at injection from the pass's nodes (see the file
/// comment); `lanes` says which sources are live (source_lanes: the others
/// have exact zeros, as in their lanes), C_tf is the attitude at injection.
template <typename Trajectory>
std::vector<ErrorState<typename Trajectory::Scalar>> transition_source_errors(
    const Trajectory& traj, const std::vector<Source<typename Trajectory::Scalar>>& sources, const Lanes& lanes,
    const std::vector<Interval<typename Trajectory::Scalar>>& intervals,
    const TransitionPass<typename Trajectory::Scalar>& pass, const Matrix3<typename Trajectory::Scalar>& C_tf) {
  using T = typename Trajectory::Scalar;
  using Node = TransitionNode<T>;
  using V9 = Eigen::Matrix<T, 9, 1>;
  using M93 = Eigen::Matrix<T, 9, 3>;
  using M63 = Eigen::Matrix<T, 6, 3>;
  const std::vector<Node>& nd = pass.nodes;

  // The slots the live sources need, and each source's.
  std::vector<detail::ForcingSlot> slots;
  std::vector<int> slot_of(sources.size(), -1);
  std::vector<SourceInput> input(sources.size());
  for (std::size_t s = 0; s < sources.size(); ++s) {
    input[s] = input_of(sources[s], traj);
    if (lanes.of[s] == Lanes::none || input[s].basis == Basis::initial) continue;
    const detail::ForcingSlot slot{input[s].channel, input[s].basis, input[s].input_axis};
    const std::size_t i = std::size_t(std::find(slots.begin(), slots.end(), slot) - slots.begin());
    if (i == slots.size()) slots.push_back(slot);
    slot_of[s] = int(i);
  }
  bool any_gyro = false, any_accel = false;
  for (const detail::ForcingSlot& s : slots) (s.channel < 3 ? any_gyro : any_accel) = true;

  // The quadrature's pieces, as runs [lo, hi] of quadrature node indices.
  std::vector<std::size_t> q;
  for (std::size_t n = 0; n < nd.size(); ++n)
    if (nd[n].quadrature) q.push_back(n);
  struct Piece {
    std::size_t lo, hi;  // positions in q
  };
  std::vector<Piece> pieces;
  const auto same_interval = [&](std::size_t a, std::size_t b) { return nd[q[a]].interval == nd[q[b]].interval; };
  for (std::size_t p = 0; p < q.size();) {
    std::size_t e = p;
    while (e + 1 < q.size() && same_interval(e + 1, p)) {
      ++e;
      if (nd[q[e]].breakpoint) break;
    }
    pieces.push_back({p, e});
    // A breakpoint inside an interval ends one piece and starts the next.
    p = e + 1 < q.size() && same_interval(e + 1, e) ? e : e + 1;
  }

  std::vector<V9> eta(sources.size(), V9::Zero());
  std::vector<V9> acc(slots.size(), V9::Zero());
  M93 Lx = M93::Zero();  // [Q; L]: phi(tf) and eta per unit phi(t)
  Lx.template topRows<3>().setIdentity();
  // The sweep keeps only the nodes whose weights are still open (a ring):
  // sub-interval j's window reaches nodes j - 4 to j + 5, so a node's
  // weight is final, and its terms are added, once the sweep is a window's
  // width (six nodes) below it.
  constexpr std::size_t ring = 16;
  std::array<M93, ring> Lr;  // L at the node
  std::array<M63, ring> Kr;  // -z [a x] at the node
  std::array<T, ring> Wr;    // the node's quadrature weight
  detail::WeightCache<T> weights;
  const auto& impulses = traj.impulses();
  for (std::size_t pi = pieces.size(); pi-- > 0;) {
    const Piece& pc = pieces[pi];
    const std::size_t n = pc.hi - pc.lo + 1;
    const auto node = [&](std::size_t i) -> const Node& { return nd[q[pc.lo + i]]; };
    std::size_t opened = n;  // nodes [opened, n) have their K and W
    const auto open = [&](std::size_t down_to) {
      for (; opened > down_to; --opened) {
        const Node& a = node(opened - 1);
        Kr[(opened - 1) % ring].noalias() = -a.z * skew(Vector3<T>(a.C * a.f_b));
        Wr[(opened - 1) % ring] = T(0);
      }
    };
    std::size_t added = n;  // nodes [added, n) are in acc
    const auto add = [&](std::size_t down_to) {
      for (; added > down_to; --added) {
        const std::size_t i = added - 1;
        const Node& a = node(i);
        M93 Hg;
        M63 Ha;
        if (any_gyro) Hg.noalias() = Lr[i % ring] * a.C;
        if (any_accel) Ha.noalias() = a.z * a.C;
        for (std::size_t s = 0; s < slots.size(); ++s) {
          const T v = Wr[i % ring] * basis_value(slots[s].basis, slots[s].input_axis, a.w_b, a.f_b);
          const int c = slots[s].channel % 3;
          if (slots[s].channel < 3) acc[s] += v * Hg.col(c);
          else acc[s].template tail<6>() += v * Ha.col(c);
        }
      }
    };
    open(n - 1);
    Lr[(n - 1) % ring] = Lx;
    for (std::size_t j = n - 1; j-- > 0;) {
      const std::size_t s0 = detail::window_start(j, 0, n - 1, detail::quadrature_window);
      const std::size_t m = std::min(detail::quadrature_window, n);
      open(s0);
      T t[detail::quadrature_window];
      for (std::size_t r = 0; r < m; ++r) t[r] = node(s0 + r).t;
      const T(&w)[detail::quadrature_window] = weights(t, m, node(j).t, node(j + 1).t);
      for (std::size_t r = 0; r < m; ++r) {
        Lx.template bottomRows<6>() += w[r] * Kr[(s0 + r) % ring];
        Wr[(s0 + r) % ring] += w[r];
      }
      Lr[j % ring] = Lx;
      if (j + detail::quadrature_window < n) add(j + detail::quadrature_window);
    }
    add(0);
    const std::size_t k = nd[q[pc.lo]].interval;
    const bool first_of_interval = pi == 0 || nd[q[pieces[pi - 1].lo]].interval != k;
    if (!first_of_interval) continue;

    // The interval's integrals to its sources, by their weights there.
    const Interval<T>& iv = intervals[k];
    for (std::size_t s = 0; s < sources.size(); ++s)
      if (slot_of[s] >= 0)
        eta[s] += detail::single_weight(source_weights_in(sources[s], input[s], iv)) * acc[std::size_t(slot_of[s])];
    for (V9& a : acc) a.setZero();
    if (k == 0) break;

    // The event at the interval's start: impulsive burns there (in order,
    // so taken here in reverse), and the attitude's jump if it has one.
    const Node& after = nd[pass.interval_first[k]];
    const Node& before = nd[pass.interval_first[k] - 1];
    bool event = !(after.C == before.C);
    for (const Impulse<T>& imp : impulses) event = event || same_event(imp.time_s, iv.begin_s);
    if (!event) continue;
    M93 M = Lx * after.C;  // per unit body theta after the event
    for (std::size_t i = impulses.size(); i-- > 0;) {
      const Impulse<T>& imp = impulses[i];
      if (!same_event(imp.time_s, iv.begin_s)) continue;
      M93 Kb = M93::Zero();  // the burn turned by the attitude error, per unit body theta
      Kb.template bottomRows<6>().noalias() = -after.z * skew(Vector3<T>(imp.C_ib * imp.dv_b)) * imp.C_ib;
      for (std::size_t s = 0; s < sources.size(); ++s) {
        if (slot_of[s] < 0 || input[s].basis != Basis::force) continue;
        const T du = source_weights_in(sources[s], input[s], iv).force * imp.dv_b(input[s].input_axis);
        if (du == T(0)) continue;
        const int c = input[s].channel % 3;
        if (input[s].channel < 3) eta[s] += du * (M.col(c) + Kb.col(c) / T(2));
        else eta[s].template tail<6>() += du * (after.z * imp.C_ib.col(c));
      }
      M += Kb;
    }
    Lx.noalias() = M * before.C.transpose();
  }

  // Alignment errors: theta(0) given.
  for (std::size_t s = 0; s < sources.size(); ++s)
    if (lanes.of[s] != Lanes::none && input[s].basis == Basis::initial)
      eta[s] += sources[s].value * (Lx * nd[0].C.col(sources[s].axis));

  std::vector<ErrorState<T>> out(sources.size());
  for (std::size_t s = 0; s < sources.size(); ++s) {
    if (lanes.of[s] == Lanes::none) continue;
    ErrorState<T>& e = out[s];
    const Vector6<T> y = pass.phi * eta[s].template tail<6>();
    e.dr_i = y.template head<3>();
    e.dv_i = y.template tail<3>();
    if (drives_attitude(input[s])) {
      e.theta_b = C_tf.transpose() * eta[s].template head<3>();
      e.dC = C_tf * skew(e.theta_b);
    }
  }
  return out;
}

/// The pass of fly_with_nodes with the sources' errors in its propagation:
/// by the transition method (nodes at most spacing_s apart, from the pass's
/// nodes, when some source is live) or in their lanes (`direct`); the
/// random terms' grid nodes grid_s apart (none when 0).
template <typename Trajectory>
NodeFlight<typename Trajectory::Scalar> fly_sources(const Trajectory& traj,
                                                    const std::vector<Source<typename Trajectory::Scalar>>& sources,
                                                    SourceMethod method, typename Trajectory::Scalar step_s,
                                                    typename Trajectory::Scalar grid_s,
                                                    typename Trajectory::Scalar spacing_s) {
  using T = typename Trajectory::Scalar;
  const Lanes live = source_lanes(traj, sources);
  const bool by_transition =
      method == SourceMethod::transition &&
      std::any_of(live.of.begin(), live.of.end(), [](std::size_t l) { return l != Lanes::none; });
  NodeFlight<T> f = fly_with_nodes(traj, sources, method, step_s, by_transition ? spacing_s : T(0), grid_s);
  if (by_transition)
    f.propagation.errors = transition_source_errors(traj, sources, live, f.intervals, f.pass, f.propagation.nominal.C_ib);
  return f;
}

/// Propagates the nominal and every source to injection, the sources by
/// the transition method (see the file comment) with nodes at most
/// spacing_s apart; the nominal as `propagate` flies it.
template <typename Trajectory>
Propagation<typename Trajectory::Scalar> propagate_by_transition(
    const Trajectory& traj, const std::vector<Source<typename Trajectory::Scalar>>& sources,
    typename Trajectory::Scalar step_s, typename Trajectory::Scalar spacing_s = typename Trajectory::Scalar(node_spacing_s)) {
  using T = typename Trajectory::Scalar;
  return fly_sources(traj, sources, SourceMethod::transition, step_s, T(0), spacing_s).propagation;
}

}  // namespace strapdown
