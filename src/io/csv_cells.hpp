#pragma once
// The cells of this project's CSV files, read (the trajectory CSV, the
// samples file: trajectory_csv.cpp) and written (the tables and the
// samples file: csv.cpp). Private to strapdown::io.

#include "strapdown/analysis/columns.hpp"
#include "strapdown/types.hpp"

#include <initializer_list>
#include <string>
#include <vector>

namespace strapdown::io::detail {

/// A CSV row's cells (no quoting: the numeric files have none) and the
/// column (1-based character) each starts at.
void split_row(const std::string& row, std::vector<std::string>& cells, std::vector<int>& at);

/// Cell `c` of column `column` as a finite number (strtod: correctly
/// rounded, so the CSV writer's shortest text reads back to its double);
/// ConfigError at file:line:col otherwise.
double number_cell(const std::string& c, const std::string& column, const std::string& file, int line, int col);

/// The trajectory CSV header's column names.
std::vector<std::string> split_header();

// The CSV tables' cells (csv.cpp).

/// Numbers as cells, each after a comma.
void cells(std::string& out, std::initializer_list<double> xs);

/// Coefficient values (SI) as cells in their config unit (format_in_unit).
void unit_cells(std::string& out, const Vector3d& si, double si_per_unit);

/// A row's error columns of `set` in `frame`, each in its unit (or as the
/// SI ratio, for a dimensionless row).
void error_cells(std::string& out, const ErrorColumns<double>& r, Frame frame, ColumnSet set = ColumnSet::all,
                 bool in_units = true);

}  // namespace strapdown::io::detail
