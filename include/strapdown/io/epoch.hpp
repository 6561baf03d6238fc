#pragma once
/// @file io/epoch.hpp
/// Instants as the CCSDS and STK files write them: a day count and the
/// seconds into the day, so that differences keep their microseconds over
/// any span; their ISO text, read and written (src/io/epoch.cpp).

#include <cstdint>
#include <optional>
#include <string>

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

/// Parses a CCSDS epoch, YYYY-MM-DDThh:mm:ss[.fff...][Z] or the day-of-year
/// form YYYY-DDDThh:mm:ss[.fff...][Z]. A leap second (ss = 60) is read as
/// the next second: spans across one are a second long.
/// @return the epoch, or none when the text is neither form
std::optional<Epoch> parse_epoch(const std::string& s);

/// `epoch` + t_s as YYYY-MM-DDThh:mm:ss.ffffff (microseconds).
std::string format_epoch(const Epoch& epoch, double t_s);

namespace detail {
/// Days since 1970-01-01 of a proleptic Gregorian date (H. Hinnant's
/// days_from_civil).
std::int64_t days_from_civil(std::int64_t y, unsigned m, unsigned d);
/// Whether y is a leap year of the Gregorian calendar.
bool is_leap(std::int64_t y);
}  // namespace detail

}  // namespace strapdown::io
