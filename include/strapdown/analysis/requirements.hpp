#pragma once
/// @file analysis/requirements.hpp
/// The inverse problem the memo sets out to answer: from allowed injection
/// errors to required instrument accuracy. Everything follows from the
/// linearity of the error equations: a coefficient's row is proportional to
/// its value, so one budget at the configured values gives every allocation.
/// The tolerances bound the navigation error (the budget's rows) or, for a
/// guided vehicle, the true state's dispersion (the dispersion's rows,
/// analysis/dispersion.hpp), whose vehicle rows are the vehicle's own: the
/// instruments are allocated what they leave of each tolerance.

#include "strapdown/analysis/budget.hpp"
#include "strapdown/errors.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <vector>

namespace strapdown {

/// What a requirement's tolerances bound: the navigation error at injection
/// (the budget table's rows) or the true state's dispersion there (the
/// dispersion table's: with guidance, the orbit the vehicle reaches).
enum class RequirementBasis { navigation, dispersion };

/// Allocation for one configured coefficient, SI (si_per_unit gives its
/// config unit, as budget rows do). Allocated
/// values scale all axes (elements) of the coefficient together (the
/// configured ratios are kept); `configured` is its largest configured
/// axis value. A random term's row is linear in its PSD root (or sigma)
/// too, so it is scaled the same way.
struct RequirementRow {
  Coefficient coefficient;
  double configured = 0;
  double alone_max = 0;  ///< largest value meeting every tolerance alone
  double balanced = 0;   ///< simultaneous allocation, all coefficients present
  std::size_t binding = 0;  ///< the column that limits this coefficient
  double si_per_unit = 1;   ///< one config unit of the coefficient in SI
};

struct Requirements {
  std::vector<RequirementRow> rows;
  double spec_scale = 0;  ///< factor on the whole configured instrument spec before a tolerance is exceeded
  std::size_t spec_binding = 0;
};

namespace detail {
/// The instruments' total of `rows` (the coefficient rows' RSS): rows.back()
/// (`all,total`) when there are no vehicle rows, else the RSS of the group
/// totals but the vehicle's.
inline BudgetRowd instruments_total(const std::vector<BudgetRowd>& rows) {
  const auto vehicle = [](const BudgetRowd& r) { return r.group == Group::vehicle; };
  if (std::none_of(rows.begin(), rows.end(), vehicle)) return rows.back();
  std::vector<BudgetRowd> totals;
  for (const BudgetRowd& r : rows)
    if (r.total && r.group != Group::all && !vehicle(r)) totals.push_back(r);
  return rss_total(totals, Group::all);
}

/// What the vehicle rows of `rows` leave of each tolerance for the
/// instruments, sqrt(T^2 - V^2) with V the `vehicle,total` row's column
/// (T itself without vehicle rows).
/// @throws InputError when the vehicle alone reaches a tolerance.
inline std::vector<double> instruments_room(const std::vector<BudgetRowd>& rows,
                                            const std::vector<Tolerance>& tolerances) {
  const auto vehicle = std::find_if(rows.begin(), rows.end(),
                                    [](const BudgetRowd& r) { return r.total && r.group == Group::vehicle; });
  std::vector<double> room;
  for (const Tolerance& t : tolerances) {
    if (vehicle == rows.end()) {
      room.push_back(t.value_si);
      continue;
    }
    const double v = column_value(*vehicle, t.column);
    if (v >= t.value_si) {
      const ColumnInfo& c = columns()[t.column];
      std::ostringstream m;
      m << "the vehicle's dispersions alone give " << c.name << " " << v / c.si_per_unit
        << " against its tolerance " << t.value_si / c.si_per_unit
        << ": no instrument accuracy meets it (loosen the tolerance or the vehicle_dispersions)";
      throw InputError(m.str());
    }
    room.push_back(std::sqrt(t.value_si * t.value_si - v * v));
  }
  return room;
}
}  // namespace detail

/// The allocations for `tolerances` from `rows`, the budget (or the
/// dispersion) at the configured values: coefficient rows (and vehicle
/// rows), then the totals, `all,total` last. Vehicle rows are not
/// allocated: the instruments get what they leave of each tolerance
/// (detail::instruments_room), and spec_scale scales the instruments only.
/// @param errors the configured package (SI), whose values the rows are at
/// @param rows budget_rows or dispersion_rows of `errors`
/// @param tolerances 1-sigma bounds on the rows' columns (SI)
/// @return one row per configured coefficient with a row in `rows`
/// @throws InputError when the vehicle rows alone reach a tolerance
inline Requirements requirements(const InstrumentErrorsd& errors, const std::vector<BudgetRowd>& rows,
                                 const std::vector<Tolerance>& tolerances) {
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<double> room = detail::instruments_room(rows, tolerances);
  struct Term {
    RequirementRow row;
    std::vector<double> s;  ///< per tolerance: column value per unit of the coefficient
  };
  std::vector<Term> terms;
  for (Coefficient c : all_coefficients()) {
    const double configured = errors.largest(c);
    if (configured == 0) continue;
    const auto at = std::find_if(rows.begin(), rows.end(), [&](const BudgetRowd& r) {
      return !r.total && r.group != Group::vehicle && r.term == c;
    });
    if (at == rows.end()) continue;  // not a budget of `errors`
    const BudgetRowd& r = *at;
    Term t;
    t.row.coefficient = c;
    t.row.configured = configured;
    t.row.si_per_unit = r.si_per_unit;
    t.row.alone_max = inf;
    for (std::size_t j = 0; j < tolerances.size(); ++j) {
      t.s.push_back(column_value(r, tolerances[j].column) / configured);
      if (t.s[j] > 0 && room[j] / t.s[j] < t.row.alone_max) {
        t.row.alone_max = room[j] / t.s[j];
        t.row.binding = tolerances[j].column;
      }
    }
    terms.push_back(t);
  }
  // Each coefficient first gets 1/n of every tolerance's variance (what the
  // vehicle leaves of it), then all
  // are scaled by one factor until the first tolerance is met exactly.
  const double root_n = std::sqrt(double(terms.size()));
  double common = inf;
  for (std::size_t j = 0; j < tolerances.size(); ++j) {
    double sum2 = 0;
    for (const Term& t : terms)
      if (std::isfinite(t.row.alone_max)) sum2 += std::pow(t.row.alone_max / root_n * t.s[j], 2);
    if (sum2 > 0) common = std::min(common, room[j] / std::sqrt(sum2));
  }
  Requirements out;
  for (Term& t : terms) {
    t.row.balanced = t.row.alone_max / root_n * common;
    out.rows.push_back(t.row);
  }
  out.spec_scale = inf;
  const BudgetRowd instruments = detail::instruments_total(rows);
  for (std::size_t j = 0; j < tolerances.size(); ++j) {
    const double total = column_value(instruments, tolerances[j].column);
    if (total > 0 && room[j] / total < out.spec_scale) {
      out.spec_scale = room[j] / total;
      out.spec_binding = tolerances[j].column;
    }
  }
  return out;
}

/// The same from a trajectory, an instrument package and a propagator.
template <typename Trajectory, typename Propagator>
Requirements requirements(const Trajectory& mission, const InstrumentErrorsd& errors,
                          const std::vector<Tolerance>& tolerances, const Propagator& propagator) {
  return requirements(errors, budget(mission, errors, propagator), tolerances);
}

}  // namespace strapdown
