#pragma once
// Each deterministic source's injection error by another route than the
// library's lanes: the transition matrix of (dR, dV) from six unforced
// lanes, and a quadrature of the source's forcing at nodes every few
// steps. With phi = C theta the inertial attitude error, the error
// equations are phi' = C dw_b, dR' = dV, dV' = G dR - [a x] phi + C da_b
// (a = C f_b), so at injection (variation of constants, the attitude's
// integral taken inside out)
//   (dR, dV)(tf) = Phi(tf, 0) [ L(0) phi0 + int (L C dw_b + z C da_b) dt ],
// z(t) = Phi(t, 0)^-1 (0; I), L(t) = int_t^tf -z [a x]. Each integral is
// taken sub-interval by sub-interval with the cubic through four nodes of
// the same event interval (weights by two-point Gauss-Legendre, exact for
// cubics): an error of order (spacing / time scale)^4. It shares the
// error equations of the transition lanes with the library; the sources'
// forcing and its integration are its own. No impulsive burns.

#include "strapdown/strapdown.hpp"

#include <cmath>
#include <vector>

namespace reference {

using namespace strapdown;

inline std::vector<Eigen::Matrix<double, 6, 1>> transition_errors(const Missiond& traj,
                                                                  const std::vector<Sourced>& src, double step_s,
                                                                  int every) {
  using M63 = Eigen::Matrix<double, 6, 3>;
  struct Node {
    double t;
    M63 z;
    Matrix3d C;
    Vector3d a, w, f;
  };
  // Forward: the six unforced lanes from dR(0) = e_c, dV(0) = e_c.
  std::vector<Sourced> unit(6, Sourced{Coefficient::bias, 0, 0.0});
  Lanes lanes;
  lanes.total = lane_width;
  for (std::size_t c = 0; c < 6; ++c) lanes.of.push_back(c);
  ErrorMatrixSystem<Missiond> sys(traj, unit, lanes);
  Eigen::VectorXd x = initial_packed(traj, unit, lanes);
  for (std::size_t c = 0; c < 3; ++c) {
    x(Eigen::Index(layout::index(c, 3 + c))) = 1;
    x(Eigen::Index(layout::index(3 + c, 6 + c))) = 1;
  }
  const auto at = [](const Eigen::VectorXd& xs, std::size_t l, std::size_t c) {
    return xs(Eigen::Index(layout::index(l, c)));
  };
  std::vector<std::vector<Node>> nodes;  // per event interval
  const auto record = [&](const Eigen::VectorXd& xs, double t) {
    NavState<double> unused;
    const NominalPoint<double> p = sys.nominal_rates(layout::NavMap<const double>(xs.data()), t, unused);
    Node n{t, M63::Zero(), p.C_ib, p.C_ib * p.f_b, p.w_b, p.f_b};
    // Phi = [A B; C D] is symplectic here ([0 I; G 0], G symmetric):
    // Phi^-1 (0; I) = (-B'; A').
    for (std::size_t c = 0; c < 3; ++c)
      for (std::size_t r = 0; r < 3; ++r) {
        n.z(Eigen::Index(c), Eigen::Index(r)) = -at(xs, 3 + c, 3 + r);
        n.z(Eigen::Index(3 + c), Eigen::Index(r)) = at(xs, c, 3 + r);
      }
    nodes.back().push_back(n);
  };
  std::int64_t calls = 0, call = 0;
  const auto enter = [&](const Interval<double>& iv, std::size_t, const Eigen::VectorXd& xs) {
    calls = iv.steps + iv.lead + iv.tail;
    call = 0;
    nodes.emplace_back();
    record(xs, iv.begin_s);
  };
  const auto step = [&](const Eigen::VectorXd& xs, double t) {
    if (++call % every == 0 || call == calls) record(xs, t);
  };
  FusedRk4 stepper;
  integrate_timeline(make_timeline(traj, step_s), stepper, sys, x, Hooks(enter, step, ignore));
  Matrix6<double> phi;
  for (std::size_t l = 0; l < 6; ++l)
    for (std::size_t c = 0; c < 6; ++c) phi(Eigen::Index(c), Eigen::Index(l)) = at(x, l, 3 + c);

  // Weights of the four nodes s0..s0+3 on sub-interval [t_j, t_j+1].
  const auto weights = [](const std::vector<Node>& nd, std::size_t j, double (&w)[4], std::size_t& s0) {
    const std::size_t n = nd.size();
    s0 = n < 4 ? 0 : std::min(j == 0 ? 0 : j - 1, n - 4);
    const std::size_t m = std::min<std::size_t>(4, n);
    const double a = nd[j].t, b = nd[j + 1].t;
    const double g = 1 / std::sqrt(3.0);
    for (int q = 0; q < 4; ++q) w[q] = 0;
    for (const double xi : {-g, g}) {
      const double t = (a + b) / 2 + xi * (b - a) / 2;
      for (std::size_t q = 0; q < m; ++q) {
        double l = 1;
        for (std::size_t r = 0; r < m; ++r)
          if (r != q) l *= (t - nd[s0 + r].t) / (nd[s0 + q].t - nd[s0 + r].t);
        w[q] += (b - a) / 2 * l;
      }
    }
  };

  // Backward: L node by node, and each source's integral.
  std::vector<Eigen::Matrix<double, 6, 1>> m(src.size(), Eigen::Matrix<double, 6, 1>::Zero());
  M63 L = M63::Zero();
  for (std::size_t I = nodes.size(); I-- > 0;) {
    const std::vector<Node>& nd = nodes[I];
    const std::size_t n = nd.size();
    std::vector<M63> K(n), Lk(n);
    for (std::size_t k = 0; k < n; ++k) K[k] = -nd[k].z * skew(nd[k].a);
    Lk[n - 1] = L;
    for (std::size_t j = n - 1; j-- > 0;) {
      double w[4];
      std::size_t s0;
      weights(nd, j, w, s0);
      Lk[j] = Lk[j + 1];
      for (std::size_t q = 0; q < 4 && s0 + q < n; ++q) Lk[j] += w[q] * K[s0 + q];
    }
    L = Lk[0];
    const Interval<double> iv{nd.front().t, nd.back().t};
    for (std::size_t k = 0; k < src.size(); ++k) {
      const SourceInput in = input_of(src[k], traj);
      if (in.basis == Basis::initial) continue;
      const BasisWeights<double> bw = source_weights_in(src[k], in, iv);
      std::vector<Eigen::Matrix<double, 6, 1>> g(n);
      for (std::size_t q = 0; q < n; ++q) {
        const double wj = nd[q].w(in.input_axis), fj = nd[q].f(in.input_axis);
        const double u = bw.one + bw.rate * wj + bw.force * fj + bw.force2 * fj * fj;
        g[q] = (in.channel < 3 ? Lk[q] : nd[q].z) * nd[q].C.col(in.channel % 3) * u;
      }
      for (std::size_t j = 0; j + 1 < n; ++j) {
        double w[4];
        std::size_t s0;
        weights(nd, j, w, s0);
        for (std::size_t q = 0; q < 4 && s0 + q < n; ++q) m[k] += w[q] * g[s0 + q];
      }
    }
  }
  for (std::size_t k = 0; k < src.size(); ++k) {
    const SourceInput in = input_of(src[k], traj);
    if (in.basis == Basis::initial) m[k] += L * nodes[0][0].C.col(in.channel % 3) * src[k].value;
    m[k] = phi * m[k];
  }
  return m;
}

}  // namespace reference
