// The validating YAML reader of the config (yaml_reader.hpp).

#include "yaml_reader.hpp"

#include "strapdown/errors.hpp"
#include "strapdown/io/format.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace strapdown::io::detail {

namespace {

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

/// Validating reader over one YAML document.

/// ", not a map" and the like: what a node of the wrong shape is.
std::string found(const YAML::Node& n) {
  if (n.IsMap()) return ", not a map";
  if (n.IsSequence()) return ", not a list";
  if (n.IsNull()) return ", not empty";
  if (n.IsScalar()) return ", not '" + n.Scalar() + "'";
  return "";
}

/// Line and column where flow nesting first exceeds `limit` (quotes and
/// comments skipped), or line 0.
std::pair<int, int> too_deep(const std::string& text, int limit) {
  int depth = 0, line = 1, column = 0;
  char quote = 0;
  bool comment = false;
  for (char ch : text) {
    ++column;
    if (ch == '\n') {
      ++line, column = 0, comment = false;
      continue;
    }
    if (comment) continue;
    if (quote) {
      if (ch == quote) quote = 0;
      continue;
    }
    if (ch == '\'' || ch == '"') quote = ch;
    else if (ch == '#') comment = true;
    else if (ch == '[' || ch == '{') {
      if (++depth > limit) return {line, column};
    } else if ((ch == ']' || ch == '}') && depth > 0) --depth;
  }
  return {0, 0};
}

}  // namespace

void Reader::fail(const YAML::Node& at, const std::string& message) const {
  const YAML::Mark m = at.Mark();  // null_mark (line -1) when a node has no position
  throw ConfigError(file_, m.line >= 0 ? m.line + 1 : 0, m.line >= 0 ? m.column + 1 : 0, message);
}

std::string Reader::position(const YAML::Node& at) const {
  const YAML::Mark m = at.Mark();
  return Error::located(file_, m.line + 1, m.column + 1, "");
}

void Reader::expect_map(const YAML::Node& n, const std::string& key) const {
  if (!n.IsMap()) fail(n, "'" + key + "' must be a map of keys" + found(n));
}

void Reader::expect_list(const YAML::Node& n, const std::string& key) const {
  if (!n.IsSequence()) fail(n, "'" + key + "' must be a list" + found(n));
}

void Reader::only_keys(const YAML::Node& n, const std::string& where,
                       const std::vector<std::string>& allowed) const {
  for (auto it = n.begin(); it != n.end(); ++it) {
    const YAML::Node key = it->first;
    if (!key.IsScalar()) fail(key, "keys of '" + where + "' must be plain names");
    const std::string k = key.Scalar();
    if (std::find(allowed.begin(), allowed.end(), k) != allowed.end()) continue;
    std::string msg = "unknown key '" + k + "' in '" + where + "'";
    std::string best;
    std::size_t best_d = 3;  // suggest only near misses
    for (const std::string& a : allowed) {
      const std::size_t d = edit_distance(k, a);
      if (d < best_d) best_d = d, best = a;
    }
    if (!best.empty()) msg += " (did you mean '" + best + "'?)";
    else {
      msg += "; valid keys:";
      for (const std::string& a : allowed) msg += " " + a;
    }
    fail(key, msg);
  }
}

YAML::Node Reader::require(const YAML::Node& map, const std::string& key, const std::string& where) const {
  const YAML::Node n = map[key];
  if (!n) fail(map, "missing required key '" + key + "' in '" + where + "'");
  return n;
}

double Reader::number(const YAML::Node& n, const std::string& key) const {
  if (!n.IsScalar()) fail(n, "'" + key + "' must be a number" + found(n));
  double x = 0;
  try {
    x = n.as<double>();
  } catch (const YAML::Exception&) {
    fail(n, "'" + key + "' must be a number, not '" + n.Scalar() + "'");
  }
  if (!std::isfinite(x)) fail(n, "'" + key + "' must be finite, not '" + n.Scalar() + "'");
  return x;
}

double Reader::positive(const YAML::Node& n, const std::string& key, double max, const std::string& unit,
                        bool zero_ok) const {
  const double x = number(n, key);
  if (zero_ok ? x < 0 : !(x > 0))
    fail(n, "'" + key + "' must be " + (zero_ok ? "non-negative" : "positive") + ", not " + format_number(x));
  if (x > max)
    fail(n, "'" + key + "' = " + format_number(x) + " is beyond the supported range (at most " +
                format_number(max) + (unit.empty() ? "" : " " + unit) + ")");
  return x;
}

double Reader::magnitude(const YAML::Node& n, const std::string& key, double max, const std::string& unit) const {
  const double x = number(n, key);
  if (std::abs(x) > max)
    fail(n, "'" + key + "' = " + format_number(x) + " is beyond the supported range (|x| <= " +
                format_number(max) + " " + unit + ")");
  return x;
}

std::string Reader::text(const YAML::Node& n, const std::string& key) const {
  if (!n.IsScalar()) fail(n, "'" + key + "' must be a string" + found(n));
  return n.Scalar();
}

Matrix3d Reader::matrix3(const YAML::Node& n, const std::string& key, double max, const std::string& unit,
                         bool zero_diagonal) const {
  const std::string shape = "'" + key + "' must be a 3x3 list of lists [[xx, xy, xz], [yx, yy, yz], [zx, zy, zz]]";
  if (!n.IsSequence() || n.size() != 3)
    fail(n, shape + (n.IsSequence() ? ", not " + std::to_string(n.size()) + " rows" : found(n)));
  Matrix3d m;
  for (std::size_t i = 0; i < 3; ++i) {
    const YAML::Node row = n[i];
    if (!row.IsSequence() || row.size() != 3)
      fail(row, shape + "; row " + std::to_string(i) +
                    (row.IsSequence() ? " has " + std::to_string(row.size()) + " numbers" : found(row)));
    for (std::size_t j = 0; j < 3; ++j) {
      const std::string at = key + "[" + std::to_string(i) + "][" + std::to_string(j) + "]";
      m(Eigen::Index(i), Eigen::Index(j)) = magnitude(row[j], at, max, unit);
      if (zero_diagonal && i == j && m(Eigen::Index(i), Eigen::Index(j)) != 0)
        fail(row[j], "'" + at + "' is on the diagonal, which must be 0: a misalignment couples an axis to the "
                     "other two (an axis's own error is its scale factor)");
    }
  }
  return m;
}

Vector3d Reader::axes(const YAML::Node& n, const std::string& key, double max, const std::string& unit) const {
  if (!n.IsSequence() || n.size() != 3)
    fail(n, "'" + key + "' must be a list of 3 numbers [x, y, z]" +
                (n.IsSequence() ? ", not " + std::to_string(n.size()) : found(n)));
  Vector3d v;
  for (std::size_t i = 0; i < 3; ++i)
    v(Eigen::Index(i)) = magnitude(n[i], key + "[" + std::to_string(i) + "]", max, unit);
  return v;
}

std::string resolve_path(const Config& cfg, const std::string& name) {
  return std::filesystem::path(name).is_absolute() || cfg.base_dir.empty()
             ? name
             : (std::filesystem::path(cfg.base_dir) / name).string();
}

YAML::Node load_yaml(const std::string& yaml_text, const std::string& name) {
  if (const auto deep = too_deep(yaml_text, max_nesting); deep.first > 0)
    throw ConfigError(name, deep.first, deep.second,
                      "nested deeper than " + std::to_string(max_nesting) + " levels; a config needs 3");
  try {
    return YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(name, e.mark.line + 1, e.mark.column + 1, "not valid YAML: " + e.msg);
  } catch (const YAML::Exception& e) {
    throw ConfigError(name, 0, 0, std::string("not valid YAML: ") + e.what());
  }
}

GravityModel gravity_model(const Reader& rd, const YAML::Node& n, const std::string& key) {
  const std::string g = rd.text(n, key);
  if (const std::optional<GravityModel> m = gravity_model_named(g)) return *m;
  rd.fail(n, "unknown " + key + " '" + g + "' (valid: point_mass, j2)");
}

}  // namespace strapdown::io::detail
