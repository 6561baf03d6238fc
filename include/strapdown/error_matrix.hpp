#pragma once
/// @file error_matrix.hpp
/// The error-matrix equations: linear variations of the navigation equations
/// about the nominal (eqs. 11, 12, 15; the memo's EDIRIX and EGRAV), for a
/// batch of sources laid out so that the compiler vectorises across them.

#include "strapdown/types.hpp"

#include <cstddef>

// The sources' arrays never overlap; tell the compiler so that it vectorises
// the loop over sources (GCC will not prove it for 18 streams by itself).
#if defined(__clang__)
#define STRAPDOWN_RESTRICT __restrict__
#define STRAPDOWN_IVDEP _Pragma("clang loop vectorize(assume_safety)")
#elif defined(__GNUC__)
#define STRAPDOWN_RESTRICT __restrict__
#define STRAPDOWN_IVDEP _Pragma("GCC ivdep")
#else
#define STRAPDOWN_RESTRICT
#define STRAPDOWN_IVDEP
#endif

namespace strapdown {

/// Linear errors of one source. The memo carries the 3x3 error matrix dC of
/// eq. 13; it always has the form dC = C [theta] (see error_derivative), so
/// the propagation carries the attitude-error angles theta and dC is
/// derived from them.
template <typename T>
struct ErrorState {
  Vector3<T> theta_b = Vector3<T>::Zero();  ///< attitude error, rad, body axes
  Matrix3<T> dC = Matrix3<T>::Zero();       ///< error matrix of eq. 13, C [theta]
  Vector3<T> dr_i = Vector3<T>::Zero();     ///< position error, m
  Vector3<T> dv_i = Vector3<T>::Zero();     ///< velocity error, m/s
};
using ErrorStated = ErrorState<double>;

/// The nominal at one instant, shared by every source's error equations.
template <typename T>
struct NominalPoint {
  Matrix3<T> C_ib;
  Vector3<T> u_r;  ///< R/|R|
  T mu_r3;         ///< mu/|R|^3, 1/s^2
  Vector3<T> w_b;  ///< true body rates, rad/s
  Vector3<T> f_b;  ///< true specific force, m/s^2
};

/// Components of one source's error state: theta (3), dR (3), dV (3).
constexpr std::size_t error_components = 9;

/// Time derivative of n sources' error states about the nominal point p.
///
/// Layout (structure of arrays): x[c * n + k] is component c of source k,
/// c = 0-2 theta, 3-5 dR, 6-8 dV; u[j * n + k] is source k's output error
/// on channel j, j = 0-2 dw_b, 3-5 df_b (SI). dx has the layout of x.
///
/// With dC = C [theta], eq. 15 gives
///   C [theta]' = C [w][theta] + C [theta'] = C [theta][w] + C [dw]
///   => [theta'] = [theta][w] - [w][theta] + [dw] = [theta x w + dw],
/// so dC keeps that form exactly when it starts in it (dC(0) = 0, eq. 26,
/// or C0 [phi] for an alignment error), and
///   theta' = theta x w + dw                             (eq. 15)
///   dA     = dC a + C da = C (theta x a + da)           (eq. 12)
///   dR''   = dA - mu/|R|^3 (dR - 3 (R.dR) R / |R|^2)    (eq. 11)
template <typename T>
void error_derivative(const NominalPoint<T>& p, const T* STRAPDOWN_RESTRICT u,
                      const T* STRAPDOWN_RESTRICT x, T* STRAPDOWN_RESTRICT dx, std::size_t n) {
  const T wx = p.w_b(0), wy = p.w_b(1), wz = p.w_b(2);
  const T fx = p.f_b(0), fy = p.f_b(1), fz = p.f_b(2);
  const T mu_r3 = p.mu_r3;
  const T ux = p.u_r(0), uy = p.u_r(1), uz = p.u_r(2);
  const Matrix3<T>& C = p.C_ib;
  const T c00 = C(0, 0), c01 = C(0, 1), c02 = C(0, 2);
  const T c10 = C(1, 0), c11 = C(1, 1), c12 = C(1, 2);
  const T c20 = C(2, 0), c21 = C(2, 1), c22 = C(2, 2);

  const T* tx = x;
  const T* ty = x + n;
  const T* tz = x + 2 * n;
  const T* rx = x + 3 * n;
  const T* ry = x + 4 * n;
  const T* rz = x + 5 * n;
  const T* vx = x + 6 * n;
  const T* vy = x + 7 * n;
  const T* vz = x + 8 * n;
  T* dtx = dx;
  T* dty = dx + n;
  T* dtz = dx + 2 * n;
  T* drx = dx + 3 * n;
  T* dry = dx + 4 * n;
  T* drz = dx + 5 * n;
  T* dvx = dx + 6 * n;
  T* dvy = dx + 7 * n;
  T* dvz = dx + 8 * n;

  STRAPDOWN_IVDEP
  for (std::size_t k = 0; k < n; ++k) {
    // eq. 15: theta' = theta x w + dw
    dtx[k] = ty[k] * wz - tz[k] * wy + u[k];
    dty[k] = tz[k] * wx - tx[k] * wz + u[n + k];
    dtz[k] = tx[k] * wy - ty[k] * wx + u[2 * n + k];
    // eq. 12, in body axes: theta x a + da
    const T qx = ty[k] * fz - tz[k] * fy + u[3 * n + k];
    const T qy = tz[k] * fx - tx[k] * fz + u[4 * n + k];
    const T qz = tx[k] * fy - ty[k] * fx + u[5 * n + k];
    // eq. 11
    const T s = T(3) * (ux * rx[k] + uy * ry[k] + uz * rz[k]);
    drx[k] = vx[k];
    dry[k] = vy[k];
    drz[k] = vz[k];
    dvx[k] = c00 * qx + c01 * qy + c02 * qz - mu_r3 * (rx[k] - s * ux);
    dvy[k] = c10 * qx + c11 * qy + c12 * qz - mu_r3 * (ry[k] - s * uy);
    dvz[k] = c20 * qx + c21 * qy + c22 * qz - mu_r3 * (rz[k] - s * uz);
  }
}

}  // namespace strapdown
