// The config reader's entry points (io/config.hpp): parse_config reads
// the document's sections in order (config_sections.hpp; the constants,
// integration and requirements here), then checks the whole.

#include "config_sections.hpp"

#include "strapdown/errors.hpp"
#include "strapdown/io/format.hpp"
#include "strapdown/io/text_file.hpp"
#include "strapdown/propagation/difference_flight.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace strapdown::io {

namespace {

using detail::Reader;
using detail::column_of;
using detail::line_of;

/// `constants:` (docs/config.md), SI.
Constantsd read_constants(const Reader& rd, const YAML::Node& c) {
  Constantsd k;
  rd.expect_map(c, "constants");
  rd.only_keys(c, "constants", {"mu_m3_s2", "earth_radius_m", "g0_m_s2", "j2", "earth_rate_rad_s"});
  if (c["earth_rate_rad_s"]) k.earth_rate_rad_s = rd.magnitude(c["earth_rate_rad_s"], "constants.earth_rate_rad_s", 1e-2, "rad/s");
  if (c["j2"]) k.j2 = rd.magnitude(c["j2"], "constants.j2", 1.0, "");
  if (c["mu_m3_s2"]) k.mu_m3_s2 = rd.positive(c["mu_m3_s2"], "constants.mu_m3_s2", 1e22, "m^3/s^2");
  if (c["earth_radius_m"])
    k.earth_radius_m = rd.positive(c["earth_radius_m"], "constants.earth_radius_m", 1e9, "m");
  if (c["g0_m_s2"]) k.g0_m_s2 = rd.positive(c["g0_m_s2"], "constants.g0_m_s2", 1e3, "m/s^2");
  return k;
}

/// `integration:` (docs/config.md).
Integration read_integration(const Reader& rd, const YAML::Node& in) {
  Integration integration;
  rd.expect_map(in, "integration");
  rd.only_keys(in, "integration", {"method", "step_s", "sources", "monte_carlo", "rtol", "atol"});
  if (const YAML::Node m = in["method"]) {
    integration.method = rd.text(m, "integration.method");
    if (integration.method != "rk4" && integration.method != "cvode")
      rd.fail(m, "unknown integration.method '" + integration.method + "' (valid: rk4, cvode)");
    integration.method_line = line_of(m);
    integration.method_column = column_of(m);
  }
  if (in["step_s"]) integration.step_s = rd.positive(in["step_s"], "integration.step_s", 100.0, "s");
  if (const YAML::Node m = in["sources"]) {
    const std::string v = rd.text(m, "integration.sources");
    if (v != "transition" && v != "direct")
      rd.fail(m, "unknown integration.sources '" + v + "' (valid: transition, direct)");
    integration.sources = v == "direct" ? SourceMethod::direct : SourceMethod::transition;
  }
  if (const YAML::Node m = in["monte_carlo"]) {
    const std::string v = rd.text(m, "integration.monte_carlo");
    if (v != "double" && v != "single")
      rd.fail(m, "unknown integration.monte_carlo '" + v + "' (valid: double, single)");
    integration.monte_carlo = v == "single" ? SampleArithmetic::single_difference : SampleArithmetic::double_precision;
    integration.monte_carlo_line = line_of(m);
    integration.monte_carlo_column = column_of(m);
  }
  if (in["rtol"]) integration.rtol = rd.positive(in["rtol"], "integration.rtol", 1e-2);
  if (in["atol"]) integration.atol = rd.positive(in["atol"], "integration.atol", 1.0);
  return integration;
}

/// `requirements:`: each tolerance in SI into cfg.requirements, and `on`.
void read_requirements(const Reader& rd, const YAML::Node& req, Config& cfg) {
  rd.expect_map(req, "requirements");
  std::vector<std::string> names{"on"};
  for (const ColumnInfo& c : columns()) names.push_back(c.name);
  rd.only_keys(req, "requirements", names);
  cfg.requirements_line = line_of(req);
  cfg.requirements_column = column_of(req);
  if (const YAML::Node on = req["on"]) {
    const std::string v = rd.text(on, "requirements.on");
    if (v == "navigation") cfg.requirements_on = RequirementBasis::navigation;
    else if (v == "dispersion") cfg.requirements_on = RequirementBasis::dispersion;
    else rd.fail(on, "unknown requirements.on '" + v + "' (valid: dispersion, the true state's; navigation, the "
                     "navigation error's)");
  }
  std::vector<Tolerance>& requirements = cfg.requirements;
  for (std::size_t c = 0; c < columns().size(); ++c)
    if (const YAML::Node v = req[columns()[c].name])
      requirements.push_back(
          {c, rd.positive(v, std::string("requirements.") + columns()[c].name, 1e12) * columns()[c].si_per_unit});
  if (requirements.empty()) rd.fail(req, "'requirements' must give at least one tolerance");
}

}  // namespace

void check_step(const Config& config, double step_s) {
  if (!(step_s > 0) || !std::isfinite(step_s))
    throw ConfigError(config.path, 0, 0,
                      "the integration step must be a positive number of seconds, not " +
                          format_number(step_s));
  const double span = config.injection_time_s() - config.start_time_s();
  const double steps = span / step_s;
  if (steps > max_rk4_steps) {
    const int line = config.trajectory() ? config.trajectory_line : config.event_keys.back().line;
    const int column = config.trajectory() ? config.trajectory_column : config.event_keys.back().column;
    throw ConfigError(config.path, line, column,
                      "the flight (" + format_number(span) + " s) would take " + format_number(std::round(steps)) +
                          " RK4 steps of " + format_number(step_s) + " s; the limit is " +
                          format_number(max_rk4_steps) + " (use a longer step, or cvode)");
  }
}

void check_monte_carlo_arithmetic(const Config& config, double step_s) {
  if (config.integration.monte_carlo != SampleArithmetic::single_difference) return;
  const auto fail = [&](const std::string& why) {
    throw ConfigError(config.path, config.integration.monte_carlo_line, config.integration.monte_carlo_column,
                      "integration.monte_carlo: single " + why + "; use double");
  };
  const GravityModel g = config.visit([](const auto& traj) { return traj.gravity; });
  if (g != GravityModel::point_mass)
    fail(std::string("supports the point-mass gravity only (this flight's is ") + name(g) + ")");
  const double steps = (config.injection_time_s() - config.start_time_s()) / step_s;
  const double bytes = steps * double(truth_track_bytes_per_step);
  if (bytes > max_truth_track_bytes)
    fail("would record the truth's " + format_number(std::round(steps)) + " RK4 steps in " +
         format_number(std::round(bytes / 1048576.0)) + " MB, more than the " +
         format_number(max_truth_track_bytes / 1048576.0) + " MB allowed (use a longer step)");
}

void check_events(const Config& config) {
  std::vector<EventKey> keys = config.event_keys;
  std::stable_sort(keys.begin(), keys.end(), [](const EventKey& a, const EventKey& b) { return a.time_s < b.time_s; });
  for (std::size_t k = 1; k < keys.size(); ++k) {
    const double a = keys[k - 1].time_s, b = keys[k].time_s;
    if (!same_event(a, b) && b - a < min_event_separation_s)
      throw ConfigError(config.path, keys[k].line, keys[k].column,
                        "'" + keys[k].key + "' at t = " + format_number(b) + " s and '" + keys[k - 1].key +
                            "' at t = " + format_number(a) + " s are closer than " +
                            format_number(min_event_separation_s) + " s but not the same event");
  }
}

std::optional<GravityModel> gravity_model_named(const std::string& name) {
  if (name == "point_mass") return GravityModel::point_mass;
  if (name == "j2") return GravityModel::j2;
  return std::nullopt;
}

std::optional<int> g_sensitive_axis_named(const std::string& name) {
  const std::pair<const char*, int> named[] = {{"own", own_axis}, {"x", 0}, {"y", 1}, {"z", 2}};
  for (const auto& [n, axis] : named)
    if (name == n) return axis;
  return std::nullopt;
}

Config parse_config(const std::string& yaml_text, const std::string& name, const std::string& base_dir) {
  detail::Reader rd(name);
  Config cfg;
  cfg.path = name;
  cfg.base_dir = base_dir;
  const YAML::Node root = detail::load_yaml(yaml_text, name);
  if (!root || root.IsNull()) throw ConfigError(name, 0, 0, "the file is empty; expected a YAML map (see configs/nominal.yaml)");
  if (!root.IsMap()) rd.fail(root, "the document must be a map of sections (title, launch, stages, ...)");
  rd.only_keys(root, "top level",
               {"title", "constants", "launch", "integration", "stages", "attitude_program", "instruments",
                "requirements", "trajectory", "targeting", "aiding", "guidance", "vehicle_dispersions"});

  if (root["title"]) cfg.title = rd.text(root["title"], "title");
  Missiond mission;
  if (const YAML::Node c = root["constants"]) mission.constants = read_constants(rd, c);
  if (const YAML::Node in = root["integration"]) cfg.integration = read_integration(rd, in);

  if (const YAML::Node tr = root["trajectory"]) {
    if (root["guidance"])
      rd.fail(root["guidance"], "'guidance' steers the built-in vehicle; an imported trajectory (a config with "
                                "'trajectory') has no vehicle to steer");
    for (const char* vehicle_key : {"launch", "stages", "attitude_program", "targeting", "vehicle_dispersions"})
      if (root[vehicle_key])
        rd.fail(root[vehicle_key], std::string("'") + vehicle_key +
                                       "' describes the built-in vehicle; a config with 'trajectory' flies the "
                                       "imported nominal and must not have it");
    cfg.nominal = std::move(mission);  // read_trajectory takes the constants from it
    detail::read_trajectory(rd, tr, cfg);
  } else {
    detail::read_launch(rd, rd.require(root, "launch", "top level"), mission);
    detail::read_stages(rd, rd.require(root, "stages", "top level"), mission, cfg);
    std::vector<std::size_t> program_at;  // attitude_program's file index -> Mission::program's
    if (const YAML::Node prog = root["attitude_program"]) program_at = detail::read_program(rd, prog, mission, cfg);
    cfg.nominal = std::move(mission);
    if (const YAML::Node tg = root["targeting"]) cfg.targeting = detail::read_targeting(rd, tg, cfg, program_at);
    if (const YAML::Node gd = root["guidance"]) {
      if (cfg.targeting)
        rd.fail(gd, "'guidance' and 'targeting' both shape the nominal; give one (guidance steers in closed loop, "
                    "targeting solves the open-loop program)");
      cfg.guidance = detail::read_guidance(rd, gd, cfg);
    }
    if (const YAML::Node vd = root["vehicle_dispersions"]) {
      cfg.vehicle_dispersions = detail::read_vehicle_dispersions(rd, vd, cfg.mission());
      cfg.vehicle_dispersions_line = vd.Mark().line + 1;
      cfg.vehicle_dispersions_column = vd.Mark().column + 1;
    }
  }

  if (const YAML::Node ins = root["instruments"]) detail::read_instruments(rd, ins, cfg);
  // The file's units (instrument_errors.hpp: CoefficientInfo::unit) to SI.
  cfg.instruments = from_config_units(cfg.instruments, cfg.constants().g0_m_s2);
  if (const YAML::Node req = root["requirements"]) read_requirements(rd, req, cfg);
  if (const YAML::Node aid = root["aiding"])
    cfg.aiding = detail::read_aiding(rd, aid, cfg.start_time_s(), cfg.injection_time_s(), cfg.instruments);

  check_events(cfg);
  if (cfg.integration.method == "rk4") check_step(cfg, cfg.integration.step_s);
  check_monte_carlo_arithmetic(cfg, cfg.integration.step_s);
  return cfg;
}

Config parse_config(const std::string& yaml_text, const std::string& name) {
  return parse_config(yaml_text, name, std::filesystem::path(name).parent_path().string());
}

Config load_config(const std::string& path) {
  return parse_config(read_text_file(path, max_config_bytes, {"config file", "; a config is a few kB", "YAML"}), path);
}

}  // namespace strapdown::io
