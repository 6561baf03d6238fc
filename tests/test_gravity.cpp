// Gravity and its gradient: point mass and J2.

#include "strapdown/analysis/validation.hpp"
#include "support.hpp"

#include <catch2/catch.hpp>

using namespace strapdown;

TEST_CASE("the J2 gradient is the derivative of the J2 acceleration", "[physics]") {
  // Central differences of the acceleration (1 m steps: truncation 1e-13 of
  // the gradient) against the analytic gradient, at points off every axis.
  const Constantsd k;
  for (const Vector3d& r : {Vector3d(4.1e6, -3.3e6, 3.9e6), Vector3d(1e5, 2e5, 6.9e6), Vector3d(7e6, 1e3, -2e3)}) {
    const Matrix3d G = gravity(GravityModel::j2, k, r).gradient;
    Matrix3d fd;
    for (int j = 0; j < 3; ++j) {
      Vector3d d = Vector3d::Zero();
      d(j) = 1.0;
      fd.col(j) = (gravity(GravityModel::j2, k, Vector3d(r + d)).g_i - gravity(GravityModel::j2, k, Vector3d(r - d)).g_i) / 2.0;
    }
    CHECK((G - fd).norm() < 1e-7 * G.norm());
    CHECK((G - G.transpose()).norm() < 1e-15 * G.norm());  // the Hessian of a potential
    // And J2's share: about 1e-3 of the point mass's.
    const double share = (G - point_mass_gravity(r, k.mu_m3_s2).gradient).norm() / G.norm();
    CHECK(share > 1e-4);
    CHECK(share < 1e-2);
  }
  // At the equator J2 adds 3/2 J2 (Re/r)^2 of the point mass's pull
  // (Vallado, eq. 8-22 with z = 0).
  const Vector3d eq(k.earth_radius_m, 0, 0);
  const double g0 = k.mu_m3_s2 / (k.earth_radius_m * k.earth_radius_m);
  CHECK(gravity(GravityModel::j2, k, eq).g_i(0) == Approx(-g0 * (1 + 1.5 * k.j2)).epsilon(1e-14));
}

namespace {
/// A free-fall (f = 0) orbit under J2, inclined 50 deg, body axes fixed in
/// inertial space: integrated with RK4 at 0.5 s and sampled every 10 s.
SampledTrajectoryd j2_free_fall(GravityModel model) {
  const Constantsd k;
  const double r = k.earth_radius_m + 700e3, v = std::sqrt(k.mu_m3_s2 / r), i = 50 * units::rad_per_deg;
  Eigen::Matrix<double, 6, 1> x;
  x << r, 0, 0, 0, v * std::cos(i), v * std::sin(i);
  std::vector<TrajectorySampled> s;
  const auto rate = [&](const Eigen::Matrix<double, 6, 1>& y) {
    Eigen::Matrix<double, 6, 1> d;  // halves assigned apart: GCC 12 took the comma initializer's packet load for an overrun
    d.head<3>() = y.tail<3>();
    d.tail<3>() = gravity(GravityModel::j2, k, Vector3d(y.head<3>())).g_i;
    return d;
  };
  for (int step = 0; step <= 6000; ++step) {
    if (step % 20 == 0) {
      TrajectorySampled p;
      p.t_s = 0.5 * step;
      p.r_i = x.head<3>();
      p.v_i = x.tail<3>();
      s.push_back(p);
    }
    const double h = 0.5;
    const auto k1 = rate(x), k2 = rate(x + h / 2 * k1), k3 = rate(x + h / 2 * k2), k4 = rate(x + h * k3);
    x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return SampledTrajectoryd(s, k, model);
}
}  // namespace

TEST_CASE("J2 in the error equations: the nonlinear flight agrees, the point-mass gradient does not", "[physics]") {
  // An accelerometer bias on a J2 orbit for 3000 s. The J2 linear result
  // must match the nonlinear J2 flight (rel_diff < 1e-5 at 1e-6 g); the
  // point-mass gradient's result differs from it by the order of J2 (1e-3).
  InstrumentErrorsd e;
  e[Coefficient::bias] << 1e-6, 1e-6, 1e-6;
  const SampledTrajectoryd j2 = j2_free_fall(GravityModel::j2);
  const std::vector<ValidationRow> rows = validation(j2, e, Rk4Propagatord{1.0}, 1.0, {1.0});
  REQUIRE(rows.size() == 3);
  const Propagationd pm = propagate(j2_free_fall(GravityModel::point_mass), sources(e), 1.0);
  const Propagationd lj = propagate(j2, sources(e), 1.0);
  for (std::size_t k = 0; k < 3; ++k) {
    INFO("axis " << k << " rel_diff " << rows[k].rel_diff);
    CHECK(rows[k].rel_diff < 1e-5);
    const double d = (pm.errors[k].dr_i - lj.errors[k].dr_i).norm() / lj.errors[k].dr_i.norm();
    INFO("point mass against J2: " << d);
    CHECK(d > 1e-4);
    CHECK(d < 3e-2);
  }
}
