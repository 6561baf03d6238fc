#pragma once
/// @file analysis/breakdown.hpp
/// Where the injection error comes from: the contribution of each flight
/// phase (a source switched on only inside that window, still propagated to
/// injection), and the error growth over time. Both follow from linearity:
/// the phase contributions of a source add up to its full-run error.

#include "strapdown/analysis/budget.hpp"
#include "strapdown/analysis/injection.hpp"
#include "strapdown/propagation/propagator.hpp"

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace strapdown {

/// One coefficient during one phase: its axes at their configured values
/// (signed, summed over axes, so that the phases of a coefficient add up),
/// in the chosen frame at the nominal injection state. In the local frame
/// dH and E are the memo's orbit error of the signed components, da is
/// signed (adds up), de and dplane are of the summed errors.
struct PhaseRow : ErrorColumns<double> {
  Coefficient coefficient;
  std::string phase;
  Vector3d value;  ///< configured per axis, SI
  double si_per_unit = 1;  ///< one config unit of the coefficient in SI (BudgetRow::si_per_unit)
};

/// The phase breakdown and the windowed sources behind it.
struct PhaseBreakdown {
  std::vector<FlightPhase<double>> phases;  ///< the trajectory's phases()
  std::vector<Sourced> sources;         ///< each configured source once per phase, phase-minor
  std::vector<ErrorStated> errors;      ///< at injection, one per entry of `sources`
  std::vector<PhaseRow> rows;           ///< coefficient-major, phases in time order
};

/// Each source of `errors` once per phase of `phases`, windowed to it
/// (phase-minor).
inline std::vector<Sourced> phase_sources(const InstrumentErrorsd& errors,
                                          const std::vector<FlightPhase<double>>& phases) {
  std::vector<Sourced> out;
  for (const Sourced& s : sources(errors))
    for (const FlightPhase<double>& p : phases) {
      Sourced w = s;
      w.window_begin_s = p.begin_s;
      w.window_end_s = p.end_s;
      out.push_back(w);
    }
  return out;
}

/// The rows of b (its phases, sources and their errors at injection set),
/// coefficient-major, phases in time order: each coefficient's errors in a
/// phase summed over its axes, about the injection state (r, v) of
/// `mission`, in `frame`.
template <typename Trajectory>
void set_phase_rows(PhaseBreakdown& b, const Trajectory& mission, const InstrumentErrorsd& errors, const Vector3d& r,
                    const Vector3d& v, Frame frame) {
  for (Coefficient c : all_coefficients()) {
    if (is_random(c) || !errors.configured(c)) continue;
    for (std::size_t p = 0; p < b.phases.size(); ++p) {
      Vector3d dr = Vector3d::Zero(), dv = Vector3d::Zero();
      for (std::size_t k = 0; k < b.sources.size(); ++k)
        if (b.sources[k].coefficient == c && k % b.phases.size() == p) {
          dr += b.errors[k].dr_i;
          dv += b.errors[k].dv_i;
        }
      PhaseRow row;
      static_cast<ErrorColumns<double>&>(row) = error_columns(r, v, dr, dv, mission.constants.mu_m3_s2, frame);
      row.coefficient = c;
      row.phase = b.phases[p].name;
      row.value = errors.row_values(c);
      row.si_per_unit = si_per_unit(c, mission.constants.g0_m_s2);
      b.rows.push_back(row);
    }
  }
}

/// With `aiding`, through the gains of the config's filter, each phase's
/// windowed source an error the filter does not know of; that is the
/// coefficient's own error only for a considered one (the filter never
/// updates it), so `aiding.estimate` must be empty (std::invalid_argument).
template <typename Trajectory, typename Propagator, typename A = NoAiding>
PhaseBreakdown phase_breakdown(const Trajectory& mission, const InstrumentErrorsd& errors,
                               const Propagator& propagator, Frame frame = Frame::local,
                               const A& aiding = {}) {
  check_aiding_type<A>();
  PhaseBreakdown out;
  out.phases = mission.phases();
  out.sources = phase_sources(errors, out.phases);
  const Propagationd prop = [&] {
    if constexpr (may_aid_v<A>) {
      if (aiding.any()) {
        if (!aiding.estimate.empty())
          throw std::invalid_argument("phase_breakdown: an estimated term's error has no split by phase");
        AidedCovariance<double> a = aided_covariance(mission, errors, aiding, out.sources,
                                                     aided_step_s<double>(as_propagator<double>(propagator)));
        Propagationd p = std::move(a.flight);
        p.errors = std::move(a.errors);
        return p;
      }
    }
    return Propagationd(propagator(mission, out.sources));
  }();
  out.errors = prop.errors;
  set_phase_rows(out, mission, errors, prop.nominal.r_i, prop.nominal.v_i, frame);
  return out;
}

/// A coefficient's errors at time t: RSS over its axes of the components in
/// the local frame of the nominal state at t, or in the inertial axes (only
/// the components are set).
struct HistoryRow : ErrorColumns<double> {
  double t_s = 0;
  Coefficient coefficient = Coefficient::drift;
  bool total = false;  ///< an aided history's `all,total` row (aided_history): not a coefficient's
};

/// The cross-track direction of the launch plane, from the trajectory: at
/// launch V may be zero, and the plane is then the one R(0) and the first
/// acceleration's thrust C(0) f(0) span (the memo's frame: its Y, north);
/// for a vertical launch (C f along R), the body pitch axis C(0) y.
template <typename Trajectory>
Vector3d launch_cross_track(const Trajectory& traj) {
  const Interval<double> first = event_intervals(traj).front();
  const NavStated x0 = traj.initial_state();
  const Vector3d f_i = x0.C_ib * traj.outputs(traj.segment(first), first.begin_s).f_b;
  const Vector3d u_v = x0.r_i.normalized();
  Vector3d h = u_v.cross(f_i);
  if (!(h.norm() > 1e-9 * f_i.norm())) h = x0.C_ib.col(1) - u_v * u_v.dot(x0.C_ib.col(1));
  return h.normalized();
}

/// The local frame at any time of the flight. Where V = 0 (at launch), the
/// vertical is R and the cross-track axis `cross_track` (from
/// launch_cross_track), made normal to R.
inline Matrix3d local_frame_in_flight(const Vector3d& r, const Vector3d& v, const Vector3d& cross_track) {
  const Vector3d h = r.cross(v);
  if (h.norm() > 1e-12 * r.norm() * std::max(v.norm(), 1e-300)) return local_frame(r, v);
  const Vector3d u_v = r.normalized();
  const Vector3d u_c = (cross_track - u_v * u_v.dot(cross_track)).normalized();
  Matrix3d L;
  L.row(0) = u_v.transpose();
  L.row(1) = u_c.cross(u_v).transpose();
  L.row(2) = u_c.transpose();
  return L;
}

/// Rows for every configured coefficient at the start, every `every_s`
/// seconds of the grid and at injection, RK4 at step_s (every_s must be a
/// whole number of steps). The last time is injection and matches the budget.
template <typename Trajectory>
std::vector<HistoryRow> history(const Trajectory& mission, const InstrumentErrorsd& errors,
                                double step_s, double every_s, Frame frame = Frame::local) {
  const std::int64_t stride = whole_steps(every_s, step_s, std::string("the history interval"));
  if (stride <= 0) throw TimelineError("the history interval must be at least one step");
  const std::vector<Sourced> src = sources(errors);
  const Lanes lanes = source_lanes(mission, src);
  const double end_s = injection_time_s(mission);
  std::vector<HistoryRow> rows;
  const Vector3d cross_track = launch_cross_track(mission);
  const auto record = [&](const Eigen::VectorXd& x, double t) {
    const NavStated nav = layout::nav_state(x.data());
    const Matrix3d L =
        frame == Frame::local ? local_frame_in_flight(nav.r_i, nav.v_i, cross_track) : Matrix3d::Identity();
    for (Coefficient c : all_coefficients()) {
      if (is_random(c) || !errors.configured(c)) continue;
      HistoryRow row;
      row.t_s = t;
      row.coefficient = c;
      for (std::size_t k = 0; k < src.size(); ++k) {
        if (src[k].coefficient != c) continue;
        const ErrorStated e = layout::error_state(x.data(), lanes, k);
        row.dv_m_s += (L * e.dv_i).cwiseAbs2();
        row.dr_m += (L * e.dr_i).cwiseAbs2();
      }
      row.dv_m_s = row.dv_m_s.cwiseSqrt();
      row.dr_m = row.dr_m.cwiseSqrt();
      rows.push_back(row);
    }
  };
  record(initial_packed(mission, src, lanes), event_intervals(mission).front().begin_s);
  propagate(mission, src, step_s, [&](const Eigen::VectorXd& x, double t) {
    // Steps end on the grid except where shortened to an event.
    const std::int64_t n = grid_index(t, step_s);
    if ((n >= 0 && n % stride == 0) || std::abs(t - end_s) <= grid_tolerance * step_s) record(x, t);
  });
  return rows;
}

/// The history with `aiding` (docs/model.md section 8): the filter's 1
/// sigma of the navigation error, rows `all,total`, at the start, at each
/// measurement time twice (before and after its update: the saw-tooth), at
/// every multiple of every_s and at injection. RK4 at step_s (every_s a
/// whole number of steps, as `history`); the last row is the budget's
/// total.
template <typename Trajectory>
std::vector<HistoryRow> aided_history(const Trajectory& mission, const InstrumentErrorsd& errors,
                                      const Aiding& aiding, double step_s, double every_s,
                                      Frame frame = Frame::local) {
  const std::int64_t stride = whole_steps(every_s, step_s, std::string("the history interval"));
  if (stride <= 0) throw TimelineError("the history interval must be at least one step");
  const double end_s = injection_time_s(mission);
  std::vector<double> record;
  for (std::int64_t k = 1;; ++k) {
    const double t = double(k * stride) * step_s;
    if (t > end_s + grid_tolerance * step_s) break;
    record.push_back(t);
  }
  const AidedCovariance<double> a = aided_covariance(mission, errors, aiding, {}, step_s, aided_node_spacing_s, record);
  const Vector3d cross_track = launch_cross_track(mission);
  std::vector<HistoryRow> rows;
  for (const auto& e : a.epochs) {
    const Matrix3d L =
        frame == Frame::local ? local_frame_in_flight(e.r_i, e.v_i, cross_track) : Matrix3d::Identity();
    HistoryRow row;
    row.t_s = e.t_s;
    row.total = true;
    row.dr_m = (L * e.covariance.topLeftCorner<3, 3>() * L.transpose()).diagonal().cwiseMax(0.0).cwiseSqrt();
    row.dv_m_s = (L * e.covariance.bottomRightCorner<3, 3>() * L.transpose()).diagonal().cwiseMax(0.0).cwiseSqrt();
    rows.push_back(row);
  }
  return rows;
}

}  // namespace strapdown
