// A datasheet's deterministic terms (misalignment, g-sensitivity, second
// order): how they enter, their budget rows and tables, and the nonlinear
// cross-check.

#include "strapdown/io/csv.hpp"
#include "strapdown/analysis/validation.hpp"
#include "support.hpp"

#include <catch2/catch.hpp>

#include <string>

using namespace strapdown;

namespace {

const char* const datasheet_package =
    "instruments:\n"
    "  gyro: {misalignment_mrad: [[0, 1, -1], [1, 0, 1], [-1, 1, 0]],"
    " g_sensitivity_deg_h_g: [[1, 0.5, 0.5], [0.5, 1, 0.5], [0.5, 0.5, 1]]}\n"
    "  accelerometer: {misalignment_mrad: [[0, 0.5, 0.5], [-0.5, 0, 0.5], [0.5, -0.5, 0]],"
    " second_order_ug_g2: [50, 50, 50]}\n";

}  // namespace

TEST_CASE("a datasheet's terms enter as their equations say", "[physics]") {
  // docs/model.md section 4: dw_i += m_ij w_j + G_ij f_j/g0,
  // df_i += m_ij f_j + K2_i 1e-6 g0 (f_i/g0)^2.
  const double g0 = 9.80665;
  const Vector3d w(0.01, 0.02, 0.03), f(2.5 * g0, 0.1, -0.2);
  const auto one = [&](Coefficient c, int axis, int input, double v) {
    Sourced s = test::source(c, axis, v, g0);
    s.input = input;
    return output_errors(s, w, f, thrust_axis);
  };
  CHECK(one(Coefficient::gyro_misalignment, 0, 1, 1e-3).dw_b.isApprox(Vector3d(1e-3 * 0.02, 0, 0)));
  CHECK(one(Coefficient::gyro_misalignment, 2, 0, 1e-3).dw_b.isApprox(Vector3d(0, 0, 1e-3 * 0.01)));
  CHECK(one(Coefficient::g_sensitivity, 1, 0, 2.0).dw_b.isApprox(Vector3d(0, 2.0 * units::rad_s_per_deg_h * 2.5, 0)));
  CHECK(one(Coefficient::g_sensitivity, 1, 2, 2.0).dw_b.isApprox(Vector3d(0, 2.0 * units::rad_s_per_deg_h * -0.2 / g0, 0)));
  CHECK(one(Coefficient::accel_misalignment, 1, 0, 5e-4).df_b.isApprox(Vector3d(0, 5e-4 * 2.5 * g0, 0)));
  CHECK(one(Coefficient::second_order, 0, -1, 50.0).df_b.isApprox(Vector3d(50e-6 * g0 * 6.25, 0, 0)));
  CHECK(one(Coefficient::second_order, 2, -1, 50.0).df_b.isApprox(Vector3d(0, 0, 50e-6 * g0 * std::pow(0.2 / g0, 2))));
  CHECK(one(Coefficient::gyro_misalignment, 0, 1, 1e-3).df_b.isZero(0));
  CHECK(one(Coefficient::second_order, 0, -1, 50.0).dw_b.isZero(0));
}

TEST_CASE("a 3x3 term's sources are its non-zero elements, labelled output then input axis", "[physics]") {
  const io::Config cfg = test::memo_with(datasheet_package);
  const std::vector<Sourced> src = sources(cfg.instruments);
  CHECK(src.size() == 6 + 9 + 6 + 3);
  CHECK(src.front().coefficient == Coefficient::gyro_misalignment);
  CHECK(src.front().axis == 0);
  CHECK(src.front().input == 1);
  CHECK(src.front().value == Approx(1e-3).epsilon(1e-15));  // mrad -> rad
  CHECK(io::axis_label(src.front()) == "xy");
  CHECK(io::axis_label(Sourced{Coefficient::drift, 2, 1.0}) == "z");
  for (const Sourced& s : src)
    if (s.coefficient == Coefficient::gyro_misalignment || s.coefficient == Coefficient::accel_misalignment)
      CHECK(s.axis != s.input);
}

TEST_CASE("the datasheet's deterministic terms against the nonlinear equations: rel_diff < 1e-3", "[physics]") {
  // The bar, each element at its configured value (1 mrad, 1 deg/h/g,
  // 0.5 mrad, 50 ug/g^2) on the memo's vehicle. An element with no input
  // in this planar flight (a misalignment onto the roll or yaw rate, which
  // stay 0) has zero error both ways.
  const io::Config cfg = test::memo_with(datasheet_package);
  const double step_s = test::flight_step(cfg.integration.step_s);
  const std::vector<ValidationRow> rows =
      validation(cfg.mission(), cfg.instruments, Rk4Propagatord{step_s}, step_s, {1.0});
  REQUIRE(rows.size() == 24);
  int live = 0;
  for (const ValidationRow& r : rows) {
    INFO(group_name(info(r.source.coefficient).group) << "," << info(r.source.coefficient).name << " "
                                              << io::axis_label(r.source) << " rel_diff " << r.rel_diff);
    if (r.linear_dr_m == 0) {
      CHECK(r.nonlinear_dr_m == 0);
      continue;
    }
    CHECK(r.rel_diff < 1e-3);
    ++live;
  }
  // Live in the memo's planar flight (w = (0, w_y, 0), f = (f_x, 0, 0)): the
  // gyro misalignments onto w_y (xy, zy), the g-sensitivities to f_x (xx,
  // yx, zx), the accelerometer misalignments onto f_x (yx, zx), and the
  // second order along x.
  CHECK(live == 8);
}

TEST_CASE("a 3x3 term's row is the RSS over its elements, sensitivity and per-source per unit", "[physics]") {
  const io::Config cfg = test::memo_with(datasheet_package);
  const double step_s = 0.05;
  const std::vector<BudgetRowd> rows = budget(cfg.mission(), cfg.instruments, step_s);
  REQUIRE(rows.size() == 8 + 4 + 4);  // the memo's rows, four new ones, the totals
  const std::vector<SourceImpactd> each = per_source(cfg.mission(), cfg.instruments, Rk4Propagatord{step_s});
  REQUIRE(each.size() == 24 + 6 + 9 + 6 + 3);
  const std::vector<BudgetRowd> unit = sensitivity(cfg.mission(), cfg.instruments, step_s);
  REQUIRE(unit.size() == 12);
  for (std::size_t i = 0; i < 12; ++i) {
    const BudgetRowd& r = rows[i];
    if (std::size_t(r.term) < memo_coefficient_count) continue;
    INFO(group_name(r.group) << "," << r.coefficient);
    Vector3d dv2 = Vector3d::Zero(), dr2 = Vector3d::Zero();
    for (const SourceImpactd& s : each) {
      if (s.source.coefficient != r.term) continue;
      // per_source is per unit of the term's unit (si_per_unit in SI).
      const double v = cfg.instruments.at(r.term, s.source.axis, s.source.input) / r.si_per_unit;
      dv2 += (v * s.dv_m_s).cwiseAbs2();
      dr2 += (v * s.dr_m).cwiseAbs2();
    }
    CHECK((r.dv_m_s - dv2.cwiseSqrt()).norm() <= 1e-9 * r.dv_m_s.norm());
    CHECK((r.dr_m - dr2.cwiseSqrt()).norm() <= 1e-9 * r.dr_m.norm());
    CHECK(r.dv_m_s.norm() > 0);
    CHECK(unit[i].term == r.term);
    CHECK(unit[i].value.maxCoeff() / unit[i].si_per_unit == Approx(1.0));  // one unit: the CSV writes 1
  }
  // The value cells of a 3x3 row: the largest |element| of each output axis.
  CHECK(rows[4].coefficient == "misalignment");
  CHECK(rows[4].value.isApprox(Vector3d(1e-3, 1e-3, 1e-3)));
  CHECK(rows[4].unit == "rad");
}

TEST_CASE("requirements: a datasheet's terms take part, each scaled as a whole", "[physics]") {
  io::Config cfg = test::memo_with(datasheet_package);
  cfg.instruments[Coefficient::arw].setConstant(0.1);
  const std::vector<BudgetRowd> rows = budget(cfg.mission(), cfg.instruments, 0.05);
  // dRv, dVv and the cross-track dRc, dVc: the misalignments of this planar
  // flight reach only the cross-track ones.
  const std::vector<Tolerance> tol = {{3, 1000.0}, {0, 1.0}, {5, 1000.0}, {2, 1.0}};
  const Requirements req = requirements(cfg.instruments, rows, tol);
  REQUIRE(req.rows.size() == 5);
  for (const RequirementRow& r : req.rows) {
    INFO(info(r.coefficient).name << " alone_max " << r.alone_max << " configured " << r.configured);
    REQUIRE(std::isfinite(r.alone_max));
    // alone_max is the value at which the row alone meets the binding tolerance.
    InstrumentErrorsd alone;
    const double s = r.alone_max / r.configured;
    alone.matrix(r.coefficient) = s * cfg.instruments.matrix(r.coefficient);
    alone[r.coefficient] = s * cfg.instruments[r.coefficient];
    const BudgetRowd total = budget(cfg.mission(), alone, 0.05).back();
    double worst = 0;
    for (const Tolerance& t : tol) worst = std::max(worst, column_value(total, t.column) / t.value_si);
    CHECK(worst == Approx(1.0).epsilon(1e-9));
  }
}
