// Budget rows, totals and tables: linearity (the memo's eqs. 30-35),
// RSS composition (eq. 27) and the per-unit tables.

#include "support.hpp"

#include <catch2/catch.hpp>

#include <map>
#include <string>

using namespace strapdown;

namespace {
const char* const config_files[] = {"configs/nominal.yaml", "configs/three_stage_roll_yaw.yaml"};

void check_scaled(const BudgetRowd& big, const BudgetRowd& small, double factor, double tol) {
  INFO(big.group << "," << big.coefficient);
  CHECK((big.dv_m_s - factor * small.dv_m_s).norm() <= tol * factor * small.dv_m_s.norm());
  CHECK((big.dr_m - factor * small.dr_m).norm() <= tol * factor * small.dr_m.norm());
  CHECK(std::abs(big.dH_m - factor * small.dH_m) <= tol * factor * small.dH_m);
  CHECK(std::abs(big.da_m - factor * small.da_m) <= tol * factor * small.da_m);
}
}  // namespace

TEST_CASE("doubling a coefficient doubles its row", "[physics]") {
  // The propagation is re-run at twice every value; linearity of eqs. 11-15
  // makes every row exactly twice as large, up to rounding (1e-12).
  for (const char* file : config_files) {
    const io::Config cfg = io::load_config(test::source_path(file));
    InstrumentErrorsd twice = cfg.instruments;
    for (Vector3d& v : twice.values) v *= 2.0;
    const std::vector<BudgetRowd> one = budget(cfg.mission, cfg.instruments, cfg.step_s);
    const std::vector<BudgetRowd> two = budget(cfg.mission, twice, cfg.step_s);
    for (std::size_t i = 0; i < one.size(); ++i) check_scaled(two[i], one[i], 2.0, 1e-12);
  }
}

TEST_CASE("Table 5 is Table 3 times the coefficient (eqs. 30-35)", "[physics]") {
  // The memo's package has one value per coefficient on every axis it
  // applies, so each budget row is the unit row times that value.
  const io::Config& cfg = test::nominal_config();
  const std::vector<BudgetRowd> unit = sensitivity(cfg.mission, cfg.instruments, cfg.step_s);
  const std::vector<BudgetRowd> rows = budget(cfg.mission, cfg.instruments, cfg.step_s);
  for (std::size_t i = 0; i < unit.size(); ++i) {
    const double value = rows[i].value.maxCoeff();
    if (value == 0) continue;  // misalignment: not in the memo's package
    check_scaled(rows[i], unit[i], value, 1e-9);
    CHECK(unit[i].value.maxCoeff() == 1.0);
  }
}

TEST_CASE("rows are the RSS over axes of the signed per-source errors", "[physics]") {
  for (const char* file : config_files) {
    const io::Config cfg = io::load_config(test::source_path(file));
    const std::vector<SourceImpactd> each = per_source(cfg.mission, cfg.step_s);
    REQUIRE(each.size() == 24);
    const std::vector<BudgetRowd> rows = budget(cfg.mission, cfg.instruments, cfg.step_s);
    for (std::size_t c = 0; c < coefficient_count; ++c) {
      Vector3d dv2 = Vector3d::Zero(), dr2 = Vector3d::Zero();
      for (const SourceImpactd& s : each) {
        if (static_cast<std::size_t>(s.source.coefficient) != c) continue;
        const double v = cfg.instruments.values[c](s.source.axis);
        dv2 += (v * s.dv_local_m_s).cwiseAbs2();
        dr2 += (v * s.dr_local_m).cwiseAbs2();
      }
      INFO(file << " " << rows[c].group << "," << rows[c].coefficient);
      CHECK((rows[c].dv_m_s - dv2.cwiseSqrt()).norm() <= 1e-9 * (1 + rows[c].dv_m_s.norm()));
      CHECK((rows[c].dr_m - dr2.cwiseSqrt()).norm() <= 1e-9 * (1 + rows[c].dr_m.norm()));
    }
  }
}

TEST_CASE("totals: each group RSS its rows, all RSS the groups", "[physics]") {
  const io::Config cfg = io::load_config(test::source_path("configs/three_stage_roll_yaw.yaml"));
  InstrumentErrorsd errors = cfg.instruments;
  errors[Coefficient::misalignment] << 0.01, 0.02, 0.0;  // so that every group has a row
  const std::vector<BudgetRowd> rows = budget(cfg.mission, errors, cfg.step_s);
  REQUIRE(rows.size() == 12);
  std::map<std::string, double> dH2, dVc2;
  for (std::size_t i = 0; i < 8; ++i) {
    dH2[rows[i].group] += rows[i].dH_m * rows[i].dH_m;
    dVc2[rows[i].group] += rows[i].dv_m_s(2) * rows[i].dv_m_s(2);
  }
  const char* groups[] = {"gyro", "accelerometer", "alignment"};
  double all2 = 0;
  for (int g = 0; g < 3; ++g) {
    const BudgetRowd& t = rows[8 + g];
    INFO(groups[g]);
    CHECK(t.group == groups[g]);
    CHECK(t.coefficient == "total");
    CHECK(t.dH_m > 0);
    CHECK(t.dH_m == Approx(std::sqrt(dH2[groups[g]])).epsilon(1e-14));
    CHECK(t.dv_m_s(2) == Approx(std::sqrt(dVc2[groups[g]])).epsilon(1e-14));
    all2 += t.dH_m * t.dH_m;
  }
  CHECK(rows[11].group == "all");
  CHECK(rows[11].dH_m == Approx(std::sqrt(all2)).epsilon(1e-14));
}

TEST_CASE("a coefficient that is not configured has a zero row", "[physics]") {
  const io::Config& cfg = test::nominal_config();
  InstrumentErrorsd only_bias;
  only_bias[Coefficient::bias] = cfg.instruments[Coefficient::bias];
  const std::vector<BudgetRowd> rows = budget(cfg.mission, only_bias, cfg.step_s);
  for (std::size_t i = 0; i < 8; ++i) {
    INFO(rows[i].coefficient);
    if (rows[i].coefficient == "bias") CHECK(rows[i].dH_m > 0);
    else CHECK((rows[i].dv_m_s.norm() == 0 && rows[i].dr_m.norm() == 0 && rows[i].dH_m == 0));
  }
  CHECK(rows[8].dH_m == 0);  // gyro total
}
