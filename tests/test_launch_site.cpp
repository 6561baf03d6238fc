// A launch site: latitude, longitude, azimuth and
// the Earth's rotation, and the orbit's orientation at injection.

#include "support.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace strapdown;

namespace {

Missiond at_site(double lat_deg, double lon_deg, double az_deg, bool rotation) {
  Missiond m = test::nominal_config().mission();
  LaunchSite<double> s;
  s.latitude_rad = lat_deg * units::rad_per_deg;
  s.longitude_rad = lon_deg * units::rad_per_deg;
  s.azimuth_rad = az_deg * units::rad_per_deg;
  s.earth_rotation = rotation;
  m.site = s;
  return m;
}

InjectionSummary<double> injection(const Missiond& m, double step_s) {
  const NavStated x = propagate_nominal(m, step_s);
  return summarize_injection(m.launch(), x, injection_time_s(m), m.constants.mu_m3_s2, m.constants.earth_radius_m);
}

}  // namespace

TEST_CASE("the memo's frame is the site at 90 deg N, 90 deg W, due east", "[physics]") {
  const Missiond& memo = test::nominal_config().mission();
  const NavStated a = memo.launch(), b = at_site(90, -90, 90, false).launch();
  CHECK((a.C_ib - b.C_ib).norm() < 1e-15);
  CHECK((a.r_i - b.r_i).norm() < 1e-15 * a.r_i.norm());
  CHECK(b.v_i.norm() == 0);
  CHECK((b.C_ib.transpose() * b.C_ib - Matrix3d::Identity()).norm() < 1e-15);
  CHECK(b.C_ib.determinant() == Approx(1.0).epsilon(1e-15));
}

TEST_CASE("without the Earth's rotation every local-frame table is the same from any site", "[physics]") {
  // A point-mass Earth that does not turn has no preferred direction: the
  // flight from any latitude, longitude and azimuth is the memo's rotated,
  // and the local-frame errors are the same (bar 1e-9).
  const io::Config& cfg = test::nominal_config();
  const double step_s = test::sanitized ? 0.05 : 0.02;
  const Missiond& memo = cfg.mission();
  const std::vector<BudgetRowd> ref = budget(memo, cfg.instruments, step_s);
  const std::vector<SourceImpactd> ref_each = per_source(memo, step_s);
  for (const auto& [lat, lon, az] : std::vector<std::tuple<double, double, double>>{
           {28.5, -80.6, 90.0}, {-45.0, 170.0, 10.0}, {0.0, 0.0, 135.0}, {62.9, 40.6, 350.0}}) {
    INFO("lat " << lat << " lon " << lon << " az " << az);
    const Missiond m = at_site(lat, lon, az, false);
    CHECK(test::budget_difference(budget(m, cfg.instruments, step_s), ref) < 1e-9);
    const std::vector<SourceImpactd> each = per_source(m, step_s);
    double worst = 0, scale = 0;
    for (std::size_t k = 0; k < each.size(); ++k) {
      worst = std::max(worst, (each[k].dv_m_s - ref_each[k].dv_m_s).norm() + (each[k].dr_m - ref_each[k].dr_m).norm());
      scale = std::max(scale, ref_each[k].dv_m_s.norm() + ref_each[k].dr_m.norm());
    }
    CHECK(worst < 1e-9 * scale);
  }
}

TEST_CASE("the injection inclination is acos(cos(lat) sin(az)) when the program has no yaw", "[physics]") {
  // Spherical trigonometry of the launch plane (Vallado, Fundamentals of
  // Astrodynamics, sec. 6.4: cos i = cos(lat) sin(az)): without the Earth's
  // rotation for any azimuth; with it only due east, where the initial
  // velocity w x R(0) lies in the launch plane. Bar 1e-6 deg.
  const double step_s = test::sanitized ? 0.05 : 0.02;
  for (const auto& [lat, az, rotation] : std::vector<std::tuple<double, double, bool>>{
           {28.5, 90.0, false}, {28.5, 90.0, true}, {-33.0, 40.0, false}, {51.6, 160.0, false}, {5.2, 90.0, true}}) {
    INFO("lat " << lat << " az " << az << " rotation " << rotation);
    const InjectionSummary<double> s = injection(at_site(lat, 20.0, az, rotation), step_s);
    const double expected =
        std::acos(std::cos(lat * units::rad_per_deg) * std::sin(az * units::rad_per_deg)) * units::deg_per_rad;
    CHECK(std::abs(s.inclination_rad * units::deg_per_rad - expected) < 1e-6);
    CHECK(std::isfinite(s.raan_rad));
  }
  // An equatorial orbit has no node: the raan is left out.
  const InjectionSummary<double> eq = injection(at_site(0.0, 0.0, 90.0, true), step_s);
  CHECK(eq.inclination_rad * units::deg_per_rad < 1e-6);
  CHECK(std::isnan(eq.raan_rad));
}

TEST_CASE("a due-east launch carries the site's eastward speed w R cos(lat)", "[physics]") {
  // The attitude program and the thrust are the same in inertial space, so
  // the velocity with the Earth's rotation is the one without plus the
  // site's w x R(0) = w R_e cos(lat) east (408.7 m/s at 28.5 deg), changed
  // only by the gravity difference along the diverging paths: after 10 s of
  // vertical rise that is |G| |dR| t ~ 2 w_s^2 (4 km) 10 s < 0.1 m/s. By
  // injection the memo's long coast (524 s) has traded part of it for
  // height: faster, by less than w R_e cos(lat) (231 m/s here).
  const double step_s = 0.02, lat = 28.5;
  const Constantsd k;
  const double gain = k.earth_rate_rad_s * k.earth_radius_m * std::cos(lat * units::rad_per_deg);
  const Missiond still = at_site(lat, 0.0, 90.0, false), turning = at_site(lat, 0.0, 90.0, true);
  CHECK(turning.launch().v_i.norm() == Approx(gain).epsilon(1e-12));
  const auto velocity_at = [&](const Missiond& m, double at_s) {
    Vector3d v = Vector3d::Zero();
    propagate(m, std::vector<Sourced>{}, step_s, [&](const Eigen::VectorXd& x, double t) {
      if (std::abs(t - at_s) < 1e-9) v = layout::nav_state(x.data()).v_i;
    });
    return v;
  };
  const Vector3d dv = velocity_at(turning, 10.0) - velocity_at(still, 10.0);
  INFO("dV(10 s) " << dv.transpose() << " against " << turning.launch().v_i.transpose());
  CHECK((dv - turning.launch().v_i).norm() < 0.1);
  const double faster = injection(turning, step_s).speed_m_s - injection(still, step_s).speed_m_s;
  INFO("injection speed gain " << faster << " m/s");
  CHECK(faster > 0);
  CHECK(faster < gain);
}

TEST_CASE("perigee and apogee altitudes, and the argument of latitude, from the elements", "[physics]") {
  const Missiond& memo = test::nominal_config().mission();
  const InjectionSummary<double> s = injection(memo, 0.02);
  const double Re = memo.constants.earth_radius_m;
  CHECK(s.perigee_altitude_m == Approx(s.semi_major_axis_m * (1 - s.eccentricity) - Re).epsilon(1e-12));
  CHECK(s.apogee_altitude_m == Approx(s.semi_major_axis_m * (1 + s.eccentricity) - Re).epsilon(1e-12));
  CHECK(s.perigee_altitude_m <= s.altitude_m);
  CHECK(s.apogee_altitude_m >= s.altitude_m);
  // The memo's flight is in the inertial x-z plane, launched from +z toward
  // +x: h = R x V along +y, a polar orbit (i = 90 deg) whose ascending node
  // z x h lies along -x. From the node, +z is 90 deg on about h, and the
  // flight goes on from z toward x: u = 90 deg + the range angle.
  CHECK(s.inclination_rad * units::deg_per_rad == Approx(90.0).epsilon(1e-12));
  CHECK(s.argument_of_latitude_rad * units::deg_per_rad == Approx(90.0 + s.range_angle_rad * units::deg_per_rad).epsilon(1e-9));
}

TEST_CASE("launch site keys: read, and refused out of range at their key", "[config]") {
  const std::string vehicle = "stages:\n  - {total_mass_t: 10.0, burnout_mass_t: 4.0, thrust_tf: 30.0, isp_s: 300.0, burn_s: 60.0}\n";
  const io::Config cfg = test::parse_config(
      "launch: {elevation_deg: 80.0, latitude_deg: 28.5, longitude_deg: -80.6, azimuth_deg: 90, earth_rotation: true}\n"
      "constants: {earth_rate_rad_s: 7.2921159e-5}\n" + vehicle, "site.yaml");
  REQUIRE(cfg.mission().site);
  CHECK(cfg.mission().site->latitude_rad == Approx(28.5 * units::rad_per_deg));
  CHECK(cfg.mission().site->longitude_rad == Approx(-80.6 * units::rad_per_deg));
  CHECK(cfg.mission().site->earth_rotation);
  CHECK(cfg.mission().constants.earth_rate_rad_s == 7.2921159e-5);
  CHECK_FALSE(test::parse_config("launch: {elevation_deg: 80.0}\n" + vehicle, "memo.yaml").mission().site);
  const auto refused = [&](const std::string& launch, const std::string& needle) {
    try {
      test::parse_config(launch + vehicle, "bad.yaml");
      FAIL("accepted: " << launch);
    } catch (const ConfigError& e) {
      INFO(e.what());
      CHECK(e.line == 1);
      CHECK(e.message.find(needle) != std::string::npos);
    }
  };
  refused("launch: {elevation_deg: 80.0, latitude_deg: 91}\n", "'launch.latitude_deg' must lie in [-90, 90] degrees, not 91");
  refused("launch: {elevation_deg: 80.0, azimuth_deg: 400}\n", "'launch.azimuth_deg' must lie in [-360, 360]");
  refused("launch: {elevation_deg: 80.0, earth_rotation: yes}\n", "'launch.earth_rotation' must be true or false, not 'yes'");
}
