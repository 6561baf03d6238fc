// Samples written as a CCSDS OEM and AEM (io/ccsds.hpp).

#include "strapdown/io/ccsds.hpp"
#include "strapdown/io/format.hpp"

#include <string>
#include <vector>

namespace strapdown::io {

std::string ccsds_oem(const std::vector<TrajectorySampled>& samples, const Epoch& epoch,
                      const std::vector<Vector3d>& dvdt, const std::string& object) {
  std::string out = "CCSDS_OEM_VERS = 2.0\nCREATION_DATE = " + format_epoch(epoch, 0.0) +
                    "\nORIGINATOR = strapdown\n\nMETA_START\nOBJECT_NAME = " + object +
                    "\nOBJECT_ID = 0000-000A\nCENTER_NAME = EARTH\nREF_FRAME = EME2000\nTIME_SYSTEM = UTC\nSTART_TIME = " +
                    format_epoch(epoch, samples.front().t_s) + "\nSTOP_TIME = " + format_epoch(epoch, samples.back().t_s) +
                    "\nMETA_STOP\n\n";
  for (const TrajectorySampled& s : samples) {
    out += format_epoch(epoch, s.t_s);
    for (int k = 0; k < 3; ++k) out += ' ' + format_number(s.r_i(k) / 1e3);
    for (int k = 0; k < 3; ++k) out += ' ' + format_number(s.v_i(k) / 1e3);
    if (!dvdt.empty())
      for (int k = 0; k < 3; ++k) out += ' ' + format_number(dvdt[std::size_t(&s - samples.data())](k) / 1e3);
    out += '\n';
  }
  return out;
}

std::string ccsds_aem(const std::vector<TrajectorySampled>& samples, const Epoch& epoch, const std::string& object) {
  std::string out = "CCSDS_AEM_VERS = 1.0\nCREATION_DATE = " + format_epoch(epoch, 0.0) +
                    "\nORIGINATOR = strapdown\n\nMETA_START\nOBJECT_NAME = " + object +
                    "\nOBJECT_ID = 0000-000A\nREF_FRAME_A = EME2000\nREF_FRAME_B = SC_BODY_1\nATTITUDE_DIR = A2B\n"
                    "TIME_SYSTEM = UTC\nSTART_TIME = " +
                    format_epoch(epoch, samples.front().t_s) + "\nSTOP_TIME = " + format_epoch(epoch, samples.back().t_s) +
                    "\nATTITUDE_TYPE = QUATERNION\nQUATERNION_TYPE = FIRST\nMETA_STOP\n\nDATA_START\n";
  for (const TrajectorySampled& s : samples) {
    out += format_epoch(epoch, s.t_s);
    for (double c : {s.q_ib.w(), s.q_ib.x(), s.q_ib.y(), s.q_ib.z()}) out += ' ' + format_number(c);
    out += '\n';
  }
  return out + "DATA_STOP\n";
}

}  // namespace strapdown::io
