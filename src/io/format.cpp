// Number formatting of the CSV and the messages (io/format.hpp).

#include "strapdown/io/format.hpp"

#include <cmath>
#include <cstdio>
#include <string>

namespace strapdown::io {

std::string format_number(double x) {
  char buf[64];
  const std::to_chars_result r = std::to_chars(buf, buf + sizeof buf, x);
  return r.ec == std::errc() ? std::string(buf, r.ptr) : std::string("nan");
}

std::string format_brief(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.4g", x);
  return buf;
}

std::string format_in_unit(double si, double si_per_unit) {
  const double x = si / si_per_unit;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.15g", x);
  const double y = std::strtod(buf, nullptr);
  const double ulp = std::abs(std::nextafter(x, INFINITY) - x);
  return format_number(std::abs(y - x) <= 2 * ulp ? y : x);
}

std::string csv_text(const std::string& cell) {
  if (cell.find_first_of(",\"\r\n") == std::string::npos) return cell;
  std::string out = "\"";
  for (char ch : cell) {
    if (ch == '"') out += '"';
    out += ch;
  }
  return out + '"';
}

}  // namespace strapdown::io
