// Events, the step grid and the intervals the integration runs over.

#include "reference_transition.hpp"
#include "support.hpp"

#include <catch2/catch.hpp>

#include <limits>
#include <optional>

using namespace strapdown;

TEST_CASE("event intervals carry the phase and rates of their segment", "[physics]") {
  const Missiond& m = test::nominal_config().mission();
  const std::vector<Interval<double>> iv = event_intervals(m);
  const auto seg = [&](std::size_t k) { return m.segment(iv[k]); };
  // Distinct events of the memo's case: 0, 10, 20, 40, 54, 55, 75, 109, 110,
  // 252, 752, 776, 810 s, so 12 intervals.
  REQUIRE(iv.size() == 12);
  CHECK(iv[1].begin_s == 10.0);
  CHECK(seg(1).w_b(1) == Approx(3.2 * units::rad_per_deg));
  CHECK(iv[4].begin_s == 54.0);  // stage 1 coast, still in the 40-55 s pitch segment
  CHECK(!seg(4).phase.burning());
  CHECK(seg(4).w_b(1) == Approx(0.328 * units::rad_per_deg));
  CHECK(iv.back().end_s == 810.0);
  CHECK(seg(iv.size() - 1).phase.stage == 3);
}

TEST_CASE("the step grid lands on every event of the memo's case with whole steps", "[physics]") {
  const Missiond& m = test::nominal_config().mission();
  const Timeline<double> grid = make_timeline(m, 0.01);
  CHECK(grid.total_steps() == 81000);
  for (const Interval<double>& iv : grid.intervals) {
    CHECK(grid.time_at(iv.first_step) == Approx(iv.begin_s).margin(1e-9));
    CHECK(grid.time_at(iv.first_step + iv.steps) == Approx(iv.end_s).margin(1e-9));
  }
  for (const Interval<double>& iv : grid.intervals) CHECK((!iv.lead && !iv.tail));
  CHECK_THROWS_AS(make_timeline(m, 0.0), TimelineError);
}

TEST_CASE("a source acts only inside its window", "[physics]") {
  const Missiond m = test::one_stage(90.0, 10.0, 4.0, 30.0, 60.0, 0.0);
  Sourced early = test::source(Coefficient::bias, 0, 1e-4);
  early.window_end_s = 30.0;
  Sourced late = test::source(Coefficient::bias, 0, 1e-4);
  late.window_begin_s = 30.0;
  // The window splits the burn at an event: add a rate change at 30 s.
  Missiond split = m;
  split.program.segments.push_back({30.0, 60.0, Vector3d::Zero()});
  const Propagationd p = propagate(split, {early, late, test::source(Coefficient::bias, 0, 1e-4)}, 0.01);
  // Gravity off, no rotation: dV = b g0 (time the source was on).
  const double bg = 1e-4 * m.constants.g0_m_s2;
  CHECK(p.errors[0].dv_i.norm() == Approx(bg * 30.0).epsilon(1e-12));
  CHECK(p.errors[1].dv_i.norm() == Approx(bg * 30.0).epsilon(1e-12));
  CHECK((p.errors[0].dv_i + p.errors[1].dv_i - p.errors[2].dv_i).norm() < 1e-12 * bg * 60.0);
}

TEST_CASE("sources take lanes by kind, a source with no input anywhere takes none", "[physics]") {
  // The memo's 17 sources: the gyro scale factor about x and z (the vehicle
  // only pitches) and the pulse-rebalance and scale factors of the y and z
  // accelerometers (the thrust is along x) have no input: no lane. Six gyro
  // sources fill one block of eight, five accelerometer sources the next.
  const io::Config& cfg = test::nominal_config();
  const std::vector<Sourced> src = sources(cfg.instruments);
  REQUIRE(src.size() == 17);
  const Lanes lanes = source_lanes(cfg.mission(), src);
  CHECK(lanes.attitude == lane_width);
  CHECK(lanes.total == 2 * lane_width);
  std::size_t none = 0;
  for (std::size_t k = 0; k < src.size(); ++k) {
    const bool gyro = info(src[k].coefficient).group == Group::gyro;
    INFO(info(src[k].coefficient).name << " axis " << src[k].axis);
    if (lanes.of[k] == Lanes::none) {
      ++none;
      CHECK((src[k].coefficient == Coefficient::gyro_scale_factor ? src[k].axis != 1 : src[k].axis != 0));
      continue;
    }
    CHECK((lanes.of[k] < lanes.attitude) == gyro);
  }
  CHECK(none == 6);

  // Their errors come out exactly zero. (The full equations give exactly
  // zero too: the reference propagation in test_error_matrix integrates
  // every source, and a zero reference leaves no tolerance there.)
  const Propagationd p = propagate(cfg.mission(), src, cfg.integration.step_s);
  for (std::size_t k = 0; k < src.size(); ++k)
    if (lanes.of[k] == Lanes::none) {
      CHECK(p.errors[k].dr_i.norm() == 0.0);
      CHECK(p.errors[k].dv_i.norm() == 0.0);
      CHECK(p.errors[k].theta_b.norm() == 0.0);
    }

  // An alignment error has no input but an initial error: it takes a lane,
  // unless its window leaves out the launch.
  Sourced phi = test::source(Coefficient::misalignment, 1, 0.01);
  CHECK(source_lanes(cfg.mission(), {phi}).of[0] == 0);
  phi.window_begin_s = 100.0;
  CHECK(source_lanes(cfg.mission(), {phi}).of[0] == Lanes::none);
  // A bias confined to a window still has input there; a zero value has none.
  Sourced bias = test::source(Coefficient::bias, 2, 1e-4);
  bias.window_begin_s = 252.0;
  CHECK(source_lanes(cfg.mission(), {bias}).of[0] == 0);
  CHECK(source_lanes(cfg.mission(), {test::source(Coefficient::drift, 0, 0.0)}).of[0] == Lanes::none);
}

TEST_CASE("the fused RK4 step is RK4 on the system's right-hand side", "[physics]") {
  // The fused step (FusedRk4 on ErrorMatrixSystem) reorders the arithmetic of Rk4 applied to
  // ErrorMatrixSystem::operator() (the right-hand side CVODE also uses);
  // over the memo's 81,000 steps every number of the packed state must
  // agree to 1e-12 relative to its component's scale.
  for (const char* file : {"configs/nominal.yaml", "configs/three_stage_roll_yaw.yaml"}) {
    const io::Config cfg = test::load_config(test::source_path(file));
    const std::vector<Sourced> src = sources(cfg.instruments);
    const Timeline<double> grid = make_timeline(cfg.mission(), cfg.integration.step_s);
    ErrorMatrixSystem<Missiond> sys(cfg.mission(), src);
    Eigen::VectorXd fused = initial_packed(cfg.mission(), src, sys.lanes());
    Eigen::VectorXd plain = fused;
    FusedRk4 fused_stepper;
    Rk4<Eigen::VectorXd> plain_stepper;
    const double r_e = cfg.mission().constants.earth_radius_m;
    integrate_timeline(grid, fused_stepper, sys, fused, FlightCheck<double>(r_e));
    integrate_timeline(grid, plain_stepper, sys, plain, FlightCheck<double>(r_e));
    INFO(file);
    const NavStated nf = layout::nav_state(fused.data()), np = layout::nav_state(plain.data());
    CHECK((nf.r_i - np.r_i).norm() <= 1e-12 * np.r_i.norm());
    CHECK((nf.v_i - np.v_i).norm() <= 1e-12 * np.v_i.norm());
    CHECK((nf.C_ib - np.C_ib).norm() <= 1e-12);
    for (std::size_t k = 0; k < src.size(); ++k) {
      const ErrorStated a = layout::error_state(fused.data(), sys.lanes(), k);
      const ErrorStated b = layout::error_state(plain.data(), sys.lanes(), k);
      INFO("source " << k << " (" << info(src[k].coefficient).name << ", axis " << src[k].axis << ")");
      CHECK((a.dr_i - b.dr_i).norm() <= 1e-12 * b.dr_i.norm());
      CHECK((a.dv_i - b.dv_i).norm() <= 1e-12 * b.dv_i.norm());
      CHECK((a.theta_b - b.theta_b).norm() <= 1e-12 * b.theta_b.norm());
    }
  }
}

TEST_CASE("the right-hand side writes every number of the packed derivative", "[physics]") {
  // CVODE hands the system an uninitialised vector: the padding after the
  // nominal and the padding lanes must come back as numbers (zero), not as
  // whatever was there.
  const io::Config& cfg = test::nominal_config();
  const std::vector<Sourced> src = sources(cfg.instruments);
  const Timeline<double> grid = make_timeline(cfg.mission(), cfg.integration.step_s);
  ErrorMatrixSystem<Missiond> sys(cfg.mission(), src);
  const Eigen::VectorXd x = initial_packed(cfg.mission(), src, sys.lanes());
  Eigen::VectorXd dx = Eigen::VectorXd::Constant(x.size(), std::numeric_limits<double>::quiet_NaN());
  sys.set_interval(grid.intervals[1]);
  sys(x, dx, 15.0);
  CHECK(dx.allFinite());
  CHECK(dx(layout::nav_block) == 0.0);
}

// Left out with -DSTRAPDOWN_TEST_LONG_DOUBLE=OFF (the sanitizer pass of
// .ci/run): the same templates again in a second scalar, 86 of the 334 s
// this file took to compile alone under the sanitizers (tests/CMakeLists.txt).
#if STRAPDOWN_TEST_LONG_DOUBLE
namespace {
/// The memo's mission in another scalar type, every number converted.
template <typename T>
Mission<T> mission_as(const Missiond& m) {
  Mission<T> out;
  out.constants.mu_m3_s2 = T(m.constants.mu_m3_s2);
  out.constants.earth_radius_m = T(m.constants.earth_radius_m);
  out.constants.g0_m_s2 = T(m.constants.g0_m_s2);
  out.constants.j2 = T(m.constants.j2);
  out.gravity = m.gravity;
  out.elevation_rad = T(m.elevation_rad);
  for (const Staged& s : m.vehicle.stages)
    out.vehicle.stages.push_back(
        {s.name, T(s.total_mass_t), T(s.burnout_mass_t), T(s.thrust_tf), T(s.isp_s), T(s.burn_s), T(s.coast_s)});
  for (const auto& r : m.program.segments) out.program.segments.push_back({T(r.from_s), T(r.to_s), r.w_b.template cast<T>()});
  return out;
}
}  // namespace

TEST_CASE("the budget in long double agrees with double: rounding does not reach the results", "[physics]") {
  // The library's second scalar type. The same RK4 on the same grid in
  // 64-bit-mantissa arithmetic: any difference is double rounding
  // accumulated over 81,000 steps. Measured: the nominal's position 2.5e-14
  // relative, the error components up to 7.7e-13 (e0, dVv), and 2.5e-12 on
  // de of e1 and e2, a small difference of nearly equal eccentricity
  // vectors. Bar 1e-11 per entry (entries zero in the model against their
  // column's largest).
  const io::Config& cfg = test::nominal_config();
  const Mission<long double> m = mission_as<long double>(cfg.mission());
  InstrumentErrors<long double> e;
  for (Coefficient c : all_coefficients()) e[c] = cfg.instruments[c].cast<long double>();
  const double step_s = test::flight_step(cfg.integration.step_s);
  const std::vector<BudgetRow<long double>> wide = budget(m, e, static_cast<long double>(step_s));
  std::vector<BudgetRowd> narrowed(wide.size());
  for (std::size_t i = 0; i < wide.size(); ++i)
    for_each_column(narrowed[i], ErrorColumns<double>{}, [&, c = std::size_t(0)](double& x, double) mutable {
      x = double(column_value(wide[i], c++));
    });
  const double d = test::budget_difference(narrowed, budget(cfg.mission(), cfg.instruments, step_s));
  INFO("long double against double: " << d);
  CHECK(d < 1e-11);
  CHECK(d > 0);  // the two really were computed apart
}
#endif

namespace {
// A type with every trajectory member but impulses(): not a trajectory.
struct NoImpulses {
  using Scalar = double;
  using Segment = int;
  Constantsd constants;
  GravityModel gravity = GravityModel::point_mass;
  NavStated initial_state() const { return {}; }
  std::vector<Event<double>> events() const { return {}; }
  Segment segment(const Interval<double>&) const { return 0; }
  TrueOutputs<double> outputs(const Segment&, double) const { return {}; }
  TrueOutputs<double> peak_outputs(const Segment&) const { return {}; }
  std::vector<FlightPhase<double>> phases() const { return {}; }
};
// RK4 at a step, but declaring that it is not RK4 (rk4_step_s: nullopt):
// a budget must then take the generic way (its own propagation, the random
// terms in a pass of their own at random_step_s).
struct OpaqueRk4 {
  double step_s;
  template <typename Trajectory>
  Propagationd operator()(const Trajectory& traj, const std::vector<Sourced>& sources) const {
    return propagate(traj, sources, step_s);
  }
  double random_step_s() const { return step_s; }
  std::optional<double> rk4_step_s() const { return std::nullopt; }
};
// Counts the driver's hooks.
struct CountingObserver : Observer {
  std::size_t entered = 0, left = 0, finished = 0;
  std::int64_t steps = 0;
  double last_t = -1;
  template <typename State>
  void enter(const Interval<double>& iv, std::size_t k, const State&) {
    CHECK(k == entered);
    CHECK(iv.begin_s >= last_t);
    ++entered;
  }
  template <typename State>
  void step(const State&, double t) {
    CHECK(t > last_t);
    last_t = t;
    ++steps;
  }
  template <typename State>
  void leave(const Interval<double>& iv, const State&) {
    CHECK(last_t == Approx(iv.end_s).margin(1e-9));
    ++left;
  }
  template <typename State>
  void finish(const State&) { ++finished; }
};
}  // namespace

TEST_CASE("trajectories and propagators are checked traits", "[physics]") {
  // The two trajectory kinds: the built-in vehicle integrates C, R, V;
  // a sampled trajectory gives them (state()).
  STATIC_REQUIRE(is_trajectory_v<Missiond>);
  STATIC_REQUIRE(!gives_state_v<Missiond>);
  STATIC_REQUIRE(is_trajectory_v<SampledTrajectoryd>);
  STATIC_REQUIRE(gives_state_v<SampledTrajectoryd>);
  STATIC_REQUIRE(!is_trajectory_v<NoImpulses>);
  STATIC_REQUIRE(!is_trajectory_v<Rk4Propagatord>);
  STATIC_REQUIRE(is_propagator_v<Rk4Propagatord, double>);
  STATIC_REQUIRE(is_propagator_v<OpaqueRk4, double>);
  STATIC_REQUIRE(!is_propagator_v<double, double>);
  STATIC_REQUIRE(is_step_or_propagator_v<double, double>);
  STATIC_REQUIRE(!is_step_or_propagator_v<InstrumentErrorsd, double>);
}

TEST_CASE("a propagator that is not RK4 takes the generic way to the same budget", "[physics]") {
  // memo_hg1700 has random terms: with Rk4Propagator they share the
  // sources' pass (propagate_with_covariance), with OpaqueRk4 they get a
  // pass of their own. The arithmetic of each lane is the same in both, so
  // the rows agree to the last bits (1e-12 of each column's scale).
  const io::Config cfg = test::load_config(test::source_path("configs/memo_hg1700.yaml"));
  REQUIRE(!random_terms(cfg.instruments).empty());
  const double step = test::flight_step(0.05);
  const std::vector<BudgetRowd> a = budget(cfg.mission(), cfg.instruments, Rk4Propagatord{step});
  const std::vector<BudgetRowd> b = budget(cfg.mission(), cfg.instruments, OpaqueRk4{step});
  const std::vector<BudgetRowd> c = budget(cfg.mission(), cfg.instruments, step);  // a number: RK4 at it
  CHECK(test::budget_difference(a, b) <= 1e-12);
  CHECK(test::budget_difference(a, c) == 0.0);
}

TEST_CASE("the driver calls every observer's hooks once per interval and step, in order", "[physics]") {
  const Missiond& m = test::nominal_config().mission();
  const Timeline<double> grid = make_timeline(m, 0.1);
  const std::vector<Sourced> none;
  ErrorMatrixSystem<Missiond> sys(m, none);
  Eigen::VectorXd x = initial_packed(m, none, sys.lanes());
  FusedRk4 stepper;
  CountingObserver a, b;
  integrate_timeline(grid, stepper, sys, x, FlightCheck<double>(m.constants.earth_radius_m), a, b);
  for (const CountingObserver* o : {&a, &b}) {
    CHECK(o->entered == grid.intervals.size());
    CHECK(o->left == grid.intervals.size());
    CHECK(o->steps == grid.total_steps());
    CHECK(o->finished == 1);
    CHECK(o->last_t == Approx(810.0));
  }
  // The flight check is an observer too: a surface above the whole flight
  // refuses the first step.
  Eigen::VectorXd y = initial_packed(m, none, sys.lanes());
  CHECK_THROWS_AS(integrate_timeline(grid, stepper, sys, y, FlightCheck<double>(2 * m.constants.earth_radius_m)),
                  NumericalError);
}

TEST_CASE("the lanes agree with the transition matrix and a quadrature of each source's forcing", "[physics]") {
  // tests/reference_transition.hpp: the injection errors from Phi(tf, 0)
  // and cubic quadratures at nodes 0.05 s apart, against the lanes' RK4 at
  // 0.01 s. Every entry within 1e-10 of its column's largest over the
  // sources (measured: 2.6e-12 for the memo's case, 4.4e-13 with the roll
  // and yaw program; nodes 0.1 s apart give 4e-11, 0.2 s 6e-10: the
  // quadrature's fourth order). The memo's vehicle, the three-stage one with
  // a roll and yaw program, and the memo's from a rotating launch site;
  // under the sanitizers (ten times slower) the memo's vehicle alone.
  std::vector<const char*> files = {"configs/nominal.yaml"};
  if (!test::sanitized) files.insert(files.end(), {"configs/three_stage_roll_yaw.yaml", "configs/memo_cape.yaml"});
  for (const char* file : files) {
    const io::Config cfg = test::load_config(test::source_path(file));
    const std::vector<Sourced> src = sources(cfg.instruments);
    const Propagationd direct = propagate(cfg.mission(), src, 0.01);
    const auto other = reference::transition_errors(cfg.mission(), src, 0.01, 5);
    Eigen::Matrix<double, 6, 1> largest = Eigen::Matrix<double, 6, 1>::Zero();
    for (const ErrorState<double>& e : direct.errors)
      for (int c = 0; c < 3; ++c) {
        largest(c) = std::max(largest(c), std::abs(e.dr_i(c)));
        largest(3 + c) = std::max(largest(3 + c), std::abs(e.dv_i(c)));
      }
    REQUIRE(largest.minCoeff() > 0);
    for (std::size_t k = 0; k < src.size(); ++k)
      for (int c = 0; c < 6; ++c) {
        const double d = c < 3 ? direct.errors[k].dr_i(c) : direct.errors[k].dv_i(c - 3);
        INFO(file << ", source " << k << " (" << info(src[k].coefficient).name << "), component " << c);
        CHECK(std::abs(other[k](c) - d) <= 1e-10 * largest(c));
      }
  }
}

TEST_CASE("the transition method gives every source's error of the direct propagation to 1e-9", "[physics]") {
  // Expected values: the direct propagation (each source in its lane, RK4
  // at the config's step). Bar (issue 21): every entry within 1e-9 of
  // itself, model zeros within 1e-9 of their column's largest. Measured
  // 5e-12 on the memo's vehicle, 2e-12 with the roll and yaw program,
  // 4e-12 from the memo's own samples (imported_memo: the quadrature's
  // pieces end at every sample). Under the sanitizers the memo's vehicle
  // and its samples alone.
  std::vector<const char*> files = {"configs/nominal.yaml", "configs/imported_memo.yaml"};
  if (!test::sanitized)
    files.insert(files.end(), {"configs/three_stage_roll_yaw.yaml", "configs/memo_cape.yaml", "configs/memo_hg9900.yaml"});
  for (const char* file : files) {
    const io::Config cfg = test::load_config(test::source_path(file));
    INFO(file);
    cfg.visit([&](const auto& traj) {
      const std::vector<Sourced> src = sources(cfg.instruments);
      REQUIRE(!src.empty());
      const double h = cfg.integration.step_s;
      const Propagationd direct = propagate(traj, src, h), by = propagate_by_transition(traj, src, h);
      CHECK(by.nominal.r_i == direct.nominal.r_i);
      CHECK(by.steps == direct.steps);
      const double d = test::propagation_difference(by, direct);
      INFO("largest relative difference " << d);
      CHECK(d <= 1e-9);
      CHECK(d > 0);  // two computations, not one
      // The default propagator is the transition method, the option the lanes.
      CHECK(Rk4Propagatord{h}(traj, src).errors[0].dr_i == by.errors[0].dr_i);
      CHECK(Rk4Propagatord{h, SourceMethod::direct}(traj, src).errors[0].dr_i == direct.errors[0].dr_i);
    });
  }
}

TEST_CASE("the transition method's nodes follow the attitude's rate, and it refuses a flight into the ground", "[physics]") {
  // A fast roll (1 rev/s about x, the thrust axis) turns the forcing of the
  // y and z sources: nodes every 0.2 s would alias it. The quadrature's
  // spacing is node_turn_rad / |w| (2 ms here, a node every step); against
  // the direct propagation at 1 ms, bar 1e-9 as above.
  // One stage of the memo's kind (100 t to 40 t at 200 tf for 60 s),
  // rolling at 1 rev/s from 10 s to 50 s.
  Missiond m = test::one_stage(80.0, 100.0, 40.0, 200.0, 60.0, Constantsd{}.mu_m3_s2);
  m.program.segments.push_back({10.0, 50.0, Vector3d(2 * units::pi, 0, 0)});
  std::vector<Sourced> src;
  for (int axis = 0; axis < 3; ++axis)
    for (Coefficient c : {Coefficient::drift, Coefficient::g_drift, Coefficient::bias, Coefficient::accel_scale_factor})
      src.push_back(test::source(c, axis, 1e-5));
  CHECK(quadrature_spacing(node_spacing_s, Vector3d(2 * units::pi, 0, 0)) == Approx(node_turn_rad / (2 * units::pi)));
  // Nodes every 0.2 s would give 6e-4; measured 4e-11.
  CHECK(test::propagation_difference(propagate_by_transition(m, src, 1e-3), propagate(m, src, 1e-3)) <= 1e-9);
  // The nominal's checks are the direct propagation's: a thrust below the
  // weight (50 tf for 100 t) falls back into the ground.
  const Missiond falls = test::one_stage(80.0, 100.0, 40.0, 50.0, 60.0, Constantsd{}.mu_m3_s2);
  CHECK_THROWS_AS(propagate(falls, src, 1e-2), NumericalError);
  CHECK_THROWS_AS(propagate_by_transition(falls, src, 1e-2), NumericalError);
}
