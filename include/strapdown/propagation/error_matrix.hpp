#pragma once
/// @file propagation/error_matrix.hpp
/// The error-matrix equations: linear variations of the navigation equations
/// about the nominal (eqs. 11, 12, 15; the memo's EDIRIX and EGRAV), for a
/// batch of sources laid out so that the compiler vectorises across them.

#include "strapdown/instruments/sources.hpp"
#include "strapdown/types.hpp"

#include <array>
#include <cstddef>
#include <vector>

// A block's state, inputs and output never overlap; tell the compiler so
// that it vectorises the loop over a block's lanes.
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
/// eq. 13; it always has the form dC = C [theta] (see error_rates), so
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
  Matrix3<T> G_i;  ///< gravity gradient dg/dR (gravity.hpp), 1/s^2
  Vector3<T> w_b;  ///< true body rates, rad/s
  Vector3<T> f_b;  ///< true specific force, m/s^2
};

/// Components of one source's error state: theta (3), dR (3), dV (3).
constexpr std::size_t error_components = 9;

/// Eqs. 11, 12, 15 for one source about the nominal point p: e = (theta,
/// dR, dV); writes de = e'. u is the source's output error on its own
/// instrument triad (SI): the gyro rates dw_b when Attitude, else the
/// specific force df_b.
///
/// With dC = C [theta], eq. 15 gives
///   C [theta]' = C [w][theta] + C [theta'] = C [theta][w] + C [dw]
///   => [theta'] = [theta][w] - [w][theta] + [dw] = [theta x w + dw],
/// so dC keeps that form exactly when it starts in it (dC(0) = 0, eq. 26,
/// or C0 [phi] for an alignment error), and
///   theta' = theta x w + dw                             (eq. 15)
///   dA     = dC a + C da = C (theta x a + da)           (eq. 12)
///   dR''   = dA - mu/|R|^3 (dR - 3 (R.dR) R / |R|^2)    (eq. 11)
///          = dA + G dR, G the gravity gradient.
/// A gyro or alignment error has da = 0 (Attitude); an accelerometer error
/// has dw = 0 and theta(0) = 0, so theta stays 0 and dA = C da: its theta
/// is neither read nor written.
template <bool Attitude, typename T>
inline void error_rates(const NominalPoint<T>& p, const T (&u)[3], const T (&e)[error_components],
                        T (&de)[error_components]) {
  const Matrix3<T>& C = p.C_ib;
  const Matrix3<T>& G = p.G_i;
  T qx, qy, qz;  // theta x a + da, body axes (eq. 12)
  if constexpr (Attitude) {
    const T wx = p.w_b(0), wy = p.w_b(1), wz = p.w_b(2);
    const T fx = p.f_b(0), fy = p.f_b(1), fz = p.f_b(2);
    const T tx = e[0], ty = e[1], tz = e[2];
    // eq. 15: theta' = theta x w + dw
    de[0] = ty * wz - tz * wy + u[0];
    de[1] = tz * wx - tx * wz + u[1];
    de[2] = tx * wy - ty * wx + u[2];
    qx = ty * fz - tz * fy;
    qy = tz * fx - tx * fz;
    qz = tx * fy - ty * fx;
  } else {
    qx = u[0];
    qy = u[1];
    qz = u[2];
  }
  // eq. 11: dR'' = dA + G dR
  de[3] = e[6];
  de[4] = e[7];
  de[5] = e[8];
  de[6] = C(0, 0) * qx + C(0, 1) * qy + C(0, 2) * qz + G(0, 0) * e[3] + G(0, 1) * e[4] + G(0, 2) * e[5];
  de[7] = C(1, 0) * qx + C(1, 1) * qy + C(1, 2) * qz + G(1, 0) * e[3] + G(1, 1) * e[4] + G(1, 2) * e[5];
  de[8] = C(2, 0) * qx + C(2, 1) * qy + C(2, 2) * qz + G(2, 0) * e[3] + G(2, 1) * e[4] + G(2, 2) * e[5];
}

/// Numbers per block of error states.
constexpr std::size_t block_size = error_components * lane_width;

/// The sources' inputs inside one interval, by block. Lane j of a block
/// adds q = one + rate w_in + force f_in + force2 f_in^2 to axis i of its
/// instrument triad where out_i is 1 (0 on the other two), with
/// w_in = in . w_b and f_in = in . f_b the true rate and specific force
/// along the lane's input axis `in` (a unit vector; see BasisWeights).
/// Blocks [0, attitude_blocks) hold gyro and alignment errors, the rest
/// accelerometer errors (their theta stays 0).
template <typename T>
struct SourceInputs {
  /// Rows of a block, lane_width numbers each.
  enum Row : std::size_t { one = 0, rate, force, force2, in_x, in_y, in_z, out_x, out_y, out_z, rows };
  static constexpr std::size_t stride = rows * lane_width;
  std::size_t blocks = 0;
  std::size_t attitude_blocks = 0;
  std::vector<T> data;

  const T* block(std::size_t b) const { return data.data() + b * stride; }
  T* block(std::size_t b) { return data.data() + b * stride; }
};

namespace detail {
/// Lane j's input on its triad at the nominal point p; `in` is one block of
/// SourceInputs.
template <typename T>
STRAPDOWN_INLINE void lane_input(const T* STRAPDOWN_RESTRICT in, std::size_t j, const NominalPoint<T>& p, T (&u)[3]) {
  constexpr std::size_t W = lane_width;
  using R = typename SourceInputs<T>::Row;
  const T ix = in[R::in_x * W + j], iy = in[R::in_y * W + j], iz = in[R::in_z * W + j];
  const T w = ix * p.w_b(0) + iy * p.w_b(1) + iz * p.w_b(2);
  const T f = ix * p.f_b(0) + iy * p.f_b(1) + iz * p.f_b(2);
  const T q = in[R::one * W + j] + in[R::rate * W + j] * w + in[R::force * W + j] * f + in[R::force2 * W + j] * (f * f);
  for (std::size_t i = 0; i < 3; ++i) u[i] = in[(R::out_x + i) * W + j] * q;
}
}  // namespace detail

/// Time derivative of one block of error states about the nominal point p
/// (error_rates for each lane). x, dx: one block each; in: its inputs.
template <bool Attitude, typename T>
void error_derivative_block(const NominalPoint<T>& p, const T* STRAPDOWN_RESTRICT in,
                            const T* STRAPDOWN_RESTRICT x, T* STRAPDOWN_RESTRICT dx) {
  constexpr std::size_t W = lane_width, m = error_components;
  STRAPDOWN_IVDEP
  for (std::size_t j = 0; j < W; ++j) {
    T u[3], e[m], de[m];
    detail::lane_input(in, j, p, u);
    for (std::size_t c = 0; c < m; ++c) e[c] = x[c * W + j];
    error_rates<Attitude>(p, u, e, de);
    if constexpr (!Attitude)
      for (std::size_t c = 0; c < 3; ++c) de[c] = T(0);
    for (std::size_t c = 0; c < m; ++c) dx[c * W + j] = de[c];
  }
}

/// Time derivative of every block (layout above) about the nominal point p.
template <typename T>
void error_derivative(const NominalPoint<T>& p, const SourceInputs<T>& in, const T* x, T* dx) {
  for (std::size_t b = 0; b < in.blocks; ++b) {
    const std::size_t o = b * block_size;
    if (b < in.attitude_blocks) error_derivative_block<true>(p, in.block(b), x + o, dx + o);
    else error_derivative_block<false>(p, in.block(b), x + o, dx + o);
  }
}

/// The nominal at the four stages of one classical RK4 step from t to t + h
/// (at t, t + h/2, t + h/2, t + h), as the sources' equations see it.
template <typename T>
using Rk4Stages = std::array<NominalPoint<T>, 4>;

/// One classical RK4 step of one block, in place, given the nominal at the
/// step's stages: each lane takes its four stages in registers, the block's
/// lanes side by side in vectors.
template <bool Attitude, typename T>
void error_rk4_block(const Rk4Stages<T>& p, const T* STRAPDOWN_RESTRICT in, T* STRAPDOWN_RESTRICT x, T h) {
  constexpr std::size_t W = lane_width, m = error_components;
  constexpr std::size_t first = Attitude ? 0 : 3;  // an accelerometer error's theta stays 0
  const T h2 = h / T(2), h6 = h / T(6);
  STRAPDOWN_IVDEP
  for (std::size_t j = 0; j < W; ++j) {
    T x0[m], y[m], d[m], sum[m], u[3];
    for (std::size_t c = 0; c < m; ++c) x0[c] = y[c] = c < first ? T(0) : x[c * W + j];
    detail::lane_input(in, j, p[0], u);
    error_rates<Attitude>(p[0], u, x0, d);  // k1
    for (std::size_t c = first; c < m; ++c) {
      sum[c] = d[c];
      y[c] = x0[c] + h2 * d[c];
    }
    detail::lane_input(in, j, p[1], u);
    error_rates<Attitude>(p[1], u, y, d);  // k2
    for (std::size_t c = first; c < m; ++c) {
      sum[c] += T(2) * d[c];
      y[c] = x0[c] + h2 * d[c];
    }
    detail::lane_input(in, j, p[2], u);
    error_rates<Attitude>(p[2], u, y, d);  // k3
    for (std::size_t c = first; c < m; ++c) {
      sum[c] += T(2) * d[c];
      y[c] = x0[c] + h * d[c];
    }
    detail::lane_input(in, j, p[3], u);
    error_rates<Attitude>(p[3], u, y, d);  // k4
    for (std::size_t c = first; c < m; ++c) x[c * W + j] = x0[c] + h6 * (sum[c] + d[c]);
  }
}

/// One classical RK4 step of every block (layout above), in place, given
/// the nominal at the step's stages: the arithmetic of Rk4 on
/// error_derivative, summed in another order (a test holds the two to
/// 1e-12).
template <typename T>
void error_rk4_step(const Rk4Stages<T>& p, const SourceInputs<T>& in, T* x, T h) {
  for (std::size_t b = 0; b < in.blocks; ++b) {
    if (b < in.attitude_blocks) error_rk4_block<true>(p, in.block(b), x + b * block_size, h);
    else error_rk4_block<false>(p, in.block(b), x + b * block_size, h);
  }
}

}  // namespace strapdown
