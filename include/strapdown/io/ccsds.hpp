#pragma once
/// @file io/ccsds.hpp
/// CCSDS Orbit and Attitude Ephemeris Messages (OEM 2.0, AEM 1.0/2.0), KVN
/// form, as a second way to bring a nominal trajectory (README, "Your own trajectory"):
/// the OEM gives position (km) and velocity (km/s), optionally acceleration
/// (km/s^2), about CENTER_NAME EARTH in REF_FRAME EME2000, ICRF or GCRF; the
/// AEM gives the attitude as QUATERNION between that frame and the body.
/// Epochs are ISO dates; times count from the OEM's first epoch. The two are
/// merged on the union of their epochs (each interpolated where the other
/// has a sample) and f, w derived as for an 11-column CSV.

#include "strapdown/io/attitude_formats.hpp"
#include "strapdown/errors.hpp"
#include "strapdown/io/format.hpp"
#include "strapdown/io/text_file.hpp"
#include "strapdown/io/trajectory_csv.hpp"
#include "strapdown/nominal/sampled.hpp"
#include "strapdown/nominal/interpolation.hpp"
#include "strapdown/so3.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <limits>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace strapdown::io {

/// An instant as whole days since 1970-01-01 and seconds into that day, so
/// that differences keep their microseconds over any span.
struct Epoch {
  std::int64_t day = 0;
  double second = 0.0;
};

/// b - a in seconds.
inline double seconds_between(const Epoch& a, const Epoch& b) {
  return double(b.day - a.day) * 86400.0 + (b.second - a.second);
}

namespace detail {
/// Days since 1970-01-01 of a proleptic Gregorian date (H. Hinnant's
/// days_from_civil).
inline std::int64_t days_from_civil(std::int64_t y, unsigned m, unsigned d) {
  y -= m <= 2;
  const std::int64_t era = (y >= 0 ? y : y - 399) / 400;
  const unsigned yoe = unsigned(y - era * 400);
  const unsigned doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + std::int64_t(doe) - 719468;
}

/// The inverse of days_from_civil.
inline std::array<std::int64_t, 3> civil_from_days(std::int64_t z) {
  z += 719468;
  const std::int64_t era = (z >= 0 ? z : z - 146096) / 146097;
  const unsigned doe = unsigned(z - era * 146097);
  const unsigned yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  const unsigned doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const unsigned mp = (5 * doy + 2) / 153;
  const unsigned d = doy - (153 * mp + 2) / 5 + 1;
  const unsigned m = mp < 10 ? mp + 3 : mp - 9;
  return {std::int64_t(yoe) + era * 400 + (m <= 2), m, d};
}

inline bool is_leap(std::int64_t y) { return (y % 4 == 0 && y % 100 != 0) || y % 400 == 0; }

/// Reads `n` digits at s[at]; false if they are not all digits.
inline bool digits(const std::string& s, std::size_t at, std::size_t n, std::int64_t& out) {
  if (at + n > s.size()) return false;
  out = 0;
  for (std::size_t k = at; k < at + n; ++k) {
    if (s[k] < '0' || s[k] > '9') return false;
    out = out * 10 + (s[k] - '0');
  }
  return true;
}
}  // namespace detail

/// Parses a CCSDS epoch, YYYY-MM-DDThh:mm:ss[.fff...][Z] or the day-of-year
/// form YYYY-DDDThh:mm:ss[.fff...][Z]; nullopt when it is neither. A leap
/// second (ss = 60) is read as the next second: spans across one are a
/// second long.
inline std::optional<Epoch> parse_epoch(const std::string& s) {
  std::int64_t y, mo = 0, d, h, mi, sec;
  if (!detail::digits(s, 0, 4, y) || s.size() < 5 || s[4] != '-') return std::nullopt;
  std::size_t at;
  std::int64_t day;
  if (s.size() > 10 && s[7] == '-' && s[10] == 'T') {
    if (!detail::digits(s, 5, 2, mo) || !detail::digits(s, 8, 2, d)) return std::nullopt;
    static const int month_days[] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
    if (mo < 1 || mo > 12 || d < 1 || d > month_days[mo - 1] + (mo == 2 && detail::is_leap(y))) return std::nullopt;
    day = detail::days_from_civil(y, unsigned(mo), unsigned(d));
    at = 11;
  } else if (s.size() > 8 && s[8] == 'T') {
    if (!detail::digits(s, 5, 3, d) || d < 1 || d > 365 + detail::is_leap(y)) return std::nullopt;
    day = detail::days_from_civil(y, 1, 1) + d - 1;
    at = 9;
  } else {
    return std::nullopt;
  }
  if (!detail::digits(s, at, 2, h) || s.size() < at + 8 || s[at + 2] != ':' || !detail::digits(s, at + 3, 2, mi) ||
      s[at + 5] != ':' || !detail::digits(s, at + 6, 2, sec) || h > 23 || mi > 59 || sec > 60)
    return std::nullopt;
  std::size_t end = at + 8;
  double fraction = 0.0;
  if (end < s.size() && s[end] == '.') {
    std::size_t k = end + 1;
    while (k < s.size() && s[k] >= '0' && s[k] <= '9') ++k;
    if (k == end + 1) return std::nullopt;
    fraction = std::strtod(("0" + s.substr(end, k - end)).c_str(), nullptr);
    end = k;
  }
  if (end < s.size() && s[end] == 'Z') ++end;
  if (end != s.size()) return std::nullopt;
  return Epoch{day, double(h * 3600 + mi * 60 + sec) + fraction};
}

/// `epoch` + t_s as YYYY-MM-DDThh:mm:ss.ffffff (microseconds).
inline std::string format_epoch(const Epoch& epoch, double t_s) {
  const double total = epoch.second + t_s;
  std::int64_t day = epoch.day + std::int64_t(std::floor(total / 86400.0));
  std::int64_t micro = std::llround((total - 86400.0 * std::floor(total / 86400.0)) * 1e6);
  if (micro >= std::int64_t(86400) * 1000000) micro -= std::int64_t(86400) * 1000000, ++day;
  const auto ymd = detail::civil_from_days(day);
  const std::int64_t s = micro / 1000000;
  char buf[128];
  std::snprintf(buf, sizeof buf, "%04lld-%02lld-%02lldT%02lld:%02lld:%02lld.%06lld", (long long)ymd[0],
                (long long)ymd[1], (long long)ymd[2], (long long)(s / 3600), (long long)(s / 60 % 60),
                (long long)(s % 60), (long long)(micro % 1000000));
  return buf;
}

/// `s` in upper case (ASCII): CCSDS values compare without case.
inline std::string upper(std::string s) {
  for (char& c : s)
    if (c >= 'a' && c <= 'z') c = char(c - 'a' + 'A');
  return s;
}

/// The Earth-centred inertial frame a file names, as this project reads it:
/// EME2000 (J2000 is its older name), ICRF or GCRF, compared without case;
/// nullopt for any other frame. The three differ by the frame bias (about
/// 23 mas, 1.1e-7 rad, a constant rotation): the error equations see the
/// same dynamics in each (docs/model.md section 3).
inline std::optional<std::string> inertial_frame(const std::string& f) {
  const std::string u = upper(f);
  if (u == "EME2000" || u == "J2000") return std::string("EME2000");
  if (u == "ICRF" || u == "GCRF") return u;
  return std::nullopt;
}

/// What the inertial frames are, for messages.
constexpr const char* supported_frames = "EME2000 (or J2000), ICRF, GCRF: Earth-centred inertial";

/// Why `value` of `key` is not an inertial frame: Earth-fixed, of date, or
/// unknown; with what is supported.
inline std::string frame_refusal(const std::string& key, const std::string& value) {
  const std::string u = upper(value);
  const auto starts = [&](const char* p) { return u.rfind(p, 0) == 0; };
  std::string why = "not an inertial frame this tool reads";
  if (starts("ITRF") || starts("ITRS") || starts("IERS") || starts("ECEF") || starts("EFG") || starts("GTOD") ||
      starts("TIRS") || starts("CIRS") || u == "FIXED")
    why = "an Earth-fixed (rotating) frame";
  else if (u == "TOD" || u == "MOD" || u == "TEME" || starts("TOD") || starts("MOD"))
    why = "a frame of date (it precesses and nutates with the epoch)";
  return "unsupported " + key + " '" + value + "': " + why + " (supported: " + supported_frames + ")";
}

/// Whether a CENTER_NAME is the Earth (compared without case).
inline bool is_earth(const std::string& center) { return upper(center) == "EARTH"; }

/// Why a CENTER_NAME other than the Earth is refused.
inline std::string center_refusal(const std::string& value) {
  return "unsupported CENTER_NAME '" + value + "' (supported: EARTH, in any case): the gravity model and the "
         "injection orbit are the Earth's";
}

namespace detail {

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
inline std::vector<std::pair<std::string, int>> data_cells(const KvnLine& l) {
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
inline std::string read_header(KvnReader& rd, const std::string& version_key, const std::vector<std::string>& versions) {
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

/// Checks that metadata `key` is one of `valid`.
inline void expect_value(const KvnReader& rd, const std::map<std::string, KvnValue>& m, const std::string& key,
                         const std::vector<std::string>& valid) {
  const KvnValue& v = m.at(key);
  if (std::find(valid.begin(), valid.end(), v.value) == valid.end())
    rd.fail(v.line, v.column, "unsupported " + key + " '" + v.value + "' (supported: " + KvnReader::join(valid) + ")");
}

/// The same value of `key` in every segment.
inline void expect_same(const KvnReader& rd, const std::map<std::string, KvnValue>& m, const std::string& key,
                        std::optional<KvnValue>& first) {
  const KvnValue& v = m.at(key);
  if (!first) first = v;
  else if (first->value != v.value)
    rd.fail(v.line, v.column, "'" + key + "' is '" + v.value + "' here and '" + first->value + "' on line " +
                                  std::to_string(first->line) + "; every segment must agree");
}

/// A data line's epoch, checked against its segment's START_TIME and
/// STOP_TIME (to 1 microsecond).
inline Epoch data_epoch(const KvnReader& rd, const std::pair<std::string, int>& cell, int line, const Epoch& start,
                        const Epoch& stop) {
  const auto e = parse_epoch(cell.first);
  if (!e) rd.fail(line, cell.second, "the epoch must be a date such as 2026-12-14T09:30:00.000, not '" + cell.first + "'");
  if (seconds_between(start, *e) < -1e-6 || seconds_between(*e, stop) < -1e-6)
    rd.fail(line, cell.second, "the epoch " + cell.first + " is outside its segment's START_TIME to STOP_TIME");
  return *e;
}
}  // namespace detail

/// States read from an ephemeris (OEM, STK .e): each with its epoch and line.
struct OrbitEphemeris {
  std::vector<Epoch> epochs;
  std::vector<Vector3d> r_m, v_m_s;
  std::vector<std::optional<Vector3d>> a_m_s2;  ///< where the line gave one
  std::vector<int> lines;
  std::string frame, time_system;  ///< frame: as inertial_frame() names it
  int frame_line = 0;
};

/// Attitudes read from an attitude file (AEM, STK .a), as body to inertial
/// quaternions, with the body rate where the file gives one.
struct AttitudeEphemeris {
  std::vector<Epoch> epochs;
  std::vector<Eigen::Quaterniond> q_ib;
  std::vector<std::optional<Vector3d>> w_b;  ///< rad/s, body axes
  std::vector<int> lines, columns;  ///< of each epoch and of its first attitude cell
  std::string frame, time_system;
  int frame_line = 0, frame_column = 0;
};

/// Largest OEM or AEM accepted, bytes (as for a trajectory CSV).
constexpr std::size_t max_ccsds_bytes = max_trajectory_bytes;

namespace detail {
/// Why a file's quaternion is refused: its norm off 1 by more than
/// quaternion_norm_tolerance (sampled.hpp); nullopt when it is fine (it is
/// then normalised).
inline std::optional<std::string> quaternion_norm_problem(const Eigen::Quaterniond& q) {
  if (std::abs(q.norm() - 1.0) <= quaternion_norm_tolerance) return std::nullopt;
  char m[160];
  std::snprintf(m, sizeof m, "the quaternion's norm is %.10g, not 1 (to %g)", q.norm(), quaternion_norm_tolerance);
  return std::string(m);
}
}  // namespace detail

/// Parses OEM text (versions 1.0, 2.0 and 3.0); `name` is used in messages.
inline OrbitEphemeris parse_oem(const std::string& text, const std::string& name) {
  detail::KvnReader rd(text, name);
  detail::read_header(rd, "CCSDS_OEM_VERS", {"1.0", "2.0", "3.0"});
  OrbitEphemeris out;
  std::optional<detail::KvnValue> frame, time_system;
  const std::vector<std::string> keys = {"OBJECT_NAME", "OBJECT_ID", "CENTER_NAME", "REF_FRAME", "REF_FRAME_EPOCH",
                                         "TIME_SYSTEM", "START_TIME", "USEABLE_START_TIME", "USEABLE_STOP_TIME",
                                         "STOP_TIME", "INTERPOLATION", "INTERPOLATION_DEGREE"};
  while (!rd.done()) {
    rd.expect("META_START", "to begin a segment");
    auto meta = rd.block("metadata", "META_STOP", keys,
                         {"OBJECT_NAME", "OBJECT_ID", "CENTER_NAME", "REF_FRAME", "TIME_SYSTEM", "START_TIME", "STOP_TIME"});
    const detail::KvnValue& center = meta.at("CENTER_NAME");
    if (!is_earth(center.value)) rd.fail(center.line, center.column, center_refusal(center.value));
    detail::KvnValue& ref = meta.at("REF_FRAME");
    const auto inertial = inertial_frame(ref.value);
    if (!inertial) rd.fail(ref.line, ref.column, frame_refusal("REF_FRAME", ref.value));
    ref.value = *inertial;
    detail::expect_same(rd, meta, "REF_FRAME", frame);
    detail::expect_same(rd, meta, "TIME_SYSTEM", time_system);
    const Epoch start = rd.epoch(meta, "START_TIME"), stop = rd.epoch(meta, "STOP_TIME");
    while (!rd.done() && rd.peek().text != "META_START") {
      const detail::KvnLine& l = rd.next();
      if (l.text == "COVARIANCE_START") {  // covariances are not used: skipped
        while (!rd.done() && rd.peek().text != "COVARIANCE_STOP") rd.next();
        if (rd.done()) rd.fail(l.line, l.column, "COVARIANCE_START has no COVARIANCE_STOP");
        rd.next();
        continue;
      }
      const auto cells = detail::data_cells(l);
      if (cells.size() != 7 && cells.size() != 10)
        rd.fail(l.line, l.column, "an OEM data line is an epoch and 6 numbers (x y z km, vx vy vz km/s) or 9 (and ax ay "
                                  "az km/s^2), not " + std::to_string(cells.size() - 1) + " ('" + l.text + "')");
      out.epochs.push_back(detail::data_epoch(rd, cells[0], l.line, start, stop));
      static const char* names[] = {"X", "Y", "Z", "X_DOT", "Y_DOT", "Z_DOT", "X_DDOT", "Y_DDOT", "Z_DDOT"};
      double v[9];
      for (std::size_t k = 1; k < cells.size(); ++k) v[k - 1] = rd.number(cells[k], l.line, names[k - 1]);
      out.r_m.push_back(1e3 * Vector3d(v[0], v[1], v[2]));
      out.v_m_s.push_back(1e3 * Vector3d(v[3], v[4], v[5]));
      out.a_m_s2.push_back(cells.size() == 10 ? std::optional<Vector3d>(1e3 * Vector3d(v[6], v[7], v[8])) : std::nullopt);
      out.lines.push_back(l.line);
    }
  }
  if (!frame) rd.fail_end("the file has no segment (META_START ... META_STOP and data lines)");
  out.frame = frame->value;
  out.frame_line = frame->line;
  out.time_system = time_system->value;
  return out;
}

namespace detail {
/// An AEM attitude type: how many numbers follow a data line's epoch, and
/// what they are.
enum class AemForm { quaternion, quaternion_derivative, quaternion_rate, quaternion_angvel, euler, euler_derivative,
                     euler_angvel, spin };
struct AemType {
  const char* name;
  AemForm form;
  std::size_t numbers;
};
inline const std::vector<AemType>& aem_types() {
  static const std::vector<AemType> t = {
      {"QUATERNION", AemForm::quaternion, 4},
      {"QUATERNION/DERIVATIVE", AemForm::quaternion_derivative, 8},
      {"QUATERNION/RATE", AemForm::quaternion_rate, 7},
      {"QUATERNION/ANGVEL", AemForm::quaternion_angvel, 7},
      {"EULER_ANGLE", AemForm::euler, 3},
      {"EULER_ANGLE/RATE", AemForm::euler_derivative, 6},  // 1.0's name of 2.0's EULER_ANGLE/DERIVATIVE
      {"EULER_ANGLE/DERIVATIVE", AemForm::euler_derivative, 6},
      {"EULER_ANGLE/ANGVEL", AemForm::euler_angvel, 6},
      {"SPIN", AemForm::spin, 4}};
  return t;
}
inline bool is_quaternion(AemForm f) { return f <= AemForm::quaternion_angvel; }
inline bool is_euler(AemForm f) { return f >= AemForm::euler && f <= AemForm::euler_angvel; }
inline bool has_angvel(AemForm f) { return f == AemForm::quaternion_angvel || f == AemForm::euler_angvel; }
}  // namespace detail

/// Parses AEM text (versions 1.0 and 2.0); `name` is used in messages.
/// Every attitude type but SPIN/NUTATION and SPIN/NUTATION_MOM is read
/// (io/attitude_formats.hpp has the conventions); rates are kept where the
/// standard defines them as the body's motion: quaternion derivatives,
/// Euler-angle derivatives (EULER_ANGLE/RATE of 1.0), angular velocities
/// (ANGVEL, in ANGVEL_FRAME or RATE_FRAME) and the spin rate. The rates of
/// 1.0's QUATERNION/RATE are not used: the standard does not say whether
/// they are body rates or Euler-angle rates (Orekit reads the latter), so
/// the body rate is derived from the quaternions instead.
inline AttitudeEphemeris parse_aem(const std::string& text, const std::string& name) {
  detail::KvnReader rd(text, name);
  const std::string version = detail::read_header(rd, "CCSDS_AEM_VERS", {"1.0", "2.0"});
  const bool v1 = version == "1.0";
  AttitudeEphemeris out;
  std::optional<detail::KvnValue> frame, time_system;
  const std::vector<std::string> keys = {
      "OBJECT_NAME", "OBJECT_ID", "CENTER_NAME", "REF_FRAME_A", "REF_FRAME_B", "ATTITUDE_DIR", "TIME_SYSTEM",
      "START_TIME", "USEABLE_START_TIME", "USEABLE_STOP_TIME", "STOP_TIME", "ATTITUDE_TYPE", "QUATERNION_TYPE",
      "EULER_ROT_SEQ", "RATE_FRAME", "ANGVEL_FRAME", "INTERPOLATION_METHOD", "INTERPOLATION_DEGREE"};
  std::vector<std::string> type_names;
  for (const detail::AemType& t : detail::aem_types()) type_names.push_back(t.name);
  while (!rd.done()) {
    rd.expect("META_START", "to begin a segment");
    std::vector<std::string> required = {"OBJECT_NAME", "OBJECT_ID", "REF_FRAME_A", "REF_FRAME_B", "TIME_SYSTEM",
                                         "START_TIME", "STOP_TIME", "ATTITUDE_TYPE"};
    if (v1) required.push_back("ATTITUDE_DIR");  // 2.0 always runs from A to B
    auto meta = rd.block("metadata", "META_STOP", keys, required);
    // The type, spelt with a space or an underscore, in any case.
    const detail::KvnValue& type_value = meta.at("ATTITUDE_TYPE");
    std::string type_name = upper(type_value.value);
    std::replace(type_name.begin(), type_name.end(), ' ', '_');
    const auto type = std::find_if(detail::aem_types().begin(), detail::aem_types().end(),
                                   [&](const detail::AemType& t) { return type_name == t.name; });
    if (type == detail::aem_types().end()) {
      const bool nutation = type_name == "SPIN/NUTATION" || type_name == "SPIN/NUTATION_MOM";
      rd.fail(type_value.line, type_value.column,
              "unsupported ATTITUDE_TYPE '" + type_value.value + "'" +
                  (nutation ? " (a nutating spin is not read)" : "") + " (supported: " + detail::KvnReader::join(type_names) + ")");
    }
    const detail::AemForm form = type->form;
    const auto need = [&](const std::string& key, const std::string& why) -> const detail::KvnValue& {
      if (!meta.count(key))
        rd.fail(type_value.line, type_value.column, "ATTITUDE_TYPE " + std::string(type->name) + " needs '" + key + "' in the metadata (" + why + ")");
      return meta.at(key);
    };
    // Frames: one inertial, the other the body.
    const detail::KvnValue& a = meta.at("REF_FRAME_A");
    const detail::KvnValue& b = meta.at("REF_FRAME_B");
    const auto fa = inertial_frame(a.value), fb = inertial_frame(b.value);
    if (bool(fa) == bool(fb)) {
      const detail::KvnValue& bad = fa ? b : a;
      const std::string key = fa ? "REF_FRAME_B" : "REF_FRAME_A";
      rd.fail(bad.line, bad.column,
              fa ? "REF_FRAME_A ('" + a.value + "') and REF_FRAME_B ('" + b.value + "') are both inertial frames; one must be the body"
                 : "neither REF_FRAME_A ('" + a.value + "') nor REF_FRAME_B ('" + b.value +
                       "') is an inertial frame: one must be the inertial frame and the other the body; " +
                       frame_refusal(key, bad.value));
    }
    detail::KvnValue inertial = fa ? a : b;
    inertial.value = fa ? *fa : *fb;
    meta[fa ? "REF_FRAME_A" : "REF_FRAME_B"] = inertial;
    detail::expect_same(rd, meta, fa ? "REF_FRAME_A" : "REF_FRAME_B", frame);
    detail::expect_same(rd, meta, "TIME_SYSTEM", time_system);
    // The direction: A2B (2.0's only one) or B2A.
    bool a2b = true;
    if (meta.count("ATTITUDE_DIR")) {
      detail::expect_value(rd, meta, "ATTITUDE_DIR", {"A2B", "B2A"});
      a2b = meta.at("ATTITUDE_DIR").value == "A2B";
    }
    const bool to_body = a2b == bool(fa);
    // Quaternion order: 1.0 says; 2.0 writes QC last.
    bool scalar_first = false;
    if (detail::is_quaternion(form)) {
      if (v1) need("QUATERNION_TYPE", "FIRST or LAST: where the scalar QC stands");
      if (meta.count("QUATERNION_TYPE")) {
        detail::expect_value(rd, meta, "QUATERNION_TYPE", {"FIRST", "LAST"});
        scalar_first = meta.at("QUATERNION_TYPE").value == "FIRST";
      }
    }
    EulerSequence seq{};
    if (detail::is_euler(form)) {
      const detail::KvnValue& s = need("EULER_ROT_SEQ", "the axes of the three turns, such as 321 or ZYX");
      const auto parsed = parse_euler_sequence(s.value);
      if (!parsed)
        rd.fail(s.line, s.column, "EULER_ROT_SEQ '" + s.value + "' is not a rotation sequence (three axes 1, 2, 3 or X, Y, Z, "
                                  "no two consecutive the same: 121, 123, 131, 132, 212, 213, 231, 232, 312, 313, 321, 323)");
      seq = *parsed;
    } else if (form == detail::AemForm::spin) {
      seq = spin_sequence;
    }
    // The frame of an angular velocity: the direction's "to" frame or "from" frame.
    bool rate_in_to = true;
    if (detail::has_angvel(form)) {
      const std::string key = meta.count("ANGVEL_FRAME") || !meta.count("RATE_FRAME") ? "ANGVEL_FRAME" : "RATE_FRAME";
      const detail::KvnValue& f = need(key, "the frame of the angular velocity: REF_FRAME_A or REF_FRAME_B");
      const std::string u = upper(f.value);
      const bool is_a = u == "REF_FRAME_A" || u == upper(a.value) || (fa && inertial_frame(u) == fa);
      const bool is_b = u == "REF_FRAME_B" || u == upper(b.value) || (fb && inertial_frame(u) == fb);
      if (is_a == is_b)
        rd.fail(f.line, f.column, key + " '" + f.value + "' must name REF_FRAME_A ('" + a.value + "') or REF_FRAME_B ('" + b.value + "')");
      rate_in_to = is_b == a2b;
    }
    const Epoch start = rd.epoch(meta, "START_TIME"), stop = rd.epoch(meta, "STOP_TIME");
    rd.expect("DATA_START", "after META_STOP");
    const double deg = units::rad_per_deg;
    for (;;) {
      if (rd.done()) rd.fail_end("the data that follow DATA_START have no DATA_STOP");
      const detail::KvnLine& l = rd.next();
      if (l.text == "DATA_STOP") break;
      const auto cells = detail::data_cells(l);
      if (cells.size() != type->numbers + 1)
        rd.fail(l.line, l.column, "an AEM " + std::string(type->name) + " data line is an epoch and " +
                                      std::to_string(type->numbers) + " numbers, not " + std::to_string(cells.size() - 1) +
                                      " ('" + l.text + "')");
      out.epochs.push_back(detail::data_epoch(rd, cells[0], l.line, start, stop));
      double c[8];
      for (std::size_t k = 0; k < type->numbers; ++k)
        c[k] = rd.number(cells[k + 1], l.line, "attitude value " + std::to_string(k + 1));
      DirectedAttitude att;
      Eigen::Quaterniond q_ib_raw, dq_raw;
      bool from_dq = false;
      if (detail::is_quaternion(form)) {
        const Eigen::Quaterniond q = scalar_first ? Eigen::Quaterniond(c[0], c[1], c[2], c[3]) : Eigen::Quaterniond(c[3], c[0], c[1], c[2]);
        if (const auto problem = detail::quaternion_norm_problem(q)) rd.fail(l.line, cells[1].second, *problem);
        att.T = q.normalized().toRotationMatrix().transpose();  // X_to = R(q)^T X_from
        if (form == detail::AemForm::quaternion_derivative) {
          const Eigen::Quaterniond dq = scalar_first ? Eigen::Quaterniond(c[4], c[5], c[6], c[7]) : Eigen::Quaterniond(c[7], c[4], c[5], c[6]);
          // Body to inertial is q (to the body) or its conjugate.
          q_ib_raw = to_body ? q : q.conjugate();
          dq_raw = to_body ? dq : dq.conjugate();
          from_dq = true;
        }
      } else {
        const Vector3d angles = form == detail::AemForm::spin ? spin_angles(c[0] * deg, c[1] * deg, c[2] * deg)
                                                              : Vector3d(c[0] * deg, c[1] * deg, c[2] * deg);
        att.T = euler_transform(seq, angles);
        if (form == detail::AemForm::euler_derivative) att.w_to = euler_rate(seq, angles, Vector3d(c[3] * deg, c[4] * deg, c[5] * deg));
        if (form == detail::AemForm::spin) att.w_to = Vector3d(0, 0, c[3] * deg);  // about the body's z: the spin axis holds still
      }
      if (detail::has_angvel(form)) {  // the last three numbers, in the direction's "to" or "from" axes
        const std::size_t r = type->numbers - 3;
        const Vector3d w(c[r] * deg, c[r + 1] * deg, c[r + 2] * deg);
        att.w_to = rate_in_to ? w : Vector3d(att.T * w);
      }
      BodyAttitude body = body_attitude(att, to_body);
      if (from_dq) body.w_b = quaternion_rate(q_ib_raw, dq_raw);
      if (form == detail::AemForm::spin && !to_body) body.w_b.reset();  // a spin of the inertial frame: derived instead
      out.q_ib.push_back(body.q_ib);
      out.w_b.push_back(body.w_b);
      out.lines.push_back(l.line);
      out.columns.push_back(cells[1].second);
    }
  }
  if (!frame) rd.fail_end("the file has no segment (META_START ... META_STOP, DATA_START ... DATA_STOP)");
  out.frame = frame->value;
  out.frame_line = frame->line;
  out.time_system = time_system->value;
  return out;
}

namespace detail {
/// Value at t of the cubic through the (up to) four of `n` nodes nearest t
/// in the run [lo, hi): y(m) gives node m's value.
template <typename Y, typename Value>
Y local_cubic(const std::vector<double>& times, std::size_t lo, std::size_t hi, double t, Value&& y) {
  const std::size_t right = std::size_t(std::upper_bound(times.begin() + lo, times.begin() + hi, t) - times.begin());
  const std::size_t a = right > lo ? right - 1 : lo;
  const std::size_t first = strapdown::detail::window(a, 4, lo, hi), n = std::min<std::size_t>(4, hi - lo);
  std::vector<double> x;
  std::vector<Y> v;
  for (std::size_t m = first; m < first + n; ++m) x.push_back(times[m] - t), v.push_back(y(m));
  return strapdown::detail::lagrange_coefficients(x, v)[0];
}

/// The run [lo, hi) of a sample list split at its repeated times that holds
/// t, taking the run that ends at t (`before`) or starts there.
inline std::pair<std::size_t, std::size_t> run_of(const std::vector<std::pair<std::size_t, std::size_t>>& runs,
                                                  const std::vector<double>& times, double t, bool before) {
  for (const auto& r : runs) {
    const double a = times[r.first], b = times[r.second - 1];
    if (t >= a && t <= b && !(before ? t == a && r.first != 0 : t == b && r.second != times.size())) return r;
  }
  return runs.back();
}

/// Checks one file's samples (times, norms, events) and reports at its line.
template <typename Column>
void check_file(const std::vector<TrajectorySampled>& s, const std::string& name, const std::vector<int>& lines,
                Column&& column) {
  try {
    check_samples(s, false);
  } catch (const TrajectoryError& e) {
    const int l = e.sample < lines.size() ? lines[e.sample] : (lines.empty() ? 0 : lines.back());
    throw ConfigError(name, l, e.sample < lines.size() ? column(e.sample, e.text) : 1, e.text);
  }
}
}  // namespace detail

/// An OEM and an AEM merged into trajectory samples (f and w left to be
/// derived) on the union of their epochs. Each file's values are taken at
/// its own samples and interpolated at the other's by a cubic through the
/// four nearest samples between its events: positions and velocities by
/// the Hermite polynomial through both (degree 7), attitudes (and given
/// rates) by cubics, the attitude as rotation vectors relative to the nearest
/// sample (exact for a constant-rate rotation). A time repeated in either
/// file is an event of the merged trajectory. `dvdt` holds the OEM's
/// accelerations at the samples where it gave them.
struct MergedEphemeris {
  TrajectoryFile file;  ///< has_outputs = false; lines are the OEM's (0 where it has no sample)
  std::vector<std::optional<Vector3d>> dvdt;  ///< the OEM's accelerations, where given
  std::vector<std::optional<Vector3d>> w_b;   ///< the AEM's body rates, where given
};

namespace detail {
/// The first n samples of an ephemeris (every per-sample vector cut).
inline OrbitEphemeris first_samples(OrbitEphemeris e, std::size_t n) {
  e.epochs.resize(n), e.r_m.resize(n), e.v_m_s.resize(n), e.lines.resize(n);
  if (e.a_m_s2.size() > n) e.a_m_s2.resize(n);
  return e;
}
inline AttitudeEphemeris first_samples(AttitudeEphemeris e, std::size_t n) {
  e.epochs.resize(n), e.q_ib.resize(n), e.lines.resize(n);
  if (e.w_b.size() > n) e.w_b.resize(n);
  if (e.columns.size() > n) e.columns.resize(n);
  return e;
}
}  // namespace detail

/// With `end_s` (injection, s from the orbit's first epoch; NaN: the last
/// sample), the two files need only cover the flight up to it: the one
/// that runs on is cut after its last sample within the other's span
/// (GMAT writes a day's orbit and a shorter attitude, say). Without it,
/// both must end together.
inline MergedEphemeris merge_ephemerides(const OrbitEphemeris& oem_in, const std::string& oem_name,
                                         const AttitudeEphemeris& aem_in, const std::string& aem_name,
                                         double end_s = std::numeric_limits<double>::quiet_NaN()) {
  // Each file's own checks first, at its own lines.
  std::vector<double> to, ta;
  if (oem_in.epochs.empty()) throw ConfigError(oem_name, 0, 0, "the file has no data lines");
  if (aem_in.epochs.empty()) throw ConfigError(aem_name, 0, 0, "the file has no data lines");
  constexpr double same_time_s = 1e-6;
  const Epoch origin = oem_in.epochs.front();
  std::size_t keep_o = oem_in.epochs.size(), keep_a = aem_in.epochs.size();
  if (!std::isnan(end_s)) {  // cut each file after the other's last sample
    const double last_o = seconds_between(origin, oem_in.epochs.back()), last_a = seconds_between(origin, aem_in.epochs.back());
    // An event at the cut (GMAT's orbit has its impulsive burn where the
    // attitude ends) keeps the sample before it: the flight ends there.
    const auto within = [&](const std::vector<Epoch>& e, double last) {
      std::size_t n = 0;
      while (n < e.size() && seconds_between(origin, e[n]) <= last + same_time_s) ++n;
      if (n < e.size() && n >= 2 && std::abs(seconds_between(e[n - 2], e[n - 1])) <= same_time_s) --n;
      return n;
    };
    if (end_s <= std::min(last_o, last_a) + same_time_s) {
      keep_o = within(oem_in.epochs, last_a);
      keep_a = within(aem_in.epochs, last_o);
    }
  }
  std::optional<OrbitEphemeris> oem_cut;  // a copy only of a file that is cut
  std::optional<AttitudeEphemeris> aem_cut;
  if (keep_o < oem_in.epochs.size()) oem_cut = detail::first_samples(oem_in, keep_o);
  if (keep_a < aem_in.epochs.size()) aem_cut = detail::first_samples(aem_in, keep_a);
  const OrbitEphemeris& oem = oem_cut ? *oem_cut : oem_in;
  const AttitudeEphemeris& aem = aem_cut ? *aem_cut : aem_in;
  std::vector<TrajectorySampled> so(oem.epochs.size()), sa(aem.epochs.size());
  for (std::size_t i = 0; i < so.size(); ++i)
    so[i].t_s = seconds_between(origin, oem.epochs[i]), so[i].r_i = oem.r_m[i], so[i].v_i = oem.v_m_s[i], to.push_back(so[i].t_s);
  detail::check_file(so, oem_name, oem.lines, [](std::size_t, const std::string&) { return 1; });
  for (std::size_t i = 0; i < sa.size(); ++i)
    sa[i].t_s = seconds_between(origin, aem.epochs[i]), sa[i].q_ib = aem.q_ib[i], ta.push_back(sa[i].t_s);
  detail::check_file(sa, aem_name, aem.lines, [&](std::size_t i, const std::string& text) {
    return text.find("quaternion") != std::string::npos ? aem.columns[i] : 1;
  });
  if (oem.frame != aem.frame)
    throw ConfigError(aem_name, aem.frame_line, 1, "the attitude is given against " + aem.frame + " and the orbit (" +
                                                       oem_name + ") in " + oem.frame + "; both must use the same frame");
  if (oem.time_system != aem.time_system)
    throw ConfigError(aem_name, 0, 0, "TIME_SYSTEM is " + aem.time_system + " here and " + oem.time_system + " in " +
                                          oem_name + "; both must use the same");
  if (std::abs(to.front() - ta.front()) > same_time_s || std::abs(to.back() - ta.back()) > same_time_s) {
    char m[320];
    std::snprintf(m, sizeof m, "covers %.6f s to %.6f s from the orbit's first epoch, the orbit (%s) 0 s to %.6f s; "
                               "the two files must cover the same span (or both up to trajectory.end_s)",
                  ta.front(), ta.back(), oem_name.c_str(), to.back());
    throw ConfigError(aem_name, aem.lines.back(), 1, m);
  }
  ta.front() = to.front(), ta.back() = to.back();  // the ends agree to 1 us: make them equal

  // The merged times: every time of either file, a repeated one twice.
  std::map<double, int> count;  // time -> rows (1, or 2 for an event)
  auto add = [&](const std::vector<double>& t) {
    std::map<double, int> own;
    for (double x : t) ++own[x];
    for (const auto& [x, n] : own) {
      auto near = count.lower_bound(x - same_time_s);
      const double key = near != count.end() && std::abs(near->first - x) <= same_time_s ? near->first : x;
      count[key] = std::max(count[key], n);
    }
  };
  add(to);
  add(ta);
  // Each file's runs between its events (the ends' 1 us adjustment above
  // makes or breaks no repeated time: an event is never at an end).
  const auto oem_runs = strapdown::detail::runs(so), aem_runs = strapdown::detail::runs(sa);
  MergedEphemeris out;
  out.file.has_outputs = false;
  // The sample of the run at x (to 1 us), if there is one: the nearest by
  // binary search, the times being sorted.
  auto exact = [&](const std::vector<double>& t, std::pair<std::size_t, std::size_t> run, double x) -> std::optional<std::size_t> {
    const auto first = t.begin() + std::ptrdiff_t(run.first), last = t.begin() + std::ptrdiff_t(run.second);
    const auto at = std::lower_bound(first, last, x - same_time_s);
    if (at != last && std::abs(*at - x) <= same_time_s) return std::size_t(at - t.begin());
    return std::nullopt;
  };
  for (const auto& [t, rows] : count)
    for (int row = 0; row < rows; ++row) {
      const bool before = rows == 2 && row == 0;
      TrajectorySampled s;
      s.t_s = t;
      const auto ro = detail::run_of(oem_runs, to, t, before);
      if (const auto m = exact(to, ro, t)) {
        s.r_i = oem.r_m[*m], s.v_i = oem.v_m_s[*m];
        out.dvdt.push_back(oem.a_m_s2[*m]);
        out.file.lines.push_back(oem.lines[*m]);
      } else {
        // Hermite through R and V at the four nearest samples (degree 7).
        const std::size_t right = std::size_t(std::upper_bound(to.begin() + std::ptrdiff_t(ro.first),
                                                               to.begin() + std::ptrdiff_t(ro.second), t) - to.begin());
        std::vector<double> tn;
        std::vector<Vector3d> rn, vn;
        for (std::size_t k : strapdown::detail::nearest(right > ro.first ? right - 1 : ro.first, 4, ro.first, ro.second, false))
          tn.push_back(to[k]), rn.push_back(oem.r_m[k]), vn.push_back(oem.v_m_s[k]);
        const auto h = strapdown::detail::hermite_at(tn, rn, vn, t);
        s.r_i = h[0], s.v_i = h[1];
        out.dvdt.push_back(std::nullopt);
        out.file.lines.push_back(0);
      }
      const auto ra = detail::run_of(aem_runs, ta, t, before);
      if (const auto m = exact(ta, ra, t)) {
        s.q_ib = aem.q_ib[*m].normalized();
        out.w_b.push_back(*m < aem.w_b.size() ? aem.w_b[*m] : std::nullopt);
      } else {
        // Given rates interpolated like the attitude, where the run has them all.
        bool rates = aem.w_b.size() == aem.q_ib.size();
        for (std::size_t k = ra.first; rates && k < ra.second; ++k) rates = bool(aem.w_b[k]);
        out.w_b.push_back(rates ? std::optional<Vector3d>(detail::local_cubic<Vector3d>(
                                      ta, ra.first, ra.second, t, [&](std::size_t k) { return *aem.w_b[k]; }))
                                : std::nullopt);
        const std::size_t right = std::size_t(std::upper_bound(ta.begin() + ra.first, ta.begin() + ra.second, t) - ta.begin());
        const std::size_t ref = (right < ra.second && (right == ra.first || ta[right] - t < t - ta[right - 1])) ? right : right - 1;
        const Eigen::Quaterniond q0 = aem.q_ib[ref].normalized();
        const Vector3d phi = detail::local_cubic<Vector3d>(ta, ra.first, ra.second, t, [&](std::size_t k) {
          return so3::log(Eigen::Quaterniond(q0.conjugate() * aem.q_ib[k].normalized()));
        });
        s.q_ib = Eigen::Quaterniond(q0.toRotationMatrix() * so3::exp(phi)).normalized();
      }
      out.file.samples.push_back(s);
    }
  return out;
}

/// Reads an OEM and an AEM and merges them (merge_ephemerides).
inline MergedEphemeris read_ephemerides(const std::string& oem_path, const std::string& aem_path) {
  const TextFileKind oem_kind{"orbit ephemeris (OEM)", ", the limit for an OEM", "CCSDS OEM"};
  const TextFileKind aem_kind{"attitude ephemeris (AEM)", ", the limit for an AEM", "CCSDS AEM"};
  const OrbitEphemeris oem = parse_oem(read_text_file(oem_path, max_ccsds_bytes, oem_kind), oem_path);
  const AttitudeEphemeris aem = parse_aem(read_text_file(aem_path, max_ccsds_bytes, aem_kind), aem_path);
  return merge_ephemerides(oem, oem_path, aem, aem_path);
}

/// Samples as an OEM (positions km, velocities km/s, EME2000, UTC), times
/// counted from `epoch`; a repeated time is written twice. With `dvdt` (one
/// per sample, m/s^2) each line also carries the acceleration.
inline std::string ccsds_oem(const std::vector<TrajectorySampled>& samples, const Epoch& epoch,
                             const std::vector<Vector3d>& dvdt = {}, const std::string& object = "STRAPDOWN NOMINAL") {
  std::string out = "CCSDS_OEM_VERS = 2.0\nCREATION_DATE = " + format_epoch(epoch, 0.0) +
                    "\nORIGINATOR = strapdown\n\nMETA_START\nOBJECT_NAME = " + object +
                    "\nOBJECT_ID = 0000-000A\nCENTER_NAME = EARTH\nREF_FRAME = EME2000\nTIME_SYSTEM = UTC\nSTART_TIME = " +
                    format_epoch(epoch, samples.front().t_s) + "\nSTOP_TIME = " + format_epoch(epoch, samples.back().t_s) +
                    "\nMETA_STOP\n\n";
  for (const TrajectorySampled& s : samples) {
    out += format_epoch(epoch, s.t_s);
    for (int k = 0; k < 3; ++k) out += ' ' + format_number(s.r_i(k) / 1e3);
    for (int k = 0; k < 3; ++k) out += ' ' + format_number(s.v_i(k) / 1e3);
    if (!dvdt.empty())
      for (int k = 0; k < 3; ++k) out += ' ' + format_number(dvdt[std::size_t(&s - samples.data())](k) / 1e3);
    out += '\n';
  }
  return out;
}

/// Samples' attitudes as an AEM: from EME2000 to SC_BODY_1 (A2B), scalar
/// first, so each line's quaternion is q_ib itself (X_B = R(q)^T X_A).
inline std::string ccsds_aem(const std::vector<TrajectorySampled>& samples, const Epoch& epoch,
                             const std::string& object = "STRAPDOWN NOMINAL") {
  std::string out = "CCSDS_AEM_VERS = 1.0\nCREATION_DATE = " + format_epoch(epoch, 0.0) +
                    "\nORIGINATOR = strapdown\n\nMETA_START\nOBJECT_NAME = " + object +
                    "\nOBJECT_ID = 0000-000A\nREF_FRAME_A = EME2000\nREF_FRAME_B = SC_BODY_1\nATTITUDE_DIR = A2B\n"
                    "TIME_SYSTEM = UTC\nSTART_TIME = " +
                    format_epoch(epoch, samples.front().t_s) + "\nSTOP_TIME = " + format_epoch(epoch, samples.back().t_s) +
                    "\nATTITUDE_TYPE = QUATERNION\nQUATERNION_TYPE = FIRST\nMETA_STOP\n\nDATA_START\n";
  for (const TrajectorySampled& s : samples) {
    out += format_epoch(epoch, s.t_s);
    for (double c : {s.q_ib.w(), s.q_ib.x(), s.q_ib.y(), s.q_ib.z()}) out += ' ' + format_number(c);
    out += '\n';
  }
  return out + "DATA_STOP\n";
}

}  // namespace strapdown::io
