// The generic RK4 kernel: exact landing on the end time, fourth-order
// convergence on a known ODE and on the nominal trajectory.

#include "support.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace strapdown;

TEST_CASE("integrate_n_steps lands on t0 + n h and observes every step", "[physics]") {
  Rk4<Eigen::VectorXd> rk4;
  Eigen::VectorXd x = Eigen::VectorXd::Ones(1);
  int calls = 0;
  double last_t = 0;
  const double t_end = integrate_n_steps(
      rk4, [](const Eigen::VectorXd&, Eigen::VectorXd& dx, double) { dx.setZero(); }, x, 2.0, 0.1,
      std::size_t(30), [&](const Eigen::VectorXd&, double t) { ++calls, last_t = t; });
  CHECK(calls == 30);
  CHECK(t_end == 2.0 + 30 * 0.1);
  CHECK(last_t == t_end);
}

TEST_CASE("RK4 is fourth order on the harmonic oscillator", "[physics]") {
  // x'' = -x from (1, 0): x(t) = cos t. Halving h divides the error by 2^4.
  const auto error_at = [](double h) {
    Rk4<Eigen::VectorXd> rk4;
    Eigen::VectorXd x(2);
    x << 1.0, 0.0;
    const auto sys = [](const Eigen::VectorXd& s, Eigen::VectorXd& ds, double) {
      ds(0) = s(1);
      ds(1) = -s(0);
    };
    const std::size_t n = static_cast<std::size_t>(std::lround(2.0 / h));
    integrate_n_steps(rk4, sys, x, 0.0, h, n);
    return std::abs(x(0) - std::cos(2.0));
  };
  const double ratio = error_at(0.1) / error_at(0.05);
  CHECK(ratio == Approx(16.0).epsilon(0.05));
}

TEST_CASE("the nominal and error states converge at fourth order in the step", "[physics]") {
  // Errors against a reference at h = 1/64 s: e(1)/e(0.5) and e(0.5)/e(0.25)
  // should both be about 2^4 = 16. (At the default 0.01 s the truncation
  // error is below rounding, so coarse steps are needed to see the order;
  // every event of the memo's case is a whole number of 0.25 s.)
  const io::Config& cfg = test::nominal_config();
  const std::vector<Sourced> src = sources(cfg.instruments);
  const Propagationd ref = propagate(cfg.mission(), src, 1.0 / 64);
  const auto err = [&](double h) {
    const Propagationd p = propagate(cfg.mission(), src, h);
    return std::make_pair((p.nominal.r_i - ref.nominal.r_i).norm(),
                          (p.errors[0].dr_i - ref.errors[0].dr_i).norm());
  };
  const auto e1 = err(1.0), e2 = err(0.5), e4 = err(0.25);
  INFO("nominal position errors at 1, 0.5, 0.25 s: " << e1.first << ", " << e2.first << ", " << e4.first << " m");
  CHECK(e1.first / e2.first == Approx(16.0).epsilon(0.1));
  CHECK(e2.first / e4.first == Approx(16.0).epsilon(0.1));
  INFO("e0 (x) position-error errors: " << e1.second << ", " << e2.second << ", " << e4.second << " m");
  CHECK(e1.second / e2.second == Approx(16.0).epsilon(0.1));
  CHECK(e2.second / e4.second == Approx(16.0).epsilon(0.1));
  // Extrapolated by h^4 from 0.25 s, the default 0.01 s is converged to
  // micrometres: far below the memo's three printed digits.
  CHECK(e4.first * std::pow(0.01 / 0.25, 4) < 1e-5);
}
