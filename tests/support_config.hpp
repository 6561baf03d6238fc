#pragma once
// The config fixtures of support.hpp, declared apart so that support.cpp,
// which defines them, includes the config's header alone: with
// strapdown.hpp (support.hpp) it compiled in 102 s at -O3 instead of 49
// (back to back, g++ 12), the non-template functions of every header
// analysed in a file that calls none of them. test::load_config and
// test::parse_config are io::load_config and io::parse_config (compiled in
// strapdown::io).

#include "strapdown/io/config.hpp"

#include <filesystem>
#include <string>

namespace test {

inline std::string source_path(const std::string& rel) {
  return std::string(STRAPDOWN_SOURCE_DIR) + "/" + rel;
}

/// A folder of this test process's own for the files a test writes,
/// inside the build tree (STRAPDOWN_TEST_SCRATCH), removed at exit:
/// nothing is left in /tmp.
const std::filesystem::path& scratch_dir();

/// io::load_config(path), compiled once (support.cpp).
strapdown::io::Config load_config(const std::string& path);

/// io::parse_config(yaml_text, name), compiled once (support.cpp).
strapdown::io::Config parse_config(const std::string& yaml_text, const std::string& name);

/// The memo's case, exactly as the CLI reads it (loaded once).
const strapdown::io::Config& nominal_config();

/// The memo's vehicle (configs/nominal.yaml) with another `instruments:`
/// section, given as YAML text.
strapdown::io::Config memo_with(const std::string& instruments_yaml);

}  // namespace test
