#pragma once
// The KVN form of the CCSDS messages (OEM, AEM) and the STK files: a
// message's lines, its KEY = VALUE blocks and data cells, each with its
// line and column for messages. Private to strapdown::io.

#include "strapdown/errors.hpp"
#include "strapdown/io/epoch.hpp"
#include "strapdown/io/text_file.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace strapdown::io::detail {

/// One line of a KVN message: its number, and its text trimmed.
struct KvnLine {
  int line = 0;
  std::string text;
  int column = 1;  ///< where the trimmed text starts, 1-based
};

/// A metadata or header value and where it was.
struct KvnValue {
  std::string value;
  int line = 0, column = 0;
};

/// Splits a data line into its whitespace-separated cells and their columns.
std::vector<std::pair<std::string, int>> data_cells(const KvnLine& l);

/// The reading of one message (OEM or AEM) into header, segments and data.
class KvnReader {
 public:
  KvnReader(const std::string& text, std::string name) : name_(std::move(name)) {
    for_each_line(text, [&](const std::string& row, int n, bool) {
      last_line_ = n;
      const std::size_t b = row.find_first_not_of(" \t");
      if (b == std::string::npos) return;
      const std::size_t e = row.find_last_not_of(" \t");
      std::string t = row.substr(b, e - b + 1);
      if (t.rfind("COMMENT", 0) == 0 && (t.size() == 7 || t[7] == ' ' || t[7] == '\t')) return;
      lines_.push_back({n, std::move(t), int(b) + 1});
    });
  }

  const std::string& name() const { return name_; }
  bool done() const { return at_ >= lines_.size(); }
  const KvnLine& peek() const { return lines_[at_]; }
  const KvnLine& next() { return lines_[at_++]; }

  [[noreturn]] void fail(int line, int column, const std::string& message) const {
    throw ConfigError(name_, line, column, message);
  }
  [[noreturn]] void fail_end(const std::string& message) const { fail(last_line_, 1, message); }

  /// Splits KEY = VALUE; nullopt when the line is not of that form.
  static std::optional<std::pair<std::string, KvnValue>> key_value(const KvnLine& l) {
    const std::size_t eq = l.text.find('=');
    if (eq == std::string::npos) return std::nullopt;
    std::string key = l.text.substr(0, eq);
    key.erase(key.find_last_not_of(" \t") + 1);
    const std::size_t vb = l.text.find_first_not_of(" \t", eq + 1);
    KvnValue v{vb == std::string::npos ? "" : l.text.substr(vb), l.line,
               l.column + int(vb == std::string::npos ? eq : vb)};
    if (key.empty() || key.find_first_of(" \t") != std::string::npos) return std::nullopt;
    return std::make_pair(key, v);
  }

  /// KEY = VALUE lines up to (not including) the line `stop`, or to the end
  /// when stop is empty; each key one of `allowed`, none twice, every one
  /// of `required` present.
  std::map<std::string, KvnValue> block(const std::string& what, const std::string& stop,
                                        const std::vector<std::string>& allowed,
                                        const std::vector<std::string>& required) {
    std::map<std::string, KvnValue> out;
    // Where the block starts: its opening line (META_START), or the header's first.
    const int start_line = !stop.empty() && at_ > 0 ? lines_[at_ - 1].line : done() ? last_line_ : peek().line;
    while (!done() && peek().text != stop) {
      const KvnLine& l = peek();
      const auto kv = key_value(l);
      if (!kv) {
        if (!stop.empty()) fail(l.line, l.column, "expected KEY = VALUE in the " + what + " or " + stop + ", not '" + l.text + "'");
        break;  // the header ends where the first segment starts
      }
      if (std::find(allowed.begin(), allowed.end(), kv->first) == allowed.end())
        fail(l.line, l.column, "unsupported " + what + " key '" + kv->first + "' (supported: " + join(allowed) + ")");
      if (out.count(kv->first)) fail(l.line, l.column, "'" + kv->first + "' appears twice in the " + what);
      out[kv->first] = kv->second;
      ++at_;
    }
    if (!stop.empty()) {
      if (done()) fail_end("the " + what + " that starts on line " + std::to_string(start_line) + " has no " + stop);
      ++at_;  // the stop line
    }
    for (const std::string& k : required)
      if (!out.count(k)) fail(start_line, 1, "the " + what + " has no '" + k + "' (required)");
    return out;
  }

  /// Expects the line `word` (META_START, DATA_START, ...) next.
  void expect(const std::string& word, const std::string& where) {
    if (done()) fail_end("expected " + word + " " + where + ", found the end of the file");
    const KvnLine& l = next();
    if (l.text != word) fail(l.line, l.column, "expected " + word + " " + where + ", not '" + l.text + "'");
  }

  /// The value of `key` as an epoch.
  Epoch epoch(const std::map<std::string, KvnValue>& m, const std::string& key) const {
    const KvnValue& v = m.at(key);
    const auto e = parse_epoch(v.value);
    if (!e) fail(v.line, v.column, "'" + key + "' must be an epoch such as 2026-12-14T09:30:00.000, not '" + v.value + "'");
    return *e;
  }

  /// A data cell as a finite number.
  double number(const std::pair<std::string, int>& cell, int line, const std::string& what) const {
    const std::string& c = cell.first;
    char* stop = nullptr;
    errno = 0;
    const double x = std::strtod(c.c_str(), &stop);
    if (*stop != '\0') fail(line, cell.second, what + " must be a number, not '" + c + "'");
    if (!std::isfinite(x) || errno == ERANGE) fail(line, cell.second, what + " must be a finite number, not '" + c + "'");
    return x;
  }

  static std::string join(const std::vector<std::string>& v) {
    std::string s;
    for (const std::string& x : v) s += (s.empty() ? "" : ", ") + x;
    return s;
  }

 private:
  std::string name_;
  std::vector<KvnLine> lines_;
  std::size_t at_ = 0;
  int last_line_ = 0;
};

/// Reads the header: `version_key` = one of `versions`, CREATION_DATE and
/// ORIGINATOR; returns the version.
std::string read_header(KvnReader& rd, const std::string& version_key, const std::vector<std::string>& versions);

/// Checks that metadata `key` is one of `valid`.
void expect_value(const KvnReader& rd, const std::map<std::string, KvnValue>& m, const std::string& key,
                  const std::vector<std::string>& valid);

/// The same value of `key` in every segment.
void expect_same(const KvnReader& rd, const std::map<std::string, KvnValue>& m, const std::string& key,
                 std::optional<KvnValue>& first);

/// A data line's epoch, checked against its segment's START_TIME and
/// STOP_TIME (to 1 microsecond).
Epoch data_epoch(const KvnReader& rd, const std::pair<std::string, int>& cell, int line, const Epoch& start,
                 const Epoch& stop);

/// Why a file's quaternion is refused: its norm off 1 by more than
/// quaternion_norm_tolerance (sampled.hpp); nullopt when it is fine (it is
/// then normalised).
std::optional<std::string> quaternion_norm_problem(const Eigen::Quaterniond& q);

}  // namespace strapdown::io::detail
