// The trajectory CSV format, read and written (io/trajectory_csv.hpp).

#include "csv_cells.hpp"

#include "strapdown/errors.hpp"
#include "strapdown/io/format.hpp"
#include "strapdown/io/text_file.hpp"
#include "strapdown/io/trajectory_csv.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

namespace strapdown::io {

namespace detail {

void split_row(const std::string& row, std::vector<std::string>& cells, std::vector<int>& at) {
  cells.clear();
  at.clear();
  std::size_t b = 0;
  for (;;) {
    const std::size_t c = row.find(',', b);
    cells.push_back(row.substr(b, c == std::string::npos ? std::string::npos : c - b));
    at.push_back(int(b) + 1);
    if (c == std::string::npos) break;
    b = c + 1;
  }
}

double number_cell(const std::string& c, const std::string& column, const std::string& file, int line, int col) {
  char* stop = nullptr;
  errno = 0;
  const double x = c.empty() ? 0.0 : std::strtod(c.c_str(), &stop);
  if (c.empty() || *stop != '\0' || std::isspace(static_cast<unsigned char>(c[0])))
    throw ConfigError(file, line, col, "'" + column + "' must be a number, not '" + c + "'");
  if (!std::isfinite(x) || errno == ERANGE)
    throw ConfigError(file, line, col, "'" + column + "' must be a finite number, not '" + c + "'");
  return x;
}

std::vector<std::string> split_header() {
  std::vector<std::string> names;
  std::string h = trajectory_header, cell;
  for (char ch : h + ",") {
    if (ch == ',') names.push_back(cell), cell.clear();
    else cell += ch;
  }
  return names;
}

}  // namespace detail

TrajectoryFile parse_trajectory_csv(const std::string& text, const std::string& name) {
  static const std::vector<std::string> names = detail::split_header();
  TrajectoryFile out;
  int line = 0;
  std::size_t columns = 0;
  std::vector<int> qw_columns;  // where each row's qw cell starts
  for_each_line(text, [&](const std::string& row, int number, bool last) {
    line = number;
    std::vector<std::string> cells;
    std::vector<int> at;
    detail::split_row(row, cells, at);
    if (line == 1) {
      for (std::size_t k = 0; k < cells.size() || k < trajectory_state_columns; ++k) {
        if (k >= names.size())
          throw ConfigError(name, 1, at[k], "the header has more than the " + std::to_string(trajectory_columns) +
                                                " columns of the format (" + trajectory_header + ")");
        if (k >= cells.size())
          throw ConfigError(name, 1, int(row.size()) + 1,
                            "the header ends after column " + std::to_string(cells.size()) + "; column " +
                                std::to_string(k + 1) + " must be '" + names[k] + "' (" + trajectory_header + ")");
        if (cells[k] != names[k])
          throw ConfigError(name, 1, at[k], "header column " + std::to_string(k + 1) + " is '" + cells[k] +
                                                "', expected '" + names[k] + "' (" + trajectory_header + ")");
      }
      if (cells.size() != trajectory_columns && cells.size() != trajectory_state_columns)
        throw ConfigError(name, 1, at.back(), "the header has " + std::to_string(cells.size()) +
                                                  " columns: the f and w columns go together (all 17, or the first 11)");
      columns = cells.size();
      out.has_outputs = columns == trajectory_columns;
      return;
    }
    if (row.empty() && last) return;  // an empty line at the end
    if (cells.size() != columns)
      throw ConfigError(name, line, 1, "the row has " + std::to_string(cells.size()) + " cells, the header " +
                                           std::to_string(columns));
    std::array<double, trajectory_columns> v{};
    for (std::size_t k = 0; k < columns; ++k) {
      v[k] = detail::number_cell(cells[k], names[k], name, line, at[k]);
    }
    TrajectorySampled s;
    s.t_s = v[0];
    s.r_i << v[1], v[2], v[3];
    s.v_i << v[4], v[5], v[6];
    s.q_ib = Eigen::Quaterniond(v[7], v[8], v[9], v[10]);
    if (out.has_outputs) {
      s.f_b << v[11], v[12], v[13];
      s.w_b << v[14], v[15], v[16];
    }
    out.samples.push_back(s);
    out.lines.push_back(line);
    qw_columns.push_back(at[7]);
  });
  if (line == 0) throw ConfigError(name, 0, 0, "the file is empty; expected the header " + std::string(trajectory_header));
  try {
    check_samples(out.samples, out.has_outputs);
  } catch (const TrajectoryError& e) {
    const int l = e.sample < out.lines.size() ? out.lines[e.sample] : line;
    // The cell at fault: qw for a quaternion's norm, t_s otherwise.
    const bool quaternion = e.text.find("quaternion") != std::string::npos;
    const int col = quaternion && e.sample < qw_columns.size() ? qw_columns[e.sample] : 1;
    throw ConfigError(name, l, col, e.text);
  }
  return out;
}

TrajectoryFile read_trajectory_csv(const std::string& path) {
  const std::string text =
      read_text_file(path, max_trajectory_bytes, {"trajectory file", ", the limit for a trajectory file", "CSV"});
  return parse_trajectory_csv(text, path);
}

std::string trajectory_csv(const std::vector<TrajectorySampled>& samples) {
  std::string out = std::string(trajectory_header) + "\n";
  for (const TrajectorySampled& s : samples) {
    const double v[trajectory_columns] = {s.t_s,      s.r_i(0),   s.r_i(1),   s.r_i(2),  s.v_i(0),  s.v_i(1),
                                          s.v_i(2),   s.q_ib.w(), s.q_ib.x(), s.q_ib.y(), s.q_ib.z(), s.f_b(0),
                                          s.f_b(1),   s.f_b(2),   s.w_b(0),   s.w_b(1),  s.w_b(2)};
    for (std::size_t k = 0; k < trajectory_columns; ++k) {
      if (k) out += ',';
      out += format_number(v[k]);
    }
    out += '\n';
  }
  return out;
}

}  // namespace strapdown::io
