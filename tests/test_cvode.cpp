// The CVODE path (strapdown/cvode.hpp) against RK4 at 0.01 s.

#include "strapdown/cvode.hpp"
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
    const std::vector<BudgetRowd> rk4 = budget(cfg.mission, cfg.instruments, 0.01);
    const std::vector<BudgetRowd> cv = budget(cfg.mission, cfg.instruments, CvodePropagator{1e-10, 1e-12});
    REQUIRE(cv.size() == rk4.size());
    double worst = 0;
    for (std::size_t i = 0; i < rk4.size(); ++i) {
      INFO(file << " " << rk4[i].group << "," << rk4[i].coefficient);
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
  const Propagationd p = CvodePropagator{1e-10, 1e-12}(cfg.mission, sources(cfg.instruments));
  CHECK(std::string(p.integrator) == "cvode");
  CHECK(p.steps > 0);
  CHECK(p.steps < 81000);  // adaptive: far fewer than RK4's grid
  CHECK(p.time_s == 810.0);
  // Tighter tolerances take more steps.
  const Propagationd tight = CvodePropagator{1e-12, 1e-14}(cfg.mission, sources(cfg.instruments));
  CHECK(tight.steps > p.steps);
}
