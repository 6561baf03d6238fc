#pragma once
/// @file analysis/injection.hpp
/// The state at injection: the local vertical/horizontal/cross-track frame
/// (eqs. 28-29 generalised), the osculating orbit, and the linear change of
/// its elements caused by a position and velocity error.

#include "strapdown/nominal/navigation.hpp"
#include "strapdown/types.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace strapdown {

/// Local frame at a state: rows are u_v = R/|R| (vertical), u_h = u_c x u_v
/// (horizontal, downrange) and u_c = (R x V)/|R x V| (cross-track).
template <typename T>
Matrix3<T> local_frame(const Vector3<T>& r_i, const Vector3<T>& v_i) {
  const Vector3<T> u_v = r_i.normalized();
  const Vector3<T> u_c = r_i.cross(v_i).normalized();
  const Vector3<T> u_h = u_c.cross(u_v);
  Matrix3<T> L;
  L.row(0) = u_v.transpose();
  L.row(1) = u_h.transpose();
  L.row(2) = u_c.transpose();
  return L;
}

/// Osculating two-body elements of a state.
template <typename T>
struct Orbit {
  T semi_major_axis_m;
  Vector3<T> eccentricity_vector;
  Vector3<T> angular_momentum;  ///< h = R x V, m^2/s
};

template <typename T>
Orbit<T> orbit(const Vector3<T>& r_i, const Vector3<T>& v_i, T mu) {
  const T r = r_i.norm();
  const T v2 = v_i.squaredNorm();
  Orbit<T> o;
  o.semi_major_axis_m = T(1) / (T(2) / r - v2 / mu);
  o.eccentricity_vector = ((v2 - mu / r) * r_i - r_i.dot(v_i) * v_i) / mu;
  o.angular_momentum = r_i.cross(v_i);
  return o;
}

/// Linear change of the elements for errors (dR, dV): the differential of
/// `orbit` at (R, V).
template <typename T>
struct OrbitError {
  T da_m;           ///< semi-major axis change, signed
  T de;             ///< |d(eccentricity vector)|
  T dplane_rad;     ///< rotation of the orbit normal |d(h/|h|)|
};

/// The same as vectors, linear in (dR, dV): da, d(eccentricity vector) and
/// d(h/|h|).
template <typename T>
struct OrbitDifferential {
  T da_m;
  Vector3<T> de;
  Vector3<T> dn;
};

template <typename T>
OrbitDifferential<T> orbit_differential(const Vector3<T>& r_i, const Vector3<T>& v_i, const Vector3<T>& dr_i,
                                        const Vector3<T>& dv_i, T mu) {
  const T r = r_i.norm();
  const T v2 = v_i.squaredNorm();
  const T a = T(1) / (T(2) / r - v2 / mu);
  const T dr_scalar = r_i.dot(dr_i) / r;  // d|R|
  const T dv2 = T(2) * v_i.dot(dv_i);
  OrbitDifferential<T> d;
  // a = (2/r - v^2/mu)^-1  =>  da = a^2 (2 dr/r^2 + dv2/mu)
  d.da_m = a * a * (T(2) * dr_scalar / (r * r) + dv2 / mu);
  // mu e = (v^2 - mu/r) R - (R.V) V
  d.de = ((dv2 + mu * dr_scalar / (r * r)) * r_i + (v2 - mu / r) * dr_i -
          (dr_i.dot(v_i) + r_i.dot(dv_i)) * v_i - r_i.dot(v_i) * dv_i) / mu;
  const Vector3<T> h = r_i.cross(v_i);
  const Vector3<T> dh = dr_i.cross(v_i) + r_i.cross(dv_i);
  const T hn = h.norm();
  d.dn = dh / hn - h * (h.dot(dh) / (hn * hn * hn));
  return d;
}

template <typename T>
OrbitError<T> orbit_error(const Vector3<T>& r_i, const Vector3<T>& v_i, const Vector3<T>& dr_i,
                          const Vector3<T>& dv_i, T mu) {
  const OrbitDifferential<T> d = orbit_differential(r_i, v_i, dr_i, dv_i, mu);
  return {d.da_m, d.de.norm(), d.dn.norm()};
}

/// An orbit is equatorial below this inclination: its node is undefined.
constexpr double equatorial_inclination_rad = 1e-6 * units::rad_per_deg;

/// The orbit's node frame at a state: h the unit orbit normal, n toward
/// the ascending node (z x h normalised; the inertial x axis when the orbit
/// is equatorial) and m = h x n, the in-plane axis 90 deg ahead of n.
template <typename T>
struct NodeFrame {
  Vector3<T> h, n, m;
  Vector3<T> node;  ///< z x h, of length sin(i)
  T inclination_rad;
  bool equatorial;
};

template <typename T>
NodeFrame<T> node_frame(const Vector3<T>& r_i, const Vector3<T>& v_i) {
  using std::acos;
  NodeFrame<T> f;
  f.h = r_i.cross(v_i).normalized();
  f.node = Vector3<T>::UnitZ().cross(f.h);
  f.inclination_rad = acos(std::min(T(1), std::max(T(-1), f.h(2))));
  f.equatorial = f.inclination_rad < T(equatorial_inclination_rad) ||
                 f.inclination_rad > T(units::pi) - T(equatorial_inclination_rad);
  f.n = f.equatorial ? Vector3<T>(Vector3<T>::UnitX()) : Vector3<T>(f.node.normalized());
  f.m = f.h.cross(f.n);
  return f;
}

/// The elements of `--table orbit`, in its column order: semi-major axis,
/// the non-singular eccentricity components ex = e cos(omega), ey = e
/// sin(omega) (e projected on n and m of the node frame), inclination,
/// right ascension of the ascending node (NaN when equatorial), argument
/// of latitude u = omega + nu, perigee and apogee altitude. SI: m, -, -,
/// rad, rad, rad, m, m.
constexpr int element_count = 8;
template <typename T>
using Elements = Eigen::Matrix<T, element_count, 1>;

namespace detail {
template <typename T>
T wrap_angle(T a) {
  return a < T(0) ? a + T(2 * units::pi) : a;
}
}  // namespace detail

template <typename T>
Elements<T> orbit_elements(const Vector3<T>& r_i, const Vector3<T>& v_i, T mu, T earth_radius_m) {
  using std::atan2;
  const Orbit<T> o = orbit(r_i, v_i, mu);
  const NodeFrame<T> f = node_frame(r_i, v_i);
  const Vector3<T> rh = r_i.normalized();
  const T e = o.eccentricity_vector.norm();
  Elements<T> x;
  x << o.semi_major_axis_m, o.eccentricity_vector.dot(f.n), o.eccentricity_vector.dot(f.m), f.inclination_rad,
      f.equatorial ? std::numeric_limits<T>::quiet_NaN() : detail::wrap_angle(atan2(f.node(1), f.node(0))),
      detail::wrap_angle(atan2(rh.dot(f.m), rh.dot(f.n))), o.semi_major_axis_m * (T(1) - e) - earth_radius_m,
      o.semi_major_axis_m * (T(1) + e) - earth_radius_m;
  return x;
}

/// The linear change of orbit_elements for errors (dR, dV): the
/// differential of each element (inclination and node NaN when the orbit
/// is equatorial, where they are not differentiable; dplane is the tilt
/// there). dperigee and dapogee use d|e| = (ex dex + ey dey)/e: valid while
/// e is well above the errors' de, NaN for e = 0.
template <typename T>
Elements<T> element_differential(const Vector3<T>& r_i, const Vector3<T>& v_i, const Vector3<T>& dr_i,
                                 const Vector3<T>& dv_i, T mu) {
  const OrbitDifferential<T> d = orbit_differential(r_i, v_i, dr_i, dv_i, mu);
  const Orbit<T> o = orbit(r_i, v_i, mu);
  const NodeFrame<T> f = node_frame(r_i, v_i);
  const T nan = std::numeric_limits<T>::quiet_NaN();
  const Vector3<T>& dh = d.dn;
  Vector3<T> dn = Vector3<T>::Zero();
  T di = nan, draan = nan;
  if (!f.equatorial) {
    const T s = f.node.norm();  // sin(i)
    const Vector3<T> dnode = Vector3<T>::UnitZ().cross(dh);
    dn = (dnode - f.n * f.n.dot(dnode)) / s;
    draan = (f.node(0) * dnode(1) - f.node(1) * dnode(0)) / (s * s);
    di = -dh(2) / s;  // i = acos(h_z)
  }
  const Vector3<T> dm = dh.cross(f.n) + f.h.cross(dn);
  const Vector3<T>& ev = o.eccentricity_vector;
  const T ex = ev.dot(f.n), ey = ev.dot(f.m), e = ev.norm();
  const T dex = d.de.dot(f.n) + ev.dot(dn), dey = d.de.dot(f.m) + ev.dot(dm);
  const T r = r_i.norm();
  const Vector3<T> rh = r_i / r;
  const Vector3<T> drh = (dr_i - rh * rh.dot(dr_i)) / r;
  const T p = rh.dot(f.n), q = rh.dot(f.m);
  const T du = (p * (drh.dot(f.m) + rh.dot(dm)) - q * (drh.dot(f.n) + rh.dot(dn))) / (p * p + q * q);
  const T de = (ex * dex + ey * dey) / e;
  const T a = o.semi_major_axis_m;
  Elements<T> x;
  x << d.da_m, dex, dey, di, draan, du, d.da_m * (T(1) - e) - a * de, d.da_m * (T(1) + e) + a * de;
  return x;
}

/// The element differential as a matrix on (dR, dV): column k is the
/// change for a unit error in component k (dRx, dRy, dRz, dVx, dVy, dVz).
template <typename T>
Eigen::Matrix<T, element_count, 6> element_jacobian(const Vector3<T>& r_i, const Vector3<T>& v_i, T mu) {
  Eigen::Matrix<T, element_count, 6> J;
  for (int k = 0; k < 6; ++k) {
    Vector3<T> dr = Vector3<T>::Zero(), dv = Vector3<T>::Zero();
    (k < 3 ? dr : dv)(k % 3) = T(1);
    J.col(k) = element_differential(r_i, v_i, dr, dv, mu);
  }
  return J;
}

/// The nominal injection conditions (docs/csv.md, `--table injection`).
template <typename T>
struct InjectionSummary {
  T time_s;
  T altitude_m;
  T speed_m_s;
  T horizontal_velocity_m_s;
  T vertical_velocity_m_s;
  T flight_path_angle_rad;
  T eccentricity;
  T semi_major_axis_m;
  T range_angle_rad;  ///< angle between R(0) and R at injection
  T range_m;          ///< R_e times the range angle
  T inclination_rad;  ///< of the orbit normal R x V to the inertial z axis
  T raan_rad;         ///< right ascension of the ascending node from x; NaN for an equatorial orbit
  T argument_of_latitude_rad;  ///< from the ascending node (from x when equatorial) to R, in [0, 2 pi)
  T perigee_altitude_m;        ///< a (1 - e) - R_e
  T apogee_altitude_m;         ///< a (1 + e) - R_e
};

template <typename T>
InjectionSummary<T> summarize_injection(const NavState<T>& launch, const NavState<T>& x, T time_s,
                                        T mu, T earth_radius_m) {
  using std::acos;
  using std::atan2;
  const Matrix3<T> L = local_frame(x.r_i, x.v_i);
  const Vector3<T> v_local = L * x.v_i;
  const Orbit<T> o = orbit(x.r_i, x.v_i, mu);
  InjectionSummary<T> s;
  s.time_s = time_s;
  s.altitude_m = x.r_i.norm() - earth_radius_m;
  s.speed_m_s = x.v_i.norm();
  s.vertical_velocity_m_s = v_local(0);
  s.horizontal_velocity_m_s = v_local(1);
  s.flight_path_angle_rad = atan2(v_local(0), v_local(1));
  s.eccentricity = o.eccentricity_vector.norm();
  s.semi_major_axis_m = o.semi_major_axis_m;
  const T c = launch.r_i.normalized().dot(x.r_i.normalized());
  s.range_angle_rad = acos(std::min(T(1), std::max(T(-1), c)));
  s.range_m = earth_radius_m * s.range_angle_rad;
  const Elements<T> el = orbit_elements(x.r_i, x.v_i, mu, earth_radius_m);
  s.inclination_rad = el(3);
  s.raan_rad = el(4);
  s.argument_of_latitude_rad = el(5);
  s.perigee_altitude_m = el(6);
  s.apogee_altitude_m = el(7);
  return s;
}

}  // namespace strapdown
