#pragma once
/// @file instruments/random_terms.hpp
/// A package's random terms (angle and velocity random walk, bias
/// instability, rate random walk), one per configured axis: what the
/// linear covariance (analysis/covariance.hpp), the aided filter and the
/// nonlinear flights' noise (instruments/noise.hpp) read of a package.

#include "strapdown/instruments/instrument_errors.hpp"
#include "strapdown/types.hpp"

#include <cstddef>
#include <vector>

namespace strapdown {

/// One random term on one axis and the injection covariance it causes.
template <typename T>
struct RandomTerm {
  Coefficient coefficient = Coefficient::arw;
  int axis = 0;
  T value = T(0);  ///< SI: the PSD root, or sigma for a Gauss-Markov term
  T tau_s = T(0);  ///< Gauss-Markov correlation time
  Matrix6<T> covariance = Matrix6<T>::Zero();  ///< of (dR, dV) at injection, inertial axes, SI
};

/// The configured random terms, one per non-zero axis, in budget order.
template <typename T>
std::vector<RandomTerm<T>> random_terms(const InstrumentErrors<T>& errors) {
  std::vector<RandomTerm<T>> out;
  for (Coefficient c : all_coefficients()) {
    if (!is_random(c)) continue;
    for (int axis = 0; axis < 3; ++axis)
      if (errors[c](axis) != T(0)) {
        RandomTerm<T> t;
        t.coefficient = c;
        t.axis = axis;
        t.value = errors[c](axis);
        t.tau_s = errors.tau(c)(axis);
        out.push_back(t);
      }
  }
  return out;
}

/// Whether two packages have the same random terms (values and times).
template <typename T>
bool same_random_terms(const InstrumentErrors<T>& a, const InstrumentErrors<T>& b) {
  const std::vector<RandomTerm<T>> x = random_terms(a), y = random_terms(b);
  if (x.size() != y.size()) return false;
  for (std::size_t i = 0; i < x.size(); ++i)
    if (x[i].coefficient != y[i].coefficient || x[i].axis != y[i].axis || x[i].value != y[i].value ||
        x[i].tau_s != y[i].tau_s)
      return false;
  return true;
}

}  // namespace strapdown
