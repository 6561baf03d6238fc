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
  INFO(group_name(big.group) << "," << big.coefficient);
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
    const io::Config cfg = test::load_config(test::source_path(file));
    InstrumentErrorsd twice = cfg.instruments;
    for (Vector3d& v : twice.values) v *= 2.0;
    const std::vector<BudgetRowd> one = budget(cfg.mission(), cfg.instruments, cfg.integration.step_s);
    const std::vector<BudgetRowd> two = budget(cfg.mission(), twice, cfg.integration.step_s);
    for (std::size_t i = 0; i < one.size(); ++i) check_scaled(two[i], one[i], 2.0, 1e-12);
  }
}

TEST_CASE("an analysis without an aiding argument is the one with an empty Aiding, to the bit", "[physics]") {
  // Without the argument the aided branch is not compiled (NoAiding,
  // aiding.hpp); with an Aiding that has no sensor it is compiled and not
  // taken (the CLI's and the Python package's path). The two must be one
  // computation: every cell equal, not close.
  const io::Config cfg = test::load_config(test::source_path("configs/memo_hg1700.yaml"));
  const Aiding none;
  const double h = 0.1;
  const auto same_columns = [](const ErrorColumns<double>& a, const ErrorColumns<double>& b) {
    return a.dv_m_s == b.dv_m_s && a.dr_m == b.dr_m && a.dH_m == b.dH_m && a.E == b.E && a.da_m == b.da_m &&
           a.de == b.de && a.dplane_rad == b.dplane_rad;
  };
  const auto same_rows = [&](const std::vector<BudgetRowd>& a, const std::vector<BudgetRowd>& b) {
    REQUIRE(a.size() == b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      INFO(group_name(a[i].group) << "," << a[i].coefficient);
      CHECK(a[i].coefficient == b[i].coefficient);
      CHECK(same_columns(a[i], b[i]));
    }
  };
  same_rows(budget(cfg.mission(), cfg.instruments, h), budget(cfg.mission(), cfg.instruments, h, Frame::local, none));
  same_rows(sensitivity(cfg.mission(), cfg.instruments, h),
            sensitivity(cfg.mission(), cfg.instruments, h, Frame::local, none));
  const std::vector<SourceImpactd> a = per_source(cfg.mission(), cfg.instruments, h);
  const std::vector<SourceImpactd> b = per_source(cfg.mission(), cfg.instruments, h, Frame::local, none);
  REQUIRE(a.size() == b.size());
  REQUIRE(a.size() > 24);  // the memo's terms and the datasheet's
  for (std::size_t i = 0; i < a.size(); ++i) CHECK(same_columns(a[i], b[i]));
  CHECK(injection_covariance(cfg.mission(), cfg.instruments, h) ==
        injection_covariance(cfg.mission(), cfg.instruments, h, Frame::local, none));
  const std::vector<OrbitRowd> oa = orbit_budget(cfg.mission(), cfg.instruments, h).rows;
  const std::vector<OrbitRowd> ob = orbit_budget(cfg.mission(), cfg.instruments, h, none).rows;
  REQUIRE(oa.size() == ob.size());
  for (std::size_t i = 0; i < oa.size(); ++i)
    CHECK(((oa[i].change.array() == ob[i].change.array()) || (oa[i].change.array().isNaN() && ob[i].change.array().isNaN())).all());
}

TEST_CASE("Table 5 is Table 3 times the coefficient (eqs. 30-35)", "[physics]") {
  // The memo's package has one value per coefficient on every axis it
  // applies, so each budget row is the unit row times that value.
  const io::Config& cfg = test::nominal_config();
  const std::vector<BudgetRowd> unit = sensitivity(cfg.mission(), cfg.instruments, cfg.integration.step_s);
  const std::vector<BudgetRowd> rows = budget(cfg.mission(), cfg.instruments, cfg.integration.step_s);
  for (std::size_t i = 0; i < unit.size(); ++i) {
    const double value = rows[i].value.maxCoeff() / rows[i].si_per_unit;  // in the row's unit
    if (value == 0) continue;  // misalignment: not in the memo's package
    check_scaled(rows[i], unit[i], value, 1e-9);
    CHECK(unit[i].value.maxCoeff() == unit[i].si_per_unit);  // one unit
  }
}

TEST_CASE("rows are the RSS over axes of the signed per-source errors", "[physics]") {
  for (const char* file : config_files) {
    const io::Config cfg = test::load_config(test::source_path(file));
    const std::vector<SourceImpactd> each = per_source(cfg.mission(), cfg.integration.step_s);
    REQUIRE(each.size() == 24);
    const std::vector<BudgetRowd> rows = budget(cfg.mission(), cfg.instruments, cfg.integration.step_s);
    for (std::size_t c = 0; c < memo_coefficient_count; ++c) {
      Vector3d dv2 = Vector3d::Zero(), dr2 = Vector3d::Zero();
      for (const SourceImpactd& s : each) {
        if (static_cast<std::size_t>(s.source.coefficient) != c) continue;
        const double v = cfg.instruments.values[c](s.source.axis) / s.source.value;  // units of the source's one
        dv2 += (v * s.dv_m_s).cwiseAbs2();
        dr2 += (v * s.dr_m).cwiseAbs2();
      }
      INFO(file << " " << group_name(rows[c].group) << "," << rows[c].coefficient);
      CHECK((rows[c].dv_m_s - dv2.cwiseSqrt()).norm() <= 1e-9 * (1 + rows[c].dv_m_s.norm()));
      CHECK((rows[c].dr_m - dr2.cwiseSqrt()).norm() <= 1e-9 * (1 + rows[c].dr_m.norm()));
    }
  }
}

TEST_CASE("totals: each group RSS its rows, all RSS the groups", "[physics]") {
  const io::Config cfg = test::load_config(test::source_path("configs/three_stage_roll_yaw.yaml"));
  InstrumentErrorsd errors = cfg.instruments;
  errors[Coefficient::misalignment] << 0.01 * units::rad_per_deg, 0.02 * units::rad_per_deg, 0.0;  // every group has a row
  const std::vector<BudgetRowd> rows = budget(cfg.mission(), errors, cfg.integration.step_s);
  REQUIRE(rows.size() == 12);
  std::map<std::string, double> dH2, dVc2;
  for (std::size_t i = 0; i < 8; ++i) {
    dH2[group_name(rows[i].group)] += rows[i].dH_m * rows[i].dH_m;
    dVc2[group_name(rows[i].group)] += rows[i].dv_m_s(2) * rows[i].dv_m_s(2);
  }
  const char* groups[] = {"gyro", "accelerometer", "alignment"};
  double all2 = 0;
  for (int g = 0; g < 3; ++g) {
    const BudgetRowd& t = rows[8 + g];
    INFO(groups[g]);
    CHECK(group_name(t.group) == std::string(groups[g]));
    CHECK(t.coefficient == "total");
    CHECK(t.dH_m > 0);
    CHECK(t.dH_m == Approx(std::sqrt(dH2[groups[g]])).epsilon(1e-14));
    CHECK(t.dv_m_s(2) == Approx(std::sqrt(dVc2[groups[g]])).epsilon(1e-14));
    all2 += t.dH_m * t.dH_m;
  }
  CHECK(rows[11].group == Group::all);
  CHECK(rows[11].dH_m == Approx(std::sqrt(all2)).epsilon(1e-14));
}

TEST_CASE("a coefficient that is not configured has a zero row", "[physics]") {
  const io::Config& cfg = test::nominal_config();
  InstrumentErrorsd only_bias;
  only_bias[Coefficient::bias] = cfg.instruments[Coefficient::bias];
  const std::vector<BudgetRowd> rows = budget(cfg.mission(), only_bias, cfg.integration.step_s);
  for (std::size_t i = 0; i < 8; ++i) {
    INFO(rows[i].coefficient);
    if (rows[i].coefficient == "bias") CHECK(rows[i].dH_m > 0);
    else CHECK((rows[i].dv_m_s.norm() == 0 && rows[i].dr_m.norm() == 0 && rows[i].dH_m == 0));
  }
  CHECK(rows[8].dH_m == 0);  // gyro total
}

TEST_CASE("the inertial frame holds the same errors on other axes", "[physics]") {
  // The local frame L is orthonormal (rows u_v, u_h, u_c), so each source's
  // inertial components are L^T times its local ones, and every budget
  // row's sum of squared components (over sources and axes) is the same in
  // both frames. Rounding only: 1e-12 relative.
  const io::Config& cfg = test::nominal_config();
  const std::vector<SourceImpactd> local = per_source(cfg.mission(), cfg.integration.step_s);
  const std::vector<SourceImpactd> inertial = per_source(cfg.mission(), cfg.integration.step_s, Frame::inertial);
  const Propagationd p = Rk4Propagator<double>{cfg.integration.step_s}(cfg.mission(), std::vector<Sourced>{});
  const Matrix3d L = local_frame(p.nominal.r_i, p.nominal.v_i);
  REQUIRE(local.size() == inertial.size());
  for (std::size_t k = 0; k < local.size(); ++k) {
    INFO(info(local[k].source.coefficient).name << " axis " << local[k].source.axis);
    CHECK((L.transpose() * local[k].dv_m_s - inertial[k].dv_m_s).norm() <= 1e-12 * (1 + local[k].dv_m_s.norm()));
    CHECK((L.transpose() * local[k].dr_m - inertial[k].dr_m).norm() <= 1e-12 * (1 + local[k].dr_m.norm()));
    CHECK(inertial[k].dH_m == 0);  // the orbit columns belong to the local frame
    CHECK(inertial[k].da_m == 0);
  }
  const std::vector<BudgetRowd> a = budget(cfg.mission(), cfg.instruments, cfg.integration.step_s);
  const std::vector<BudgetRowd> b = budget(cfg.mission(), cfg.instruments, cfg.integration.step_s, Frame::inertial);
  REQUIRE(a.size() == b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    INFO(group_name(a[i].group) << "," << a[i].coefficient);
    CHECK(std::abs(a[i].dv_m_s.norm() - b[i].dv_m_s.norm()) <= 1e-12 * a[i].dv_m_s.norm());
    CHECK(std::abs(a[i].dr_m.norm() - b[i].dr_m.norm()) <= 1e-12 * a[i].dr_m.norm());
  }
}

TEST_CASE("a final velocity along R has no local frame: the error names the inertial frame", "[physics]") {
  // A vertical flight: standing still, then the budget at rest (V = 0).
  std::vector<TrajectorySampled> s(2);
  for (int i = 0; i < 2; ++i) {
    s[i].t_s = 10.0 * i;
    s[i].r_i = Vector3d(0, 0, 6378137.0);
    s[i].f_b = Vector3d(0, 0, 9.79828);  // holds the point-mass gravity at R_e
  }
  const SampledTrajectoryd still(s);
  InstrumentErrorsd e;
  e[Coefficient::bias] << 1e-4 * Constants<double>{}.g0_m_s2, 0, 0;  // 1e-4 g
  // The library says the inertial components are defined, naming neither
  // a C++ enumerator nor a CLI flag: each front end adds its own word (the
  // CLI "use --frame inertial", test_cli; Python "use frame='inertial'",
  // python/tests/test_trajectory.py). Issue 43 changed this from naming
  // Frame::inertial.
  CHECK_THROWS_AS(budget(still, e, 0.1), FrameError);
  CHECK_THROWS_WITH(budget(still, e, 0.1), Catch::Contains("the inertial components are not") &&
                                               !Catch::Contains("Frame::") && !Catch::Contains("--"));
  const std::vector<BudgetRowd> rows = budget(still, e, 0.1, Frame::inertial);
  // A 1e-4 g bias on body x (inertial x) for 10 s: dV = b t, dR = b t^2 / 2
  // to first order (gravity gradient over 10 s: relative 1e-5).
  const double b = 1e-4 * Constants<double>{}.g0_m_s2;
  CHECK(rows.back().dv_m_s(0) == Approx(b * 10).epsilon(1e-4));
  CHECK(rows.back().dr_m(0) == Approx(b * 50).epsilon(1e-4));
}

TEST_CASE("orbit table: the budget's rows, and its da is the budget's", "[physics]") {
  // orbit_budget takes the element Jacobian's da row, the budget the
  // differential of a (injection.hpp, orbit_differential): two codings of
  // one quantity, the same to rounding (1e-12). Rows in the budget's order;
  // the HG1700 preset adds random terms, whose da is 1 sigma both ways.
  for (const char* file : {"configs/memo_cape.yaml", "configs/memo_hg1700.yaml"}) {
    const io::Config cfg = test::load_config(test::source_path(file));
    const double step_s = test::flight_step(cfg.integration.step_s);
    const std::vector<BudgetRowd> b = budget(cfg.mission(), cfg.instruments, step_s);
    const std::vector<OrbitRowd> o = orbit_budget(cfg.mission(), cfg.instruments, step_s).rows;
    REQUIRE(o.size() == b.size());
    for (std::size_t i = 0; i < b.size(); ++i) {
      INFO(file << ": " << group_name(b[i].group) << "," << b[i].coefficient);
      CHECK(o[i].group == b[i].group);
      CHECK(o[i].coefficient == b[i].coefficient);
      CHECK(o[i].total == b[i].total);
      CHECK(std::abs(o[i].change(0) - b[i].da_m) <= 1e-12 * b.back().da_m);
      CHECK(o[i].change.allFinite());  // neither orbit is equatorial
    }
  }
}

TEST_CASE("orbit-element errors against the nonlinear equations", "[physics]") {
  // Each source of the Cape Canaveral case (28.5 deg N due east, rotation,
  // J2) flown by the navigation equations (fly_indicated): the elements of
  // the indicated state minus those of the true one, against the linear
  // J (dR, dV). Same step both ways, so the difference is the higher-order
  // terms: below 1e-3 of the largest linear change of that element over
  // the sources. At 1 % of the configured values: at the values
  // themselves an element whose first-order change is suppressed by the
  // geometry shows its quadratic term (gyro e1, 1 deg/h/g: da -22.6 m
  // linear, -38.3 m flown, the |dV|^2 a^2/mu term being some 14 m; docs/csv.md).
  const io::Config cfg = test::load_config(test::source_path("configs/memo_cape.yaml"));
  const double step_s = test::flight_step(cfg.integration.step_s);
  const double mu = cfg.mission().constants.mu_m3_s2, re = cfg.mission().constants.earth_radius_m;
  const std::vector<Sourced> src = sources(cfg.instruments);
  const Propagationd lin = propagate(cfg.mission(), src, step_s);
  const Eigen::Matrix<double, element_count, 6> J = element_jacobian(lin.nominal.r_i, lin.nominal.v_i, mu);
  std::vector<Elements<double>> linear, nonlinear;
  for (std::size_t k = 0; k < src.size(); ++k) {
    const double fraction = 0.01;
    Vector6<double> y;
    y << lin.errors[k].dr_i, lin.errors[k].dv_i;
    linear.push_back(fraction * J * y);
    InstrumentErrorsd one;
    one[src[k].coefficient](src[k].axis) = fraction * src[k].value;
    const IndicatedFlight<double> fl = fly_indicated(cfg.mission(), one, step_s);
    Elements<double> d = orbit_elements(fl.indicated.r_i, fl.indicated.v_i, mu, re) -
                         orbit_elements(fl.truth.r_i, fl.truth.v_i, mu, re);
    for (int i = 3; i <= 5; ++i) d(i) = std::remainder(d(i), 2 * units::pi);
    nonlinear.push_back(d);
  }
  for (int i = 0; i < element_count; ++i) {
    double scale = 0;
    for (const Elements<double>& l : linear) scale = std::max(scale, std::abs(l(i)));
    REQUIRE(scale > 0);
    for (std::size_t k = 0; k < src.size(); ++k) {
      INFO("element " << i << ", " << group_name(info(src[k].coefficient).group) << "," << info(src[k].coefficient).name
                      << " axis " << src[k].axis << ": linear " << linear[k](i) << " nonlinear " << nonlinear[k](i));
      CHECK(std::abs(nonlinear[k](i) - linear[k](i)) <= 1e-3 * scale);
    }
  }
}
