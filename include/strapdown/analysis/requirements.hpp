#pragma once
/// @file analysis/requirements.hpp
/// The inverse problem the memo sets out to answer: from allowed injection
/// errors to required instrument accuracy. Everything follows from the
/// linearity of the error equations: a coefficient's row is proportional to
/// its value, so one budget at the configured values gives every allocation.

#include "strapdown/analysis/budget.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace strapdown {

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
  double spec_scale = 0;  ///< factor on the whole configured spec before a tolerance is exceeded
  std::size_t spec_binding = 0;
};

/// `rows` is the budget at the configured values (coefficient rows, then the
/// totals, `all,total` last).
inline Requirements requirements(const InstrumentErrorsd& errors, const std::vector<BudgetRowd>& rows,
                                 const std::vector<Tolerance>& tolerances) {
  const double inf = std::numeric_limits<double>::infinity();
  struct Term {
    RequirementRow row;
    std::vector<double> s;  ///< per tolerance: column value per unit of the coefficient
  };
  std::vector<Term> terms;
  for (Coefficient c : all_coefficients()) {
    const double configured = errors.largest(c);
    if (configured == 0) continue;
    const auto at = std::find_if(rows.begin(), rows.end(), [&](const BudgetRowd& r) { return !r.total && r.term == c; });
    if (at == rows.end()) continue;  // not a budget of `errors`
    const BudgetRowd& r = *at;
    Term t;
    t.row.coefficient = c;
    t.row.configured = configured;
    t.row.si_per_unit = r.si_per_unit;
    t.row.alone_max = inf;
    for (std::size_t j = 0; j < tolerances.size(); ++j) {
      t.s.push_back(column_value(r, tolerances[j].column) / configured);
      if (t.s[j] > 0 && tolerances[j].value_si / t.s[j] < t.row.alone_max) {
        t.row.alone_max = tolerances[j].value_si / t.s[j];
        t.row.binding = tolerances[j].column;
      }
    }
    terms.push_back(t);
  }
  // Each coefficient first gets 1/n of every tolerance's variance, then all
  // are scaled by one factor until the first tolerance is met exactly.
  const double root_n = std::sqrt(double(terms.size()));
  double common = inf;
  for (std::size_t j = 0; j < tolerances.size(); ++j) {
    double sum2 = 0;
    for (const Term& t : terms)
      if (std::isfinite(t.row.alone_max)) sum2 += std::pow(t.row.alone_max / root_n * t.s[j], 2);
    if (sum2 > 0) common = std::min(common, tolerances[j].value_si / std::sqrt(sum2));
  }
  Requirements out;
  for (Term& t : terms) {
    t.row.balanced = t.row.alone_max / root_n * common;
    out.rows.push_back(t.row);
  }
  out.spec_scale = inf;
  for (const Tolerance& tol : tolerances) {
    const double total = column_value(rows.back(), tol.column);
    if (total > 0 && tol.value_si / total < out.spec_scale) {
      out.spec_scale = tol.value_si / total;
      out.spec_binding = tol.column;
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
