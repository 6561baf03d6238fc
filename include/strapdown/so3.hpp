#pragma once
/// @file so3.hpp
/// Rotation maths on SO(3): the exponential of a rotation vector, the log
/// of a unit quaternion, and the inverse right Jacobian (the rate of a
/// rotation vector from a body rate).

#include "strapdown/types.hpp"

#include <Eigen/Geometry>

#include <cmath>

namespace strapdown {

namespace so3 {
/// Exp([theta]): the rotation by |theta| about theta (Rodrigues).
template <typename T>
STRAPDOWN_INLINE Matrix3<T> exp(const Vector3<T>& theta) {
  const T a2 = theta.squaredNorm();
  T s, c;  // sin(a)/a, (1 - cos(a))/a^2
  if (a2 < T(1e-8)) {
    s = T(1) - a2 / T(6);
    c = T(0.5) - a2 / T(24);
  } else {
    const T a = std::sqrt(a2);
    s = std::sin(a) / a;
    c = (T(1) - std::cos(a)) / a2;
  }
  // [theta]^2 = theta theta^T - |theta|^2 I: no matrix product.
  Matrix3<T> R = s * skew(theta);
  R.noalias() += c * (theta * theta.transpose());
  R.diagonal().array() += T(1) - c * a2;
  return R;
}

/// Log of a unit quaternion as a rotation vector (the shorter way round).
template <typename T>
Vector3<T> log(Eigen::Quaternion<T> q) {
  if (q.w() < T(0)) q.coeffs() = -q.coeffs();
  const Vector3<T> v = q.vec();
  const T n = v.norm();
  if (n < T(1e-12)) return T(2) * v / q.w();
  return (T(2) * std::atan2(n, q.w()) / n) * v;
}

/// Jr^-1(theta) w: the rate of the rotation vector theta whose rotation
/// C0 Exp(theta) turns at body rate w.
template <typename T>
Vector3<T> inverse_right_jacobian_times(const Vector3<T>& theta, const Vector3<T>& w) {
  const T a2 = theta.squaredNorm();
  T k;
  if (a2 < T(1e-6)) {
    k = T(1) / T(12) + a2 / T(720);
  } else {
    const T a = std::sqrt(a2);
    k = T(1) / a2 - (T(1) + std::cos(a)) / (T(2) * a * std::sin(a));
  }
  const Vector3<T> tw = theta.cross(w);
  return w + T(0.5) * tw + k * theta.cross(tw);
}
}  // namespace so3

}  // namespace strapdown
