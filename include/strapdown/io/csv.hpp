#pragma once
/// @file io/csv.hpp
/// The CSV tables (docs/csv.md). Each writer returns the whole table as
/// one string, so a caller can write it only once everything has succeeded.
/// Cells are SI-derived display units (m/s, km, deg); numbers round-trip.

#include "strapdown/analysis/budget.hpp"
#include "strapdown/analysis/injection.hpp"
#include "strapdown/io/format.hpp"
#include "strapdown/analysis/breakdown.hpp"
#include "strapdown/analysis/requirements.hpp"
#include "strapdown/analysis/targeting.hpp"
#include "strapdown/analysis/monte_carlo.hpp"
#include "strapdown/analysis/validation.hpp"

#include <cmath>
#include <optional>
#include <string>
#include <vector>

namespace strapdown::io {

/// Headers of the tables with error columns (columns.hpp describes each).
std::string budget_header(Frame frame = Frame::local);
std::string per_source_header(Frame frame = Frame::local);
std::string phases_header(Frame frame = Frame::local);
std::string history_header(Frame frame = Frame::local);
std::string samples_header(Frame frame = Frame::local);

constexpr const char* injection_header = "quantity,value,unit";

constexpr const char* requirements_header = "group,coefficient,unit,configured,alone_max,balanced,binding";

/// `--table covariance`: rows and columns dR (m) then dV (m/s), in the frame's axes.
std::string covariance_header(Frame frame = Frame::local);

/// `--table orbit`: the elements' changes (orbit_elements' order): km, -,
/// -, deg, deg, deg, km, km.
constexpr const char* orbit_header = "group,coefficient,da_km,dex,dey,di_deg,draan_deg,du_deg,dperigee_km,dapogee_km";

constexpr const char* targeting_header = "item,initial,solved,unit";

constexpr const char* validation_header =
    "group,coefficient,axis,value,scale,linear_dR_m,linear_dV_m_s,nonlinear_dR_m,nonlinear_dV_m_s,rel_diff";

/// `--table budget` and `--table sensitivity`: one row per coefficient, then
/// the totals if present. Value and unit cells are empty on total rows.
std::string budget_csv(const std::vector<BudgetRowd>& rows, Frame frame = Frame::local);

/// `--table dispersion`'s header: the budget's, then the cutoff's change
/// and the propellant left's.
std::string dispersion_header(Frame frame = Frame::local);

/// `--table dispersion`: the budget's rows of the true dispersion, each
/// with its dtc_s and dprop_kg (rows.size() of each).
std::string dispersion_csv(const std::vector<BudgetRowd>& rows, const std::vector<double>& dtc_s,
                           const std::vector<double>& dprop_kg, Frame frame = Frame::local);

/// `--table orbit`: one row per budget row; an undefined change (the node
/// of an equatorial orbit) is an empty cell.
std::string orbit_csv(const std::vector<OrbitRowd>& rows);

/// `--table targeting`: each free parameter, then each condition (its
/// achieved value before and after solving).
std::string targeting_csv(const std::vector<TargetingRow>& rows);

constexpr const char* axis_names[3] = {"x", "y", "z"};

/// A source's `axis` cell: x, y or z; for an element of a 3x3 term its
/// output axis then its input axis (`xy`: output x, input y).
template <typename T>
std::string axis_label(const Source<T>& s) {
  std::string out = axis_names[s.axis];
  if (s.input >= 0) out += axis_names[s.input];
  return out;
}

/// `--table per-source`: signed errors per unit coefficient, every axis.
std::string per_source_csv(const std::vector<SourceImpactd>& impacts, Frame frame = Frame::local);

/// `--table covariance`: the 6x6 injection covariance of (dR, dV), SI (m^2,
/// m^2/s, m^2/s^2), one row per component in the header's order.
std::string covariance_csv(const Matrix6<double>& P, Frame frame = Frame::local);

/// `--table validation`: linear against nonlinear, per source and scale.
std::string validation_csv(const std::vector<ValidationRow>& rows);

/// `--table monte-carlo`: in the budget's columns, the sample RMS (`rms`),
/// the linear budget's all-instruments RSS (`linear`), and `ratio`, rms over
/// linear column by column (dimensionless, so not converted to km or deg).
std::string monte_carlo_csv(const BudgetRowd& rms, const BudgetRowd& linear_total, Frame frame = Frame::local);

/// `--table monte-carlo` of a guided config: `true,rms`, `true,linear`,
/// `true,ratio` (the true error at cutoff against the dispersion's
/// all,total), `navigation,rms`, `navigation,linear`, `navigation,ratio`
/// (against the budget's), in the budget's columns, then dtc_s (the true
/// rows': the navigation error has no cutoff of its own).
std::string guided_monte_carlo_csv(const BudgetRowd& true_rms, const BudgetRowd& true_linear, const BudgetRowd& nav_rms,
                                   const BudgetRowd& nav_linear, double dtc_rms_s, double dtc_linear_s,
                                   Frame frame = Frame::local);

/// `--table requirements`: the allocation per coefficient (config units) and
/// the factor on the whole spec; `binding` names the limiting column.
std::string requirements_csv(const Requirements& req);

/// `--table phases`: signed contributions per coefficient and phase.
std::string phases_csv(const std::vector<PhaseRow>& rows, Frame frame = Frame::local);

/// `--table history`: RSS rows over time, local frame at each time or inertial.
std::string history_csv(const std::vector<HistoryRow>& rows, Frame frame = Frame::local);

/// `--table injection`: the nominal injection conditions (the range is
/// measured from the first sample's position for an imported trajectory).
std::string injection_csv(const InjectionSummary<double>& s, std::optional<double> final_mass_t, long long steps,
                          const std::string& integrator);

}  // namespace strapdown::io
