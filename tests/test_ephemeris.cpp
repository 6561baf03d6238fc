// Other tools' files (io/ephemeris.hpp, io/stk.hpp): every real file in
// tests/data/ read or refused by name, the format recognised from the
// content, the attitude rules, byte-order marks and CRLF, and the sampling
// study: how coarse an ephemeris may be before its derived specific force
// is refused.

#include "strapdown/io/ephemeris.hpp"
#include "strapdown/analysis/covariance.hpp"
#include "strapdown/propagation/nonlinear_flight.hpp"
#include "support.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <string>
#include <vector>

using namespace strapdown;

namespace {

std::string data_file(const std::string& name) { return test::source_path("tests/data/" + name); }

/// One classical RK4 step of R'' = g(R), written here: the nonlinear
/// equations the tests below compare the library against.
void orbit_step(Vector3d& r, Vector3d& v, double h, GravityModel model) {
  const Constantsd k;
  const auto acc = [&](const Vector3d& x) { return gravity(model, k, x).g_i; };
  const Vector3d k1v = acc(r), k1r = v;
  const Vector3d k2v = acc(r + h / 2 * k1r), k2r = v + h / 2 * k1v;
  const Vector3d k3v = acc(r + h / 2 * k2r), k3r = v + h / 2 * k2v;
  const Vector3d k4v = acc(r + h * k3r), k4r = v + h * k3v;
  r += h / 6 * (k1r + 2 * k2r + 2 * k3r + k4r);
  v += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
}

std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = (test::scratch_dir() / ("ephemeris_" + name)).string();
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

/// `text` with its first `from` replaced by `to` (which must be there).
std::string edited(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  REQUIRE(at != std::string::npos);
  return text.replace(at, from.size(), to);
}

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

/// A config flying `ephemeris` with `attitude` (a YAML value).
io::Config config_for(const std::string& ephemeris, const std::string& attitude, const std::string& extra = "") {
  return test::parse_config("trajectory:\n  ephemeris: " + ephemeris + "\n  attitude: " + attitude +
                                "\n  gravity: j2\n" + extra +
                                "instruments:\n  accelerometer: {bias_g: [1.0e-4, 1.0e-4, 1.0e-4]}\n",
                            "/tmp/c.yaml");
}

}  // namespace

TEST_CASE("every file of tests/data is read, or refused naming the cause", "[io]") {
  // What each file is: tests/data/PROVENANCE.md. Read: parsed whole, with
  // the sample count of the file. Refused: the message names the key and
  // value (and line).
  struct Read {
    const char* file;
    bool ephemeris;
    std::size_t samples;
  };
  for (const Read& r : std::vector<Read>{{"gmat_CCSDSEphemFile.oem", true, 246},   // OEM 1.0, CENTER_NAME Earth
                                         {"bradsease_LEO_10s.oem", true, 361},     // ICRF, CENTER_NAME Earth
                                         {"orekit_OEMExample5.txt", true, 49},     // GCRF (refused when flown: too coarse)
                                         {"orekit_stk_02674_p.e", true, 11},       // STK EphemerisTimePos
                                         {"gmat_CCSDS_BasicQuatFile.aem", false, 0},
                                         {"gmat_CCSDS_BasicEulerFile.aem", false, 0},
                                         {"orekit_AEMExample04.txt", false, 13},   // QUATERNION/DERIVATIVE
                                         {"orekit_AEMExample05.txt", false, 1}}) { // EULER_ANGLE/RATE 312, Mars centre
    INFO(r.file);
    if (r.ephemeris) {
      const io::EphemerisFile e = io::read_ephemeris_file(data_file(r.file));
      CHECK(e.orbit.epochs.size() == r.samples);
    } else {
      const io::AttitudeEphemeris a = io::read_attitude_file(data_file(r.file));
      CHECK(!a.epochs.empty());
      if (r.samples) CHECK(a.epochs.size() == r.samples);
      CHECK(a.frame == "EME2000");
    }
  }
  // Rates given by the file are kept: QUATERNION/DERIVATIVE and EULER_ANGLE/RATE.
  CHECK(io::read_attitude_file(data_file("orekit_AEMExample04.txt")).w_b[0]);
  CHECK(io::read_attitude_file(data_file("orekit_AEMExample05.txt")).w_b[0]);
  CHECK_THROWS_WITH(io::read_ephemeris_file(data_file("orekit_OEMExample2.txt")),
                    Catch::Contains("orekit_OEMExample2.txt:11:13: unsupported REF_FRAME 'TOD': a frame of date"));
  CHECK_THROWS_WITH(io::read_attitude_file(data_file("orekit_AEMExample12.txt")),
                    Catch::Contains("orekit_AEMExample12.txt:9:24: neither REF_FRAME_A ('ITRF-93') nor REF_FRAME_B "
                                    "('SC_BODY_1') is an inertial frame"));
  CHECK_THROWS_WITH(io::read_attitude_file(data_file("orekit_AEMExample12.txt")), Catch::Contains("Earth-fixed"));
  // A file in the other role is named for what it is.
  CHECK_THROWS_WITH(io::read_ephemeris_file(data_file("gmat_CCSDS_BasicQuatFile.aem")),
                    Catch::Contains("is a CCSDS AEM (an attitude file); an ephemeris is"));
  CHECK_THROWS_WITH(io::read_attitude_file(data_file("orekit_stk_02674_p.e")),
                    Catch::Contains("is an STK ephemeris (.e); an attitude file is"));
}

TEST_CASE("a byte-order mark and CRLF line ends, as Windows tools write them, read as the plain file", "[io]") {
  const std::string plain = read_bytes(data_file("gmat_CCSDS_BasicQuatFile.aem"));
  std::string crlf;
  for (char c : plain) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  const io::AttitudeEphemeris a = io::read_attitude_file(data_file("gmat_CCSDS_BasicQuatFile.aem"));
  const io::AttitudeEphemeris b = io::read_attitude_file(write_temp("bom.aem", "\xEF\xBB\xBF" + crlf));
  REQUIRE(a.q_ib.size() == b.q_ib.size());
  for (std::size_t i = 0; i < a.q_ib.size(); ++i) CHECK(a.q_ib[i].coeffs() == b.q_ib[i].coeffs());
  CHECK(a.lines == b.lines);
}

TEST_CASE("CCSDS values the standard allows: OEM 1.0 and 3.0, CENTER_NAME in any case, J2000", "[io]") {
  std::string oem = read_bytes(data_file("bradsease_LEO_10s.oem"));
  for (const char* version : {"1.0", "3.0"}) {
    std::string v = oem;
    v.replace(v.find("2.0"), 3, version);
    CHECK(io::parse_oem(v, "v.oem").epochs.size() == 361);
  }
  const std::string frame = "REF_FRAME            = ICRF";
  CHECK(io::parse_oem(edited(oem, frame, "REF_FRAME            = J2000"), "j.oem").frame == "EME2000");
  CHECK_THROWS_WITH(io::parse_oem(edited(oem, "CENTER_NAME          = Earth", "CENTER_NAME          = MARS"), "m.oem"),
                    Catch::Contains("m.oem:11:24: unsupported CENTER_NAME 'MARS' (supported: EARTH, in any case)"));
  CHECK_THROWS_WITH(io::parse_oem(edited(oem, frame, "REF_FRAME            = ITRF2014"), "i.oem"),
                    Catch::Contains("i.oem:12:24: unsupported REF_FRAME 'ITRF2014': an Earth-fixed (rotating) frame"));
}

TEST_CASE("STK .e and .a: units, frames, segment boundaries, and STK's attitude convention", "[io]") {
  // Written here from the vendor's documented layout: a km ephemeris with
  // a boundary (a velocity jump at a repeated time) and an attitude of a
  // +90 deg turn about z in each of STK's three forms. STK's attitude is
  // the transformation from the reference axes to the body: X_body =
  // R(q)^T X_ref, so the reference x axis is body -y.
  const std::string e =
      "stk.v.11.0\n# a comment\nBEGIN Ephemeris\nNumberOfEphemerisPoints 4\nScenarioEpoch 1 Jun 2020 12:00:00.000\n"
      "DistanceUnit Kilometers\nCentralBody Earth\nCoordinateSystem J2000\nBEGIN SegmentBoundaryTimes\n 0\n 10\n 20\n"
      "END SegmentBoundaryTimes\nEphemerisTimePosVel\n0 7000 0 0 0 7.5 0\n10 7000 75 0 0 7.5 0\n10 7000 75 0 0 7.6 0\n"
      "20 7000 151 0 0 7.6 0\nEND Ephemeris\n";
  const io::OrbitEphemeris o = io::parse_stk_ephemeris(e, "a.e");
  REQUIRE(o.epochs.size() == 4);
  CHECK(o.r_m[1] == Vector3d(7000e3, 75e3, 0));
  CHECK(o.v_m_s[2] == Vector3d(0, 7600, 0));
  CHECK(io::seconds_between(io::Epoch{io::detail::days_from_civil(2020, 6, 1), 43200.0}, o.epochs[3]) == 20.0);
  CHECK_THROWS_WITH(io::parse_stk_ephemeris(edited(e, "10 7000 75 0 0 7.6 0\n", ""), "b.e"),
                    Catch::Contains("b.e:11:1: the segment boundary at 10 s has 1 data lines"));
  CHECK_THROWS_WITH(io::parse_stk_ephemeris(edited(e, "CoordinateSystem J2000", "CoordinateSystem Fixed"), "f.e"),
                    Catch::Contains("f.e:8:18: unsupported CoordinateSystem 'Fixed'"));
  CHECK_THROWS_WITH(io::parse_stk_ephemeris(edited(e, "EphemerisTimePosVel", "EphemerisLLATimePos"), "l.e"),
                    Catch::Contains("unsupported data format 'EphemerisLLATimePos' (supported: EphemerisTimePos, "));
  CHECK_THROWS_WITH(io::parse_stk_ephemeris(edited(e, "DistanceUnit Kilometers", "DistanceUnit Miles"), "u.e"),
                    Catch::Contains("u.e:6:14: unsupported DistanceUnit 'Miles' (supported: Meters, Kilometers)"));

  const std::string head = "stk.v.11.0\nBEGIN Attitude\nScenarioEpoch 1 Jun 2020 12:00:00.000\nCentralBody Earth\nCoordinateAxes J2000\n";
  const std::string s = "0.7071067811865476";
  for (const std::string& body : {"AttitudeTimeQuaternions\n0 0 0 " + s + " " + s + "\n10 0 0 " + s + " " + s + "\n",
                                  "AttitudeTimeQuatScalarFirst\n0 " + s + " 0 0 " + s + "\n10 " + s + " 0 0 " + s + "\n",
                                  std::string("Sequence 321\nAttitudeTimeEulerAngles\n0 90 0 0\n10 90 0 0\n")}) {
    INFO(body);
    const io::AttitudeEphemeris a = io::parse_stk_attitude(head + body + "END Attitude\n", "a.a");
    REQUIRE(a.q_ib.size() == 2);
    CHECK((a.q_ib[0].conjugate() * Vector3d::UnitX() - Vector3d(0, -1, 0)).norm() < 1e-12);
  }
}

TEST_CASE("an ephemeris with an attitude rule: the velocity frame, or a constant attitude", "[io]") {
  const io::Config v = config_for(data_file("bradsease_LEO_10s.oem"), "velocity");
  REQUIRE(v.trajectory());
  for (const TrajectorySampled& s : v.trajectory()->samples()) {
    const Matrix3d C = s.q_ib.toRotationMatrix();
    CHECK((C.col(0) - s.v_i.normalized()).norm() < 1e-12);
    CHECK((C.col(1) - s.r_i.cross(s.v_i).normalized()).norm() < 1e-12);
  }
  const io::Config c = config_for(data_file("bradsease_LEO_10s.oem"), "{constant: [0.5, 0.5, 0.5, 0.5]}");
  CHECK((c.trajectory()->samples()[7].q_ib.coeffs() - Eigen::Quaterniond(0.5, 0.5, 0.5, 0.5).coeffs()).norm() < 1e-15);
  CHECK(c.trajectory()->samples()[7].w_b.norm() < 1e-12);  // a constant attitude does not turn
  CHECK_THROWS_WITH(config_for(data_file("bradsease_LEO_10s.oem"), "{constant: [1, 1, 0, 0]}"),
                    Catch::Contains("'trajectory.attitude.constant' has norm 1.4142135623730951, not 1"));
  CHECK_THROWS_WITH(test::parse_config("trajectory: {ephemeris: " + data_file("bradsease_LEO_10s.oem") + "}\n", "/tmp/c.yaml"),
                    Catch::Contains("'trajectory.ephemeris' needs 'trajectory.attitude'"));
}

TEST_CASE("a coarse ephemeris is refused by the force threshold, naming the spacing and the estimate", "[io]") {
  // Orekit's OEMExample5: an ISS orbit every 30 minutes. Never flown
  // silently: the derived specific force is uncertain by metres per
  // second squared.
  try {
    config_for(data_file("orekit_OEMExample5.txt"), "velocity");
    FAIL("accepted");
  } catch (const ConfigError& e) {
    INFO(e.what());
    CHECK(e.file == "/tmp/c.yaml");
    CHECK(std::string(e.what()).find("samples up to 1.8e+03 s apart") != std::string::npos);
    CHECK(std::string(e.what()).find("more than trajectory.max_force_error_m_s2 = 1e-05 m/s^2") != std::string::npos);
  }
  // The 10 s file passes: its estimate is far below the threshold.
  const io::Config ok = config_for(data_file("bradsease_LEO_10s.oem"), "velocity");
  REQUIRE(ok.trajectory_estimate);
  INFO("10 s LEO: force estimate " << ok.trajectory_estimate->force_m_s2 << " m/s^2");
  CHECK(ok.trajectory_estimate->force_m_s2 < 1e-7);
  CHECK(ok.trajectory_estimate->spacing_s == 10.0);
}

namespace {
/// An ISS-like orbit under J2 (a = 6778 km, e = 0.0008, i = 51.6 deg) by
/// RK4 at 1 s, integrated here (not by the library), sampled every
/// `every_s` for `span_s`, in the velocity frame; f and w left to derive.
std::vector<TrajectorySampled> j2_orbit(double every_s, double span_s) {
  const Constantsd k;
  const double a = 6778e3, e = 0.0008, inc = 51.6 * units::rad_per_deg;
  const double rp = a * (1 - e), vp = std::sqrt(k.mu_m3_s2 * (1 + e) / rp);
  Vector3d r(rp, 0, 0), v(0, vp * std::cos(inc), vp * std::sin(inc));
  const GravityModel model = GravityModel::j2;
  std::vector<TrajectorySampled> out;
  const double h = 1.0;
  const long every = std::lround(every_s / h);
  for (long n = 0; n * h <= span_s + 1e-9; ++n) {
    if (n % every == 0) {
      TrajectorySampled s;
      s.t_s = n * h, s.r_i = r, s.v_i = v;
      Matrix3d C;
      C.col(0) = v.normalized();
      C.col(1) = r.cross(v).normalized();
      C.col(2) = C.col(0).cross(C.col(1));
      s.q_ib = Eigen::Quaterniond(C);
      out.push_back(s);
    }
    orbit_step(r, v, h, model);
  }
  return out;
}
}  // namespace

TEST_CASE("sampling study: a J2 orbit every 10, 60 and 240 s gives one budget, or the coarse one is refused", "[physics]") {
  // Budgets within 1 % of each other, or the coarse one refused
  // by trajectory.max_force_error_m_s2 (its default). The reference is the
  // 10 s sampling; a day of orbit, the memo's gyro and accelerometer terms.
  const double span_s = test::sanitized ? 6000 : 86400;
  InstrumentErrorsd ins;
  ins[Coefficient::drift] << 0.1, 0.1, 0.1;
  ins[Coefficient::gyro_scale_factor] << 5e-4, 5e-4, 5e-4;
  ins[Coefficient::bias] << 1e-4, 1e-4, 1e-4;
  ins[Coefficient::accel_scale_factor] << 5e-4, 5e-4, 5e-4;
  ins = test::in_si(ins);  // given in deg/h and g
  const Constantsd k;
  std::vector<BudgetRowd> reference;
  for (double every : {10.0, 60.0, 240.0}) {
    const SampledTrajectoryd tr = SampledTrajectoryd::derived(j2_orbit(every, span_s), k, GravityModel::j2);
    const InterpolationEstimate<double> est = interpolation_estimate(tr.samples());
    const bool refused = est.force_m_s2 > default_max_force_error_m_s2;
    const std::vector<BudgetRowd> rows = budget(tr, ins, 1.0);
    if (reference.empty()) reference = rows;
    const double d = test::budget_difference(rows, reference);
    INFO("every " << every << " s: force estimate " << est.force_m_s2 << " m/s^2, position " << est.position_m
                  << " m; budget against 10 s " << d << (refused ? " (refused)" : " (flown)"));
    if (every <= 60.0) CHECK_FALSE(refused);  // measured: 4.3e-10 and 3.3e-6 m/s^2 (a day)
    if (!refused) CHECK(d < 0.01);           // measured: 60 s against 10 s 4.5e-4
    if (every == 240.0) CHECK(refused);      // measured: 3.2e-3 m/s^2; flown, it would be 12 % off
  }
}

namespace {
/// RK4 of R'' = g(R) (point mass) from (r, v) over `span_s` at 1 s: the
/// nonlinear equations, integrated here.
void coast(Vector3d& r, Vector3d& v, double span_s, std::vector<std::pair<Vector3d, Vector3d>>* every10 = nullptr) {
  const GravityModel model = GravityModel::point_mass;
  const double h = 1.0;
  for (long n = 0; n < std::lround(span_s / h); ++n) {
    if (every10 && n % 10 == 0) every10->push_back({r, v});
    orbit_step(r, v, h, model);
  }
  if (every10) every10->push_back({r, v});
}

/// An STK-like ephemeris (metres, EphemerisTimePosVel, one
/// SegmentBoundaryTimes entry) of a circular 500 km coast with a 50 m/s
/// prograde burn at 1000 s, 3000 s in all, every 10 s.
std::string burn_ephemeris(Vector3d& r_burn, Vector3d& dv_burn) {
  const Constantsd k;
  Vector3d r(6878e3, 0, 0), v(0, std::sqrt(k.mu_m3_s2 / 6878e3) * std::cos(0.5), std::sqrt(k.mu_m3_s2 / 6878e3) * std::sin(0.5));
  std::vector<std::pair<Vector3d, Vector3d>> first, second;
  coast(r, v, 1000, &first);
  r_burn = r;
  dv_burn = 50.0 * v.normalized();
  v += dv_burn;
  coast(r, v, 2000, &second);
  std::string e = "stk.v.11.0\nBEGIN Ephemeris\nScenarioEpoch 1 Jun 2020 12:00:00.000\nCentralBody Earth\n"
                  "CoordinateSystem ICRF\nBEGIN SegmentBoundaryTimes\n 1000\nEND SegmentBoundaryTimes\nEphemerisTimePosVel\n";
  const auto line = [&](double t, const std::pair<Vector3d, Vector3d>& s) {
    e += io::format_number(t);
    for (int c = 0; c < 3; ++c) e += " " + io::format_number(s.first(c));
    for (int c = 0; c < 3; ++c) e += " " + io::format_number(s.second(c));
    e += "\n";
  };
  for (std::size_t i = 0; i < first.size(); ++i) line(10.0 * double(i), first[i]);
  for (std::size_t i = 0; i < second.size(); ++i) line(1000 + 10.0 * double(i), second[i]);
  return e + "END Ephemeris\n";
}
}  // namespace

TEST_CASE("an impulsive burn: the instruments sense it, and the error after it follows the orbit's dynamics", "[physics]") {
  // A coast, a 50 m/s burn at a segment boundary, a coast; the
  // velocity-frame attitude (body x along V). Expected values: right after
  // the burn an accelerometer scale factor s on x gives dV = s dV_burn
  // (the jump condition, docs/model.md section 5); from there to the end
  // the error is what the nonlinear point-mass equations give when
  // started from the nominal's state plus that dV (integrated here by RK4,
  // differenced; bar 1e-3 relative).
  Vector3d r_burn, dv_burn;
  const io::OrbitEphemeris o = io::parse_stk_ephemeris(burn_ephemeris(r_burn, dv_burn), "burn.e");
  const io::MergedEphemeris m = io::merge_ephemerides(o, "burn.e", io::rule_attitude(o, "burn.e", std::nullopt), "velocity");
  const SampledTrajectoryd tr = SampledTrajectoryd::derived(m.file.samples, {}, GravityModel::point_mass, std::nan(""), m.dvdt);
  REQUIRE(tr.impulses().size() == 1);
  CHECK((tr.impulses()[0].C_ib * tr.impulses()[0].dv_b - dv_burn).norm() < 1e-9);
  const double s = 5e-4;
  const std::vector<Sourced> src = {test::source(Coefficient::accel_scale_factor, 0, s)};
  Vector3d dv_after = Vector3d::Zero();
  bool seen = false;
  const Propagationd p = propagate(tr, src, 1.0, [&](const Eigen::VectorXd& x, double t) {
    if (!seen && t > 1000.0) dv_after = layout::error_state(x.data(), source_lanes(tr, src), 0).dv_i, seen = true;
  });
  // One 1 s step after the burn: dV has moved by G dR dt, about 1e-6 of it.
  INFO("dV just after the burn " << dv_after.transpose() << " against s dV_burn " << (s * dv_burn).transpose());
  CHECK((dv_after - s * dv_burn).norm() < 1e-5 * (s * dv_burn).norm());
  // After: the nonlinear equations from the nominal state plus s dV_burn,
  // minus the nominal, by RK4 at 1 s; both started just after the burn.
  Vector3d r0 = r_burn, v0 = tr.samples()[101].v_i, r1 = r_burn, v1 = v0 + s * dv_burn;
  REQUIRE(tr.samples()[101].t_s == 1000.0);
  coast(r0, v0, 2000);
  coast(r1, v1, 2000);
  const Vector3d dr = r1 - r0, dv = v1 - v0;
  INFO("linear dR " << p.errors[0].dr_i.transpose() << " against " << dr.transpose() << "; dV " << p.errors[0].dv_i.transpose()
                    << " against " << dv.transpose());
  CHECK((p.errors[0].dr_i - dr).norm() < 1e-3 * dr.norm());
  CHECK((p.errors[0].dv_i - dv).norm() < 1e-3 * dv.norm());
  // Without the jump the coast's derived force (about 1e-9 m/s^2) is all a
  // scale factor sees: the error would be a million times smaller.
  CHECK(dr.norm() > 50);

  // A gyro's force term integrates the impulse: e1 (1 deg/h/g on y, of the
  // thrust-axis force) turns theta_y by e1 dv_x / g0, and the impulse,
  // sensed while theta grows, gives dV = C (theta / 2 x dv_b).
  // The burn is along body x, so x is its thrust axis: the drift is loaded
  // along x (g_sensitive_axis), not along the y gyro's own axis.
  const std::vector<Sourced> gyro = {test::source(Coefficient::g_drift, 1, 1.0)};
  SampledTrajectoryd thrust_x = tr;
  thrust_x.g_sensitive_axis = thrust_axis;
  seen = false;
  Vector3d theta = Vector3d::Zero(), dv_gyro = Vector3d::Zero();
  propagate(thrust_x, gyro, 1.0, [&](const Eigen::VectorXd& x, double t) {
    if (!seen && t > 1000.0) {
      const ErrorStated e = layout::error_state(x.data(), source_lanes(thrust_x, gyro), 0);
      theta = e.theta_b, dv_gyro = e.dv_i, seen = true;
    }
  });
  const Impulse<double> imp = tr.impulses()[0];
  const double e1 = units::rad_per_deg / 3600.0 / Constantsd{}.g0_m_s2;  // rad/s per m/s^2
  const Vector3d theta_expected(0, e1 * imp.dv_b(0), 0);
  INFO("theta " << theta.transpose() << " against " << theta_expected.transpose() << "; dv_b " << imp.dv_b.transpose());
  CHECK((theta - theta_expected).norm() < 1e-6 * theta_expected.norm());
  // bar 1e-3 of the expected |dV| = |theta| / 2 * 50 m/s
  CHECK((dv_gyro - imp.C_ib * (theta_expected / 2).cross(imp.dv_b)).norm() < 1e-3 * (theta_expected.norm() * 25));

  // The covariance's form of the burn (the gyro integral's -z [C dv_b])
  // against the deterministic jump: a gyro bias of endless correlation is
  // one random constant, so its covariance is y y' for y the error of a
  // constant drift of one sigma (test_covariance's check, across a burn;
  // bar 1e-5). About body z, the burn's attitude error turns dv_b.
  for (int axis : {1, 2}) {
    const Propagationd drift = propagate(tr, {test::source(Coefficient::drift, axis, 0.1)}, 1.0);
    Vector6<double> y;
    y << drift.errors[0].dr_i, drift.errors[0].dv_i;
    InstrumentErrorsd gm;
    gm[Coefficient::gyro_bias_instability](axis) = 0.1 * units::rad_s_per_deg_h;
    gm.tau(Coefficient::gyro_bias_instability).setConstant(1e13);
    const RandomCovariance<double> rc = random_covariance(tr, gm, 1.0);
    const Matrix6<double> expected = y * y.transpose();
    INFO("axis " << axis << ": covariance against y y' " << (rc.terms.at(0).covariance - expected).norm() / expected.norm());
    CHECK((rc.terms.at(0).covariance - expected).norm() < 1e-5 * expected.norm());
  }

  // The navigation computer's nonlinear equations across the burn agree
  // with the linear result (a small scale factor, so the quadratic part is
  // below the bar).
  InstrumentErrorsd ins;
  ins[Coefficient::accel_scale_factor] << 1e-6, 0, 0;
  const IndicatedFlight<double> f = fly_indicated(tr, ins, 1.0);
  const Propagationd lin = propagate(tr, {test::source(Coefficient::accel_scale_factor, 0, 1e-6)}, 1.0);
  const Vector3d ndr = f.indicated.r_i - f.truth.r_i;
  CHECK((ndr - lin.errors[0].dr_i).norm() < 1e-3 * lin.errors[0].dr_i.norm());

  // The transition method (the default) takes the burn as the direct
  // propagation's jump does: every source's theta, dR and dV within 1e-9
  // of the lanes' (model zeros, the coast's derived-force noise on y and
  // z, within 1e-9 of their column's largest), the g-sensitive drift's
  // turned burn included.
  std::vector<Sourced> many;
  for (int axis = 0; axis < 3; ++axis)
    for (Coefficient c : {Coefficient::drift, Coefficient::g_drift, Coefficient::bias, Coefficient::accel_scale_factor})
      many.push_back(test::source(c, axis, 1e-5));
  const Propagationd direct = propagate(thrust_x, many, 1.0), by = propagate_by_transition(thrust_x, many, 1.0);
  const double d = test::propagation_difference(by, direct);
  INFO("largest relative difference " << d);
  CHECK(d <= 1e-9);
}

TEST_CASE("single precision across an impulsive burn: each sample its double flight to 2e-4", "[physics]") {
  // The coast, 50 m/s burn and coast above, 8 samples of a package whose
  // scale factor and g-sensitive drift act on the burn (the jump,
  // apply_impulse, taken in double on the truth plus each difference):
  // integration.monte_carlo: single against the double flights of the
  // same samples, bar 2e-4 as for the memo's ascent (test_monte_carlo).
  Vector3d r_burn, dv_burn;
  const io::OrbitEphemeris o = io::parse_stk_ephemeris(burn_ephemeris(r_burn, dv_burn), "burn.e");
  const io::MergedEphemeris m = io::merge_ephemerides(o, "burn.e", io::rule_attitude(o, "burn.e", std::nullopt), "velocity");
  SampledTrajectoryd tr = SampledTrajectoryd::derived(m.file.samples, {}, GravityModel::point_mass, std::nan(""), m.dvdt);
  tr.g_sensitive_axis = thrust_axis;
  InstrumentErrorsd sigma;
  sigma[Coefficient::accel_scale_factor] << 1e-4, 1e-4, 1e-4;
  sigma[Coefficient::g_drift] << 0, 1.0 * units::rad_per_deg / 3600.0 / Constantsd{}.g0_m_s2, 0;
  sigma[Coefficient::drift] << 1e-7, 1e-7, 1e-7;
  const TruthTrack track = record_truth(tr, 1.0);
  const auto exact = monte_carlo_samples(tr, track.end, sigma, 3, 0, 8, 1.0, 1, {}, Frame::inertial);
  const auto single = monte_carlo_samples(tr, track.end, sigma, 3, 0, 8, 1.0, 1, {}, Frame::inertial, &track);
  double worst = 0;
  for (std::size_t i = 0; i < exact.size(); ++i) {
    worst = std::max(worst, (single[i].dr_m - exact[i].dr_m).norm() / exact[i].dr_m.norm());
    worst = std::max(worst, (single[i].dv_m_s - exact[i].dv_m_s).norm() / exact[i].dv_m_s.norm());
  }
  INFO("largest relative difference " << worst << "; sample 0's dV " << exact[0].dv_m_s.norm() << " m/s");
  CHECK(worst < 2e-4);
  CHECK(exact[0].dv_m_s.norm() > 1e-3);  // the burn's s dV_burn is in it: 50 m/s times 1e-4
}

TEST_CASE("CCSDS XML: the same content as KVN gives the same samples, errors at the XML's line", "[io]") {
  // Written here after the NDM/XML layout (CCSDS 505.0): an OEM of the
  // first three states of tests/data/bradsease_LEO_10s.oem, qualified and
  // inside an ndm; an AEM of two quaternions (QC written first: the
  // components are named) and one of Euler angles whose sequence comes
  // from the rotation elements' angle attributes, as the standard's
  // example writes it.
  const std::string head = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  const std::string oem_xml =
      head + "<ndm:ndm xmlns:ndm=\"urn:ccsds:schema:ndmxml\">\n<ndm:oem id=\"CCSDS_OEM_VERS\" version=\"2.0\">\n"
             "<ndm:header><ndm:CREATION_DATE>2020-06-01T00:34:28</ndm:CREATION_DATE><ndm:ORIGINATOR>Test</ndm:ORIGINATOR></ndm:header>\n"
             "<ndm:body><ndm:segment>\n<ndm:metadata>\n<ndm:OBJECT_NAME>TEST_OBJ</ndm:OBJECT_NAME><ndm:OBJECT_ID>0000-000A</ndm:OBJECT_ID>\n"
             "<ndm:CENTER_NAME>Earth</ndm:CENTER_NAME><ndm:REF_FRAME>ICRF</ndm:REF_FRAME><ndm:TIME_SYSTEM>UTC</ndm:TIME_SYSTEM>\n"
             "<ndm:START_TIME>2020-06-01T12:00:00</ndm:START_TIME><ndm:STOP_TIME>2020-06-01T12:00:20</ndm:STOP_TIME>\n"
             "</ndm:metadata>\n<ndm:data>\n"
             "<ndm:stateVector><ndm:EPOCH>2020-06-01T12:00:00</ndm:EPOCH><ndm:X>-4706.641952872011</ndm:X><ndm:Y>-2918.623186846944</ndm:Y>"
             "<ndm:Z>3932.995817738559</ndm:Z><ndm:X_DOT>0.6077667602389965</ndm:X_DOT><ndm:Y_DOT>-6.470290930680426</ndm:Y_DOT>"
             "<ndm:Z_DOT>-4.059846290755485</ndm:Z_DOT></ndm:stateVector>\n"
             "<ndm:stateVector><ndm:EPOCH>2020-06-01T12:00:10</ndm:EPOCH><ndm:X>-4700.265430169727</ndm:X><ndm:Y>-2983.139300409308</ndm:Y>"
             "<ndm:Z>3892.147727341395</ndm:Z><ndm:X_DOT>0.6675304710453071</ndm:X_DOT><ndm:Y_DOT>-6.432795791294935</ndm:Y_DOT>"
             "<ndm:Z_DOT>-4.109703057519924</ndm:Z_DOT></ndm:stateVector>\n"
             "<ndm:stateVector><ndm:EPOCH>2020-06-01T12:00:20</ndm:EPOCH><ndm:X>-4693.291684781027</ndm:X><ndm:Y>-3047.276370669087</ndm:Y>"
             "<ndm:Z>3850.803678824201</ndm:Z><ndm:X_DOT>0.7272101199321003</ndm:X_DOT><ndm:Y_DOT>-6.394482807751816</ndm:Y_DOT>"
             "<ndm:Z_DOT>-4.159036763181199</ndm:Z_DOT></ndm:stateVector>\n"
             "</ndm:data></ndm:segment></ndm:body></ndm:oem></ndm:ndm>\n";
  const io::OrbitEphemeris x = io::read_ephemeris_file(write_temp("o.xml", oem_xml)).orbit;
  const io::OrbitEphemeris k = io::read_ephemeris_file(data_file("bradsease_LEO_10s.oem")).orbit;
  REQUIRE(x.epochs.size() == 3);
  for (std::size_t i = 0; i < 3; ++i) {
    CHECK(x.r_m[i] == k.r_m[i]);
    CHECK(x.v_m_s[i] == k.v_m_s[i]);
    CHECK(io::seconds_between(x.epochs[i], k.epochs[i]) == 0.0);
  }
  CHECK(x.frame == "ICRF");
  // A bad value is named at its element's line.
  std::string bad = oem_xml;
  bad.replace(bad.find("<ndm:REF_FRAME>ICRF"), 19, "<ndm:REF_FRAME>ITRF");
  CHECK_THROWS_WITH(io::read_ephemeris_file(write_temp("bad.xml", bad)), Catch::Contains("bad.xml:8:1: unsupported REF_FRAME 'ITRF'"));
  CHECK_THROWS_WITH(io::read_ephemeris_file(write_temp("broken.xml", oem_xml.substr(0, 300))), Catch::Contains("not well-formed XML"));

  const auto aem_xml = [&](const std::string& type, const std::string& states) {
    return head + "<aem id=\"CCSDS_AEM_VERS\" version=\"1.0\">\n<header><CREATION_DATE>2008-071T17:09:49</CREATION_DATE>"
                  "<ORIGINATOR>test</ORIGINATOR></header>\n<body><segment>\n<metadata><OBJECT_NAME>X</OBJECT_NAME>"
                  "<OBJECT_ID>1</OBJECT_ID>\n<REF_FRAME_A>J2000</REF_FRAME_A><REF_FRAME_B>SC_BODY_1</REF_FRAME_B>"
                  "<ATTITUDE_DIR>A2B</ATTITUDE_DIR>\n<TIME_SYSTEM>UTC</TIME_SYSTEM><START_TIME>2020-090T05:00:00</START_TIME>"
                  "<STOP_TIME>2020-090T05:00:10</STOP_TIME>\n<ATTITUDE_TYPE>" + type + "</ATTITUDE_TYPE></metadata>\n<data>\n" +
           states + "</data></segment></body></aem>\n";
  };
  // +90 deg about z, A2B: the annex's X_B = (0, -1, 0) for X_A = x, both ways.
  const std::string s = "0.7071067811865476";
  const std::string quat = aem_xml("QUATERNION",
      "<attitudeState><quaternionState><EPOCH>2020-090T05:00:00</EPOCH><quaternion><QC>" + s + "</QC><Q1>0</Q1><Q2>0</Q2><Q3>" + s +
      "</Q3></quaternion></quaternionState></attitudeState>\n<attitudeState><quaternionState><EPOCH>2020-090T05:00:10</EPOCH>"
      "<quaternion><QC>" + s + "</QC><Q1>0</Q1><Q2>0</Q2><Q3>" + s + "</Q3></quaternion></quaternionState></attitudeState>\n");
  const std::string euler = aem_xml("EULER_ANGLE",
      "<attitudeState><eulerAngle><EPOCH>2020-090T05:00:00</EPOCH><rotationAngles><rotation1 angle=\"Z_ANGLE\" units=\"deg\">90"
      "</rotation1><rotation2 angle=\"Y_ANGLE\" units=\"deg\">0</rotation2><rotation3 angle=\"X_ANGLE\" units=\"deg\">0</rotation3>"
      "</rotationAngles></eulerAngle></attitudeState>\n<attitudeState><eulerAngle><EPOCH>2020-090T05:00:10</EPOCH><rotationAngles>"
      "<rotation1 angle=\"Z_ANGLE\" units=\"deg\">90</rotation1><rotation2 angle=\"Y_ANGLE\" units=\"deg\">0</rotation2>"
      "<rotation3 angle=\"X_ANGLE\" units=\"deg\">0</rotation3></rotationAngles></eulerAngle></attitudeState>\n");
  for (const std::string* text : {&quat, &euler}) {
    const io::AttitudeEphemeris a = io::read_attitude_file(write_temp("a.xml", *text));
    REQUIRE(a.q_ib.size() == 2);
    CHECK((a.q_ib[1].conjugate() * Vector3d::UnitX() - Vector3d(0, -1, 0)).norm() < 1e-12);
    CHECK(a.frame == "EME2000");
  }
  // A spin and a quaternion with its derivative, as elements: the spin axis
  // at (alpha, delta) = (90, 0) deg is inertial y, turning at 6 deg/s
  // about body z; q(t) = (cos(wt/2), 0, 0, sin(wt/2)) turns at w about z.
  const auto spin_state = [](const std::string& t) {
    return "<attitudeState><spin><EPOCH>" + t + "</EPOCH><SPIN_ALPHA>90</SPIN_ALPHA><SPIN_DELTA>0</SPIN_DELTA>"
           "<SPIN_ANGLE>30</SPIN_ANGLE><SPIN_ANGLE_VEL>6</SPIN_ANGLE_VEL></spin></attitudeState>\n";
  };
  const io::AttitudeEphemeris spin = io::read_attitude_file(
      write_temp("s.xml", aem_xml("SPIN", spin_state("2020-090T05:00:00") + spin_state("2020-090T05:00:10"))));
  CHECK((spin.q_ib[0] * Vector3d::UnitZ() - Vector3d::UnitY()).norm() < 1e-12);
  CHECK((*spin.w_b[0] - Vector3d(0, 0, 6 * units::rad_per_deg)).norm() < 1e-15);
  const auto qd_state = [](const std::string& t) {
    return "<attitudeState><quaternionDerivative><EPOCH>" + t + "</EPOCH><quaternion><Q1>0</Q1><Q2>0</Q2><Q3>0</Q3><QC>1</QC>"
           "</quaternion><quaternionRate><Q1_DOT>0</Q1_DOT><Q2_DOT>0</Q2_DOT><Q3_DOT>0.005</Q3_DOT><QC_DOT>0</QC_DOT>"
           "</quaternionRate></quaternionDerivative></attitudeState>\n";
  };
  const io::AttitudeEphemeris qd = io::read_attitude_file(
      write_temp("d.xml", aem_xml("QUATERNION/DERIVATIVE", qd_state("2020-090T05:00:00") + qd_state("2020-090T05:00:10"))));
  CHECK((*qd.w_b[1] - Vector3d(0, 0, 0.01)).norm() < 1e-15);
}
