#pragma once
/// @file nominal/gravity.hpp
/// The Earth's gravity and its gradient (the memo's NGRAV and EGRAV): the
/// point mass of eq. 9 and, optionally, the J2 zonal term. The gradient is
/// what eq. 11 applies to the position error.

#include "strapdown/types.hpp"

#include <cmath>

namespace strapdown {

/// Which field the nominal, the error equations and the nonlinear flight use.
enum class GravityModel {
  point_mass,  ///< -mu R/|R|^3 (the memo)
  j2,          ///< point mass plus the J2 term; the inertial z axis is the polar axis
};

/// Gravity at a point: the acceleration and its gradient.
template <typename T>
struct Gravity {
  Vector3<T> g_i;       ///< m/s^2
  Matrix3<T> gradient;  ///< dg/dR, 1/s^2
};

/// Point mass: g = -mu R/|R|^3, dg/dR = mu/|R|^3 (3 u u^T - I), u = R/|R|.
template <typename T>
STRAPDOWN_INLINE Gravity<T> point_mass_gravity(const Vector3<T>& r_i, T mu) {
  using std::sqrt;
  const T inv_r = T(1) / sqrt(r_i.squaredNorm());
  const T mu_r3 = (mu * inv_r) * (inv_r * inv_r);  // two multiplications deep, not three
  const Vector3<T> u = inv_r * r_i;
  const T k3 = T(3) * mu_r3;
  Gravity<T> g;
  g.g_i = -mu_r3 * r_i;
  // Element by element: as an Eigen expression GCC stops inlining it once
  // the gravity models share this function (docs/speed.md).
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) g.gradient(i, j) = k3 * (u(i) * u(j));
  for (int i = 0; i < 3; ++i) g.gradient(i, i) -= mu_r3;
  return g;
}

/// The J2 term alone, with z the polar axis. From the potential
/// U = -k (3 z^2/r^5 - 1/r^3), k = mu J2 Re^2 / 2 (Vallado, Fundamentals of
/// Astrodynamics, eq. 8-21), g = grad U:
///   g = -3k/r^5 [ (1 - 5 z^2/r^2) R + 2 z e_z ],
/// and its gradient, differentiating A_i = (1 - 5 z^2/r^2) R_i + 2 z d_iz:
///   dg_i/dR_j = -3k [ -5 R_j A_i / r^7 + dA_i/dR_j / r^5 ],
///   dA_i/dR_j = (1 - 5 z^2/r^2) d_ij + 2 d_iz d_jz - 10 R_i (z d_jz/r^2 - z^2 R_j/r^4).
template <typename T>
Gravity<T> j2_term(const Vector3<T>& r_i, T mu, T j2, T earth_radius_m) {
  const T r2 = r_i.squaredNorm();
  const T r = std::sqrt(r2);
  const T z = r_i(2);
  const T c = -T(1.5) * mu * j2 * earth_radius_m * earth_radius_m;  // -3k
  const T inv_r5 = T(1) / (r2 * r2 * r);
  const T s = T(1) - T(5) * z * z / r2;
  Vector3<T> A = s * r_i;
  A(2) += T(2) * z;
  Gravity<T> g;
  g.g_i = c * inv_r5 * A;
  Matrix3<T> dA = s * Matrix3<T>::Identity();
  dA(2, 2) += T(2);
  Vector3<T> dz2 = (-z * z / (r2 * r2)) * r_i;  // half the gradient of z^2/r^2
  dz2(2) += z / r2;
  dA -= T(10) * r_i * dz2.transpose();
  g.gradient = c * (inv_r5 * dA - (T(5) * inv_r5 / r2) * A * r_i.transpose());
  return g;
}

/// The field of `model` at R.
template <typename T>
STRAPDOWN_INLINE Gravity<T> gravity(GravityModel model, const Constants<T>& k, const Vector3<T>& r_i) {
  if (model == GravityModel::point_mass) return point_mass_gravity(r_i, k.mu_m3_s2);  // the memo's, on the hot path
  Gravity<T> g = point_mass_gravity(r_i, k.mu_m3_s2);
  const Gravity<T> j = j2_term(r_i, k.mu_m3_s2, k.j2, k.earth_radius_m);
  g.g_i += j.g_i;
  g.gradient += j.gradient;
  return g;
}

/// The acceleration alone, component by component, for any scalar with
/// +, -, *, / and sqrt (double, or Pack<N> for N flights side by side; the
/// Monte Carlo's): the expressions of point_mass_gravity and j2_term.
template <typename T, typename K>
STRAPDOWN_INLINE void gravity_acceleration(GravityModel model, const Constants<K>& k, const T* r, T* g) {
  using std::sqrt;
  const T r2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
  const T root = sqrt(r2);
  const T inv_r = T(1) / root;
  const T mu_r3 = (k.mu_m3_s2 * inv_r) * (inv_r * inv_r);
  for (int i = 0; i < 3; ++i) g[i] = -mu_r3 * r[i];
  if (model == GravityModel::point_mass) return;
  const K c = K(-1.5) * k.mu_m3_s2 * k.j2 * k.earth_radius_m * k.earth_radius_m;  // -3k
  const T z = r[2];
  const T c_r5 = c * (T(1) / (r2 * r2 * root));
  const T s = T(1) - T(5) * z * z / r2;
  for (int i = 0; i < 3; ++i) g[i] += c_r5 * (s * r[i]);
  g[2] += c_r5 * (T(2) * z);
}

inline const char* name(GravityModel m) { return m == GravityModel::j2 ? "j2" : "point_mass"; }

}  // namespace strapdown
