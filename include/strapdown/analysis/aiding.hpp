#pragma once
/// @file analysis/aiding.hpp
/// Aiding sensors (the config's `aiding:`, docs/config.md): GNSS position
/// (and velocity) and a star tracker's attitude, each on its own schedule,
/// and the deterministic instrument terms that a filter would estimate.
/// What is read and checked here; the aided covariance filter that uses
/// it is analysis/aided.hpp, the Monte Carlo's filter in the loop
/// analysis/monte_carlo.hpp.

#include "strapdown/instruments/instrument_errors.hpp"
#include "strapdown/types.hpp"

#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

namespace strapdown {

/// When an aiding sensor measures: at t = k interval_s (k >= 1) inside one
/// of the windows, the windows' ends included; no windows: the whole flight.
struct MeasurementSchedule {
  double interval_s = 1.0;
  std::vector<std::array<double, 2>> windows;  ///< [begin, end] in s, increasing and disjoint

  /// The measurement times in [t0, tf] (a time within 1e-9 of a step of
  /// interval_s of an end counts as on it).
  std::vector<double> times(double t0, double tf) const {
    std::vector<double> out;
    const double tol = 1e-9 * interval_s;
    const auto inside = [&](double t) {
      if (windows.empty()) return true;
      for (const auto& w : windows)
        if (t >= w[0] - tol && t <= w[1] + tol) return true;
      return false;
    };
    for (double k = std::max(1.0, std::ceil((t0 - tol) / interval_s));; k += 1.0) {
      const double t = k * interval_s;
      if (t > tf + tol) break;
      if (inside(t)) out.push_back(t);
    }
    return out;
  }
};

/// GNSS: the navigation error's dR (and dV) measured on every inertial axis.
struct GnssAiding {
  double position_sigma_m = 0;    ///< 1 sigma per axis
  double velocity_sigma_m_s = 0;  ///< 1 sigma per axis; 0: position only
  MeasurementSchedule schedule;
};

/// A star tracker: the attitude error about the body axes.
struct StarTrackerAiding {
  Vector3d sigma_rad = Vector3d::Zero();  ///< 1 sigma about body x, y, z
  MeasurementSchedule schedule;
};

/// Everything `aiding:` gives.
struct Aiding {
  std::optional<GnssAiding> gnss;
  std::optional<StarTrackerAiding> star_tracker;
  /// The deterministic terms carried as filter states (the others are
  /// considered).
  std::vector<Coefficient> estimate;
  int line = 0;  ///< where `aiding:` is (0: none)
  int column = 0;

  bool any() const { return gnss || star_tracker; }
};

/// The `aiding` argument of an analysis (budget.hpp, breakdown.hpp) whose
/// caller gives none: no sensor, known when the program is compiled, so
/// that a program that never aids compiles none of the aided filter
/// (aided.hpp's templates; docs/speed.md has what it saves). The same
/// results as an empty Aiding.
struct NoAiding {
  static constexpr bool any() { return false; }
};

/// Whether an analysis's `aiding` argument of type A (Aiding or NoAiding)
/// can carry a sensor: its aided branch is compiled only then.
template <typename A>
inline constexpr bool may_aid_v = std::is_same_v<A, Aiding>;

template <typename A>
constexpr void check_aiding_type() {
  static_assert(std::is_same_v<A, Aiding> || std::is_same_v<A, NoAiding>, "aiding is an Aiding (or none: NoAiding)");
}

/// The name of a deterministic coefficient in `aiding.estimate`: its
/// budget row's `group.coefficient` (gyro.e0, accelerometer.bias,
/// alignment.misalignment, ...).
inline std::string estimate_name(Coefficient c) {
  return std::string(group_name(info(c).group)) + "." + info(c).name;
}

/// The coefficient `aiding.estimate` names: a budget row's
/// `group.coefficient`, or gyro.drift, gyro.g_drift and gyro.g2_drift for
/// e0, e1 and e2; none for anything else (random terms included).
inline std::optional<Coefficient> estimate_coefficient(const std::string& name) {
  const std::string alias = name == "gyro.drift"      ? "gyro.e0"
                            : name == "gyro.g_drift"  ? "gyro.e1"
                            : name == "gyro.g2_drift" ? "gyro.e2"
                                                      : name;
  for (Coefficient c : all_coefficients())
    if (!is_random(c) && estimate_name(c) == alias) return c;
  return std::nullopt;
}

}  // namespace strapdown
