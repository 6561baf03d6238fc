// Epochs and their ISO text (io/epoch.hpp).

#include "strapdown/io/epoch.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace strapdown::io {

namespace detail {

std::int64_t days_from_civil(std::int64_t y, unsigned m, unsigned d) {
  y -= m <= 2;
  const std::int64_t era = (y >= 0 ? y : y - 399) / 400;
  const unsigned yoe = unsigned(y - era * 400);
  const unsigned doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + std::int64_t(doe) - 719468;
}

bool is_leap(std::int64_t y) { return (y % 4 == 0 && y % 100 != 0) || y % 400 == 0; }

}  // namespace detail

namespace {

/// The inverse of days_from_civil.
std::array<std::int64_t, 3> civil_from_days(std::int64_t z) {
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

/// Reads `n` digits at s[at]; false if they are not all digits.
bool digits(const std::string& s, std::size_t at, std::size_t n, std::int64_t& out) {
  if (at + n > s.size()) return false;
  out = 0;
  for (std::size_t k = at; k < at + n; ++k) {
    if (s[k] < '0' || s[k] > '9') return false;
    out = out * 10 + (s[k] - '0');
  }
  return true;
}

}  // namespace

std::optional<Epoch> parse_epoch(const std::string& s) {
  std::int64_t y, mo = 0, d, h, mi, sec;
  if (!digits(s, 0, 4, y) || s.size() < 5 || s[4] != '-') return std::nullopt;
  std::size_t at;
  std::int64_t day;
  if (s.size() > 10 && s[7] == '-' && s[10] == 'T') {
    if (!digits(s, 5, 2, mo) || !digits(s, 8, 2, d)) return std::nullopt;
    static const int month_days[] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
    if (mo < 1 || mo > 12 || d < 1 || d > month_days[mo - 1] + (mo == 2 && detail::is_leap(y))) return std::nullopt;
    day = detail::days_from_civil(y, unsigned(mo), unsigned(d));
    at = 11;
  } else if (s.size() > 8 && s[8] == 'T') {
    if (!digits(s, 5, 3, d) || d < 1 || d > 365 + detail::is_leap(y)) return std::nullopt;
    day = detail::days_from_civil(y, 1, 1) + d - 1;
    at = 9;
  } else {
    return std::nullopt;
  }
  if (!digits(s, at, 2, h) || s.size() < at + 8 || s[at + 2] != ':' || !digits(s, at + 3, 2, mi) ||
      s[at + 5] != ':' || !digits(s, at + 6, 2, sec) || h > 23 || mi > 59 || sec > 60)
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

std::string format_epoch(const Epoch& epoch, double t_s) {
  const double total = epoch.second + t_s;
  std::int64_t day = epoch.day + std::int64_t(std::floor(total / 86400.0));
  std::int64_t micro = std::llround((total - 86400.0 * std::floor(total / 86400.0)) * 1e6);
  if (micro >= std::int64_t(86400) * 1000000) micro -= std::int64_t(86400) * 1000000, ++day;
  const auto ymd = civil_from_days(day);
  const std::int64_t s = micro / 1000000;
  char buf[128];
  std::snprintf(buf, sizeof buf, "%04lld-%02lld-%02lldT%02lld:%02lld:%02lld.%06lld", (long long)ymd[0],
                (long long)ymd[1], (long long)ymd[2], (long long)(s / 3600), (long long)(s / 60 % 60),
                (long long)(s % 60), (long long)(micro % 1000000));
  return buf;
}

}  // namespace strapdown::io
