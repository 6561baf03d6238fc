// The YAML loader: the memo's config, and errors that name line and key.

#include "support.hpp"

#include <catch2/catch.hpp>

#include <string>

using namespace strapdown;

namespace {

// A minimal valid config; tests replace one line to break it.
const std::string good =
    "title: test\n"                                                                   // 1
    "launch: {elevation_deg: 80.0}\n"                                                 // 2
    "stages:\n"                                                                       // 3
    "  - {name: '1', total_mass_t: 10.0, burnout_mass_t: 4.0, thrust_tf: 30.0, isp_s: 300.0, burn_s: 60.0, coast_s: 10.0}\n"  // 4
    "attitude_program:\n"                                                             // 5
    "  - {from_s: 10, to_s: 20, pitch_deg_s: 1.0}\n"                                  // 6
    "instruments:\n"                                                                  // 7
    "  gyro: {drift_deg_h: [0.1, 0.1, 0.1]}\n";                                       // 8

std::string with_line(int line, const std::string& text) {
  std::string out;
  std::size_t pos = 0;
  for (int i = 1; pos <= good.size(); ++i) {
    const std::size_t nl = good.find('\n', pos);
    const std::string cur = good.substr(pos, nl == std::string::npos ? std::string::npos : nl - pos);
    if (nl == std::string::npos && cur.empty()) break;
    out += (i == line ? text : cur) + "\n";
    if (nl == std::string::npos) break;
    pos = nl + 1;
  }
  return out;
}

/// Parses `text`; expects a ConfigError at `line` whose message contains `needle`.
void expect_error(const std::string& text, int line, const std::string& needle) {
  try {
    test::parse_config(text, "bad.yaml");
    FAIL("no error for:\n" << text);
  } catch (const ConfigError& e) {
    INFO(e.what());
    CHECK(e.file == "bad.yaml");
    CHECK(e.line == line);
    CHECK(std::string(e.what()).find("bad.yaml:" + std::to_string(line) + ":") == 0);
    CHECK(e.message.find(needle) != std::string::npos);
  }
}

}  // namespace

TEST_CASE("the memo's config loads as docs/config.md says", "[config]") {
  const io::Config& cfg = test::nominal_config();
  CHECK(cfg.title == "TM-225 nominal case");
  CHECK(cfg.integration.step_s == 0.01);
  CHECK(cfg.integration.sources == SourceMethod::transition);
  CHECK(cfg.mission().elevation_rad == Approx(80.0 * units::rad_per_deg));
  REQUIRE(cfg.mission().vehicle.stages.size() == 4);
  CHECK(cfg.mission().vehicle.stages[2].coast_s == 524.0);
  CHECK(cfg.mission().vehicle.injection_time_s() == 810.0);
  REQUIRE(cfg.mission().program.segments.size() == 10);
  CHECK(cfg.mission().program.segments[7].w_b(1) == Approx(0.1006 * units::rad_per_deg));
  // In SI, as the library holds them: the file's 1 deg/h/g and 1e-4 g
  // times si_per_unit (the same product the reader forms, so exactly).
  const double g0 = cfg.constants().g0_m_s2;
  CHECK(cfg.instruments[Coefficient::g_drift] == Vector3d(1.0, 0, 0) * si_per_unit(Coefficient::g_drift, g0));
  CHECK(cfg.instruments[Coefficient::bias] == Vector3d(1e-4, 1e-4, 1e-4) * si_per_unit(Coefficient::bias, g0));
  CHECK(si_per_unit(Coefficient::g_drift, g0) == units::rad_s_per_deg_h * (1 / g0));
  CHECK(si_per_unit(Coefficient::bias, g0) == g0);
  CHECK(cfg.warnings.empty());  // every stage's Isp agrees with its masses within 2 %
}

TEST_CASE("the minimal config is valid", "[config]") {
  const io::Config cfg = test::parse_config(good, "good.yaml");
  CHECK(cfg.mission().vehicle.stages.size() == 1);
  CHECK(cfg.instruments[Coefficient::drift](2) == 0.1 * units::rad_s_per_deg_h);  // 0.1 deg/h, SI
  CHECK(cfg.instruments[Coefficient::bias].isZero(0));  // omitted keys are zero
}

TEST_CASE("bad configs name the line and the key", "[config]") {
  SECTION("unknown key, with a suggestion") {
    expect_error(with_line(4, "  - {name: '1', total_mass_t: 10.0, burnout_mass_t: 4.0, thrust_tf: 30.0, isp_s: 300.0, burn: 60.0}"),
                 4, "did you mean 'burn_s'");
  }
  SECTION("missing required key") {
    expect_error(with_line(4, "  - {name: '1', total_mass_t: 10.0, burnout_mass_t: 4.0, isp_s: 300.0, burn_s: 60.0}"),
                 4, "missing required key 'thrust_tf'");
  }
  SECTION("string where a number goes") {
    expect_error(with_line(2, "launch: {elevation_deg: steep}"), 2, "must be a number");
  }
  SECTION("a map where a list goes") {
    expect_error(with_line(8, "  gyro: {drift_deg_h: {x: 0.1}}"), 8, "list of 3 numbers");
  }
  SECTION("a 2-element axis vector") {
    expect_error(with_line(8, "  gyro: {drift_deg_h: [0.1, 0.1]}"), 8, "not 2");
  }
  SECTION("NaN and infinity") {
    expect_error(with_line(8, "  gyro: {drift_deg_h: [0.1, .nan, 0.1]}"), 8, "must be finite");
    expect_error(with_line(2, "launch: {elevation_deg: .inf}"), 2, "must be finite");
  }
  SECTION("non-positive mass and burn time") {
    expect_error(with_line(4, "  - {total_mass_t: -10.0, burnout_mass_t: 4.0, thrust_tf: 30.0, isp_s: 300.0, burn_s: 60.0}"),
                 4, "total_mass_t' must be positive");
    expect_error(with_line(4, "  - {total_mass_t: 10.0, burnout_mass_t: 4.0, thrust_tf: 30.0, isp_s: 300.0, burn_s: 0}"),
                 4, "burn_s' must be positive");
  }
  SECTION("burnout mass not below total mass") {
    expect_error(with_line(4, "  - {total_mass_t: 10.0, burnout_mass_t: 10.0, thrust_tf: 30.0, isp_s: 300.0, burn_s: 60.0}"),
                 4, "must be less than total_mass_t");
  }
  SECTION("thrust that cannot lift the first stage") {
    expect_error(with_line(4, "  - {total_mass_t: 10.0, burnout_mass_t: 4.0, thrust_tf: 9.0, isp_s: 300.0, burn_s: 60.0}"),
                 4, "thrust-to-weight");
  }
  SECTION("overlapping rate segments") {
    expect_error(with_line(6, "  - {from_s: 10, to_s: 20, pitch_deg_s: 1.0}\n  - {from_s: 15, to_s: 25, yaw_deg_s: 1.0}"),
                 7, "overlaps attitude_program[0]");
  }
  SECTION("a rate segment that runs backwards or past injection") {
    expect_error(with_line(6, "  - {from_s: 20, to_s: 10, pitch_deg_s: 1.0}"), 6, "must be later than from_s");
    expect_error(with_line(6, "  - {from_s: 20, to_s: 80, pitch_deg_s: 1.0}"), 6, "extends past injection at 70 s");
  }
  SECTION("two events closer than 1e-9 s that are not the same event") {
    // Events off the step grid are fine (docs/config.md); these two are not.
    expect_error(with_line(6, "  - {from_s: 10, to_s: 60.0000000004, pitch_deg_s: 1.0}"), 6, "closer than 1e-09 s");
  }
  SECTION("unknown integration method") {
    expect_error(good + "integration: {method: euler}\n", 9, "unknown integration.method 'euler'");
  }
  SECTION("unknown integration.sources") {
    expect_error(good + "integration: {sources: lanes}\n", 9, "unknown integration.sources 'lanes' (valid: transition, direct)");
    CHECK(test::parse_config(good + "integration: {sources: direct}\n", "t.yaml").integration.sources == SourceMethod::direct);
  }
  SECTION("integration.monte_carlo") {
    expect_error(good + "integration: {monte_carlo: half}\n", 9,
                 "unknown integration.monte_carlo 'half' (valid: double, single)");
    CHECK(test::parse_config(good + "integration: {monte_carlo: single}\n", "t.yaml").integration.monte_carlo ==
          SampleArithmetic::single_difference);
    CHECK(test::parse_config(good, "t.yaml").integration.monte_carlo == SampleArithmetic::double_precision);
    // The difference of J2 is not written out: refused at the key.
    expect_error(with_line(2, "launch: {elevation_deg: 80.0, gravity: j2}") + "integration: {monte_carlo: single}\n",
                 9, "integration.monte_carlo: single supports the point-mass gravity only (this flight's is j2)");
    // A record of the truth beyond 2 GiB: 1e-4 s steps over 70 s are
    // 700,000 steps of 352 bytes, 235 MB, accepted; 1e-6 s, 70 million, refused.
    CHECK_NOTHROW(test::parse_config(good + "integration: {monte_carlo: single, step_s: 1e-4}\n", "t.yaml"));
    expect_error(good + "integration: {monte_carlo: single, step_s: 1e-6}\n", 9, "MB allowed (use a longer step)");
  }
  SECTION("not a map, not YAML, empty") {
    expect_error("- 1\n- 2\n", 1, "must be a map");
    expect_error("launch: {elevation_deg: [1, 2\n", 2, "not valid YAML");
    CHECK_THROWS_AS(test::parse_config("", "bad.yaml"), ConfigError);
  }
}

TEST_CASE("an event off the step grid is accepted: the step to it is shortened", "[config]") {
  const io::Config cfg = test::parse_config(with_line(6, "  - {from_s: 10.005, to_s: 20, pitch_deg_s: 1.0}"), "off.yaml");
  CHECK_NOTHROW(io::check_step(cfg, 0.01));
  const Timeline<double> grid = make_timeline(cfg.mission(), 0.01);
  // [0, 10.005): 1000 full steps and a 0.005 s tail; [10.005, 20): a 0.005 s lead, then 999.
  CHECK(grid.intervals[0].steps == 1000);
  CHECK(grid.intervals[0].tail);
  CHECK(grid.intervals[1].lead);
  CHECK(grid.intervals[1].first_step == 1001);
  CHECK(grid.intervals[1].steps == 999);
  CHECK_THROWS_WITH(io::check_step(cfg, 1e-7), Catch::Contains("RK4 steps"));
}

TEST_CASE("Isp that disagrees with the masses gives a warning, not an error", "[config]") {
  // 30 tf x 60 s / 200 s = 9 t against 6 t of propellant: 50 % apart.
  const io::Config cfg = test::parse_config(
      with_line(4, "  - {total_mass_t: 10.0, burnout_mass_t: 4.0, thrust_tf: 30.0, isp_s: 200.0, burn_s: 60.0}"),
      "warn.yaml");
  REQUIRE(cfg.warnings.size() == 1);
  CHECK(cfg.warnings[0].text.find("warn.yaml:4:") == 0);
  CHECK(cfg.warnings[0].text.find("isp_s") != std::string::npos);
}

TEST_CASE("missing files and directories", "[config]") {
  CHECK_THROWS_WITH(test::load_config("/nonexistent/x.yaml"), Catch::Contains("no such file"));
  CHECK_THROWS_WITH(test::load_config(test::source_path("configs")), Catch::Contains("is a directory"));
}

TEST_CASE("datasheet units: ppm, mg and ug give the base unit's values, two units of one term are an error", "[config]") {
  // 1 ppm = 1e-6, 1 mg = 1e-3 g, 1 ug = 1e-6 g (the unit variants of docs/config.md).
  const std::string base = with_line(8, "  gyro: {scale_factor: [5e-6, 5e-6, 5e-6]}\n"
                                        "  accelerometer: {bias_g: [2.5e-5, 1e-3, 0], scale_factor: [1e-4, 0, 0]}");
  const io::Config a = test::parse_config(base, "a.yaml");
  for (const std::string& variant : {std::string("  gyro: {scale_factor_ppm: [5, 5, 5]}\n"
                                                 "  accelerometer: {bias_ug: [25, 1000, 0], scale_factor_ppm: [100, 0, 0]}"),
                                     std::string("  gyro: {scale_factor_ppm: [5, 5, 5]}\n"
                                                 "  accelerometer: {bias_mg: [0.025, 1, 0], scale_factor_ppm: [100, 0, 0]}")}) {
    INFO(variant);
    const io::Config b = test::parse_config(with_line(8, variant), "b.yaml");
    for (Coefficient c : all_coefficients())
      CHECK((b.instruments[c] - a.instruments[c]).norm() <= 1e-15 * a.instruments[c].norm());
    CHECK(test::budget_difference(budget(b.mission(), b.instruments, 0.1), budget(a.mission(), a.instruments, 0.1)) < 1e-12);
  }
  expect_error(with_line(8, "  accelerometer: {bias_g: [1e-4, 0, 0], bias_ug: [100, 0, 0]}"), 8,
               "'instruments.accelerometer.bias_ug' and 'instruments.accelerometer.bias_g' give the same term "
               "(accelerometer bias) in two units");
  expect_error(with_line(8, "  gyro: {scale_factor: [1e-4, 0, 0], scale_factor_ppm: [100, 0, 0]}"), 8,
               "'instruments.gyro.scale_factor_ppm' and 'instruments.gyro.scale_factor' give the same term");
  // The limits hold in every unit: 1 g of bias is 1e6 ug.
  expect_error(with_line(8, "  accelerometer: {bias_ug: [2e6, 0, 0]}"), 8, "bias_ug[0]");
}

TEST_CASE("a datasheet's terms in every unit give the same budget to 1e-12", "[config]") {
  // The conversions of docs/config.md: 1 mrad = 1e-3 rad, 1 urad = 1e-6 rad,
  // 1 arcsec = pi/648000 rad; 1 ug/sqrt(Hz) = 9.80665e-6 x 60 m/s/sqrt(h).
  const double arcsec = units::rad_per_deg / 3600;
  const std::string base = with_line(8,
      "  gyro: {misalignment_rad: [[0, 1e-3, 0], [2e-3, 0, 0], [0, 0, 0]], arw_deg_rt_h: [0.1, 0, 0]}\n"
      "  accelerometer: {misalignment_rad: [[0, 0, 1e-3], [0, 0, 0], [0, 5e-4, 0]], vrw_m_s_rt_h: [0.0588399, 0, 0]}");
  const io::Config a = test::parse_config(base, "a.yaml");
  const auto m = [](double f) {
    return "[[0, " + io::format_number(1e-3 / f) + ", 0], [" + io::format_number(2e-3 / f) + ", 0, 0], [0, 0, 0]]";
  };
  const auto am = [](double f) {
    return "[[0, 0, " + io::format_number(1e-3 / f) + "], [0, 0, 0], [0, " + io::format_number(5e-4 / f) + ", 0]]";
  };
  for (const auto& [suffix, factor] : std::vector<std::pair<std::string, double>>{
           {"mrad", 1e-3}, {"urad", 1e-6}, {"arcsec", arcsec}}) {
    const std::string variant = "  gyro: {misalignment_" + suffix + ": " + m(factor) + ", arw_deg_rt_h: [0.1, 0, 0]}\n"
                                "  accelerometer: {misalignment_" + suffix + ": " + am(factor) +
                                ", vrw_ug_rt_hz: [100, 0, 0]}";
    INFO(variant);
    const io::Config b = test::parse_config(with_line(8, variant), "b.yaml");
    CHECK((b.instruments.matrix(Coefficient::gyro_misalignment) - a.instruments.matrix(Coefficient::gyro_misalignment))
              .norm() <= 1e-15);
    CHECK(test::budget_difference(budget(b.mission(), b.instruments, 0.1), budget(a.mission(), a.instruments, 0.1)) < 1e-12);
  }
}

TEST_CASE("a datasheet's terms: bad shapes, diagonals, PSDs and correlation times are refused at their key", "[config]") {
  expect_error(with_line(8, "  gyro: {misalignment_rad: [0, 1, 0]}"), 8, "must be a 3x3 list of lists");
  expect_error(with_line(8, "  gyro: {misalignment_rad: [[0, 1e-3], [0, 0, 0], [0, 0, 0]]}"), 8, "row 0 has 2 numbers");
  expect_error(with_line(8, "  gyro: {g_sensitivity_deg_h_g: [[0, 1, 0], [0, 0, 0]]}"), 8, "not 2 rows");
  expect_error(with_line(8, "  accelerometer: {misalignment_urad: [[0, 1, 0], [0, 5, 0], [0, 0, 0]]}"), 8,
               "'instruments.accelerometer.misalignment_urad[1][1]' is on the diagonal, which must be 0");
  expect_error(with_line(8, "  gyro: {bias_instability_deg_h: [0.1, 0.1, 0.1]}"), 8,
               "'instruments.gyro.bias_instability_deg_h' needs 'instruments.gyro.bias_correlation_s'");
  expect_error(with_line(8, "  accelerometer: {bias_correlation_s: [100, 100, 100]}"), 8,
               "correlation time of 'instruments.accelerometer.bias_instability_ug', which is not given");
  expect_error(with_line(8, "  gyro: {arw_deg_rt_h: [0.1, -0.1, 0.1]}"), 8,
               "'instruments.gyro.arw_deg_rt_h[1]' must be non-negative: it is the root of a PSD");
  expect_error(with_line(8, "  accelerometer: {vrw_ug_rt_hz: [-5, 0, 0]}"), 8, "vrw_ug_rt_hz[0]' must be non-negative");
  expect_error(with_line(8, "  accelerometer: {bias_instability_ug: [10, 10, 10], bias_correlation_s: [100, 0, 100]}"),
               8, "'instruments.accelerometer.bias_correlation_s[1]' must be positive, not 0");
  expect_error(with_line(8, "  gyro: {bias_instability_deg_h: [1, 1, 1], bias_correlation_s: [-5, 1, 1]}"), 8,
               "must be positive, not -5");
  expect_error(with_line(8, "  accelerometer: {vrw_m_s_rt_h: [0.02, 0, 0], vrw_ug_rt_hz: [100, 0, 0]}"), 8,
               "'instruments.accelerometer.vrw_ug_rt_hz' and 'instruments.accelerometer.vrw_m_s_rt_h' give the same "
               "term (accelerometer vrw) in two units");
  expect_error(with_line(8, "  gyro: {misalignment_rad: [[0, 1e-3, 0], [0, 0, 0], [0, 0, 0]],"
                            " misalignment_arcsec: [[0, 1, 0], [0, 0, 0], [0, 0, 0]]}"),
               8, "give the same term (gyro misalignment) in two units");
}

TEST_CASE("aiding: the issue's example reads as written, and each bad key is refused at its line", "[config]") {
  // The keys and their rules are issue 23's (docs/config.md, `aiding`); the
  // flight of `good` is 0 to 70 s, its gyro drift the one term configured.
  const std::string aided = good +
                            "aiding:\n"                                                        // 9
                            "  gnss:\n"                                                        // 10
                            "    position_sigma_m: 3.0\n"                                      // 11
                            "    velocity_sigma_m_s: 0.05\n"                                   // 12
                            "    interval_s: 1.0\n"                                            // 13
                            "    windows: [[0, 30], [42, 70]]\n"                               // 14
                            "  star_tracker: {sigma_arcsec: [5, 5, 40], interval_s: 2.5, windows: [[60, 70]]}\n"  // 15
                            "  estimate: [gyro.drift]\n";                                      // 16
  const io::Config cfg = test::parse_config(aided, "t.yaml");
  REQUIRE(cfg.aiding.gnss);
  REQUIRE(cfg.aiding.star_tracker);
  CHECK(cfg.aiding.line == 10);  // the map's first key: where yaml-cpp marks a block map
  CHECK(cfg.aiding.gnss->position_sigma_m == 3.0);
  CHECK(cfg.aiding.gnss->velocity_sigma_m_s == 0.05);
  // t = k * 1 s, k >= 1, inside [0, 30] or [42, 70], ends included: 1..30 and 42..70.
  const std::vector<double> t = cfg.aiding.gnss->schedule.times(0.0, 70.0);
  CHECK(t.size() == 30 + 29);
  CHECK(t.front() == 1.0);
  CHECK(t[29] == 30.0);
  CHECK(t[30] == 42.0);
  CHECK(t.back() == 70.0);
  // 2.5 s steps inside [60, 70]: 60, 62.5, 65, 67.5, 70 (injection's included).
  CHECK(cfg.aiding.star_tracker->schedule.times(0.0, 70.0) == std::vector<double>{60, 62.5, 65, 67.5, 70});
  CHECK(std::abs(cfg.aiding.star_tracker->sigma_rad(2) - 40.0 / 206264.80624709636) < 1e-18);
  CHECK(cfg.aiding.estimate == std::vector<Coefficient>{Coefficient::drift});
  CHECK(estimate_coefficient("gyro.e0") == Coefficient::drift);
  CHECK(estimate_coefficient("accelerometer.bias") == Coefficient::bias);
  CHECK(!estimate_coefficient("gyro.arw"));
  // No windows: the whole flight, every interval_s.
  CHECK(MeasurementSchedule{10.0, {}}.times(0.0, 70.0) == std::vector<double>{10, 20, 30, 40, 50, 60, 70});

  const auto with = [&](const std::string& aiding) { return good + "aiding:\n" + aiding; };
  const std::string g = "  gnss: {position_sigma_m: 3.0, interval_s: 1.0";
  expect_error(with("  gnss: {position_sigma_m: 0, interval_s: 1.0}\n"), 10,
               "'aiding.gnss.position_sigma_m' must be positive, not 0");
  expect_error(with("  gnss: {position_sigma_m: 3, velocity_sigma_m_s: -1, interval_s: 1.0}\n"), 10,
               "'aiding.gnss.velocity_sigma_m_s' must be positive");
  expect_error(with("  gnss: {position_sigma_m: 3.0, interval_s: 0}\n"), 10, "'aiding.gnss.interval_s' must be positive");
  expect_error(with("  gnss: {position_sigma_m: 3.0}\n"), 10, "missing required key 'interval_s'");
  expect_error(with(g + ", windows: [[0, 80]]}\n"), 10, "is outside the flight, 0 to 70 s");
  expect_error(with(g + ", windows: [[-5, 10]]}\n"), 10, "is outside the flight");
  expect_error(with(g + ", windows: [[30, 20]]}\n"), 10, "'aiding.gnss.windows[0]' runs backwards");
  expect_error(with(g + ", windows: [[0, 30], [20, 40]]}\n"), 10,
               "'aiding.gnss.windows[1]' overlaps or precedes aiding.gnss.windows[0]");
  expect_error(with(g + ", windows: [[0, 30, 40]]}\n"), 10, "must be [begin_s, end_s]");
  expect_error(with("  star_tracker: {sigma_arcsec: [5, 5], interval_s: 1}\n"), 10,
               "'aiding.star_tracker.sigma_arcsec' must be a list of 3 numbers [x, y, z], not 2");
  expect_error(with("  star_tracker: {sigma_arcsec: [5, 0, 5], interval_s: 1}\n"), 10,
               "'aiding.star_tracker.sigma_arcsec[1]' must be positive");
  expect_error(with(g + "}\n  estimate: [gyro.arw]\n"), 11,
               "'gyro.arw' in aiding.estimate is not a deterministic instrument term (valid: gyro.e0,");
  expect_error(with(g + "}\n  estimate: [accelerometer.bias]\n"), 11,
               "'accelerometer.bias' in aiding.estimate is not configured in 'instruments'");
  expect_error(with(g + "}\n  estimate: [gyro.e0, gyro.drift]\n"), 11, "'gyro.drift' is named twice");
  expect_error(with("  estimate: [gyro.e0]\n"), 10, "'aiding' needs a sensor: gnss or star_tracker");
  expect_error(with("  gps: {position_sigma_m: 3.0}\n"), 10, "unknown key 'gps' in 'aiding'");
}
