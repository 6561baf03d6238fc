#pragma once
/// @file io/format.hpp
/// Number formatting shared by the CSV writer and the config messages.

#include <charconv>
#include <string>
#include <system_error>

namespace strapdown::io {

/// The shortest decimal text that reads back as exactly `x`.
inline std::string format_number(double x) {
  char buf[64];
  const std::to_chars_result r = std::to_chars(buf, buf + sizeof buf, x);
  return r.ec == std::errc() ? std::string(buf, r.ptr) : std::string("nan");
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
