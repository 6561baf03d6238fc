#pragma once
/// @file io/ccsds_xml.hpp
/// CCSDS OEM and AEM in their XML form (NDM/XML, CCSDS 505.0): the same
/// content as the KVN form, as elements (`<oem id="CCSDS_OEM_VERS"
/// version="2.0"><header>...<body><segment><metadata>...<data>
/// <stateVector>` or `<attitudeState>`), qualified (`ndm:`) or not, alone
/// or inside an `<ndm>` combined message. Read with pugixml (Debian's
/// libpugixml-dev), written out as the equivalent KVN and parsed by the KVN
/// readers, so every check and message is theirs; a message's line is the
/// XML element's.
///
/// In an AEM the quaternion's components are named (Q1, Q2, Q3, QC), so
/// their order needs no QUATERNION_TYPE; Euler angles are rotation1..3 in
/// turn order, and their `angle` attributes (X_ANGLE, ...) give the
/// sequence where the metadata has no EULER_ROT_SEQ.

#include "strapdown/io/ccsds.hpp"

#include <string>
#include <vector>

namespace strapdown::io {

/// Parses an OEM in XML; `name` is used in messages.
/// @throws ConfigError at the element's line: XML that does not parse, a
/// document that is not an OEM, and what parse_oem refuses
OrbitEphemeris parse_oem_xml(const std::string& xml, const std::string& name);

/// Parses an AEM in XML; `name` is used in messages.
/// @throws ConfigError at the element's line, as parse_oem_xml's and
/// parse_aem's
AttitudeEphemeris parse_aem_xml(const std::string& xml, const std::string& name);

}  // namespace strapdown::io
