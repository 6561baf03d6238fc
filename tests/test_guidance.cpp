// Guidance in the loop, first step (nominal/guidance_law.hpp,
// analysis/guidance.hpp): the guided nominal of configs/guided_two_stage.yaml
// against its target, flown by the library's truth flight (the navigation
// equations with the commanded body rates: another integration than the
// law's predictor, which integrates R and V alone along the slerped thrust
// axis); the steering's closed forms; the config's bad input.

#include "support.hpp"

#include "strapdown/analysis/dispersion.hpp"
#include "strapdown/analysis/guidance.hpp"
#include "strapdown/analysis/guided_monte_carlo.hpp"
#include "strapdown/io/tables.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <initializer_list>
#include <map>
#include <string>

using namespace strapdown;

namespace {
const io::Config& guided_config() {
  static const io::Config cfg = test::load_config(test::source_path("configs/guided_two_stage.yaml"));
  return cfg;
}

// The guided config's own guided nominal at step_s, flown once per step.
const GuidedNominal& guided_flown(double step_s) {
  static std::map<double, GuidedNominal> flown;
  auto at = flown.find(step_s);
  if (at == flown.end())
    at = flown.emplace(step_s, guided_nominal(guided_config().mission(), *guided_config().guidance, step_s)).first;
  return at->second;
}

// The guided config with its guidance section replaced by `guidance_yaml`.
io::Config guided_with(const std::string& guidance_yaml) {
  std::string text = io::read_text_file(test::source_path("configs/guided_two_stage.yaml"), io::max_config_bytes,
                                        {"config file", "", "YAML"});
  text = text.substr(0, text.find("vehicle_dispersions:"));  // the tail's section: a caller may give its own
  const std::size_t a = text.find("guidance:"), b = text.find("instruments:");
  text = text.substr(0, a) + guidance_yaml + text.substr(b);
  return test::parse_config(text, test::source_path("configs/guided_test.yaml"));
}

// The ConfigError message parsing `yaml` gives, or "" when it parses.
std::string config_error(const std::string& guidance_yaml) {
  try {
    guided_with(guidance_yaml);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("the error-free guided flight hits its target within 1 m and 1 mm/s", "[physics]") {
  const io::Config& cfg = guided_config();
  REQUIRE(cfg.guidance);
  const double step_s = cfg.integration.step_s;
  const GuidedNominal& g = guided_flown(step_s);
  // The target (the config's: 200 km, circular speed sqrt(mu / r), zero
  // flight-path angle) against the library's truth flight of the guided
  // nominal (fly_truth: C, R, V by RK4 at the config's step).
  const NavState<double> end = fly_truth(g.mission, step_s);
  const GuidanceTarget& t = cfg.guidance->target;
  const double r_target = cfg.mission().constants.earth_radius_m + 200e3;
  CHECK(t.radius_m == r_target);
  CHECK(t.speed_m_s == std::sqrt(cfg.mission().constants.mu_m3_s2 / r_target));
  CHECK(std::abs(end.r_i.norm() - r_target) < 1.0);
  CHECK(std::abs(end.v_i.norm() - t.speed_m_s) < 1e-3);
  CHECK(std::abs(end.r_i.dot(end.v_i) / end.r_i.norm()) < 1e-3);  // radial speed: zero flight-path angle
  // The builder's own record of the flown cutoff is that flight's.
  CHECK(std::abs(g.residual(0) - (end.r_i.norm() - r_target)) < 1e-6);
  // It cuts off before the propellant runs out, at the guided nominal's end.
  CHECK(g.margin_s > 0.0);
  CHECK(g.margin_kg > 0.0);
  CHECK(g.cutoff_s == injection_time_s(g.mission));
  CHECK(g.cutoff_s < injection_time_s(cfg.mission()));
  // Every cycle flew; with an exact predictor, the law solved once and was
  // then confirmed every cycle (a plan that moved would count).
  CHECK(g.cycles == int(std::ceil(g.cutoff_s - 138.0)));
  CHECK(g.solves >= 1);
  CHECK(g.solves <= 3);
}

TEST_CASE("a longer cycle steers another path to the same target", "[physics]") {
  const io::Config cfg = guided_with("guidance: {stages: ['2'], target: {altitude_km: 200.0}, cycle_s: 4.0}\n");
  const double step_s = test::flight_step(0.05);
  const GuidedNominal g = guided_nominal(cfg.mission(), *cfg.guidance, step_s);
  const NavState<double> end = fly_truth(g.mission, step_s);
  CHECK(std::abs(end.r_i.norm() - cfg.guidance->target.radius_m) < 1.0);
  CHECK(std::abs(end.v_i.norm() - cfg.guidance->target.speed_m_s) < 1e-3);
  CHECK(std::abs(end.r_i.dot(end.v_i) / end.r_i.norm()) < 1e-3);
  CHECK(g.mission.program.segments.size() < guided_config().mission().program.segments.size() + 100);
}

TEST_CASE("steering rates turn the thrust axis onto the command in one cycle", "[physics]") {
  // exp([w] h) of the commanded rates carries body x onto d (Rodrigues),
  // about an axis normal to x (no roll).
  const Matrix3d C = Eigen::AngleAxisd(0.3, Vector3d(0.2, -0.5, 1.0).normalized()).toRotationMatrix();
  const Vector3d d = Vector3d(0.4, 0.8, -0.2).normalized();
  const double h = 2.0;
  const Vector3d w = steering_rates(C, d, h);
  CHECK(w(0) == 0.0);
  const Matrix3d turned = C * Eigen::AngleAxisd(w.norm() * h, w.normalized()).toRotationMatrix();
  CHECK((turned.col(0) - d).norm() < 1e-14);
  CHECK(steering_rates(C, C.col(0), h).norm() < 1e-15);  // already there: no turn
  // The slerp between two directions: its ends, and a constant angle per unit s.
  const Vector3d a = Vector3d(1, 0, 0), b = Vector3d(0, 1, 1).normalized();
  CHECK((slerp(a, b, 0.0) - a).norm() < 1e-15);
  CHECK((slerp(a, b, 1.0) - b).norm() < 1e-15);
  CHECK(std::abs(std::acos(slerp(a, b, 0.25).dot(a)) - std::acos(a.dot(b)) / 4) < 1e-14);
}

TEST_CASE("a target beyond the vehicle's reach is refused with its shortfall or residuals", "[physics]") {
  // 2000 km: more than stage 2 carries (the law converges past burnout:
  // the shortfall in seconds), at the section's target.
  const io::Config far = guided_with("guidance: {stages: ['2'], target: {altitude_km: 2000.0}}\n");
  io::TableNotes notes;
  try {
    io::make_table(far, io::TableRequest{}, notes);
    FAIL("no error");
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    INFO(what);
    CHECK(e.line > 0);
    CHECK((what.find("runs out of propellant") != std::string::npos ||
           what.find("does not reach the target") != std::string::npos));
  }
}

TEST_CASE("bad input is refused at its key", "[config]") {
  CHECK_THAT(config_error("guidance: {stages: ['9'], target: {altitude_km: 200}}\n"),
             Catch::Contains("'guidance.stages[0]' names no stage: '9' (stages: 1, 2)"));
  CHECK_THAT(config_error("guidance: {stages: ['1'], target: {altitude_km: 200}}\n"),
             Catch::Contains("must be the vehicle's last ones"));
  CHECK_THAT(config_error("guidance: {stages: ['2'], target: {altitude_km: 200}, cycle_s: 0}\n"),
             Catch::Contains("'guidance.cycle_s' must be positive"));
  CHECK_THAT(config_error("guidance: {stages: ['2'], target: {altitude_km: -5}}\n"),
             Catch::Contains("'guidance.target.altitude_km' must be positive"));
  CHECK_THAT(config_error("guidance: {stages: ['2'], target: {altitude_km: 200, inclination_deg: 51.6}}\n"),
             Catch::Contains("'guidance.target.inclination_deg' is not supported"));
  CHECK_THAT(config_error("guidance: {stages: ['2'], target: {altitude_km: 200, apogee_km: 300}}\n"),
             Catch::Contains("unknown key 'apogee_km' in 'guidance.target'"));
  CHECK_THAT(config_error("guidance: {stages: ['2']}\n"), Catch::Contains("target"));
  CHECK_THAT(config_error("guidance: {stages: ['2'], target: {altitude_km: 200}}\n"
                          "targeting: {orbit: {circular_altitude_km: 200}, free: ['stages[1].burn_s', "
                          "'attitude_program[1].pitch_deg_s', 'stages[0].coast_s']}\n"),
             Catch::Contains("'guidance' and 'targeting' both shape the nominal"));
  CHECK(config_error("guidance: {stages: ['2'], target: {altitude_km: 200}}\n").empty());
}

TEST_CASE("vehicle dispersions: read in SI in file order, bad input refused at its key", "[config]") {
  const std::string guidance = "guidance: {stages: ['2'], target: {altitude_km: 200}}\n";
  const auto error = [&](const std::string& vd) { return config_error(guidance + "vehicle_dispersions: " + vd + "\n"); };
  // The shipped config's section (1, 0.5; 1, 0.3 %, 0.1, 0.1 deg) in SI,
  // an entry's terms in vehicle_terms()' order.
  const std::vector<VehicleDispersion>& vd = guided_config().vehicle_dispersions;
  REQUIRE(vd.size() == 6);
  CHECK(vd[0].stage == 0);
  CHECK(vd[0].term == VehicleTerm::thrust);
  CHECK(vd[0].sigma == 0.01);
  CHECK(vd[1].term == VehicleTerm::isp);
  CHECK(vd[1].sigma == 0.005);
  CHECK(vd[5].stage == 1);
  CHECK(vd[5].term == VehicleTerm::yaw_misalignment);
  CHECK(vd[5].sigma == 0.1 * units::rad_per_deg);
  CHECK(vehicle_source_name(guided_config().mission().vehicle, vd[2]) == "2.thrust_pct");
  CHECK_THAT(error("[{stage: '9', thrust_pct: 1}]"),
             Catch::Contains("'vehicle_dispersions[0].stage' names no stage: '9' (stages: 1, 2)"));
  CHECK_THAT(error("[{stage: '1', thrust_pct: 1, mass_pct: 2}]"),
             Catch::Contains("unknown key 'mass_pct' in 'vehicle_dispersions[0]'"));
  CHECK_THAT(error("[{stage: '1', isp_pct: -0.5}]"),
             Catch::Contains("'vehicle_dispersions[0].isp_pct' must be non-negative"));
  CHECK_THAT(error("[{stage: '1'}]"), Catch::Contains("'vehicle_dispersions[0]' gives no dispersion"));
  CHECK_THAT(error("[{thrust_pct: 1}]"), Catch::Contains("stage"));
  CHECK_THAT(error("[{stage: '2', thrust_pct: 1}, {stage: '2', thrust_pct: 2}]"),
             Catch::Contains("'vehicle_dispersions[1].thrust_pct': stage '2' has its thrust_pct already"));
  CHECK_THAT(error("{stage: '2', thrust_pct: 1}"), Catch::Contains("vehicle_dispersions"));
  CHECK(error("[{stage: '2', yaw_misalignment_deg: 0.2}]").empty());
  try {
    test::parse_config("trajectory: {file: memo_trajectory.csv}\nvehicle_dispersions: [{stage: '1', isp_pct: 1}]\n",
                       test::source_path("configs/imported_test.yaml"));
    FAIL("no error");
  } catch (const ConfigError& e) {
    CHECK_THAT(std::string(e.what()), Catch::Contains("'vehicle_dispersions' describes the built-in vehicle"));
    CHECK(e.line == 2);
  }
}

TEST_CASE("an imported trajectory has no vehicle to steer", "[config]") {
  const std::string text = "trajectory: {file: memo_trajectory.csv}\n"
                           "guidance: {stages: ['2'], target: {altitude_km: 200}}\n";
  try {
    test::parse_config(text, test::source_path("configs/imported_test.yaml"));
    FAIL("no error");
  } catch (const ConfigError& e) {
    CHECK_THAT(std::string(e.what()), Catch::Contains("an imported trajectory") && Catch::Contains("guidance"));
    CHECK(e.line == 2);
  }
}

TEST_CASE("a computer with no errors in the loop flies the guided nominal", "[physics]") {
  const io::Config& cfg = guided_config();
  const double step_s = test::flight_step(0.05);
  const GuidedNominal& g = guided_flown(step_s);
  const GuidedFlight f = fly_guided(cfg.mission(), *cfg.guidance, InstrumentErrorsd{}, step_s);
  // Each lane of a Pack is its double's arithmetic (pack.hpp): the same bits.
  CHECK(f.cutoff_s == g.cutoff_s);
  CHECK(f.truth.r_i == f.navigated.r_i);
  const NavState<double> end = fly_truth(g.mission, step_s);
  CHECK(f.truth.r_i == end.r_i);
  CHECK(f.truth.v_i == end.v_i);
}

TEST_CASE("the guidance steers the navigated state onto the target: the true one misses by the navigation error",
          "[physics]") {
  // The config's package (gyro drifts, a g-sensitive drift and scale
  // factors, accelerometer biases and scale factors) in the loop. The
  // guidance reads the navigated state, so that is what reaches the target
  // (to what the held terminal steering leaves); the truth is the navigated
  // state less the navigation error, which the linear budget gives: its
  // signed error at the guided nominal's injection (propagate, the memo's
  // direct integration of the error equations), projected on the radius,
  // the speed and the radial speed.
  // A tenth of the package: its second-order effects (the navigation
  // error's drift over the cutoff's shift, the errors along the true path
  // instead of the nominal) a hundredth of the first-order ones.
  const io::Config& cfg = guided_config();
  const double step_s = test::flight_step(0.05);
  const Guidance& gd = *cfg.guidance;
  InstrumentErrorsd package = cfg.instruments;
  for (Vector3d& v : package.values) v *= 0.1;
  for (Matrix3d& e : package.elements) e *= 0.1;
  const GuidedFlight f = fly_guided(cfg.mission(), gd, package, step_s);
  const Vector3d nav = guidance_residual(f.navigated.r_i, f.navigated.v_i, gd.target);
  const Vector3d truth = guidance_residual(f.truth.r_i, f.truth.v_i, gd.target);
  INFO("navigated miss " << nav.transpose() << ", true miss " << truth.transpose());
  // The terminal phase cuts off at the target's speed as the law predicts
  // it with the sensed thrust: to the accelerometer errors across the
  // thrust over the last cycle.
  CHECK(std::abs(nav(1)) < 1e-3);
  CHECK(std::abs(nav(0)) < 0.1);
  CHECK(std::abs(nav(2)) < 1e-2);
  const GuidedNominal& g = guided_flown(step_s);
  const Propagationd p = propagate(g.mission, sources(package), step_s);
  Vector3d dr = Vector3d::Zero(), dv = Vector3d::Zero();
  for (const ErrorStated& e : p.errors) {
    dr += e.dr_i;
    dv += e.dv_i;
  }
  const Vector3d r = p.nominal.r_i, v = p.nominal.v_i, u = r.normalized(), w = v.normalized();
  // The target's miss to first order: -(the error's projections).
  const Vector3d linear(-dr.dot(u), -dv.dot(w), -(dr.dot(v) + r.dot(dv) - (u.dot(v)) * dr.dot(u)) / r.norm());
  INFO("linear miss " << linear.transpose() << " (m, m/s, m/s)");
  CHECK(std::abs(linear(0)) > 5.0);  // the errors are not small beside the navigated miss: the check has teeth
  CHECK(std::abs(truth(0) - nav(0) - linear(0)) < 2e-3 * std::abs(linear(0)));
  CHECK(std::abs(truth(1) - nav(1) - linear(1)) < 2e-3 * std::abs(linear(1)));
  CHECK(std::abs(truth(2) - nav(2) - linear(2)) < 2e-3 * std::abs(linear(2)));
  // The untargeted downrange is another matter: the true and navigated
  // cutoffs are at the same time, apart by the navigation error.
  CHECK((f.navigated.r_i - f.truth.r_i - dr).norm() < 2e-3 * dr.norm());
  CHECK(f.cutoff_s != g.cutoff_s);
}

namespace {
// The package of one source of `errors`, at `scale` times its value.
InstrumentErrorsd one_source(const Sourced& s, double scale) {
  InstrumentErrorsd p;
  p.at(s.coefficient, s.axis, s.input) = scale * s.value;
  return p;
}

// The true state at cutoff less the nominal's, central differences of the
// nonlinear flights at +1 and -1 times the source: dR, dV (inertial) and
// the cutoff's move.
struct Nonlinear {
  Vector3d dr, dv;
  double dtc;
};
Nonlinear nonlinear_dispersion(const io::Config& cfg, const Sourced& s, double step_s) {
  const GuidedFlight hi = fly_guided(cfg.mission(), *cfg.guidance, one_source(s, 1.0), step_s);
  const GuidedFlight lo = fly_guided(cfg.mission(), *cfg.guidance, one_source(s, -1.0), step_s);
  return {(hi.truth.r_i - lo.truth.r_i) / 2, (hi.truth.v_i - lo.truth.v_i) / 2, (hi.cutoff_s - lo.cutoff_s) / 2};
}
}  // namespace

TEST_CASE("open loop, the truth deviates by minus the navigation error for a gyro and not at all for an "
          "accelerometer",
          "[physics]") {
  // Steered by its computed attitude, the vehicle's computer flies the
  // program: an accelerometer error moves only the computer, a gyro or an
  // alignment error only the truth, by minus the navigation error. Against
  // the nonlinear flight of the two (fly_steered_by_computer) at each source.
  const io::Config cfg = test::memo_with(
      "instruments:\n"
      "  gyro: {drift_deg_h: [0.1, 0.1, 0.1], g_drift_deg_h_g: [1.0, 0, 0], scale_factor: [5.0e-4, 5.0e-4, 5.0e-4]}\n"
      "  initial_misalignment_deg: [0.01, 0.01, 0.01]\n"
      "  accelerometer: {bias_g: [1.0e-4, 1.0e-4, 1.0e-4], scale_factor: [5.0e-4, 5.0e-4, 5.0e-4]}\n");
  const Missiond& m = cfg.mission();
  const double step_s = test::flight_step(0.05);
  const std::vector<SourceDispersion> lin = guided_dispersion(m, nullptr, cfg.instruments, step_s).sources;
  const std::vector<Sourced> srcs = sources(cfg.instruments);
  REQUIRE(lin.size() == srcs.size());
  const NavState<double> nominal = fly_truth(m, step_s);
  const double tf = injection_time_s(m);
  int gyros = 0, accelerometers = 0;
  for (std::size_t k = 0; k < srcs.size(); ++k) {
    const NavLanes<Pack<2>> x = fly_steered_by_computer(m, one_source(srcs[k], 1.0), tf, step_s);
    const NavState<double> truth = nav_state(x, 1);
    const Vector3d dr = truth.r_i - nominal.r_i, dv = truth.v_i - nominal.v_i;
    INFO("source " << k << " (" << info(srcs[k].coefficient).key << " axis " << srcs[k].axis << "): nonlinear dR "
                   << dr.transpose() << ", linear " << lin[k].truth.dr_i.transpose());
    if (info(srcs[k].coefficient).group == Group::accelerometer) {
      ++accelerometers;
      CHECK(dr.norm() == 0.0);
      CHECK(lin[k].truth.dr_i.norm() == 0.0);
      continue;
    }
    ++gyros;
    CHECK((dr - lin[k].truth.dr_i).norm() <= 2e-3 * lin[k].truth.dr_i.norm());  // zero for a roll or yaw scale factor
    CHECK((dv - lin[k].truth.dv_i).norm() <= 2e-3 * lin[k].truth.dv_i.norm());
  }
  CHECK(gyros > 0);
  CHECK(accelerometers > 0);
}

TEST_CASE("guided, the linear true dispersion of each source is the nonlinear guided flight's", "[physics]") {
  // Each source in the loop alone, at +1 and -1 times its value (central
  // differences: the second order cancels), against the linear analysis
  // with the law's gains (guided_dispersion). The guided vehicle's
  // targeted quantities miss by the navigation error's projection, the
  // untargeted ones (downrange, the cutoff time) carry the rest.
  const io::Config& cfg = guided_config();
  const double step_s = test::flight_step(0.05);
  const std::vector<SourceDispersion> lin =
      guided_dispersion(cfg.mission(), &*cfg.guidance, cfg.instruments, step_s).sources;
  const std::vector<Sourced> srcs = sources(cfg.instruments);
  const std::size_t every = test::sanitized ? 4 : 1;
  for (std::size_t k = 0; k < srcs.size(); k += every) {
    const Nonlinear nl = nonlinear_dispersion(cfg, srcs[k], step_s);
    INFO("source " << k << " (" << info(srcs[k].coefficient).key << " axis " << srcs[k].axis << "): nonlinear dR "
                   << nl.dr.transpose() << " dV " << nl.dv.transpose() << " dtc " << nl.dtc << "; linear dR "
                   << lin[k].truth.dr_i.transpose() << " dV " << lin[k].truth.dv_i.transpose() << " dtc "
                   << lin[k].dtc_s);
    // (Floors: an out-of-plane accelerometer bias moves the truth by 0 and
    // the linear analysis by its quadrature's 3e-8 m of the 0.59 m it
    // cancels; a roll or yaw scale factor does nothing on this flight.)
    CHECK((nl.dr - lin[k].truth.dr_i).norm() <= 1e-3 * nl.dr.norm() + 1e-6);
    CHECK((nl.dv - lin[k].truth.dv_i).norm() <= 1e-3 * nl.dv.norm() + 1e-8);
    CHECK(std::abs(nl.dtc - lin[k].dtc_s) < 1e-3 * std::abs(nl.dtc) + 1e-6);
  }
}

TEST_CASE("guided, each source's true dispersion misses the targets by minus its navigation error", "[physics]") {
  // The law drives the navigated radius, speed and radial speed onto the
  // target, so the truth's miss them by minus the navigation error's
  // projections (the identities of docs/model.md section 9, first order):
  //   dR . u = -e_R . u,  dV . w = -e_V . w,
  //   dV . u + (V / R) dR . h = -(e_V . u + (V / R) e_R . h),
  // u, w, h the radial, the velocity's and the downrange unit vectors at
  // injection (zero flight-path angle: w = h). The fixed frame's vertical
  // velocity alone is not targeted: the local vertical turns with the
  // downrange error, by V / R of it. The navigation error is the budget's
  // (Rk4Propagator's transition method at the guided nominal).
  const io::Config& cfg = guided_config();
  const double step_s = test::flight_step(0.05);
  const Dispersion d = guided_dispersion(cfg.mission(), &*cfg.guidance, cfg.instruments, step_s);
  const GuidedNominal& g = guided_flown(step_s);
  const std::vector<Sourced> srcs = sources(cfg.instruments);
  const Propagationd e = Rk4Propagatord{step_s}(g.mission, srcs);
  const Vector3d r = d.nominal.r_i, v = d.nominal.v_i, u = r.normalized(), w = v.normalized();
  const Vector3d h = (v - v.dot(u) * u).normalized();
  const double turn = v.norm() / r.norm();
  double untargeted = 0.0;
  for (std::size_t k = 0; k < srcs.size(); ++k) {
    const ErrorStated& x = d.sources[k].truth;
    const ErrorStated& n = e.errors[k];
    const double scale = n.dr_i.norm() + 1e3 * n.dv_i.norm();
    INFO("source " << k << " (" << info(srcs[k].coefficient).key << " axis " << srcs[k].axis << ")");
    CHECK(std::abs(x.dr_i.dot(u) + n.dr_i.dot(u)) <= 2e-3 * n.dr_i.norm() + 1e-6);
    CHECK(std::abs(x.dv_i.dot(w) + n.dv_i.dot(w)) <= 2e-3 * n.dv_i.norm() + 1e-9);
    // The radial speed, but for what the held steering of the last cycles
    // lets an accelerometer bias across the thrust add to the navigated
    // one: at most the bias times the time from the last solve of the
    // pitch to cutoff, under two cycles (2e-3 m/s for 1e-4 g).
    const double terminal = srcs[k].coefficient == Coefficient::bias ? srcs[k].value * 2 * cfg.guidance->cycle_s : 0.0;
    CHECK(std::abs(x.dv_i.dot(u) + turn * x.dr_i.dot(h) + n.dv_i.dot(u) + turn * n.dr_i.dot(h)) <=
          2e-3 * (n.dv_i.norm() + turn * n.dr_i.norm()) + terminal + 1e-9);
    untargeted = std::max(untargeted, std::abs(x.dr_i.dot(h) + n.dr_i.dot(h)) / (scale + 1e-30));
  }
  CHECK(untargeted > 0.01);  // downrange is not held: the guidance trades it for the targets
  double dtc = 0.0;
  for (const SourceDispersion& s : d.sources) dtc = std::max(dtc, std::abs(s.dtc_s));
  CHECK(dtc > 1e-3);  // the cutoff moves (an accelerometer's scale factor: 0.08 s)
}

namespace {
// The guided config's vehicle dispersions (the example): stage 1's
// thrust and Isp, stage 2's thrust, Isp and misalignments.
std::vector<VehicleDispersion> example_dispersions() {
  const double pct = 1e-2, deg = units::rad_per_deg;
  return {{0, VehicleTerm::thrust, 1.0 * pct},          {0, VehicleTerm::isp, 0.5 * pct},
          {1, VehicleTerm::thrust, 1.0 * pct},          {1, VehicleTerm::isp, 0.3 * pct},
          {1, VehicleTerm::pitch_misalignment, 0.1 * deg}, {1, VehicleTerm::yaw_misalignment, 0.1 * deg}};
}
// The central differences' step in sigmas: a hundredth. The response is
// not smooth at 0: stage 1's pitch program ends at its burnout, so a hotter
// stage 1 coasts its last instants pitching and a cooler one burns its
// extra instants without; the difference is second order but one-sided
// (|delta|), so a central difference keeps it, a fraction k of the first
// order: 3.7 % of stage 1's thrust row at k = 1, 0.5 % at 0.1.
constexpr double kSigma = 0.01;
Vehicled dispersed_by(const Vehicled& v, const VehicleDispersion& d, double k) {
  return dispersed_vehicle(v, {d}, {k});
}
}  // namespace

TEST_CASE("open loop, each vehicle dispersion's linear true dispersion is the nonlinear flight's", "[physics]") {
  // The guided nominal's commanded rates and cutoff flown as a program (no
  // law in the loop), its vehicle dispersed by one term at +1 and -1 sigma:
  // central differences of the library's truth flight (fly_truth, which
  // stops where the dispersed vehicle's timeline ends), against the linear
  // forcing of vehicle_dispersion.
  const double step_s = test::flight_step(0.05);
  const GuidedNominal& g = guided_flown(step_s);
  const std::vector<VehicleDispersion> vd = example_dispersions();
  const std::vector<SourceDispersion> lin = open_loop_vehicle_dispersions(g.mission, vd, step_s);
  REQUIRE(lin.size() == vd.size());
  for (std::size_t k = 0; k < vd.size(); ++k) {
    Missiond hi = g.mission, lo = g.mission;
    hi.vehicle = dispersed_by(g.mission.vehicle, vd[k], kSigma);
    lo.vehicle = dispersed_by(g.mission.vehicle, vd[k], -kSigma);
    const NavState<double> a = fly_truth(hi, step_s), b = fly_truth(lo, step_s);
    const Vector3d dr = (a.r_i - b.r_i) / (2 * kSigma), dv = (a.v_i - b.v_i) / (2 * kSigma);
    const double dtc = (injection_time_s(hi) - injection_time_s(lo)) / (2 * kSigma);
    INFO(vehicle_source_name(g.mission.vehicle, vd[k]) << ": nonlinear dR " << dr.transpose() << " dV "
                                                       << dv.transpose() << " dtc " << dtc << "; linear dR "
                                                       << lin[k].truth.dr_i.transpose() << " dV "
                                                       << lin[k].truth.dv_i.transpose() << " dtc " << lin[k].dtc_s);
    CHECK((dr - lin[k].truth.dr_i).norm() <= 1e-3 * dr.norm());
    CHECK((dv - lin[k].truth.dv_i).norm() <= 1e-3 * dv.norm());
    CHECK(std::abs(dtc - lin[k].dtc_s) <= 1e-3 * std::abs(dtc) + 1e-9);
  }
}

TEST_CASE("guided, each vehicle dispersion's linear true dispersion is the nonlinear guided flight's", "[physics]") {
  const io::Config& cfg = guided_config();
  const double step_s = test::flight_step(0.05);
  const std::vector<VehicleDispersion> vd = example_dispersions();
  const Dispersion d = guided_dispersion(cfg.mission(), &*cfg.guidance, InstrumentErrorsd{}, step_s, 1.0, vd);
  REQUIRE(d.vehicle.size() == vd.size());
  for (std::size_t k = 0; k < vd.size(); ++k) {
    const Vehicled hi = dispersed_by(cfg.mission().vehicle, vd[k], kSigma);
    const Vehicled lo = dispersed_by(cfg.mission().vehicle, vd[k], -kSigma);
    const GuidedFlight a = fly_guided(cfg.mission(), *cfg.guidance, InstrumentErrorsd{}, step_s, &hi);
    const GuidedFlight b = fly_guided(cfg.mission(), *cfg.guidance, InstrumentErrorsd{}, step_s, &lo);
    const Vector3d dr = (a.truth.r_i - b.truth.r_i) / (2 * kSigma), dv = (a.truth.v_i - b.truth.v_i) / (2 * kSigma);
    const double dtc = (a.cutoff_s - b.cutoff_s) / (2 * kSigma);
    const double dprop = (a.propellant_kg - b.propellant_kg) / (2 * kSigma);
    const SourceDispersion& l = d.vehicle[k];
    INFO(vehicle_source_name(cfg.mission().vehicle, vd[k]) << ": nonlinear dR " << dr.transpose() << " dV "
                                                           << dv.transpose() << " dtc " << dtc << " dprop " << dprop
                                                           << "; linear dR " << l.truth.dr_i.transpose() << " dV "
                                                           << l.truth.dv_i.transpose() << " dtc " << l.dtc_s
                                                           << " dprop " << l.dprop_kg);
    CHECK((dr - l.truth.dr_i).norm() <= 1e-3 * dr.norm());
    CHECK((dv - l.truth.dv_i).norm() <= 1e-3 * dv.norm());
    CHECK(std::abs(dtc - l.dtc_s) <= 1e-3 * std::abs(dtc) + 1e-9);
    // The propellant left: the flow's change less the cutoff's (1.3 % of
    // either for stage 2's thrust), so within 1e-3 of the cutoff's term.
    const Staged& last = cfg.mission().vehicle.stages.back();
    const double mdot_kg_s = last.flow_t_s() * 1e3;
    CHECK(std::abs(dprop - l.dprop_kg) <= 1e-3 * mdot_kg_s * std::abs(dtc) + 1e-6);
  }
}

TEST_CASE("guided, the vehicle's own dispersions are flown out of the targeted quantities", "[physics]") {
  // Ideal instruments: the navigated state is the true one, so the law
  // drives the truth onto the target. The targeted quantities (radius,
  // speed, radial speed: docs/model.md section 9's identities) of each
  // vehicle source against the same source flown open loop (the guided
  // nominal's rates and cutoff as a program, open_loop_vehicle_dispersions).
  const io::Config& cfg = guided_config();
  const Guidance& gd = *cfg.guidance;
  const double step_s = test::flight_step(0.05);
  const std::vector<VehicleDispersion> vd = example_dispersions();
  const GuidedNominal& g = guided_flown(step_s);
  const Dispersion d = guided_dispersion(g, gd, InstrumentErrorsd{}, step_s, 1.0, vd);
  const std::vector<SourceDispersion> open = open_loop_vehicle_dispersions(g.mission, vd, step_s);
  const Vector3d r = d.nominal.r_i, v = d.nominal.v_i, u = r.normalized(), w = v.normalized();
  const Vector3d h = (v - v.dot(u) * u).normalized(), n = u.cross(h);
  const double turn = v.norm() / r.norm();
  const auto targeted = [&](const SourceDispersion& s) {
    return Vector3d(s.truth.dr_i.dot(u), s.truth.dv_i.dot(w), s.truth.dv_i.dot(u) + turn * s.truth.dr_i.dot(h));
  };
  // What the law leaves of a pitch misalignment: the thrust's tilt sigma
  // times the velocity it adds from the last solve of the pitch a (the
  // last cycle t_s with more than a cycle to go) to cutoff, by the rocket
  // equation ve ln(m(t_s) / m(t_c)).
  const Staged& last = g.mission.vehicle.stages.back();
  const double ignition = g.cutoff_s - last.cutoff_s;
  double t_s = g.first_cycle_s;
  while (g.cutoff_s - (t_s + gd.cycle_s) > gd.cycle_s) t_s += gd.cycle_s;
  const double flow_t_s = last.flow_t_s();
  const double ve = last.thrust_tf * g.mission.constants.g0_m_s2 / flow_t_s;
  const double held = ve * std::log(last.mass_t(t_s - ignition) / last.mass_t(last.cutoff_s));
  for (std::size_t k = 0; k < vd.size(); ++k) {
    const Vector3d closed = targeted(d.vehicle[k]), free = targeted(open[k]);
    INFO(vehicle_source_name(g.mission.vehicle, vd[k]) << ": guided (radius, speed, radial speed) "
                                                       << closed.transpose() << ", open loop " << free.transpose()
                                                       << "; cross-track guided " << d.vehicle[k].truth.dr_i.dot(n)
                                                       << " m, open loop " << open[k].truth.dr_i.dot(n) << " m");
    switch (vd[k].term) {
      case VehicleTerm::thrust:
      case VehicleTerm::isp:  // the law senses the thrust: flown out to 1e-4 (the goal's 0.1 %: 5e-5 at most)
        for (int i = 0; i < 3; ++i) CHECK(std::abs(closed(i)) <= 1e-4 * std::abs(free(i)));
        break;
      case VehicleTerm::pitch_misalignment:  // the law cannot see a tilt: it steers it out up to its last cycle
        CHECK(std::abs(closed(0)) <= 1e-3 * std::abs(free(0)));
        CHECK(std::abs(closed(1)) <= 1e-3 * std::abs(free(1)));
        CHECK(std::abs(std::abs(closed(2)) - vd[k].sigma * held) <= 0.02 * vd[k].sigma * held);
        CHECK(std::abs(closed(2)) <= 0.02 * std::abs(free(2)));  // the bar (0.99 % here)
        break;
      case VehicleTerm::yaw_misalignment:  // out of the plane: nothing targeted moves, the plane is not steered
        CHECK(closed.norm() <= 1e-9 * std::abs(d.vehicle[k].truth.dr_i.dot(n)));
        CHECK(std::abs(d.vehicle[k].truth.dr_i.dot(n)) > 100.0);
        break;
    }
  }
}

TEST_CASE("guided validation: each source's linear true dispersion against the nonlinear guided flight at 1 x",
          "[physics]") {
  // guided_validation against the linear dispersion it scales: at 1 x the
  // instruments' rows within 1e-3 (the bar) but where the linear
  // model is zero; there the flight must move at second order only (100 x
  // from 10 x to 100 x). The vehicle's at 1 sigma within 5 % (their
  // second order at 1 sigma: 0.45 % to 2.4 %, the pitch misalignment's
  // largest because the law leaves little of its first order; the linear
  // terms themselves are checked at 0.01 sigma above).
  const io::Config& cfg = guided_config();
  const Guidance& gd = *cfg.guidance;
  const double step_s = test::flight_step(0.05);
  const GuidedNominal& g = guided_flown(step_s);
  const std::vector<double> scales{1, 10, 100};
  const std::vector<ValidationRow> rows =
      guided_validation(g, cfg.mission(), gd, cfg.instruments, cfg.vehicle_dispersions, step_s, scales);
  const std::size_t n = sources(cfg.instruments).size();
  REQUIRE(rows.size() == (n + cfg.vehicle_dispersions.size()) * scales.size());
  double largest = 0.0;
  for (const ValidationRow& r : rows) largest = std::max(largest, r.linear_dr_m / r.scale);
  std::size_t quadratic = 0;
  for (std::size_t i = 0; i < rows.size(); i += scales.size()) {
    const ValidationRow& one = rows[i];
    INFO((one.vehicle ? one.vehicle_name : std::string(info(one.source.coefficient).key)) << " axis "
         << one.source.axis << ": linear dR " << one.linear_dr_m << " m, nonlinear " << one.nonlinear_dr_m
         << " m, rel_diff " << one.rel_diff << "; at 10 x " << rows[i + 1].nonlinear_dr_m << ", 100 x "
         << rows[i + 2].nonlinear_dr_m);
    if (one.vehicle) {
      CHECK(one.rel_diff <= 0.05);
    } else if (one.linear_dr_m > 1e-6 * largest) {
      CHECK(one.rel_diff <= 1e-3);
    } else if (one.nonlinear_dr_m > 0.0) {  // the y bias: 1.6 mm at 1 x, no first order
      ++quadratic;
      CHECK(rows[i + 2].nonlinear_dr_m / rows[i + 1].nonlinear_dr_m == Approx(100.0).epsilon(0.05));
    } else {
      CHECK(one.nonlinear_dv_m_s == 0.0);  // a roll or yaw scale factor does nothing on this flight
    }
  }
  CHECK(quadratic == 1);
}

TEST_CASE("guided history: the true dispersion over time, open loop before the guidance, the table's row at cutoff",
          "[physics]") {
  // Before the first guided cycle the vehicle flies its program by its
  // computed attitude: a gyro's true change is minus its navigation error
  // (the unguided history's row, the same propagation: to the bit), an
  // accelerometer's nothing (the transition pass's quadrature against
  // RK4's: 1e-6 of the navigation error). At cutoff the row is the
  // dispersion table's (the same linearisation; its navigation error by
  // the transition method, the history's by direct RK4: 1e-9).
  const io::Config& cfg = guided_config();
  const Guidance& gd = *cfg.guidance;
  const double step_s = test::flight_step(0.05);
  const GuidedNominal& g = guided_flown(step_s);
  const std::vector<HistoryRow> truth = guided_history(g, gd, cfg.instruments, step_s, 10.0);
  const std::vector<HistoryRow> nav = history(g.mission, cfg.instruments, step_s, 10.0);
  REQUIRE(truth.size() == nav.size());
  std::size_t before = 0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    REQUIRE(truth[i].t_s == nav[i].t_s);
    if (truth[i].t_s > g.first_cycle_s) continue;
    ++before;
    INFO("t " << truth[i].t_s << " s, " << info(truth[i].coefficient).key);
    if (info(truth[i].coefficient).group == Group::gyro) {
      CHECK(truth[i].dv_m_s == nav[i].dv_m_s);
      CHECK(truth[i].dr_m == nav[i].dr_m);
    } else {
      CHECK(truth[i].dv_m_s.norm() <= 1e-6 * nav[i].dv_m_s.norm() + 1e-12);
      CHECK(truth[i].dr_m.norm() <= 1e-6 * nav[i].dr_m.norm() + 1e-12);
    }
  }
  CHECK(before >= 5 * 14);  // 0, 10, ..., 130 s for the five coefficients
  const Dispersion d = guided_dispersion(g, gd, cfg.instruments, step_s);
  const std::vector<BudgetRowd> rows = dispersion_rows(g.mission, cfg.instruments, d, Frame::local).rows;
  std::size_t at_cutoff = 0;
  for (const HistoryRow& h : truth) {
    if (h.t_s != g.cutoff_s) continue;
    const BudgetRowd& r = *std::find_if(rows.begin(), rows.end(), [&](const BudgetRowd& x) {
      return !x.total && x.term == h.coefficient;
    });
    ++at_cutoff;
    INFO(info(h.coefficient).key << ": history " << h.dv_m_s.transpose() << " " << h.dr_m.transpose()
                                 << ", dispersion " << r.dv_m_s.transpose() << " " << r.dr_m.transpose());
    CHECK((h.dv_m_s - r.dv_m_s).norm() <= 1e-9 * r.dv_m_s.norm() + 1e-12);
    CHECK((h.dr_m - r.dr_m).norm() <= 1e-9 * r.dr_m.norm() + 1e-12);
  }
  CHECK(at_cutoff == 5);
}

TEST_CASE("guided phases: each coefficient's phases add up to its true dispersion, before the guidance a gyro's "
          "are minus its navigation error's",
          "[physics]") {
  // Linearity: the phases' windowed forcings sum to the whole flight's, so
  // a coefficient's signed phase rows sum to its signed dispersion (the
  // sum of its sources' true changes at cutoff, guided_dispersion: the
  // same linearisation, another set of forcing columns). In stage 1 the
  // computer follows the program and the navigated flight is the nominal
  // for a gyro source: its phase rows there are minus the navigation
  // phases' (phase_breakdown), to the bit.
  const io::Config& cfg = guided_config();
  const Guidance& gd = *cfg.guidance;
  const double step_s = test::flight_step(0.05);
  const GuidedNominal& g = guided_flown(step_s);
  const PhaseBreakdown truth = guided_phases(g, gd, cfg.instruments, step_s);
  const PhaseBreakdown nav = phase_breakdown(g.mission, cfg.instruments, Rk4Propagatord{step_s});
  REQUIRE(truth.rows.size() == nav.rows.size());
  const Dispersion d = guided_dispersion(g, gd, cfg.instruments, step_s);
  const Matrix3d L = local_frame(d.nominal.r_i, d.nominal.v_i);
  const std::vector<Sourced> srcs = sources(cfg.instruments);
  std::size_t checked = 0;
  for (Coefficient c : all_coefficients()) {
    if (!cfg.instruments.configured(c)) continue;
    Vector3d dr = Vector3d::Zero(), dv = Vector3d::Zero(), pr = Vector3d::Zero(), pv = Vector3d::Zero();
    for (std::size_t k = 0; k < srcs.size(); ++k)
      if (srcs[k].coefficient == c) dr += L * d.sources[k].truth.dr_i, dv += L * d.sources[k].truth.dv_i;
    for (std::size_t i = 0; i < truth.rows.size(); ++i) {
      const PhaseRow& row = truth.rows[i];
      if (row.coefficient != c) continue;
      pr += row.dr_m;
      pv += row.dv_m_s;
      INFO(info(c).key << " " << row.phase);
      if (info(c).group == Group::gyro && row.phase.rfind("1 ", 0) == 0) {
        CHECK(row.dv_m_s == -nav.rows[i].dv_m_s);
        CHECK(row.dr_m == -nav.rows[i].dr_m);
      }
    }
    INFO(info(c).key << ": phases " << pv.transpose() << " " << pr.transpose() << ", dispersion " << dv.transpose()
                     << " " << dr.transpose());
    CHECK((pv - dv).norm() <= 1e-9 * dv.norm() + 1e-12);
    CHECK((pr - dr).norm() <= 1e-9 * dr.norm() + 1e-9);
    ++checked;
  }
  CHECK(checked == 5);
}

TEST_CASE("guided requirements: allocations on the true dispersion meet the tolerances beside the vehicle's",
          "[physics]") {
  // The inverse problem on the orbit reached: each allocation is flown
  // again through the guided linear dispersion (instruments at the
  // allocated values, the vehicle's dispersions as configured) and its
  // all,total, the vehicle's share included, must meet the tolerances
  // with the tightest exactly. A wrong share for the vehicle (none, or
  // subtracted in sigma rather than in variance) fails this.
  const io::Config& cfg = guided_config();
  const Guidance& gd = *cfg.guidance;
  const double step_s = test::flight_step(0.05);
  const GuidedNominal& g = guided_flown(step_s);
  const auto rows_at = [&](const InstrumentErrorsd& e) {
    return dispersion_rows(g.mission, e, guided_dispersion(g, gd, e, step_s, 1.0, cfg.vehicle_dispersions),
                           Frame::local, &g.mission.vehicle, cfg.vehicle_dispersions)
        .rows;
  };
  // dVh is targeted (the navigation error's 3.8 m/s), dRh is not (13.4 km,
  // nearly all the vehicle's): both bind for some coefficient.
  const std::vector<Tolerance> tol{{1, 3.0}, {3, 800.0}, {4, 14.0e3}};
  const std::vector<BudgetRowd> rows = rows_at(cfg.instruments);
  const Requirements req = requirements(cfg.instruments, rows, tol);
  REQUIRE(req.rows.size() == 5);
  const auto allocation = [&](auto value) {
    return test::scaled(cfg.instruments, [&](Coefficient c) {
      for (const RequirementRow& r : req.rows)
        if (r.coefficient == c) return std::isfinite(value(r)) ? value(r) / r.configured : 1.0;
      return 0.0;
    });
  };
  std::size_t which = 99;
  CHECK(test::worst_use(rows_at(allocation([](const RequirementRow& r) { return r.balanced; })).back(), tol) ==
        Approx(1.0).epsilon(1e-9));
  for (const RequirementRow& r : req.rows) {
    INFO(info(r.coefficient).name << " alone_max " << r.alone_max << " binding " << columns()[r.binding].name);
    if (!std::isfinite(r.alone_max)) {  // moves no tolerated column (e1 on x: out of the plane alone)
      const BudgetRowd& row = *std::find_if(rows.begin(), rows.end(), [&](const BudgetRowd& x) {
        return !x.total && x.group != Group::vehicle && x.term == r.coefficient;
      });
      CHECK(test::worst_use(row, tol) == 0.0);
      continue;
    }
    const InstrumentErrorsd alone = allocation([&](const RequirementRow& x) {
      return x.coefficient == r.coefficient ? x.alone_max : 0.0;
    });
    CHECK(test::worst_use(rows_at(alone).back(), tol, &which) == Approx(1.0).epsilon(1e-9));
    CHECK(which == r.binding);
  }
  const InstrumentErrorsd spec = test::scaled(cfg.instruments, [&](Coefficient) { return req.spec_scale; });
  CHECK(test::worst_use(rows_at(spec).back(), tol, &which) == Approx(1.0).epsilon(1e-9));
  CHECK(which == req.spec_binding);
  // The vehicle alone past a tolerance leaves the instruments nothing.
  const std::vector<Tolerance> tight{{4, 10.0e3}};
  try {
    requirements(cfg.instruments, rows, tight);
    FAIL("a tolerance below the vehicle's own dispersion was accepted");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()).find("dRh_km") != std::string::npos);
  }
}

namespace {
// Column by column |rms / linear - 1| <= tol, but for the memo's dH and E
// (a row's E is the memo's formula at the row's RSS components, not an RMS
// of the samples' E: they differ by construction) and for the columns in
// `skip`; a column whose linear value is below 1e-6 of its kind's largest
// (the quadrature's noise on a model zero) holds the rms below that too.
void check_ratios(const BudgetRowd& rms, const BudgetRowd& linear, double tol, const std::string& what,
                  std::initializer_list<const char*> skip = {}) {
  const double dv = linear.dv_m_s.cwiseAbs().maxCoeff(), dr = linear.dr_m.cwiseAbs().maxCoeff();
  for (std::size_t c = 0; c < column_count; ++c) {
    const std::string name = columns()[c].name;
    if (name == "dH_km" || name == "E" || std::find(skip.begin(), skip.end(), name) != skip.end()) continue;
    const double m = column_value(rms, c), l = column_value(linear, c);
    // dimensionless (de, dplane): dR's floor over 1e7 m, the Earth's radius in round numbers
    const double floor = 1e-6 * (name[1] == 'V' ? dv : name[1] == 'R' || name == "da_km" ? dr : dr / 1e7);
    INFO(what << " " << name << ": Monte Carlo " << m << ", linear " << l << ", ratio " << m / l);
    if (std::abs(l) > floor) CHECK(std::abs(m / l - 1.0) <= tol);
    else CHECK(m <= floor);
  }
}
}  // namespace

TEST_CASE("the guided Monte Carlo's true and navigation errors against the dispersion and the budget", "[statistics]") {
  // Everything in the loop (guided_monte_carlo: the computer's equations,
  // the law every cycle from the navigated state, the dispersed vehicle):
  // the sample RMS of the true error at cutoff against the linear
  // dispersion's totals (the law linearised in the loop), of the
  // navigation error against the budget's, per column; the whole package
  // and each group alone (gyro, accelerometer, vehicle), N = 2000 each at
  // the seed 1 (the sampling spread 1/sqrt(2N) = 1.6 %; bar 5 %, the
  // issue's). Under the sanitizers N = 4 and a factor of 3.
  const io::Config& cfg = guided_config();
  const Guidance& gd = *cfg.guidance;
  const double step_s = test::flight_step(0.05);
  const std::size_t n = test::sanitized ? 4 : 2000;
  const double tol = test::sanitized ? 2.0 : 0.05;
  const GuidedNominal& g = guided_flown(step_s);
  const std::vector<VehicleDispersion>& vd = cfg.vehicle_dispersions;
  const Dispersion d = guided_dispersion(g, gd, cfg.instruments, step_s, 1.0, vd);
  const DispersionRows dr = dispersion_rows(g.mission, cfg.instruments, d, Frame::local, &g.mission.vehicle, vd);
  const std::vector<BudgetRowd> nav = budget(g.mission, cfg.instruments, Rk4Propagatord{step_s});
  const auto total_row = [](const std::vector<BudgetRowd>& rows, Group group) {
    return std::size_t(std::find_if(rows.begin(), rows.end(),
                                    [&](const BudgetRowd& r) { return r.total && r.group == group; }) -
                       rows.begin());
  };
  // The config's package reduced to one group (all: the whole of it).
  const auto only = [&](Group group) {
    if (group == Group::all) return cfg.instruments;
    InstrumentErrorsd p;
    for (Coefficient c : all_coefficients())
      if (info(c).group == group) {
        p[c] = cfg.instruments[c];
        p.matrix(c) = cfg.instruments.matrix(c);
      }
    return p;
  };
  for (const Group group : {Group::all, Group::gyro, Group::accelerometer, Group::vehicle}) {
    const bool vehicle = group == Group::all || group == Group::vehicle;
    const GuidedMonteCarlo mc = guided_monte_carlo(g, cfg.mission(), gd, only(group),
                                                   vehicle ? vd : std::vector<VehicleDispersion>{}, 1, 0, n, step_s);
    const std::size_t row = total_row(dr.rows, group);
    REQUIRE(row < dr.rows.size());
    CHECK(mc.out_of_propellant == 0);  // a 1-sigma propellant of 35 kg against an 856 kg margin
    if (group != Group::vehicle) {
      check_ratios(mc.truth_rms, dr.rows[row], tol, std::string("true ") + group_name(group));
    } else {
      // The vehicle alone: the law flies it out of the targeted radius and
      // speed, and so of da and de, to first order (dRv 1.15 m, dVh 4.5e-4
      // m/s linear: the pitch misalignment's terminal leftover); the
      // samples show their second order instead, at most 2 % of the open
      // loop's (the bar). The fixed frame's radius is the local
      // vertical's curvature over the downrange error s, -s^2 / 2R, whose
      // RMS for a normal s is sqrt(3) sigma_s^2 / 2R (23.6 m here).
      check_ratios(mc.truth_rms, dr.rows[row], tol, "true vehicle", {"dVh_m_s", "dRv_km", "da_km", "de"});
      Dispersion open;
      open.nominal = d.nominal;
      open.vehicle = open_loop_vehicle_dispersions(g.mission, vd, step_s);
      const BudgetRowd ol =
          dispersion_rows(g.mission, InstrumentErrorsd{}, open, Frame::local, &g.mission.vehicle, vd).rows.back();
      INFO("vehicle: Monte Carlo dRv " << mc.truth_rms.dr_m(0) << " m, dVh " << mc.truth_rms.dv_m_s(1) << " m/s, da "
                                       << mc.truth_rms.da_m << " m, de " << mc.truth_rms.de << "; open loop "
                                       << ol.dr_m(0) << ", " << ol.dv_m_s(1) << ", " << ol.da_m << ", " << ol.de);
      CHECK(mc.truth_rms.dr_m(0) <= 0.02 * ol.dr_m(0));
      CHECK(mc.truth_rms.dv_m_s(1) <= 0.02 * ol.dv_m_s(1));
      CHECK(mc.truth_rms.da_m <= 0.02 * ol.da_m);
      CHECK(mc.truth_rms.de <= 0.02 * ol.de);
      const double s_m = mc.truth_rms.dr_m(1), r_m = d.nominal.r_i.norm();
      // Twice the bar: a fourth moment's sampling spread at N = 2000 is
      // sqrt(96 / 9 / N) = 7.3 %, so its square root's 3.7 %.
      CHECK(std::abs(mc.truth_rms.dr_m(0) / (std::sqrt(3.0) * s_m * s_m / (2 * r_m)) - 1.0) <= 2 * tol);
    }
    CHECK(std::abs(mc.dtc_rms_s / dr.dtc_s[row] - 1.0) <= tol);
    if (group == Group::vehicle) {
      CHECK(mc.navigation_rms.dr_m.norm() == 0.0);  // ideal instruments: the computer is the truth, bit for bit
    } else {
      REQUIRE(total_row(nav, group) < nav.size());
      check_ratios(mc.navigation_rms, nav[total_row(nav, group)], tol, std::string("navigation ") + group_name(group));
    }
  }
}
