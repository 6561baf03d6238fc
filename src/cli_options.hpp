#pragma once
// The command line of strapdown_budget (src/main.cpp): its flags, read and
// checked into a table request (cli_options.cpp), and the two ways it stops
// early.

#include "strapdown/io/tables.hpp"

#include <optional>
#include <string>

namespace strapdown_budget {

namespace io = strapdown::io;
constexpr const char* program = "strapdown_budget";

/// Exit statuses (documented in --help and the README).
enum Exit : int { ok = 0, usage_error = 2, config_error = 3, numerical_error = 4, output_error = 5 };

/// What the command line asks for.
struct Options {
  io::TableRequest request;
  std::optional<strapdown::Frame> frame;
  std::string output;
  std::string samples_out;
  std::string config;
  bool check = false;
};

/// The message on stderr and exit with `status`.
[[noreturn]] void die(int status, const std::string& message);

/// The message and a pointer to --help on stderr, and exit 2.
[[noreturn]] void usage_failure(const std::string& message);

/// The command line read and checked: --help and --version print and exit
/// 0, a usage error exits 2 (usage_failure).
Options parse_args(int argc, char** argv);

}  // namespace strapdown_budget
