// Phase breakdown and time histories.

#include "strapdown/analysis/breakdown.hpp"
#include "support.hpp"

#include <catch2/catch.hpp>

using namespace strapdown;

TEST_CASE("phase contributions of every source add up to its full-run error", "[physics]") {
  for (const char* file : {"configs/nominal.yaml", "configs/three_stage_roll_yaw.yaml"}) {
    const io::Config cfg = test::load_config(test::source_path(file));
    const PhaseBreakdown pb = phase_breakdown(cfg.mission(), cfg.instruments, Rk4Propagatord{cfg.integration.step_s});
    const std::vector<Sourced> src = sources(cfg.instruments);
    const Propagationd full = propagate(cfg.mission(), src, cfg.integration.step_s);
    const std::size_t np = pb.phases.size();
    REQUIRE(pb.sources.size() == src.size() * np);
    for (std::size_t k = 0; k < src.size(); ++k) {
      Vector3d dr = Vector3d::Zero(), dv = Vector3d::Zero();
      for (std::size_t p = 0; p < np; ++p) {
        dr += pb.errors[k * np + p].dr_i;
        dv += pb.errors[k * np + p].dv_i;
      }
      INFO(file << " source " << info(src[k].coefficient).name << " axis " << src[k].axis);
      CHECK((dr - full.errors[k].dr_i).norm() <= 1e-9 * full.errors[k].dr_i.norm());
      CHECK((dv - full.errors[k].dv_i).norm() <= 1e-9 * full.errors[k].dv_i.norm());
    }
  }
}

TEST_CASE("phases: names, and no thrust-proportional error while coasting", "[physics]") {
  const io::Config& cfg = test::nominal_config();
  const PhaseBreakdown pb = phase_breakdown(cfg.mission(), cfg.instruments, Rk4Propagatord{cfg.integration.step_s});
  // The memo's four stages: 4 burns and 3 coasts (stage 4 has none).
  REQUIRE(pb.phases.size() == 7);
  CHECK(pb.phases[0].name == "1 burn");
  CHECK(pb.phases[5].name == "3 coast");
  for (const PhaseRow& r : pb.rows) {
    if (r.coefficient != Coefficient::accel_scale_factor) continue;
    INFO(r.phase);
    // eS da = eS a is zero without thrust.
    if (r.phase.find("coast") != std::string::npos) CHECK((r.dr_m.norm() == 0 && r.dv_m_s.norm() == 0));
    else CHECK(r.dr_m.norm() > 0);
  }
}

TEST_CASE("history: from launch to injection, ending on the budget", "[physics]") {
  const io::Config& cfg = test::nominal_config();
  const std::vector<HistoryRow> rows = history(cfg.mission(), cfg.instruments, cfg.integration.step_s, 100.0);
  // 7 configured coefficients at t = 0, 100, ..., 800 and at injection (810 s).
  REQUIRE(rows.size() == 7 * 10);
  CHECK(rows.front().t_s == 0.0);
  CHECK(rows.front().dr_m.norm() == 0.0);
  CHECK(rows[7].t_s == Approx(100.0));
  CHECK(rows.back().t_s == Approx(810.0));
  const std::vector<BudgetRowd> b = budget(cfg.mission(), cfg.instruments, cfg.integration.step_s);
  for (std::size_t i = rows.size() - 7; i < rows.size(); ++i) {
    const BudgetRowd& row = b[std::size_t(rows[i].coefficient)];
    INFO(row.coefficient);
    CHECK((rows[i].dv_m_s - row.dv_m_s).norm() <= 1e-12 * (1 + row.dv_m_s.norm()));
    CHECK((rows[i].dr_m - row.dr_m).norm() <= 1e-12 * (1 + row.dr_m.norm()));
  }
  CHECK_THROWS_AS(history(cfg.mission(), cfg.instruments, cfg.integration.step_s, 0.015), TimelineError);
}

TEST_CASE("history at launch: the frame falls back to R(0) and the launch plane of the trajectory", "[physics]") {
  // The memo's vehicle: the launch plane is X-Z (docs/model.md section 2),
  // so the cross-track axis is Y and the horizontal one east (+X).
  const Vector3d memo = launch_cross_track(test::nominal_config().mission());
  CHECK((memo - Vector3d::UnitY()).norm() < 1e-15);
  const Matrix3d L = local_frame_in_flight(Vector3d(0, 0, 6.4e6), Vector3d::Zero().eval(), memo);
  CHECK((L.row(0).transpose() - Vector3d::UnitZ()).norm() == 0);
  CHECK((L.row(2).transpose() - Vector3d::UnitY()).norm() < 1e-15);
  CHECK((L.row(1).transpose() - Vector3d(1, 0, 0)).norm() < 1e-15);  // horizontal toward east
  // A site at 28.5 N launching north-east (azimuth 45 deg), the Earth not
  // turning: V(0) = 0, and the launch plane is no longer the inertial X-Z.
  // The cross-track axis from the trajectory is the one the flight then
  // keeps: the direction of R x V one second after lift-off (the plane of
  // a non-rotating point-mass flight with a pitch-only program is fixed).
  std::string text = strapdown::io::read_text_file(test::source_path("configs/nominal.yaml"),
                                                   strapdown::io::max_config_bytes, {"config file", "", "YAML"});
  const std::string launch = "launch: {elevation_deg: 80.0";
  REQUIRE(text.find(launch) != std::string::npos);
  text.replace(text.find(launch), launch.size(), launch + ", latitude_deg: 28.5, azimuth_deg: 45.0");
  const io::Config site = test::parse_config(text, test::source_path("configs/site_test.yaml"));
  const Vector3d u = launch_cross_track(site.mission());
  NavStated one;
  propagate(site.mission(), {}, 0.01, [&](const Eigen::VectorXd& x, double t) {
    if (std::abs(t - 1.0) < 1e-9) one = layout::nav_state(x.data());
  });
  const Vector3d h = one.r_i.cross(one.v_i).normalized();
  CHECK((u - h).norm() < 1e-9);
  CHECK(std::abs(u.dot(Vector3d::UnitY())) < 0.9);  // not the memo's Y
}
