#pragma once
/// @file pack.hpp
/// N doubles (or floats) side by side, one independent computation in
/// each lane, with the arithmetic of its scalar: the Monte Carlo flies N
/// samples at once in them. Every operation is elementwise and IEEE (+, -, *, /, sqrt), so a
/// lane's result depends on nothing but its own inputs: the same sample
/// gives the same bits in any lane, and code templated on its scalar gives
/// the same bits for T = double and for each lane of T = Pack<N> (the same
/// operations in the same order; the compiler's fused multiply-adds are
/// formed from the same expressions in both).

#include <Eigen/Core>

#include <cmath>

namespace strapdown {

template <int N, typename S = double>
struct Pack {
  using Scalar = S;
  using Array = Eigen::Array<S, N, 1>;
  static constexpr int size = N;
  Array a;

  Pack() = default;
  /// Broadcasts x to every lane.
  Pack(S x) : a(Array::Constant(x)) {}  // NOLINT: implicit, as a scalar converts
  explicit Pack(const Array& x) : a(x) {}

  S& operator[](int lane) { return a[lane]; }
  S operator[](int lane) const { return a[lane]; }

  Pack& operator+=(const Pack& y) { a += y.a; return *this; }
  Pack& operator-=(const Pack& y) { a -= y.a; return *this; }
  Pack& operator*=(const Pack& y) { a *= y.a; return *this; }

  friend Pack operator+(const Pack& x, const Pack& y) { return Pack(Array(x.a + y.a)); }
  friend Pack operator-(const Pack& x, const Pack& y) { return Pack(Array(x.a - y.a)); }
  friend Pack operator*(const Pack& x, const Pack& y) { return Pack(Array(x.a * y.a)); }
  friend Pack operator/(const Pack& x, const Pack& y) { return Pack(Array(x.a / y.a)); }
  friend Pack operator-(const Pack& x) { return Pack(Array(-x.a)); }
  friend Pack sqrt(const Pack& x) { return Pack(Array(x.a.sqrt())); }
  /// Whether every lane is finite.
  friend bool all_finite(const Pack& x) { return x.a.allFinite(); }
};

/// Lane `l` of x: x itself for a double or a float (one lane).
inline double& lane(double& x, int) { return x; }
inline double lane(const double& x, int) { return x; }
inline float& lane(float& x, int) { return x; }
inline float lane(const float& x, int) { return x; }
template <int N, typename S>
S& lane(Pack<N, S>& x, int l) { return x[l]; }
template <int N, typename S>
S lane(const Pack<N, S>& x, int l) { return x[l]; }

inline bool all_finite(double x) { return std::isfinite(x); }

/// How many lanes a scalar type has.
template <typename T>
constexpr int lanes_of = 1;
template <int N, typename S>
constexpr int lanes_of<Pack<N, S>> = N;

/// The scalar of a lane of T.
template <typename T>
struct scalar_of {
  using type = T;
};
template <int N, typename S>
struct scalar_of<Pack<N, S>> {
  using type = S;
};
template <typename T>
using scalar_of_t = typename scalar_of<T>::type;

/// Every lane of x converted to the scalar of To (a Pack of as many lanes).
template <typename To, int N, typename S>
To convert_lanes(const Pack<N, S>& x) {
  return To(typename To::Array(x.a.template cast<typename To::Scalar>()));
}

}  // namespace strapdown
