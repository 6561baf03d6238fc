// The KVN reader's free steps (kvn.hpp).

#include "kvn.hpp"

#include "strapdown/nominal/sampled.hpp"

#include <cstdio>

namespace strapdown::io::detail {

std::vector<std::pair<std::string, int>> data_cells(const KvnLine& l) {
  std::vector<std::pair<std::string, int>> out;
  std::size_t k = 0;
  while (k < l.text.size()) {
    while (k < l.text.size() && (l.text[k] == ' ' || l.text[k] == '\t')) ++k;
    const std::size_t b = k;
    while (k < l.text.size() && l.text[k] != ' ' && l.text[k] != '\t') ++k;
    if (k > b) out.push_back({l.text.substr(b, k - b), l.column + int(b)});
  }
  return out;
}

std::string read_header(KvnReader& rd, const std::string& version_key, const std::vector<std::string>& versions) {
  if (rd.done()) rd.fail_end("the file is empty; expected '" + version_key + " = " + versions.back() + "'");
  const KvnLine first = rd.peek();
  const auto kv = KvnReader::key_value(first);
  if (!kv || kv->first != version_key)
    rd.fail(first.line, first.column, "the first line must be '" + version_key + " = " + versions.back() + "', not '" +
                                          first.text + "'");
  if (std::find(versions.begin(), versions.end(), kv->second.value) == versions.end())
    rd.fail(kv->second.line, kv->second.column, "unsupported " + version_key + " '" + kv->second.value +
                                                    "' (supported: " + KvnReader::join(versions) + ")");
  rd.block("header", "", {version_key, "CREATION_DATE", "ORIGINATOR", "MESSAGE_ID", "CLASSIFICATION"},
           {version_key, "CREATION_DATE", "ORIGINATOR"});
  return kv->second.value;
}

void expect_value(const KvnReader& rd, const std::map<std::string, KvnValue>& m, const std::string& key,
                  const std::vector<std::string>& valid) {
  const KvnValue& v = m.at(key);
  if (std::find(valid.begin(), valid.end(), v.value) == valid.end())
    rd.fail(v.line, v.column, "unsupported " + key + " '" + v.value + "' (supported: " + KvnReader::join(valid) + ")");
}

void expect_same(const KvnReader& rd, const std::map<std::string, KvnValue>& m, const std::string& key,
                 std::optional<KvnValue>& first) {
  const KvnValue& v = m.at(key);
  if (!first) first = v;
  else if (first->value != v.value)
    rd.fail(v.line, v.column, "'" + key + "' is '" + v.value + "' here and '" + first->value + "' on line " +
                                  std::to_string(first->line) + "; every segment must agree");
}

Epoch data_epoch(const KvnReader& rd, const std::pair<std::string, int>& cell, int line, const Epoch& start,
                 const Epoch& stop) {
  const auto e = parse_epoch(cell.first);
  if (!e) rd.fail(line, cell.second, "the epoch must be a date such as 2026-12-14T09:30:00.000, not '" + cell.first + "'");
  if (seconds_between(start, *e) < -1e-6 || seconds_between(*e, stop) < -1e-6)
    rd.fail(line, cell.second, "the epoch " + cell.first + " is outside its segment's START_TIME to STOP_TIME");
  return *e;
}

std::optional<std::string> quaternion_norm_problem(const Eigen::Quaterniond& q) {
  if (std::abs(q.norm() - 1.0) <= quaternion_norm_tolerance) return std::nullopt;
  char m[160];
  std::snprintf(m, sizeof m, "the quaternion's norm is %.10g, not 1 (to %g)", q.norm(), quaternion_norm_tolerance);
  return std::string(m);
}

}  // namespace strapdown::io::detail
