// STK's ephemeris (.e) and attitude (.a) files (io/stk.hpp).

#include "kvn.hpp"

#include "strapdown/io/attitude_formats.hpp"
#include "strapdown/io/stk.hpp"
#include "strapdown/nominal/sampled.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace strapdown::io {

namespace detail {
namespace {

/// Parses STK's date "1 Jun 2002 12:00:00.000000" (UTCG).
std::optional<Epoch> parse_stk_date(const std::string& s) {
  static const char* months[] = {"JAN", "FEB", "MAR", "APR", "MAY", "JUN", "JUL", "AUG", "SEP", "OCT", "NOV", "DEC"};
  const std::vector<std::pair<std::string, int>> cells = data_cells({0, s, 1});
  if (cells.size() != 4) return std::nullopt;
  char* end = nullptr;
  const long day = std::strtol(cells[0].first.c_str(), &end, 10);
  if (*end) return std::nullopt;
  const std::string mon = upper(cells[1].first);
  int m = 0;
  while (m < 12 && mon != months[m]) ++m;
  if (m == 12) return std::nullopt;
  const long year = std::strtol(cells[2].first.c_str(), &end, 10);
  if (*end || cells[2].first.size() != 4) return std::nullopt;
  char iso[64];
  std::snprintf(iso, sizeof iso, "%04ld-%02d-%02ldT", year, m + 1, day);
  return parse_epoch(iso + cells[3].first);
}

/// The lines of an STK file: the version line, then the block's keyword
/// lines and data, comments and blank lines dropped.
struct StkBlock {
  std::map<std::string, KvnValue> keys;       ///< keyword -> value (rest of the line)
  std::vector<double> boundaries;             ///< SegmentBoundaryTimes
  std::vector<int> boundary_lines;
  KvnValue format;                            ///< the data format keyword
  std::vector<KvnLine> data;
};

StkBlock read_stk_block(const std::string& text, const std::string& name, const std::string& block,
                               const std::vector<std::string>& keywords, const std::vector<std::string>& formats) {
  KvnReader rd(text, name);  // trims lines, drops COMMENT lines (never in STK) and blank ones
  std::vector<KvnLine> lines;
  while (!rd.done()) {
    const KvnLine& l = rd.next();
    if (l.text[0] != '#') lines.push_back(l);
  }
  const auto fail = [&](const KvnLine& l, const std::string& m) { throw ConfigError(name, l.line, l.column, m); };
  if (lines.empty()) throw ConfigError(name, 0, 0, "the file is empty; expected 'stk.v.N.M' and BEGIN " + block);
  if (lines[0].text.rfind("stk.v.", 0) != 0)
    fail(lines[0], "the first line must be STK's version, such as 'stk.v.11.0', not '" + lines[0].text + "'");
  std::size_t at = 1;
  const auto word_rest = [](const KvnLine& l) {
    const std::size_t e = l.text.find_first_of(" \t");
    const std::string w = l.text.substr(0, e);
    const std::size_t vb = e == std::string::npos ? std::string::npos : l.text.find_first_not_of(" \t", e);
    return std::make_pair(w, KvnValue{vb == std::string::npos ? "" : l.text.substr(vb), l.line,
                                      l.column + int(vb == std::string::npos ? l.text.size() : vb)});
  };
  if (at >= lines.size() || upper(lines[at].text) != upper("BEGIN " + block))
    fail(at < lines.size() ? lines[at] : lines.back(), "expected 'BEGIN " + block + "' after the version line");
  ++at;
  StkBlock out;
  for (; at < lines.size(); ++at) {
    const KvnLine& l = lines[at];
    const auto [word, value] = word_rest(l);
    if (upper(l.text) == "BEGIN SEGMENTBOUNDARYTIMES") {
      for (++at; at < lines.size() && upper(lines[at].text) != "END SEGMENTBOUNDARYTIMES"; ++at) {
        const auto cells = data_cells(lines[at]);
        for (const auto& c : cells) out.boundaries.push_back(rd.number(c, lines[at].line, "a segment boundary time")),
                                    out.boundary_lines.push_back(lines[at].line);
      }
      if (at >= lines.size()) fail(l, "BEGIN SegmentBoundaryTimes has no END SegmentBoundaryTimes");
      continue;
    }
    if (std::find(formats.begin(), formats.end(), word) != formats.end()) {
      out.format = {word, l.line, l.column};
      for (++at; at < lines.size() && upper(lines[at].text) != upper("END " + block); ++at) out.data.push_back(lines[at]);
      if (at >= lines.size()) fail(l, "the data that follow " + word + " have no 'END " + block + "'");
      return out;
    }
    if (word.rfind("Ephemeris", 0) == 0 || word.rfind("Attitude", 0) == 0)
      fail(l, "unsupported data format '" + word + "' (supported: " + KvnReader::join(formats) + ")");
    if (std::find(keywords.begin(), keywords.end(), word) == keywords.end())
      fail(l, "unsupported keyword '" + word + "' in the " + block + " block (supported: " + KvnReader::join(keywords) +
                  ", then one of " + KvnReader::join(formats) + ")");
    if (out.keys.count(word)) fail(l, "'" + word + "' appears twice");
    out.keys[word] = value;
  }
  throw ConfigError(name, lines.back().line, 1, "the file has no data (one of " + KvnReader::join(formats) + ")");
}

/// ScenarioEpoch, required.
Epoch stk_epoch(const StkBlock& b, const std::string& name, int last_line) {
  if (!b.keys.count("ScenarioEpoch")) throw ConfigError(name, last_line, 1, "the file has no ScenarioEpoch (required: the times count from it)");
  const KvnValue& v = b.keys.at("ScenarioEpoch");
  const auto e = parse_stk_date(v.value);
  if (!e) throw ConfigError(name, v.line, v.column, "ScenarioEpoch must be a date such as '1 Jun 2002 12:00:00.000', not '" + v.value + "'");
  return *e;
}

/// An inertial CoordinateSystem or CoordinateAxes, canonical name.
std::string stk_frame(const StkBlock& b, const std::string& key, const std::string& name, int last_line) {
  if (!b.keys.count(key)) throw ConfigError(name, last_line, 1, "the file has no " + key + " (required; supported: J2000, ICRF, Inertial)");
  const KvnValue& v = b.keys.at(key);
  const std::string u = upper(v.value);
  if (u == "J2000" || u == "INERTIAL") return "EME2000";  // STK's Inertial axes of the Earth are J2000's
  if (u == "ICRF") return "ICRF";
  throw ConfigError(name, v.line, v.column, "unsupported " + key + " '" + v.value +
                                                "' (supported: J2000, ICRF, Inertial: Earth-centred inertial; Fixed, "
                                                "TrueOfDate, MeanOfDate, TEMEOfDate and custom frames are not)");
}

/// What both kinds of STK file share: the epoch, the inertial frame of
/// `frame_key` (CoordinateSystem or CoordinateAxes) and the time scale (UTCG).
struct StkHeader {
  Epoch epoch;
  std::string frame;
  int frame_line = 0;
};
StkHeader stk_header(const StkBlock& b, const KvnReader& rd, const std::string& frame_key) {
  const int last = b.format.line;
  StkHeader h{stk_epoch(b, rd.name(), last), stk_frame(b, frame_key, rd.name(), last), b.keys.at(frame_key).line};
  if (b.keys.count("TimeScale")) {
    const KvnValue& v = b.keys.at("TimeScale");
    if (upper(v.value) != "UTCG" && upper(v.value) != "UTC")
      rd.fail(v.line, v.column, "unsupported TimeScale '" + v.value + "' (supported: UTCG)");
  }
  return h;
}

/// A data line's numbers.
std::vector<double> stk_numbers(const KvnReader& rd, const KvnLine& l, std::size_t n, const std::string& format,
                                       const std::string& what) {
  const auto cells = data_cells(l);
  if (cells.size() != n)
    rd.fail(l.line, l.column, "a " + format + " line is " + what + ": " + std::to_string(n) + " numbers, not " +
                                  std::to_string(cells.size()) + " ('" + l.text + "')");
  std::vector<double> v;
  for (std::size_t k = 0; k < n; ++k) v.push_back(rd.number(cells[k], l.line, k == 0 ? "the time" : "value " + std::to_string(k)));
  return v;
}

}  // namespace
}  // namespace detail

OrbitEphemeris parse_stk_ephemeris(const std::string& text, const std::string& name, bool* velocity_derived) {
  const std::vector<std::string> formats = {"EphemerisTimePos", "EphemerisTimePosVel", "EphemerisTimePosVelAcc"};
  const detail::StkBlock b = detail::read_stk_block(
      text, name, "Ephemeris",
      {"NumberOfEphemerisPoints", "ScenarioEpoch", "InterpolationMethod", "InterpolationOrder", "InterpolationSamplesM1",
       "DistanceUnit", "CentralBody", "CoordinateSystem", "CoordinateSystemEpoch", "BlockingFactor", "TimeScale"},
      formats);
  const detail::KvnReader rd(text, name);
  const detail::StkHeader h = detail::stk_header(b, rd, "CoordinateSystem");
  const Epoch epoch = h.epoch;
  OrbitEphemeris out;
  out.frame = h.frame, out.frame_line = h.frame_line, out.time_system = "UTC";
  if (b.keys.count("CentralBody") && !is_earth(b.keys.at("CentralBody").value))
    rd.fail(b.keys.at("CentralBody").line, b.keys.at("CentralBody").column,
            "unsupported CentralBody '" + b.keys.at("CentralBody").value + "' (supported: Earth)");
  double unit = 1.0;
  if (b.keys.count("DistanceUnit")) {
    const detail::KvnValue& u = b.keys.at("DistanceUnit");
    if (upper(u.value) == "KILOMETERS") unit = 1e3;
    else if (upper(u.value) != "METERS") rd.fail(u.line, u.column, "unsupported DistanceUnit '" + u.value + "' (supported: Meters, Kilometers)");
  }
  const std::size_t n = b.format.value == "EphemerisTimePos" ? 4 : b.format.value == "EphemerisTimePosVel" ? 7 : 10;
  const char* what = n == 4 ? "time x y z" : n == 7 ? "time x y z vx vy vz" : "time x y z vx vy vz ax ay az";
  for (const detail::KvnLine& l : b.data) {
    const std::vector<double> v = detail::stk_numbers(rd, l, n, b.format.value, what);
    out.epochs.push_back(Epoch{epoch.day, epoch.second + v[0]});
    out.r_m.push_back(unit * Vector3d(v[1], v[2], v[3]));
    out.v_m_s.push_back(n > 4 ? Vector3d(unit * Vector3d(v[4], v[5], v[6])) : Vector3d::Zero());
    out.a_m_s2.push_back(n == 10 ? std::optional<Vector3d>(unit * Vector3d(v[7], v[8], v[9])) : std::nullopt);
    out.lines.push_back(l.line);
  }
  if (out.epochs.empty()) rd.fail(b.format.line, b.format.column, "the file has no data lines after " + b.format.value);
  // Interior segment boundaries are repeated times; the ends need not be.
  std::vector<double> t;
  for (const Epoch& e : out.epochs) t.push_back(seconds_between(epoch, e));
  for (std::size_t k = 0; k < b.boundaries.size(); ++k) {
    const double x = b.boundaries[k];
    const std::size_t count = std::size_t(std::count_if(t.begin(), t.end(), [&](double y) { return std::abs(y - x) <= 1e-9; }));
    const bool end = std::abs(x - t.front()) <= 1e-9 || std::abs(x - t.back()) <= 1e-9;
    if (count != 2 && !(end && count == 1)) {
      char m[200];
      std::snprintf(m, sizeof m, "the segment boundary at %.9g s has %zu data lines at that time; an interior boundary "
                                 "has two (the states just before and just after)", x, count);
      rd.fail(b.boundary_lines[k], 1, m);
    }
  }
  if (n == 4) {
    // Velocities from the positions: the derivative of the polynomial
    // through the five nearest positions between repeated times.
    std::vector<TrajectorySampled> s(t.size());
    for (std::size_t i = 0; i < s.size(); ++i) s[i].t_s = t[i], s[i].r_i = out.r_m[i];
    for (const auto& [lo, hi] : strapdown::detail::runs(s))
      for (std::size_t j = lo; j < hi; ++j)
        out.v_m_s[j] = hi - lo < 2 ? Vector3d::Zero()
                                   : strapdown::detail::sample_derivative(s, j, lo, hi, [&](std::size_t m) { return s[m].r_i; });
  }
  if (velocity_derived) *velocity_derived = n == 4;
  return out;
}

AttitudeEphemeris parse_stk_attitude(const std::string& text, const std::string& name) {
  const std::vector<std::string> formats = {"AttitudeTimeQuaternions", "AttitudeTimeQuatScalarFirst", "AttitudeTimeEulerAngles"};
  const detail::StkBlock b = detail::read_stk_block(
      text, name, "Attitude",
      {"NumberOfAttitudePoints", "ScenarioEpoch", "BlockingFactor", "InterpolationMethod", "InterpolationOrder",
       "CentralBody", "CoordinateAxes", "CoordinateAxesEpoch", "Sequence", "TimeScale"},
      formats);
  const detail::KvnReader rd(text, name);
  const detail::StkHeader h = detail::stk_header(b, rd, "CoordinateAxes");
  const Epoch epoch = h.epoch;
  AttitudeEphemeris out;
  out.frame = h.frame, out.frame_line = h.frame_line, out.time_system = "UTC";
  const bool euler = b.format.value == "AttitudeTimeEulerAngles";
  EulerSequence seq{};
  if (euler) {
    if (!b.keys.count("Sequence")) rd.fail(b.format.line, b.format.column, "AttitudeTimeEulerAngles needs 'Sequence' (such as 321 or 313)");
    const detail::KvnValue& v = b.keys.at("Sequence");
    const auto s = parse_euler_sequence(v.value);
    if (!s) rd.fail(v.line, v.column, "Sequence '" + v.value + "' is not a rotation sequence (such as 321, 313, 123)");
    seq = *s;
  }
  const bool scalar_first = b.format.value == "AttitudeTimeQuatScalarFirst";
  const double deg = units::rad_per_deg;
  for (const detail::KvnLine& l : b.data) {
    const std::vector<double> v = detail::stk_numbers(rd, l, euler ? 4 : 5, b.format.value, euler ? "time and three angles (deg)" : "time and a quaternion");
    DirectedAttitude att;
    if (euler) {
      att.T = euler_transform(seq, Vector3d(v[1], v[2], v[3]) * deg);
    } else {
      const Eigen::Quaterniond q = scalar_first ? Eigen::Quaterniond(v[1], v[2], v[3], v[4]) : Eigen::Quaterniond(v[4], v[1], v[2], v[3]);
      if (const auto problem = detail::quaternion_norm_problem(q)) rd.fail(l.line, l.column, *problem);
      att.T = q.normalized().toRotationMatrix().transpose();
    }
    out.epochs.push_back(Epoch{epoch.day, epoch.second + v[0]});
    out.q_ib.push_back(body_attitude(att, true).q_ib);  // from the reference axes to the body
    out.w_b.push_back(std::nullopt);
    out.lines.push_back(l.line);
    out.columns.push_back(l.column);
  }
  if (out.epochs.empty()) rd.fail(b.format.line, b.format.column, "the file has no data lines after " + b.format.value);
  return out;
}

}  // namespace strapdown::io
