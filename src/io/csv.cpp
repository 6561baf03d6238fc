// The CSV tables (io/csv.hpp, docs/csv.md).

#include "csv_cells.hpp"

#include "strapdown/io/csv.hpp"
#include "strapdown/io/format.hpp"

#include <cmath>
#include <optional>
#include <string>
#include <vector>

namespace strapdown::io {

namespace detail {

void cells(std::string& out, std::initializer_list<double> xs) {
  for (double x : xs) {
    out += ',';
    out += format_number(x);
  }
}

void unit_cells(std::string& out, const Vector3d& si, double si_per_unit) {
  for (int i = 0; i < 3; ++i) {
    out += ',';
    out += format_in_unit(si(i), si_per_unit);
  }
}

void error_cells(std::string& out, const ErrorColumns<double>& r, Frame frame, ColumnSet set, bool in_units) {
  for (std::size_t c = 0; c < column_count; ++c)
    if (has_column(c, frame, set)) {
      out += ',';
      out += format_number(in_units ? column_value(r, c) / columns()[c].si_per_unit : column_value(r, c));
    }
}

}  // namespace detail

std::string budget_header(Frame frame) {
  return "group,coefficient,value_x,value_y,value_z,unit," + columns_header(frame);
}

std::string per_source_header(Frame frame) {
  return "group,coefficient,axis,unit," + columns_header(frame, ColumnSet::no_memo);
}

std::string phases_header(Frame frame) {
  return "group,coefficient,phase,value_x,value_y,value_z,unit," + columns_header(frame);
}

std::string history_header(Frame frame) {
  return "t_s,group,coefficient," + columns_header(frame, ColumnSet::components);
}

std::string samples_header(Frame frame) { return "sample," + columns_header(frame); }

std::string covariance_header(Frame frame) {
  return frame == Frame::local ? "component,dRv_m,dRh_m,dRc_m,dVv_m_s,dVh_m_s,dVc_m_s"
                               : "component,dRx_m,dRy_m,dRz_m,dVx_m_s,dVy_m_s,dVz_m_s";
}

std::string budget_csv(const std::vector<BudgetRowd>& rows, Frame frame) {
  std::string out = budget_header(frame) + "\n";
  for (const BudgetRowd& r : rows) {
    out += std::string(group_name(r.group)) + "," + r.coefficient;
    if (r.total) {
      out += ",,,,";
    } else if (r.group == Group::vehicle) {  // one sigma, of one term
      out += "," + format_in_unit(r.value(0), r.si_per_unit) + ",,," + r.unit;
    } else {
      detail::unit_cells(out, r.value, r.si_per_unit);
      out += "," + r.unit;
    }
    detail::error_cells(out, r, frame);
    out += '\n';
  }
  return out;
}

std::string dispersion_header(Frame frame) {
  return budget_header(frame) + ",dtc_s,dprop_kg";
}

std::string dispersion_csv(const std::vector<BudgetRowd>& rows, const std::vector<double>& dtc_s,
                           const std::vector<double>& dprop_kg, Frame frame) {
  const std::string table = budget_csv(rows, frame);
  std::string out = dispersion_header(frame) + "\n";
  std::size_t line = 0, at = table.find('\n') + 1;
  for (; at < table.size(); ++line) {
    const std::size_t end = table.find('\n', at);
    out += table.substr(at, end - at) + "," + format_number(dtc_s.at(line)) + "," + format_number(dprop_kg.at(line)) +
           "\n";
    at = end + 1;
  }
  return out;
}

std::string orbit_csv(const std::vector<OrbitRowd>& rows) {
  constexpr double si_per_unit[element_count] = {1e3, 1, 1, units::rad_per_deg, units::rad_per_deg,
                                                 units::rad_per_deg, 1e3, 1e3};
  std::string out = std::string(orbit_header) + "\n";
  for (const OrbitRowd& r : rows) {
    out += std::string(group_name(r.group)) + "," + r.coefficient;
    for (int k = 0; k < element_count; ++k) {
      out += ',';
      if (!std::isnan(r.change(k))) out += format_number(r.change(k) / si_per_unit[k]);
    }
    out += '\n';
  }
  return out;
}

std::string targeting_csv(const std::vector<TargetingRow>& rows) {
  std::string out = std::string(targeting_header) + "\n";
  for (const TargetingRow& r : rows)
    out += r.item + "," + format_number(r.initial) + "," + format_number(r.solved) + "," + r.unit + "\n";
  return out;
}

std::string per_source_csv(const std::vector<SourceImpactd>& impacts, Frame frame) {
  std::string out = per_source_header(frame) + "\n";
  for (const SourceImpactd& s : impacts) {
    const CoefficientInfo& c = info(s.source.coefficient);
    out += std::string(group_name(c.group)) + "," + c.name + "," + axis_label(s.source) + "," + c.unit;
    detail::error_cells(out, s, frame, ColumnSet::no_memo);
    out += '\n';
  }
  return out;
}

std::string covariance_csv(const Matrix6<double>& P, Frame frame) {
  const std::string header = covariance_header(frame);
  std::string out = header + "\n";
  std::size_t at = header.find(',') + 1;
  for (Eigen::Index i = 0; i < 6; ++i) {
    const std::size_t next = header.find(',', at);
    out += header.substr(at, next == std::string::npos ? std::string::npos : next - at);
    at = next + 1;
    for (Eigen::Index j = 0; j < 6; ++j) out += "," + format_number(P(i, j));
    out += '\n';
  }
  return out;
}

std::string validation_csv(const std::vector<ValidationRow>& rows) {
  std::string out = std::string(validation_header) + "\n";
  for (const ValidationRow& r : rows) {
    if (r.vehicle) {
      out += "vehicle," + csv_text(r.vehicle_name) + ",," + format_in_unit(r.vehicle->sigma, r.si_per_unit);
    } else {
      const CoefficientInfo& c = info(r.source.coefficient);
      out += std::string(group_name(c.group)) + "," + c.name + "," + axis_label(r.source);
      out += "," + format_in_unit(r.source.value, r.si_per_unit);
    }
    detail::cells(out, {r.scale, r.linear_dr_m, r.linear_dv_m_s, r.nonlinear_dr_m, r.nonlinear_dv_m_s, r.rel_diff});
    out += '\n';
  }
  return out;
}

std::string monte_carlo_csv(const BudgetRowd& rms, const BudgetRowd& linear_total, Frame frame) {
  BudgetRowd lin = linear_total;
  lin.coefficient = "linear";
  std::string out = budget_csv({rms, lin}, frame);
  out += "all,ratio,,,,";
  detail::error_cells(out, column_ratio(rms, lin), frame, ColumnSet::all, false);
  out += '\n';
  return out;
}

std::string guided_monte_carlo_csv(const BudgetRowd& true_rms, const BudgetRowd& true_linear, const BudgetRowd& nav_rms,
                                   const BudgetRowd& nav_linear, double dtc_rms_s, double dtc_linear_s, Frame frame) {
  std::string out = budget_header(frame) + ",dtc_s\n";
  const auto line = [&](const char* row, const ErrorColumns<double>& r, bool in_units, const std::string& dtc) {
    out += std::string(row) + ",,,,";
    detail::error_cells(out, r, frame, ColumnSet::all, in_units);
    out += "," + dtc + "\n";
  };
  line("true,rms", true_rms, true, format_number(dtc_rms_s));
  line("true,linear", true_linear, true, format_number(dtc_linear_s));
  line("true,ratio", column_ratio(true_rms, true_linear), false,
       format_number(dtc_linear_s != 0 ? dtc_rms_s / dtc_linear_s : 0.0));
  line("navigation,rms", nav_rms, true, "");
  line("navigation,linear", nav_linear, true, "");
  line("navigation,ratio", column_ratio(nav_rms, nav_linear), false, "");
  return out;
}

std::string requirements_csv(const Requirements& req) {
  std::string out = std::string(requirements_header) + "\n";
  for (const RequirementRow& r : req.rows) {
    const CoefficientInfo& c = info(r.coefficient);
    out += std::string(group_name(c.group)) + "," + c.name + "," + c.unit;
    for (double x : {r.configured, r.alone_max, r.balanced}) out += "," + format_in_unit(x, r.si_per_unit);
    // No binding column for a coefficient that moves no tolerated column.
    out += std::string(",") + (std::isfinite(r.alone_max) ? columns()[r.binding].name : "") + "\n";
  }
  out += "all,spec_scale,,,," + format_number(req.spec_scale) + "," + columns()[req.spec_binding].name + "\n";
  return out;
}

std::string phases_csv(const std::vector<PhaseRow>& rows, Frame frame) {
  std::string out = phases_header(frame) + "\n";
  for (const PhaseRow& r : rows) {
    const CoefficientInfo& c = info(r.coefficient);
    out += std::string(group_name(c.group)) + "," + c.name + "," + csv_text(r.phase);
    detail::unit_cells(out, r.value, r.si_per_unit);
    out += std::string(",") + c.unit;
    detail::error_cells(out, r, frame);
    out += '\n';
  }
  return out;
}

std::string history_csv(const std::vector<HistoryRow>& rows, Frame frame) {
  std::string out = history_header(frame) + "\n";
  for (const HistoryRow& r : rows) {
    const CoefficientInfo& c = info(r.coefficient);
    out += format_number(r.t_s) + "," + (r.total ? std::string("all,total")
                                                  : std::string(group_name(c.group)) + "," + c.name);
    detail::error_cells(out, r, frame, ColumnSet::components);
    out += '\n';
  }
  return out;
}

std::string injection_csv(const InjectionSummary<double>& s, std::optional<double> final_mass_t, long long steps,
                          const std::string& integrator) {
  struct Q {
    const char* name;
    double value;
    const char* unit;
  };
  const Q rows[] = {
      {"time_s", s.time_s, "s"},
      {"altitude_km", s.altitude_m / 1e3, "km"},
      {"speed_m_s", s.speed_m_s, "m/s"},
      {"horizontal_velocity_m_s", s.horizontal_velocity_m_s, "m/s"},
      {"vertical_velocity_m_s", s.vertical_velocity_m_s, "m/s"},
      {"flight_path_angle_deg", s.flight_path_angle_rad * units::deg_per_rad, "deg"},
      {"eccentricity", s.eccentricity, "-"},
      {"semi_major_axis_km", s.semi_major_axis_m / 1e3, "km"},
      {"range_angle_deg", s.range_angle_rad * units::deg_per_rad, "deg"},
      {"range_km", s.range_m / 1e3, "km"},
      {"inclination_deg", s.inclination_rad * units::deg_per_rad, "deg"},
      {"raan_deg", s.raan_rad * units::deg_per_rad, "deg"},
      {"argument_of_latitude_deg", s.argument_of_latitude_rad * units::deg_per_rad, "deg"},
      {"perigee_altitude_km", s.perigee_altitude_m / 1e3, "km"},
      {"apogee_altitude_km", s.apogee_altitude_m / 1e3, "km"},
  };
  std::string out = std::string(injection_header) + "\n";
  // An undefined value (the node of an equatorial orbit) is an empty cell.
  for (const Q& q : rows)
    out += std::string(q.name) + "," + (std::isnan(q.value) ? std::string() : format_number(q.value)) + "," + q.unit + "\n";
  // The built-in vehicle's mass; an imported trajectory has none.
  if (final_mass_t) out += "final_mass_t," + format_number(*final_mass_t) + ",t\n";
  // The integrator's own step count: RK4's grid, or CVODE's adaptive steps.
  out += integrator + "_steps," + format_number(static_cast<double>(steps)) + ",-\n";
  return out;
}

}  // namespace strapdown::io
