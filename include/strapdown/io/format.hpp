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

}  // namespace strapdown::io
