#pragma once
/// @file types.hpp
/// Fixed-size Eigen aliases, the skew matrix of eq. 16, physical constants and
/// unit conversions. Everything inside the library is SI and radians.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>

/// For the few small functions on the nominal's critical path inside the RK4
/// step, where a call would pass its result through memory.
#if defined(__GNUC__) || defined(__clang__)
#define STRAPDOWN_INLINE inline __attribute__((always_inline))
#else
#define STRAPDOWN_INLINE inline
#endif

namespace strapdown {

template <typename T>
using Vector3 = Eigen::Matrix<T, 3, 1>;
template <typename T>
using Matrix3 = Eigen::Matrix<T, 3, 3>;

template <typename T>
using Vector6 = Eigen::Matrix<T, 6, 1>;  ///< a position-velocity pair (dR, dV)
template <typename T>
using Matrix6 = Eigen::Matrix<T, 6, 6>;  ///< its covariance or transition matrix

using Vector3d = Vector3<double>;
using Matrix3d = Matrix3<double>;

/// The skew (cross-product) matrix [w] of eq. 16: skew(w) * v == w.cross(v).
template <typename Derived>
STRAPDOWN_INLINE Matrix3<typename Derived::Scalar> skew(const Eigen::MatrixBase<Derived>& w) {
  using T = typename Derived::Scalar;
  Matrix3<T> s;
  s << T(0), -w(2), w(1),
       w(2), T(0), -w(0),
       -w(1), w(0), T(0);
  return s;
}

/// Physical constants of the Earth (config section `constants`, docs/model.md).
template <typename T>
struct Constants {
  T mu_m3_s2 = T(3.986004418e14);   ///< gravitational parameter
  T earth_radius_m = T(6378137.0);  ///< launch-site radius R_e, also J2's reference radius
  T g0_m_s2 = T(9.80665);           ///< standard gravity, also the unit "g"
  T j2 = T(1.08262668e-3);          ///< the J2 zonal coefficient (used with GravityModel::j2)
  T earth_rate_rad_s = T(7.292115e-5);  ///< the Earth's rotation about z (used with LaunchSite::earth_rotation)
};
using Constantsd = Constants<double>;

namespace units {
constexpr double pi = 3.14159265358979323846;
constexpr double rad_per_deg = pi / 180.0;
constexpr double deg_per_rad = 180.0 / pi;
/// 1 deg/h in rad/s.
constexpr double rad_s_per_deg_h = rad_per_deg / 3600.0;
}  // namespace units

}  // namespace strapdown
