// Other tools' files recognised by content and read (io/ephemeris.hpp).

#include "strapdown/errors.hpp"
#include "strapdown/io/ephemeris.hpp"
#include "strapdown/io/text_file.hpp"

#include <cmath>
#include <optional>
#include <string>
#include <vector>

namespace strapdown::io {

FileFormat detect_format(const std::string& text) {
  // The first line that is neither blank nor a comment.
  std::string first;
  bool stk = false;
  for_each_line(text, [&](const std::string& row, int, bool) {
    const std::size_t b = row.find_first_not_of(" \t");
    if (b == std::string::npos) return;
    const std::string t = row.substr(b);
    if (t[0] == '#') return;
    if (first.empty()) {
      first = t;
      stk = t.rfind("stk.v.", 0) == 0;
    } else if (stk && first.rfind("stk.v.", 0) == 0) {
      const std::string u = upper(t);
      if (u.rfind("BEGIN EPHEMERIS", 0) == 0) first = "E";
      else if (u.rfind("BEGIN ATTITUDE", 0) == 0) first = "A";
    }
  });
  if (!first.empty() && first[0] == '<') {
    // XML: the first element that is not a declaration, a comment or an ndm wrapper.
    std::size_t at = 0;
    while ((at = text.find('<', at)) != std::string::npos) {
      const char c = at + 1 < text.size() ? text[at + 1] : '\0';
      if (c == '?' || c == '!') {
        ++at;
        continue;
      }
      std::size_t e = text.find_first_of(" \t\r\n>/", at + 1);
      std::string name = text.substr(at + 1, e == std::string::npos ? std::string::npos : e - at - 1);
      if (const std::size_t colon = name.find(':'); colon != std::string::npos) name = name.substr(colon + 1);
      if (name == "oem") return FileFormat::oem_xml;
      if (name == "aem") return FileFormat::aem_xml;
      if (name != "ndm") return FileFormat::unknown;
      ++at;
    }
    return FileFormat::unknown;
  }
  if (first == "E") return FileFormat::stk_ephemeris;
  if (first == "A") return FileFormat::stk_attitude;
  if (first.rfind("CCSDS_OEM_VERS", 0) == 0) return FileFormat::oem;
  if (first.rfind("CCSDS_AEM_VERS", 0) == 0) return FileFormat::aem;
  return FileFormat::unknown;
}

const char* format_name(FileFormat f) {
  switch (f) {
    case FileFormat::oem: return "a CCSDS OEM (an ephemeris)";
    case FileFormat::aem: return "a CCSDS AEM (an attitude file)";
    case FileFormat::oem_xml: return "a CCSDS OEM in XML (an ephemeris)";
    case FileFormat::aem_xml: return "a CCSDS AEM in XML (an attitude file)";
    case FileFormat::stk_ephemeris: return "an STK ephemeris (.e)";
    case FileFormat::stk_attitude: return "an STK attitude file (.a)";
    default: return "not a format this tool reads";
  }
}

EphemerisFile read_ephemeris_file(const std::string& path) {
  const std::string text = read_text_file(path, max_ccsds_bytes, {"ephemeris", ", the limit for an ephemeris", "ephemeris"});
  EphemerisFile out;
  out.format = detect_format(text);
  if (out.format == FileFormat::oem) out.orbit = parse_oem(text, path);
  else if (out.format == FileFormat::oem_xml) out.orbit = parse_oem_xml(text, path);
  else if (out.format == FileFormat::stk_ephemeris) out.orbit = parse_stk_ephemeris(text, path, &out.velocity_derived);
  else
    throw ConfigError(path, 1, 1, std::string("is ") + format_name(out.format) +
                                      "; an ephemeris is a CCSDS OEM (first line CCSDS_OEM_VERS = ..., or XML <oem>) or an "
                                      "STK .e (stk.v.N.M, BEGIN Ephemeris)");
  return out;
}

AttitudeEphemeris read_attitude_file(const std::string& path) {
  const std::string text = read_text_file(path, max_ccsds_bytes, {"attitude file", ", the limit for an attitude file", "attitude"});
  const FileFormat f = detect_format(text);
  if (f == FileFormat::aem) return parse_aem(text, path);
  if (f == FileFormat::aem_xml) return parse_aem_xml(text, path);
  if (f == FileFormat::stk_attitude) return parse_stk_attitude(text, path);
  throw ConfigError(path, 1, 1, std::string("is ") + format_name(f) +
                                    "; an attitude file is a CCSDS AEM (first line CCSDS_AEM_VERS = ..., or XML <aem>) or "
                                    "an STK .a (stk.v.N.M, BEGIN Attitude)");
}

AttitudeEphemeris rule_attitude(const OrbitEphemeris& o, const std::string& name,
                                const std::optional<Eigen::Quaterniond>& constant) {
  AttitudeEphemeris out;
  out.epochs = o.epochs;
  out.frame = o.frame;
  out.frame_line = o.frame_line;
  out.time_system = o.time_system;
  for (std::size_t i = 0; i < o.epochs.size(); ++i) {
    if (constant) {
      out.q_ib.push_back(*constant);
    } else {
      const Vector3d h = o.r_m[i].cross(o.v_m_s[i]);
      if (!(h.norm() > 1e-9 * o.r_m[i].norm() * o.v_m_s[i].norm()) || !(o.v_m_s[i].norm() > 0))
        throw ConfigError(name, o.lines[i], 1, "the velocity is zero or along R here: 'attitude: velocity' needs the "
                                               "plane of R and V (give an attitude file or a constant attitude)");
      Matrix3d C;
      C.col(0) = o.v_m_s[i].normalized();
      C.col(1) = h.normalized();
      C.col(2) = C.col(0).cross(C.col(1));
      out.q_ib.push_back(Eigen::Quaterniond(C).normalized());
    }
    out.w_b.push_back(std::nullopt);
    out.lines.push_back(o.lines[i]);
    out.columns.push_back(1);
  }
  return out;
}

}  // namespace strapdown::io
