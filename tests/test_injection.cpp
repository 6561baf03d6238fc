// The local frame, the osculating orbit and its linear error at injection.

#include "support.hpp"

#include <catch2/catch.hpp>

using namespace strapdown;

namespace {
const double mu = 3.986004418e14;
const Vector3d r0(1.2e6, -0.4e6, 7.1e6);
const Vector3d v0(7.2e3, 0.3e3, -1.1e3);
}  // namespace

TEST_CASE("local frame: vertical along R, cross-track along R x V", "[physics]") {
  const Matrix3d L = local_frame(r0, v0);
  CHECK((L * L.transpose() - Matrix3d::Identity()).norm() < 1e-15);
  CHECK(L.determinant() == Approx(1.0));
  CHECK((L.row(0).transpose() - r0.normalized()).norm() < 1e-15);
  CHECK(std::abs(L.row(2).dot(v0)) < 1e-9);  // no cross-track velocity
  CHECK(L.row(1).dot(v0) > 0);                // horizontal points downrange
}

TEST_CASE("orbit_error is the differential of the elements", "[physics]") {
  // Central differences of orbit() along (dR, dV); error O(eps^2).
  const Vector3d dr(120.0, -80.0, 35.0), dv(0.9, 1.3, -0.4);
  const OrbitError<double> lin = orbit_error(r0, v0, dr, dv, mu);
  const double eps = 1e-3;
  const Orbit<double> hi = orbit(Vector3d(r0 + eps * dr), Vector3d(v0 + eps * dv), mu);
  const Orbit<double> lo = orbit(Vector3d(r0 - eps * dr), Vector3d(v0 - eps * dv), mu);
  const double da = (hi.semi_major_axis_m - lo.semi_major_axis_m) / (2 * eps);
  const double de = ((hi.eccentricity_vector - lo.eccentricity_vector) / (2 * eps)).norm();
  const double dn = ((hi.angular_momentum.normalized() - lo.angular_momentum.normalized()) / (2 * eps)).norm();
  CHECK(test::relative(lin.da_m, da) < 1e-6);
  CHECK(test::relative(lin.de, de) < 1e-6);
  CHECK(test::relative(lin.dplane_rad, dn) < 1e-6);
}

TEST_CASE("every partial of the orbit elements is a central difference of the elements", "[physics]") {
  // element_jacobian (analytic) against (el(x + h e_k) - el(x - h e_k)) / 2h
  // of orbit_elements, for each of the six components: h = 1 m in R, 1 mm/s
  // in V, truncation O(h^2). Three orbits: r0/v0 (inclined), a near-circular
  // one at 51.6 deg and an equatorial one, whose node and inclination have
  // no partials (NaN) while the others do; there h = 1 cm and 10 um/s, so
  // that the tilt stays below the equatorial threshold (1e-6 deg).
  const double re = 6.378137e6;
  struct Case {
    const char* name;
    Vector3d r, v;
    bool equatorial;
    double h_r, h_v;
  };
  const double c = std::cos(51.6 * units::rad_per_deg), s = std::sin(51.6 * units::rad_per_deg);
  const Case cases[] = {
      {"r0 v0", r0, v0, false, 1.0, 1e-3},
      {"near-circular at 51.6 deg", Vector3d(6.9e6, 0, 0), Vector3d(30.0, 7.65e3 * c, 7.65e3 * s), false, 1.0, 1e-3},
      {"equatorial", Vector3d(5.0e6, 4.6e6, 0), Vector3d(-5.9e3, 5.2e3, 0), true, 1e-2, 1e-5}};
  for (const Case& k : cases) {
    const Eigen::Matrix<double, element_count, 6> J = element_jacobian(k.r, k.v, mu);
    Eigen::Matrix<double, element_count, 6> D;
    for (int j = 0; j < 6; ++j) {
      const double h = j < 3 ? k.h_r : k.h_v;
      Vector3d dr = Vector3d::Zero(), dv = Vector3d::Zero();
      (j < 3 ? dr : dv)(j % 3) = h;
      const Elements<double> hi = orbit_elements(Vector3d(k.r + dr), Vector3d(k.v + dv), mu, re);
      const Elements<double> lo = orbit_elements(Vector3d(k.r - dr), Vector3d(k.v - dv), mu, re);
      for (int i = 0; i < element_count; ++i)  // angles across 0 / 2 pi
        D(i, j) = (i >= 3 && i <= 5 ? std::remainder(hi(i) - lo(i), 2 * units::pi) : hi(i) - lo(i)) / (2 * h);
    }
    for (int i = 0; i < element_count; ++i) {
      INFO(k.name << ": element " << i << "\nanalytic " << J.row(i) << "\ncentral  " << D.row(i));
      if (k.equatorial && (i == 3 || i == 4)) {
        CHECK(J.row(i).array().isNaN().all());
        continue;
      }
      const double scale = D.row(i).cwiseAbs().maxCoeff();
      REQUIRE(scale > 0);
      CHECK((J.row(i) - D.row(i)).cwiseAbs().maxCoeff() <= 1e-6 * scale);
    }
  }
}

TEST_CASE("a circular state has e = 0 and a = r", "[physics]") {
  const double r = 7.378e6;
  const Vector3d R(0, 0, r), V(std::sqrt(mu / r), 0, 0);
  const Orbit<double> o = orbit(R, V, mu);
  CHECK(o.eccentricity_vector.norm() < 1e-12);
  CHECK(test::relative(o.semi_major_axis_m, r) < 1e-12);
  // A radial velocity error dV shifts e by dV/V and leaves a alone to first order.
  const OrbitError<double> e = orbit_error(R, V, Vector3d::Zero().eval(), Vector3d(0, 0, 1.0), mu);
  CHECK(test::relative(e.de, 1.0 / V.norm()) < 1e-12);
  CHECK(std::abs(e.da_m) < 1e-6);
  CHECK(e.dplane_rad == 0.0);
}

TEST_CASE("the memo's orbit error formula", "[physics]") {
  // E = sqrt((dVv/V)^2 + (2 dVh/V + dRv/r)^2), worked by hand.
  const double V = 7000.0, r = 7.0e6;
  const double E = memo_orbit_error_ratio(Vector3d(7.0, 3.5, 99.0), Vector3d(700.0, 1.0, 99.0), V, r);
  CHECK(E == Approx(std::sqrt(1e-6 + (1e-3 + 1e-4) * (1e-3 + 1e-4))));
}
