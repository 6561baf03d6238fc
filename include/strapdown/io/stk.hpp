#pragma once
/// @file io/stk.hpp
/// STK's own ephemeris (.e) and attitude (.a) files, as the vendor's
/// documentation describes them ("Ephemeris File Format (*.e)", "Attitude
/// File Format (*.a)"): a version line `stk.v.N.M`, a `BEGIN Ephemeris` (or
/// `BEGIN Attitude`) block of `Keyword value` lines, a data format keyword
/// and its lines of numbers, `END Ephemeris`. Lines starting with `#` are
/// comments. Times count in seconds from ScenarioEpoch.
///
/// Read: EphemerisTimePos (velocities then derived), EphemerisTimePosVel,
/// EphemerisTimePosVelAcc; DistanceUnit Meters (the default) or Kilometers;
/// CentralBody Earth; CoordinateSystem J2000, ICRF or Inertial;
/// SegmentBoundaryTimes (each interior boundary a repeated time in the
/// data). AttitudeTimeQuaternions (q1 q2 q3 q4, q4 the scalar),
/// AttitudeTimeQuatScalarFirst, AttitudeTimeEulerAngles with Sequence;
/// CoordinateAxes J2000, ICRF or Inertial. STK's attitude is "a
/// transformation from the reference coordinate frame to the vehicle body
/// frame", the CCSDS A2B of io/attitude_formats.hpp.

#include "strapdown/io/ccsds.hpp"

#include <optional>
#include <string>
#include <vector>

namespace strapdown::io {

/// Parses an STK ephemeris (.e); `name` is used in messages. Without
/// velocities (EphemerisTimePos) they are the derivative of the
/// polynomial through the five nearest positions between boundaries.
/// @param velocity_derived set to whether they were, when given
/// @throws ConfigError at the line of the first problem (an unknown
/// keyword, unit, central body or frame; a malformed date or number)
OrbitEphemeris parse_stk_ephemeris(const std::string& text, const std::string& name, bool* velocity_derived = nullptr);

/// Parses an STK attitude file (.a); `name` is used in messages.
/// @throws ConfigError at the line of the first problem, as
/// parse_stk_ephemeris's, and a quaternion whose norm is off 1
AttitudeEphemeris parse_stk_attitude(const std::string& text, const std::string& name);

}  // namespace strapdown::io
