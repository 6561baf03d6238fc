// The frames and centres a CCSDS or STK file may name (io/ccsds.hpp).

#include "strapdown/io/ccsds.hpp"

namespace strapdown::io {

std::string upper(std::string s) {
  for (char& c : s)
    if (c >= 'a' && c <= 'z') c = char(c - 'a' + 'A');
  return s;
}

std::optional<std::string> inertial_frame(const std::string& f) {
  const std::string u = upper(f);
  if (u == "EME2000" || u == "J2000") return std::string("EME2000");
  if (u == "ICRF" || u == "GCRF") return u;
  return std::nullopt;
}

std::string frame_refusal(const std::string& key, const std::string& value) {
  const std::string u = upper(value);
  const auto starts = [&](const char* p) { return u.rfind(p, 0) == 0; };
  std::string why = "not an inertial frame this tool reads";
  if (starts("ITRF") || starts("ITRS") || starts("IERS") || starts("ECEF") || starts("EFG") || starts("GTOD") ||
      starts("TIRS") || starts("CIRS") || u == "FIXED")
    why = "an Earth-fixed (rotating) frame";
  else if (u == "TOD" || u == "MOD" || u == "TEME" || starts("TOD") || starts("MOD"))
    why = "a frame of date (it precesses and nutates with the epoch)";
  return "unsupported " + key + " '" + value + "': " + why + " (supported: " + supported_frames + ")";
}

bool is_earth(const std::string& center) { return upper(center) == "EARTH"; }

std::string center_refusal(const std::string& value) {
  return "unsupported CENTER_NAME '" + value + "' (supported: EARTH, in any case): the gravity model and the "
         "injection orbit are the Earth's";
}

}  // namespace strapdown::io
