#pragma once
/// @file nominal.hpp
/// The strapdown navigation equations: attitude (eq. 14, the memo's NDIRIX)
/// and translation under point-mass gravity (eqs. 9-10, NGRAV).

#include "strapdown/types.hpp"

namespace strapdown {

/// Attitude and translational state in the inertial launch frame.
template <typename T>
struct NavState {
  Matrix3<T> C_ib = Matrix3<T>::Identity();  ///< body to inertial direction cosines
  Vector3<T> r_i = Vector3<T>::Zero();       ///< position from the Earth's centre, m
  Vector3<T> v_i = Vector3<T>::Zero();       ///< velocity, m/s
};
using NavStated = NavState<double>;

/// Launch attitude for elevation alpha0 in the X-Z plane (eq. 25).
template <typename T>
Matrix3<T> launch_attitude(T elevation_rad) {
  using std::cos;
  using std::sin;
  const T c = cos(elevation_rad), s = sin(elevation_rad);
  Matrix3<T> C0;
  C0 << c, T(0), -s,
        T(0), T(1), T(0),
        s, T(0), c;
  return C0;
}

/// Launch state: R(0) = (0, 0, R_e), V(0) = 0, C(0) = C0 (eqs. 22, 23, 25).
template <typename T>
NavState<T> launch_state(T elevation_rad, T earth_radius_m) {
  NavState<T> x;
  x.C_ib = launch_attitude(elevation_rad);
  x.r_i << T(0), T(0), earth_radius_m;
  x.v_i.setZero();
  return x;
}

/// Point-mass gravity at R: the acceleration -mu R/|R|^3 (the last term of
/// eq. 9) and the two factors that eq. 11's gravity gradient needs.
template <typename T>
struct Gravity {
  Vector3<T> g_i;  ///< -mu R/|R|^3, m/s^2
  T mu_r3;         ///< mu/|R|^3, 1/s^2
  Vector3<T> u_r;  ///< R/|R|
};

template <typename T>
Gravity<T> point_mass_gravity(const Vector3<T>& r_i, T mu) {
  using std::sqrt;
  const T inv_r = T(1) / sqrt(r_i.squaredNorm());
  Gravity<T> g;
  g.u_r = inv_r * r_i;
  g.mu_r3 = mu * inv_r * inv_r * inv_r;
  g.g_i = -g.mu_r3 * r_i;
  return g;
}

/// Time derivative of the navigation state given the skew matrix of the
/// body rates W_b = [w_b] (eq. 16), the specific force f_b and the gravity
/// g_i at R: C' = C[w] (eq. 14), R'' = C a + g (eqs. 9, 10). `x` and `dxdt`
/// are NavState or the views of layout::NavMap (members C_ib, r_i, v_i).
template <typename T, typename Nav, typename NavOut>
void nominal_derivative(const Nav& x, const Matrix3<T>& W_b, const Vector3<T>& f_b,
                        const Vector3<T>& g_i, NavOut&& dxdt) {
  dxdt.C_ib.noalias() = x.C_ib * W_b;
  dxdt.r_i = x.v_i;
  dxdt.v_i.noalias() = x.C_ib * f_b;
  dxdt.v_i += g_i;
}

}  // namespace strapdown
