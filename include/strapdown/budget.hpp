#pragma once
/// @file budget.hpp
/// The error budget at injection: each source's errors (local or inertial), the
/// per-coefficient RSS rows (eq. 27), the group totals and the memo's orbit
/// error (Table 5), plus the per-unit tables (Table 3 and per source).

#include "strapdown/columns.hpp"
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

/// One source's injection errors: its columns (components in the chosen
/// frame, signed; in the local frame also its signed memo orbit error and
/// linear orbit-element changes).
template <typename T>
struct SourceImpact : ErrorColumns<T> {
  Source<T> source;
};
using SourceImpactd = SourceImpact<double>;

/// Resolves every propagated source at the nominal injection state (eqs.
/// 28-29 generalised), in `frame`.
template <typename T>
std::vector<SourceImpact<T>> source_impacts(const Propagation<T>& p, const std::vector<Source<T>>& sources, T mu,
                                            Frame frame = Frame::local) {
  std::vector<SourceImpact<T>> out;
  for (std::size_t k = 0; k < sources.size(); ++k) {
    const ErrorState<T>& e = p.errors[k];
    SourceImpact<T> s;
    static_cast<ErrorColumns<T>&>(s) = error_columns(p.nominal.r_i, p.nominal.v_i, e.dr_i, e.dv_i, mu, frame);
    s.source = sources[k];
    out.push_back(s);
  }
  return out;
}

/// A row of the budget: one coefficient (RSS over its sources of each
/// column, dH and E from the RSS components) or a total.
template <typename T>
struct BudgetRow : ErrorColumns<T> {
  std::string group;        ///< gyro | accelerometer | all
  std::string coefficient;  ///< e0 ... scale_factor, or total
  bool total = false;
  Vector3<T> value = Vector3<T>::Zero();  ///< configured per axis (config units)
  std::string unit;
};
using BudgetRowd = BudgetRow<double>;

namespace detail {
/// Adds the squares of `x` into the accumulator row `acc` (every RSS column).
template <typename T>
void accumulate_squares(ErrorColumns<T>& acc, const ErrorColumns<T>& x) {
  for_each_column(acc, x, [](T& a, T b) { a += b * b; });
}
template <typename T>
void take_roots(ErrorColumns<T>& acc) {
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
/// in the local frame dH and E from each row's magnitudes. `values` fills
/// the value cells.
template <typename T>
std::vector<BudgetRow<T>> coefficient_rows(const InstrumentErrors<T>& values,
                                           const std::vector<SourceImpact<T>>& impacts,
                                           T speed_m_s, T radius_m, Frame frame = Frame::local) {
  std::vector<BudgetRow<T>> rows;
  for (Coefficient c : all_coefficients()) {
    BudgetRow<T> row;
    row.group = info(c).group_name;
    row.coefficient = info(c).name;
    row.value = values[c];
    row.unit = info(c).unit;
    for (const SourceImpact<T>& s : impacts) {
      if (s.source.coefficient == c) detail::accumulate_squares(row, s);
    }
    detail::take_roots(row);
    if (frame == Frame::local) {
      row.E = memo_orbit_error_ratio(row.dv_m_s, row.dr_m, speed_m_s, radius_m);
      row.dH_m = radius_m * row.E;
    }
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
/// the three totals, propagated by `propagator` (see Rk4Propagator), with
/// the components in `frame`.
template <typename Trajectory, typename T, typename Propagator,
          typename = std::enable_if_t<!std::is_arithmetic_v<Propagator>>>
std::vector<BudgetRow<T>> budget(const Trajectory& mission, const InstrumentErrors<T>& errors,
                                 const Propagator& propagator, Frame frame = Frame::local) {
  const std::vector<Source<T>> src = sources(errors);
  const Propagation<T> p = propagator(mission, src);
  std::vector<BudgetRow<T>> rows =
      coefficient_rows(errors, source_impacts(p, src, mission.constants.mu_m3_s2, frame),
                       p.nominal.v_i.norm(), p.nominal.r_i.norm(), frame);
  append_totals(rows);
  return rows;
}

/// The budget with RK4 at step_s.
template <typename Trajectory, typename T>
std::vector<BudgetRow<T>> budget(const Trajectory& mission, const InstrumentErrors<T>& errors,
                                 T step_s = T(default_step_s), Frame frame = Frame::local) {
  return budget(mission, errors, Rk4Propagator<T>{step_s}, frame);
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
                                      const Propagator& propagator, Frame frame = Frame::local) {
  std::vector<BudgetRow<T>> rows = budget(mission, unit_errors(errors), propagator, frame);
  rows.resize(coefficient_count);
  return rows;
}

template <typename Trajectory, typename T>
std::vector<BudgetRow<T>> sensitivity(const Trajectory& mission, const InstrumentErrors<T>& errors,
                                      T step_s = T(default_step_s), Frame frame = Frame::local) {
  return sensitivity(mission, errors, Rk4Propagator<T>{step_s}, frame);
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
std::vector<SourceImpact<T>> per_source(const Trajectory& mission, const Propagator& propagator,
                                        Frame frame = Frame::local) {
  const std::vector<Source<T>> src = unit_sources<T>();
  return source_impacts(propagator(mission, src), src, mission.constants.mu_m3_s2, frame);
}

template <typename Trajectory, typename T = typename Trajectory::Scalar>
std::vector<SourceImpact<T>> per_source(const Trajectory& mission, typename Trajectory::Scalar step_s = T(default_step_s),
                                        Frame frame = Frame::local) {
  return per_source(mission, Rk4Propagator<T>{step_s}, frame);
}

}  // namespace strapdown
