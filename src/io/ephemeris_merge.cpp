// An ephemeris and an attitude merged into trajectory samples
// (io/ccsds.hpp: merge_ephemerides).

#include "strapdown/errors.hpp"
#include "strapdown/io/ccsds.hpp"
#include "strapdown/io/text_file.hpp"
#include "strapdown/nominal/interpolation.hpp"
#include "strapdown/nominal/sampled.hpp"
#include "strapdown/so3.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace strapdown::io {

namespace detail {
namespace {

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
std::pair<std::size_t, std::size_t> run_of(const std::vector<std::pair<std::size_t, std::size_t>>& runs,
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

/// The first n samples of an ephemeris (every per-sample vector cut).
OrbitEphemeris first_samples(OrbitEphemeris e, std::size_t n) {
  e.epochs.resize(n), e.r_m.resize(n), e.v_m_s.resize(n), e.lines.resize(n);
  if (e.a_m_s2.size() > n) e.a_m_s2.resize(n);
  return e;
}
AttitudeEphemeris first_samples(AttitudeEphemeris e, std::size_t n) {
  e.epochs.resize(n), e.q_ib.resize(n), e.lines.resize(n);
  if (e.w_b.size() > n) e.w_b.resize(n);
  if (e.columns.size() > n) e.columns.resize(n);
  return e;
}
constexpr double same_time_s = 1e-6;  // times this close are one time
using Run = std::pair<std::size_t, std::size_t>;

/// How many of each file's samples the merge keeps: all, or with `end_s`
/// (injection, s from the orbit's first epoch) at most the cut of the
/// file that runs on past the other's last sample.
std::pair<std::size_t, std::size_t> kept_samples(const OrbitEphemeris& oem, const AttitudeEphemeris& aem, double end_s) {
  const Epoch origin = oem.epochs.front();
  std::size_t keep_o = oem.epochs.size(), keep_a = aem.epochs.size();
  if (std::isnan(end_s)) return {keep_o, keep_a};
  const double last_o = seconds_between(origin, oem.epochs.back()), last_a = seconds_between(origin, aem.epochs.back());
  // An event at the cut (GMAT's orbit has its impulsive burn where the
  // attitude ends) keeps the sample before it: the flight ends there.
  const auto within = [&](const std::vector<Epoch>& e, double last) {
    std::size_t n = 0;
    while (n < e.size() && seconds_between(origin, e[n]) <= last + same_time_s) ++n;
    if (n < e.size() && n >= 2 && std::abs(seconds_between(e[n - 2], e[n - 1])) <= same_time_s) --n;
    return n;
  };
  if (end_s <= std::min(last_o, last_a) + same_time_s) {
    keep_o = within(oem.epochs, last_a);
    keep_a = within(aem.epochs, last_o);
  }
  return {keep_o, keep_a};
}

/// A file's samples as trajectory samples timed from `origin`, and those times.
struct TimedSamples {
  std::vector<TrajectorySampled> samples;
  std::vector<double> t;
};

/// The orbit's samples, checked at its lines.
TimedSamples orbit_samples(const OrbitEphemeris& oem, const Epoch& origin, const std::string& name) {
  TimedSamples out;
  out.samples.resize(oem.epochs.size());
  for (std::size_t i = 0; i < out.samples.size(); ++i) {
    TrajectorySampled& s = out.samples[i];
    s.t_s = seconds_between(origin, oem.epochs[i]), s.r_i = oem.r_m[i], s.v_i = oem.v_m_s[i];
    out.t.push_back(s.t_s);
  }
  check_file(out.samples, name, oem.lines, [](std::size_t, const std::string&) { return 1; });
  return out;
}

/// The attitude's samples, checked at its lines (a quaternion's problem at
/// its column).
TimedSamples attitude_samples(const AttitudeEphemeris& aem, const Epoch& origin, const std::string& name) {
  TimedSamples out;
  out.samples.resize(aem.epochs.size());
  for (std::size_t i = 0; i < out.samples.size(); ++i) {
    TrajectorySampled& s = out.samples[i];
    s.t_s = seconds_between(origin, aem.epochs[i]), s.q_ib = aem.q_ib[i];
    out.t.push_back(s.t_s);
  }
  check_file(out.samples, name, aem.lines, [&](std::size_t i, const std::string& text) {
    return text.find("quaternion") != std::string::npos ? aem.columns[i] : 1;
  });
  return out;
}

/// Checks that the two files share a frame, a time system and a span (to
/// 1 us); then makes the attitude's ends the orbit's.
void check_pair(const OrbitEphemeris& oem, const std::string& oem_name, const AttitudeEphemeris& aem,
                const std::string& aem_name, const std::vector<double>& to, std::vector<double>& ta) {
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
}

/// The merged times: every time of either file (within 1 us, one time),
/// each with its rows: 1, or 2 for a time repeated in either file (an event).
std::map<double, int> merged_times(const std::vector<double>& to, const std::vector<double>& ta) {
  std::map<double, int> count;
  const auto add = [&](const std::vector<double>& t) {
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
  return count;
}

/// The sample of `run` at x (to 1 us), if there is one: the nearest by
/// binary search, the times being sorted.
std::optional<std::size_t> sample_at(const std::vector<double>& t, Run run, double x) {
  const auto first = t.begin() + std::ptrdiff_t(run.first), last = t.begin() + std::ptrdiff_t(run.second);
  const auto at = std::lower_bound(first, last, x - same_time_s);
  if (at != last && std::abs(*at - x) <= same_time_s) return std::size_t(at - t.begin());
  return std::nullopt;
}

/// The orbit at t in run ro into s: its sample there (with its line and
/// acceleration), else the Hermite polynomial through R and V at the four
/// nearest samples (degree 7).
void orbit_at(const OrbitEphemeris& oem, const std::vector<double>& to, Run ro, double t, TrajectorySampled& s,
              MergedEphemeris& out) {
  if (const auto m = sample_at(to, ro, t)) {
    s.r_i = oem.r_m[*m], s.v_i = oem.v_m_s[*m];
    out.dvdt.push_back(oem.a_m_s2[*m]);
    out.file.lines.push_back(oem.lines[*m]);
    return;
  }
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

/// The attitude at t in run ra into s: its sample there (with its given
/// rate), else cubics through the four nearest samples of the rotation
/// vectors from the nearest sample (and of the given rates, where the run
/// has them all).
void attitude_at(const AttitudeEphemeris& aem, const std::vector<double>& ta, Run ra, double t, TrajectorySampled& s,
                 MergedEphemeris& out) {
  if (const auto m = sample_at(ta, ra, t)) {
    s.q_ib = aem.q_ib[*m].normalized();
    out.w_b.push_back(*m < aem.w_b.size() ? aem.w_b[*m] : std::nullopt);
    return;
  }
  bool rates = aem.w_b.size() == aem.q_ib.size();
  for (std::size_t k = ra.first; rates && k < ra.second; ++k) rates = bool(aem.w_b[k]);
  out.w_b.push_back(rates ? std::optional<Vector3d>(local_cubic<Vector3d>(
                                ta, ra.first, ra.second, t, [&](std::size_t k) { return *aem.w_b[k]; }))
                          : std::nullopt);
  const std::size_t right = std::size_t(std::upper_bound(ta.begin() + ra.first, ta.begin() + ra.second, t) - ta.begin());
  const std::size_t ref = (right < ra.second && (right == ra.first || ta[right] - t < t - ta[right - 1])) ? right : right - 1;
  const Eigen::Quaterniond q0 = aem.q_ib[ref].normalized();
  const Vector3d phi = local_cubic<Vector3d>(ta, ra.first, ra.second, t, [&](std::size_t k) {
    return so3::log(Eigen::Quaterniond(q0.conjugate() * aem.q_ib[k].normalized()));
  });
  s.q_ib = Eigen::Quaterniond(q0.toRotationMatrix() * so3::exp(phi)).normalized();
}

}  // namespace
}  // namespace detail

MergedEphemeris merge_ephemerides(const OrbitEphemeris& oem_in, const std::string& oem_name,
                                  const AttitudeEphemeris& aem_in, const std::string& aem_name, double end_s) {
  if (oem_in.epochs.empty()) throw ConfigError(oem_name, 0, 0, "the file has no data lines");
  if (aem_in.epochs.empty()) throw ConfigError(aem_name, 0, 0, "the file has no data lines");
  const Epoch origin = oem_in.epochs.front();
  const auto [keep_o, keep_a] = detail::kept_samples(oem_in, aem_in, end_s);
  std::optional<OrbitEphemeris> oem_cut;  // a copy only of a file that is cut
  std::optional<AttitudeEphemeris> aem_cut;
  if (keep_o < oem_in.epochs.size()) oem_cut = detail::first_samples(oem_in, keep_o);
  if (keep_a < aem_in.epochs.size()) aem_cut = detail::first_samples(aem_in, keep_a);
  const OrbitEphemeris& oem = oem_cut ? *oem_cut : oem_in;
  const AttitudeEphemeris& aem = aem_cut ? *aem_cut : aem_in;
  // Each file's own checks first, at its own lines.
  const detail::TimedSamples so = detail::orbit_samples(oem, origin, oem_name);
  detail::TimedSamples sa = detail::attitude_samples(aem, origin, aem_name);
  detail::check_pair(oem, oem_name, aem, aem_name, so.t, sa.t);
  // Each file's runs between its events (the ends' 1 us adjustment makes
  // or breaks no repeated time: an event is never at an end).
  const auto oem_runs = strapdown::detail::runs(so.samples), aem_runs = strapdown::detail::runs(sa.samples);
  MergedEphemeris out;
  out.file.has_outputs = false;
  for (const auto& [t, rows] : detail::merged_times(so.t, sa.t))
    for (int row = 0; row < rows; ++row) {
      const bool before = rows == 2 && row == 0;
      TrajectorySampled s;
      s.t_s = t;
      detail::orbit_at(oem, so.t, detail::run_of(oem_runs, so.t, t, before), t, s, out);
      detail::attitude_at(aem, sa.t, detail::run_of(aem_runs, sa.t, t, before), t, s, out);
      out.file.samples.push_back(s);
    }
  return out;
}

MergedEphemeris read_ephemerides(const std::string& oem_path, const std::string& aem_path) {
  const TextFileKind oem_kind{"orbit ephemeris (OEM)", ", the limit for an OEM", "CCSDS OEM"};
  const TextFileKind aem_kind{"attitude ephemeris (AEM)", ", the limit for an AEM", "CCSDS AEM"};
  const OrbitEphemeris oem = parse_oem(read_text_file(oem_path, max_ccsds_bytes, oem_kind), oem_path);
  const AttitudeEphemeris aem = parse_aem(read_text_file(aem_path, max_ccsds_bytes, aem_kind), aem_path);
  return merge_ephemerides(oem, oem_path, aem, aem_path);
}

}  // namespace strapdown::io
