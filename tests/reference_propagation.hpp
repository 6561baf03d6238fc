#pragma once
// A plain reference propagation of the error-matrix method, kept in the
// tests to check the library's optimised one: the memo's equations as
// printed, with the 9-element error matrix dC of eq. 15, one source at a
// time in its own block, no structure of arrays. It shares only the
// nominal equations, the instrument model and the RK4 kernel with the
// library.

#include "strapdown/strapdown.hpp"

#include <vector>

namespace reference {

using namespace strapdown;

/// dC' = dC [w] + C [dw] (eq. 15); dA = dC a + C da (eq. 12);
/// dR'' = dA - mu/|R|^3 (dR - 3 (R.dR) R/|R|^2) (eq. 11).
inline void memo_error_derivative(const Matrix3d& C, const Vector3d& r, const Vector3d& w,
                                  const Vector3d& f, double mu, const Matrix3d& dC,
                                  const Vector3d& dr, const Vector3d& dv, const Vector3d& dw,
                                  const Vector3d& da, Matrix3d& ddC, Vector3d& ddr, Vector3d& ddv) {
  ddC = dC * skew(w) + C * skew(dw);
  const double r2 = r.squaredNorm();
  ddr = dv;
  ddv = dC * f + C * da - mu / (r2 * std::sqrt(r2)) * (dr - 3.0 * r.dot(dr) / r2 * r);
}

struct Result {
  NavStated nominal;
  std::vector<Matrix3d> dC;
  std::vector<Vector3d> dr, dv;
};

/// Packed [C R V | (dC dR dV) per source], 15 numbers per block.
inline Result propagate(const Missiond& m, const std::vector<Sourced>& src, double step_s) {
  const Timeline<double> grid = make_timeline(m, step_s);
  const Eigen::Index nb = 15;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(nb * Eigen::Index(src.size() + 1));
  layout::store(m.launch(), x.data());
  for (std::size_t k = 0; k < src.size(); ++k) {  // an alignment error: dC(0) = C0 [phi]
    if (src[k].coefficient != Coefficient::misalignment) continue;
    Vector3d phi = Vector3d::Zero();
    phi(src[k].axis) = src[k].value;  // rad
    Eigen::Map<Matrix3d>{x.data() + nb * Eigen::Index(k + 1)} = m.launch().C_ib * skew(phi);
  }
  Missiond::Segment seg;
  const auto sys = [&](const Eigen::VectorXd& s, Eigen::VectorXd& ds, double t) {
    const TrueOutputs<double> in = m.outputs(seg, t);
    const NavStated nav = layout::nav_state(s.data());
    NavStated d;
    nominal_derivative(nav, in.w_b, in.f_b, point_mass_gravity(nav.r_i, m.constants.mu_m3_s2).g_i, d);
    layout::store(d, ds.data());
    for (std::size_t k = 0; k < src.size(); ++k) {
      const Eigen::Index o = nb * Eigen::Index(k + 1);
      const NavStated e = layout::nav_state(s.data() + o);  // same shape: dC, dR, dV
      const OutputErrors<double> out = output_errors(src[k], in.w_b, in.f_b, m.g_sensitive_axis);
      NavStated de;
      memo_error_derivative(nav.C_ib, nav.r_i, in.w_b, in.f_b, m.constants.mu_m3_s2, e.C_ib, e.r_i, e.v_i,
                            out.dw_b, out.df_b, de.C_ib, de.r_i, de.v_i);
      layout::store(de, ds.data() + o);
    }
  };
  Rk4<Eigen::VectorXd> rk4;
  for (const Interval<double>& i : grid.intervals) {
    seg = m.segment(i);
    integrate_n_steps(rk4, sys, x, grid.time_at(i.first_step), grid.step_s, std::size_t(i.steps));
  }
  Result r;
  r.nominal = layout::nav_state(x.data());
  for (std::size_t k = 0; k < src.size(); ++k) {
    const NavStated e = layout::nav_state(x.data() + nb * Eigen::Index(k + 1));
    r.dC.push_back(e.C_ib);
    r.dr.push_back(e.r_i);
    r.dv.push_back(e.v_i);
  }
  return r;
}

}  // namespace reference
