#pragma once
/// @file errors.hpp
/// Every error the library throws, under one base class. What a caller
/// does about one follows from its type: an InputError is the input's
/// fault (a config, a file, a setting that cannot be laid out), a
/// NumericalError the flight's (it leaves the state space the model
/// holds), an OutputError the output's. The CLI maps the three to its exit
/// statuses 3, 4 and 5 in one place (src/main.cpp).
///
/// A violated precondition of the C++ API itself (a programming error, not
/// bad input) is std::invalid_argument, as in the standard library.

#include <cstddef>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

namespace strapdown {

/// The base: the message, and where in which file the problem is when
/// that is known (1-based line and column; 0 when there is no position,
/// an empty file when there is no file).
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message_) : Error(std::string(), 0, 0, message_) {}
  Error(std::string file_, int line_, int column_, const std::string& message_)
      : std::runtime_error(located(file_, line_, column_, message_)),
        file(std::move(file_)), line(line_), column(column_), message(message_) {}

  std::string file;
  int line = 0;
  int column = 0;
  std::string message;  ///< what() without the file and position

  /// `FILE:LINE:COL: message`, `FILE: message` without a position, or the
  /// message alone without a file.
  static std::string located(const std::string& file, int line, int column, const std::string& message) {
    if (file.empty()) return message;
    std::ostringstream s;
    s << file;
    if (line > 0) s << ':' << line << ':' << column;
    s << ": " << message;
    return s.str();
  }
};

/// The input is at fault: fix the config or the file.
struct InputError : Error {
  using Error::Error;
};

/// A problem in a config or in a file it names, at a position there.
struct ConfigError : InputError {
  ConfigError(std::string file_, int line_, int column_, const std::string& message_)
      : InputError(std::move(file_), line_, column_, message_) {}
};

/// Events cannot be laid out (two closer than the integration resolves,
/// none at all) or a step grid is impossible.
struct TimelineError : InputError {
  explicit TimelineError(const std::string& message_) : InputError(message_) {}
};

/// A trajectory sample that cannot be flown: `sample` is its 0-based
/// index; the readers turn it into a ConfigError at the sample's line.
struct TrajectoryError : InputError {
  TrajectoryError(std::size_t sample_, const std::string& message_)
      : InputError("sample " + std::to_string(sample_) + ": " + message_), sample(sample_), text(message_) {}
  std::size_t sample;
  std::string text;  ///< the message without the sample number
};

/// A table's option that the flight cannot honour (an `every` that is not
/// a whole number of steps): `option` names it, as TableSettings does.
struct OptionError : InputError {
  OptionError(std::string option_, const std::string& message_) : InputError(message_), option(std::move(option_)) {}
  std::string option;
};

/// The local frame (vertical, horizontal, cross-track) or the orbit plane
/// cannot be formed at injection: the final velocity is zero or along R.
/// Components on the inertial axes (Frame::inertial) are still defined.
struct FrameError : InputError {
  explicit FrameError(const std::string& message_) : InputError(message_) {}
};

/// A table cannot fly the config's `aiding` (ConfigError at it); the same
/// table flown unaided can (the front end's setting: TableSettings::aiding).
struct AidingError : ConfigError {
  using ConfigError::ConfigError;
};

/// The integration produced a state that is not a flight (a non-finite
/// number, a nominal below the Earth's surface) or an integrator failed.
struct NumericalError : Error {
  explicit NumericalError(const std::string& message_) : Error(message_) {}
};

/// Newton did not reach the target orbit: the message gives the iteration
/// count and the residual.
struct TargetingError : NumericalError {
  using NumericalError::NumericalError;
};

/// A table or a file cannot be written.
struct OutputError : Error {
  using Error::Error;
};

}  // namespace strapdown
