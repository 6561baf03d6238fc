#pragma once
/// @file io/format.hpp
/// Number formatting shared by the CSV writer and the config messages.

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <system_error>

namespace strapdown::io {

/// The shortest decimal text that reads back as exactly `x`.
inline std::string format_number(double x) {
  char buf[64];
  const std::to_chars_result r = std::to_chars(buf, buf + sizeof buf, x);
  return r.ec == std::errc() ? std::string(buf, r.ptr) : std::string("nan");
}

/// x to four significant digits, for a message (not a table: it does not
/// read back as x).
inline std::string format_brief(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.4g", x);
  return buf;
}

/// A coefficient of `si` SI written in a unit of `si_per_unit` SI (the
/// config's unit, CoefficientInfo::unit), as format_number writes it. A
/// value within 2 ulp of a number of 15 significant digits is written as
/// that number: the config reader's conversion to SI and this one back
/// round each once, so a value given as 1e-4 g reads 0.0001 again, not
/// 0.00010000000000000002.
inline std::string format_in_unit(double si, double si_per_unit) {
  const double x = si / si_per_unit;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.15g", x);
  const double y = std::strtod(buf, nullptr);
  const double ulp = std::abs(std::nextafter(x, INFINITY) - x);
  return format_number(std::abs(y - x) <= 2 * ulp ? y : x);
}

/// A text cell as RFC 4180 writes it: in double quotes, with every quote
/// doubled, when it holds a comma, a quote or a line break; else as it is.
inline std::string csv_text(const std::string& cell) {
  if (cell.find_first_of(",\"\r\n") == std::string::npos) return cell;
  std::string out = "\"";
  for (char ch : cell) {
    if (ch == '"') out += '"';
    out += ch;
  }
  return out + '"';
}

}  // namespace strapdown::io
