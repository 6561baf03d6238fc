#pragma once
/// @file io/error.hpp
/// The error every reader throws for bad input: the file, the line and
/// column (1-based) and a message.

#include <sstream>
#include <stdexcept>
#include <string>

namespace strapdown::io {

/// A configuration problem at a position in a file (1-based line and
/// column; 0 when the problem has no position, such as a missing file).
struct ConfigError : std::runtime_error {
  ConfigError(std::string file_, int line_, int column_, const std::string& message_)
      : std::runtime_error(format(file_, line_, column_, message_)),
        file(std::move(file_)), line(line_), column(column_), message(message_) {}

  std::string file;
  int line;
  int column;
  std::string message;

  /// `FILE:LINE:COL: message`, or `FILE: message` without a position.
  static std::string format(const std::string& file, int line, int column,
                            const std::string& message) {
    std::ostringstream s;
    s << file;
    if (line > 0) s << ':' << line << ':' << column;
    s << ": " << message;
    return s.str();
  }
};

}  // namespace strapdown::io
