// The CVODE path (strapdown/propagation/cvode.hpp) against RK4 at 0.01 s.

#include "strapdown/propagation/cvode.hpp"
#include "support.hpp"

#include <catch2/catch.hpp>

using namespace strapdown;

namespace {
/// Agreement to 1e-6 relative, or 1e-9 absolute near zero (the bar).
bool close(double a, double b) { return std::abs(a - b) <= std::max(1e-6 * std::abs(b), 1e-9); }
}  // namespace

TEST_CASE("CVODE at rtol 1e-10 reproduces the RK4 budget to 1e-6", "[physics]") {
  for (const char* file : {"configs/nominal.yaml", "configs/three_stage_roll_yaw.yaml"}) {
    const io::Config cfg = test::load_config(test::source_path(file));
    const std::vector<BudgetRowd> rk4 = budget(cfg.mission(), cfg.instruments, 0.01);
    const std::vector<BudgetRowd> cv = budget(cfg.mission(), cfg.instruments, CvodePropagator{1e-10, 1e-12});
    REQUIRE(cv.size() == rk4.size());
    double worst = 0;
    for (std::size_t i = 0; i < rk4.size(); ++i) {
      INFO(file << " " << group_name(rk4[i].group) << "," << rk4[i].coefficient);
      for (int j = 0; j < 3; ++j) {
        CHECK(close(cv[i].dv_m_s(j), rk4[i].dv_m_s(j)));
        CHECK(close(cv[i].dr_m(j) / 1e3, rk4[i].dr_m(j) / 1e3));  // in the CSV's km
        if (rk4[i].dr_m(j) > 1e-3) worst = std::max(worst, std::abs(cv[i].dr_m(j) / rk4[i].dr_m(j) - 1));
      }
      CHECK(close(cv[i].dH_m / 1e3, rk4[i].dH_m / 1e3));
      CHECK(close(cv[i].E, rk4[i].E));
      CHECK(close(cv[i].da_m / 1e3, rk4[i].da_m / 1e3));
    }
    WARN(file << ": worst relative difference CVODE vs RK4 on dR " << worst);
  }
}

TEST_CASE("CVODE counts its steps and stops on every event", "[physics]") {
  const io::Config& cfg = test::nominal_config();
  const Propagationd p = CvodePropagator{1e-10, 1e-12}(cfg.mission(), sources(cfg.instruments));
  CHECK(std::string(p.integrator) == "cvode");
  CHECK(p.steps > 0);
  CHECK(p.steps < 81000);  // adaptive: far fewer than RK4's grid
  CHECK(p.time_s == 810.0);
  // Tighter tolerances take more steps.
  const Propagationd tight = CvodePropagator{1e-12, 1e-14}(cfg.mission(), sources(cfg.instruments));
  CHECK(tight.steps > p.steps);
}

TEST_CASE("CVODE carries an impulsive burn's jump like RK4", "[physics]") {
  // A given nominal resting on the surface, kicked 500 m/s upward at 100 s
  // (a repeated time whose V jumps), then rising; f given (the ground's
  // -g, then nothing). The two integrators about the same nominal and jump
  // conditions agree to 1e-6; the jump itself is s dV (test_ephemeris).
  const Constantsd k;
  const double g = k.mu_m3_s2 / (k.earth_radius_m * k.earth_radius_m);
  std::vector<TrajectorySampled> s;
  for (double t : {0.0, 50.0, 100.0}) {
    TrajectorySampled x;
    x.t_s = t;
    x.r_i << 0, 0, k.earth_radius_m;
    x.f_b << 0, 0, g;
    s.push_back(x);
  }
  for (double t : {100.0, 110.0, 120.0, 130.0, 140.0}) {
    TrajectorySampled x;
    x.t_s = t;
    const double dt = t - 100.0;
    x.r_i << 0, 0, k.earth_radius_m + 500.0 * dt - g * dt * dt / 2;
    x.v_i << 0, 0, 500.0 - g * dt;
    s.push_back(x);
  }
  const SampledTrajectoryd tr(s, k);
  REQUIRE(tr.impulses().size() == 1);
  const std::vector<Sourced> src = {{Coefficient::accel_scale_factor, 2, 5e-4}, {Coefficient::drift, 0, 0.1}};
  const Propagationd rk4 = propagate(tr, src, 0.01);
  const Propagationd cv = CvodePropagator{1e-10, 1e-12}(tr, src);
  for (std::size_t i = 0; i < src.size(); ++i) {
    INFO("source " << i << ": RK4 dV " << rk4.errors[i].dv_i.transpose() << ", CVODE " << cv.errors[i].dv_i.transpose());
    CHECK((cv.errors[i].dv_i - rk4.errors[i].dv_i).norm() <= 1e-6 * rk4.errors[i].dv_i.norm());
    CHECK((cv.errors[i].dr_i - rk4.errors[i].dr_i).norm() <= 1e-6 * rk4.errors[i].dr_i.norm());
  }
  CHECK(rk4.errors[0].dv_i.norm() > 0.2);  // the jump's 0.25 m/s (the coast after it has f = 0)
}
