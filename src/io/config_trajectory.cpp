// The imported nominal of a config (`trajectory:`, config_sections.hpp),
// and with_trajectory.

#include "config_sections.hpp"

#include "strapdown/errors.hpp"
#include "strapdown/io/ephemeris.hpp"
#include "strapdown/io/format.hpp"

#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace strapdown::io {
namespace detail {

namespace {

/// The samples of `f` (read from cfg.trajectory_path, its lines for
/// messages) as the nominal `cfg` flies, with f and w derived where the
/// file leaves them out; `dvdt` and `w_given` are what an ephemeris gave.
/// Throws ConfigError at the file's line for samples that cannot be flown,
/// OptionError("end_s") for an end_s outside (first, last sample], and
/// OptionError("max_force_error_m_s2") when the derived specific force is
/// more uncertain than `max_force_error` (docs/config.md).
void install_trajectory(Config& cfg, TrajectoryFile f, GravityModel model, double end_s, double max_force_error,
                        std::vector<std::optional<Eigen::Vector3d>> dvdt = {},
                        std::vector<std::optional<Eigen::Vector3d>> w_given = {}) {
  cfg.trajectory_derived = !f.has_outputs;
  try {
    const Constantsd k = cfg.constants();
    if (f.has_outputs) cfg.nominal.emplace<SampledTrajectoryd>(std::move(f.samples), k, model, end_s);
    else
      cfg.nominal.emplace<SampledTrajectoryd>(
          SampledTrajectoryd::derived(std::move(f.samples), k, model, end_s, dvdt, w_given));
  } catch (const TrajectoryError& e) {
    throw ConfigError(cfg.trajectory_path, e.sample < f.lines.size() ? f.lines[e.sample] : 0, 1, e.text);
  } catch (const InputError& e) {
    throw OptionError("end_s", e.what());
  }
  // How far the interpolation can be trusted; a derived force beyond the
  // threshold is refused.
  cfg.max_force_error_m_s2 = max_force_error;
  cfg.trajectory_estimate.reset();
  if (!cfg.trajectory_derived) return;
  cfg.trajectory_estimate = interpolation_estimate(cfg.trajectory()->samples());
  const InterpolationEstimate<double>& est = *cfg.trajectory_estimate;
  if (est.force_m_s2 > max_force_error) {
    const std::size_t j = est.force_sample;
    const int line = j < f.lines.size() ? f.lines[j] : 0;
    std::ostringstream m;
    m.precision(3);
    m << "the specific force derived from " << cfg.trajectory_path << " is uncertain by about " << est.force_m_s2
      << " m/s^2 (leaving out the sample at t = " << est.force_at_s << " s";
    if (line > 0) m << ", line " << line;
    m << "; samples up to " << est.spacing_s << " s apart), more than trajectory.max_force_error_m_s2 = " << max_force_error
      << " m/s^2: give the trajectory more densely sampled or with accelerations, or raise the threshold";
    throw OptionError("max_force_error_m_s2", m.str());
  }
}

}  // namespace

/// `trajectory: {file | ephemeris and attitude, gravity, end_s,
/// max_force_error_m_s2}`: the samples, read relative to the config's
/// folder, f and w derived when the files leave them out (an 11-column
/// CSV, or always for an ephemeris). `oem` and `aem` are older names of
/// `ephemeris` and `attitude`.
void read_trajectory(const Reader& rd, const YAML::Node& tr, Config& cfg) {
  rd.expect_map(tr, "trajectory");
  rd.only_keys(tr, "trajectory", {"file", "ephemeris", "attitude", "oem", "aem", "gravity", "end_s", "max_force_error_m_s2",
                                   "g_sensitive_axis"});
  cfg.trajectory_line = line_of(tr);
  cfg.trajectory_column = column_of(tr);
  auto resolve_node = [&](const YAML::Node& n, const std::string& key) {
    return resolve_path(cfg, rd.text(n, "trajectory." + key));
  };
  // ephemeris/oem and attitude/aem: one name each.
  const auto one_of = [&](const char* key, const char* alias) -> std::pair<YAML::Node, std::string> {
    if (tr[key] && tr[alias]) rd.fail(tr[alias], std::string("'trajectory.") + alias + "' is another name of 'trajectory." + key + "'; give one");
    return tr[key] ? std::make_pair(tr[key], std::string(key)) : std::make_pair(tr[alias], std::string(alias));
  };
  const auto [eph, eph_key] = one_of("ephemeris", "oem");
  const auto [att, att_key] = one_of("attitude", "aem");
  if (tr["file"] && (eph || att))
    rd.fail(eph ? eph : att, "'trajectory' takes either 'file' (a trajectory CSV) or 'ephemeris' and 'attitude', not both");
  if (!tr["file"] && !eph)
    rd.fail(att ? att : tr, "'trajectory' needs 'file' (a trajectory CSV) or 'ephemeris' (a CCSDS OEM or an STK .e) and 'attitude'");
  if (eph && !att)
    rd.fail(eph, "'trajectory." + eph_key + "' needs 'trajectory.attitude': an attitude file (AEM, STK .a), 'velocity' "
                 "(body x along V, y along R x V) or {constant: [qw, qx, qy, qz]} (body to inertial)");
  const GravityModel model = tr["gravity"] ? gravity_model(rd, tr["gravity"], "trajectory.gravity") : GravityModel::point_mass;
  double end_s = std::numeric_limits<double>::quiet_NaN();
  if (tr["end_s"]) end_s = rd.number(tr["end_s"], "trajectory.end_s");
  double max_force_error = default_max_force_error_m_s2;
  if (tr["max_force_error_m_s2"]) {
    max_force_error = rd.number(tr["max_force_error_m_s2"], "trajectory.max_force_error_m_s2");
    if (!(max_force_error > 0)) rd.fail(tr["max_force_error_m_s2"], "'trajectory.max_force_error_m_s2' must be positive");
  }
  TrajectoryFile f;
  std::vector<std::optional<Eigen::Vector3d>> dvdt, w_given;
  if (tr["file"]) {
    cfg.trajectory_path = resolve_node(tr["file"], "file");
    f = read_trajectory_csv(cfg.trajectory_path);
  } else {
    cfg.trajectory_path = resolve_node(eph, eph_key);
    EphemerisFile e = read_ephemeris_file(cfg.trajectory_path);
    cfg.trajectory_velocity_derived = e.velocity_derived;
    AttitudeEphemeris a;
    if (att.IsMap()) {
      rd.only_keys(att, "trajectory." + att_key, {"constant"});
      const YAML::Node c = att["constant"];
      if (!c) rd.fail(att, "'trajectory." + att_key + "' as a map takes 'constant: [qw, qx, qy, qz]'");
      if (!c.IsSequence() || c.size() != 4) rd.fail(c, "'trajectory." + att_key + ".constant' must be 4 numbers [qw, qx, qy, qz]");
      const Eigen::Quaterniond q(rd.number(c[0], "qw"), rd.number(c[1], "qx"), rd.number(c[2], "qy"), rd.number(c[3], "qz"));
      if (!(std::abs(q.norm() - 1.0) <= quaternion_norm_tolerance))
        rd.fail(c, "'trajectory." + att_key + ".constant' has norm " + format_number(q.norm()) + ", not 1 (to " +
                       format_number(quaternion_norm_tolerance) + ")");
      cfg.attitude_path = "constant";
      a = rule_attitude(e.orbit, cfg.trajectory_path, q.normalized());
    } else if (att.IsScalar() && att.Scalar() == "velocity") {
      cfg.attitude_path = "velocity";
      a = rule_attitude(e.orbit, cfg.trajectory_path, std::nullopt);
    } else {
      cfg.attitude_path = resolve_node(att, att_key);
      a = read_attitude_file(cfg.attitude_path);
    }
    MergedEphemeris m = merge_ephemerides(e.orbit, cfg.trajectory_path, a, cfg.attitude_path, end_s);
    f = std::move(m.file);
    dvdt = std::move(m.dvdt);
    w_given = std::move(m.w_b);
  }
  try {
    install_trajectory(cfg, std::move(f), model, end_s, max_force_error, dvdt, w_given);
  } catch (const OptionError& e) {
    if (e.option == "end_s") rd.fail(tr["end_s"] ? tr["end_s"] : tr, "'trajectory.end_s': " + e.message);
    rd.fail(tr["max_force_error_m_s2"] ? tr["max_force_error_m_s2"] : tr, e.message);
  }
  if (const YAML::Node a = tr["g_sensitive_axis"]) {
    const std::string v = rd.text(a, "trajectory.g_sensitive_axis");
    const std::optional<int> axis = g_sensitive_axis_named(v);
    if (!axis) rd.fail(a, "unknown trajectory.g_sensitive_axis '" + v + "' (valid: own, x, y, z)");
    std::get<SampledTrajectoryd>(cfg.nominal).g_sensitive_axis = *axis;
  }
}

}  // namespace detail

Config with_trajectory(Config cfg, TrajectoryFile f, const std::string& name, GravityModel model, double end_s,
                       double max_force_error, int g_sensitive_axis) {
  cfg.targeting.reset();
  cfg.guidance.reset();
  cfg.guided.reset();
  cfg.vehicle_dispersions.clear();
  cfg.event_keys.clear();
  cfg.trajectory_path = name;
  cfg.attitude_path.clear();
  cfg.trajectory_velocity_derived = false;
  cfg.trajectory_line = cfg.trajectory_column = 0;
  detail::install_trajectory(cfg, std::move(f), model, end_s, max_force_error);
  std::get<SampledTrajectoryd>(cfg.nominal).g_sensitive_axis = g_sensitive_axis;
  // The aiding windows, read against the config's own flight, against this one.
  const double t0 = cfg.trajectory()->samples().front().t_s, tf = cfg.injection_time_s();
  const auto check = [&](const MeasurementSchedule& s, const char* sensor) {
    for (std::size_t i = 0; i < s.windows.size(); ++i)
      if (s.windows[i][0] < t0 || s.windows[i][1] > tf)
        throw ConfigError(cfg.path, cfg.aiding.line, cfg.aiding.column,
                          std::string("aiding.") + sensor + ".windows[" + std::to_string(i) + "] (" +
                              format_number(s.windows[i][0]) + " to " + format_number(s.windows[i][1]) +
                              " s) is outside the flight of " + name + ", " + format_number(t0) + " to " +
                              format_number(tf) + " s");
  };
  if (cfg.aiding.gnss) check(cfg.aiding.gnss->schedule, "gnss");
  if (cfg.aiding.star_tracker) check(cfg.aiding.star_tracker->schedule, "star_tracker");
  return cfg;
}

}  // namespace strapdown::io
