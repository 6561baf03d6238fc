#pragma once
/// @file io/ccsds.hpp
/// CCSDS Orbit and Attitude Ephemeris Messages (OEM 1.0 to 3.0, AEM 1.0 and
/// 2.0), KVN form, as a second way to bring a nominal trajectory (README,
/// "Your own trajectory"): the OEM gives position (km) and velocity (km/s),
/// optionally acceleration (km/s^2), about CENTER_NAME EARTH in REF_FRAME
/// EME2000, ICRF or GCRF; the AEM gives the attitude between that frame and
/// the body. Epochs are ISO dates (io/epoch.hpp); times count from the
/// OEM's first epoch. The two are merged on the union of their epochs (each
/// interpolated where the other has a sample) and f, w derived as for an
/// 11-column CSV. Compiled in strapdown::io: the KVN lexer (src/io/kvn.cpp),
/// the frames (ccsds_frames.cpp), the OEM (oem.cpp), the AEM and its
/// attitude types (aem.cpp), the merge (ephemeris_merge.cpp) and the
/// writers (ccsds_writer.cpp).

#include "strapdown/io/epoch.hpp"
#include "strapdown/io/trajectory_csv.hpp"
#include "strapdown/types.hpp"

#include <Eigen/Geometry>

#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace strapdown::io {

/// `s` in upper case (ASCII): CCSDS values compare without case.
std::string upper(std::string s);

/// The Earth-centred inertial frame a file names, as this project reads it:
/// EME2000 (J2000 is its older name), ICRF or GCRF, compared without case;
/// nullopt for any other frame. The three differ by the frame bias (about
/// 23 mas, 1.1e-7 rad, a constant rotation): the error equations see the
/// same dynamics in each (docs/model.md section 3).
std::optional<std::string> inertial_frame(const std::string& f);

/// What the inertial frames are, for messages.
constexpr const char* supported_frames = "EME2000 (or J2000), ICRF, GCRF: Earth-centred inertial";

/// Why `value` of `key` is not an inertial frame: Earth-fixed, of date, or
/// unknown; with what is supported.
std::string frame_refusal(const std::string& key, const std::string& value);

/// Whether a CENTER_NAME is the Earth (compared without case).
bool is_earth(const std::string& center);

/// Why a CENTER_NAME other than the Earth is refused.
std::string center_refusal(const std::string& value);

/// States read from an ephemeris (OEM, STK .e): each with its epoch and line.
struct OrbitEphemeris {
  std::vector<Epoch> epochs;
  std::vector<Vector3d> r_m, v_m_s;
  std::vector<std::optional<Vector3d>> a_m_s2;  ///< where the line gave one
  std::vector<int> lines;
  std::string frame, time_system;  ///< frame: as inertial_frame() names it
  int frame_line = 0;
};

/// Attitudes read from an attitude file (AEM, STK .a), as body to inertial
/// quaternions, with the body rate where the file gives one.
struct AttitudeEphemeris {
  std::vector<Epoch> epochs;
  std::vector<Eigen::Quaterniond> q_ib;
  std::vector<std::optional<Vector3d>> w_b;  ///< rad/s, body axes
  std::vector<int> lines, columns;  ///< of each epoch and of its first attitude cell
  std::string frame, time_system;
  int frame_line = 0, frame_column = 0;
};

/// Largest OEM or AEM accepted, bytes (as for a trajectory CSV).
constexpr std::size_t max_ccsds_bytes = max_trajectory_bytes;

/// Parses OEM text (versions 1.0, 2.0 and 3.0).
/// @param text the message (at most max_ccsds_bytes)
/// @param name what messages call it (the file's name)
/// @return the states in SI (m, m/s, m/s^2) with their epochs and lines
/// @throws ConfigError at the line and column of the first problem: a
/// missing or unknown key, a centre other than the Earth, a frame that is
/// not inertial, a segment's frame or time system unlike the others', a
/// malformed epoch or number
OrbitEphemeris parse_oem(const std::string& text, const std::string& name);

/// Parses AEM text (versions 1.0 and 2.0); `name` is used in messages.
/// Every attitude type but SPIN/NUTATION and SPIN/NUTATION_MOM is read
/// (io/attitude_formats.hpp has the conventions); rates are kept where the
/// standard defines them as the body's motion: quaternion derivatives,
/// Euler-angle derivatives (EULER_ANGLE/RATE of 1.0), angular velocities
/// (ANGVEL, in ANGVEL_FRAME or RATE_FRAME) and the spin rate. The rates of
/// 1.0's QUATERNION/RATE are not used: the standard does not say whether
/// they are body rates or Euler-angle rates (Orekit reads the latter), so
/// the body rate is derived from the quaternions instead.
/// @param text the message (at most max_ccsds_bytes)
/// @param name what messages call it
/// @return body to inertial quaternions, and the body rates where given
/// @throws ConfigError at the line and column of the first problem, as
/// parse_oem's, and an unsupported ATTITUDE_TYPE or a quaternion whose norm
/// is off 1
AttitudeEphemeris parse_aem(const std::string& text, const std::string& name);

/// An OEM and an AEM merged into trajectory samples (f and w left to be
/// derived) on the union of their epochs. Each file's values are taken at
/// its own samples and interpolated at the other's by a cubic through the
/// four nearest samples between its events: positions and velocities by
/// the Hermite polynomial through both (degree 7), attitudes (and given
/// rates) by cubics, the attitude as rotation vectors relative to the nearest
/// sample (exact for a constant-rate rotation). A time repeated in either
/// file is an event of the merged trajectory. `dvdt` holds the OEM's
/// accelerations at the samples where it gave them.
struct MergedEphemeris {
  TrajectoryFile file;  ///< has_outputs = false; lines are the OEM's (0 where it has no sample)
  std::vector<std::optional<Vector3d>> dvdt;  ///< the OEM's accelerations, where given
  std::vector<std::optional<Vector3d>> w_b;   ///< the AEM's body rates, where given
};

/// With `end_s` (injection, s from the orbit's first epoch; NaN: the last
/// sample), the two files need only cover the flight up to it: the one
/// that runs on is cut after its last sample within the other's span
/// (GMAT writes a day's orbit and a shorter attitude, say). Without it,
/// both must end together.
/// @throws ConfigError at the file whose samples cannot be flown (times
/// not increasing, quaternions not unit), or whose frame, time system or
/// span differs from the other's
MergedEphemeris merge_ephemerides(const OrbitEphemeris& oem_in, const std::string& oem_name,
                                  const AttitudeEphemeris& aem_in, const std::string& aem_name,
                                  double end_s = std::numeric_limits<double>::quiet_NaN());

/// Reads an OEM and an AEM and merges them (merge_ephemerides).
/// @throws ConfigError as read_text_file, parse_oem, parse_aem and
/// merge_ephemerides do
MergedEphemeris read_ephemerides(const std::string& oem_path, const std::string& aem_path);

/// Samples as an OEM (positions km, velocities km/s, EME2000, UTC), times
/// counted from `epoch`; a repeated time is written twice. With `dvdt` (one
/// per sample, m/s^2) each line also carries the acceleration.
std::string ccsds_oem(const std::vector<TrajectorySampled>& samples, const Epoch& epoch,
                      const std::vector<Vector3d>& dvdt = {}, const std::string& object = "STRAPDOWN NOMINAL");

/// Samples' attitudes as an AEM: from EME2000 to SC_BODY_1 (A2B), scalar
/// first, so each line's quaternion is q_ib itself (X_B = R(q)^T X_A).
std::string ccsds_aem(const std::vector<TrajectorySampled>& samples, const Epoch& epoch,
                      const std::string& object = "STRAPDOWN NOMINAL");

}  // namespace strapdown::io
