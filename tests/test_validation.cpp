// The linear model against the nonlinear navigation equations: per source
// over a range of scales, and Monte Carlo with all coefficients at once.

#include "strapdown/analysis/validation.hpp"
#include "support.hpp"

#include <catch2/catch.hpp>

using namespace strapdown;

TEST_CASE("validation: linear within 1e-3 at the configured values, worse as they grow", "[physics]") {
  const io::Config& cfg = test::nominal_config();
  const double step_s = test::flight_step(cfg.integration.step_s);
  const std::vector<ValidationRow> rows = validation(cfg.mission(), cfg.instruments, Rk4Propagatord{step_s}, step_s);
  REQUIRE(rows.size() == 17 * 4);  // 17 sources x scales 1, 10, 100, 1000
  for (std::size_t i = 0; i < rows.size(); i += 4) {
    const ValidationRow& one = rows[i];
    INFO(group_name(info(one.source.coefficient).group) << "," << info(one.source.coefficient).name
                                                  << " axis " << one.source.axis << " rel_diff " << one.rel_diff);
    CHECK(one.scale == 1);
    if (one.linear_dr_m == 0) {  // scale factor on a gyro axis that never turns
      CHECK(one.nonlinear_dr_m == 0);
      continue;
    }
    CHECK(one.rel_diff < 1e-3);
    for (int k = 1; k < 4; ++k) {
      INFO("scale " << rows[i + k].scale << " rel_diff " << rows[i + k].rel_diff);
      CHECK(rows[i + k].scale == 10 * rows[i + k - 1].scale);
      CHECK(rows[i + k].rel_diff > rows[i + k - 1].rel_diff);
      // Linear scaling of the prediction itself is exact.
      CHECK(rows[i + k].linear_dr_m == Approx(rows[i + k].scale * one.linear_dr_m).epsilon(1e-14));
    }
  }
}

TEST_CASE("Monte Carlo: 400 samples match the linear RSS within 15 %, in double and single precision", "[physics]") {
  // Sample RMS of N = 400 has a statistical spread of about 1/sqrt(2N) =
  // 3.5 %; the bar is 15 %. dH and E come out near 0.92: the memo's
  // formula adds the row magnitudes of 2 dVh/V and dRv/r, which overstates
  // the error when the two have opposite signs (docs/tables.md, monte-carlo).
  // Under the sanitizers (a 10x slower build) 50 samples at 0.05 s: spread
  // 10 %, bar 40 %, which still catches a wrong sign, axis or unit in the
  // sampling.
  const std::size_t n = test::sanitized ? 50 : 400;
  const double bar = test::sanitized ? 0.40 : 0.15;
  const io::Config& cfg = test::nominal_config();
  const double step_s = test::flight_step(cfg.integration.step_s);
  // The same samples in single precision (integration.monte_carlo:
  // single) hold the same bar.
  const BudgetRowd linear = budget(cfg.mission(), cfg.instruments, step_s).back();
  const TruthTrack track = record_truth(cfg.mission(), step_s);
  for (const TruthTrack* single : {static_cast<const TruthTrack*>(nullptr), &track}) {
    const BudgetRowd rms = sample_rms(monte_carlo_samples(cfg.mission(), fly_truth(cfg.mission(), step_s),
                                                          cfg.instruments, 20261213, 0, n, step_s, 0, {},
                                                          Frame::local, single));
    ErrorColumns<double> ratio = column_ratio(rms, linear);
    int checked = 0;
    for_each_column(ratio, linear, [&](double& r, double lin) {
      if (lin == 0) return;
      INFO((single ? "single" : "double") << ": ratio " << r);
      CHECK(std::abs(r - 1) < bar);
      ++checked;
    });
    CHECK(checked == 11);
  }
}

TEST_CASE("Monte Carlo is bit-identical for a seed whatever the thread count", "[physics]") {
  const io::Config& cfg = test::nominal_config();
  const MonteCarlo one = monte_carlo(cfg.mission(), cfg.instruments, 6, 42, 0.02, 1);
  const MonteCarlo two = monte_carlo(cfg.mission(), cfg.instruments, 6, 42, 0.02, 2);
  for (std::size_t i = 0; i < 6; ++i) {
    CHECK(one.samples[i].dr_m == two.samples[i].dr_m);
    CHECK(one.samples[i].dv_m_s == two.samples[i].dv_m_s);
  }
  CHECK(one.rms.dH_m == two.rms.dH_m);
  const MonteCarlo other = monte_carlo(cfg.mission(), cfg.instruments, 6, 43, 0.02, 2);
  CHECK(other.rms.dH_m != one.rms.dH_m);
}

TEST_CASE("each sample draws every configured coefficient from its own stream", "[physics]") {
  const io::Config& cfg = test::nominal_config();
  const InstrumentErrorsd a = draw_errors(cfg.instruments, 7, 3), b = draw_errors(cfg.instruments, 7, 3);
  const InstrumentErrorsd c = draw_errors(cfg.instruments, 7, 4);
  for (Coefficient k : all_coefficients()) {
    CHECK(a[k] == b[k]);
    for (int axis = 0; axis < 3; ++axis)
      if (cfg.instruments[k](axis) == 0) CHECK(a[k](axis) == 0);
  }
  CHECK(a[Coefficient::drift] != c[Coefficient::drift]);
}
