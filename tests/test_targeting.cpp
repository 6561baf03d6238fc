// Targeting the nominal to an orbit (targeting.hpp): Newton on the free
// parameters, the conditions reached, the program cut at a moved injection.

#include "support.hpp"

#include <catch2/catch.hpp>

using namespace strapdown;

namespace {

/// The elements of a mission's nominal injection state.
Elements<double> injected_elements(const Missiond& m, double step_s) {
  const NavStated x = propagate_nominal(m, step_s);
  return orbit_elements(x.r_i, x.v_i, m.constants.mu_m3_s2, m.constants.earth_radius_m);
}

}  // namespace

TEST_CASE("the memo vehicle targeted to a circular 1000 km orbit", "[physics]") {
  // The memo's own case: it aimed for a circular 1000 km orbit and its
  // program reaches e = 0.0036. Freeing the last burn, the 252-752 s pitch
  // rate and the third stage's coast (three parameters for a, ex, ey), the
  // solved nominal must reach e < 1e-5 and an altitude within 0.01 km
  // (the bars), measured by orbit_elements on a fresh flight.
  const io::Config cfg = test::load_config(test::source_path("configs/memo_circular.yaml"));
  REQUIRE(cfg.targeting);
  const double step_s = test::flight_step(cfg.integration.step_s);
  const Elements<double> before = injected_elements(cfg.mission(), step_s);
  CHECK(std::hypot(before(1), before(2)) > 1e-3);  // untargeted: e = 0.0036
  const TargetingResult t = target(cfg.mission(), *cfg.targeting, step_s);
  const Elements<double> after = injected_elements(t.mission, step_s);
  const double re = cfg.mission().constants.earth_radius_m;
  INFO("iterations " << t.iterations << ", e " << std::hypot(after(1), after(2)) << ", a - Re "
                     << (after(0) - re) / 1e3 << " km");
  CHECK(std::hypot(after(1), after(2)) < 1e-5);
  CHECK(std::abs(after(0) - re - 1000e3) < 10.0);
  CHECK(std::abs(after(6) - 1000e3) < 10.0);  // perigee and apogee altitude
  CHECK(std::abs(after(7) - 1000e3) < 10.0);
  // The table: the three parameters (initial = the config's values), then
  // the three conditions, initial being the untargeted flight's.
  REQUIRE(t.rows.size() == 6);
  CHECK(t.rows[0].item == "stages[3].burn_s");
  CHECK(t.rows[0].initial == 34.0);
  CHECK(t.rows[0].solved == t.mission.vehicle.stages[3].burn_s);
  CHECK(t.rows[1].item == "attitude_program[7].pitch_deg_s");
  CHECK(t.rows[1].initial == Approx(0.1006).epsilon(1e-15));
  CHECK(t.rows[1].unit == "deg/s");
  CHECK(t.rows[2].item == "stages[2].coast_s");
  CHECK(t.rows[3].item == "circular_altitude_km");
  CHECK(t.rows[3].initial == Approx((before(0) - re) / 1e3).epsilon(1e-12));
  CHECK(t.rows[3].solved == Approx(1000.0).margin(0.01));
  CHECK(t.rows[4].item == "ex");
  CHECK(t.rows[5].item == "ey");
  // Only the free parameters moved.
  CHECK(t.mission.vehicle.stages[0].burn_s == 54.0);
  CHECK(t.mission.vehicle.stages[2].burn_s == 142.0);
  CHECK(t.mission.elevation_rad == cfg.mission().elevation_rad);
}

TEST_CASE("the example from a real site reaches its circular orbit", "[physics]") {
  // configs/cape_circular.yaml: 28.5 deg N due east, rotation and J2, the
  // same three free parameters; the bars e < 1e-5, 0.01 km.
  const io::Config cfg = test::load_config(test::source_path("configs/cape_circular.yaml"));
  REQUIRE(cfg.targeting);
  const double step_s = test::flight_step(cfg.integration.step_s);
  const TargetingResult t = target(cfg.mission(), *cfg.targeting, step_s);
  const Elements<double> el = injected_elements(t.mission, step_s);
  INFO("iterations " << t.iterations);
  CHECK(std::hypot(el(1), el(2)) < 1e-5);
  CHECK(std::abs(el(0) - cfg.mission().constants.earth_radius_m - 1000e3) < 10.0);
  CHECK(el(3) * units::deg_per_rad == Approx(28.5).margin(0.05));  // due east from 28.5 deg N
}

TEST_CASE("perigee, apogee and inclination from a launch site, and more parameters than conditions", "[physics]") {
  // From 28.5 deg N with rotation and J2: a 400 x 1500 km orbit at 40 deg,
  // the azimuth free for the inclination. Then a circular 800 km orbit
  // with four free parameters for three conditions (the least-squares step
  // of least scaled length). Bars: the tolerances (1 m, 1e-7 deg).
  const io::Config cape = test::load_config(test::source_path("configs/memo_cape.yaml"));
  const double step_s = test::flight_step(cape.integration.step_s);
  const double re = cape.mission().constants.earth_radius_m;
  {
    Targeting t;
    t.orbit.perigee_altitude_m = 400e3;
    t.orbit.apogee_altitude_m = 1500e3;
    t.orbit.inclination_rad = 40.0 * units::rad_per_deg;
    t.free = {{"stages[3].burn_s", FreeKind::burn_s, 3},
              {"stages[2].coast_s", FreeKind::coast_s, 2},
              {"launch.azimuth_deg", FreeKind::azimuth, 0}};
    const TargetingResult r = target(cape.mission(), t, step_s);
    const Elements<double> el = injected_elements(r.mission, step_s);
    INFO("iterations " << r.iterations << ": perigee " << el(6) / 1e3 << " km, apogee " << el(7) / 1e3
                       << " km, i " << el(3) * units::deg_per_rad << " deg");
    CHECK(std::abs(el(6) - 400e3) <= 1.0);
    CHECK(std::abs(el(7) - 1500e3) <= 1.0);
    CHECK(std::abs(el(3) * units::deg_per_rad - 40.0) <= 1e-7);
    CHECK(r.rows.back().item == "inclination_deg");
    CHECK(r.rows.back().initial == Approx(28.5).margin(0.01));  // due east from 28.5 deg N
  }
  {
    Targeting t;
    t.orbit.circular_altitude_m = 800e3;
    t.free = {{"stages[3].burn_s", FreeKind::burn_s, 3},
              {"attitude_program[7].pitch_deg_s", FreeKind::pitch_rate, 7},
              {"stages[2].coast_s", FreeKind::coast_s, 2},
              {"launch.elevation_deg", FreeKind::elevation, 0}};
    const TargetingResult r = target(cape.mission(), t, step_s);
    const Elements<double> el = injected_elements(r.mission, step_s);
    INFO("iterations " << r.iterations);
    CHECK(std::abs(el(0) - re - 800e3) <= 1.0);
    CHECK(std::abs(el(0) * el(1)) <= 1.0);
    CHECK(std::abs(el(0) * el(2)) <= 1.0);
  }
}

TEST_CASE("an unreachable orbit fails with the residual and the iteration count", "[physics]") {
  // 20000 km circular is beyond this vehicle whatever its last burn: the
  // solver must stop (TargetingError, which the CLI turns into exit 4).
  const io::Config cfg = test::load_config(test::source_path("configs/memo_circular.yaml"));
  Targeting t = *cfg.targeting;
  t.orbit.circular_altitude_m = 20000e3;
  t.max_iterations = test::sanitized ? 2 : 8;  // under the sanitizers two suffice to show the failure
  try {
    target(cfg.mission(), t, test::flight_step(cfg.integration.step_s));
    FAIL("an unreachable orbit was reached");
  } catch (const TargetingError& e) {
    const std::string what = e.what();
    INFO(what);
    CHECK(what.find("did not converge after") != std::string::npos);
    CHECK(what.find("iterations") != std::string::npos);
    CHECK(what.find("residual") != std::string::npos);
  }
}

TEST_CASE("moved events: the program keeps its absolute times and is cut at injection", "[physics]") {
  // Shortening the last burn from 34 to 20 s moves injection from 810 to
  // 796 s: the [776, 810) segment becomes [776, 796); lengthening the third
  // stage's coast by 30 s moves it to 840 s and keeps every segment as given.
  const io::Config& cfg = test::nominal_config();
  const std::vector<FreeParameter> burn = {{"stages[3].burn_s", FreeKind::burn_s, 3}};
  const Missiond short_burn = with_free_values(cfg.mission(), burn, Eigen::VectorXd::Constant(1, 20.0));
  CHECK(short_burn.vehicle.injection_time_s() == 796.0);
  REQUIRE(short_burn.program.segments.size() == cfg.mission().program.segments.size());
  CHECK(short_burn.program.segments.back().from_s == 776.0);
  CHECK(short_burn.program.segments.back().to_s == 796.0);
  const Missiond early = with_free_values(cfg.mission(), burn, Eigen::VectorXd::Constant(1, 1e-3));
  // Injection at 776.001 s: the last segment starts before it and is cut.
  CHECK(early.program.segments.back().to_s == Approx(776.001).epsilon(1e-15));
  const std::vector<FreeParameter> coast = {{"stages[2].coast_s", FreeKind::coast_s, 2}};
  const Missiond long_coast = with_free_values(cfg.mission(), coast, Eigen::VectorXd::Constant(1, 554.0));
  CHECK(long_coast.vehicle.injection_time_s() == 840.0);
  for (std::size_t k = 0; k < cfg.mission().program.segments.size(); ++k) {
    CHECK(long_coast.program.segments[k].from_s == cfg.mission().program.segments[k].from_s);
    CHECK(long_coast.program.segments[k].to_s == cfg.mission().program.segments[k].to_s);
  }
  // A shorter coast: the segments after the new injection (755 s) go, the
  // one across it ([752, 776)) is cut.
  const Missiond short_coast = with_free_values(cfg.mission(), coast, Eigen::VectorXd::Constant(1, 469.0));
  CHECK(short_coast.vehicle.injection_time_s() == 755.0);
  CHECK(short_coast.program.segments.back().from_s == 752.0);
  CHECK(short_coast.program.segments.back().to_s == 755.0);
  CHECK(short_coast.program.segments.size() == cfg.mission().program.segments.size() - 1);
  // And the flight still runs (every event inside it).
  CHECK(propagate_nominal(short_coast, test::flight_step(cfg.integration.step_s)).r_i.norm() > 0);
}

TEST_CASE("targeting keys: read, and refused at their key", "[config]") {
  const std::string vehicle =
      "launch: {elevation_deg: 80.0}\n"
      "stages:\n"
      "  - {total_mass_t: 10.0, burnout_mass_t: 4.0, thrust_tf: 30.0, isp_s: 300.0, burn_s: 60.0, coast_s: 5.0}\n"
      "  - {total_mass_t: 3.0, burnout_mass_t: 1.0, thrust_tf: 5.0, isp_s: 300.0, burn_s: 60.0}\n"
      "attitude_program:\n"
      "  - {from_s: 50, to_s: 100, pitch_deg_s: 0.2}\n"
      "  - {from_s: 0, to_s: 50, pitch_deg_s: 0.1}\n";
  const io::Config cfg = test::parse_config(
      vehicle + "targeting:\n  orbit: {perigee_altitude_km: 200, apogee_altitude_km: 300, inclination_deg: 51.6}\n"
                "  free:\n    - stages[1].burn_s\n    - attitude_program[0].pitch_deg_s\n    - launch.elevation_deg\n"
                "  tolerance_m: 0.5\n  max_iterations: 12\n",
      "t.yaml");
  REQUIRE(cfg.targeting);
  const Targeting& t = *cfg.targeting;
  CHECK(*t.orbit.perigee_altitude_m == 200e3);
  CHECK(*t.orbit.apogee_altitude_m == 300e3);
  CHECK(*t.orbit.inclination_rad == Approx(51.6 * units::rad_per_deg));
  CHECK(t.orbit.condition_count() == 3);
  REQUIRE(t.free.size() == 3);
  CHECK(t.free[0].kind == FreeKind::burn_s);
  CHECK(t.free[0].index == 1);
  // attitude_program[0] in file order is the [50, 100) segment, second in time.
  CHECK(t.free[1].kind == FreeKind::pitch_rate);
  CHECK(free_value(cfg.mission(), t.free[1]) == Approx(0.2));
  CHECK(t.free[2].kind == FreeKind::elevation);
  CHECK(t.tolerance_m == 0.5);
  CHECK(t.tolerance_deg == 1e-7);  // default
  CHECK(t.max_iterations == 12);

  const auto refused = [&](const std::string& targeting, int line, const std::string& needle) {
    try {
      test::parse_config(vehicle + targeting, "bad.yaml");
      FAIL("accepted: " << targeting);
    } catch (const ConfigError& e) {
      INFO(e.what());
      CHECK(e.line == line);
      CHECK(e.message.find(needle) != std::string::npos);
    }
  };
  const std::string three = "  free:\n    - stages[1].burn_s\n    - stages[0].coast_s\n    - attitude_program[1].pitch_deg_s\n";
  // free: is at line 10, its entries at 11, 12, 13; a key after them at 14.
  const auto list = [](std::initializer_list<const char*> items) {
    std::string out = "  free:\n";
    for (const char* i : items) out += std::string("    - ") + i + "\n";
    return out;
  };
  const std::string circular = "targeting:\n  orbit: {circular_altitude_km: 500}\n";
  refused("targeting:\n  orbit: {circular_altitude_km: 500, apogee_altitude_km: 600}\n" + three, 9,
          "give either circular_altitude_km or perigee_altitude_km and apogee_altitude_km");
  refused("targeting:\n  orbit: {perigee_altitude_km: 500}\n" + three, 9, "missing required key 'apogee_altitude_km'");
  refused("targeting:\n  orbit: {perigee_altitude_km: 500, apogee_altitude_km: 400}\n" + three, 9,
          "is below perigee_altitude_km");
  refused(circular + list({"stages[1].burn_s", "stages[0].coast_s"}), 11, "lists 2 parameters; the orbit is 3 conditions");
  refused(circular + list({"stages[0].coast_s", "stages[2].burn_s", "stages[1].coast_s"}), 12,
          "'targeting.free[1]' = 'stages[2].burn_s': the config has 2 stages (0 to 1)");
  refused(circular + list({"stages[1].mass_t", "stages[0].coast_s", "stages[1].coast_s"}), 11,
          "is not a parameter (valid:");
  refused(circular + list({"attitude_program[2].pitch_deg_s", "stages[0].coast_s", "stages[1].coast_s"}), 11,
          "the config has 2 attitude_program segments (0 to 1)");
  refused(circular + list({"stages[1].burn_s", "stages[0].coast_s", "stages[1].burn_s"}), 13,
          "'targeting.free[2]': stages[1].burn_s is listed twice");
  refused(circular + list({"launch.azimuth_deg", "stages[1].burn_s", "stages[0].coast_s"}), 11,
          "the launch has no site");
  refused(circular + three + "  max_iterations: 2.5\n", 14, "'targeting.max_iterations' must be a whole number");
  refused(circular + three + "  tolerance: 1\n", 14, "unknown key 'tolerance' in 'targeting'");
}
