#pragma once
/// @file version.hpp
/// The library's version: the one place it is written (CMakeLists.txt
/// reads it for the project's version).

namespace strapdown {

#define STRAPDOWN_VERSION_STRING "0.1.0"

/// "major.minor.patch", as `strapdown_budget --version` prints it.
constexpr const char* version = STRAPDOWN_VERSION_STRING;

}  // namespace strapdown
