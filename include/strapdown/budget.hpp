#pragma once
/// @file budget.hpp
/// The error budget at injection: each source's local-frame errors, the
/// per-coefficient RSS rows (eq. 27), the group totals and the memo's orbit
/// error (Table 5), plus the per-unit tables (Table 3 and per source).

#include "strapdown/injection.hpp"
#include "strapdown/instrument_errors.hpp"
#include "strapdown/mission.hpp"
#include "strapdown/propagate.hpp"
#include "strapdown/trajectory.hpp"

#include <array>
#include <cmath>
#include <string>
#include <type_traits>
#include <vector>

namespace strapdown {

/// One source's injection errors: local-frame components (vertical,
/// horizontal, cross-track) and the linear orbit-element changes.
template <typename T>
struct SourceImpact {
  Source<T> source;
  Vector3<T> dv_local_m_s;  ///< (dVv, dVh, dVc), signed
  Vector3<T> dr_local_m;    ///< (dRv, dRh, dRc), signed
  OrbitError<T> orbit;
};
using SourceImpactd = SourceImpact<double>;

/// Resolves every propagated source in the local frame at the nominal
/// injection state (eqs. 28-29 generalised).
template <typename T>
std::vector<SourceImpact<T>> source_impacts(const Propagation<T>& p,
                                            const std::vector<Source<T>>& sources, T mu) {
  const Matrix3<T> L = local_frame(p.nominal.r_i, p.nominal.v_i);
  std::vector<SourceImpact<T>> out;
  for (std::size_t k = 0; k < sources.size(); ++k) {
    const ErrorState<T>& e = p.errors[k];
    out.push_back({sources[k], L * e.dv_i, L * e.dr_i,
                   orbit_error(p.nominal.r_i, p.nominal.v_i, e.dr_i, e.dv_i, mu)});
  }
  return out;
}

/// A row of the budget: one coefficient (RSS over its axes) or a total.
template <typename T>
struct BudgetRow {
  std::string group;        ///< gyro | accelerometer | all
  std::string coefficient;  ///< e0 ... scale_factor, or total
  bool total = false;
  Vector3<T> value = Vector3<T>::Zero();  ///< configured per axis (config units)
  std::string unit;
  Vector3<T> dv_m_s = Vector3<T>::Zero();  ///< RSS of (dVv, dVh, dVc)
  Vector3<T> dr_m = Vector3<T>::Zero();    ///< RSS of (dRv, dRh, dRc)
  T dH_m = T(0);        ///< the memo's orbit error r E
  T E = T(0);           ///< the memo's orbit-error ratio
  T da_m = T(0);        ///< RSS of the semi-major-axis changes
  T de = T(0);          ///< RSS of |d(eccentricity vector)|
  T dplane_rad = T(0);  ///< RSS of the orbit-normal rotations
};
using BudgetRowd = BudgetRow<double>;

/// The memo's orbit error from a row's magnitudes (or one error's signed
/// components), with V = |V| and r = |R| at injection:
/// E = sqrt((dVv/V)^2 + (2 dVh/V + dRv/r)^2).
template <typename T>
T memo_orbit_error_ratio(const Vector3<T>& dv_m_s, const Vector3<T>& dr_m, T speed_m_s,
                         T radius_m) {
  const T a = dv_m_s(0) / speed_m_s;
  const T b = T(2) * dv_m_s(1) / speed_m_s + dr_m(0) / radius_m;
  return std::sqrt(a * a + b * b);
}

/// The budget's numeric columns in CSV order, with the factor from the CSV
/// unit to the SI a BudgetRow holds.
struct ColumnInfo {
  const char* name;
  double si_per_unit;
};
constexpr std::size_t column_count = 11;
inline const std::array<ColumnInfo, column_count>& columns() {
  static const std::array<ColumnInfo, column_count> table{{
      {"dVv_m_s", 1.0}, {"dVh_m_s", 1.0}, {"dVc_m_s", 1.0}, {"dRv_km", 1e3}, {"dRh_km", 1e3},
      {"dRc_km", 1e3}, {"dH_km", 1e3}, {"E", 1.0}, {"da_km", 1e3}, {"de", 1.0},
      {"dplane_deg", units::rad_per_deg},
  }};
  return table;
}

/// Applies f(out_column, in_column) to every numeric column of a row pair,
/// in CSV order (dVv, dVh, dVc, dRv, dRh, dRc, dH, E, da, de, dplane).
template <typename T, typename F>
void for_each_column(BudgetRow<T>& out, const BudgetRow<T>& in, F&& f) {
  for (int i = 0; i < 3; ++i) f(out.dv_m_s(i), in.dv_m_s(i));
  for (int i = 0; i < 3; ++i) f(out.dr_m(i), in.dr_m(i));
  f(out.dH_m, in.dH_m);
  f(out.E, in.E);
  f(out.da_m, in.da_m);
  f(out.de, in.de);
  f(out.dplane_rad, in.dplane_rad);
}

/// Column c (CSV order) of a row, SI.
template <typename T>
T column_value(const BudgetRow<T>& row, std::size_t c) {
  if (c < 3) return row.dv_m_s(Eigen::Index(c));
  if (c < 6) return row.dr_m(Eigen::Index(c - 3));
  switch (c) {
    case 6: return row.dH_m;
    case 7: return row.E;
    case 8: return row.da_m;
    case 9: return row.de;
    default: return row.dplane_rad;
  }
}

namespace detail {
/// Adds the squares of `x` into the accumulator row `acc` (every RSS column).
template <typename T>
void accumulate_squares(BudgetRow<T>& acc, const BudgetRow<T>& x) {
  for_each_column(acc, x, [](T& a, T b) { a += b * b; });
}
template <typename T>
void take_roots(BudgetRow<T>& acc) {
  for_each_column(acc, acc, [](T& a, T) { a = std::sqrt(a); });
}
template <typename T>
BudgetRow<T> rss_total(const std::vector<BudgetRow<T>>& rows, const std::string& group,
                       const std::string& of_group) {
  BudgetRow<T> t;
  t.group = group;
  t.coefficient = "total";
  t.total = true;
  for (const BudgetRow<T>& r : rows)
    if (of_group.empty() || r.group == of_group) accumulate_squares(t, r);
  take_roots(t);
  return t;
}
}  // namespace detail

/// One row per coefficient (RSS over its sources, eq. 27), in budget order;
/// dH and E from each row's magnitudes. `values` fills the value cells.
template <typename T>
std::vector<BudgetRow<T>> coefficient_rows(const InstrumentErrors<T>& values,
                                           const std::vector<SourceImpact<T>>& impacts,
                                           T speed_m_s, T radius_m) {
  std::vector<BudgetRow<T>> rows;
  for (Coefficient c : all_coefficients()) {
    BudgetRow<T> row;
    row.group = info(c).group_name;
    row.coefficient = info(c).name;
    row.value = values[c];
    row.unit = info(c).unit;
    for (const SourceImpact<T>& s : impacts) {
      if (s.source.coefficient != c) continue;
      BudgetRow<T> one;
      one.dv_m_s = s.dv_local_m_s;
      one.dr_m = s.dr_local_m;
      one.da_m = s.orbit.da_m;
      one.de = s.orbit.de;
      one.dplane_rad = s.orbit.dplane_rad;
      detail::accumulate_squares(row, one);
    }
    detail::take_roots(row);
    row.E = memo_orbit_error_ratio(row.dv_m_s, row.dr_m, speed_m_s, radius_m);
    row.dH_m = radius_m * row.E;
    rows.push_back(row);
  }
  return rows;
}

/// Appends `gyro,total`, `accelerometer,total`, `alignment,total` and
/// `all,total` (RSS of the rows, E and dH included, as the memo's Table 5
/// totals; the memo has no alignment errors, so its all-instruments row is
/// the RSS of the first two).
template <typename T>
void append_totals(std::vector<BudgetRow<T>>& rows) {
  std::vector<BudgetRow<T>> totals;
  for (const char* group : {"gyro", "accelerometer", "alignment"})
    totals.push_back(detail::rss_total(rows, group, group));
  rows.insert(rows.end(), totals.begin(), totals.end());
  rows.push_back(detail::rss_total(totals, "all", ""));
}

/// The memo's Table 5 for an instrument package: the coefficient rows and
/// the three totals, propagated by `propagator` (see Rk4Propagator).
template <typename Trajectory, typename T, typename Propagator,
          typename = std::enable_if_t<!std::is_arithmetic_v<Propagator>>>
std::vector<BudgetRow<T>> budget(const Trajectory& mission, const InstrumentErrors<T>& errors,
                                 const Propagator& propagator) {
  const std::vector<Source<T>> src = sources(errors);
  const Propagation<T> p = propagator(mission, src);
  std::vector<BudgetRow<T>> rows =
      coefficient_rows(errors, source_impacts(p, src, mission.constants.mu_m3_s2),
                       p.nominal.v_i.norm(), p.nominal.r_i.norm());
  append_totals(rows);
  return rows;
}

/// The budget with RK4 at step_s.
template <typename Trajectory, typename T>
std::vector<BudgetRow<T>> budget(const Trajectory& mission, const InstrumentErrors<T>& errors,
                                 T step_s = T(default_step_s)) {
  return budget(mission, errors, Rk4Propagator<T>{step_s});
}

/// Unit coefficients on the axes where `errors` applies each coefficient
/// (the memo's Table 3 convention).
template <typename T>
InstrumentErrors<T> unit_errors(const InstrumentErrors<T>& errors) {
  InstrumentErrors<T> unit;
  for (Coefficient c : all_coefficients())
    for (int axis = 0; axis < 3; ++axis)
      unit[c](axis) = errors[c](axis) != T(0) ? T(1) : T(0);
  return unit;
}

/// The memo's Table 3: each coefficient at one unit where the package
/// applies it, no totals.
template <typename Trajectory, typename T, typename Propagator,
          typename = std::enable_if_t<!std::is_arithmetic_v<Propagator>>>
std::vector<BudgetRow<T>> sensitivity(const Trajectory& mission, const InstrumentErrors<T>& errors,
                                      const Propagator& propagator) {
  std::vector<BudgetRow<T>> rows = budget(mission, unit_errors(errors), propagator);
  rows.resize(coefficient_count);
  return rows;
}

template <typename Trajectory, typename T>
std::vector<BudgetRow<T>> sensitivity(const Trajectory& mission, const InstrumentErrors<T>& errors,
                                      T step_s = T(default_step_s)) {
  return sensitivity(mission, errors, Rk4Propagator<T>{step_s});
}

/// Every (coefficient, axis) at one unit, in budget order.
template <typename T>
std::vector<Source<T>> unit_sources() {
  std::vector<Source<T>> src;
  for (Coefficient c : all_coefficients())
    for (int axis = 0; axis < 3; ++axis) src.push_back({c, axis, T(1)});
  return src;
}

/// Signed injection errors of every (coefficient, axis) at one unit.
template <typename Trajectory, typename Propagator, typename T = typename Trajectory::Scalar,
          typename = std::enable_if_t<!std::is_arithmetic_v<Propagator>>>
std::vector<SourceImpact<T>> per_source(const Trajectory& mission, const Propagator& propagator) {
  const std::vector<Source<T>> src = unit_sources<T>();
  return source_impacts(propagator(mission, src), src, mission.constants.mu_m3_s2);
}

template <typename Trajectory, typename T = typename Trajectory::Scalar>
std::vector<SourceImpact<T>> per_source(const Trajectory& mission, typename Trajectory::Scalar step_s = T(default_step_s)) {
  return per_source(mission, Rk4Propagator<T>{step_s});
}

}  // namespace strapdown
