#pragma once
// The YAML side of the config reader (src/io/config*.cpp): a validating
// reader over one document whose every error names the file, line, column
// and key, and the small helpers the section readers share. Private to
// strapdown::io: the only header that includes yaml-cpp.

#include "strapdown/io/config.hpp"
#include "strapdown/types.hpp"

#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace strapdown::io::detail {

/// Validating reader over one YAML document: each accessor checks the
/// node's shape and range and throws ConfigError at its position.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  /// Throws ConfigError at `at` (line and column 0 for a node without one).
  [[noreturn]] void fail(const YAML::Node& at, const std::string& message) const;
  /// "file:line:col: ", the prefix of a warning at `at`.
  std::string position(const YAML::Node& at) const;

  void expect_map(const YAML::Node& n, const std::string& key) const;
  void expect_list(const YAML::Node& n, const std::string& key) const;
  /// Rejects any key of map `n` (named `where`) that is not in `allowed`,
  /// suggesting the nearest one.
  void only_keys(const YAML::Node& n, const std::string& where, const std::vector<std::string>& allowed) const;
  /// map[key], which must be there.
  YAML::Node require(const YAML::Node& map, const std::string& key, const std::string& where) const;

  /// A finite number at key path `key`.
  double number(const YAML::Node& n, const std::string& key) const;
  /// A number in (0, max] (or [0, max] when zero is allowed); `unit` is
  /// for the message. The upper bounds keep absurd inputs (1e308 t) from
  /// turning into overflow deep inside the integration.
  double positive(const YAML::Node& n, const std::string& key, double max = 1e300, const std::string& unit = "",
                  bool zero_ok = false) const;
  double non_negative(const YAML::Node& n, const std::string& key, double max = 1e300,
                      const std::string& unit = "") const {
    return positive(n, key, max, unit, true);
  }
  /// A number with |x| <= max.
  double magnitude(const YAML::Node& n, const std::string& key, double max, const std::string& unit) const;
  std::string text(const YAML::Node& n, const std::string& key) const;
  /// A 3x3 list of lists [[xx, xy, xz], [yx, yy, yz], [zx, zy, zz]], each
  /// |x| <= max; with `zero_diagonal`, xx, yy and zz must be 0.
  Matrix3d matrix3(const YAML::Node& n, const std::string& key, double max, const std::string& unit,
                   bool zero_diagonal) const;
  /// Three numbers [x, y, z], each with |x| <= max.
  Vector3d axes(const YAML::Node& n, const std::string& key, double max, const std::string& unit) const;

 private:
  std::string file_;
};

inline int line_of(const YAML::Node& n) { return n.Mark().line + 1; }
inline int column_of(const YAML::Node& n) { return n.Mark().column + 1; }

/// A file name given in `cfg`, resolved against its base_dir unless absolute.
std::string resolve_path(const Config& cfg, const std::string& name);

/// YAML text as a document, refused when nested deeper than max_nesting
/// or not YAML (ConfigError at the place).
YAML::Node load_yaml(const std::string& yaml_text, const std::string& name);

/// The gravity model named at `n` (point_mass, j2).
GravityModel gravity_model(const Reader& rd, const YAML::Node& n, const std::string& key);

}  // namespace strapdown::io::detail
