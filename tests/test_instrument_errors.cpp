// The instrument error model, eqs. 2-7 generalised to every axis.

#include "support.hpp"

#include <catch2/catch.hpp>

using namespace strapdown;

TEST_CASE("each coefficient enters as eqs. 2-7 say", "[physics]") {
  // Each value in its config unit (deg/h, g, ...), taken to SI by
  // si_per_unit as the config reader does; the expected outputs are eqs.
  // 2-7 written out in those units.
  const double g0 = 9.80665;
  const Vector3d w(0.01, 0.02, 0.03);      // rad/s
  const Vector3d f(2.5 * g0, 0.1, -0.2);   // m/s^2, thrust-axis load 2.5 g
  const double k = units::rad_s_per_deg_h;
  const auto one = [&](Coefficient c, int axis, double v) {
    return output_errors(Sourced{c, axis, v * si_per_unit(c, g0)}, w, f, thrust_axis);
  };
  CHECK(one(Coefficient::drift, 1, 0.5).dw_b.isApprox(Vector3d(0, 0.5 * k, 0)));
  CHECK(one(Coefficient::g_drift, 0, 2.0).dw_b.isApprox(Vector3d(2.0 * k * 2.5, 0, 0)));
  CHECK(one(Coefficient::g2_drift, 2, 0.15).dw_b.isApprox(Vector3d(0, 0, 0.15 * k * 6.25)));
  CHECK(one(Coefficient::gyro_scale_factor, 2, 1e-3).dw_b.isApprox(Vector3d(0, 0, 1e-3 * 0.03)));
  CHECK(one(Coefficient::bias, 1, 1e-4).df_b.isApprox(Vector3d(0, 1e-4 * g0, 0)));
  CHECK(one(Coefficient::pulse_rebalance, 0, 1e-4).df_b.isApprox(Vector3d(1e-4 * 2.5 * g0, 0, 0)));
  CHECK(one(Coefficient::accel_scale_factor, 2, 5e-4).df_b.isApprox(Vector3d(0, 0, 5e-4 * -0.2)));
  // Gyro coefficients do not touch the accelerometer outputs and vice versa.
  CHECK(one(Coefficient::drift, 1, 0.5).df_b.isZero(0));
  CHECK(one(Coefficient::bias, 1, 1e-4).dw_b.isZero(0));
  // Loaded along each gyro's own axis (an imported trajectory's default),
  // the y gyro's e1 reads f_y.
  const Sourced e1_y{Coefficient::g_drift, 1, 2.0 * si_per_unit(Coefficient::g_drift, g0)};
  CHECK(output_errors(e1_y, w, f, own_axis).dw_b.isApprox(Vector3d(0, 2.0 * k * 0.1 / g0, 0)));
  CHECK(output_errors(e1_y, w, f, thrust_axis).dw_b.isApprox(Vector3d(0, 2.0 * k * 2.5, 0)));
}

TEST_CASE("the config reader holds every coefficient in SI", "[config]") {
  // The memo's package as configs/nominal.yaml gives it (deg/h, deg/h/g,
  // deg/h/g^2, g): in rad/s, rad/s per m/s^2 and m/s^2 with its g0.
  const io::Config& cfg = test::nominal_config();
  const double g0 = cfg.constants().g0_m_s2, k = units::rad_s_per_deg_h;
  CHECK(cfg.instruments[Coefficient::drift](0) == Approx(0.1 * k).epsilon(1e-15));
  CHECK(cfg.instruments[Coefficient::g_drift](0) == Approx(1.0 * k / g0).epsilon(1e-15));
  CHECK(cfg.instruments[Coefficient::g2_drift](0) == Approx(0.15 * k / (g0 * g0)).epsilon(1e-15));
  CHECK(cfg.instruments[Coefficient::bias](1) == Approx(1e-4 * g0).epsilon(1e-15));
  CHECK(cfg.instruments[Coefficient::accel_scale_factor](2) == 5e-4);
}

TEST_CASE("sources are the non-zero (coefficient, axis) pairs, and add up", "[physics]") {
  const io::Config& cfg = test::nominal_config();
  const std::vector<Sourced> src = sources(cfg.instruments);
  // The memo's package: e0 x3, e1 x1, e2 x1, gyro SF x3, bias x3, pulse x3, accel SF x3.
  CHECK(src.size() == 17);
  CHECK(src.front().coefficient == Coefficient::drift);
  CHECK(src[3].coefficient == Coefficient::g_drift);
  CHECK(src[3].axis == 0);

  const Vector3d w(0.001, -0.002, 0.003), f(30.0, 0, 0);
  OutputErrors<double> sum;
  for (const Sourced& s : src) {
    const OutputErrors<double> o = output_errors(s, w, f, thrust_axis);
    sum.dw_b += o.dw_b;
    sum.df_b += o.df_b;
  }
  const OutputErrors<double> all = output_errors(cfg.instruments, w, f, thrust_axis);
  CHECK((all.dw_b - sum.dw_b).norm() <= 1e-15 * sum.dw_b.norm());
  CHECK((all.df_b - sum.df_b).norm() <= 1e-15 * sum.df_b.norm());
}

TEST_CASE("a package's channel map gives the sum of its sources' output errors", "[physics]") {
  // ChannelMap (the nonlinear flight's form of a package) against
  // output_errors source by source, at a general f_b and w_b: 1e-15.
  const io::Config& cfg = test::nominal_config();
  const Vector3d w(0.01, -0.02, 0.03), f(31.0, -2.5, 4.0);
  ChannelMap<double> map;
  for (const Sourced& s : sources(cfg.instruments)) {
    const SourceInput in = source_input(s.coefficient, s.axis, thrust_axis);
    map.add(in, basis_weights(in, s.value));
  }
  const OutputErrors<double> all = output_errors(cfg.instruments, w, f, thrust_axis), got = map(w, f);
  CHECK((got.dw_b - all.dw_b).norm() <= 1e-15 * all.dw_b.norm());
  CHECK((got.df_b - all.df_b).norm() <= 1e-15 * all.df_b.norm());
}

TEST_CASE("the g-sensitive drifts read the specific force along the trajectory's axis, the others their own", "[physics]") {
  for (int axis = 0; axis < 3; ++axis) {
    CHECK(source_input(Coefficient::g_drift, axis, thrust_axis).input_axis == 0);
    CHECK(source_input(Coefficient::g2_drift, axis, thrust_axis).input_axis == 0);
    CHECK(source_input(Coefficient::g_drift, axis, 2).input_axis == 2);
    CHECK(source_input(Coefficient::g_drift, axis, own_axis).input_axis == axis);
    CHECK(source_input(Coefficient::g2_drift, axis, own_axis).input_axis == axis);
    for (const int g_axis : {thrust_axis, own_axis}) {
      CHECK(source_input(Coefficient::gyro_scale_factor, axis, g_axis).input_axis == axis);
      CHECK(source_input(Coefficient::accel_scale_factor, axis, g_axis).input_axis == axis);
      CHECK(source_input(Coefficient::accel_scale_factor, axis, g_axis).channel == 3 + axis);
    }
  }
  CHECK(Missiond{}.g_sensitive_axis == thrust_axis);  // the memo's vehicle
  CHECK(test::parse_config("trajectory: {file: memo_trajectory.csv, g_sensitive_axis: z}\n", test::source_path("configs/imported_memo.yaml"))
            .trajectory()->g_sensitive_axis == 2);
}
