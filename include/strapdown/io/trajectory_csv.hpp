#pragma once
/// @file io/trajectory_csv.hpp
/// The trajectory CSV format (README, "Your own trajectory"): one header row, then one
/// sample per row, SI units, an Earth-centred inertial frame:
///   t_s,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s,qw,qx,qy,qz,fx_m_s2,fy_m_s2,fz_m_s2,wx_rad_s,wy_rad_s,wz_rad_s
/// q (scalar first) takes body vectors to inertial ones; f and w are in body
/// axes and may be left out together (then derived). A time repeated on two
/// consecutive rows is an event.

#include "strapdown/errors.hpp"
#include "strapdown/io/format.hpp"
#include "strapdown/io/text_file.hpp"
#include "strapdown/nominal/sampled.hpp"

#include <array>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

namespace strapdown::io {

constexpr const char* trajectory_header =
    "t_s,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s,qw,qx,qy,qz,fx_m_s2,fy_m_s2,fz_m_s2,wx_rad_s,wy_rad_s,wz_rad_s";
/// Columns of the full format, and of the format without f and w.
constexpr std::size_t trajectory_columns = 17;
constexpr std::size_t trajectory_state_columns = 11;

/// Largest trajectory file accepted, bytes: 0.01 s samples of a two-hour
/// flight take about 200 MB, so 256 MiB holds any sensible ascent.
constexpr std::size_t max_trajectory_bytes = std::size_t(256) << 20;

/// Samples read from a trajectory CSV, and the line of each (for messages).
struct TrajectoryFile {
  std::vector<TrajectorySampled> samples;
  std::vector<int> lines;
  bool has_outputs = true;  ///< false: f and w were left out
};

/// Parses trajectory CSV text.
/// @param name what messages call it (the file's name)
/// @return the samples, with f and w (has_outputs) when the file gives them
/// @throws ConfigError at the line and column of a malformed header,
/// cell, row length or number
TrajectoryFile parse_trajectory_csv(const std::string& text, const std::string& name);

/// Reads a trajectory CSV file (at most max_trajectory_bytes).
/// @throws ConfigError as read_text_file and parse_trajectory_csv do
TrajectoryFile read_trajectory_csv(const std::string& path);

/// Samples as trajectory CSV (all 17 columns), numbers that round-trip.
std::string trajectory_csv(const std::vector<TrajectorySampled>& samples);

}  // namespace strapdown::io
