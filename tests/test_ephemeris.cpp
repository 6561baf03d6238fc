// Other tools' files (io/ephemeris.hpp, io/stk.hpp): every real file in
// tests/data/ read or refused by name, the format recognised from the
// content, the attitude rules, byte-order marks and CRLF, and the sampling
// study: how coarse an ephemeris may be before its derived specific force
// is refused.

#include "strapdown/io/ephemeris.hpp"
#include "support.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <string>
#include <vector>

using namespace strapdown;

namespace {

std::string data(const std::string& name) { return test::source_path("tests/data/" + name); }

std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = "/tmp/strapdown_test_ephemeris_" + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

std::string slurp(const std::string& path) {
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
      const io::EphemerisFile e = io::read_ephemeris_file(data(r.file));
      CHECK(e.orbit.epochs.size() == r.samples);
    } else {
      const io::AttitudeEphemeris a = io::read_attitude_file(data(r.file));
      CHECK(!a.epochs.empty());
      if (r.samples) CHECK(a.epochs.size() == r.samples);
      CHECK(a.frame == "EME2000");
    }
  }
  // Rates given by the file are kept: QUATERNION/DERIVATIVE and EULER_ANGLE/RATE.
  CHECK(io::read_attitude_file(data("orekit_AEMExample04.txt")).w_b[0]);
  CHECK(io::read_attitude_file(data("orekit_AEMExample05.txt")).w_b[0]);
  CHECK_THROWS_WITH(io::read_ephemeris_file(data("orekit_OEMExample2.txt")),
                    Catch::Contains("orekit_OEMExample2.txt:11:13: unsupported REF_FRAME 'TOD': a frame of date"));
  CHECK_THROWS_WITH(io::read_attitude_file(data("orekit_AEMExample12.txt")),
                    Catch::Contains("orekit_AEMExample12.txt:9:24: neither REF_FRAME_A ('ITRF-93') nor REF_FRAME_B "
                                    "('SC_BODY_1') is an inertial frame"));
  CHECK_THROWS_WITH(io::read_attitude_file(data("orekit_AEMExample12.txt")), Catch::Contains("Earth-fixed"));
  // A file in the other role is named for what it is.
  CHECK_THROWS_WITH(io::read_ephemeris_file(data("gmat_CCSDS_BasicQuatFile.aem")),
                    Catch::Contains("is a CCSDS AEM (an attitude file); an ephemeris is"));
  CHECK_THROWS_WITH(io::read_attitude_file(data("orekit_stk_02674_p.e")),
                    Catch::Contains("is an STK ephemeris (.e); an attitude file is"));
}

TEST_CASE("a byte-order mark and CRLF line ends, as Windows tools write them, read as the plain file", "[io]") {
  const std::string plain = slurp(data("gmat_CCSDS_BasicQuatFile.aem"));
  std::string crlf;
  for (char c : plain) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  const io::AttitudeEphemeris a = io::read_attitude_file(data("gmat_CCSDS_BasicQuatFile.aem"));
  const io::AttitudeEphemeris b = io::read_attitude_file(write_temp("bom.aem", "\xEF\xBB\xBF" + crlf));
  REQUIRE(a.q_ib.size() == b.q_ib.size());
  for (std::size_t i = 0; i < a.q_ib.size(); ++i) CHECK(a.q_ib[i].coeffs() == b.q_ib[i].coeffs());
  CHECK(a.lines == b.lines);
}

TEST_CASE("CCSDS values the standard allows: OEM 1.0 and 3.0, CENTER_NAME in any case, J2000", "[io]") {
  std::string oem = slurp(data("bradsease_LEO_10s.oem"));
  for (const char* version : {"1.0", "3.0"}) {
    std::string v = oem;
    v.replace(v.find("2.0"), 3, version);
    CHECK(io::parse_oem(v, "v.oem").epochs.size() == 361);
  }
  std::string j2000 = oem;
  j2000.replace(j2000.find("REF_FRAME            = ICRF"), 27, "REF_FRAME            = J2000");
  CHECK(io::parse_oem(j2000, "j.oem").frame == "EME2000");
  std::string mars = oem;
  mars.replace(mars.find("CENTER_NAME          = Earth"), 28, "CENTER_NAME          = MARS");
  CHECK_THROWS_WITH(io::parse_oem(mars, "m.oem"), Catch::Contains("m.oem:11:24: unsupported CENTER_NAME 'MARS' (supported: EARTH, in any case)"));
  std::string itrf = oem;
  itrf.replace(itrf.find("REF_FRAME            = ICRF"), 27, "REF_FRAME            = ITRF2014");
  CHECK_THROWS_WITH(io::parse_oem(itrf, "i.oem"), Catch::Contains("i.oem:12:24: unsupported REF_FRAME 'ITRF2014': an Earth-fixed (rotating) frame"));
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
  std::string no_pair = e;
  no_pair.replace(no_pair.find("10 7000 75 0 0 7.6 0\n"), 21, "");
  CHECK_THROWS_WITH(io::parse_stk_ephemeris(no_pair, "b.e"), Catch::Contains("b.e:11:1: the segment boundary at 10 s has 1 data lines"));
  std::string fixed = e;
  fixed.replace(fixed.find("CoordinateSystem J2000"), 22, "CoordinateSystem Fixed");
  CHECK_THROWS_WITH(io::parse_stk_ephemeris(fixed, "f.e"), Catch::Contains("f.e:8:18: unsupported CoordinateSystem 'Fixed'"));
  std::string lla = e;
  lla.replace(lla.find("EphemerisTimePosVel"), 19, "EphemerisLLATimePos");
  CHECK_THROWS_WITH(io::parse_stk_ephemeris(lla, "l.e"), Catch::Contains("unsupported data format 'EphemerisLLATimePos' (supported: EphemerisTimePos, "));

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
  const io::Config v = config_for(data("bradsease_LEO_10s.oem"), "velocity");
  REQUIRE(v.trajectory);
  for (const TrajectorySampled& s : v.trajectory->samples()) {
    const Matrix3d C = s.q_ib.toRotationMatrix();
    CHECK((C.col(0) - s.v_i.normalized()).norm() < 1e-12);
    CHECK((C.col(1) - s.r_i.cross(s.v_i).normalized()).norm() < 1e-12);
  }
  const io::Config c = config_for(data("bradsease_LEO_10s.oem"), "{constant: [0.5, 0.5, 0.5, 0.5]}");
  CHECK((c.trajectory->samples()[7].q_ib.coeffs() - Eigen::Quaterniond(0.5, 0.5, 0.5, 0.5).coeffs()).norm() < 1e-15);
  CHECK(c.trajectory->samples()[7].w_b.norm() < 1e-12);  // a constant attitude does not turn
  CHECK_THROWS_WITH(config_for(data("bradsease_LEO_10s.oem"), "{constant: [1, 1, 0, 0]}"),
                    Catch::Contains("'trajectory.attitude.constant' has norm 1.4142135623730951, not 1"));
  CHECK_THROWS_WITH(test::parse_config("trajectory: {ephemeris: " + data("bradsease_LEO_10s.oem") + "}\n", "/tmp/c.yaml"),
                    Catch::Contains("'trajectory.ephemeris' needs 'trajectory.attitude'"));
}

TEST_CASE("a coarse ephemeris is refused by the force threshold, naming the spacing and the estimate", "[io]") {
  // Orekit's OEMExample5: an ISS orbit every 30 minutes. Never flown
  // silently: the derived specific force is uncertain by metres per
  // second squared.
  try {
    config_for(data("orekit_OEMExample5.txt"), "velocity");
    FAIL("accepted");
  } catch (const io::ConfigError& e) {
    INFO(e.what());
    CHECK(e.file == "/tmp/c.yaml");
    CHECK(std::string(e.what()).find("samples up to 1.8e+03 s apart") != std::string::npos);
    CHECK(std::string(e.what()).find("more than trajectory.max_force_error_m_s2 = 1e-05 m/s^2") != std::string::npos);
  }
  // The 10 s file passes: its estimate is far below the threshold.
  const io::Config ok = config_for(data("bradsease_LEO_10s.oem"), "velocity");
  INFO("10 s LEO: force estimate " << ok.trajectory_estimate.force_m_s2 << " m/s^2");
  CHECK(ok.trajectory_estimate.force_m_s2 < 1e-7);
  CHECK(ok.trajectory_estimate.spacing_s == 10.0);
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
  const auto acc = [&](const Vector3d& x) { return gravity(GravityModel::j2, k, x).g_i; };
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
    const Vector3d k1v = acc(r), k1r = v;
    const Vector3d k2v = acc(r + h / 2 * k1r), k2r = v + h / 2 * k1v;
    const Vector3d k3v = acc(r + h / 2 * k2r), k3r = v + h / 2 * k2v;
    const Vector3d k4v = acc(r + h * k3r), k4r = v + h * k3v;
    r += h / 6 * (k1r + 2 * k2r + 2 * k3r + k4r);
    v += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
  }
  return out;
}
}  // namespace

TEST_CASE("sampling study: a J2 orbit every 10, 60 and 240 s gives one budget, or the coarse one is refused", "[physics]") {
  // Issue 19: budgets within 1 % of each other, or the coarse one refused
  // by trajectory.max_force_error_m_s2 (its default). The reference is the
  // 10 s sampling; a day of orbit, the memo's gyro and accelerometer terms.
  const double span_s = test::sanitized ? 6000 : 86400;
  InstrumentErrorsd ins;
  ins[Coefficient::drift] << 0.1, 0.1, 0.1;
  ins[Coefficient::gyro_scale_factor] << 5e-4, 5e-4, 5e-4;
  ins[Coefficient::bias] << 1e-4, 1e-4, 1e-4;
  ins[Coefficient::accel_scale_factor] << 5e-4, 5e-4, 5e-4;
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
