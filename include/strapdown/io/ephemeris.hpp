#pragma once
/// @file io/ephemeris.hpp
/// The way in for other tools' files: an ephemeris (positions and
/// velocities) and an attitude, each recognised from its content, not its
/// name, and merged into trajectory samples (f and w then derived).
///
/// Ephemerides: CCSDS OEM (KVN, versions 1.0 to 3.0, or XML), STK .e.
/// Attitudes: CCSDS AEM (KVN, 1.0 and 2.0, or XML), STK .a; or a rule instead of a file: a
/// constant attitude, or the velocity frame (x along V, y along R x V).

#include "strapdown/io/ccsds.hpp"
#include "strapdown/io/ccsds_xml.hpp"
#include "strapdown/io/stk.hpp"

#include <string>
#include <vector>

namespace strapdown::io {

/// What a file is, from its first significant line.
enum class FileFormat { oem, aem, oem_xml, aem_xml, stk_ephemeris, stk_attitude, unknown };

/// The format of a file's text, from its first significant line.
FileFormat detect_format(const std::string& text);

/// A format's name, for messages.
const char* format_name(FileFormat f);

/// An ephemeris read from a file, and how.
struct EphemerisFile {
  OrbitEphemeris orbit;
  FileFormat format = FileFormat::unknown;
  bool velocity_derived = false;  ///< the file gave positions only
};

/// Reads an ephemeris (OEM in KVN or XML, or STK .e, by content).
/// @throws ConfigError as the file's reader does, and for a file that is
/// none of these (naming what it looks like)
EphemerisFile read_ephemeris_file(const std::string& path);

/// Reads an attitude file (AEM in KVN or XML, or STK .a, by content).
/// @throws ConfigError as the file's reader does, and for a file that is
/// none of these
AttitudeEphemeris read_attitude_file(const std::string& path);

/// An attitude on the ephemeris's own epochs, by a rule: `constant` (body
/// to inertial, unit) or, without it, the velocity frame: body x along V,
/// y along R x V, z = x y completing the right-handed set.
/// @param name the ephemeris's file, for messages
/// @throws ConfigError at the ephemeris line where V is zero or along R
AttitudeEphemeris rule_attitude(const OrbitEphemeris& o, const std::string& name,
                                const std::optional<Eigen::Quaterniond>& constant);

}  // namespace strapdown::io
