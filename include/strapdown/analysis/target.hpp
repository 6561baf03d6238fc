#pragma once
/// @file analysis/target.hpp
/// What targeting is asked for (a config's `targeting:`): the orbit to
/// reach, the free parameters of the built-in vehicle's flight and how
/// each reads and writes a Mission, and the tolerances. The solver is in
/// analysis/targeting.hpp.

#include "strapdown/nominal/mission.hpp"
#include "strapdown/types.hpp"

#include <Eigen/Core>

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace strapdown {

/// The orbit to reach, SI: a circular one at an altitude (three
/// conditions: a, ex, ey), or a perigee and an apogee altitude (two);
/// optionally an inclination (one more).
struct TargetOrbit {
  std::optional<double> circular_altitude_m;
  std::optional<double> perigee_altitude_m;
  std::optional<double> apogee_altitude_m;
  std::optional<double> inclination_rad;

  std::size_t condition_count() const {
    return (circular_altitude_m ? 3 : 2) + (inclination_rad ? 1 : 0);
  }
};

/// At most this many conditions (a circular orbit and an inclination).
constexpr int max_conditions = 4;
using ConditionVector = Eigen::Matrix<double, max_conditions, 1>;

/// What a free parameter changes.
enum class FreeKind { burn_s, coast_s, roll_rate, pitch_rate, yaw_rate, azimuth, elevation };

/// One free parameter, named as the config and `--table targeting` name it
/// (`stages[3].burn_s`, `attitude_program[7].pitch_deg_s`,
/// `launch.azimuth_deg`).
struct FreeParameter {
  std::string name;
  FreeKind kind = FreeKind::burn_s;
  std::size_t index = 0;  ///< the stage, or the program segment (Mission::program's order)
};

/// The parameter's value in its output unit (s, deg/s or deg).
inline double free_value(const Missiond& m, const FreeParameter& p) {
  switch (p.kind) {
    case FreeKind::burn_s: return m.vehicle.stages.at(p.index).burn_s;
    case FreeKind::coast_s: return m.vehicle.stages.at(p.index).coast_s;
    case FreeKind::roll_rate: return m.program.segments.at(p.index).w_b(0) * units::deg_per_rad;
    case FreeKind::pitch_rate: return m.program.segments.at(p.index).w_b(1) * units::deg_per_rad;
    case FreeKind::yaw_rate: return m.program.segments.at(p.index).w_b(2) * units::deg_per_rad;
    case FreeKind::azimuth: return m.site.value().azimuth_rad * units::deg_per_rad;
    default: return m.elevation_rad * units::deg_per_rad;
  }
}

inline const char* free_unit(FreeKind k) {
  switch (k) {
    case FreeKind::burn_s:
    case FreeKind::coast_s: return "s";
    case FreeKind::roll_rate:
    case FreeKind::pitch_rate:
    case FreeKind::yaw_rate: return "deg/s";
    default: return "deg";
  }
}

inline void set_free_value(Missiond& m, const FreeParameter& p, double x) {
  switch (p.kind) {
    case FreeKind::burn_s: m.vehicle.stages.at(p.index).burn_s = x; break;
    case FreeKind::coast_s: m.vehicle.stages.at(p.index).coast_s = x; break;
    case FreeKind::roll_rate: m.program.segments.at(p.index).w_b(0) = x * units::rad_per_deg; break;
    case FreeKind::pitch_rate: m.program.segments.at(p.index).w_b(1) = x * units::rad_per_deg; break;
    case FreeKind::yaw_rate: m.program.segments.at(p.index).w_b(2) = x * units::rad_per_deg; break;
    case FreeKind::azimuth: m.site.value().azimuth_rad = x * units::rad_per_deg; break;
    default: m.elevation_rad = x * units::rad_per_deg; break;
  }
}

/// The settings of a `targeting:` section. The tolerances are on each
/// condition: tolerance_m on a, a ex and a ey (circular) or on the perigee
/// and apogee altitudes, tolerance_deg on the inclination.
struct Targeting {
  TargetOrbit orbit;
  std::vector<FreeParameter> free;
  double tolerance_m = 1.0;
  double tolerance_deg = 1e-7;
  int max_iterations = 30;
};

}  // namespace strapdown
