// Stages, the burn/coast timeline and the thrust acceleration (memo Table 1).

#include "support.hpp"

#include <catch2/catch.hpp>

using namespace strapdown;

TEST_CASE("the memo's timeline: four burns, three coasts, injection at 810 s", "[physics]") {
  const Vehicled& v = test::nominal_config().mission().vehicle;
  const std::vector<Phase<double>> p = v.phases();
  REQUIRE(p.size() == 7);  // stage 4 has no coast
  CHECK(p[0].burning());
  CHECK(p[0].end_s == 54.0);
  CHECK(!p[1].burning());
  CHECK(p[1].end_s == 55.0);
  CHECK(p[4].begin_s == 110.0);
  CHECK(p[5].end_s == 776.0);
  CHECK(p[6].end_s == 810.0);
  CHECK(v.injection_time_s() == 810.0);
  CHECK(v.final_mass_t() == 0.39);
}

TEST_CASE("thrust acceleration: T g0 / m with the mass falling linearly", "[physics]") {
  const Vehicled& v = test::nominal_config().mission().vehicle;
  const std::vector<Phase<double>> p = v.phases();
  const double g0 = 9.80665;
  // Stage 1: 146 tf on 51.53 t at ignition, on 21.13 t at burnout (Table 1).
  CHECK(v.thrust_acceleration(p[0], 0.0, g0) == Approx(146.0 * g0 / 51.53).epsilon(1e-15));
  CHECK(v.thrust_acceleration(p[0], 27.0, g0) == Approx(146.0 * g0 / ((51.53 + 21.13) / 2)).epsilon(1e-15));
  CHECK(v.thrust_acceleration(p[0], 54.0, g0) == Approx(146.0 * g0 / 21.13).epsilon(1e-15));
  CHECK(v.thrust_acceleration(p[1], 54.5, g0) == 0.0);  // coasting
  // Stage 4 starts at 776 s on its own total mass.
  CHECK(v.thrust_acceleration(p[6], 776.0, g0) == Approx(5.2 * g0 / 1.03).epsilon(1e-15));
}

TEST_CASE("Isp checks the masses: propellant from thrust, burn and Isp", "[physics]") {
  const Staged s{"1", 51.53, 21.13, 146.0, 260.0, 54.0, 1.0};
  CHECK(s.propellant_from_isp_t() == Approx(146.0 * 54.0 / 260.0));
  // Memo Table 1: 30.32 t from Isp against 30.40 t from the masses, 0.3 % apart.
  CHECK(std::abs(s.propellant_from_isp_t() / (s.total_mass_t - s.burnout_mass_t) - 1) < 0.003);
}
