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

/// Point-mass gravity -mu R / |R|^3 (the last term of eq. 9).
template <typename T>
Vector3<T> gravity(const Vector3<T>& r_i, T mu) {
  const T r = r_i.norm();
  return -mu / (r * r * r) * r_i;
}

/// Time derivative of the navigation state given body rates w_b and specific
/// force f_b: C' = C[w] (eq. 14), R'' = C a - mu R/|R|^3 (eqs. 9, 10).
template <typename T>
void nominal_derivative(const Matrix3<T>& C_ib, const Vector3<T>& r_i, const Vector3<T>& v_i,
                        const Vector3<T>& w_b, const Vector3<T>& f_b, T mu,
                        Matrix3<T>& dC_ib, Vector3<T>& dr_i, Vector3<T>& dv_i) {
  dC_ib.noalias() = C_ib * skew(w_b);
  dr_i = v_i;
  dv_i.noalias() = C_ib * f_b;
  dv_i += gravity(r_i, mu);
}

}  // namespace strapdown
