#pragma once
/// @file nominal.hpp
/// The strapdown navigation equations: attitude (eq. 14, the memo's NDIRIX)
/// and translation (eqs. 9-10); gravity is in gravity.hpp.

#include "strapdown/gravity.hpp"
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

/// x + h dxdt, member by member: a stage of an explicit integrator.
template <typename T>
STRAPDOWN_INLINE NavState<T> advanced(const NavState<T>& x, T h, const NavState<T>& dxdt) {
  return {x.C_ib + h * dxdt.C_ib, x.r_i + h * dxdt.r_i, x.v_i + h * dxdt.v_i};
}

/// Time derivative of the navigation state given the skew matrix of the
/// body rates W_b = [w_b] (eq. 16), the specific force f_b and the gravity
/// g_i at R: C' = C[w] (eq. 14), R'' = C a + g (eqs. 9, 10). `x` and `dxdt`
/// are NavState or the views of layout::NavMap (members C_ib, r_i, v_i).
template <typename T, typename Nav, typename NavOut>
STRAPDOWN_INLINE void nominal_derivative(const Nav& x, const Matrix3<T>& W_b, const Vector3<T>& f_b,
                                         const Vector3<T>& g_i, NavOut&& dxdt) {
  dxdt.C_ib.noalias() = x.C_ib * W_b;
  dxdt.r_i = x.v_i;
  dxdt.v_i.noalias() = x.C_ib * f_b;
  dxdt.v_i += g_i;
}

}  // namespace strapdown
