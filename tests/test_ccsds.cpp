// CCSDS OEM and AEM (KVN): epochs, the quaternion conventions, the merge of
// the two files, and the memo's nominal flown back from them.

#include "strapdown/export.hpp"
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

TEST_CASE("AEM quaternions: QUATERNION_TYPE and ATTITUDE_DIR give the body-to-inertial rotation", "[io]") {
  // A body turned +90 deg about inertial z: body x points along inertial y
  // (v_i = q v_b q* with q = (cos 45, 0, 0, sin 45), CCSDS 504.0-B B2A).
  const Vector3d x_body(1, 0, 0), y_inertial(0, 1, 0);
  struct Case {
    std::string meta, q;
  };
  const std::string first = "QUATERNION_TYPE = FIRST\n", last = "QUATERNION_TYPE = LAST\n";
  const std::string inertial_a = "REF_FRAME_A = EME2000\nREF_FRAME_B = SC_BODY_1\n";
  const std::string inertial_b = "REF_FRAME_A = SC_BODY_1\nREF_FRAME_B = EME2000\n";
  const std::string qc = "0.7071067811865476", qs = qc, qm = "-" + qc;
  for (const Case& k : std::vector<Case>{
           {inertial_a + "ATTITUDE_DIR = B2A\n" + first, qc + " 0 0 " + qs},   // as given
           {inertial_a + "ATTITUDE_DIR = B2A\n" + last, "0 0 " + qs + " " + qc}, // scalar last
           {inertial_a + "ATTITUDE_DIR = A2B\n" + first, qc + " 0 0 " + qm},   // the inverse given
           {inertial_b + "ATTITUDE_DIR = A2B\n" + first, qc + " 0 0 " + qs},   // body is A: A2B is body to inertial
           {inertial_b + "ATTITUDE_DIR = B2A\n" + last, "0 0 " + qm + " " + qc}}) {
    INFO(k.meta << k.q);
    const io::AttitudeEphemeris a = io::parse_aem(aem(k.meta, k.q), "a.aem");
    REQUIRE(a.q_ib.size() == 2);
    CHECK((a.q_ib[0] * x_body - y_inertial).norm() < 1e-15);
    CHECK(a.frame == "EME2000");
  }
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
           {aem("REF_FRAME_A = EME2000\nREF_FRAME_B = SC_BODY_1\nATTITUDE_DIR = B2A\n", q), 4,
            "the metadata has no 'QUATERNION_TYPE' (required)"},
           {aem(ok_meta + "SPIN_AXIS = 1\n", q), 15, "unsupported metadata key 'SPIN_AXIS'"},
           {aem("REF_FRAME_A = ITRF\nREF_FRAME_B = SC_BODY_1\nATTITUDE_DIR = B2A\nQUATERNION_TYPE = FIRST\n", q), 11,
            "must be the inertial frame"},
           {aem(ok_meta, "1 0 0"), 17, "an epoch and 4 numbers, not 3"},
           {aem(ok_meta, "1 0 0 x"), 17, "quaternion component 4 must be a number, not 'x'"},
           {"CCSDS_AEM_VERS = 3.0\n", 1, "unsupported CCSDS_AEM_VERS '3.0'"},
           {"", 0, "the file is empty"}}) {
    INFO(k.text);
    try {
      io::parse_aem(k.text, "a.aem");
      FAIL("accepted");
    } catch (const io::ConfigError& e) {
      INFO(e.what());
      CHECK(e.file == "a.aem");
      CHECK(e.line == k.line);
      CHECK(std::string(e.what()).find(k.needle) != std::string::npos);
    }
  }
  // An ATTITUDE_TYPE other than QUATERNION is named with its value.
  std::string euler = aem(ok_meta, q);
  euler.replace(euler.find("ATTITUDE_TYPE = QUATERNION"), 26, "ATTITUDE_TYPE = EULER_ANGLE");
  CHECK_THROWS_WITH(io::parse_aem(euler, "a.aem"), Catch::Contains("a.aem:10:17: unsupported ATTITUDE_TYPE 'EULER_ANGLE'"));
}

TEST_CASE("the memo's nominal through an OEM and an AEM flies back to its budget", "[physics]") {
  // Issue 11: f and w derived from the samples give every budget entry to
  // 1e-3 relative (the derived-CSV bar). The expected budget is the
  // built-in nominal's; the files are written from its own samples.
  const io::Config& cfg = test::nominal_config();
  const std::vector<BudgetRowd> builtin = budget(cfg.mission, cfg.instruments, cfg.step_s);
  const std::vector<TrajectorySampled> s = sample_trajectory(cfg.mission, cfg.step_s, 0.1);
  const Epoch t0 = epoch("2026-12-14T09:30:00");
  const io::OrbitEphemeris oem = io::parse_oem(io::ccsds_oem(s, t0), "m.oem");
  const io::AttitudeEphemeris att = io::parse_aem(io::ccsds_aem(s, t0), "m.aem");
  {
    const io::MergedEphemeris m = io::merge_ephemerides(oem, "m.oem", att, "m.aem");
    REQUIRE(m.file.samples.size() == s.size());  // the same epochs: nothing interpolated
    const SampledTrajectoryd tr = SampledTrajectoryd::derived(m.file.samples, cfg.mission.constants);
    const double d = test::budget_difference(budget(tr, cfg.instruments, cfg.step_s), builtin);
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
    const SampledTrajectoryd tr = SampledTrajectoryd::derived(m.file.samples, cfg.mission.constants);
    const double d = test::budget_difference(budget(tr, cfg.instruments, cfg.step_s), builtin);
    INFO("attitude every 0.1 s between the orbit's epochs: " << d);
    CHECK(d < 1e-3);
  }
  {
    // The OEM's accelerations (C f + g of the nominal) are used as given:
    // the derived f equals the nominal's to the text's precision.
    std::vector<Vector3d> dvdt;
    for (const TrajectorySampled& x : s)
      dvdt.push_back(x.q_ib * x.f_b + gravity(GravityModel::point_mass, cfg.mission.constants, x.r_i).g_i);
    const io::OrbitEphemeris with_a = io::parse_oem(io::ccsds_oem(s, t0, dvdt), "a.oem");
    const io::MergedEphemeris m = io::merge_ephemerides(with_a, "a.oem", att, "m.aem");
    std::vector<TrajectorySampled> d = m.file.samples;
    derive_outputs(d, cfg.mission.constants, GravityModel::point_mass, m.dvdt);
    double worst = 0;
    for (std::size_t i = 0; i < s.size(); ++i) worst = std::max(worst, (d[i].f_b - s[i].f_b).norm());
    CHECK(worst < 1e-9);
  }
}

TEST_CASE("an OEM and an AEM must cover the same span and share frame and time system", "[io]") {
  const io::Config& cfg = test::nominal_config();
  const std::vector<TrajectorySampled> s = sample_trajectory(cfg.mission, cfg.step_s, 10.0);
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
