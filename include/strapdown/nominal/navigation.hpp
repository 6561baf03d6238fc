#pragma once
/// @file nominal/navigation.hpp
/// The strapdown navigation equations: attitude (eq. 14, the memo's NDIRIX)
/// and translation (eqs. 9-10); gravity is in gravity.hpp.

#include "strapdown/nominal/gravity.hpp"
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

/// Where and how the built-in vehicle leaves the ground (docs/model.md section 2): the
/// inertial frame is the Earth-fixed frame at t = 0, z along the polar axis
/// and x through longitude 0.
template <typename T>
struct LaunchSite {
  T latitude_rad = T(0);   ///< geocentric
  T longitude_rad = T(0);
  T azimuth_rad = T(units::pi / 2);  ///< of the launch plane, clockwise from north
  bool earth_rotation = false;       ///< V(0) = w x R(0) with w = earth_rate_rad_s about z
};

/// Launch state at a site: R(0) on the sphere of radius R_e at latitude and
/// longitude; body x `elevation` above the local horizontal in the
/// vertical plane of the azimuth, body y = up x (the azimuth direction),
/// so that a positive pitch rate turns x down toward the horizontal as in
/// the memo, body z completing the set; V(0) = w x R(0) with the Earth's
/// rotation, else 0. The memo's frame (launch_state) is the site at
/// latitude 90 deg, longitude -90 deg, azimuth 90 deg: up z, "east" x,
/// "north" y.
template <typename T>
NavState<T> site_launch_state(const LaunchSite<T>& site, T elevation_rad, T earth_radius_m, T earth_rate_rad_s) {
  using std::cos;
  using std::sin;
  const T cl = cos(site.latitude_rad), sl = sin(site.latitude_rad);
  const T co = cos(site.longitude_rad), so = sin(site.longitude_rad);
  const Vector3<T> up(cl * co, cl * so, sl), east(-so, co, T(0)), north(-sl * co, -sl * so, cl);
  const Vector3<T> along = cos(site.azimuth_rad) * north + sin(site.azimuth_rad) * east;
  const Vector3<T> x = cos(elevation_rad) * along + sin(elevation_rad) * up;
  const Vector3<T> y = up.cross(along);
  NavState<T> s;
  s.C_ib.col(0) = x;
  s.C_ib.col(1) = y;
  s.C_ib.col(2) = x.cross(y);
  s.r_i = earth_radius_m * up;
  s.v_i = site.earth_rotation ? Vector3<T>(Vector3<T>(T(0), T(0), earth_rate_rad_s).cross(s.r_i)) : Vector3<T>::Zero();
  return s;
}

/// x + h dxdt, member by member: a stage of an explicit integrator.
template <typename T>
STRAPDOWN_INLINE NavState<T> advanced(const NavState<T>& x, T h, const NavState<T>& dxdt) {
  return {x.C_ib + h * dxdt.C_ib, x.r_i + h * dxdt.r_i, x.v_i + h * dxdt.v_i};
}

/// Time derivative of the navigation state given the body rates w_b, the
/// specific force f_b and the gravity g_i at R: C' = C[w] (eqs. 14, 16),
/// R'' = C a + g (eqs. 9, 10). C[w] is formed component by component, two
/// products each (column j of [w] is w x e_j), not as a product with the
/// skew matrix and its zeros. `x` and `dxdt` are NavState or the views of
/// layout::NavMap (members C_ib, r_i, v_i).
template <typename T, typename Nav, typename NavOut>
STRAPDOWN_INLINE void nominal_derivative(const Nav& x, const Vector3<T>& w_b, const Vector3<T>& f_b,
                                         const Vector3<T>& g_i, NavOut&& dxdt) {
  for (int i = 0; i < 3; ++i) {
    dxdt.C_ib(i, 0) = x.C_ib(i, 1) * w_b(2) - x.C_ib(i, 2) * w_b(1);
    dxdt.C_ib(i, 1) = x.C_ib(i, 2) * w_b(0) - x.C_ib(i, 0) * w_b(2);
    dxdt.C_ib(i, 2) = x.C_ib(i, 0) * w_b(1) - x.C_ib(i, 1) * w_b(0);
  }
  dxdt.r_i = x.v_i;
  dxdt.v_i.noalias() = x.C_ib * f_b;
  dxdt.v_i += g_i;
}

}  // namespace strapdown
