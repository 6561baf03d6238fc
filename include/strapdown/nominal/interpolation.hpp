#pragma once
/// @file nominal/interpolation.hpp
/// Polynomial interpolation on samples: Lagrange (power coefficients and
/// derivatives), cubic Hermite on [0, 1] with Horner's rule, the Hermite
/// polynomial through values and derivatives at n nodes, and the choice of
/// nodes about a sample. The sampled trajectory and the CCSDS readers
/// interpolate with these.

#include "strapdown/types.hpp"

#include <algorithm>
#include <array>
#include <cstddef>
#include <vector>

namespace strapdown::detail {

/// Power coefficients (in x) of the Lagrange polynomial through (x_j, y_j).
template <typename T, typename Y>
std::array<Y, 4> lagrange_coefficients(const std::vector<T>& x, const std::vector<Y>& y) {
  std::array<Y, 4> c;
  for (Y& v : c) v = Y::Zero();
  for (std::size_t j = 0; j < x.size(); ++j) {
    std::array<T, 4> p{T(1), T(0), T(0), T(0)};  // prod (x - x_m)/(x_j - x_m)
    for (std::size_t m = 0; m < x.size(); ++m) {
      if (m == j) continue;
      const T d = x[j] - x[m];
      for (std::size_t e = 3; e > 0; --e) p[e] = (p[e - 1] - x[m] * p[e]) / d;
      p[0] = -x[m] * p[0] / d;
    }
    for (std::size_t e = 0; e < 4; ++e) c[e] += p[e] * y[j];
  }
  return c;
}

/// Derivative at xa of the Lagrange polynomial through (x_j, y_j).
template <typename T, typename Y>
Y lagrange_derivative_at(const std::vector<T>& x, const std::vector<Y>& y, T xa) {
  Y out = Y::Zero();
  for (std::size_t m = 0; m < x.size(); ++m) {
    T dm = T(0);  // L_m'(xa)
    for (std::size_t l = 0; l < x.size(); ++l) {
      if (l == m) continue;
      T prod = T(1) / (x[m] - x[l]);
      for (std::size_t k = 0; k < x.size(); ++k)
        if (k != m && k != l) prod *= (xa - x[k]) / (x[m] - x[k]);
      dm += prod;
    }
    out += dm * y[m];
  }
  return out;
}

/// Derivative at x[at] of the Lagrange polynomial through (x_j, y_j).
template <typename T, typename Y>
Y lagrange_derivative(const std::vector<T>& x, const std::vector<Y>& y, std::size_t at) {
  return lagrange_derivative_at(x, y, x[at]);
}

/// Horner on power coefficients.
template <typename Y, typename T>
STRAPDOWN_INLINE Y horner(const std::array<Y, 4>& c, T s) {
  return c[0] + s * (c[1] + s * (c[2] + s * c[3]));
}

/// Cubic Hermite on [0, 1]: values p0, p1 and derivatives (in s) m0, m1.
template <typename Y>
std::array<Y, 4> hermite(const Y& p0, const Y& m0, const Y& p1, const Y& m1) {
  using S = typename Y::Scalar;
  return {p0, m0, Y(S(-3) * p0 - S(2) * m0 + S(3) * p1 - m1), Y(S(2) * p0 + m0 - S(2) * p1 + m1)};
}

/// Up to n nodes around [a, b] inside [lo, hi), as a window start.
inline std::size_t window(std::size_t a, std::size_t n, std::size_t lo, std::size_t hi) {
  const std::size_t count = std::min(n, hi - lo);
  std::size_t first = a >= lo + (n - 1) / 2 ? a - (n - 1) / 2 : lo;
  if (first + count > hi) first = hi - count;
  return std::max(first, lo);
}
/// Value and derivative at x of the Hermite polynomial (degree 2n - 1)
/// through the values p_j and derivatives dp_j at the n nodes t_j: Newton's
/// divided differences on the doubled nodes.
template <typename T>
std::array<Vector3<T>, 2> hermite_at(const std::vector<T>& t, const std::vector<Vector3<T>>& p,
                                     const std::vector<Vector3<T>>& dp, T x) {
  const std::size_t m = 2 * t.size();
  std::vector<T> z(m);
  std::vector<Vector3<T>> c(m);
  for (std::size_t k = 0; k < m; ++k) z[k] = t[k / 2] - x, c[k] = p[k / 2];
  for (std::size_t order = 1; order < m; ++order)
    for (std::size_t k = m - 1; k >= order; --k) {
      c[k] = order == 1 && k % 2 == 1 ? dp[k / 2] : Vector3<T>((c[k] - c[k - 1]) / (z[k] - z[k - order]));
      if (k == order) break;
    }
  // Horner on the Newton form, carrying the derivative; at x, x - z_k = -z_k.
  Vector3<T> p0 = c[m - 1], p1 = Vector3<T>::Zero();
  for (std::size_t k = m - 1; k-- > 0;) {
    p1 = p0 - z[k] * p1;
    p0 = c[k] - z[k] * p0;
  }
  return {p0, p1};
}

/// The (up to) `n` samples nearest j in the run [lo, hi), in order, leaving
/// j out when `skip`: the nodes of the fits about sample j.
inline std::vector<std::size_t> nearest(std::size_t j, std::size_t n, std::size_t lo, std::size_t hi, bool skip) {
  std::vector<std::size_t> out;
  std::size_t left = j, right = j + 1;
  if (!skip) out.push_back(j);
  while (out.size() < n && (left > lo || right < hi)) {
    // Alternate sides, nearer in index first, to keep the nodes centred.
    if (left > lo && (right >= hi || j - (left - 1) <= right - j)) out.push_back(--left);
    else out.push_back(right++);
  }
  std::sort(out.begin(), out.end());
  return out;
}
}  // namespace strapdown::detail
