// The built-in vehicle's sections of a config: launch, stages,
// attitude_program, targeting, guidance and vehicle_dispersions
// (config_sections.hpp).

#include "config_sections.hpp"

#include "strapdown/io/format.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <utility>

namespace strapdown::io::detail {

namespace {

/// One `targeting.free` entry: `stages[K].burn_s` or `.coast_s`,
/// `attitude_program[K].roll_deg_s` (pitch, yaw), `launch.azimuth_deg` or
/// `launch.elevation_deg`; K counts from 0 in file order. `program_at`
/// maps a segment's file index to its place in Mission::program.
FreeParameter free_parameter(const Reader& rd, const YAML::Node& n, const std::string& key, const Config& cfg,
                             const std::vector<std::size_t>& program_at) {
  const std::string name = rd.text(n, key);
  FreeParameter p;
  p.name = name;
  const std::string valid = " (valid: stages[K].burn_s, stages[K].coast_s, attitude_program[K].roll_deg_s, "
                            "pitch_deg_s or yaw_deg_s, launch.azimuth_deg, launch.elevation_deg)";
  if (name == "launch.elevation_deg") {
    p.kind = FreeKind::elevation;
    return p;
  }
  if (name == "launch.azimuth_deg") {
    if (!cfg.mission().site)
      rd.fail(n, "'" + key + "' frees launch.azimuth_deg, but the launch has no site: give launch.latitude_deg, "
                 "longitude_deg and azimuth_deg");
    p.kind = FreeKind::azimuth;
    return p;
  }
  const std::size_t open = name.find('['), close = name.find("].");
  if (open == std::string::npos || close == std::string::npos || close <= open + 1)
    rd.fail(n, "'" + key + "' = '" + name + "' is not a parameter" + valid);
  const std::string list = name.substr(0, open), index = name.substr(open + 1, close - open - 1),
                    field = name.substr(close + 2);
  if (index.find_first_not_of("0123456789") != std::string::npos || index.size() > 6)
    rd.fail(n, "'" + key + "' = '" + name + "': the index must be a whole number from 0");
  const std::size_t k = std::stoul(index);
  if (list == "stages") {
    const std::size_t count = cfg.mission().vehicle.stages.size();
    if (k >= count)
      rd.fail(n, "'" + key + "' = '" + name + "': the config has " + std::to_string(count) + " stages (0 to " +
                     std::to_string(count - 1) + ")");
    if (field != "burn_s" && field != "coast_s") rd.fail(n, "'" + key + "' = '" + name + "' is not a parameter" + valid);
    p.kind = field == "burn_s" ? FreeKind::burn_s : FreeKind::coast_s;
    p.index = k;
    return p;
  }
  if (list == "attitude_program") {
    if (k >= program_at.size())
      rd.fail(n, "'" + key + "' = '" + name + "': the config has " + std::to_string(program_at.size()) +
                     " attitude_program segments" +
                     (program_at.empty() ? "" : " (0 to " + std::to_string(program_at.size() - 1) + ")"));
    if (field == "roll_deg_s") p.kind = FreeKind::roll_rate;
    else if (field == "pitch_deg_s") p.kind = FreeKind::pitch_rate;
    else if (field == "yaw_deg_s") p.kind = FreeKind::yaw_rate;
    else rd.fail(n, "'" + key + "' = '" + name + "' is not a parameter" + valid);
    p.index = program_at[k];
    return p;
  }
  rd.fail(n, "'" + key + "' = '" + name + "' is not a parameter" + valid);
}

}  // namespace

/// `launch:` of the built-in vehicle: gravity, site, elevation.
void read_launch(const Reader& rd, const YAML::Node& launch, Missiond& mission) {
  rd.expect_map(launch, "launch");
  rd.only_keys(launch, "launch",
               {"elevation_deg", "gravity", "latitude_deg", "longitude_deg", "azimuth_deg", "earth_rotation"});
  if (launch["gravity"]) mission.gravity = gravity_model(rd, launch["gravity"], "launch.gravity");
  if (launch["latitude_deg"] || launch["longitude_deg"] || launch["azimuth_deg"] || launch["earth_rotation"]) {
    LaunchSite<double> site;
    const auto angle = [&](const char* key, double lo, double hi) {
      const YAML::Node n = launch[key];
      const double deg = rd.number(n, std::string("launch.") + key);
      if (deg < lo || deg > hi)
        rd.fail(n, "'launch." + std::string(key) + "' must lie in [" + format_number(lo) + ", " + format_number(hi) +
                       "] degrees, not " + format_number(deg));
      return deg * units::rad_per_deg;
    };
    if (launch["latitude_deg"]) site.latitude_rad = angle("latitude_deg", -90.0, 90.0);
    if (launch["longitude_deg"]) site.longitude_rad = angle("longitude_deg", -360.0, 360.0);
    if (launch["azimuth_deg"]) site.azimuth_rad = angle("azimuth_deg", -360.0, 360.0);
    if (const YAML::Node r = launch["earth_rotation"]) {
      const std::string v = rd.text(r, "launch.earth_rotation");
      if (v != "true" && v != "false")
        rd.fail(r, "'launch.earth_rotation' must be true or false, not '" + v + "'");
      site.earth_rotation = v == "true";
    }
    mission.site = site;
  }
  const YAML::Node el = rd.require(launch, "elevation_deg", "launch");
  const double deg = rd.number(el, "launch.elevation_deg");
  if (!(deg > 0 && deg < 180))
    rd.fail(el, "'launch.elevation_deg' must lie in (0, 180) degrees above the launch horizontal, not " +
                    format_number(deg));
  mission.elevation_rad = deg * units::rad_per_deg;
}

/// `stages:` of the built-in vehicle, each burn end and coast end noted as
/// an event key.
void read_stages(const Reader& rd, const YAML::Node& stages, Missiond& mission, Config& cfg) {
  rd.expect_list(stages, "stages");
  if (stages.size() == 0) rd.fail(stages, "'stages' must list at least one stage");
  double t = 0;
  for (std::size_t i = 0; i < stages.size(); ++i) {
    const YAML::Node s = stages[i];
    const std::string where = "stages[" + std::to_string(i) + "]";
    rd.expect_map(s, where);
    rd.only_keys(s, where, {"name", "total_mass_t", "burnout_mass_t", "thrust_tf", "isp_s", "burn_s", "coast_s"});
    Staged st;
    st.name = s["name"] ? rd.text(s["name"], where + ".name") : std::to_string(i + 1);
    st.total_mass_t = rd.positive(rd.require(s, "total_mass_t", where), where + ".total_mass_t", 1e4, "t");
    const YAML::Node bo = rd.require(s, "burnout_mass_t", where);
    st.burnout_mass_t = rd.positive(bo, where + ".burnout_mass_t", 1e4, "t");
    if (st.burnout_mass_t >= st.total_mass_t)
      rd.fail(bo, "'" + where + ".burnout_mass_t' (" + format_number(st.burnout_mass_t) +
                      " t) must be less than total_mass_t (" + format_number(st.total_mass_t) + " t)");
    const YAML::Node thrust = rd.require(s, "thrust_tf", where);
    st.thrust_tf = rd.positive(thrust, where + ".thrust_tf", 1e5, "tf");
    const YAML::Node isp = rd.require(s, "isp_s", where);
    st.isp_s = rd.positive(isp, where + ".isp_s", 1e5, "s");
    const YAML::Node burn = rd.require(s, "burn_s", where);
    st.burn_s = rd.positive(burn, where + ".burn_s", 1e6, "s");
    if (s["coast_s"]) st.coast_s = rd.non_negative(s["coast_s"], where + ".coast_s", 1e6, "s");

    if (i == 0 && st.thrust_tf <= st.total_mass_t)
      rd.fail(thrust, "'" + where + ".thrust_tf' (" + format_number(st.thrust_tf) +
                          " tf) cannot lift the stage's " + format_number(st.total_mass_t) +
                          " t at launch (thrust-to-weight must exceed 1)");
    const double propellant = st.total_mass_t - st.burnout_mass_t;
    const double from_isp = st.propellant_from_isp_t();
    const double mismatch = std::abs(from_isp - propellant) / propellant;
    if (mismatch > 0.02) {
      std::ostringstream w;
      w.precision(4);
      w << rd.position(isp) << "warning: '" << where << ".isp_s': thrust x burn / isp gives "
        << from_isp << " t of propellant, the masses give " << propellant << " t ("
        << 100 * mismatch << " % apart); the masses are used";
      cfg.warnings.push_back({w.str()});
    }
    cfg.event_keys.push_back({t + st.burn_s, line_of(burn), column_of(burn), where + ".burn_s"});
    t += st.burn_s;
    if (st.coast_s > 0) {
      const YAML::Node c = s["coast_s"];
      cfg.event_keys.push_back({t + st.coast_s, line_of(c), column_of(c), where + ".coast_s"});
    }
    t += st.coast_s;
    mission.vehicle.stages.push_back(st);
  }
}

/// `attitude_program:`, sorted by start time into mission.program. Returns
/// each segment's place in the program, by its file index.
std::vector<std::size_t> read_program(const Reader& rd, const YAML::Node& prog, Missiond& mission, Config& cfg) {
  const double end_s = mission.vehicle.injection_time_s();
  rd.expect_list(prog, "attitude_program");
  std::vector<std::pair<RateSegment<double>, YAML::Node>> segs;
  for (std::size_t i = 0; i < prog.size(); ++i) {
    const YAML::Node s = prog[i];
    const std::string where = "attitude_program[" + std::to_string(i) + "]";
    rd.expect_map(s, where);
    rd.only_keys(s, where, {"from_s", "to_s", "roll_deg_s", "pitch_deg_s", "yaw_deg_s"});
    RateSegment<double> seg;
    const YAML::Node from = rd.require(s, "from_s", where);
    const YAML::Node to = rd.require(s, "to_s", where);
    seg.from_s = rd.non_negative(from, where + ".from_s", 1e7, "s");
    seg.to_s = rd.number(to, where + ".to_s");
    if (!(seg.to_s > seg.from_s))
      rd.fail(to, "'" + where + ".to_s' (" + format_number(seg.to_s) +
                      " s) must be later than from_s (" + format_number(seg.from_s) + " s)");
    if (seg.to_s > end_s * (1 + 1e-12))
      rd.fail(to, "'" + where + ".to_s' (" + format_number(seg.to_s) +
                      " s) extends past injection at " + format_number(end_s) + " s");
    const char* names[3] = {"roll_deg_s", "pitch_deg_s", "yaw_deg_s"};
    for (int a = 0; a < 3; ++a)
      if (s[names[a]])
        seg.w_b(a) = rd.magnitude(s[names[a]], where + "." + names[a], 360.0, "deg/s") * units::rad_per_deg;
    cfg.event_keys.push_back({seg.from_s, line_of(from), column_of(from), where + ".from_s"});
    cfg.event_keys.push_back({seg.to_s, line_of(to), column_of(to), where + ".to_s"});
    segs.push_back({seg, s});
  }
  std::vector<std::size_t> order(segs.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return segs[a].first.from_s < segs[b].first.from_s;
  });
  for (std::size_t j = 1; j < order.size(); ++j) {
    const auto& prev = segs[order[j - 1]];
    const auto& cur = segs[order[j]];
    if (cur.first.from_s < prev.first.to_s)
      rd.fail(cur.second, "attitude_program[" + std::to_string(order[j]) + "] [" +
                              format_number(cur.first.from_s) + ", " + format_number(cur.first.to_s) +
                              ") s overlaps attitude_program[" + std::to_string(order[j - 1]) + "] [" +
                              format_number(prev.first.from_s) + ", " + format_number(prev.first.to_s) + ") s");
  }
  for (std::size_t j : order) mission.program.segments.push_back(segs[j].first);
  std::vector<std::size_t> program_at(order.size());
  for (std::size_t j = 0; j < order.size(); ++j) program_at[order[j]] = j;
  return program_at;
}

/// `targeting: {orbit: {...}, free: [...], tolerance_m, tolerance_deg,
/// max_iterations}` (docs/config.md).
Targeting read_targeting(const Reader& rd, const YAML::Node& tg, const Config& cfg,
                         const std::vector<std::size_t>& program_at) {
  rd.expect_map(tg, "targeting");
  rd.only_keys(tg, "targeting", {"orbit", "free", "tolerance_m", "tolerance_deg", "max_iterations"});
  Targeting t;
  const YAML::Node orbit = rd.require(tg, "orbit", "targeting");
  rd.expect_map(orbit, "targeting.orbit");
  rd.only_keys(orbit, "targeting.orbit",
               {"circular_altitude_km", "perigee_altitude_km", "apogee_altitude_km", "inclination_deg"});
  const double max_km = 1e6;
  if (const YAML::Node c = orbit["circular_altitude_km"]) {
    for (const char* other : {"perigee_altitude_km", "apogee_altitude_km"})
      if (orbit[other])
        rd.fail(orbit[other], std::string("'targeting.orbit' gives circular_altitude_km and ") + other +
                                  ": give either circular_altitude_km or perigee_altitude_km and apogee_altitude_km");
    t.orbit.circular_altitude_m = rd.positive(c, "targeting.orbit.circular_altitude_km", max_km, "km") * 1e3;
  } else {
    if (!orbit["perigee_altitude_km"] && !orbit["apogee_altitude_km"])
      rd.fail(orbit, "'targeting.orbit' must give circular_altitude_km, or perigee_altitude_km and apogee_altitude_km");
    const YAML::Node pe = rd.require(orbit, "perigee_altitude_km", "targeting.orbit");
    const YAML::Node ap = rd.require(orbit, "apogee_altitude_km", "targeting.orbit");
    t.orbit.perigee_altitude_m = rd.positive(pe, "targeting.orbit.perigee_altitude_km", max_km, "km") * 1e3;
    t.orbit.apogee_altitude_m = rd.positive(ap, "targeting.orbit.apogee_altitude_km", max_km, "km") * 1e3;
    if (*t.orbit.apogee_altitude_m < *t.orbit.perigee_altitude_m)
      rd.fail(ap, "'targeting.orbit.apogee_altitude_km' (" + format_number(*t.orbit.apogee_altitude_m / 1e3) +
                      ") is below perigee_altitude_km (" + format_number(*t.orbit.perigee_altitude_m / 1e3) + ")");
  }
  if (const YAML::Node i = orbit["inclination_deg"]) {
    const double deg = rd.number(i, "targeting.orbit.inclination_deg");
    if (deg < 0 || deg > 180) rd.fail(i, "'targeting.orbit.inclination_deg' must lie in [0, 180], not " + format_number(deg));
    t.orbit.inclination_rad = deg * units::rad_per_deg;
  }
  const YAML::Node free = rd.require(tg, "free", "targeting");
  rd.expect_list(free, "targeting.free");
  for (std::size_t i = 0; i < free.size(); ++i) {
    const std::string key = "targeting.free[" + std::to_string(i) + "]";
    const FreeParameter p = free_parameter(rd, free[i], key, cfg, program_at);
    for (const FreeParameter& q : t.free)
      if (q.name == p.name) rd.fail(free[i], "'" + key + "': " + p.name + " is listed twice");
    t.free.push_back(p);
  }
  if (t.free.size() < t.orbit.condition_count())
    rd.fail(free, "'targeting.free' lists " + std::to_string(t.free.size()) + " parameters; the orbit is " +
                      std::to_string(t.orbit.condition_count()) + " conditions (a circular orbit: a, ex, ey; or "
                      "perigee and apogee; and the inclination) and needs at least as many");
  if (tg["tolerance_m"]) t.tolerance_m = rd.positive(tg["tolerance_m"], "targeting.tolerance_m", 1e5, "m");
  if (tg["tolerance_deg"]) t.tolerance_deg = rd.positive(tg["tolerance_deg"], "targeting.tolerance_deg", 1.0, "deg");
  if (const YAML::Node mi = tg["max_iterations"]) {
    const double x = rd.positive(mi, "targeting.max_iterations", 1000.0);
    if (x != std::floor(x)) rd.fail(mi, "'targeting.max_iterations' must be a whole number, not " + format_number(x));
    t.max_iterations = int(x);
  }
  return t;
}

/// `guidance: {stages: [names], target: {altitude_km, flight_path_angle_deg,
/// speed_m_s}, cycle_s}`: the stages the law steers (the vehicle's last
/// ones, with no coast), the cutoff's target (speed default circular at
/// the altitude) and the law's update interval (default 1 s).
Guidance read_guidance(const Reader& rd, const YAML::Node& gd, Config& cfg) {
  rd.expect_map(gd, "guidance");
  rd.only_keys(gd, "guidance", {"stages", "target", "cycle_s"});
  const Missiond& m = cfg.mission();
  Guidance g;
  const YAML::Node st = rd.require(gd, "stages", "guidance");
  rd.expect_list(st, "guidance.stages");
  if (st.size() == 0) rd.fail(st, "'guidance.stages' lists no stage");
  std::string names;
  for (const Staged& s : m.vehicle.stages) names += (names.empty() ? "" : ", ") + s.name;
  for (std::size_t i = 0; i < st.size(); ++i) {
    const std::string key = "guidance.stages[" + std::to_string(i) + "]";
    const std::string name = rd.text(st[i], key);
    std::size_t k = 0;
    while (k < m.vehicle.stages.size() && m.vehicle.stages[k].name != name) ++k;
    if (k == m.vehicle.stages.size()) rd.fail(st[i], "'" + key + "' names no stage: '" + name + "' (stages: " + names + ")");
    g.stages.push_back(k);
  }
  try {
    check_guided_stages(m.vehicle, g);
  } catch (const std::invalid_argument& e) {
    rd.fail(st, std::string(e.what()) + " (stages: " + names + ")");
  }
  const YAML::Node tg = rd.require(gd, "target", "guidance");
  rd.expect_map(tg, "guidance.target");
  rd.only_keys(tg, "guidance.target", {"altitude_km", "flight_path_angle_deg", "speed_m_s", "inclination_deg"});
  if (tg["inclination_deg"])
    rd.fail(tg["inclination_deg"], "'guidance.target.inclination_deg' is not supported: the law steers in the plane "
                                   "of its first cycle (no yaw steering); leave it out");
  const double mu = m.constants.mu_m3_s2;
  g.target.radius_m = m.constants.earth_radius_m +
                      rd.positive(rd.require(tg, "altitude_km", "guidance.target"), "guidance.target.altitude_km",
                                  1e5, "km") * 1e3;
  if (const YAML::Node f = tg["flight_path_angle_deg"])
    g.target.flight_path_rad = rd.magnitude(f, "guidance.target.flight_path_angle_deg", 60.0, "deg") * units::rad_per_deg;
  g.target.speed_m_s = tg["speed_m_s"] ? rd.positive(tg["speed_m_s"], "guidance.target.speed_m_s", 2e4, "m/s")
                                       : std::sqrt(mu / g.target.radius_m);
  if (const YAML::Node c = gd["cycle_s"]) g.cycle_s = rd.positive(c, "guidance.cycle_s", 100.0, "s");
  const YAML::Mark mark = tg.Mark();
  cfg.guidance_line = mark.line + 1;
  cfg.guidance_column = mark.column + 1;
  return g;
}

/// `vehicle_dispersions: [{stage: name, thrust_pct, isp_pct,
/// pitch_misalignment_deg, yaw_misalignment_deg}, ...]`: each entry's terms
/// (at least one) are 1-sigma sources of the dispersion table; a stage's
/// term may be given once.
std::vector<VehicleDispersion> read_vehicle_dispersions(const Reader& rd, const YAML::Node& vd, const Missiond& m) {
  rd.expect_list(vd, "vehicle_dispersions");
  std::vector<std::string> keys{"stage"};
  for (VehicleTerm t : vehicle_terms()) keys.push_back(vehicle_term_info(t).key);
  std::string names;
  for (const Staged& s : m.vehicle.stages) names += (names.empty() ? "" : ", ") + s.name;
  std::vector<VehicleDispersion> out;
  for (std::size_t i = 0; i < vd.size(); ++i) {
    const std::string where = "vehicle_dispersions[" + std::to_string(i) + "]";
    const YAML::Node e = vd[i];
    rd.expect_map(e, where);
    rd.only_keys(e, where, keys);
    const YAML::Node st = rd.require(e, "stage", where);
    const std::string name = rd.text(st, where + ".stage");
    std::size_t k = 0;
    while (k < m.vehicle.stages.size() && m.vehicle.stages[k].name != name) ++k;
    if (k == m.vehicle.stages.size()) rd.fail(st, "'" + where + ".stage' names no stage: '" + name + "' (stages: " + names + ")");
    const std::size_t before = out.size();
    for (VehicleTerm t : vehicle_terms()) {
      const VehicleTermInfo info = vehicle_term_info(t);
      const YAML::Node x = e[info.key];
      if (!x) continue;
      const std::string key = where + "." + info.key;
      for (const VehicleDispersion& d : out)
        if (d.stage == k && d.term == t) rd.fail(x, "'" + key + "': stage '" + name + "' has its " + info.key + " already");
      const double max = t == VehicleTerm::thrust || t == VehicleTerm::isp ? 50.0 : 10.0;
      out.push_back({k, t, rd.non_negative(x, key, max, info.unit) * info.si_per_unit});
    }
    if (out.size() == before)
      rd.fail(e, "'" + where + "' gives no dispersion (valid: thrust_pct, isp_pct, pitch_misalignment_deg, "
                 "yaw_misalignment_deg)");
  }
  return out;
}

}  // namespace strapdown::io::detail
