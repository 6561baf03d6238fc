#pragma once
/// @file analysis/dispersion.hpp
/// The true state's dispersion at injection, source by source, with the
/// guidance linearised in the loop (docs/model.md section 9). The vehicle
/// steers by its computed attitude: its computer follows the attitude
/// program exactly on the unguided stages, and the law's commands on the
/// guided ones; the law reads the navigated state. So the navigated flight
/// n is perturbed by the accelerometers' errors alone (and, inside each
/// guidance cycle, by the gyros' drift of the computed attitude away from
/// the command), the guidance answers n, and the truth is x = n - e with e
/// the navigation error (the budget's). With eta = Phi(t, 0)^-1 dn (the
/// aided filter's coordinates, z = Phi^-1 (0; I)):
///   eta' = z (a dd + C df_b),
/// dd the navigated thrust axis's deviation (zero on the unguided stages),
/// a the thrust acceleration, df_b the accelerometers' error. At each cycle
/// boundary t_j the law's plan p = (a, b, t_c) moves by dp = K_j ds (ds =
/// dR, dV, the axis, the sensed thrust scale; K_j = -J_p^-1 dF/ds by central
/// differences of the law's predictor); in the terminal phase (a, t_c) from
/// the speeds' rows with b held, dp = K_j ds + H_j dp, and in the last
/// cycle t_c alone;
/// the command at the cycle's end moves by U_j dp (a, b), and the axis
/// over the cycle by the slerp's derivatives in its two ends, plus the
/// computed attitude's drift theta = int dw_b since t_j: C (theta x e_x).
/// At cutoff, dx = Phi(t_c, 0) eta + n'(t_c) dt_c - e(t_c).

#include "strapdown/analysis/aided.hpp"
#include "strapdown/analysis/breakdown.hpp"
#include "strapdown/analysis/budget.hpp"
#include "strapdown/analysis/guidance.hpp"
#include "strapdown/nominal/vehicle_dispersion.hpp"
#include "strapdown/propagation/propagator.hpp"
#include "strapdown/propagation/transition.hpp"

#include <Eigen/Dense>

#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <vector>

namespace strapdown {

/// One source's true dispersion at injection: the state where the engine
/// actually stops less the nominal's at its cutoff, the cutoff's change
/// and the propellant left's.
struct SourceDispersion {
  ErrorState<double> truth;  ///< dr_i, dv_i (inertial, SI); theta and dC not set
  double dtc_s = 0.0;
  double dprop_kg = 0.0;
};

/// Every source's true dispersion, and the nominal's state at injection
/// (the local frame's).
struct Dispersion {
  std::vector<SourceDispersion> sources;
  std::vector<SourceDispersion> vehicle;  ///< each vehicle dispersion's at 1 sigma, instruments ideal
  NavState<double> nominal;
};

/// The open-loop dispersion of each of sources(errors) on `traj`, the
/// vehicle flying its program by its computed attitude and its stages
/// their burn times: minus the navigation error for a gyro or an alignment
/// source (the truth turns, the computer follows the program), zero for an
/// accelerometer's (the computer alone is wrong); by RK4 at step_s.
template <typename Trajectory>
Dispersion open_loop_dispersion(const Trajectory& traj, const InstrumentErrorsd& errors, double step_s) {
  const std::vector<Sourced> srcs = sources(errors);
  const Propagationd e = Rk4Propagatord{step_s}(traj, srcs);
  Dispersion out;
  out.nominal = e.nominal;
  out.sources.resize(srcs.size());
  for (std::size_t k = 0; k < srcs.size(); ++k)
    if (info(srcs[k].coefficient).group != Group::accelerometer) {
      out.sources[k].truth.dr_i = -e.errors[k].dr_i;
      out.sources[k].truth.dv_i = -e.errors[k].dv_i;
    }
  return out;
}

namespace detail {

/// The law linearised at one cycle of the guided nominal.
/// The plan's change p = (a, b, t_c) after the cycle's solve is
/// dp = K s + H dp_before, s the navigated state's change (R, V, axis,
/// thrust scale): K the solved parameters' sensitivity to s (zero rows for
/// the held ones), H the held ones kept (identity) and the solved ones'
/// sensitivity to them (zero for a full solve).
struct CycleGains {
  double t_s = 0.0;
  Eigen::Matrix<double, 3, 10> K = Eigen::Matrix<double, 3, 10>::Zero();  ///< d(solved p) / d(R, V, axis, k)
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();                            ///< d(p) / d(p held)
  Eigen::Matrix<double, 3, 2> U = Eigen::Matrix<double, 3, 2>::Zero();      ///< d u(t_j + cycle) / d(a, b)
  Vector3d d0, d1;  ///< the axis at t_j and the command at t_j + cycle
};

/// The state s perturbed along its i-th coordinate (R, V, the axis, the
/// thrust scale) by h.
inline GuidedState perturbed(GuidedState s, int i, double h) {
  if (i < 3) s.r_i(i) += h;
  else if (i < 6) s.v_i(i - 3) += h;
  else if (i < 9) s.x_i = (s.x_i + h * Vector3d::Unit(i - 6)).normalized();
  else s.thrust_scale += h;
  return s;
}

/// The law's gains at the cycle starting at s where it solves `solve`,
/// predicted by RK4 at step_s.
inline CycleGains cycle_gains(const Missiond& m, const SteeringPlan& plan, const GuidedState& s, const Guidance& g,
                              double step_s, LawSolve solve) {
  CycleGains c;
  c.t_s = s.t_s;
  const auto F = [&](const SteeringPlan& p, const GuidedState& x) { return plan_residual(m, p, x, g, step_s); };
  Eigen::Matrix3d Jp;
  const double dp[3] = {1e-6, 1e-8, 1e-3};
  for (int j = 0; j < 3; ++j) {
    SteeringPlan hi = plan, lo = plan;
    double* ph[3] = {&hi.a, &hi.b, &hi.cutoff_s};
    double* pl[3] = {&lo.a, &lo.b, &lo.cutoff_s};
    *ph[j] += dp[j];
    *pl[j] -= dp[j];
    Jp.col(j) = (F(hi, s) - F(lo, s)) / (2 * dp[j]);
  }
  Eigen::Matrix<double, 3, 10> Js;
  const double ds[4] = {1.0, 1e-3, 1e-6, 1e-6};  // m, m/s, rad, scale
  for (int i = 0; i < 10; ++i) {
    const double h = ds[i < 3 ? 0 : i < 6 ? 1 : i < 9 ? 2 : 3];
    Js.col(i) = (F(plan, perturbed(s, i, h)) - F(plan, perturbed(s, i, -h))) / (2 * h);
  }
  switch (solve) {
    case LawSolve::steering:  // every residual, every parameter
      c.K = -Jp.fullPivLu().solve(Js);
      break;
    case LawSolve::terminal: {  // the speeds' rows: a and t_c move, b held
      Eigen::Matrix2d M;
      M << Jp(1, 0), Jp(1, 2), Jp(2, 0), Jp(2, 2);
      const Eigen::FullPivLU<Eigen::Matrix2d> lu(M);
      const Eigen::Matrix<double, 2, 10> k = -lu.solve(Js.middleRows<2>(1));
      const Eigen::Vector2d held = -lu.solve(Jp.block<2, 1>(1, 1));
      c.K.row(0) = k.row(0);
      c.K.row(2) = k.row(1);
      c.H(0, 1) = held(0);
      c.H(1, 1) = 1.0;
      c.H(2, 1) = held(1);
      break;
    }
    case LawSolve::cutoff:  // the speed's row: t_c moves, a and b held
      c.K.row(2) = -Js.row(1) / Jp(1, 2);
      c.H(0, 0) = c.H(1, 1) = 1.0;
      c.H.block<1, 2>(2, 0) = -Jp.block<1, 2>(1, 0) / Jp(1, 2);
      break;
  }
  const double tau = s.t_s + g.cycle_s - plan.t0;
  const Vector3d n = plan.e1 + (plan.a + plan.b * tau) * plan.e2;
  c.d1 = n.normalized();
  const Vector3d du_da = (Matrix3d::Identity() - c.d1 * c.d1.transpose()) * plan.e2 / n.norm();
  c.U.col(0) = du_da;
  c.U.col(1) = tau * du_da;
  c.d0 = s.x_i;
  return c;
}

/// The slerp's derivative at s in its start (end = false) or end, by
/// central differences of unit directions.
inline Matrix3d slerp_derivative(const Vector3d& d0, const Vector3d& d1, double s, bool end) {
  Matrix3d D;
  const double h = 1e-7;
  for (int i = 0; i < 3; ++i) {
    const Vector3d e = Vector3d::Unit(i);
    const Vector3d p = end ? slerp(d0, (d1 + h * e).normalized(), s) : slerp((d0 + h * e).normalized(), d1, s);
    const Vector3d q = end ? slerp(d0, (d1 - h * e).normalized(), s) : slerp((d0 - h * e).normalized(), d1, s);
    D.col(i) = (p - q) / (2 * h);
  }
  return D;
}

}  // namespace detail

/// The true dispersion at injection of each of sources(errors) (its
/// deterministic coefficients), the vehicle guided by g from base (the
/// config's mission, not yet guided) and flown by RK4 at step_s; the
/// law's gains predicted at gains_step_s. Without guidance (g null), the
/// open-loop dispersion (open_loop_dispersion).
/// @throws std::invalid_argument for a package with random terms; what
/// guided_nominal throws.
/// With `vehicle`, also each vehicle dispersion's (Dispersion::vehicle),
/// the instruments ideal.
inline Dispersion guided_dispersion(const GuidedNominal& gn, const Guidance& guidance, const InstrumentErrorsd& errors,
                                    double step_s, double gains_step_s = 1.0,
                                    const std::vector<VehicleDispersion>& vehicle = {});

/// The vehicle dispersions' open-loop true dispersions on m (the
/// instruments ideal: the truth is the navigated flight), by RK4 at step_s.
inline std::vector<SourceDispersion> open_loop_vehicle_dispersions(const Missiond& m,
                                                                   const std::vector<VehicleDispersion>& vehicle,
                                                                   double step_s);

inline Dispersion guided_dispersion(const Missiond& base, const Guidance* g, const InstrumentErrorsd& errors,
                                    double step_s, double gains_step_s = 1.0,
                                    const std::vector<VehicleDispersion>& vehicle = {}) {
  if (!g) {
    if (!random_terms(errors).empty())
      throw std::invalid_argument("the dispersion carries the deterministic coefficients only: the package has "
                                  "random terms (not yet propagated through the guidance)");
    Dispersion d = open_loop_dispersion(base, errors, step_s);
    d.vehicle = open_loop_vehicle_dispersions(base, vehicle, step_s);
    return d;
  }
  return guided_dispersion(guided_nominal(base, *g, step_s), *g, errors, step_s, gains_step_s, vehicle);
}

namespace detail {

/// The law's gains at each cycle boundary of the guided nominal gn (the
/// first node at each boundary time: nodes[node[j]]), predicted by RK4 at
/// gains_step_s.
struct NominalGains {
  std::vector<CycleGains> gains;
  std::vector<std::size_t> node;
};

inline NominalGains nominal_gains(const GuidedNominal& gn, const Guidance& g,
                                  const std::vector<TransitionNode<double>>& nd, double gains_step_s) {
  NominalGains out;
  for (std::size_t i = 0; i < nd.size(); ++i) {
    const double t = nd[i].t;
    const double j = (t - gn.first_cycle_s) / g.cycle_s;
    const bool boundary = t >= gn.first_cycle_s - 1e-9 && std::abs(j - std::round(j)) < 1e-9 &&
                          (out.gains.empty() || t > out.gains.back().t_s + 1e-9) && t < gn.cutoff_s - 1e-9;
    if (!boundary) continue;
    const GuidedState s{t, nd[i].r_i, nd[i].v_i, nd[i].C.col(0), 1.0};
    const LawSolve solve = law_solve(g, t, gn.plan.cutoff_s, out.gains.empty());
    out.gains.push_back(cycle_gains(gn.mission, gn.plan, s, g, gains_step_s, solve));
    out.node.push_back(i);
  }
  return out;
}

/// What one source does to the navigated flight: eta at cutoff and the
/// plan's move dp = (da, db, dt_c) in force there.
struct NavigatedResponse {
  Vector6<double> eta = Vector6<double>::Zero();
  Eigen::Vector3d dp = Eigen::Vector3d::Zero();
};

/// The navigated flight's response to a source whose output errors at
/// node i output(i, dw_b, df_b) gives, node to node (the file's equations),
/// and whose velocity steps at node i (inertial, before the law reads the
/// state there) step(i) gives.
/// After each node i, observe(i, eta) sees eta there.
template <typename Output, typename Step, typename Observe>
NavigatedResponse navigated_response(const TransitionPass<double>& pass, const NominalGains& ng, double cycle_s,
                                     Output&& output, Step&& step, Observe&& observe) {
  const std::vector<TransitionNode<double>>& nd = pass.nodes;
  NavigatedResponse out;
  Vector6<double>& eta = out.eta;
  Eigen::Vector3d& dp = out.dp;
  Vector3d axis = Vector3d::Zero(), theta = Vector3d::Zero(), command = Vector3d::Zero();
  std::size_t cycle = 0;  // the next cycle boundary
  Vector6<double> prev = Vector6<double>::Zero();  // z (a dd + C df) at the previous node
  Vector3d prev_dw = Vector3d::Zero();
  // The navigated axis's deviation at node a in the cycle in force.
  const auto deviation = [&](const TransitionNode<double>& a) {
    if (cycle == 0) return Vector3d(Vector3d::Zero());  // unguided: the computer follows the program
    const CycleGains& c = ng.gains[cycle - 1];
    const double sc = (a.t - c.t_s) / cycle_s;
    return Vector3d(slerp_derivative(c.d0, c.d1, sc, false) * axis + slerp_derivative(c.d0, c.d1, sc, true) * command +
                    a.C * theta.cross(Vector3d::UnitX()));
  };
  for (std::size_t i = 0; i < nd.size(); ++i) {
    const TransitionNode<double>& a = nd[i];
    const double h = i > 0 ? a.t - nd[i - 1].t : 0.0;
    Vector3d dw, df;
    output(i, dw, df);
    if (cycle > 0 && h > 0.0) theta += h / 2 * (prev_dw + dw);
    Vector6<double> rate = a.z * Vector3d(a.f_b(0) * deviation(a) + a.C * df);
    if (h > 0.0) eta += h / 2 * (prev + rate);
    const Vector3d dv = step(i);
    if ((dv.array() != 0.0).any()) eta += a.z * dv;
    if (cycle < ng.node.size() && i == ng.node[cycle]) {  // the law at t_j, from the state here
      const CycleGains& c = ng.gains[cycle];
      axis = cycle > 0 ? Vector3d(command + a.C * theta.cross(Vector3d::UnitX())) : Vector3d(Vector3d::Zero());
      Eigen::Matrix<double, 10, 1> s;  // by segments: GCC 12 reads a comma initializer's copy past its end
      s.head<6>() = pass.phi_at[i] * eta;
      s.segment<3>(6) = axis;
      s(9) = cycle > 0 && a.f_b(0) > 0.0 ? df(0) / a.f_b(0) : 0.0;
      dp = c.K * s + c.H * dp;
      command = c.U * dp.head<2>();
      theta.setZero();
      ++cycle;
      rate = a.z * Vector3d(a.f_b(0) * deviation(a) + a.C * df);
    }
    prev = rate;
    prev_dw = dw;
    observe(i, static_cast<const Vector6<double>&>(eta));
  }
  return out;
}

template <typename Output, typename Step>
NavigatedResponse navigated_response(const TransitionPass<double>& pass, const NominalGains& ng, double cycle_s,
                                     Output&& output, Step&& step) {
  return navigated_response(pass, ng, cycle_s, output, step, [](std::size_t, const Vector6<double>&) {});
}

/// What one vehicle dispersion at 1 sigma does to the nominal m's specific
/// force (body axes; ideal accelerometers sense it exactly, so it moves
/// the navigated flight and the truth alike): a change inside the
/// dispersed stage's burn, and, when the term moves that stage's burnout
/// (thrust on a stage that burns out), the phases after it fire shift_s
/// earlier (the attitude program and the guidance keep their clock):
/// inside their burns the thrust is a(t + shift) = a + a' shift, at each
/// boundary from the burnout on the velocity steps by the jump of the
/// thrust there times shift (docs/model.md section 9, "The vehicle's own
/// dispersions").
struct VehicleForcing {
  const Vehicled* vehicle = nullptr;
  double g0 = 0.0;
  VehicleDispersion d;
  double shift_s = 0.0;    ///< how much earlier the phases after the burnout begin (first order)
  double burnout_s = 0.0;  ///< the dispersed stage's nominal burnout

  VehicleForcing(const Vehicled& v, double g0_m_s2, const VehicleDispersion& dispersion)
      : vehicle(&v), g0(g0_m_s2), d(dispersion) {
    const Staged& s = v.stages.at(d.stage);
    for (const Phase<double>& p : v.phases())
      if (p.burning() && p.stage == d.stage) burnout_s = p.end_s;
    if (d.term == VehicleTerm::thrust && s.cutoff_s == 0.0) shift_s = s.burn_s * d.sigma;
  }

  /// The specific force's change inside phase p at t.
  Vector3d specific_force(const Phase<double>& p, double t) const {
    Vector3d out = Vector3d::Zero();
    if (!p.burning()) return out;
    const Staged& s = vehicle->stages[p.stage];
    const double a = vehicle->thrust_acceleration(p, t, g0);
    const double mass_t = s.mass_t(t - p.begin_s);
    if (p.stage == d.stage) {
      switch (d.term) {
        case VehicleTerm::thrust: out(0) = a * d.sigma * s.total_mass_t / mass_t; break;  // d(T g0 / m) with the flow
        case VehicleTerm::isp: out(0) = a * d.sigma; break;
        case VehicleTerm::pitch_misalignment: out(2) = -a * d.sigma; break;
        case VehicleTerm::yaw_misalignment: out(1) = a * d.sigma; break;
      }
    }
    if (shift_s > 0.0 && p.begin_s >= burnout_s - 1e-9)
      out(0) += a * (s.total_mass_t - s.burnout_mass_t) / s.burn_s / mass_t * shift_s;  // a' shift
    return out;
  }

  /// The velocity step (body axes) at a boundary at t from phase `before`
  /// to phase `after`.
  Vector3d step(const Phase<double>& before, const Phase<double>& after, double t) const {
    if (shift_s == 0.0 || t < burnout_s - 1e-9) return Vector3d::Zero();
    return (vehicle->thrust_specific_force(after, t, g0) - vehicle->thrust_specific_force(before, t, g0)) * shift_s;
  }
};

/// The phase of m in force in each of the intervals flown.
inline std::vector<Phase<double>> interval_phases(const Missiond& m, const std::vector<Interval<double>>& intervals) {
  std::vector<Phase<double>> out;
  for (const Interval<double>& iv : intervals) out.push_back(m.segment(iv).phase);
  return out;
}

/// One vehicle dispersion's true dispersion at injection, the navigation
/// ideal (the truth is the navigated flight): the response of the flight f
/// of m with the law's gains ng (none: open loop) in the loop. Guided
/// (`cutoff` the guided last stage), the law moves the cutoff; open loop,
/// injection moves with the burnout's shift.
inline SourceDispersion vehicle_dispersion(const Missiond& m, const NodeFlight<double>& f, const NominalGains& ng,
                                           double cycle_s, const VehicleDispersion& vd, bool guided) {
  const std::vector<TransitionNode<double>>& nd = f.pass.nodes;
  const VehicleForcing forcing(m.vehicle, m.constants.g0_m_s2, vd);
  const std::vector<Phase<double>> phase = interval_phases(m, f.intervals);
  const auto output = [&](std::size_t i, Vector3d& dw, Vector3d& df) {
    dw.setZero();
    df = forcing.specific_force(phase[nd[i].interval], nd[i].t);
  };
  Phase<double> off = phase.back();  // after the last phase: the engine off
  off.kind = Phase<double>::Kind::coast;
  // At the last node of an interval (the first at its end's time, where
  // the law reads the state at a cycle boundary), the step into the next.
  const auto step = [&](std::size_t i) -> Vector3d {
    const std::size_t j = nd[i].interval;
    const bool last = j + 1 < f.pass.interval_first.size() && f.pass.interval_first[j + 1] == i + 1;
    if (last) return nd[i].C * forcing.step(phase[j], phase[j + 1], nd[i].t);
    if (!guided && i + 1 == nd.size()) return nd[i].C * forcing.step(phase[j], off, nd[i].t);
    return Vector3d::Zero();
  };
  const NavigatedResponse n = navigated_response(f.pass, ng, cycle_s, output, step);
  const Vector6<double> dn = f.pass.phi_at.back() * n.eta;
  const TransitionNode<double>& end = nd.back();
  Vector3d grav;
  gravity_acceleration(m.gravity, m.constants, end.r_i.data(), grav.data());
  SourceDispersion out;
  const Staged& last = m.vehicle.stages.back();
  const double mdot_kg_s = last.flow_t_s() * 1e3;
  const bool own_flow = vd.term == VehicleTerm::thrust && vd.stage + 1 == m.vehicle.stages.size();
  if (guided) {  // the law's cutoff; the propellant at the flow and from the ignition the term gives
    out.dtc_s = n.dp(2);
    out.dprop_kg = -mdot_kg_s * (out.dtc_s + forcing.shift_s + (own_flow ? vd.sigma * last.cutoff_s : 0.0));
    out.truth.dr_i = dn.head<3>() + end.v_i * out.dtc_s;
    out.truth.dv_i = dn.tail<3>() + (end.C * end.f_b + grav) * out.dtc_s;
  } else {  // injection as much earlier as the phases, coasting (the step took the thrust away)
    out.dtc_s = -forcing.shift_s;
    if (last.cutoff_s > 0.0 && own_flow) out.dprop_kg = -mdot_kg_s * vd.sigma * last.cutoff_s;  // a timed cutoff
    out.truth.dr_i = dn.head<3>() + end.v_i * out.dtc_s;
    out.truth.dv_i = dn.tail<3>() + grav * out.dtc_s;
  }
  return out;
}

}  // namespace detail

inline std::vector<SourceDispersion> open_loop_vehicle_dispersions(const Missiond& m,
                                                                   const std::vector<VehicleDispersion>& vehicle,
                                                                   double step_s) {
  if (vehicle.empty()) return {};
  const NodeFlight<double> f =
      fly_with_nodes(m, std::vector<Sourced>{}, SourceMethod::transition, step_s, 0.0, 0.05, true);
  std::vector<SourceDispersion> out;
  for (const VehicleDispersion& vd : vehicle)
    out.push_back(detail::vehicle_dispersion(m, f, detail::NominalGains{}, 1.0, vd, false));
  return out;
}

namespace detail {
/// What the guided dispersion is linear about: the guided nominal's
/// transition pass (nodes 0.05 s apart), the sources' forcing columns, the
/// law's gains at every cycle, and at cutoff the last stage's flow and the
/// acceleration (the state's rate, with V, that the cutoff's move takes).
struct GuidedLinearisation {
  NodeFlight<double> f;
  FilterStates<double> fs;
  NominalGains ng;
  double mdot_kg_s = 0.0;
  Vector3d accel = Vector3d::Zero();
};

/// With `report`, sources beyond those of `errors` (windowed ones) have
/// forcing columns of their own (FilterStates' external columns).
inline GuidedLinearisation guided_linearisation(const GuidedNominal& gn, const Guidance& guidance,
                                                const InstrumentErrorsd& errors, double step_s, double gains_step_s,
                                                const std::vector<Sourced>& report = {}) {
  const Missiond& m = gn.mission;
  GuidedLinearisation lin{fly_with_nodes(m, std::vector<Sourced>{}, SourceMethod::transition, step_s, 0.0, 0.05, true),
                          {}, {}, 0.0, Vector3d::Zero()};
  const std::vector<TransitionNode<double>>& nd = lin.f.pass.nodes;
  lin.fs = filter_states(errors, Aiding{}, report, m.g_sensitive_axis, lin.f.intervals);
  lin.ng = nominal_gains(gn, guidance, nd, std::max(step_s, gains_step_s));
  lin.mdot_kg_s = m.vehicle.stages[guidance.stages.back()].flow_t_s() * 1e3;
  const TransitionNode<double>& end = nd.back();
  Vector3d grav;
  gravity_acceleration(m.gravity, m.constants, end.r_i.data(), grav.data());
  lin.accel = end.C * end.f_b + grav;
  return lin;
}

/// The navigated response through the guidance of the source of forcing
/// column k (its output errors dw_b or df_b at each node), observe(i, eta)
/// seeing each node.
template <typename Observe>
NavigatedResponse source_response(const GuidedLinearisation& lin, double cycle_s, std::size_t k, Observe&& observe) {
  const std::vector<TransitionNode<double>>& nd = lin.f.pass.nodes;
  const ForcingColumn& col = lin.fs.column[k];
  const auto output = [&](std::size_t i, Vector3d& dw, Vector3d& df) {
    dw.setZero();
    df.setZero();
    if (col.basis == Basis::initial) return;
    const double v = lin.fs.weight[nd[i].interval][k] * basis_value(col.basis, col.input_axis, nd[i].w_b, nd[i].f_b);
    (col.channel < 3 ? dw : df)(col.channel % 3) = v;
  };
  return navigated_response(lin.f.pass, lin.ng, cycle_s, output,
                            [](std::size_t) -> Vector3d { return Vector3d::Zero(); }, observe);
}

/// The true state's change at cutoff from the navigated flight's dn there
/// and the plan's move dp, less the navigation error e: the state where
/// the engine stops, dn + (V, a) dt_c - e.
inline SourceDispersion at_cutoff(const GuidedLinearisation& lin, const Vector6<double>& dn, const Eigen::Vector3d& dp,
                                  const ErrorStated& e) {
  SourceDispersion d;
  d.dtc_s = dp(2);
  d.dprop_kg = -lin.mdot_kg_s * dp(2);
  d.truth.dr_i = dn.head<3>() + lin.f.pass.nodes.back().v_i * dp(2) - e.dr_i;
  d.truth.dv_i = dn.tail<3>() + lin.accel * dp(2) - e.dv_i;
  return d;
}
}  // namespace detail

inline Dispersion guided_dispersion(const GuidedNominal& gn, const Guidance& guidance, const InstrumentErrorsd& errors,
                                    double step_s, double gains_step_s, const std::vector<VehicleDispersion>& vehicle) {
  if (!random_terms(errors).empty())
    throw std::invalid_argument("the dispersion carries the deterministic coefficients only: the package has "
                                "random terms (not yet propagated through the guidance)");
  const std::vector<Sourced> srcs = sources(errors);
  const Propagationd e = Rk4Propagatord{step_s}(gn.mission, srcs);
  const detail::GuidedLinearisation lin = detail::guided_linearisation(gn, guidance, errors, step_s, gains_step_s);
  Dispersion result;
  result.nominal = e.nominal;
  for (std::size_t k = 0; k < srcs.size(); ++k) {
    const detail::NavigatedResponse n =
        detail::source_response(lin, guidance.cycle_s, k, [](std::size_t, const Vector6<double>&) {});
    result.sources.push_back(detail::at_cutoff(lin, lin.f.pass.phi_at.back() * n.eta, n.dp, e.errors[k]));
  }
  for (const VehicleDispersion& vd : vehicle)
    result.vehicle.push_back(detail::vehicle_dispersion(gn.mission, lin.f, lin.ng, guidance.cycle_s, vd, true));
  return result;
}

namespace detail {
/// The navigation error of every source of `errors` on m at the history's
/// times (the start, every `stride` steps of the grid, injection), and
/// the nominal there: the unguided history's propagation (history).
struct ErrorTrack {
  std::vector<double> t_s;
  std::vector<NavStated> nominal;
  std::vector<std::vector<ErrorStated>> e;  ///< [time][source]
};
inline ErrorTrack error_track(const Missiond& m, const std::vector<Sourced>& srcs, double step_s,
                              std::int64_t stride) {
  const Lanes lanes = source_lanes(m, srcs);
  const double end_s = injection_time_s(m);
  ErrorTrack out;
  const auto keep = [&](const Eigen::VectorXd& x, double t) {
    out.t_s.push_back(t);
    out.nominal.push_back(layout::nav_state(x.data()));
    std::vector<ErrorStated> at;
    for (std::size_t k = 0; k < srcs.size(); ++k) at.push_back(layout::error_state(x.data(), lanes, k));
    out.e.push_back(at);
  };
  keep(initial_packed(m, srcs, lanes), event_intervals(m).front().begin_s);
  propagate(m, srcs, step_s, [&](const Eigen::VectorXd& x, double t) {
    const std::int64_t n = grid_index(t, step_s);
    if ((n >= 0 && n % stride == 0) || std::abs(t - end_s) <= grid_tolerance * step_s) keep(x, t);
  });
  return out;
}
}  // namespace detail

/// The true dispersion over time, `--table history` with guidance: for
/// every configured deterministic coefficient, the RSS over its sources of
/// the true state's change Phi(t, 0) eta(t) - e(t) (the navigated flight's
/// less the navigation error) at the start, every every_s seconds of the
/// step grid and at cutoff, where the cutoff's move is added (the state
/// where the engine stops: the dispersion table's row). In `frame`: the
/// local frame of the nominal at each time, or inertial. RK4 at step_s
/// (every_s a whole number of steps, as `history`, and of the 0.05 s
/// between the transition pass's nodes). The vehicle
/// dispersions have no rows here.
/// @throws TimelineError for an every_s that is not a whole number of steps
/// @throws std::invalid_argument for a package with random terms
inline std::vector<HistoryRow> guided_history(const GuidedNominal& gn, const Guidance& guidance,
                                              const InstrumentErrorsd& errors, double step_s, double every_s,
                                              Frame frame = Frame::local) {
  if (!random_terms(errors).empty())
    throw std::invalid_argument("the guided history carries the deterministic coefficients only: the package has "
                                "random terms (not yet propagated through the guidance)");
  const std::int64_t stride = whole_steps(every_s, step_s, std::string("the history interval"));
  if (stride <= 0) throw TimelineError("the history interval must be at least one step");
  whole_steps(every_s, 0.05, std::string("with guidance, the history interval (on the transition pass's nodes, "
                                         "0.05 s apart)"));
  const Missiond& m = gn.mission;
  const std::vector<Sourced> srcs = sources(errors);
  const detail::ErrorTrack track = detail::error_track(m, srcs, step_s, stride);
  const detail::GuidedLinearisation lin = detail::guided_linearisation(gn, guidance, errors, step_s, 1.0);
  const std::vector<TransitionNode<double>>& nd = lin.f.pass.nodes;
  const std::size_t n_t = track.t_s.size();
  // truth[j][k]: source k's true change at the track's time j.
  std::vector<std::vector<ErrorStated>> truth(n_t, std::vector<ErrorStated>(srcs.size()));
  for (std::size_t k = 0; k < srcs.size(); ++k) {
    std::size_t j = 0;  // the next time to fill
    const detail::NavigatedResponse n =
        detail::source_response(lin, guidance.cycle_s, k, [&](std::size_t i, const Vector6<double>& eta) {
          if (j + 1 >= n_t || std::abs(nd[i].t - track.t_s[j]) > 1e-9) return;  // the last: at cutoff below
          const Vector6<double> dn = lin.f.pass.phi_at[i] * eta;
          truth[j][k].dr_i = dn.head<3>() - track.e[j][k].dr_i;
          truth[j][k].dv_i = dn.tail<3>() - track.e[j][k].dv_i;
          ++j;
        });
    if (j + 1 != n_t) throw std::logic_error("guided_history: a history time is not a node of the transition pass");
    truth.back()[k] = detail::at_cutoff(lin, lin.f.pass.phi_at.back() * n.eta, n.dp, track.e.back()[k]).truth;
  }
  const Vector3d cross_track = launch_cross_track(m);
  std::vector<HistoryRow> rows;
  for (std::size_t j = 0; j < n_t; ++j) {
    const NavStated& x = track.nominal[j];
    const Matrix3d L = frame == Frame::local ? local_frame_in_flight(x.r_i, x.v_i, cross_track) : Matrix3d::Identity();
    for (Coefficient c : all_coefficients()) {
      if (is_random(c) || !errors.configured(c)) continue;
      HistoryRow row;
      row.t_s = track.t_s[j];
      row.coefficient = c;
      for (std::size_t k = 0; k < srcs.size(); ++k) {
        if (srcs[k].coefficient != c) continue;
        row.dv_m_s += (L * truth[j][k].dv_i).cwiseAbs2();
        row.dr_m += (L * truth[j][k].dr_i).cwiseAbs2();
      }
      row.dv_m_s = row.dv_m_s.cwiseSqrt();
      row.dr_m = row.dr_m.cwiseSqrt();
      rows.push_back(row);
    }
  }
  return rows;
}

/// The true dispersion by phase, `--table phases` with guidance: each
/// source of `errors` acting only inside each phase of the guided nominal
/// (phase_sources), its true change at cutoff through the law (the
/// navigated response to the windowed forcing, the cutoff's move, less its
/// navigation error), in the rows of phase_breakdown: a coefficient's
/// phases add up to its dispersion. By RK4 at step_s.
/// @throws std::invalid_argument for a package with random terms
inline PhaseBreakdown guided_phases(const GuidedNominal& gn, const Guidance& guidance, const InstrumentErrorsd& errors,
                                    double step_s, Frame frame = Frame::local) {
  if (!random_terms(errors).empty())
    throw std::invalid_argument("the guided phases carry the deterministic coefficients only: the package has "
                                "random terms (not yet propagated through the guidance)");
  const Missiond& m = gn.mission;
  PhaseBreakdown out;
  out.phases = m.phases();
  out.sources = phase_sources(errors, out.phases);
  const Propagationd e = Rk4Propagatord{step_s}(m, out.sources);
  const detail::GuidedLinearisation lin =
      detail::guided_linearisation(gn, guidance, errors, step_s, 1.0, out.sources);
  for (std::size_t r = 0; r < out.sources.size(); ++r) {
    const std::size_t k = lin.fs.state_of[r] != std::size_t(-1) ? lin.fs.state_of[r] : lin.fs.m + lin.fs.external_of[r];
    const detail::NavigatedResponse n =
        detail::source_response(lin, guidance.cycle_s, k, [](std::size_t, const Vector6<double>&) {});
    out.errors.push_back(detail::at_cutoff(lin, lin.f.pass.phi_at.back() * n.eta, n.dp, e.errors[r]).truth);
  }
  set_phase_rows(out, m, errors, e.nominal.r_i, e.nominal.v_i, frame);
  return out;
}

/// The rows of `--table dispersion`: the budget's rows and totals
/// (budget_rows) of the true dispersions d, then a row per vehicle
/// dispersion (group vehicle, `<stage>.<key>`, its 1 sigma) and their
/// total, which `all,total` includes; and each row's cutoff and
/// propellant changes (RSS over its sources, as the row's columns).
struct DispersionRows {
  std::vector<BudgetRowd> rows;
  std::vector<double> dtc_s, dprop_kg;
};

namespace detail {
/// The row of vehicle dispersion vd of `vehicle` whose true dispersion is s,
/// about the nominal x: its columns as a budget row's (coefficient_rows).
inline BudgetRowd vehicle_row(const Vehicled& vehicle, const VehicleDispersion& vd, const SourceDispersion& s,
                              const NavState<double>& x, const Constants<double>& k, Frame frame) {
  BudgetRowd row;
  row.group = Group::vehicle;
  row.coefficient = vehicle_source_name(vehicle, vd);
  const VehicleTermInfo info = vehicle_term_info(vd.term);
  row.value = Vector3d(vd.sigma, 0.0, 0.0);
  row.unit = info.unit;
  row.si_per_unit = info.si_per_unit;
  accumulate_squares<double>(row, error_columns(x.r_i, x.v_i, s.truth.dr_i, s.truth.dv_i, k.mu_m3_s2, frame));
  take_roots<double>(row);
  if (frame == Frame::local) {
    row.E = memo_orbit_error_ratio(row.dv_m_s, row.dr_m, x.v_i.norm(), x.r_i.norm());
    row.dH_m = x.r_i.norm() * row.E;
  }
  return row;
}
}  // namespace detail

template <typename Trajectory>
DispersionRows dispersion_rows(const Trajectory& traj, const InstrumentErrorsd& errors, const Dispersion& d,
                               Frame frame, const Vehicled* vehicle = nullptr,
                               const std::vector<VehicleDispersion>& vd = {}) {
  BudgetParts<double> b;
  b.sources = sources(errors);
  b.propagation.nominal = d.nominal;
  for (const SourceDispersion& s : d.sources) b.propagation.errors.push_back(s.truth);
  b.impacts = source_impacts(b.propagation, b.sources, traj.constants.mu_m3_s2, frame);
  DispersionRows out;
  out.rows = coefficient_rows(errors, b.impacts, d.nominal.v_i.norm(), d.nominal.r_i.norm(), traj.constants, frame);
  if (!vd.empty() && (!vehicle || d.vehicle.size() != vd.size()))
    throw std::logic_error("dispersion_rows: the vehicle dispersions and their results differ");
  for (std::size_t k = 0; k < vd.size(); ++k)
    out.rows.push_back(detail::vehicle_row(*vehicle, vd[k], d.vehicle[k], d.nominal, traj.constants, frame));
  append_totals(out.rows);
  std::size_t vehicle_row = 0;  // the next vehicle row's dispersion
  for (const BudgetRowd& r : out.rows) {
    double tc = 0.0, prop = 0.0;
    const auto add = [&](const SourceDispersion& s) {
      tc += s.dtc_s * s.dtc_s;
      prop += s.dprop_kg * s.dprop_kg;
    };
    for (std::size_t k = 0; k < b.sources.size(); ++k) {
      const Coefficient c = b.sources[k].coefficient;
      if (r.total ? (r.group == Group::all || info(c).group == r.group) : (r.group != Group::vehicle && c == r.term))
        add(d.sources[k]);
    }
    if (r.total && (r.group == Group::all || r.group == Group::vehicle))
      for (const SourceDispersion& s : d.vehicle) add(s);
    if (!r.total && r.group == Group::vehicle) add(d.vehicle[vehicle_row++]);
    out.dtc_s.push_back(std::sqrt(tc));
    out.dprop_kg.push_back(std::sqrt(prop));
  }
  return out;
}

}  // namespace strapdown
