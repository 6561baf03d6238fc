// Random instrument errors as linear covariance (covariance.hpp): closed
// forms on a vehicle standing still, the limit of a random constant, the
// budget rows and the total covariance, and Monte Carlo with noise.

#include "strapdown/analysis/validation.hpp"
#include "support.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace strapdown;

namespace {

/// exp(A) by scaling and squaring: the Taylor series of A / 2^8, squared
/// eight times (for the |A| of about 10 here, 1e-15 relative).
Eigen::Matrix<double, 6, 6> expm(const Eigen::Matrix<double, 6, 6>& A) {
  const Eigen::Matrix<double, 6, 6> B = A / 256.0;
  Eigen::Matrix<double, 6, 6> term = Eigen::Matrix<double, 6, 6>::Identity(), sum = term;
  for (int k = 1; k <= 20; ++k) {
    term = term * B / double(k);
    sum += term;
  }
  for (int i = 0; i < 8; ++i) sum = sum * sum;
  return sum;
}

/// A package with one random term on one axis.
InstrumentErrorsd one_term(Coefficient c, int axis, double value, double tau_s = 0) {
  InstrumentErrorsd e;
  e[c](axis) = value * si_per_unit(c, Constantsd{}.g0_m_s2);  // value in its config unit
  e.tau(c).setConstant(tau_s);
  return e;
}

/// The covariance of the single term of `e`.
Matrix6<double> covariance_of(const SampledTrajectoryd& tr, const InstrumentErrorsd& e, double step_s) {
  const RandomCovariance<double> rc = random_covariance(tr, e, step_s);
  REQUIRE(rc.terms.size() == 1);
  return rc.terms[0].covariance;
}


}  // namespace

TEST_CASE("standing still for an hour: white, Gauss-Markov and random-walk errors (closed forms)", "[physics]") {
  // About a point at rest at radius Re (test_sampled.cpp's closed forms),
  // ws^2 = mu/Re^3, g = |f| = mu/Re^2, and a horizontal axis obeys
  // dx'' = -ws^2 dx + u with u the horizontal acceleration error. Then
  //   dx(t) = int sin(ws (t-s))/ws u(s) ds,  dvx(t) = int cos(ws (t-s)) u(s) ds.
  // - VRW, white u of PSD q along x (Gelb, Applied Optimal Estimation,
  //   sec. 3.8: Var int h n = q int h^2):
  //     Var dx = q/ws^2 (t/2 - sin(2 ws t)/(4 ws)), Var dvx = q (t/2 + sin(2 ws t)/(4 ws)).
  // - ARW about x, white rate noise of PSD q: the tilt psi = int n turns
  //   f = g z into u_y = -g psi (as the drift of test_sampled.cpp), so
  //   dy(t) = -g int n(r) (1 - cos ws (t-r))/ws^2 dr and
  //     Var dy = q g^2/ws^4 (3t/2 - 2 sin(ws t)/ws + sin(2 ws t)/(4 ws)),
  //     Var dvy = q g^2/ws^2 (t/2 - sin(2 ws t)/(4 ws)).
  // - Rate random walk about x, psi = int b, b = int n (PSD q):
  //   dy(t) = -g/ws^2 int n(r) ((t-r) - sin(ws (t-r))/ws) dr, so
  //     Var dy = q g^2/ws^4 (t^3/3 - 2 (sin(ws t)/ws^3 - t cos(ws t)/ws^2) + (t/2 - sin(2 ws t)/(4 ws))/ws^2).
  // - Gauss-Markov accelerometer bias along x (sigma, tau), stationary:
  //   the augmented LTI system (dx, dvx, b)' = F (dx, dvx, b) + (0, 0, w),
  //   F = [0 1 0; -ws^2 0 1; 0 0 -1/tau], w of PSD 2 sigma^2/tau, from
  //   P0 = diag(0, 0, sigma^2), integrated exactly by Van Loan's matrix
  //   exponential (Van Loan 1978, "Computing integrals involving the matrix
  //   exponential"): exp([-F Q; 0 F'] d) = [. E12; 0 E22], Phi = E22',
  //   P(t + d) = Phi P(t) Phi' + Phi E12. Independent of the tool's adjoint form.
  // Agreement 1e-4 (the bar set for the quadrature) at a 1 s step.
  const double T = 3600.0, h = 1.0;
  const SampledTrajectoryd still = test::standing_still(T);
  const Constantsd& k = still.constants;
  const double ws = std::sqrt(k.mu_m3_s2 / std::pow(k.earth_radius_m, 3)), g = ws * ws * k.earth_radius_m;
  const double s2 = std::sin(2 * ws * T) / (4 * ws);

  SECTION("velocity random walk along x") {
    const double vrw = 0.05;  // m/s/sqrt(h)
    const double q = std::pow(vrw / 60, 2);
    const Matrix6<double> P = covariance_of(still, one_term(Coefficient::vrw, 0, vrw), h);
    CHECK(P(0, 0) == Approx(q / (ws * ws) * (T / 2 - s2)).epsilon(1e-4));
    CHECK(P(3, 3) == Approx(q * (T / 2 + s2)).epsilon(1e-4));
    CHECK(std::abs(P(1, 1)) + std::abs(P(4, 4)) < 1e-12 * P(0, 0));  // nothing on y
  }
  SECTION("angle random walk about x") {
    const double arw = 0.1;  // deg/sqrt(h)
    const double q = std::pow(arw * units::rad_per_deg / 60, 2);
    const Matrix6<double> P = covariance_of(still, one_term(Coefficient::arw, 0, arw), h);
    const double var_dy = q * g * g / std::pow(ws, 4) * (1.5 * T - 2 * std::sin(ws * T) / ws + s2);
    CHECK(P(1, 1) == Approx(var_dy).epsilon(1e-4));
    CHECK(P(4, 4) == Approx(q * g * g / (ws * ws) * (T / 2 - s2)).epsilon(1e-4));
    CHECK(std::abs(P(0, 0)) < 1e-12 * P(1, 1));
  }
  SECTION("rate random walk about x") {
    const double rrw = 0.5;  // deg/h/sqrt(h)
    const double q = std::pow(rrw * units::rad_s_per_deg_h / 60, 2);
    const Matrix6<double> P = covariance_of(still, one_term(Coefficient::rate_random_walk, 0, rrw), h);
    const double var_dy = q * g * g / std::pow(ws, 4) *
                          (T * T * T / 3 - 2 * (std::sin(ws * T) / std::pow(ws, 3) - T * std::cos(ws * T) / (ws * ws)) +
                           (T / 2 - s2) / (ws * ws));
    CHECK(P(1, 1) == Approx(var_dy).epsilon(1e-4));
  }
  SECTION("Gauss-Markov accelerometer bias along x") {
    for (const double tau : {60.0, 600.0, 6000.0}) {
      const double sigma_ug = 30.0, sigma = sigma_ug * 1e-6 * k.g0_m_s2;
      Eigen::Matrix3d F;
      F << 0, 1, 0, -ws * ws, 0, 1, 0, 0, -1 / tau;
      Eigen::Matrix3d Q = Eigen::Matrix3d::Zero();
      Q(2, 2) = 2 * sigma * sigma / tau;
      // Van Loan over 10 s, applied 360 times (exact for an LTI system;
      // e^(t/tau) over the whole hour would swamp the double's digits).
      const double d = 10.0;
      Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Zero();
      A.topLeftCorner<3, 3>() = -F * d;
      A.topRightCorner<3, 3>() = Q * d;
      A.bottomRightCorner<3, 3>() = F.transpose() * d;
      const Eigen::Matrix<double, 6, 6> E = expm(A);
      const Eigen::Matrix3d Phi = E.bottomRightCorner<3, 3>().transpose(), Qd = Phi * E.topRightCorner<3, 3>();
      Eigen::Matrix3d exact = Eigen::Vector3d(0, 0, sigma * sigma).asDiagonal();
      for (int i = 0; i < int(T / d); ++i) exact = Phi * exact * Phi.transpose() + Qd;
      const Matrix6<double> P =
          covariance_of(still, one_term(Coefficient::accel_bias_instability, 0, sigma_ug, tau), h);
      INFO("tau " << tau);
      CHECK(P(0, 0) == Approx(exact(0, 0)).epsilon(1e-4));
      CHECK(P(3, 3) == Approx(exact(1, 1)).epsilon(1e-4));
      CHECK(P(0, 3) == Approx(exact(0, 1)).epsilon(1e-4));
    }
  }
}

TEST_CASE("a Gauss-Markov bias of endless correlation is the memo's constant bias", "[physics]") {
  // With tau -> infinity b is one random constant of variance sigma^2, so
  // its covariance is sigma^2 y y' with y the deterministic error of a bias
  // of one sigma (the memo's e0 for the gyros, eB for the accelerometers),
  // computed by the propagation of eqs. 11-15: a check of both channels of
  // the adjoint form against the source equations, on the memo's flight.
  // Bar 1e-5 (trapezoidal rule at the RK4 step against RK4).
  const io::Config& cfg = test::nominal_config();
  const double step_s = test::flight_step(0.02), tau = 1e13;
  struct Pair {
    Coefficient random, constant;
    double random_value, constant_value;
  };
  for (const Pair p : {Pair{Coefficient::gyro_bias_instability, Coefficient::drift, 0.1, 0.1},
                       Pair{Coefficient::accel_bias_instability, Coefficient::bias, 100.0, 1e-4}}) {
    for (int axis = 0; axis < 3; ++axis) {
      const Propagationd prop = propagate(cfg.mission(), {test::source(p.constant, axis, p.constant_value)}, step_s);
      const Matrix6<double> expected = outer_covariance(prop.errors[0].dr_i, prop.errors[0].dv_i);
      const RandomCovariance<double> rc =
          random_covariance(cfg.mission(), one_term(p.random, axis, p.random_value, tau), step_s);
      INFO(group_name(info(p.random).group) << " axis " << axis);
      CHECK((rc.terms.at(0).covariance - expected).norm() < 1e-5 * expected.norm());
    }
  }
}

TEST_CASE("the quadrature nodes 0.05 s apart agree with nodes at every RK4 step to 1e-5", "[physics]") {
  // covariance_quadrature_s against the trapezoidal rule on every 0.01 s
  // step of the memo's flight, every kind of term on every axis.
  const io::Config& cfg = test::nominal_config();
  InstrumentErrorsd e;
  e[Coefficient::arw].setConstant(0.1);
  e[Coefficient::gyro_bias_instability].setConstant(0.5);
  e.tau(Coefficient::gyro_bias_instability).setConstant(30.0);
  e[Coefficient::rate_random_walk].setConstant(1.0);
  e[Coefficient::vrw].setConstant(0.02);
  e[Coefficient::accel_bias_instability].setConstant(50.0);
  e.tau(Coefficient::accel_bias_instability).setConstant(300.0);
  e = test::in_si(e);
  const double step_s = test::sanitized ? 0.02 : 0.01;
  const RandomCovariance<double> coarse = random_covariance(cfg.mission(), e, step_s);
  const RandomCovariance<double> fine = random_covariance(cfg.mission(), e, step_s, step_s);
  REQUIRE(coarse.terms.size() == 15);
  for (std::size_t i = 0; i < 15; ++i) {
    INFO(group_name(info(coarse.terms[i].coefficient).group) << "," << info(coarse.terms[i].coefficient).name << " axis "
                                                     << coarse.terms[i].axis);
    const Matrix6<double>& a = coarse.terms[i].covariance;
    const Matrix6<double>& b = fine.terms[i].covariance;
    CHECK((a - b).norm() < 1e-5 * b.norm());
    CHECK(b.norm() > 0);
  }
}

TEST_CASE("with RK4 the random terms ride in the sources' pass, changing nothing", "[physics]") {
  // budget() with RK4 takes the sources and the random terms from one pass
  // (propagate_with_covariance): the deterministic rows are those of the
  // package without its random terms, and the random rows those of
  // random_covariance alone. Not to the bit: with random terms the
  // transition matrix is also integrated through the covariance's nodes
  // (every 0.05 s), which moves the sources' last bits (bar 1e-13; 1e-12
  // for da, a difference of larger terms).
  const io::Config& cfg = test::nominal_config();
  InstrumentErrorsd e = cfg.instruments;
  const double g0 = cfg.constants().g0_m_s2;
  e[Coefficient::arw].setConstant(0.1 * si_per_unit(Coefficient::arw, g0));  // deg/sqrt(h)
  e[Coefficient::accel_bias_instability].setConstant(50.0 * si_per_unit(Coefficient::accel_bias_instability, g0));  // ug
  e.tau(Coefficient::accel_bias_instability).setConstant(300.0);
  const double step_s = 0.05;
  const std::vector<BudgetRowd> with = budget(cfg.mission(), e, step_s), without = budget(cfg.mission(), cfg.instruments, step_s);
  REQUIRE(with.size() == without.size() + 2);
  for (std::size_t i = 0; i < 8; ++i) {  // gyro arw after row 3, accelerometer bias_instability after row 6
    const BudgetRowd& w = with[i < 4 ? i : i < 7 ? i + 1 : i + 2];
    INFO(group_name(without[i].group) << "," << without[i].coefficient);
    CHECK(w.coefficient == without[i].coefficient);
    CHECK((w.dv_m_s - without[i].dv_m_s).norm() <= 1e-13 * without[i].dv_m_s.norm());
    CHECK((w.dr_m - without[i].dr_m).norm() <= 1e-13 * without[i].dr_m.norm());
    INFO("da " << w.da_m << " against " << without[i].da_m);
    CHECK(std::abs(w.da_m - without[i].da_m) <= 1e-12 * without[i].da_m);
  }
  const RandomCovariance<double> alone = random_covariance(cfg.mission(), e, step_s);
  const auto [prop, random] = propagate_with_covariance(cfg.mission(), sources(e), e, step_s);
  REQUIRE(random.terms.size() == alone.terms.size());
  for (std::size_t i = 0; i < alone.terms.size(); ++i)
    CHECK((random.terms[i].covariance - alone.terms[i].covariance).norm() <= 1e-14 * alone.terms[i].covariance.norm());
  CHECK(prop.errors.size() == sources(e).size());
}

TEST_CASE("random rows: 1 sigma of the covariance, dH by the memo's formula, in the totals", "[physics]") {
  const io::Config cfg = test::memo_with(
      "instruments:\n"
      "  gyro: {drift_deg_h: [0.1, 0.1, 0.1], arw_deg_rt_h: [0.1, 0.1, 0.1]}\n"
      "  accelerometer: {vrw_m_s_rt_h: [0.02, 0.02, 0.02], bias_instability_ug: [50, 50, 50],"
      " bias_correlation_s: [300, 300, 300]}\n");
  const double step_s = 0.05;
  const std::vector<BudgetRowd> rows = budget(cfg.mission(), cfg.instruments, step_s);
  const RandomCovariance<double> rc = random_covariance(cfg.mission(), cfg.instruments, step_s);
  REQUIRE(rc.terms.size() == 9);
  const auto row = [&](const std::string& group, const std::string& name) {
    for (const BudgetRowd& r : rows)
      if (group_name(r.group) == group && r.coefficient == name) return r;
    FAIL("no row " << group << "," << name);
    return BudgetRowd{};
  };
  const BudgetRowd arw = row("gyro", "arw");
  // Local frame at injection: the components are the roots of L P L'.
  const Matrix3d L = local_frame(rc.nominal.r_i, rc.nominal.v_i);
  const Matrix6<double> P = rc.sum(Coefficient::arw);
  const Matrix3d Prr = L * P.topLeftCorner<3, 3>() * L.transpose(), Pvv = L * P.bottomRightCorner<3, 3>() * L.transpose();
  for (int i = 0; i < 3; ++i) {
    CHECK(arw.dr_m(i) == Approx(std::sqrt(Prr(i, i))).epsilon(1e-12));
    CHECK(arw.dv_m_s(i) == Approx(std::sqrt(Pvv(i, i))).epsilon(1e-12));
  }
  const double V = rc.nominal.v_i.norm(), r = rc.nominal.r_i.norm();
  CHECK(arw.E == Approx(std::hypot(arw.dv_m_s(0) / V, 2 * arw.dv_m_s(1) / V + arw.dr_m(0) / r)).epsilon(1e-12));
  CHECK(arw.dH_m == Approx(r * arw.E).epsilon(1e-12));
  CHECK(arw.value == Vector3d::Constant(0.1 * si_per_unit(Coefficient::arw, cfg.constants().g0_m_s2)));  // SI
  CHECK(io::format_in_unit(arw.value(0), arw.si_per_unit) == "0.1");  // as the CSV writes it
  CHECK(arw.unit == "deg/sqrt(h)");
  // Rows for the configured terms only; the memo's rows stay.
  CHECK(rows.size() == 8 + 3 + 4);
  const BudgetRowd gyro = row("gyro", "total"), e0 = row("gyro", "e0");
  CHECK(gyro.dv_m_s(0) == Approx(std::hypot(e0.dv_m_s(0), arw.dv_m_s(0))).epsilon(1e-12));
  // The total covariance: its diagonal's roots are the all,total components
  // (every deterministic source as y y', every random term's P).
  const Matrix6<double> total = injection_covariance(cfg.mission(), cfg.instruments, Rk4Propagatord{step_s});
  const BudgetRowd all = rows.back();
  for (int i = 0; i < 3; ++i) {
    CHECK(std::sqrt(total(i, i)) == Approx(all.dr_m(i)).epsilon(1e-9));
    CHECK(std::sqrt(total(3 + i, 3 + i)) == Approx(all.dv_m_s(i)).epsilon(1e-9));
  }
  CHECK((total - total.transpose()).norm() <= 1e-12 * total.norm());
}

TEST_CASE("Monte Carlo with noise sequences matches the linear covariance (tactical preset)", "[physics]") {
  // The HG1700 preset's random terms (configs/imu/hg1700.yaml: ARW 0.125
  // deg/sqrt(h), VRW 0.065 ft/s/sqrt(h)) on the memo's vehicle, each alone
  // and both together: N = 1000 nonlinear flights with the noise held over
  // each 0.05 s RK4 step, against the 1-sigma rows at the same step. The
  // sample RMS of N Gaussian draws spreads by 1/sqrt(2N) = 2.2 %; the
  // bar is 10 %.
  // dH and E are compared with their exact RMS (test::expected_rms).
  // Both terms together also in single precision, the same bar.
  // Under the sanitizers (ten times slower) both terms together only, N =
  // 60 at 0.1 s: spread 9 %, bar 40 %, which still catches a wrong unit,
  // axis or PSD convention (a factor 2 in the PSD is 41 % in the RMS).
  const std::size_t n = test::sanitized ? 60 : 1000;
  const double bar = test::sanitized ? 0.40 : 0.10, step_s = test::sanitized ? 0.1 : 0.05;
  const io::Config preset = test::load_config(test::source_path("configs/memo_hg1700.yaml"));
  REQUIRE(preset.instruments.configured(Coefficient::arw));
  REQUIRE(preset.instruments.configured(Coefficient::vrw));
  for (const bool with_arw : {true, false})
    for (const bool with_vrw : {true, false}) {
      if (!with_arw && !with_vrw) continue;
      if (test::sanitized && !(with_arw && with_vrw)) continue;
      io::Config cfg = preset;  // the preset's random terms only
      cfg.instruments = InstrumentErrorsd{};
      if (with_arw) cfg.instruments[Coefficient::arw] = preset.instruments[Coefficient::arw];
      if (with_vrw) cfg.instruments[Coefficient::vrw] = preset.instruments[Coefficient::vrw];
      const MonteCarlo mc = monte_carlo(cfg.mission(), cfg.instruments, n, 20261214, step_s);
      const BudgetRowd linear = budget(cfg.mission(), cfg.instruments, step_s).back();
      const RandomCovariance<double> rc = random_covariance(cfg.mission(), cfg.instruments, step_s);
      const BudgetRowd expected = test::expected_rms(linear, rc.total(), rc.nominal);
      std::vector<std::pair<const char*, BudgetRowd>> runs = {{"double", mc.rms}};
      if (with_arw && with_vrw) {  // and the same samples in single precision (integration.monte_carlo: single)
        const TruthTrack track = record_truth(cfg.mission(), step_s);
        runs.emplace_back("single", sample_rms(monte_carlo_samples(cfg.mission(), track.end, cfg.instruments, 20261214,
                                                                   0, n, step_s, 0, {}, Frame::local, &track)));
      }
      for (const auto& [arithmetic, rms] : runs) {
        const ErrorColumns<double> ratio = column_ratio(rms, expected);
        int checked = 0;
        INFO("arw " << with_arw << ", vrw " << with_vrw << ", " << arithmetic);
        for (std::size_t c = 0; c < column_count; ++c) {
          if (column_value(expected, c) == 0) continue;
          INFO(columns()[c].name << ": ratio " << column_value(ratio, c));
          CHECK(std::abs(column_value(ratio, c) - 1) < bar);
          ++checked;
        }
        CHECK(checked >= 9);
      }
    }
}

TEST_CASE("Monte Carlo with noise is bit-identical for a seed whatever the thread count", "[physics]") {
  const io::Config cfg = test::memo_with(
      "instruments:\n"
      "  gyro: {arw_deg_rt_h: [0.1, 0.1, 0.1], rate_random_walk_deg_h_rt_h: [1, 1, 1],"
      " bias_instability_deg_h: [1, 1, 1], bias_correlation_s: [100, 100, 100]}\n"
      "  accelerometer: {vrw_m_s_rt_h: [0.02, 0.02, 0.02], bias_instability_ug: [50, 50, 50],"
      " bias_correlation_s: [300, 300, 300]}\n");
  const MonteCarlo one = monte_carlo(cfg.mission(), cfg.instruments, 4, 7, 0.1, 1);
  const MonteCarlo two = monte_carlo(cfg.mission(), cfg.instruments, 4, 7, 0.1, 2);
  for (std::size_t i = 0; i < 4; ++i) {
    CHECK(one.samples[i].dr_m == two.samples[i].dr_m);
    CHECK(one.samples[i].dv_m_s == two.samples[i].dv_m_s);
  }
  CHECK(one.samples[0].dr_m != one.samples[1].dr_m);  // each sample its own noise
  // Without a stream a package with random terms is not flown.
  CHECK_THROWS_AS(fly_indicated(cfg.mission(), cfg.instruments, 0.1), std::invalid_argument);
}
