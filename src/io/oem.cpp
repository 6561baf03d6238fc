// The CCSDS OEM in KVN (io/ccsds.hpp).

#include "kvn.hpp"

#include "strapdown/io/ccsds.hpp"

#include <string>
#include <vector>

namespace strapdown::io {

OrbitEphemeris parse_oem(const std::string& text, const std::string& name) {
  detail::KvnReader rd(text, name);
  detail::read_header(rd, "CCSDS_OEM_VERS", {"1.0", "2.0", "3.0"});
  OrbitEphemeris out;
  std::optional<detail::KvnValue> frame, time_system;
  const std::vector<std::string> keys = {"OBJECT_NAME", "OBJECT_ID", "CENTER_NAME", "REF_FRAME", "REF_FRAME_EPOCH",
                                         "TIME_SYSTEM", "START_TIME", "USEABLE_START_TIME", "USEABLE_STOP_TIME",
                                         "STOP_TIME", "INTERPOLATION", "INTERPOLATION_DEGREE"};
  while (!rd.done()) {
    rd.expect("META_START", "to begin a segment");
    auto meta = rd.block("metadata", "META_STOP", keys,
                         {"OBJECT_NAME", "OBJECT_ID", "CENTER_NAME", "REF_FRAME", "TIME_SYSTEM", "START_TIME", "STOP_TIME"});
    const detail::KvnValue& center = meta.at("CENTER_NAME");
    if (!is_earth(center.value)) rd.fail(center.line, center.column, center_refusal(center.value));
    detail::KvnValue& ref = meta.at("REF_FRAME");
    const auto inertial = inertial_frame(ref.value);
    if (!inertial) rd.fail(ref.line, ref.column, frame_refusal("REF_FRAME", ref.value));
    ref.value = *inertial;
    detail::expect_same(rd, meta, "REF_FRAME", frame);
    detail::expect_same(rd, meta, "TIME_SYSTEM", time_system);
    const Epoch start = rd.epoch(meta, "START_TIME"), stop = rd.epoch(meta, "STOP_TIME");
    while (!rd.done() && rd.peek().text != "META_START") {
      const detail::KvnLine& l = rd.next();
      if (l.text == "COVARIANCE_START") {  // covariances are not used: skipped
        while (!rd.done() && rd.peek().text != "COVARIANCE_STOP") rd.next();
        if (rd.done()) rd.fail(l.line, l.column, "COVARIANCE_START has no COVARIANCE_STOP");
        rd.next();
        continue;
      }
      const auto cells = detail::data_cells(l);
      if (cells.size() != 7 && cells.size() != 10)
        rd.fail(l.line, l.column, "an OEM data line is an epoch and 6 numbers (x y z km, vx vy vz km/s) or 9 (and ax ay "
                                  "az km/s^2), not " + std::to_string(cells.size() - 1) + " ('" + l.text + "')");
      out.epochs.push_back(detail::data_epoch(rd, cells[0], l.line, start, stop));
      static const char* names[] = {"X", "Y", "Z", "X_DOT", "Y_DOT", "Z_DOT", "X_DDOT", "Y_DDOT", "Z_DDOT"};
      double v[9];
      for (std::size_t k = 1; k < cells.size(); ++k) v[k - 1] = rd.number(cells[k], l.line, names[k - 1]);
      out.r_m.push_back(1e3 * Vector3d(v[0], v[1], v[2]));
      out.v_m_s.push_back(1e3 * Vector3d(v[3], v[4], v[5]));
      out.a_m_s2.push_back(cells.size() == 10 ? std::optional<Vector3d>(1e3 * Vector3d(v[6], v[7], v[8])) : std::nullopt);
      out.lines.push_back(l.line);
    }
  }
  if (!frame) rd.fail_end("the file has no segment (META_START ... META_STOP and data lines)");
  out.frame = frame->value;
  out.frame_line = frame->line;
  out.time_system = time_system->value;
  return out;
}

}  // namespace strapdown::io
