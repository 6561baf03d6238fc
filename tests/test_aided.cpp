// Aided navigation in the linear covariance (analysis/aided.hpp): a vehicle
// standing still against an exact reference written here (matrix
// exponentials over each measurement interval, Kalman updates), its
// limits, and the per-source budget through the filter's gains.

#include "strapdown/analysis/aided.hpp"
#include "strapdown/analysis/breakdown.hpp"
#include "strapdown/analysis/monte_carlo.hpp"
#include "support.hpp"

#include <catch2/catch.hpp>

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <vector>

using namespace strapdown;

namespace {

using MatrixX = Eigen::MatrixXd;
using VectorX = Eigen::VectorXd;

/// exp(A) by scaling and squaring (the Taylor series of A / 2^s to 24
/// terms, squared s times), for the small |A| d of a 1 s interval.
MatrixX exp_matrix(const MatrixX& A) {
  const double norm = A.cwiseAbs().rowwise().sum().maxCoeff();
  int s = 0;
  while (norm / std::pow(2.0, s) > 0.5) ++s;
  const MatrixX B = A / std::pow(2.0, s);
  MatrixX term = MatrixX::Identity(A.rows(), A.cols()), sum = term;
  for (int k = 1; k <= 24; ++k) {
    term = term * B / double(k);
    sum += term;
  }
  for (int i = 0; i < s; ++i) sum = sum * sum;
  return sum;
}

/// The exact reference for a vehicle standing still (support.hpp: body
/// axes inertial, R = (0, 0, Re), f = (0, 0, g)): the state (psi, dR, dV,
/// b, d) with b an accelerometer bias on every axis (constant, or
/// Gauss-Markov of time tau: b' = -b / tau + n_b, PSD 2 sigma^2 / tau) and
/// d a gyro bias (a rate random walk, d' = n_d of PSD q_rrw, from 0), the
/// error dynamics constant,
///   psi' = d + n_g,  dR' = dV,  dV' = G dR - [a x] psi + b + n_a,
/// G = ws^2 diag(-1, -1, 2), a = (0, 0, g); n_g, n_a white of PSD q_g, q_a
/// per axis. Over each interval of d the transition and the process noise
/// come from Van Loan's exponential (Van Loan 1978): exp([-F Q; 0 F'] d) =
/// [. E12; 0 E22], Phi = E22', Qd = Phi E12. Then the update of GNSS
/// position (and velocity) with variance r, the bias's gain rows zero when
/// `considered`, in the Joseph form.
struct StillReference {
  double q_g = 0, q_a = 0;       // PSDs per axis
  double bias_sigma = 0;         // prior 1 sigma of b (0: no bias)
  bool considered = false;
  double r_pos = 0, r_vel = 0;   // measurement variances (0: not measured)
  double r_att = 0;              // a star tracker's, about the body axes (= inertial here)
  double bias_tau = 0;           // b's correlation time (0: constant)
  double q_rrw = 0;              // d's PSD

  MatrixX run(double span_s, double interval_s, double gnss_until_s) const {
    const Constantsd k;
    const double ws2 = k.mu_m3_s2 / std::pow(k.earth_radius_m, 3), g = ws2 * k.earth_radius_m;
    const int n = 15;
    MatrixX F = MatrixX::Zero(n, n), Q = MatrixX::Zero(n, n);
    F.block(3, 6, 3, 3).setIdentity();
    F.block(6, 3, 3, 3) = Eigen::Vector3d(-ws2, -ws2, 2 * ws2).asDiagonal();
    F.block(6, 0, 3, 3) = -skew(Eigen::Vector3d(0, 0, g));
    F.block(6, 9, 3, 3).setIdentity();
    F.block(0, 12, 3, 3).setIdentity();
    Q.block(0, 0, 3, 3) = q_g * Eigen::Matrix3d::Identity();
    Q.block(6, 6, 3, 3) = q_a * Eigen::Matrix3d::Identity();
    Q.block(12, 12, 3, 3) = q_rrw * Eigen::Matrix3d::Identity();
    if (bias_tau > 0) {
      F.block(9, 9, 3, 3) = -Eigen::Matrix3d::Identity() / bias_tau;
      Q.block(9, 9, 3, 3) = 2 * bias_sigma * bias_sigma / bias_tau * Eigen::Matrix3d::Identity();
    }
    MatrixX A = MatrixX::Zero(2 * n, 2 * n);
    A.topLeftCorner(n, n) = -F * interval_s;
    A.topRightCorner(n, n) = Q * interval_s;
    A.bottomRightCorner(n, n) = F.transpose() * interval_s;
    const MatrixX E = exp_matrix(A);
    const MatrixX Phi = E.bottomRightCorner(n, n).transpose(), Qd = Phi * E.topRightCorner(n, n);
    MatrixX P = MatrixX::Zero(n, n);
    P.block(9, 9, 3, 3) = bias_sigma * bias_sigma * Eigen::Matrix3d::Identity();
    std::vector<int> rows;
    for (int i = 0; i < 3; ++i)
      if (r_att > 0) rows.push_back(i);
    for (int i = 0; i < 3; ++i)
      if (r_pos > 0) rows.push_back(3 + i);
    for (int i = 0; i < 3; ++i)
      if (r_vel > 0) rows.push_back(6 + i);
    MatrixX H = MatrixX::Zero(int(rows.size()), n);
    VectorX r(int(rows.size()));
    for (std::size_t i = 0; i < rows.size(); ++i) {
      H(int(i), rows[i]) = 1;
      r(int(i)) = rows[i] < 3 ? r_att : rows[i] < 6 ? r_pos : r_vel;
    }
    const int steps = int(std::lround(span_s / interval_s));
    for (int s = 1; s <= steps; ++s) {
      P = Phi * P * Phi.transpose() + Qd;
      if (rows.empty() || s * interval_s > gnss_until_s + 1e-9) continue;
      MatrixX S = H * P * H.transpose();
      S.diagonal() += r;
      MatrixX K = S.llt().solve(H * P).transpose();
      if (considered) K.middleRows(9, 3).setZero();
      const MatrixX I_KH = MatrixX::Identity(n, n) - K * H;
      P = I_KH * P * I_KH.transpose() + K * r.asDiagonal() * K.transpose();
    }
    return P;
  }
};

/// The largest difference of two 6 x 6 covariances of (dR, dV), each of
/// the three blocks against its own largest entry, and of the
/// correlations.
double block_difference(const Matrix6<double>& a, const Matrix6<double>& b) {
  double worst = 0;
  for (const auto& [i, j] : {std::pair{0, 0}, std::pair{0, 3}, std::pair{3, 3}}) {
    const Eigen::Matrix3d x = a.block<3, 3>(i, j), y = b.block<3, 3>(i, j);
    worst = std::max(worst, (x - y).cwiseAbs().maxCoeff() / y.cwiseAbs().maxCoeff());
  }
  const Vector6<double> sa = a.diagonal().cwiseSqrt(), sb = b.diagonal().cwiseSqrt();
  const Matrix6<double> ca = sa.cwiseInverse().asDiagonal() * a * sa.cwiseInverse().asDiagonal();
  const Matrix6<double> cb = sb.cwiseInverse().asDiagonal() * b * sb.cwiseInverse().asDiagonal();
  return std::max(worst, (ca - cb).cwiseAbs().maxCoeff());
}

Aiding gnss_aiding(double position_sigma_m, double velocity_sigma_m_s = 0, std::vector<std::array<double, 2>> windows = {}) {
  Aiding a;
  GnssAiding g;
  g.position_sigma_m = position_sigma_m;
  g.velocity_sigma_m_s = velocity_sigma_m_s;
  g.schedule.interval_s = 1.0;
  g.schedule.windows = std::move(windows);
  a.gnss = g;
  return a;
}

/// The package of the standing-still tests: ARW and VRW on every axis.
InstrumentErrorsd still_package(double arw_deg_rt_h, double vrw_m_s_rt_h, double bias_ug = 0) {
  const double g0 = Constantsd{}.g0_m_s2;
  InstrumentErrorsd e;
  e[Coefficient::arw].setConstant(arw_deg_rt_h * si_per_unit(Coefficient::arw, g0));
  e[Coefficient::vrw].setConstant(vrw_m_s_rt_h * si_per_unit(Coefficient::vrw, g0));
  e[Coefficient::bias].setConstant(bias_ug * 1e-6 * g0);
  return e;
}

}  // namespace

TEST_CASE("standing still with GNSS: the aided covariance against exact exponentials and updates", "[physics]") {
  // Reference: StillReference above, no integration error. Bar 2e-3 of
  // each block's largest entry and of the correlations (the tool's
  // trapezoidal rule at its nodes; the measured differences are far
  // smaller, see the INFO lines).
  const double span = 600, arw = 0.125, vrw = 0.05, step = 0.05;
  const double q_g = std::pow(arw * units::rad_per_deg / 60, 2), q_a = std::pow(vrw / 60, 2);
  const SampledTrajectoryd still = test::standing_still(span);
  const auto compare = [&](const AidedCovariance<double>& tool, const StillReference& ref, double until) {
    const MatrixX P = ref.run(span, 1.0, until);
    const Matrix6<double> exact = P.block(3, 3, 6, 6);
    const double d = block_difference(tool.total, exact);
    INFO("difference " << d << ", position sigma " << std::sqrt(exact(0, 0)) << " m");
    CHECK(d < 2e-3);
  };
  SECTION("ARW and VRW, GNSS position every second") {
    const InstrumentErrorsd e = still_package(arw, vrw);
    const AidedCovariance<double> tool = aided_covariance(still, e, gnss_aiding(3.0), sources(e), step);
    CHECK(tool.updates == 600);
    StillReference ref{q_g, q_a};
    ref.r_pos = 9.0;
    compare(tool, ref, span);
  }
  SECTION("GNSS position and a star tracker (10 arcsec) every second") {
    const InstrumentErrorsd e = still_package(arw, vrw);
    Aiding a = gnss_aiding(3.0);
    StarTrackerAiding st;
    st.sigma_rad.setConstant(10 * units::rad_per_deg / 3600);
    a.star_tracker = st;
    const AidedCovariance<double> tool = aided_covariance(still, e, a, sources(e), step);
    CHECK(tool.updates == 600);
    StillReference ref{q_g, q_a};
    ref.r_pos = 9.0;
    ref.r_att = st.sigma_rad(0) * st.sigma_rad(0);
    compare(tool, ref, span);
    // The star tracker holds the tilt, and with it the velocity.
    const AidedCovariance<double> gnss_only = aided_covariance(still, e, gnss_aiding(3.0), sources(e), step);
    CHECK(tool.total(3, 3) < 0.9 * gnss_only.total(3, 3));
  }
  SECTION("a Gauss-Markov accelerometer bias (100 ug, 300 s) and a gyro rate random walk, GNSS position and "
          "velocity") {
    InstrumentErrorsd e = still_package(arw, vrw);
    const double g0 = Constantsd{}.g0_m_s2, sigma = 100e-6 * g0, rrw = 1.0;  // deg/h/sqrt(h)
    e[Coefficient::accel_bias_instability].setConstant(sigma);
    e.tau(Coefficient::accel_bias_instability).setConstant(300.0);
    e[Coefficient::rate_random_walk].setConstant(rrw * si_per_unit(Coefficient::rate_random_walk, g0));
    const AidedCovariance<double> tool = aided_covariance(still, e, gnss_aiding(3.0, 0.05), sources(e), step);
    StillReference ref{q_g, q_a, sigma};
    ref.r_pos = 9.0;
    ref.r_vel = 0.0025;
    ref.bias_tau = 300.0;
    ref.q_rrw = std::pow(e[Coefficient::rate_random_walk](0), 2);
    compare(tool, ref, span);
  }
  SECTION("an outage: GNSS until 300 s, free inertial to 600 s") {
    const InstrumentErrorsd e = still_package(arw, vrw);
    const AidedCovariance<double> tool = aided_covariance(still, e, gnss_aiding(3.0, 0, {{0, 300}}), sources(e), step);
    CHECK(tool.updates == 300);
    StillReference ref{q_g, q_a};
    ref.r_pos = 9.0;
    compare(tool, ref, 300);
  }
  SECTION("an accelerometer bias of 1 mg estimated, and considered; position and velocity measured") {
    const InstrumentErrorsd e = still_package(arw, vrw, 1000);
    const double bias = 1000e-6 * Constantsd{}.g0_m_s2;
    Aiding a = gnss_aiding(3.0, 0.05);
    const AidedCovariance<double> considered = aided_covariance(still, e, a, sources(e), step);
    a.estimate = {Coefficient::bias};
    const AidedCovariance<double> estimated = aided_covariance(still, e, a, sources(e), step);
    StillReference ref{q_g, q_a, bias};
    ref.r_pos = 9.0;
    ref.r_vel = 0.0025;
    compare(estimated, ref, span);
    ref.considered = true;
    compare(considered, ref, span);
    // Estimating the bias is what holds the velocity (the considered
    // filter cannot remove it).
    INFO("velocity sigma estimated " << std::sqrt(estimated.total(3, 3)) << ", considered "
                                     << std::sqrt(considered.total(3, 3)));
    CHECK(considered.total(3, 3) > 1.5 * estimated.total(3, 3));
  }
}

TEST_CASE("aided limits: a GNSS of 1e6 m is no aiding, a GNSS of 1 mm holds the position to about its sigma",
          "[physics]") {
  const double span = 600, step = 0.05;
  const SampledTrajectoryd still = test::standing_still(span);
  const InstrumentErrorsd e = still_package(0.125, 0.05, 10);
  SECTION("no measurement in the flight: the unaided covariance (covariance.hpp), 1e-6") {
    // A window that holds no multiple of the interval: the filter only
    // propagates. Bar: covariance.hpp's trapezoidal rule at 0.05 s (1e-6
    // of each term); measured 1.1e-8.
    const AidedCovariance<double> aided = aided_covariance(still, e, gnss_aiding(3.0, 0, {{0, 0.5}}), sources(e), step);
    const Matrix6<double> unaided = injection_covariance(still, e, step, Frame::inertial);
    CHECK(aided.updates == 0);
    INFO("difference " << block_difference(aided.total, unaided));
    CHECK(block_difference(aided.total, unaided) < 1e-6);
  }
  SECTION("sigma 1e6 m: the unaided covariance to within what 600 updates of 1e6 m can take") {
    // An update takes at most a fraction P_ii / sigma^2 off a variance
    // (first order in 1 / sigma^2): with the unaided P's largest position
    // variance (4.6e5 m^2, the tilt of the ARW), 600 updates move the
    // covariance by at most 600 P / sigma^2 = 2.8e-4 (measured 4.6e-5), and
    // a sigma of 1e9 m by 2.8e-10; beside covariance.hpp's quadrature, 1e-6.
    const Matrix6<double> unaided = injection_covariance(still, e, step, Frame::inertial);
    const double largest = unaided.diagonal().head<3>().maxCoeff();
    for (const double sigma : {1e6, 1e9}) {
      const AidedCovariance<double> aided = aided_covariance(still, e, gnss_aiding(sigma), sources(e), step);
      const double bar = 600 * largest / (sigma * sigma) + 1e-6;
      INFO("sigma " << sigma << ": difference " << block_difference(aided.total, unaided) << ", bar " << bar);
      CHECK(aided.updates == 600);
      CHECK(block_difference(aided.total, unaided) < bar);
    }
  }
  SECTION("sigma 1 mm: the position variance between sigma^2 / 2 and sigma^2 after the last update") {
    // The prior before each update is sigma^2 plus what a second of
    // velocity uncertainty adds: p sigma^2 / (p + sigma^2) lies between.
    const AidedCovariance<double> aided = aided_covariance(still, e, gnss_aiding(1e-3), sources(e), step);
    for (int i = 0; i < 3; ++i) {
      INFO("axis " << i << ": variance " << aided.total(i, i));
      CHECK(aided.total(i, i) < 1e-6);
      CHECK(aided.total(i, i) > 0.5e-6);
    }
  }
}

TEST_CASE("aided on the memo's flight: without measurements the unaided budget, with GNSS rows that add up",
          "[physics]") {
  const io::Config cfg = test::load_config(test::source_path("configs/memo_hg1700.yaml"));
  const Missiond& memo = cfg.mission();
  const InstrumentErrorsd& e = cfg.instruments;
  const double step = test::flight_step(0.01);
  const std::vector<Sourced> src = sources(e);
  SECTION("no measurement: each source and random term as the unaided propagation, 1e-6") {
    // Reference: the transition method's signed errors (5e-12 of the direct
    // RK4) and covariance.hpp's random terms with its quadrature at every
    // RK4 step (its trapezoidal rule: 1e-6 at its 0.05 s default, 25 times
    // less here); the filter's nodes are 0.05 s apart (measured below).
    const AidedCovariance<double> aided = aided_covariance(memo, e, gnss_aiding(5.0, 0, {{0, 0.5}}), src, step);
    const BudgetParts<double> unaided = budget_parts(memo, e, step, Frame::inertial);
    const RandomCovariance<double> fine = random_covariance(memo, e, step, step);
    REQUIRE(aided.updates == 0);
    Propagationd p = unaided.propagation;
    p.errors = aided.errors;
    const double d = test::propagation_difference(p, unaided.propagation);
    double dr = 0, dr_default = 0;
    for (std::size_t t = 0; t < fine.terms.size(); ++t) {
      dr = std::max(dr, block_difference(aided.random.terms[t].covariance, fine.terms[t].covariance));
      dr_default = std::max(dr_default, block_difference(unaided.random.terms[t].covariance, fine.terms[t].covariance));
    }
    INFO("sources " << d << ", random terms " << dr << " (covariance.hpp at 0.05 s: " << dr_default << ")");
    CHECK(d < 1e-6);
    // Under the sanitizers the step is 0.05 s, and the reference's
    // quadrature no finer than covariance.hpp's default: its own 1e-6.
    CHECK(dr < (test::sanitized ? 3e-6 : 1e-6));
  }
  SECTION("GNSS position 5 m at 1 Hz: the rows add up to the filter's covariance, 1e-9") {
    const AidedCovariance<double> aided = aided_covariance(memo, e, gnss_aiding(5.0), src, step);
    CHECK(aided.updates == 810);
    Matrix6<double> sum = Matrix6<double>::Zero();
    for (const ErrorStated& x : aided.errors) sum += outer_covariance(x.dr_i, x.dv_i);
    for (const RandomTerm<double>& t : aided.random.terms) sum += t.covariance;
    for (const AidingNoise<double>& n : aided.noise) sum += n.covariance;
    INFO("difference " << block_difference(sum, aided.total) << ", position sigma " << std::sqrt(aided.total(0, 0)));
    CHECK(block_difference(sum, aided.total) < 1e-9);
    // A considered source reported with a window of its own (open over the
    // whole flight, but not the filter's state) is an error the filter does
    // not know of: the same signed error through the same gains.
    std::vector<Sourced> again = {src[0]};
    again[0].window_begin_s = -1e300;
    const AidedCovariance<double> alone = aided_covariance(memo, e, gnss_aiding(5.0), again, step);
    const Eigen::Vector3d a = alone.errors[0].dr_i, b = aided.errors[0].dr_i;
    INFO("alone " << a.transpose() << ", in the budget " << b.transpose());
    CHECK((a - b).norm() < 1e-9 * b.norm());
    // So the phases of a considered coefficient, each an error the filter
    // does not know of, add up to its signed error through the filter.
    const PhaseBreakdown pb = phase_breakdown(memo, e, as_propagator<double>(step), Frame::inertial, gnss_aiding(5.0));
    for (const Coefficient c : {Coefficient::drift, Coefficient::bias}) {
      Eigen::Vector3d whole = Eigen::Vector3d::Zero(), phases = Eigen::Vector3d::Zero();
      for (std::size_t k = 0; k < src.size(); ++k)
        if (src[k].coefficient == c) whole += aided.errors[k].dr_i;
      for (const PhaseRow& r : pb.rows)
        if (r.coefficient == c) phases += r.dr_m;
      INFO(info(c).name << ": whole " << whole.transpose() << ", phases " << phases.transpose());
      CHECK((phases - whole).norm() < 1e-9 * whole.norm());
    }
    Aiding estimating = gnss_aiding(5.0);
    estimating.estimate = {Coefficient::bias};
    CHECK_THROWS_AS(phase_breakdown(memo, e, as_propagator<double>(step), Frame::inertial, estimating), std::invalid_argument);
  }
}

TEST_CASE("the aided history: the saw-tooth, an outage's growth, and the budget's total at injection", "[physics]") {
  // Standing still, GNSS position every second until 300 s, free inertial
  // to 600 s: at each update the 1 sigma falls (the pair of rows at one
  // time), after the outage it only grows, and the row after the update
  // at 300 s is the exact reference's (StillReference, 2e-3).
  const double span = 600, arw = 0.125, vrw = 0.05, step = 0.05;
  const SampledTrajectoryd still = test::standing_still(span);
  const InstrumentErrorsd e = still_package(arw, vrw);
  const Aiding a = gnss_aiding(3.0, 0, {{0, 300}});
  const std::vector<HistoryRow> rows = aided_history(still, e, a, step, 10.0, Frame::inertial);
  std::size_t updates = 0;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    INFO("t " << rows[i].t_s);
    CHECK(rows[i].total);
    CHECK(rows[i].t_s >= rows[i - 1].t_s);
    if (rows[i].t_s == rows[i - 1].t_s) {  // an update: before, after
      ++updates;
      CHECK(rows[i].dr_m(0) < rows[i - 1].dr_m(0));
    } else if (rows[i].t_s > 300) {
      CHECK(rows[i].dr_m(0) > rows[i - 1].dr_m(0));
    }
  }
  CHECK(updates == 300);
  const auto at_300 = std::find_if(rows.begin(), rows.end(), [](const HistoryRow& r) { return r.t_s == 300; }) + 1;
  REQUIRE(at_300 < rows.end());
  const MatrixX P = StillReference{std::pow(arw * units::rad_per_deg / 60, 2), std::pow(vrw / 60, 2), 0, false, 9.0}
                        .run(300, 1.0, 300);
  CHECK(at_300->dr_m(0) == Approx(std::sqrt(P(3, 3))).epsilon(2e-3));
  CHECK(at_300->dv_m_s(1) == Approx(std::sqrt(P(7, 7))).epsilon(2e-3));
  // The last row is the budget's total (the filter's covariance at injection).
  const Matrix6<double> total = injection_covariance(still, e, step, Frame::inertial, a);
  CHECK(rows.back().t_s == span);
  CHECK(rows.back().dr_m(1) == Approx(std::sqrt(total(1, 1))).epsilon(1e-12));
  CHECK(rows.back().dv_m_s(2) == Approx(std::sqrt(total(5, 5))).epsilon(1e-12));
}

TEST_CASE("Monte Carlo with the filter in the loop: the samples' RMS against the aided linear covariance",
          "[physics]") {
  // Issue 23: the memo vehicle with the HG1700 (configs/memo_hg1700_gnss.yaml:
  // GNSS position 5 m at 1 Hz the whole flight, drifts and biases
  // estimated). Each nonlinear sample runs the error-state filter with the
  // measurement noise of its own stream; the RMS of N = 1000 samples
  // against the 1 sigma of the linear covariance (aided_covariance), 10 % in
  // every column (the RMS's sampling spread is 1 / sqrt(2 N) = 2.2 %).
  const io::Config cfg = test::load_config(test::source_path("configs/memo_hg1700_gnss.yaml"));
  REQUIRE(cfg.aiding.gnss);
  const std::size_t n = test::sanitized ? 64 : 1000;
  const double bar = test::sanitized ? 0.40 : 0.10, step_s = test::sanitized ? 0.05 : 0.01;
  const AidedSampling aided = aided_sampling(cfg.mission(), cfg.instruments, cfg.aiding, step_s);
  CHECK(aided.gains.updates.size() == std::size_t(810 * 0.01 / 0.01));
  const std::vector<MonteCarloSample> samples = monte_carlo_samples(
      cfg.mission(), aided.truth, cfg.instruments, 20261220, 0, n, step_s, 0, {}, Frame::local, nullptr, &aided);
  const BudgetRowd rms = sample_rms(samples);
  const AidedCovariance<double> cov = aided_covariance(cfg.mission(), cfg.instruments, cfg.aiding, {}, step_s);
  const BudgetRowd linear = test::expected_rms(
      budget(cfg.mission(), cfg.instruments, step_s, Frame::local, cfg.aiding).back(), cov.total, cov.flight.nominal);
  const ErrorColumns<double> ratio = column_ratio(rms, linear);
  for (std::size_t c = 0; c < column_count; ++c) {
    INFO(columns()[c].name << " (SI): rms " << column_value(rms, c) << " linear " << column_value(linear, c) << " ratio "
                           << column_value(ratio, c));
    CHECK(std::abs(column_value(ratio, c) - 1) < bar);
  }
}

TEST_CASE("Monte Carlo with the filter in the loop: a star tracker, GNSS velocity, stateful and considered terms",
          "[physics]") {
  // The paths the HG1700 case above does not take: star-tracker updates
  // (about the body axes, from 600 s), GNSS velocity, a Gauss-Markov
  // accelerometer bias and a gyro rate random walk as filter states (each
  // sample's estimate fed back to its outputs, decaying with its
  // correlation time), an accelerometer scale factor considered. The
  // samples' RMS against the linear covariance's 1 sigma: N = 300 at
  // 0.05 s, sampling spread 1 / sqrt(2 N) = 4.1 %, bar 15 %; under the
  // sanitizers N = 64, 8.8 %, bar 40 %.
  const io::Config cfg = test::memo_with(
      "instruments:\n"
      "  gyro: {drift_deg_h: [1, 1, 1], arw_deg_rt_h: [0.125, 0.125, 0.125],"
      " rate_random_walk_deg_h_rt_h: [1, 1, 1]}\n"
      "  accelerometer: {bias_mg: [1, 1, 1], scale_factor_ppm: [300, 300, 300], vrw_m_s_rt_h: [0.02, 0.02, 0.02],"
      " bias_instability_ug: [100, 100, 100], bias_correlation_s: [300, 300, 300]}\n");
  Aiding aiding = gnss_aiding(5.0, 0.05);
  StarTrackerAiding star;
  star.sigma_rad = Vector3d(5, 5, 40) * (units::rad_per_deg / 3600);
  star.schedule.windows = {{600, 810}};
  aiding.star_tracker = star;
  aiding.estimate = {Coefficient::drift, Coefficient::bias};
  const std::size_t n = test::sanitized ? 64 : 300;
  const double bar = test::sanitized ? 0.40 : 0.15, step_s = 0.05;
  const AidedSampling aided = aided_sampling(cfg.mission(), cfg.instruments, aiding, step_s);
  REQUIRE(aided.gains.random.size() == 6);
  const std::vector<MonteCarloSample> samples = monte_carlo_samples(
      cfg.mission(), aided.truth, cfg.instruments, 20261221, 0, n, step_s, 0, {}, Frame::local, nullptr, &aided);
  const BudgetRowd rms = sample_rms(samples);
  const AidedCovariance<double> cov = aided_covariance(cfg.mission(), cfg.instruments, aiding, {}, step_s);
  const BudgetRowd linear = test::expected_rms(
      budget(cfg.mission(), cfg.instruments, step_s, Frame::local, aiding).back(), cov.total, cov.flight.nominal);
  const ErrorColumns<double> ratio = column_ratio(rms, linear);
  for (std::size_t c = 0; c < column_count; ++c) {
    INFO(columns()[c].name << " (SI): rms " << column_value(rms, c) << " linear " << column_value(linear, c)
                           << " ratio " << column_value(ratio, c));
    CHECK(std::abs(column_value(ratio, c) - 1) < bar);
  }
}
