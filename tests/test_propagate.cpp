// Events, the step grid and the intervals the integration runs over.

#include "support.hpp"

#include <catch2/catch.hpp>

using namespace strapdown;

TEST_CASE("event intervals carry the phase and rates of their segment", "[physics]") {
  const Missiond& m = test::nominal_config().mission;
  const std::vector<Interval<double>> iv = event_intervals(m);
  // Distinct events of the memo's case: 0, 10, 20, 40, 54, 55, 75, 109, 110,
  // 252, 752, 776, 810 s, so 12 intervals.
  REQUIRE(iv.size() == 12);
  CHECK(iv[1].begin_s == 10.0);
  CHECK(iv[1].w_b(1) == Approx(3.2 * units::rad_per_deg));
  CHECK(iv[4].begin_s == 54.0);  // stage 1 coast, still in the 40-55 s pitch segment
  CHECK(!iv[4].phase.burning());
  CHECK(iv[4].w_b(1) == Approx(0.328 * units::rad_per_deg));
  CHECK(iv.back().end_s == 810.0);
  CHECK(iv.back().phase.stage == 3);
}

TEST_CASE("the step grid lands on every event, or says which one it misses", "[physics]") {
  const Missiond& m = test::nominal_config().mission;
  const Timeline<double> grid = make_timeline(m, 0.01);
  CHECK(grid.total_steps() == 81000);
  for (const Interval<double>& iv : grid.intervals) {
    CHECK(grid.time_at(iv.first_step) == Approx(iv.begin_s).margin(1e-9));
    CHECK(grid.time_at(iv.first_step + iv.steps) == Approx(iv.end_s).margin(1e-9));
  }
  CHECK_THROWS_WITH(make_timeline(m, 2.0), Catch::Contains("stage '1' coast end at t = 55 s is not a whole number of 2 s steps"));
  CHECK_THROWS_AS(make_timeline(m, 0.0), TimelineError);
}

TEST_CASE("a source acts only inside its window", "[physics]") {
  const Missiond m = test::one_stage(90.0, 10.0, 4.0, 30.0, 60.0, 0.0);
  Sourced early{Coefficient::bias, 0, 1e-4};
  early.window_end_s = 30.0;
  Sourced late{Coefficient::bias, 0, 1e-4};
  late.window_begin_s = 30.0;
  // The window splits the burn at an event: add a rate change at 30 s.
  Missiond split = m;
  split.program.segments.push_back({30.0, 60.0, Vector3d::Zero()});
  const Propagationd p = propagate(split, {early, late, Sourced{Coefficient::bias, 0, 1e-4}}, 0.01);
  // Gravity off, no rotation: dV = b g0 (time the source was on).
  const double bg = 1e-4 * m.constants.g0_m_s2;
  CHECK(p.errors[0].dv_i.norm() == Approx(bg * 30.0).epsilon(1e-12));
  CHECK(p.errors[1].dv_i.norm() == Approx(bg * 30.0).epsilon(1e-12));
  CHECK((p.errors[0].dv_i + p.errors[1].dv_i - p.errors[2].dv_i).norm() < 1e-12 * bg * 60.0);
}
