#pragma once
/// @file pack.hpp
/// N doubles side by side, one independent computation in each lane, with
/// the arithmetic of a double: the Monte Carlo flies N samples at once in
/// them. Every operation is elementwise and IEEE (+, -, *, /, sqrt), so a
/// lane's result depends on nothing but its own inputs: the same sample
/// gives the same bits in any lane, and code templated on its scalar gives
/// the same bits for T = double and for each lane of T = Pack<N> (the same
/// operations in the same order; the compiler's fused multiply-adds are
/// formed from the same expressions in both).

#include <Eigen/Core>

#include <cmath>

namespace strapdown {

template <int N>
struct Pack {
  using Array = Eigen::Array<double, N, 1>;
  static constexpr int size = N;
  Array a;

  Pack() = default;
  /// Broadcasts x to every lane.
  Pack(double x) : a(Array::Constant(x)) {}  // NOLINT: implicit, as a double converts
  explicit Pack(const Array& x) : a(x) {}

  double& operator[](int lane) { return a[lane]; }
  double operator[](int lane) const { return a[lane]; }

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

/// Lane `l` of x: x itself for a double (one lane).
inline double& lane(double& x, int) { return x; }
inline double lane(const double& x, int) { return x; }
template <int N>
double& lane(Pack<N>& x, int l) { return x[l]; }
template <int N>
double lane(const Pack<N>& x, int l) { return x[l]; }

inline bool all_finite(double x) { return std::isfinite(x); }

/// How many lanes a scalar type has.
template <typename T>
constexpr int lanes_of = 1;
template <int N>
constexpr int lanes_of<Pack<N>> = N;

}  // namespace strapdown
