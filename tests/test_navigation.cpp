// The navigation equations (eqs. 9, 14, 25) on their own.

#include "support.hpp"

#include <catch2/catch.hpp>

using namespace strapdown;

TEST_CASE("launch attitude (eq. 25): roll axis at the elevation above east", "[physics]") {
  const Matrix3d C0 = launch_attitude(80.0 * units::rad_per_deg);
  const Vector3d x_b = C0.col(0);
  CHECK(x_b(0) == Approx(std::cos(80.0 * units::rad_per_deg)));
  CHECK(x_b(1) == 0.0);
  CHECK(x_b(2) == Approx(std::sin(80.0 * units::rad_per_deg)));
  CHECK(C0.determinant() == Approx(1.0));
  CHECK((C0.col(0).cross(C0.col(1)) - C0.col(2)).norm() < 1e-15);
}

TEST_CASE("a positive pitch rate lowers the nose toward downrange", "[physics]") {
  const Matrix3d C0 = launch_attitude(80.0 * units::rad_per_deg);
  NavStated x, d;
  x.C_ib = C0;
  nominal_derivative(x, Vector3d(0, 0.01, 0), Vector3d::Zero().eval(), Vector3d::Zero().eval(), d);
  const Vector3d nose_rate = d.C_ib.col(0);
  CHECK(nose_rate(0) > 0);  // toward east (downrange)
  CHECK(nose_rate(2) < 0);  // toward down
  CHECK(nose_rate(1) == 0);
}

TEST_CASE("C stays orthonormal over the memo's flight", "[physics]") {
  const Missiond& m = test::nominal_config().mission();
  double worst = 0;
  propagate(m, std::vector<Sourced>{}, 0.01, [&](const Eigen::VectorXd& x, double) {
    const Matrix3d C = layout::nav_state(x.data()).C_ib;
    worst = std::max(worst, (C.transpose() * C - Matrix3d::Identity()).cwiseAbs().maxCoeff());
  });
  INFO("max |C^T C - I| = " << worst);
  CHECK(worst < 1e-12);
}

TEST_CASE("a coast conserves the two-body energy and angular momentum", "[physics]") {
  // Energy v^2/2 - mu/r and h = R x V are integrals of eq. 9 without thrust.
  Missiond m = test::one_stage(80.0, 10.0, 4.0, 30.0, 60.0, 3.986004418e14);
  m.vehicle.stages[0].coast_s = 300.0;
  const double mu = m.constants.mu_m3_s2;
  double e_burnout = 0, e_end = 0;
  Vector3d h_burnout, h_end;
  propagate(m, std::vector<Sourced>{}, 0.01, [&](const Eigen::VectorXd& x, double t) {
    const NavStated s = layout::nav_state(x.data());
    const double e = s.v_i.squaredNorm() / 2 - mu / s.r_i.norm();
    if (std::abs(t - 60.0) < 1e-9) e_burnout = e, h_burnout = s.r_i.cross(s.v_i);
    e_end = e, h_end = s.r_i.cross(s.v_i);
  });
  CHECK(test::relative(e_end, e_burnout) < 1e-11);
  CHECK((h_end - h_burnout).norm() / h_burnout.norm() < 1e-11);
}
