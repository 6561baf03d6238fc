// CCSDS OEM and AEM (KVN): epochs, the quaternion conventions, the merge of
// the two files, and the memo's nominal flown back from them.

#include "strapdown/analysis/export.hpp"
#include "strapdown/io/attitude_formats.hpp"
#include "strapdown/io/ccsds.hpp"
#include "support.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

using namespace strapdown;
using strapdown::io::Epoch;

namespace {

Epoch epoch(const std::string& s) {
  const auto e = io::parse_epoch(s);
  REQUIRE(e);
  return *e;
}

/// An AEM of two samples 10 s apart with the given metadata lines and
/// quaternion components (as written, in the file's order).
std::string aem(const std::string& meta, const std::string& q) {
  return "CCSDS_AEM_VERS = 1.0\nCREATION_DATE = 2026-12-14T00:00:00\nORIGINATOR = test\n"
         "META_START\nOBJECT_NAME = X\nOBJECT_ID = 1\nTIME_SYSTEM = UTC\nSTART_TIME = 2026-12-14T00:00:00\n"
         "STOP_TIME = 2026-12-14T00:00:10\nATTITUDE_TYPE = QUATERNION\n" +
         meta + "META_STOP\nDATA_START\n2026-12-14T00:00:00 " + q + "\n2026-12-14T00:00:10 " + q + "\nDATA_STOP\n";
}


}  // namespace

TEST_CASE("CCSDS epochs: calendar and day-of-year forms, differences across months and years", "[io]") {
  // Expected values: the Gregorian calendar (2024 is a leap year, 2100 is not).
  CHECK(io::seconds_between(epoch("2024-02-28T23:59:59"), epoch("2024-03-01T00:00:00")) == 86401.0);
  CHECK(io::seconds_between(epoch("2100-02-28T00:00:00"), epoch("2100-03-01T00:00:00")) == 86400.0);
  CHECK(io::seconds_between(epoch("2023-12-31T12:00:00Z"), epoch("2024-001T12:00:00")) == 86400.0);
  CHECK(io::seconds_between(epoch("2024-366T00:00:00"), epoch("2024-12-31T00:00:00")) == 0.0);
  CHECK(io::seconds_between(epoch("1970-01-01T00:00:00"), epoch("2000-01-01T12:00:00")) == 946728000.0);
  CHECK(io::seconds_between(epoch("2026-12-14T09:30:00"), epoch("2026-12-14T09:30:00.000125")) == Approx(125e-6).margin(1e-11));
  for (const char* bad : {"2026-13-01T00:00:00", "2026-02-29T00:00:00", "2026-12-14 00:00:00", "2026-12-14T24:00:00",
                          "2025-366T00:00:00", "2026-12-14T00:00:00.", "2026-12-14T00:00:00+01", "yesterday"}) {
    INFO(bad);
    CHECK_FALSE(io::parse_epoch(bad));
  }
  // format_epoch writes what parse_epoch reads, to the microsecond.
  const Epoch e = epoch("2026-12-31T23:59:59.5");
  CHECK(io::format_epoch(e, 0.75) == "2027-01-01T00:00:00.250000");
  CHECK(io::seconds_between(e, epoch(io::format_epoch(e, 1234.567891))) == Approx(1234.567891).epsilon(1e-12));
}

TEST_CASE("AEM direction: the worked example of CCSDS 504.0-B-2 annex F, each way round", "[io]") {
  // Annex F: a +90 deg turn about Z, (Q1, Q2, Q3, QC) = (0, 0, 0.7071,
  // 0.7071), A2B, takes X_A = (1, 0, 0) to X_B = (0, -1, 0). The four
  // cases below are the same numbers read with the inertial frame as A or
  // B and the direction A2B or B2A; what each must give is written out
  // from the annex's rule X_to = R(q)^T X_from, not from this project's
  // writer. X_b = C_ib^T X_i, so the inertial x axis in body axes is
  // q_ib^-1 (1, 0, 0).
  const Vector3d x_inertial(1, 0, 0);
  struct Case {
    std::string frames, dir, q;
    Vector3d x_in_body;
  };
  const std::string inertial_a = "REF_FRAME_A = EME2000\nREF_FRAME_B = SC_BODY_1\n";
  const std::string inertial_b = "REF_FRAME_A = SC_BODY_1\nREF_FRAME_B = J2000\n";  // J2000: EME2000's other name
  const std::string last = "QUATERNION_TYPE = LAST\n", first = "QUATERNION_TYPE = FIRST\n";
  for (const Case& k : std::vector<Case>{
           {inertial_a, "ATTITUDE_DIR = A2B\n" + last, "0 0 0.7071 0.7071", {0, -1, 0}},  // the annex: X_B = R^T X_A
           {inertial_a, "ATTITUDE_DIR = A2B\n" + first, "0.7071 0 0 0.7071", {0, -1, 0}},  // scalar first, same turn
           {inertial_a, "ATTITUDE_DIR = B2A\n" + last, "0 0 0.7071 0.7071", {0, 1, 0}},   // X_A = R^T X_B: X_B = R X_A
           {inertial_b, "ATTITUDE_DIR = A2B\n" + last, "0 0 0.7071 0.7071", {0, 1, 0}},   // X_B(inertial) = R^T X_A(body)
           {inertial_b, "ATTITUDE_DIR = B2A\n" + last, "0 0 0.7071 0.7071", {0, -1, 0}}}) {  // X_A(body) = R^T X_B
    INFO(k.frames << k.dir << k.q);
    const io::AttitudeEphemeris a = io::parse_aem(aem(k.frames + k.dir, k.q), "a.aem");
    REQUIRE(a.q_ib.size() == 2);
    CHECK((a.q_ib[0].conjugate() * x_inertial - k.x_in_body).norm() < 1e-12);  // 0.7071/0.7071: exactly 90 deg once normalised
    CHECK(a.frame == "EME2000");
  }
  // One rotation written both ways: A2B with q and B2A with its inverse
  // (0, 0, -0.7071, 0.7071) give the same C_ib.
  const io::AttitudeEphemeris a2b = io::parse_aem(aem(inertial_a + "ATTITUDE_DIR = A2B\n" + last, "0 0 0.7071 0.7071"), "a.aem");
  const io::AttitudeEphemeris b2a = io::parse_aem(aem(inertial_a + "ATTITUDE_DIR = B2A\n" + last, "0 0 -0.7071 0.7071"), "b.aem");
  CHECK((a2b.q_ib[0].toRotationMatrix() - b2a.q_ib[0].toRotationMatrix()).norm() < 1e-12);
  // AEM 2.0 has no QUATERNION_TYPE (QC is last) and runs from A to B.
  std::string v2 = aem(inertial_a, "0 0 0.7071 0.7071");
  v2.replace(v2.find("1.0"), 3, "2.0");
  const io::AttitudeEphemeris a2 = io::parse_aem(v2, "v2.aem");
  CHECK((a2.q_ib[0].conjugate() * x_inertial - Vector3d(0, -1, 0)).norm() < 1e-12);
}

TEST_CASE("GMAT's one attitude as Euler angles and as quaternions: the same rotation, turning about body z", "[io]") {
  // tests/data/gmat_CCSDS_BasicEulerFile.aem (EULER_ANGLE, 321, A2B) and
  // gmat_CCSDS_BasicQuatFile.aem (QUATERNION, LAST, A2B) were written by
  // GMAT for one attitude (tests/data/PROVENANCE.md). Read by the
  // standard's rules they agree to GMAT's printed digits (bar 1e-6 rad).
  const std::string dir = test::source_path("tests/data/");
  const io::AttitudeEphemeris euler = io::read_attitude_file(dir + "gmat_CCSDS_BasicEulerFile.aem");
  const io::AttitudeEphemeris quat = io::read_attitude_file(dir + "gmat_CCSDS_BasicQuatFile.aem");
  std::size_t common = 0;
  double worst = 0;
  for (std::size_t i = 0; i < quat.epochs.size(); ++i)
    for (std::size_t j = 0; j < euler.epochs.size(); ++j)
      if (std::abs(io::seconds_between(quat.epochs[i], euler.epochs[j])) < 1e-6) {
        worst = std::max(worst, quat.q_ib[i].angularDistance(euler.q_ib[j]));
        ++common;
      }
  INFO("common epochs " << common << ", largest angle between the two " << worst << " rad");
  CHECK(common >= 30);
  CHECK(worst < 1e-6);
  // The body rate from consecutive quaternions, Log(q_k^-1 q_k+1) / dt in
  // body axes: about z alone (x and y below 1e-3 of z).
  for (const io::AttitudeEphemeris* a : {&quat, &euler}) {
    Vector3d w_sum = Vector3d::Zero();
    double xy = 0;
    for (std::size_t i = 0; i + 1 < a->epochs.size(); ++i) {
      const double dt = io::seconds_between(a->epochs[i], a->epochs[i + 1]);
      if (dt <= 0) continue;
      const Vector3d w = so3::log(Eigen::Quaterniond(a->q_ib[i].conjugate() * a->q_ib[i + 1])) / dt;
      w_sum += w.cwiseAbs();
      xy = std::max(xy, std::hypot(w(0), w(1)) / std::abs(w(2)));
    }
    INFO("body rate, mean |w| per axis (rad/s): " << w_sum.transpose() / double(a->epochs.size() - 1) << "; largest |w_xy|/|w_z| " << xy);
    CHECK(xy < 1e-3);
  }
}

TEST_CASE("GMAT's day of orbit with its shorter attitude: merged up to trajectory.end_s, the burn at the cut left out", "[io]") {
  // tests/data/gmat_CCSDSEphemFile.oem covers 0 to 24000 s with an
  // impulsive burn at 12000 s (its second segment's COMMENT); the AEMs
  // GMAT wrote beside it cover 0 to 12000 s. Without end_s the spans must
  // agree (refused); with end_s = 12000 the orbit is cut after the last
  // sample the attitude covers, the burn's second sample left out.
  const std::string dir = test::source_path("tests/data/");
  const io::OrbitEphemeris oem = io::read_ephemeris_file(dir + "gmat_CCSDSEphemFile.oem").orbit;
  const io::AttitudeEphemeris aem = io::read_attitude_file(dir + "gmat_CCSDS_BasicQuatFile.aem");
  CHECK_THROWS_WITH(io::merge_ephemerides(oem, "o.oem", aem, "a.aem"),
                    Catch::Contains("covers 0.000000 s to 12000.000000 s") && Catch::Contains("or both up to trajectory.end_s"));
  CHECK_THROWS_WITH(io::merge_ephemerides(oem, "o.oem", aem, "a.aem", 12001.0), Catch::Contains("must cover the same span"));
  std::size_t before_cut = 0, at_cut = 0;
  for (const io::Epoch& e : oem.epochs) {
    const double t = io::seconds_between(oem.epochs.front(), e);
    before_cut += t < 12000.0 - 1e-6;
    at_cut += std::abs(t - 12000.0) <= 1e-6;
  }
  CHECK(at_cut == 2);  // the burn: a repeated epoch
  for (double end_s : {12000.0, 6000.0}) {
    const io::MergedEphemeris m = io::merge_ephemerides(oem, "o.oem", aem, "a.aem", end_s);
    const std::vector<TrajectorySampled>& s = m.file.samples;
    CHECK(s.back().t_s == 12000.0);
    CHECK(s[s.size() - 2].t_s < 12000.0);  // one sample at the cut: the one before the burn
    std::size_t from_oem = 0;
    for (int line : m.file.lines) from_oem += line > 0;
    CHECK(from_oem == before_cut + 1);
    CHECK((s.back().r_i - oem.r_m[before_cut]).norm() == 0.0);
    CHECK((s.back().v_i - oem.v_m_s[before_cut]).norm() == 0.0);  // before the burn's dv
  }
}

TEST_CASE("Euler-angle rates give the body rate of the rotation they describe, for all twelve sequences", "[io]") {
  // Expected: the body rate by finite differences of the rotation itself,
  // Log(C(t)^T C(t + dt)) / dt at the midpoint (independent of euler_rate's
  // formula). Angles a(t) = a0 + da t, deg and deg/s, both directions.
  const double deg = units::rad_per_deg;
  for (const char* name : {"121", "123", "131", "132", "212", "213", "231", "232", "312", "313", "321", "323"}) {
    const auto seq = io::parse_euler_sequence(name);
    REQUIRE(seq);
    const Vector3d a0 = Vector3d(20, 35, -50) * deg, da = Vector3d(0.7, -0.4, 1.1) * deg;
    for (bool to_body : {true, false}) {
      const double t = 3.0, h = 1e-5;
      const auto C = [&](double s) {
        return io::body_attitude({io::euler_transform(*seq, a0 + s * da), std::nullopt}, to_body).q_ib;
      };
      const Vector3d fd = so3::log(Eigen::Quaterniond(C(t - h).conjugate() * C(t + h))) / (2 * h);
      const io::BodyAttitude given = io::body_attitude({io::euler_transform(*seq, a0 + t * da), io::euler_rate(*seq, a0 + t * da, da)}, to_body);
      INFO(name << (to_body ? " inertial to body" : " body to inertial") << ": " << given.w_b->transpose() << " against " << fd.transpose());
      CHECK((*given.w_b - fd).norm() < 1e-8 * da.norm());
    }
  }
  CHECK(io::parse_euler_sequence("ZYX") == io::parse_euler_sequence("321"));
  CHECK_FALSE(io::parse_euler_sequence("112"));
  CHECK_FALSE(io::parse_euler_sequence("3210"));
}

TEST_CASE("bad OEM and AEM metadata name the file, line and key", "[io]") {
  const std::string ok_meta = "REF_FRAME_A = EME2000\nREF_FRAME_B = SC_BODY_1\nATTITUDE_DIR = B2A\nQUATERNION_TYPE = FIRST\n";
  const std::string q = "1 0 0 0";
  struct Case {
    std::string text;
    int line;
    const char* needle;
  };
  for (const Case& k : std::vector<Case>{
           // AEM 1.0 quaternions need QUATERNION_TYPE (2.0 has none): named at ATTITUDE_TYPE.
           {aem("REF_FRAME_A = EME2000\nREF_FRAME_B = SC_BODY_1\nATTITUDE_DIR = B2A\n", q), 10,
            "ATTITUDE_TYPE QUATERNION needs 'QUATERNION_TYPE'"},
           {aem("REF_FRAME_A = EME2000\nREF_FRAME_B = SC_BODY_1\nQUATERNION_TYPE = FIRST\n", q), 4,
            "the metadata has no 'ATTITUDE_DIR' (required)"},
           {aem(ok_meta + "SPIN_AXIS = 1\n", q), 15, "unsupported metadata key 'SPIN_AXIS'"},
           {aem("REF_FRAME_A = ITRF\nREF_FRAME_B = SC_BODY_1\nATTITUDE_DIR = B2A\nQUATERNION_TYPE = FIRST\n", q), 11,
            "unsupported REF_FRAME_A 'ITRF': an Earth-fixed (rotating) frame (supported: EME2000 (or J2000), ICRF, GCRF"},
           {aem(ok_meta, "2 0 0 0"), 17, "the quaternion's norm is 2, not 1 (to 0.001)"},
           {aem(ok_meta, "1 0 0"), 17, "an epoch and 4 numbers, not 3"},
           {aem(ok_meta, "1 0 0 x"), 17, "attitude value 4 must be a number, not 'x'"},
           {"CCSDS_AEM_VERS = 3.0\n", 1, "unsupported CCSDS_AEM_VERS '3.0'"},
           {"", 0, "the file is empty"}}) {
    INFO(k.text);
    try {
      io::parse_aem(k.text, "a.aem");
      FAIL("accepted");
    } catch (const ConfigError& e) {
      INFO(e.what());
      CHECK(e.file == "a.aem");
      CHECK(e.line == k.line);
      CHECK(std::string(e.what()).find(k.needle) != std::string::npos);
    }
  }
  // The message names the real cause. An Euler type without its
  // sequence is told so (not that EULER_ROT_SEQ is unknown); a nutating
  // spin is refused by name with what is supported.
  const auto typed = [&](const std::string& type, const std::string& extra, const std::string& data,
                         const std::string& meta = "") {
    std::string t = aem((meta.empty() ? ok_meta : meta) + extra, data);
    t.replace(t.find("ATTITUDE_TYPE = QUATERNION"), 26, "ATTITUDE_TYPE = " + type);
    return t;
  };
  CHECK_THROWS_WITH(io::parse_aem(typed("EULER_ANGLE", "", "10 20 30"), "a.aem"),
                    Catch::Contains("a.aem:10:17: ATTITUDE_TYPE EULER_ANGLE needs 'EULER_ROT_SEQ'"));
  CHECK_THROWS_WITH(io::parse_aem(typed("EULER_ANGLE", "EULER_ROT_SEQ = 331\n", "10 20 30"), "a.aem"),
                    Catch::Contains("a.aem:15:17: EULER_ROT_SEQ '331' is not a rotation sequence"));
  CHECK_THROWS_WITH(io::parse_aem(typed("SPIN/NUTATION", "", "1 2 3 4 5 6 7"), "a.aem"),
                    Catch::Contains("a.aem:10:17: unsupported ATTITUDE_TYPE 'SPIN/NUTATION' (a nutating spin is not read) (supported: QUATERNION, "));
  CHECK_THROWS_WITH(io::parse_aem(typed("QUATERNION/ANGVEL", "", "1 0 0 0 1 2 3"), "a.aem"),
                    Catch::Contains("needs 'ANGVEL_FRAME'"));
  // SPIN: the body's z at (alpha, delta) = (90, 0) deg is inertial y; its
  // rate about body z.
  const std::string a2b = "REF_FRAME_A = EME2000\nREF_FRAME_B = SC_BODY_1\nATTITUDE_DIR = A2B\n";
  const io::AttitudeEphemeris spin = io::parse_aem(typed("SPIN", "", "90 0 30 6", a2b), "a.aem");
  CHECK((spin.q_ib[0] * Vector3d::UnitZ() - Vector3d::UnitY()).norm() < 1e-12);
  REQUIRE(spin.w_b[0]);
  CHECK((*spin.w_b[0] - Vector3d(0, 0, 6 * units::rad_per_deg)).norm() < 1e-15);
  // QUATERNION/DERIVATIVE: q(t) = (cos(wt/2), 0, 0, sin(wt/2)) turns at w
  // about z. A2B with A inertial: q_ib = q, the body rate +w about z; B2A:
  // q_ib = q*, -w.
  const double w = 0.01;
  const std::string rate = "1 0 0 0 0 0 0 " + std::to_string(w / 2);
  const io::AttitudeEphemeris qd = io::parse_aem(typed("QUATERNION/DERIVATIVE", "QUATERNION_TYPE = FIRST\n", rate, a2b), "a.aem");
  REQUIRE(qd.w_b[0]);
  CHECK((*qd.w_b[0] - Vector3d(0, 0, w)).norm() < 1e-15);
  // QUATERNION/ANGVEL: the body's rate given in body axes is w_b; given in
  // the inertial frame it is carried into body axes: with the +90 deg turn
  // about z, inertial x is body -y.
  const std::string turned = "0 0 0.7071067811865476 0.7071067811865476 1 0 0";
  const io::AttitudeEphemeris in_body =
      io::parse_aem(typed("QUATERNION/ANGVEL", "QUATERNION_TYPE = LAST\nANGVEL_FRAME = SC_BODY_1\n", turned, a2b), "a.aem");
  CHECK((*in_body.w_b[0] - Vector3d(units::rad_per_deg, 0, 0)).norm() < 1e-15);
  const io::AttitudeEphemeris in_inertial =
      io::parse_aem(typed("QUATERNION/ANGVEL", "QUATERNION_TYPE = LAST\nANGVEL_FRAME = EME2000\n", turned, a2b), "a.aem");
  CHECK((*in_inertial.w_b[0] - Vector3d(0, -units::rad_per_deg, 0)).norm() < 1e-15);
  const io::AttitudeEphemeris qd2 = io::parse_aem(typed("QUATERNION/DERIVATIVE", "", rate), "a.aem");
  CHECK((*qd2.w_b[0] - Vector3d(0, 0, -w)).norm() < 1e-15);
}

TEST_CASE("the memo's nominal through an OEM and an AEM flies back to its budget", "[physics]") {
  // f and w derived from the samples give every budget entry to
  // 1e-3 relative (the derived-CSV bar). The expected budget is the
  // built-in nominal's; the files are written from its own samples.
  const io::Config& cfg = test::nominal_config();
  const std::vector<BudgetRowd> builtin = budget(cfg.mission(), cfg.instruments, cfg.integration.step_s);
  const std::vector<TrajectorySampled> s = sample_trajectory(cfg.mission(), cfg.integration.step_s, 0.1);
  const Epoch t0 = epoch("2026-12-14T09:30:00");
  const io::OrbitEphemeris oem = io::parse_oem(io::ccsds_oem(s, t0), "m.oem");
  const io::AttitudeEphemeris att = io::parse_aem(io::ccsds_aem(s, t0), "m.aem");
  {
    const io::MergedEphemeris m = io::merge_ephemerides(oem, "m.oem", att, "m.aem");
    REQUIRE(m.file.samples.size() == s.size());  // the same epochs: nothing interpolated
    const SampledTrajectoryd tr = SampledTrajectoryd::derived(m.file.samples, cfg.mission().constants);
    const double d = test::budget_difference(budget(tr, cfg.instruments, cfg.integration.step_s), builtin);
    INFO("same epochs: " << d);
    CHECK(d < 1e-3);
  }
  {
    // Attitude on a grid of its own, every 0.1 s shifted by 0.05 s (and
    // the two ends): each file interpolated at the other's epochs.
    std::vector<TrajectorySampled> shifted;
    for (std::size_t i = 0; i < s.size(); ++i) {
      const bool event = (i > 0 && s[i - 1].t_s == s[i].t_s) || (i + 1 < s.size() && s[i + 1].t_s == s[i].t_s);
      if (i == 0 || i + 1 == s.size() || event) shifted.push_back(s[i]);  // the ends, and both rows of an event
      if (i + 1 < s.size() && s[i + 1].t_s > s[i].t_s) {
        TrajectorySampled y = s[i];
        y.t_s = s[i].t_s + 0.05;
        // The nominal's body rate is constant between samples: slerp is exact.
        y.q_ib = s[i].q_ib.slerp((y.t_s - s[i].t_s) / (s[i + 1].t_s - s[i].t_s), s[i + 1].q_ib);
        shifted.push_back(y);
      }
    }
    const io::AttitudeEphemeris att2 = io::parse_aem(io::ccsds_aem(shifted, t0), "m2.aem");
    const io::MergedEphemeris m = io::merge_ephemerides(oem, "m.oem", att2, "m2.aem");
    CHECK(m.file.samples.size() > s.size());
    const SampledTrajectoryd tr = SampledTrajectoryd::derived(m.file.samples, cfg.mission().constants);
    const double d = test::budget_difference(budget(tr, cfg.instruments, cfg.integration.step_s), builtin);
    INFO("attitude every 0.1 s between the orbit's epochs: " << d);
    CHECK(d < 1e-3);
  }
  {
    // The OEM's accelerations (C f + g of the nominal) are used as given:
    // the derived f equals the nominal's to the text's precision.
    std::vector<Vector3d> dvdt;
    for (const TrajectorySampled& x : s)
      dvdt.push_back(x.q_ib * x.f_b + gravity(GravityModel::point_mass, cfg.mission().constants, x.r_i).g_i);
    const io::OrbitEphemeris with_a = io::parse_oem(io::ccsds_oem(s, t0, dvdt), "a.oem");
    const io::MergedEphemeris m = io::merge_ephemerides(with_a, "a.oem", att, "m.aem");
    std::vector<TrajectorySampled> d = m.file.samples;
    derive_outputs(d, cfg.mission().constants, GravityModel::point_mass, m.dvdt);
    double worst = 0;
    for (std::size_t i = 0; i < s.size(); ++i) worst = std::max(worst, (d[i].f_b - s[i].f_b).norm());
    CHECK(worst < 1e-9);
  }
}

TEST_CASE("an OEM and an AEM must cover the same span and share frame and time system", "[io]") {
  const io::Config& cfg = test::nominal_config();
  const std::vector<TrajectorySampled> s = sample_trajectory(cfg.mission(), cfg.integration.step_s, 10.0);
  const Epoch t0 = epoch("2026-12-14T09:30:00");
  const io::OrbitEphemeris oem = io::parse_oem(io::ccsds_oem(s, t0), "m.oem");
  const std::vector<TrajectorySampled> shorter(s.begin(), s.end() - 3);
  const io::AttitudeEphemeris att = io::parse_aem(io::ccsds_aem(shorter, t0), "m.aem");
  CHECK_THROWS_WITH(io::merge_ephemerides(oem, "m.oem", att, "m.aem"),
                    Catch::Contains("the two files must cover the same span"));
  std::string gcrf = io::ccsds_aem(s, t0);
  gcrf.replace(gcrf.find("EME2000"), 7, "GCRF");
  CHECK_THROWS_WITH(io::merge_ephemerides(oem, "m.oem", io::parse_aem(gcrf, "g.aem"), "g.aem"),
                    Catch::Contains("against GCRF and the orbit (m.oem) in EME2000"));
  std::string tai = io::ccsds_aem(s, t0);
  tai.replace(tai.find("TIME_SYSTEM = UTC"), 17, "TIME_SYSTEM = TAI");
  CHECK_THROWS_WITH(io::merge_ephemerides(oem, "m.oem", io::parse_aem(tai, "t.aem"), "t.aem"),
                    Catch::Contains("TIME_SYSTEM is TAI here and UTC in m.oem"));
}
