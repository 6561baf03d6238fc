// The error-matrix equations (eqs. 11, 12, 15) against closed forms that do
// not come from the memo, and against the nonlinear navigation equations.

#include "reference_propagation.hpp"
#include "support.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace strapdown;

namespace {

/// The error of one source of `value` in its config unit (deg/h, g, ...).
ErrorStated single_source(const Missiond& m, Coefficient c, int axis, double value, double step = 0.01) {
  return propagate(m, std::vector<Sourced>{test::source(c, axis, value, m.constants.g0_m_s2)}, step).errors.at(0);
}

}  // namespace

TEST_CASE("accelerometer bias without gravity or rotation: dR = b t^2 / 2", "[physics]") {
  // mu = 0, zero rates: dA = C0 da with da = b g0 along the biased axis, so
  // dV = b g0 t and dR = b g0 t^2 / 2 along that body axis. RK4 integrates
  // these polynomials exactly, so only rounding remains.
  const Missiond m = test::one_stage(90.0, 10.0, 4.0, 30.0, 60.0, 0.0);
  const double b = 1e-4, g0 = m.constants.g0_m_s2, t = 60.0;
  for (int axis = 0; axis < 3; ++axis) {
    const ErrorStated e = single_source(m, Coefficient::bias, axis, b);
    const Vector3d u = launch_attitude(m.elevation_rad).col(axis);
    CHECK((e.dv_i - b * g0 * t * u).norm() < 1e-12 * b * g0 * t);
    CHECK((e.dr_i - b * g0 * t * t / 2 * u).norm() < 1e-12 * b * g0 * t * t / 2);
    CHECK(e.dC.isZero(0));
  }
}

TEST_CASE("gyro drift under thrust without gravity: the cubic growth", "[physics]") {
  // A pitch-gyro drift e gives the attitude error theta = e t about y, so
  // dA = C0 (theta x a) = -C0 z_b e t a(t). With a = F/(M0 - q t) (linear
  // mass flow, F = T g0) the integrals are closed forms:
  //   dV = -C0 z_b e F I1(t),  I1 = -t/q - (M0/q^2) ln(1 - q t/M0)
  //   dR = -C0 z_b e F I2(t),  I2 = -t^2/(2q) + M0 t/q^2 + (M0^2/q^3)(1 - kt) ln(1 - kt), k = q/M0
  // For constant a (q -> 0) I2 -> t^3/(6 M0): the known cubic growth e a t^3/6.
  const double M0 = 10.0, Mb = 4.0, T = 30.0, tb = 60.0;
  const Missiond m = test::one_stage(90.0, M0, Mb, T, tb, 0.0);
  const double e = 1.0 * units::rad_s_per_deg_h, F = T * m.constants.g0_m_s2;
  const double q = (M0 - Mb) / tb, k = q / M0, t = tb;
  const double I1 = -t / q - (M0 / (q * q)) * std::log(1 - k * t);
  const double I2 = -t * t / (2 * q) + M0 * t / (q * q) + (M0 * M0 / (q * q * q)) * (1 - k * t) * std::log(1 - k * t);
  const ErrorStated err = single_source(m, Coefficient::drift, 1, 1.0);
  const Vector3d z_b = launch_attitude(m.elevation_rad).col(2);
  INFO("dV " << err.dv_i.transpose() << " closed form " << (-z_b * e * F * I1).transpose());
  CHECK((err.dv_i + z_b * e * F * I1).norm() < 1e-9 * e * F * I1);
  CHECK((err.dr_i + z_b * e * F * I2).norm() < 1e-9 * e * F * I2);
  // The cubic law bounds it: between constant thrust at the initial and at
  // the final acceleration.
  CHECK(err.dr_i.norm() > e * (F / M0) * t * t * t / 6);
  CHECK(err.dr_i.norm() < e * (F / Mb) * t * t * t / 6);
}

TEST_CASE("initial misalignment without gravity: |dV| = |a| phi t across the thrust", "[physics]") {
  // dC(0) = C0 [phi] with phi about y and no rotation: dA = C0 (phi x a) for
  // all t, a = a_x(t) x_b, so dV = -C0 z_b phi Integral(a dt), perpendicular
  // to the thrust. The rocket equation gives Integral(a dt) = (F/q) ln(M0/(M0 - q t)).
  const double M0 = 10.0, Mb = 4.0, T = 30.0, tb = 60.0;
  const Missiond m = test::one_stage(90.0, M0, Mb, T, tb, 0.0);
  const double phi_deg = 0.05, phi = phi_deg * units::rad_per_deg;
  const double q = (M0 - Mb) / tb, F = T * m.constants.g0_m_s2;
  const double dv_closed = phi * (F / q) * std::log(M0 / Mb);
  const ErrorStated e = single_source(m, Coefficient::misalignment, 1, phi_deg);
  const Matrix3d C0 = launch_attitude(m.elevation_rad);
  CHECK((e.dv_i + C0.col(2) * dv_closed).norm() < 1e-10 * dv_closed);
  CHECK(std::abs(e.dv_i.dot(C0.col(0))) < 1e-12 * dv_closed);  // perpendicular to the thrust
  CHECK((e.theta_b - Vector3d(0, phi, 0)).norm() < 1e-15);     // no rotation: theta stays phi
  // A constant thrust would give exactly |a| phi t; here a grows, so the
  // error lies between the launch and the burnout acceleration.
  CHECK(e.dv_i.norm() > (F / M0) * phi * tb);
  CHECK(e.dv_i.norm() < (F / Mb) * phi * tb);
}

TEST_CASE("gyro scale factor at a constant rate: dC = C [kg w t] (eq. 15)", "[physics]") {
  // With w = (0, q, 0) constant, dw = kg q about y commutes with w, so the
  // attitude error is the rotation C [theta] with theta = kg q t about y.
  Missiond m = test::one_stage(80.0, 10.0, 4.0, 30.0, 60.0, 0.0);
  RateSegment<double> seg;
  seg.from_s = 0;
  seg.to_s = 60;
  seg.w_b << 0, 0.5 * units::rad_per_deg, 0;
  m.program.segments.push_back(seg);
  const double kg = 1e-3;
  const Propagationd p = propagate(m, std::vector<Sourced>{test::source(Coefficient::gyro_scale_factor, 1, kg)}, 0.01);
  const Matrix3d expected = p.nominal.C_ib * skew(Vector3d(0, kg * seg.w_b(1) * 60.0, 0));
  CHECK((p.errors[0].dC - expected).norm() < 1e-12);
}

TEST_CASE("the error matrix predicts the nonlinear navigation error", "[physics]") {
  // Indicated minus true from the navigation computer's own nonlinear
  // equations (C' = C'[w + dw], R'' = C'(a + da) - mu R'/|R'|^3) must match
  // the linear prediction to second order in the coefficient. At the
  // configured values the relative difference on (dR m, dV m/s) is small;
  // the bound 1e-3 leaves room for the quadratic terms.
  const char* files[] = {"configs/nominal.yaml", "configs/three_stage_roll_yaw.yaml"};
  for (const char* file : files) {
    const io::Config cfg = test::load_config(test::source_path(file));
    const std::vector<Sourced> src = sources(cfg.instruments);
    const double step_s = test::flight_step(cfg.integration.step_s);
    const Propagationd lin = propagate(cfg.mission(), src, step_s);
    for (std::size_t k = 0; k < src.size(); ++k) {
      InstrumentErrorsd one;
      one[src[k].coefficient](src[k].axis) = src[k].value;
      const IndicatedFlight<double> fl = fly_indicated(cfg.mission(), one, step_s);
      Eigen::Matrix<double, 6, 1> nonlinear, linear;
      nonlinear << fl.indicated.r_i - fl.truth.r_i, fl.indicated.v_i - fl.truth.v_i;
      linear << lin.errors[k].dr_i, lin.errors[k].dv_i;
      INFO(file << ": " << group_name(info(src[k].coefficient).group) << "," << info(src[k].coefficient).name
                << " axis " << src[k].axis << " |linear| " << linear.norm() << " |nonlinear| "
                << nonlinear.norm());
      if (linear.norm() == 0.0) {
        // A scale factor on an axis that never turns: no error either way.
        CHECK(nonlinear.norm() < 1e-9);
        continue;
      }
      CHECK((nonlinear - linear).norm() / linear.norm() < 1e-3);
    }
  }
}

TEST_CASE("the optimised propagation equals the memo's equations as printed", "[physics]") {
  // reference_propagation.hpp integrates eq. 15 with the 9-element dC, one
  // source per block. The library carries theta (dC = C [theta]) in
  // structure-of-arrays form; dR and dV (every result) must agree to 1e-12
  // relative. dC itself is C [theta] in one and integrated directly in the
  // other, so the two RK4 discretisations of the rotation differ by their
  // truncation error: 1.5e-12 relative measured at 0.01 s, bounded by 1e-11.
  // Under the sanitizers (ten times slower) at 0.02 s, where the same bars
  // hold: dR 7.4e-14, dV 6.9e-13, dC 1.3e-12 measured (at 0.05 s dR
  // reaches 1.7e-12 and would not).
  const char* files[] = {"configs/nominal.yaml", "configs/three_stage_roll_yaw.yaml"};
  for (const char* file : files) {
    const io::Config cfg = test::load_config(test::source_path(file));
    const std::vector<Sourced> src = sources(cfg.instruments);
    const double step_s = test::sanitized ? 0.02 : cfg.integration.step_s;
    const Propagationd fast = propagate(cfg.mission(), src, step_s);
    const reference::Result ref = reference::propagate(cfg.mission(), src, step_s);
    CHECK((fast.nominal.r_i - ref.nominal.r_i).norm() <= 1e-12 * ref.nominal.r_i.norm());
    for (std::size_t k = 0; k < src.size(); ++k) {
      INFO(file << ": source " << k << " (" << info(src[k].coefficient).name << ", axis " << src[k].axis << ")");
      const ErrorStated& e = fast.errors[k];
      const double scale_r = ref.dr[k].norm(), scale_v = ref.dv[k].norm(), scale_c = ref.dC[k].norm();
      CHECK((e.dr_i - ref.dr[k]).norm() <= 1e-12 * scale_r);
      CHECK((e.dv_i - ref.dv[k]).norm() <= 1e-12 * scale_v);
      INFO("dC diff " << (e.dC - ref.dC[k]).norm() << " of " << scale_c);
      CHECK((e.dC - ref.dC[k]).norm() <= 1e-11 * scale_c);
    }
  }
}
