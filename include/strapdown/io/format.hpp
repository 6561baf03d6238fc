#pragma once
/// @file io/format.hpp
/// Number formatting shared by the CSV writer and the config messages.

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <system_error>

namespace strapdown::io {

/// The shortest decimal text that reads back as exactly `x`.
std::string format_number(double x);

/// x to four significant digits, for a message (not a table: it does not
/// read back as x).
std::string format_brief(double x);

/// A coefficient of `si` SI written in a unit of `si_per_unit` SI (the
/// config's unit, CoefficientInfo::unit), as format_number writes it. A
/// value within 2 ulp of a number of 15 significant digits is written as
/// that number: the config reader's conversion to SI and this one back
/// round each once, so a value given as 1e-4 g reads 0.0001 again, not
/// 0.00010000000000000002.
std::string format_in_unit(double si, double si_per_unit);

/// A text cell as RFC 4180 writes it: in double quotes, with every quote
/// doubled, when it holds a comma, a quote or a line break; else as it is.
std::string csv_text(const std::string& cell);

}  // namespace strapdown::io
