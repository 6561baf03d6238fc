// An imported (sampled) trajectory: interpolation, derived outputs, the
// round trip of the built-in nominal through samples, and textbook closed
// forms flown on trajectories built from arrays.

#include "strapdown/analysis/export.hpp"
#include "strapdown/analysis/validation.hpp"
#include "support.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

using namespace strapdown;

namespace {

std::vector<TrajectorySampled> without_outputs(std::vector<TrajectorySampled> s) {
  for (TrajectorySampled& x : s) x.f_b = x.w_b = Vector3d::Constant(std::nan(""));
  return s;
}

}  // namespace

TEST_CASE("the built-in nominal flown back from its own samples gives its budget", "[physics]") {
  // The bars of docs/config.md: samples every 0.1 s give every budget entry to 1e-6
  // relative, every 1 s to 1e-4; with f and w dropped (derived), 1e-3.
  for (const char* file : {"configs/nominal.yaml", "configs/three_stage_roll_yaw.yaml"}) {
    INFO(file);
    const io::Config cfg = test::load_config(test::source_path(file));
    const std::vector<BudgetRowd> builtin = budget(cfg.mission(), cfg.instruments, cfg.integration.step_s);
    for (const auto& [every, bar] : {std::pair{0.1, 1e-6}, std::pair{1.0, 1e-4}}) {
      const std::vector<TrajectorySampled> s = sample_trajectory(cfg.mission(), cfg.integration.step_s, every);
      SampledTrajectoryd imported(s, cfg.mission().constants);
      imported.g_sensitive_axis = cfg.mission().g_sensitive_axis;  // the samples do not carry the thrust axis
      const double d = test::budget_difference(budget(imported, cfg.instruments, cfg.integration.step_s), builtin);
      INFO("every " << every << " s: " << d);
      CHECK(d < bar);
      if (every == 0.1) {
        SampledTrajectoryd derived = SampledTrajectoryd::derived(without_outputs(s), cfg.mission().constants);
        derived.g_sensitive_axis = cfg.mission().g_sensitive_axis;
        const double dd = test::budget_difference(budget(derived, cfg.instruments, cfg.integration.step_s), builtin);
        INFO("derived: " << dd);
        CHECK(dd < 1e-3);
      }
    }
  }
}

TEST_CASE("samples carry each event as a repeated time with the values either side", "[physics]") {
  const io::Config& cfg = test::nominal_config();
  const std::vector<TrajectorySampled> s = sample_trajectory(cfg.mission(), cfg.integration.step_s, 1.0);
  // 811 grid samples, and one more for each of the 11 events inside the flight.
  CHECK(s.size() == 811 + 11);
  std::size_t pairs = 0;
  for (std::size_t i = 1; i < s.size(); ++i)
    if (s[i].t_s == s[i - 1].t_s) {
      ++pairs;
      CHECK(s[i].r_i == s[i - 1].r_i);
    }
  CHECK(pairs == 11);
  // The stage-1 burnout at 54 s: thrust before, none after.
  const auto at54 = std::find_if(s.begin(), s.end(), [](const TrajectorySampled& x) { return x.t_s == 54.0; });
  REQUIRE(at54 + 1 != s.end());
  CHECK(at54->f_b(0) > 60.0);
  CHECK((at54 + 1)->f_b(0) == 0.0);
}

TEST_CASE("attitude interpolation is exact for a constant-rate rotation", "[physics]") {
  // Body rate w constant: C(t) = C0 Exp([w] t). Samples 7 s apart (a 40 deg
  // turn between samples) must give C exactly between them (1e-13).
  const Vector3d w(0.02, -0.05, 0.08);
  const Matrix3d C0 = so3::exp(Vector3d(0.3, -1.1, 0.4));
  std::vector<TrajectorySampled> s;
  for (int k = 0; k <= 4; ++k) {
    TrajectorySampled x;
    x.t_s = 7.0 * k;
    x.r_i << 7e6, 0, 0;
    x.v_i << 0, 0, 0;
    x.q_ib = Eigen::Quaterniond(C0 * so3::exp(Vector3d(w * x.t_s)));
    x.w_b = w;
    x.f_b = -(Eigen::Quaterniond(x.q_ib).toRotationMatrix().transpose() * point_mass_gravity(x.r_i, 3.986004418e14).g_i);
    s.push_back(x);
  }
  const SampledTrajectoryd tr(s);
  const auto seg = tr.segment(event_intervals(tr).front());
  for (double t : {0.5, 3.5, 10.1, 17.0, 27.9}) {
    const Matrix3d exact = C0 * so3::exp(Vector3d(w * t));
    CHECK((tr.state(seg, t).nav.C_ib - exact).norm() < 1e-13);
    CHECK((tr.outputs(seg, t).w_b - w).norm() < 1e-15);
  }
}

TEST_CASE("standing still for an hour: Schuler and the vertical channel (closed forms)", "[physics]") {
  // Linear errors about a point at rest at radius Re, with ws^2 = mu/Re^3
  // (Savage, Strapdown Analytics, sec. 14; Titterton & Weston, Strapdown
  // Inertial Navigation Technology, sec. 12.3), from zero initial errors:
  //  - horizontal accelerometer bias b (along x): dx'' = b - ws^2 dx,
  //      dx = b/ws^2 (1 - cos ws t), dvx = b/ws sin ws t;
  //  - vertical bias b (along z): dz'' = b + 2 ws^2 dz,
  //      dz = b/(2 ws^2) (cosh(sqrt2 ws t) - 1);
  //  - gyro drift e about x: theta_x = e t tilts the sensed f = g z into
  //      dA = (theta x f) = -g e t y, so dy'' + ws^2 dy = -g e t,
  //      dy = -g e/ws^2 (t - sin(ws t)/ws).
  const double T = 3600.0;
  const SampledTrajectoryd still = test::standing_still(T);
  const Constantsd& k = still.constants;
  const double ws = std::sqrt(k.mu_m3_s2 / std::pow(k.earth_radius_m, 3)), g = ws * ws * k.earth_radius_m;
  const double b = 1e-4 * k.g0_m_s2, e = 0.01 * units::rad_s_per_deg_h;
  const std::vector<Sourced> src = {test::source(Coefficient::bias, 0, 1e-4), test::source(Coefficient::bias, 2, 1e-4), test::source(Coefficient::drift, 0, 0.01)};
  const Propagationd p = propagate(still, src, 1.0);
  CHECK(p.errors[0].dr_i(0) == Approx(b / (ws * ws) * (1 - std::cos(ws * T))).epsilon(1e-6));
  CHECK(p.errors[0].dv_i(0) == Approx(b / ws * std::sin(ws * T)).epsilon(1e-6));
  CHECK(std::abs(p.errors[0].dr_i(1)) + std::abs(p.errors[0].dr_i(2)) < 1e-9 * std::abs(p.errors[0].dr_i(0)));
  CHECK(p.errors[1].dr_i(2) == Approx(b / (2 * ws * ws) * (std::cosh(std::sqrt(2.0) * ws * T) - 1)).epsilon(1e-6));
  CHECK(p.errors[2].dr_i(1) == Approx(-g * e / (ws * ws) * (T - std::sin(ws * T) / ws)).epsilon(1e-6));
  CHECK(p.errors[2].theta_b(0) == Approx(e * T).epsilon(1e-12));
}

TEST_CASE("a circular orbit held in LVLH: Clohessy-Wiltshire (closed forms)", "[physics]") {
  // Rotating frame x radial, y along-track, z orbit normal, mean motion n.
  // The linearised errors obey the CW equations (Clohessy & Wiltshire 1960;
  // Vallado, Fundamentals of Astrodynamics, sec. 6.8)
  //   x'' - 2n y' - 3n^2 x = ax,  y'' + 2n x' = ay,  z'' + n^2 z = az,
  // whose solution from rest for constant (ax, ay, az) is
  //   x = ax/n^2 (1 - cos nt) + 2 ay/n (t - sin(nt)/n)
  //   y = -3/2 ay t^2 - 2 ax/n (t - sin(nt)/n) + 4 ay/n^2 (1 - cos nt)
  //   z = az/n^2 (1 - cos nt).
  // Body axes LVLH: x along-track, z nadir, y = -normal; w_b = (0, -n, 0).
  // With f = 0 a gyro drift tilts nothing that is sensed: zero errors.
  const Constantsd k;
  const double r = k.earth_radius_m + 500e3, n = std::sqrt(k.mu_m3_s2 / (r * r * r)), T = 3000.0;
  std::vector<TrajectorySampled> s;
  for (int i = 0; i <= 300; ++i) {
    const double t = 10.0 * i, c = std::cos(n * t), sn = std::sin(n * t);
    TrajectorySampled x;
    x.t_s = t;
    x.r_i << r * c, r * sn, 0;
    x.v_i << -r * n * sn, r * n * c, 0;
    Matrix3d C;  // columns: body x, y, z in inertial axes
    C.col(0) << -sn, c, 0;
    C.col(1) << 0, 0, -1;
    C.col(2) << -c, -sn, 0;
    x.q_ib = Eigen::Quaterniond(C);
    x.w_b << 0, -n, 0;
    s.push_back(x);
  }
  const SampledTrajectoryd orbit(s, k);
  const std::vector<Sourced> src = {test::source(Coefficient::bias, 0, 1e-6), test::source(Coefficient::bias, 1, 1e-6),
                                    test::source(Coefficient::bias, 2, 1e-6), test::source(Coefficient::drift, 1, 0.1)};
  const Propagationd p = propagate(orbit, src, 1.0);
  const double b = 1e-6 * k.g0_m_s2, c = std::cos(n * T), sn = std::sin(n * T);
  Matrix3d L;  // rows: x, y, z of the rotating frame at T
  L.row(0) << c, sn, 0;
  L.row(1) << -sn, c, 0;
  L.row(2) << 0, 0, 1;
  // Body x = along-track (+y), body y = -normal (-z), body z = nadir (-x).
  const Vector3d forcing[3] = {Vector3d(0, b, 0), Vector3d(0, 0, -b), Vector3d(-b, 0, 0)};
  for (int axis = 0; axis < 3; ++axis) {
    const Vector3d a = forcing[axis];
    const Vector3d cw(a(0) / (n * n) * (1 - c) + 2 * a(1) / n * (T - sn / n),
                      -1.5 * a(1) * T * T - 2 * a(0) / n * (T - sn / n) + 4 * a(1) / (n * n) * (1 - c),
                      a(2) / (n * n) * (1 - c));
    const Vector3d got = L * p.errors[std::size_t(axis)].dr_i;
    INFO("bias axis " << axis << ": " << got.transpose() << " against " << cw.transpose());
    CHECK((got - cw).norm() < 1e-6 * cw.norm());
  }
  CHECK(p.errors[3].theta_b.norm() > 0);
  CHECK(p.errors[3].dr_i.norm() == 0.0);
  CHECK(p.errors[3].dv_i.norm() == 0.0);
}

TEST_CASE("an event off the step grid: the step to it is shortened", "[physics]") {
  // A burn that ends at 54.004 s, stepped at 0.01 s, agrees with
  // a 0.001 s run (where 54.004 is on the grid) to 1e-6.
  Missiond m = test::one_stage(80.0, 51.53, 21.13, 146.0, 54.004, 3.986004418e14);
  m.vehicle.stages[0].coast_s = 20.0;
  m.program.segments.push_back({10.0, 20.0, Vector3d(0, 3.2 * units::rad_per_deg, 0)});
  const io::Config& cfg = test::nominal_config();
  const double d = test::budget_difference(budget(m, cfg.instruments, 0.01), budget(m, cfg.instruments, 0.001));
  INFO(d);
  CHECK(d < 1e-6);
  const Timeline<double> grid = make_timeline(m, 0.01);
  CHECK(grid.intervals[2].tail);  // [20, 54.004): 3400 steps and 0.004 s
  CHECK(grid.intervals[3].lead);  // [54.004, 74.004): 0.006 s, then whole steps
}

TEST_CASE("bad samples are refused with the sample that is wrong", "[physics]") {
  std::vector<TrajectorySampled> s(3);
  for (int i = 0; i < 3; ++i) s[i].t_s = i, s[i].r_i << 7e6, 0, 0;
  const auto refused = [](std::vector<TrajectorySampled> x, std::size_t at, const char* needle) {
    try {
      SampledTrajectoryd tr(x);
      FAIL("accepted");
    } catch (const TrajectoryError& e) {
      CHECK(e.sample == at);
      CHECK_THAT(e.text, Catch::Contains(needle));
    }
  };
  auto x = s;
  x[1].t_s = -1;
  refused(x, 1, "time goes backwards");
  x = s;
  x[2].q_ib.coeffs() *= 1.01;
  refused(x, 2, "norm");
  x = s;
  x[1].v_i(0) = std::nan("");
  refused(x, 1, "not finite");
  refused({s[0]}, 0, "at least two samples");
  x = s;
  x[2].t_s = 1;  // an event at the last sample: nothing after it
  refused(x, 2, "last sample");
  x = s;
  x[2].t_s = 1 + 1e-10;
  refused(x, 2, "apart");
}
