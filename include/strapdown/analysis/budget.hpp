#pragma once
/// @file analysis/budget.hpp
/// The error budget at injection: each source's errors (local or inertial), the
/// per-coefficient RSS rows (eq. 27), the group totals and the memo's orbit
/// error (Table 5), plus the per-unit tables (Table 3 and per source).

#include "strapdown/analysis/aided.hpp"
#include "strapdown/analysis/columns.hpp"
#include "strapdown/analysis/covariance.hpp"
#include "strapdown/analysis/injection.hpp"
#include "strapdown/instruments/instrument_errors.hpp"
#include "strapdown/nominal/mission.hpp"
#include "strapdown/propagation/propagator.hpp"
#include "strapdown/nominal/trajectory.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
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
/// column, dH and E from the RSS components; for a random term the 1-sigma
/// of its covariance) or a total.
template <typename T>
struct BudgetRow : ErrorColumns<T> {
  Group group = Group::all;  ///< gyro | accelerometer | alignment | aiding | all
  std::string coefficient;  ///< e0 ... scale_factor, a sensor of `aiding`, or total
  bool total = false;
  Vector3<T> value = Vector3<T>::Zero();  ///< configured per axis, SI (a 3x3 term: row maxima)
  std::string unit;          ///< the unit the CSV writes `value` in (CoefficientInfo::unit)
  T si_per_unit = T(1);      ///< one `unit` in SI: the CSV writes value / si_per_unit
  Coefficient term = Coefficient::drift;  ///< the coefficient of a non-total row
};
using BudgetRowd = BudgetRow<double>;

/// A row of `--table orbit`: one coefficient or a total, as budget rows
/// are, with each orbit element's change (orbit_elements' order, SI): RSS
/// over the coefficient's sources of the signed changes, 1 sigma for a
/// random term. NaN where an element is undefined (the node of an
/// equatorial orbit).
template <typename T>
struct OrbitRow {
  Group group = Group::all;
  std::string coefficient;
  bool total = false;
  Elements<T> change = Elements<T>::Zero();
};
using OrbitRowd = OrbitRow<double>;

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
void accumulate_squares(OrbitRow<T>& acc, const OrbitRow<T>& x) {
  acc.change += x.change.cwiseAbs2();
}
/// Element by element: GCC 12's AVX-512 square root of eight doubles
/// (_mm512_rsqrt14_pd, for Eigen's cwiseSqrt) warns of an uninitialised
/// operand where there is none.
template <typename T>
Elements<T> element_roots(const Elements<T>& x) {
  Elements<T> out;
  for (int k = 0; k < element_count; ++k) out(k) = std::sqrt(x(k));
  return out;
}
template <typename T>
void take_roots(OrbitRow<T>& acc) {
  acc.change = element_roots(acc.change);
}
/// The total of `group` over `rows`: of the rows of that group, or of all
/// of them for Group::all.
template <typename Row>
Row rss_total(const std::vector<Row>& rows, Group group) {
  Row t;
  t.group = group;
  t.coefficient = "total";
  t.total = true;
  for (const Row& r : rows)
    if (group == Group::all || r.group == group) accumulate_squares(t, r);
  take_roots(t);
  return t;
}
}  // namespace detail

/// Whether c has a budget row: the memo's terms always (Table 5's rows), a
/// datasheet's term when configured.
template <typename T>
bool has_row(Coefficient c, const InstrumentErrors<T>& values) {
  return std::size_t(c) < memo_coefficient_count || values.configured(c);
}

/// One row per coefficient (RSS over its sources, eq. 27), in budget order;
/// in the local frame dH and E from each row's magnitudes. A random term's
/// row holds the 1-sigma of its covariance in `random` (covariance_columns).
/// `values` fills the value cells; `k` gives g0 for their unit and mu for
/// a random term's orbit error. With aiding, each sensor's measurement
/// noise follows as a row of group `aiding` (its 1-sigma, as a random
/// term's).
template <typename T>
std::vector<BudgetRow<T>> coefficient_rows(const InstrumentErrors<T>& values,
                                           const std::vector<SourceImpact<T>>& impacts,
                                           T speed_m_s, T radius_m, const Constants<T>& k, Frame frame = Frame::local,
                                           const RandomCovariance<T>& random = {},
                                           const std::vector<AidingNoise<T>>& noise = {}) {
  const T mu = k.mu_m3_s2;
  std::vector<BudgetRow<T>> rows;
  const auto noise_rows = [&]() {
    for (const AidingNoise<T>& n : noise) {
      BudgetRow<T> row;
      row.group = Group::aiding;
      row.coefficient = n.sensor;
      row.value = n.value;
      row.unit = n.unit;
      row.si_per_unit = n.si_per_unit;
      static_cast<ErrorColumns<T>&>(row) = covariance_columns(n.covariance, random.nominal.r_i, random.nominal.v_i, mu, frame);
      rows.push_back(row);
    }
  };
  for (Coefficient c : all_coefficients()) {
    if (!has_row(c, values)) continue;
    BudgetRow<T> row;
    row.group = info(c).group;
    row.coefficient = info(c).name;
    row.value = values.row_values(c);
    row.unit = info(c).unit;
    row.si_per_unit = si_per_unit(c, k.g0_m_s2);
    row.term = c;
    if (is_random(c)) {
      static_cast<ErrorColumns<T>&>(row) =
          covariance_columns(random.sum(c), random.nominal.r_i, random.nominal.v_i, mu, frame);
      rows.push_back(row);
      continue;
    }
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
  noise_rows();
  return rows;
}

/// Appends `gyro,total`, `accelerometer,total`, `alignment,total`, with
/// aiding rows `aiding,total`, with vehicle rows (the dispersion's)
/// `vehicle,total`, and `all,total` (RSS of the rows, E and dH
/// included, as the memo's Table 5 totals; the memo has no alignment
/// errors, so its all-instruments row is the RSS of the first two).
template <typename Row>
void append_totals(std::vector<Row>& rows) {
  std::vector<Row> totals;
  for (const Group group : {Group::gyro, Group::accelerometer, Group::alignment})
    totals.push_back(detail::rss_total(rows, group));
  for (const Group group : {Group::aiding, Group::vehicle})
    if (std::any_of(rows.begin(), rows.end(), [group](const Row& r) { return r.group == group; }))
      totals.push_back(detail::rss_total(rows, group));
  rows.insert(rows.end(), totals.begin(), totals.end());
  rows.push_back(detail::rss_total(totals, Group::all));
}

/// Everything a budget is made of: the deterministic sources' propagation
/// and the random terms' covariance; with aiding, each through the
/// filter's gains, and each sensor's measurement noise.
template <typename T>
struct BudgetParts {
  std::vector<Source<T>> sources;
  Propagation<T> propagation;
  std::vector<SourceImpact<T>> impacts;
  RandomCovariance<T> random;
  std::vector<AidingNoise<T>> noise;
};

/// The RK4 step at which a propagator's budget flies the aided filter (and
/// the random terms): its own RK4 step, else its random_step_s.
template <typename T, typename P>
T aided_step_s(const P& propagator) {
  if (const std::optional<T> step_s = propagator.rk4_step_s()) return *step_s;
  return T(propagator.random_step_s());
}

/// The parts of a budget with `aiding` (aided_covariance): the filter of
/// `errors`; through its gains each of `report` and each random term of
/// `report_errors` that the filter carries (a term of `errors` at another
/// value: the covariance scales with the value's square; one it does not
/// carry has no part).
template <typename Trajectory, typename T>
BudgetParts<T> aided_parts(const Trajectory& mission, const InstrumentErrors<T>& errors, const Aiding& aiding,
                           const std::vector<Source<T>>& report, const InstrumentErrors<T>& report_errors, T step_s,
                           Frame frame) {
  AidedCovariance<T> a = aided_covariance(mission, errors, aiding, report, step_s);
  BudgetParts<T> b;
  b.sources = report;
  b.propagation = std::move(a.flight);
  b.propagation.errors = std::move(a.errors);
  const std::vector<RandomTerm<T>> wanted = random_terms(report_errors);
  std::vector<RandomTerm<T>> terms;
  for (const RandomTerm<T>& w : wanted) {
    const auto it = std::find_if(a.random.terms.begin(), a.random.terms.end(), [&](const RandomTerm<T>& t) {
      return t.coefficient == w.coefficient && t.axis == w.axis && t.tau_s == w.tau_s;
    });
    if (it == a.random.terms.end()) continue;
    RandomTerm<T> t = w;
    t.covariance = it->covariance * ((w.value / it->value) * (w.value / it->value));
    terms.push_back(t);
  }
  b.random.terms = std::move(terms);
  b.random.nominal = a.random.nominal;
  b.noise = std::move(a.noise);
  b.impacts = source_impacts(b.propagation, b.sources, mission.constants.mu_m3_s2, frame);
  return b;
}

/// The parts of a budget, with `step_or_propagator` (as_propagator). A
/// propagator that flies RK4 (rk4_step_s) gives the sources and the random
/// terms from one pass (propagate_with_covariance); another's sources are
/// its own, and the random terms get an RK4 pass at its random_step_s.
/// With `aiding` (any sensor), the parts through the filter (aided_parts)
/// at the propagator's aided_step_s. Without the argument (NoAiding,
/// aiding.hpp) none of the filter is compiled; so for every analysis below.
template <typename Trajectory, typename T, typename P, typename A = NoAiding>
BudgetParts<T> budget_parts(const Trajectory& mission, const InstrumentErrors<T>& errors,
                            const P& step_or_propagator, Frame frame, const A& aiding = {}) {
  check_aiding_type<A>();
  const auto propagator = as_propagator<T>(step_or_propagator);
  check_propagator<decltype(propagator), Trajectory>();
  if constexpr (may_aid_v<A>) {
    if (aiding.any()) {
      if constexpr (std::is_same_v<T, double>)
        return aided_parts(mission, errors, aiding, sources(errors), errors, aided_step_s<T>(propagator), frame);
      else
        throw std::invalid_argument("the aided filter is computed in double only");
    }
  }
  BudgetParts<T> b;
  b.sources = sources(errors);
  if (const std::optional<T> step_s = propagator.rk4_step_s()) {
    auto [prop, random] = propagate_with_covariance(mission, b.sources, errors, *step_s, T(covariance_quadrature_s),
                                                    source_method(propagator));
    b.propagation = std::move(prop);
    b.random = std::move(random);
  } else {
    b.propagation = propagator(mission, b.sources);
    b.random = random_covariance(mission, errors, T(propagator.random_step_s()));
  }
  b.impacts = source_impacts(b.propagation, b.sources, mission.constants.mu_m3_s2, frame);
  return b;
}

/// Every analysis below takes `propagator` as a propagator object
/// (propagate.hpp: Rk4Propagator, CvodePropagator) or as a number, the RK4
/// step in seconds; by default RK4 at the memo's 0.01 s.
/// (Each takes it as `typename Propagator = Rk4Propagator<T>, typename =
/// if_propagator<Propagator, T>`.)
template <typename Propagator, typename T>
using if_propagator = std::enable_if_t<is_step_or_propagator_v<Propagator, T>>;

/// The rows and totals of a budget's parts (`values` fills the value cells).
template <typename Trajectory, typename T>
std::vector<BudgetRow<T>> budget_rows(const Trajectory& mission, const InstrumentErrors<T>& values,
                                      const BudgetParts<T>& b, Frame frame) {
  const Propagation<T>& p = b.propagation;
  std::vector<BudgetRow<T>> rows = coefficient_rows(values, b.impacts, p.nominal.v_i.norm(), p.nominal.r_i.norm(),
                                                    mission.constants, frame, b.random, b.noise);
  append_totals(rows);
  return rows;
}

/// The memo's Table 5 for an instrument package: the coefficient rows and
/// the three totals, propagated by `propagator`, with the components in
/// `frame`. Random terms' rows are 1-sigma and add to the totals as the
/// deterministic rows do (taken as 1 sigma, as the memo does). With
/// `aiding`, every row is through the aided filter's gains (aided.hpp),
/// each sensor's noise has a row, and the totals are the roots of the
/// filter's covariance.
template <typename Trajectory, typename T, typename Propagator = Rk4Propagator<T>,
          typename = if_propagator<Propagator, T>, typename A = NoAiding>
std::vector<BudgetRow<T>> budget(const Trajectory& mission, const InstrumentErrors<T>& errors,
                                 const Propagator& propagator = {}, Frame frame = Frame::local,
                                 const A& aiding = {}) {
  return budget_rows(mission, errors, budget_parts(mission, errors, propagator, frame, aiding), frame);
}

/// `--table orbit`'s rows and the nominal injection orbit's elements they
/// are changes of (orbit_elements).
template <typename T>
struct OrbitBudget {
  std::vector<OrbitRow<T>> rows;
  Elements<T> nominal;
};

/// `--table orbit`: the budget's rows (the same coefficients and totals)
/// as changes of the orbit elements at injection (orbit_elements, inertial
/// by definition): each source's signed (dR, dV) through the element
/// Jacobian, RSS over the coefficient's sources; a random term's 1 sigma
/// from J P J'. FrameError when R x V vanishes at injection (no orbit
/// plane).
template <typename Trajectory, typename T, typename Propagator = Rk4Propagator<T>,
          typename = if_propagator<Propagator, T>, typename A = NoAiding>
OrbitBudget<T> orbit_budget(const Trajectory& mission, const InstrumentErrors<T>& errors,
                            const Propagator& propagator = {}, const A& aiding = {}) {
  const BudgetParts<T> b = budget_parts(mission, errors, propagator, Frame::inertial, aiding);
  const NavState<T>& x = b.propagation.nominal;
  if (!(x.r_i.cross(x.v_i).norm() > T(1e-12) * x.r_i.norm() * x.v_i.norm()))
    throw FrameError("the final velocity is zero or parallel to R: the orbit plane, and so the orbit elements "
                     "of the orbit budget, are undefined");
  const Eigen::Matrix<T, element_count, 6> J = element_jacobian(x.r_i, x.v_i, mission.constants.mu_m3_s2);
  Elements<T> undefined = Elements<T>::Zero();  // NaN where an element is undefined (J's row is NaN), else 0
  for (int i = 0; i < element_count; ++i)
    if (std::isnan(J(i, 0))) undefined(i) = J(i, 0);
  std::vector<OrbitRow<T>> rows;
  for (Coefficient c : all_coefficients()) {
    if (!has_row(c, errors)) continue;
    OrbitRow<T> row;
    row.group = info(c).group;
    row.coefficient = info(c).name;
    Elements<T> variance = undefined;
    if (is_random(c)) {
      variance += (J * b.random.sum(c) * J.transpose()).diagonal().cwiseMax(T(0));
    } else {
      for (std::size_t k = 0; k < b.sources.size(); ++k) {
        if (b.sources[k].coefficient != c) continue;
        const ErrorState<T>& e = b.propagation.errors[k];
        Vector6<T> y;
        y << e.dr_i, e.dv_i;
        variance += (J * y).cwiseAbs2();
      }
    }
    row.change = detail::element_roots(variance);
    rows.push_back(row);
  }
  for (const AidingNoise<T>& n : b.noise) {
    OrbitRow<T> row;
    row.group = Group::aiding;
    row.coefficient = n.sensor;
    row.change = detail::element_roots(Elements<T>(undefined + (J * n.covariance * J.transpose()).diagonal().cwiseMax(T(0))));
    rows.push_back(row);
  }
  append_totals(rows);
  return {rows, orbit_elements(x.r_i, x.v_i, mission.constants.mu_m3_s2, mission.constants.earth_radius_m)};
}

/// The total injection covariance of (dR, dV), SI, in `frame` (local:
/// vertical, horizontal, cross-track at the nominal injection state): every
/// deterministic source as 1 sigma (y y') plus every random term's.
template <typename Trajectory, typename T, typename Propagator = Rk4Propagator<T>,
          typename = if_propagator<Propagator, T>, typename A = NoAiding>
Matrix6<T> injection_covariance(const Trajectory& mission, const InstrumentErrors<T>& errors,
                                const Propagator& propagator = {}, Frame frame = Frame::local,
                                const A& aiding = {}) {
  const BudgetParts<T> b = budget_parts(mission, errors, propagator, Frame::inertial, aiding);
  Matrix6<T> P = b.random.total();
  for (const ErrorState<T>& e : b.propagation.errors) P += outer_covariance(e.dr_i, e.dv_i);
  for (const AidingNoise<T>& n : b.noise) P += n.covariance;
  if (frame == Frame::inertial) return P;
  return local_covariance(P, b.propagation.nominal.r_i, b.propagation.nominal.v_i);
}

/// One config unit of each coefficient (si_per_unit, in SI) on the axes
/// (elements) where `errors` applies it (the memo's Table 3 convention); a
/// Gauss-Markov term keeps its correlation times.
template <typename T>
InstrumentErrors<T> unit_errors(const InstrumentErrors<T>& errors, T g0) {
  InstrumentErrors<T> unit;
  for (Coefficient c : all_coefficients()) {
    const T one = si_per_unit(c, g0);
    for (int axis = 0; axis < 3; ++axis)
      unit[c](axis) = errors[c](axis) != T(0) ? one : T(0);
    unit.matrix(c) = (errors.matrix(c).array() != T(0)).template cast<T>().matrix() * one;
  }
  unit.correlation_s = errors.correlation_s;
  return unit;
}

/// The memo's Table 3: each coefficient at one unit where the package
/// applies it, no totals. With `aiding`, through the gains of the filter
/// of `errors` (so linear in each coefficient: the budget's row divided by
/// the value), without the sensors' rows.
template <typename Trajectory, typename T, typename Propagator = Rk4Propagator<T>,
          typename = if_propagator<Propagator, T>, typename A = NoAiding>
std::vector<BudgetRow<T>> sensitivity(const Trajectory& mission, const InstrumentErrors<T>& errors,
                                      const Propagator& propagator = {}, Frame frame = Frame::local,
                                      const A& aiding = {}) {
  check_aiding_type<A>();
  const InstrumentErrors<T> unit = unit_errors(errors, mission.constants.g0_m_s2);
  std::vector<BudgetRow<T>> rows = [&] {
    if constexpr (may_aid_v<A>) {
      if (aiding.any()) {
        if constexpr (std::is_same_v<T, double>) {
          BudgetParts<T> b = aided_parts(mission, errors, aiding, sources(unit), unit,
                                         aided_step_s<T>(as_propagator<T>(propagator)), frame);
          b.noise.clear();
          return budget_rows(mission, unit, b, frame);
        } else {
          throw std::invalid_argument("the aided filter is computed in double only");
        }
      }
    }
    return budget(mission, unit, propagator, frame);
  }();
  rows.erase(std::remove_if(rows.begin(), rows.end(), [](const BudgetRow<T>& r) { return r.total; }), rows.end());
  return rows;
}

/// Every (coefficient, axis) of the memo's terms at one config unit (in
/// SI), in budget order.
template <typename T>
std::vector<Source<T>> unit_sources(T g0) {
  std::vector<Source<T>> src;
  for (Coefficient c : memo_coefficients())
    for (int axis = 0; axis < 3; ++axis) src.push_back({c, axis, si_per_unit(c, g0)});
  return src;
}

/// Every axis or element of the datasheet terms configured in `errors`, at
/// one config unit (in SI): a misalignment's off-diagonal elements, a
/// g-sensitivity's nine, the other terms' three axes (Gauss-Markov terms
/// with their correlation times).
template <typename T>
InstrumentErrors<T> unit_datasheet_terms(const InstrumentErrors<T>& errors, T g0) {
  InstrumentErrors<T> unit;
  for (Coefficient c : all_coefficients()) {
    if (std::size_t(c) < memo_coefficient_count || !errors.configured(c)) continue;
    const T one = si_per_unit(c, g0);
    if (info(c).shape == Shape::axes) unit[c].setConstant(one);
    else
      unit.matrix(c) = (c == Coefficient::g_sensitivity ? Matrix3<T>::Ones()
                                                        : Matrix3<T>(Matrix3<T>::Ones() - Matrix3<T>::Identity())) *
                       one;
  }
  unit.correlation_s = errors.correlation_s;
  return unit;
}

/// Signed injection errors of every (coefficient, axis) of the memo's terms
/// at one config unit (per deg/h, per g, ...).
template <typename Trajectory, typename T = typename Trajectory::Scalar, typename Propagator = Rk4Propagator<T>,
          typename = if_propagator<Propagator, T>>
std::vector<SourceImpact<T>> per_source(const Trajectory& mission, const Propagator& propagator = {},
                                        Frame frame = Frame::local) {
  const std::vector<Source<T>> src = unit_sources(mission.constants.g0_m_s2);
  return source_impacts(as_propagator<T>(propagator)(mission, src), src, mission.constants.mu_m3_s2, frame);
}

/// The same, then every axis or element of the datasheet terms configured
/// in `errors` at one unit: a deterministic one signed, a random one as
/// 1-sigma per unit of its PSD root (or sigma), by axis.
template <typename Trajectory, typename T, typename Propagator = Rk4Propagator<T>,
          typename = if_propagator<Propagator, T>, typename A = NoAiding>
std::vector<SourceImpact<T>> per_source(const Trajectory& mission, const InstrumentErrors<T>& errors,
                                        const Propagator& step_or_propagator = {}, Frame frame = Frame::local,
                                        const A& aiding = {}) {
  check_aiding_type<A>();
  const auto propagator = as_propagator<T>(step_or_propagator);
  const T g0 = mission.constants.g0_m_s2;
  const InstrumentErrors<T> unit = unit_datasheet_terms(errors, g0);
  std::vector<Source<T>> src = unit_sources(g0);
  for (const Source<T>& s : sources(unit)) src.push_back(s);
  auto [out, random] = [&]() -> std::pair<std::vector<SourceImpact<T>>, RandomCovariance<T>> {
    if constexpr (may_aid_v<A>) {
      if (aiding.any()) {
        // Through the gains of the filter of `errors`: a term it does not
        // carry is an error it does not know of.
        if constexpr (std::is_same_v<T, double>) {
          BudgetParts<T> b = aided_parts(mission, errors, aiding, src, unit, aided_step_s<T>(propagator), frame);
          return {std::move(b.impacts), std::move(b.random)};
        } else {
          throw std::invalid_argument("the aided filter is computed in double only");
        }
      }
    }
    return {source_impacts(propagator(mission, src), src, mission.constants.mu_m3_s2, frame),
            random_covariance(mission, unit, T(propagator.random_step_s()))};
  }();
  for (const RandomTerm<T>& t : random.terms) {
    SourceImpact<T> s;
    static_cast<ErrorColumns<T>&>(s) =
        covariance_columns(t.covariance, random.nominal.r_i, random.nominal.v_i, mission.constants.mu_m3_s2, frame);
    s.source = Source<T>{t.coefficient, t.axis, t.value};
    out.push_back(s);
  }
  return std::move(out);  // a structured binding is not moved on return
}

}  // namespace strapdown
