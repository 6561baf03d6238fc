// The instruments and aiding sections of a config (config_sections.hpp),
// and with_instruments.

#include "config_sections.hpp"

#include "strapdown/errors.hpp"
#include "strapdown/io/format.hpp"
#include "strapdown/io/text_file.hpp"

#include <algorithm>
#include <optional>
#include <string>
#include <vector>

namespace strapdown::io {
namespace detail {

namespace {

/// Largest |value| accepted per coefficient, config units: well past any
/// real instrument, inside the range where a linear model can mean anything.
double coefficient_limit(Coefficient c) {
  switch (c) {
    case Coefficient::drift:
    case Coefficient::g_drift:
    case Coefficient::g2_drift:
    case Coefficient::g_sensitivity:
    case Coefficient::gyro_bias_instability:
    case Coefficient::rate_random_walk: return 1e4;  // deg/h, deg/h/g, deg/h/g^2, deg/h/sqrt(h)
    case Coefficient::arw: return 1e3;               // deg/sqrt(h)
    case Coefficient::bias: return 1.0;              // g
    case Coefficient::second_order:
    case Coefficient::accel_bias_instability: return 1e6;  // ug/g^2, ug
    case Coefficient::vrw: return 1e3;               // m/s/sqrt(h)
    case Coefficient::misalignment: return 10.0;     // deg
    default: return 0.5;                             // scale factors, pulse rebalance, misalignments (rad)
  }
}

/// Other units a coefficient may be given in, beside its base key: the
/// key, its unit and the factor to the base unit.
struct UnitVariant {
  Coefficient coefficient;
  const char* key;
  const char* unit;
  double base_per_unit;
};
const std::vector<UnitVariant>& unit_variants() {
  constexpr double rad_per_arcsec = units::rad_per_deg / 3600.0;
  static const std::vector<UnitVariant> table = {
      {Coefficient::gyro_scale_factor, "scale_factor_ppm", "ppm", 1e-6},
      {Coefficient::gyro_misalignment, "misalignment_mrad", "mrad", 1e-3},
      {Coefficient::gyro_misalignment, "misalignment_urad", "urad", 1e-6},
      {Coefficient::gyro_misalignment, "misalignment_arcsec", "arcsec", rad_per_arcsec},
      {Coefficient::bias, "bias_mg", "mg", 1e-3},
      {Coefficient::bias, "bias_ug", "ug", 1e-6},
      {Coefficient::accel_scale_factor, "scale_factor_ppm", "ppm", 1e-6},
      {Coefficient::accel_misalignment, "misalignment_mrad", "mrad", 1e-3},
      {Coefficient::accel_misalignment, "misalignment_urad", "urad", 1e-6},
      {Coefficient::accel_misalignment, "misalignment_arcsec", "arcsec", rad_per_arcsec},
      // 1 ug/sqrt(Hz) = 9.80665e-6 m/s^2/sqrt(Hz) = 9.80665e-6 x 60 m/s/sqrt(h)
      {Coefficient::vrw, "vrw_ug_rt_hz", "ug/sqrt(Hz)", 9.80665e-6 * 60.0},
  };
  return table;
}

/// A schedule of `aiding.<sensor>` (interval_s, windows) inside the flight
/// [t0, tf].
MeasurementSchedule read_schedule(const Reader& rd, const YAML::Node& in, const std::string& where, double t0,
                                  double tf) {
  MeasurementSchedule s;
  s.interval_s = rd.positive(rd.require(in, "interval_s", where), where + ".interval_s", 1e6, "s");
  const YAML::Node ws = in["windows"];
  if (!ws) return s;
  const std::string key = where + ".windows";
  rd.expect_list(ws, key);
  if (ws.size() == 0) rd.fail(ws, "'" + key + "' is empty; leave it out for the whole flight");
  for (std::size_t i = 0; i < ws.size(); ++i) {
    const std::string k = key + "[" + std::to_string(i) + "]";
    const YAML::Node w = ws[i];
    if (!w.IsSequence() || w.size() != 2) rd.fail(w, "'" + k + "' must be [begin_s, end_s]");
    const double a = rd.number(w[0], k + "[0]"), b = rd.number(w[1], k + "[1]");
    if (!(b > a)) rd.fail(w, "'" + k + "' runs backwards or is empty: " + format_number(a) + " to " + format_number(b) + " s");
    if (a < t0 || b > tf)
      rd.fail(w, "'" + k + "' (" + format_number(a) + " to " + format_number(b) + " s) is outside the flight, " +
                     format_number(t0) + " to " + format_number(tf) + " s");
    if (!s.windows.empty() && a <= s.windows.back()[1])
      rd.fail(w, "'" + k + "' overlaps or precedes " + key + "[" + std::to_string(i - 1) +
                     "]: windows must be disjoint and in increasing time");
    s.windows.push_back({a, b});
  }
  return s;
}

}  // namespace

/// `instruments`: a map, or the path (relative to the config) of a YAML
/// file that holds the map; each coefficient in its base unit or one of
/// unit_variants(), not in two.
void read_instruments(const Reader& config_reader, const YAML::Node& node, Config& cfg) {
  YAML::Node ins = node;
  std::optional<Reader> file_reader;
  if (node.IsScalar()) {
    const std::string path = resolve_path(cfg, config_reader.text(node, "instruments"));
    ins = load_yaml(read_text_file(path, max_config_bytes, {"instruments file", "; an instruments file is a few kB", "YAML"}),
                    path);
    if (!ins || ins.IsNull()) throw ConfigError(path, 0, 0, "the file is empty; expected the instruments map (gyro, accelerometer)");
    file_reader.emplace(path);
  }
  const Reader& rd = file_reader ? *file_reader : config_reader;
  rd.expect_map(ins, "instruments");
  rd.only_keys(ins, "instruments", {"gyro", "accelerometer", info(Coefficient::misalignment).key});
  if (const YAML::Node v = ins[info(Coefficient::misalignment).key])
    cfg.instruments[Coefficient::misalignment] =
        rd.axes(v, std::string("instruments.") + info(Coefficient::misalignment).key,
                coefficient_limit(Coefficient::misalignment), info(Coefficient::misalignment).unit);
  for (const char* group : {"gyro", "accelerometer"}) {
    const YAML::Node g = ins[group];
    if (!g) continue;
    const std::string where = std::string("instruments.") + group;
    rd.expect_map(g, where);
    std::vector<std::string> keys;
    for (Coefficient c : all_coefficients())
      if (std::string(group_name(info(c).group)) == group) {
        keys.push_back(info(c).key);
        for (const UnitVariant& u : unit_variants())
          if (u.coefficient == c) keys.push_back(u.key);
      }
    keys.push_back("bias_correlation_s");
    rd.only_keys(g, where, keys);
    const Coefficient markov = std::string(group) == "gyro" ? Coefficient::gyro_bias_instability
                                                             : Coefficient::accel_bias_instability;
    for (Coefficient c : all_coefficients()) {
      if (std::string(group_name(info(c).group)) != group) continue;
      // The base key and every variant given for this coefficient.
      std::vector<UnitVariant> given;
      if (g[info(c).key]) given.push_back({c, info(c).key, info(c).unit, 1.0});
      for (const UnitVariant& u : unit_variants())
        if (u.coefficient == c && g[u.key]) given.push_back(u);
      if (given.empty()) continue;
      if (given.size() > 1)
        rd.fail(g[given[1].key], "'" + where + "." + given[1].key + "' and '" + where + "." + given[0].key +
                                     "' give the same term (" + group + " " + info(c).name +
                                     ") in two units: keep one");
      const UnitVariant& u = given.front();
      const YAML::Node v = g[u.key];
      const std::string key = where + "." + u.key;
      const double max = coefficient_limit(c) / u.base_per_unit;
      if (info(c).shape == Shape::matrix) {
        cfg.instruments.matrix(c) = u.base_per_unit * rd.matrix3(v, key, max, u.unit, c != Coefficient::g_sensitivity);
        continue;
      }
      cfg.instruments[c] = u.base_per_unit * rd.axes(v, key, max, u.unit);
      if (is_random(c))
        for (std::size_t i = 0; i < 3; ++i)
          if (cfg.instruments[c](Eigen::Index(i)) < 0)
            rd.fail(v[i], "'" + key + "[" + std::to_string(i) + "]' must be non-negative: it is " +
                              (info(c).kind == Kind::gauss_markov ? "a standard deviation" : "the root of a PSD") +
                              ", not " + format_number(v[i].as<double>()));
    }
    // A Gauss-Markov bias needs its correlation time, and only it uses one.
    const std::string markov_key = where + "." + info(markov).key, tau_key = where + ".bias_correlation_s";
    if (g[info(markov).key] && !g["bias_correlation_s"])
      rd.fail(g[info(markov).key], "'" + markov_key + "' needs '" + tau_key +
                                       "', the correlation time of each axis's Gauss-Markov bias (s)");
    if (const YAML::Node tau = g["bias_correlation_s"]) {
      if (!g[info(markov).key])
        rd.fail(tau, "'" + tau_key + "' is the correlation time of '" + markov_key + "', which is not given");
      const Vector3d t = rd.axes(tau, tau_key, 1e9, "s");
      for (std::size_t i = 0; i < 3; ++i)
        if (!(t(Eigen::Index(i)) > 0))
          rd.fail(tau[i], "'" + tau_key + "[" + std::to_string(i) + "]' must be positive, not " +
                              format_number(t(Eigen::Index(i))));
      cfg.instruments.tau(markov) = t;
    }
  }
}

/// `aiding:` (docs/config.md), for the flight [t0, tf] and the configured
/// instruments (what `estimate` may name).
Aiding read_aiding(const Reader& rd, const YAML::Node& in, double t0, double tf, const InstrumentErrorsd& ins) {
  Aiding a;
  rd.expect_map(in, "aiding");
  rd.only_keys(in, "aiding", {"gnss", "star_tracker", "estimate"});
  a.line = line_of(in);
  a.column = column_of(in);
  if (const YAML::Node g = in["gnss"]) {
    rd.expect_map(g, "aiding.gnss");
    rd.only_keys(g, "aiding.gnss", {"position_sigma_m", "velocity_sigma_m_s", "interval_s", "windows"});
    GnssAiding gnss;
    gnss.position_sigma_m =
        rd.positive(rd.require(g, "position_sigma_m", "aiding.gnss"), "aiding.gnss.position_sigma_m", 1e9, "m");
    if (const YAML::Node v = g["velocity_sigma_m_s"])
      gnss.velocity_sigma_m_s = rd.positive(v, "aiding.gnss.velocity_sigma_m_s", 1e6, "m/s");
    gnss.schedule = read_schedule(rd, g, "aiding.gnss", t0, tf);
    a.gnss = gnss;
  }
  if (const YAML::Node st = in["star_tracker"]) {
    rd.expect_map(st, "aiding.star_tracker");
    rd.only_keys(st, "aiding.star_tracker", {"sigma_arcsec", "interval_s", "windows"});
    StarTrackerAiding tracker;
    const YAML::Node sig = rd.require(st, "sigma_arcsec", "aiding.star_tracker");
    const Vector3d arcsec = rd.axes(sig, "aiding.star_tracker.sigma_arcsec", 1e6, "arcsec");
    for (int i = 0; i < 3; ++i)
      if (!(arcsec(i) > 0))
        rd.fail(sig[std::size_t(i)], "'aiding.star_tracker.sigma_arcsec[" + std::to_string(i) + "]' must be positive, not " +
                                          format_number(arcsec(i)));
    tracker.sigma_rad = arcsec * (units::rad_per_deg / 3600.0);
    tracker.schedule = read_schedule(rd, st, "aiding.star_tracker", t0, tf);
    a.star_tracker = tracker;
  }
  if (const YAML::Node es = in["estimate"]) {
    rd.expect_list(es, "aiding.estimate");
    for (std::size_t i = 0; i < es.size(); ++i) {
      const std::string name = rd.text(es[i], "aiding.estimate[" + std::to_string(i) + "]");
      const std::optional<Coefficient> c = estimate_coefficient(name);
      if (!c) {
        std::string valid;
        for (Coefficient k : all_coefficients())
          if (!is_random(k)) valid += (valid.empty() ? "" : ", ") + estimate_name(k);
        rd.fail(es[i], "'" + name + "' in aiding.estimate is not a deterministic instrument term (valid: " + valid +
                           "; gyro.drift, gyro.g_drift, gyro.g2_drift for e0, e1, e2; random terms are states anyway)");
      }
      if (!ins.configured(*c))
        rd.fail(es[i], "'" + name + "' in aiding.estimate is not configured in 'instruments' (its values are all 0)");
      if (std::find(a.estimate.begin(), a.estimate.end(), *c) != a.estimate.end())
        rd.fail(es[i], "'" + name + "' is named twice in aiding.estimate");
      a.estimate.push_back(*c);
    }
  }
  if (!a.any()) rd.fail(in, "'aiding' needs a sensor: gnss or star_tracker");
  return a;
}

}  // namespace detail

Config with_instruments(Config cfg, const std::string& yaml_text, const std::string& name,
                        const std::string& base_dir) {
  const YAML::Node node = detail::load_yaml(yaml_text, name);
  if (!node || node.IsNull()) throw ConfigError(name, 0, 0, "empty; expected the instruments map (gyro, accelerometer)");
  Config in;  // the reader's context: the name, the folder, the constants
  in.path = name;
  in.base_dir = base_dir;
  in.nominal = cfg.nominal;
  detail::read_instruments(detail::Reader(name), node, in);
  cfg.instruments = from_config_units(in.instruments, cfg.constants().g0_m_s2);
  return cfg;
}

}  // namespace strapdown::io
