#pragma once
/// @file nominal/attitude_program.hpp
/// The piecewise-constant body-rate program (the memo's NRATE, Table 2),
/// on all three body axes.

#include "strapdown/types.hpp"

#include <vector>

namespace strapdown {

/// Body rates w_b (roll, pitch, yaw) in rad/s on [from_s, to_s).
template <typename T>
struct RateSegment {
  T from_s = T(0);
  T to_s = T(0);
  Vector3<T> w_b = Vector3<T>::Zero();
};

/// Segments must not overlap; a gap means zero rates. A positive pitch rate
/// lowers the nose toward downrange (C' = C[w], eq. 14).
template <typename T>
struct AttitudeProgram {
  std::vector<RateSegment<T>> segments;

  /// Body rates at time t. Callers pass a time strictly inside an integration
  /// interval, so the segment a step lies in is never ambiguous.
  Vector3<T> rates_at(T t) const {
    for (const RateSegment<T>& s : segments)
      if (t >= s.from_s && t < s.to_s) return s.w_b;
    return Vector3<T>::Zero();
  }
};
using AttitudeProgramd = AttitudeProgram<double>;

}  // namespace strapdown
