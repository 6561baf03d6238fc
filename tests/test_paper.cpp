// The memo's published results (NAL TM-225 section 4.2 and Tables 3 and 5, as
// transcribed in docs/reproduction.md) computed from configs/nominal.yaml.
// Tolerances are the reproduction bar of docs/reproduction.md.

#include "support.hpp"

#include <catch2/catch.hpp>

#include <array>
#include <string>

using namespace strapdown;

namespace {

// dVv, dVh, dVc (m/s), dRv, dRh, dRc (km)
struct MemoRow {
  const char* group;
  const char* coefficient;
  std::array<double, 6> local;
  double dH_km;  // Table 5 only
  double E_1e3;  // Table 5 only, in 10^-3
};

std::array<double, 6> local_of(const BudgetRowd& r) {
  return {r.dv_m_s(0), r.dv_m_s(1), r.dv_m_s(2), r.dr_m(0) / 1e3, r.dr_m(1) / 1e3, r.dr_m(2) / 1e3};
}

/// Every non-zero memo entry within 1 %; a memo zero must be a model zero to
/// within 1e-9 of the row's largest entry.
void check_local(const BudgetRowd& got, const MemoRow& memo, double scale) {
  const std::array<double, 6> g = local_of(got);
  double row_max = 0;
  for (double x : g) row_max = std::max(row_max, x);
  static const char* names[6] = {"dVv", "dVh", "dVc", "dRv", "dRh", "dRc"};
  for (int i = 0; i < 6; ++i) {
    INFO(memo.group << "," << memo.coefficient << " " << names[i] << ": model " << g[i] * scale
                    << ", memo " << memo.local[i]);
    if (memo.local[i] == 0.0)
      CHECK(g[i] <= 1e-9 * row_max);
    else
      CHECK(test::relative(g[i] * scale, memo.local[i]) < 0.01);
  }
}

const BudgetRowd& row(const std::vector<BudgetRowd>& rows, const std::string& group,
                      const std::string& coefficient) {
  for (const BudgetRowd& r : rows)
    if (group_name(r.group) == group && r.coefficient == coefficient) return r;
  FAIL("no row " << group << "," << coefficient);
  return rows.front();
}

}  // namespace

TEST_CASE("injection conditions of the nominal trajectory (memo section 4.2)", "[paper]") {
  const io::Config& cfg = test::nominal_config();
  const Missiond& m = cfg.mission();
  const Propagationd p = propagate(m, std::vector<Sourced>{}, cfg.integration.step_s);
  const InjectionSummary<double> s =
      summarize_injection(m.launch(), p.nominal, p.time_s, m.constants.mu_m3_s2, m.constants.earth_radius_m);
  CHECK(p.time_s == Approx(810.0));
  // Memo: altitude 1000 km (bar: within 5 km).
  CHECK(std::abs(s.altitude_m / 1e3 - 1000.0) < 5.0);
  // Memo: local horizontal velocity 7348.8 m/s (bar: within 0.3 %).
  CHECK(test::relative(s.horizontal_velocity_m_s, 7348.8) < 0.003);
  // Memo: range angle 28.1 deg (bar: within 0.2 deg).
  CHECK(std::abs(s.range_angle_rad * units::deg_per_rad - 28.1) < 0.2);
  // Memo: horizontal range 3122.1 km; R_e times the range angle, so it
  // follows the range-angle bar: 0.2 deg is 22 km at R_e.
  CHECK(std::abs(s.range_m / 1e3 - 3122.1) < 22.0);
  // Memo: eccentricity 0.0020. docs/reproduction.md sets no bar; the model's orbit is
  // near-circular, e well below 0.01.
  CHECK(s.eccentricity < 0.01);
}

TEST_CASE("Table 3: injection-error gradients per unit coefficient", "[paper]") {
  // Memo Table 3; rows 4-7 carry the x10^3 multiplier, applied here as 1e-3.
  const std::array<MemoRow, 7> table3{{
      {"gyro", "e0", {13.251, 3.045, 11.929, 1.674, 1.911, 2.212}, 0, 0},
      {"gyro", "e1", {0, 0, 10.148, 0, 0, 1.921}, 0, 0},
      {"gyro", "e2", {0, 0, 38.563, 0, 0, 7.712}, 0, 0},
      {"gyro", "scale_factor", {9.268, 4.053, 0, 2.271, 3.008, 0}, 0, 0},
      {"accelerometer", "bias", {9.145, 6.484, 7.067, 3.399, 2.854, 3.027}, 0, 0},
      {"accelerometer", "pulse_rebalance", {9.374, 4.120, 0, 5.080, 1.541, 0}, 0, 0},
      {"accelerometer", "scale_factor", {9.374, 4.120, 0, 5.080, 1.541, 0}, 0, 0},
  }};
  const io::Config& cfg = test::nominal_config();
  const std::vector<BudgetRowd> rows = sensitivity(cfg.mission(), cfg.instruments, cfg.integration.step_s);
  REQUIRE(rows.size() == 8);  // the memo's seven and the (unconfigured) misalignment
  for (std::size_t i = 0; i < table3.size(); ++i) {
    const BudgetRowd& r = row(rows, table3[i].group, table3[i].coefficient);
    check_local(r, table3[i], i < 3 ? 1.0 : 1e-3);
  }
}

TEST_CASE("Table 5: the budget of the GG87 gyro and GG116 accelerometer", "[paper]") {
  // Memo Table 5 (dH in km, E in 10^-3). e1's dRc is 1.921, not the printed
  // 2.881: Table 3 (1.921 per unit at e1 = 1) and the gyro total (2.253,
  // which needs 1.921) show the printed value is a misprint (docs/reproduction.md).
  const std::array<MemoRow, 10> table5{{
      {"gyro", "e0", {1.325, 0.304, 1.193, 0.167, 0.191, 0.221}, 1.541, 0.209},
      {"gyro", "e1", {0, 0, 10.148, 0, 0, 1.921}, 0.014, 0.002},
      {"gyro", "e2", {0, 0, 5.784, 0, 0, 1.157}, 0.004, 0.001},
      {"gyro", "scale_factor", {4.634, 2.027, 0, 1.136, 1.504, 0}, 6.990, 0.947},
      {"gyro", "total", {4.820, 2.050, 11.741, 1.148, 1.516, 2.253}, 7.158, 0.969},
      {"accelerometer", "bias", {0.915, 0.648, 0.707, 0.340, 0.285, 0.303}, 1.882, 0.255},
      {"accelerometer", "pulse_rebalance", {0.937, 0.412, 0, 0.508, 0.154, 0}, 1.634, 0.221},
      {"accelerometer", "scale_factor", {4.687, 2.060, 0, 2.540, 0.770, 0}, 8.182, 1.108},
      {"accelerometer", "total", {4.867, 2.199, 0.707, 2.613, 0.835, 0.303}, 8.553, 1.158},
      {"all", "total", {6.849, 3.006, 11.763, 2.854, 1.731, 2.273}, 11.153, 1.510},
  }};
  const io::Config& cfg = test::nominal_config();
  const std::vector<BudgetRowd> rows = budget(cfg.mission(), cfg.instruments, cfg.integration.step_s);
  REQUIRE(rows.size() == 12);  // with the misalignment row and alignment,total, both zero here
  for (const MemoRow& memo : table5) {
    const BudgetRowd& r = row(rows, memo.group, memo.coefficient);
    check_local(r, memo, 1.0);
    INFO(memo.group << "," << memo.coefficient << ": dH " << r.dH_m / 1e3 << " km (memo " << memo.dH_km
                    << "), E " << r.E * 1e3 << "e-3 (memo " << memo.E_1e3 << "e-3)");
    const bool cross_track_only = memo.local[0] == 0 && memo.local[1] == 0 && memo.local[3] == 0;
    if (cross_track_only) {
      // The memo's 0.014 / 0.004 km are second-order effects; the linear
      // orbit error of docs/model.md section 6 has no cross-track term, so it is 0.
      CHECK(r.dH_m < 1e-9 * r.dr_m(2));
      CHECK(r.E < 1e-12);
    } else {
      CHECK(test::relative(r.dH_m / 1e3, memo.dH_km) < 0.02);
      CHECK(test::relative(r.E * 1e3, memo.E_1e3) < 0.02);
    }
  }
}
