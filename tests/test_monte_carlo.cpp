// The Monte Carlo in lanes (analysis/monte_carlo.hpp): a sample does not
// depend on its lane, its batch or the thread count, and the flights in
// lanes are the previous release's one-at-a-time flights
// (tests/reference_nonlinear.hpp).

#include "reference_nonlinear.hpp"
#include "support.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

using namespace strapdown;

namespace {
// Every kind of term: drawn coefficients (drifts, a scale factor, a
// misalignment matrix, an initial misalignment, accelerometer bias and
// scale factor) and every random term's noise.
const io::Config& noisy_config() {
  static const io::Config cfg = test::memo_with(
      "instruments:\n"
      "  gyro: {drift_deg_h: [1, 2, 3], scale_factor_ppm: [0, 100, 0], arw_deg_rt_h: [0.1, 0.1, 0.1],"
      " misalignment_arcsec: [[0, 20, 0], [0, 0, 20], [20, 0, 0]],"
      " rate_random_walk_deg_h_rt_h: [1, 1, 1], bias_instability_deg_h: [1, 1, 1],"
      " bias_correlation_s: [100, 100, 100]}\n"
      "  initial_misalignment_deg: [0.01, 0.01, 0.01]\n"
      "  accelerometer: {bias_mg: [0.1, 0.1, 0.1], scale_factor_ppm: [100, 0, 0],"
      " vrw_m_s_rt_h: [0.02, 0.02, 0.02], bias_instability_ug: [50, 50, 50],"
      " bias_correlation_s: [300, 300, 300]}\n");
  return cfg;
}

bool same(const MonteCarloSample& a, const MonteCarloSample& b) {
  return a.dr_m == b.dr_m && a.dv_m_s == b.dv_m_s && a.dH_m == b.dH_m && a.da_m == b.da_m;
}

/// Sample b (flown as `how`) is sample a to 1e-12 of dR and of dV, or of
/// the dR and dV of `scale` where given.
void check_close(const MonteCarloSample& a, const MonteCarloSample& b, const char* how,
                 const MonteCarloSample* scale = nullptr) {
  const MonteCarloSample& s = scale ? *scale : a;
  const double dr = (a.dr_m - b.dr_m).norm() / s.dr_m.norm();
  const double dv = (a.dv_m_s - b.dv_m_s).norm() / s.dv_m_s.norm();
  INFO(how << ": dR " << dr << ", dV " << dv);
  CHECK(dr < 1e-12);
  CHECK(dv < 1e-12);
}
}  // namespace

TEST_CASE("a sample is the same bits in any lane, any batch and at any thread count", "[physics]") {
  // Samples 0-12 in batches of eight lanes on one thread; samples 3-9 on
  // two threads (sample 3 in lane 0, and the batches split elsewhere):
  // every sample identical bit for bit, with drawn coefficients and noise
  // (the CLI's and the library's lanes: monte_carlo_lanes). In batches of
  // four lanes, and one at a time in a double (no lanes), the same code is
  // compiled into other instructions, and which multiply-adds the compiler
  // fuses depends on the target (-march=native): the same to 1e-12.
  // Measured: lanes of four the same bits with AVX-512 (Intel), up to
  // 2.3e-13 with AVX2 (AMD EPYC); a double 0 to 3e-13.
  const io::Config& cfg = noisy_config();
  const double step_s = 0.1;
  const NavStated truth = fly_truth(cfg.mission(), step_s);
  const auto all = monte_carlo_samples<Pack<8>>(cfg.mission(), truth, cfg.instruments, 5, 0, 13, step_s, 1);
  const auto part = monte_carlo_samples<Pack<8>>(cfg.mission(), truth, cfg.instruments, 5, 3, 7, step_s, 2);
  const auto single = monte_carlo_samples<double>(cfg.mission(), truth, cfg.instruments, 5, 0, 13, step_s, 2);
  const auto four = monte_carlo_samples<Pack<4>>(cfg.mission(), truth, cfg.instruments, 5, 0, 13, step_s, 2);
  REQUIRE(all.size() == 13);
  REQUIRE(part.size() == 7);
  for (std::size_t i = 0; i < 13; ++i) {
    INFO("sample " << i);
    check_close(single[i], all[i], "in a double");
    check_close(all[i], four[i], "in lanes of four");
    if (i >= 3 && i < 10) CHECK(same(all[i], part[i - 3]));
  }
  CHECK(!same(all[0], all[1]));
  // monte_carlo_sample (one sample alone) and monte_carlo (the table's) agree.
  CHECK(same(monte_carlo_sample(cfg.mission(), cfg.instruments, 5, 4, step_s), all[4]));
  CHECK(same(monte_carlo(cfg.mission(), cfg.instruments, 13, 5, step_s, 2).samples[12], all[12]));
}

TEST_CASE("the flights in lanes are the previous one-at-a-time flights to 1e-11", "[physics]") {
  // The reference flies truth and indicated as one Eigen vector with the
  // generic Rk4, the package as Eigen products: the same equations in
  // another order of operations. Each sample's dR and dV (inertial) within
  // 1e-11 of their magnitudes, the reference's own floor: it moves by up
  // to 1e-11 between a build with fused multiply-adds and one without
  // (-ffp-contract=off), a rounding difference of r (7e6 m) in one step
  // being 1e-9 m, carried to injection. Which multiply-adds the compiler
  // fuses depends on what it inlines, and so on the file the flights are
  // compiled in: the same code measured 2e-13 at most with the samples
  // compiled in the tests' unity batch, 7.2e-13 in this file compiled
  // alone, and 1.8e-12 with the samples in a file of their own (g++
  // 12 -O3; the bar was 1e-12 until then). For the memo's package (drawn
  // coefficients only) and with noise. Under the sanitizers (-O1, a
  // coarser step: g++ 12 forms no fused multiply-adds there, clang 14
  // fuses within an expression): up to 3.4e-12 with g++, 1.2e-12 with clang.
  const double step_s = test::sanitized ? 0.1 : 0.02;
  const double bar = 1e-11;
  const std::size_t n = 8;
  for (const io::Config* cfg : {&test::nominal_config(), &noisy_config()}) {
    const Missiond& m = cfg->mission();
    const auto lanes = monte_carlo_samples(m, fly_truth(m, step_s), cfg->instruments, 11, 0, n, step_s, 2, {},
                                           Frame::inertial);
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Matrix<double, 6, 1> ref = reference::sample(m, cfg->instruments, 11, i, step_s);
      const double dr = (lanes[i].dr_m - ref.head<3>()).norm() / ref.head<3>().norm();
      const double dv = (lanes[i].dv_m_s - ref.tail<3>()).norm() / ref.tail<3>().norm();
      INFO(cfg->title << ", sample " << i << ": dR " << dr << ", dV " << dv);
      CHECK(dr < bar);
      CHECK(dv < bar);
    }
  }
}

TEST_CASE("flights side by side must share their random terms", "[physics]") {
  const io::Config& cfg = noisy_config();
  InstrumentErrorsd other = cfg.instruments;
  other[Coefficient::arw] *= 2;
  NoiseStreams<Pack<4>> noise(1, 0);
  CHECK_THROWS_AS((IndicatedSystem<Missiond, Pack<4>>(cfg.mission(),
                                                      {&cfg.instruments, &other, &other, &other}, &noise)),
                  std::invalid_argument);
  CHECK_THROWS_AS((IndicatedSystem<Missiond, Pack<4>>(cfg.mission(), {&cfg.instruments}, &noise)),
                  std::invalid_argument);
  CHECK_NOTHROW((IndicatedSystem<Missiond, Pack<4>>(
      cfg.mission(), {&cfg.instruments, &cfg.instruments, &cfg.instruments, &cfg.instruments}, &noise)));
}

namespace {
// A system with every member of a flight system but at_injection.
struct NoInjection {
  using State = NavLanes<double>;
  struct Measured {};
  void set_interval(const Interval<double>&) {}
  void at_event(State&, double) {}
  void begin_step(double) {}
  Measured measured(double, int) { return {}; }
  template <typename Put>
  void rates(const State&, const Measured&, int, Put&&) {}
  State initial_state() const { return {}; }
};

// The truth's flight, counting what the driver tells it.
struct CountingTruth : IndicatedSystem<Missiond, double> {
  using IndicatedSystem::IndicatedSystem;
  int events = 0, injections = 0;
  double injected_at = -1.0;
  void at_event(State& x, double t) {
    ++events;
    IndicatedSystem::at_event(x, t);
  }
  void at_injection(State&, double t) {
    ++injections;
    injected_at = t;
  }
};
}  // namespace

TEST_CASE("one flight driver: every nonlinear flight is a flight system, flown by fly_system", "[physics]") {
  // The concept (is_flight_system): each system of the library passes it,
  // one without a member does not.
  CHECK(is_flight_system_v<IndicatedSystem<Missiond, double>>);
  CHECK(is_flight_system_v<IndicatedSystem<Missiond, Pack<4>>>);
  CHECK(is_flight_system_v<TruthRecorder<Missiond>>);
  CHECK(is_flight_system_v<DifferenceSystem<Missiond, monte_carlo_single_lanes>>);
  CHECK(is_flight_system_v<AidedIndicatedSystem<Missiond, Pack<monte_carlo_lanes>>>);
  CHECK(is_flight_system_v<CountingTruth>);
  CHECK_FALSE(is_flight_system_v<NoInjection>);
  CHECK_FALSE(is_flight_system_v<double>);

  // The driver: an observer sees every step of the timeline, the system is
  // told of each event between intervals and once of injection, at its
  // time, and an observer changes nothing: the flight is fly_truth's to the
  // bit. (The flights' equations against an independent integration: the
  // test of the one-at-a-time flights above.)
  const Missiond m = noisy_config().mission();
  const double step_s = 0.1;
  const Timeline<double> grid = make_timeline(m, step_s);
  std::int64_t steps = 0;
  double last = -1.0;
  CountingTruth sys(m, {nullptr});
  const auto count = [&](const NavLanes<double>&, double t) {
    ++steps;
    last = t;
  };
  const NavState<double> x =
      nav_state(fly_system(sys, grid, surface_radius(m), StepObserver<decltype(count)&>(count)), 0);
  CHECK(steps == grid.total_steps());
  CHECK(last == grid.intervals.back().end_s);
  CHECK(sys.events == int(grid.intervals.size()) - 1);
  CHECK(sys.events > 0);
  CHECK(sys.injections == 1);
  CHECK(sys.injected_at == grid.intervals.back().end_s);
  const NavState<double> truth = fly_truth(m, step_s);
  CHECK(x.r_i == truth.r_i);
  CHECK(x.v_i == truth.v_i);
}

namespace {
// The largest relative difference of dR and dV (inertial) between two
// runs of the same samples.
double largest_difference(const std::vector<MonteCarloSample>& a, const std::vector<MonteCarloSample>& b) {
  double worst = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    worst = std::max(worst, (a[i].dr_m - b[i].dr_m).norm() / b[i].dr_m.norm());
    worst = std::max(worst, (a[i].dv_m_s - b[i].dv_m_s).norm() / b[i].dv_m_s.norm());
  }
  return worst;
}
}  // namespace

TEST_CASE("single precision: each sample is its double flight to 2e-4, the same bits in any lane and thread count",
          "[physics]") {
  // integration.monte_carlo: single flies each sample's difference from
  // the truth in floats (propagation/difference_flight.hpp) from the same
  // streams. Expected values: the double flights of the same samples
  // (which the test above holds to the one-at-a-time reference). Floats
  // carry 24 bits (6e-8); a step adds a ten-thousandth of dC or less, so
  // its sum rounds away the increment's last bits every step, and over
  // 40,500 steps (at 0.02 s) each sample's dR and dV come within 2e-4 of
  // the double flight's (bar; measured 9.2e-5 for the memo's package, 9.0e-5
  // with noise; with the sums compensated, 1.3e-5, but 20 % slower). A sample
  // RMS of N = 10^6 spreads by 7e-4. A wrong sign or a term left out of
  // the difference's rates is 1e-3 or more.
  const double step_s = test::sanitized ? 0.1 : 0.02;
  const std::size_t n = 13;
  for (const io::Config* cfg : {&test::nominal_config(), &noisy_config()}) {
    const Missiond& m = cfg->mission();
    const NavStated truth = fly_truth(m, step_s);
    const TruthTrack track = record_truth(m, step_s);
    CHECK(track.end.r_i == truth.r_i);  // the same flight, the same bits
    CHECK(track.end.v_i == truth.v_i);
    CHECK(track.end.C_ib == truth.C_ib);
    const auto exact = monte_carlo_samples(m, truth, cfg->instruments, 5, 0, n, step_s, 2, {}, Frame::inertial);
    const auto one = monte_carlo_samples(m, truth, cfg->instruments, 5, 0, n, step_s, 1, {}, Frame::inertial, &track);
    const auto part = monte_carlo_samples(m, truth, cfg->instruments, 5, 3, 7, step_s, 2, {}, Frame::inertial, &track);
    const double d = largest_difference(one, exact);
    INFO(cfg->title << ": largest relative difference from the double flights " << d);
    CHECK(d < 2e-4);
    CHECK(d > 0);  // other arithmetic indeed
    for (std::size_t i = 3; i < 10; ++i) CHECK(same(one[i], part[i - 3]));
    // Samples files of the two arithmetics do not merge: other fingerprints.
    CHECK(monte_carlo_fingerprint(truth, cfg->instruments, step_s, SampleArithmetic::single_difference) !=
          monte_carlo_fingerprint(truth, cfg->instruments, step_s));
  }
}

TEST_CASE("single precision: the point mass's difference by its series and in double", "[physics]") {
  // gravity_factor's a = (1 + q)^(-3/2) - 1 against the exact value in
  // long double: the binomial series for |q| <= 0.02 (relative bar 2^-22,
  // a float's rounding of the series' five terms), the logarithm in
  // double beyond it (one lane out of range takes every lane there).
  using System = DifferenceSystem<Missiond, 8>;
  for (float q0 : {-0.02f, -1e-3f, -1e-7f, 1e-9f, 3e-4f, 0.0199f, 0.02f, 0.05f, 0.5f, 3.0f}) {
    System::F q;
    for (int l = 0; l < 8; ++l) lane(q, l) = l == 7 ? 1e-4f : q0 * float(l + 1) / 8.0f;
    const System::F a = System::gravity_factor(q);
    for (int l = 0; l < 8; ++l) {
      const long double ql = lane(q, l);
      const long double exact = std::pow(1.0L + ql, -1.5L) - 1.0L;
      INFO("q " << lane(q, l) << ": a " << lane(a, l) << " against " << double(exact));
      CHECK(std::abs(lane(a, l) - exact) <= std::ldexp(1.0L, -22) * std::abs(exact));
    }
  }
}

TEST_CASE("with the filter in the loop a sample is the same bits in any lane, any batch and at any thread count",
          "[physics]") {
  // As above, each sample running the aided filter (analysis/monte_carlo.hpp,
  // AidedIndicatedSystem): GNSS position and velocity every second, a star
  // tracker from 600 s, the drifts, biases and gyro misalignments
  // estimated, the Gauss-Markov and random-walk terms as states. The
  // measurement noise is the sample's own stream: the filter's samples are
  // other numbers than the unaided ones, and the same bits in any lane of
  // the eight, any batch and thread count. In lanes of four the compiler
  // fuses other multiply-adds (the compensated package's a b + c,
  // LanePackages::errors, inlined into the filter's system): the dR and dV
  // differ in the last bits of R and V (measured with AVX2: dV by up to
  // 1.3e-12 m/s, one or two ulps of V), which is up to 3e-11 of the aided
  // dV itself (cm/s) and 4e-14 of the unaided sample's dV: to 1e-12 of the
  // unaided sample's dR and dV, the scale of the test above.
  const io::Config& cfg = noisy_config();
  const double step_s = 0.1;
  Aiding aiding;
  GnssAiding gnss;
  gnss.position_sigma_m = 5.0;
  gnss.velocity_sigma_m_s = 0.05;
  aiding.gnss = gnss;
  StarTrackerAiding star;
  star.sigma_rad = Vector3d(5, 5, 40) * (units::rad_per_deg / 3600);
  star.schedule.windows = {{600, 810}};
  aiding.star_tracker = star;
  aiding.estimate = {Coefficient::drift, Coefficient::bias, Coefficient::gyro_misalignment};
  const AidedSampling aided = aided_sampling(cfg.mission(), cfg.instruments, aiding, step_s);
  REQUIRE(aided.gains.random.size() == 9);  // the three stateful terms on three axes
  const NavStated truth = fly_truth(cfg.mission(), step_s);
  const auto fly = [&](auto lanes, std::uint64_t first, std::size_t count, unsigned threads) {
    return monte_carlo_samples<decltype(lanes)>(cfg.mission(), truth, cfg.instruments, 5, first, count, step_s,
                                                threads, {}, Frame::local, nullptr, &aided);
  };
  const auto all = fly(Pack<8>{}, 0, 13, 1);
  const auto part = fly(Pack<8>{}, 3, 7, 2);
  const auto four = fly(Pack<4>{}, 0, 13, 2);
  const auto unaided = monte_carlo_samples<Pack<8>>(cfg.mission(), truth, cfg.instruments, 5, 0, 13, step_s, 1);
  REQUIRE(all.size() == 13);
  for (std::size_t i = 0; i < 13; ++i) {
    INFO("sample " << i);
    check_close(all[i], four[i], "in lanes of four", &unaided[i]);
    if (i >= 3 && i < 10) CHECK(same(all[i], part[i - 3]));
    // The filter holds the position to tens of metres; unaided it is km.
    CHECK(all[i].dr_m.norm() < 0.02 * unaided[i].dr_m.norm());
  }
  CHECK(!same(all[0], all[1]));
}
