// Benchmarks of the budget computation (Google Benchmark). Built by CMake,
// not run by ctest; scripts/bench.sh runs it and prints the figures.

#include "strapdown/io/config.hpp"
#include "strapdown/io/tables.hpp"
#include "strapdown/strapdown.hpp"
#include "strapdown/analysis/export.hpp"

#ifdef STRAPDOWN_HAVE_CVODE
#include "strapdown/propagation/cvode.hpp"
#endif

#include <benchmark/benchmark.h>

#include <string>
#include <vector>

using namespace strapdown;

namespace {

const io::Config& nominal() {
  static const io::Config cfg = io::load_config(std::string(STRAPDOWN_SOURCE_DIR) + "/configs/nominal.yaml");
  return cfg;
}

/// The (coefficient, axis) pairs that have an input in the memo's flight
/// (the gyro scale factor only about the pitch axis, the pulse-rebalance
/// and accelerometer scale factors only along the thrust): each takes a
/// lane. A pair without input (gyro scale factor about x, say) costs
/// nothing and would hide the cost per source.
std::vector<Sourced> live_pairs() {
  std::vector<Sourced> out;
  for (Coefficient c : memo_coefficients())
    for (int axis = 0; axis < 3; ++axis) {
      const Sourced s{c, axis, 1.0};
      if (source_lanes(nominal().mission(), {s}).of[0] != Lanes::none) out.push_back(s);
    }
  return out;
}

/// n sources cycling through the live pairs; past them the pairs repeat
/// with another value, so every source is a separate state.
std::vector<Sourced> n_sources(int n) {
  static const std::vector<Sourced> pairs = live_pairs();
  std::vector<Sourced> out;
  for (int k = 0; k < n; ++k) {
    Sourced s = pairs[std::size_t(k) % pairs.size()];
    s.value = 1.0 + double(std::size_t(k) / pairs.size());
    out.push_back(s);
  }
  return out;
}

void set_counters(benchmark::State& state, double steps, const std::vector<Sourced>& src) {
  const double sources = double(src.size());
  const double lanes = double(source_lanes(nominal().mission(), src).total);
  state.counters["steps"] = steps;
  state.counters["sources"] = sources;
  state.counters["lanes"] = lanes;
  state.counters["ns_per_step"] =
      benchmark::Counter(steps, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  if (sources > 0)
    state.counters["ns_per_step_source"] = benchmark::Counter(
        steps * sources, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

}  // namespace

static void nominal_trajectory(benchmark::State& state) {
  const Missiond& m = nominal().mission();
  for (auto _ : state) benchmark::DoNotOptimize(propagate_nominal(m, default_step_s));
  set_counters(state, 81000, {});
}
BENCHMARK(nominal_trajectory)->Unit(benchmark::kMillisecond);

static void budget_rk4(benchmark::State& state) {
  const io::Config& cfg = nominal();
  for (auto _ : state) benchmark::DoNotOptimize(budget(cfg.mission(), cfg.instruments, default_step_s));
  set_counters(state, 81000, sources(cfg.instruments));
}
BENCHMARK(budget_rk4)->Unit(benchmark::kMillisecond);

static void budget_imported(benchmark::State& state) {
  // The same budget flown on the memo's nominal imported as samples every
  // 0.1 s (--table trajectory --every 0.1): interpolation in place of the
  // integrated nominal. The goal: within 1.5x of budget_rk4.
  const io::Config& cfg = nominal();
  static const SampledTrajectoryd imported(sample_trajectory(cfg.mission(), default_step_s, 0.1), cfg.mission().constants);
  for (auto _ : state) benchmark::DoNotOptimize(budget(imported, cfg.instruments, default_step_s));
  set_counters(state, 81000, sources(cfg.instruments));
}
BENCHMARK(budget_imported)->Unit(benchmark::kMillisecond);

/// Every random term on every axis, at a tactical grade (the HG1700's ARW
/// and VRW, and a bias instability and rate random walk of that order).
InstrumentErrorsd every_random_term() {
  InstrumentErrorsd e;
  e[Coefficient::arw].setConstant(0.125);
  e[Coefficient::gyro_bias_instability].setConstant(0.5);
  e.tau(Coefficient::gyro_bias_instability).setConstant(300.0);
  e[Coefficient::rate_random_walk].setConstant(1.0);
  e[Coefficient::vrw].setConstant(0.02);
  e[Coefficient::accel_bias_instability].setConstant(50.0);
  e.tau(Coefficient::accel_bias_instability).setConstant(300.0);
  return from_config_units(e, Constantsd{}.g0_m_s2);  // given in deg/sqrt(h), deg/h, ug, ...
}

static void covariance_random(benchmark::State& state) {
  // The covariance of every random term (5 terms x 3 axes = 15) for the
  // memo's case, with its own RK4 pass of the nominal: the goal is
  // no more than budget_rk4 (the 17 deterministic sources).
  const io::Config& cfg = nominal();
  const InstrumentErrorsd e = every_random_term();
  for (auto _ : state) benchmark::DoNotOptimize(random_covariance(cfg.mission(), e, default_step_s));
  set_counters(state, 81000, {});
  state.counters["terms"] = double(random_terms(e).size());
}
BENCHMARK(covariance_random)->Unit(benchmark::kMillisecond);

static void budget_rk4_random(benchmark::State& state) {
  // budget_rk4's package plus every random term: the budget as the CLI
  // computes it, the random terms' lanes riding in the sources' pass. The
  // cost of the random terms is this less budget_rk4.
  const io::Config& cfg = nominal();
  InstrumentErrorsd e = every_random_term();
  for (Coefficient c : memo_coefficients()) e[c] = cfg.instruments[c];
  for (auto _ : state) benchmark::DoNotOptimize(budget(cfg.mission(), e, default_step_s));
  set_counters(state, 81000, sources(e));
  state.counters["terms"] = double(random_terms(e).size());
}
BENCHMARK(budget_rk4_random)->Unit(benchmark::kMillisecond);

const io::Config& config(const char* name) {
  static std::vector<std::pair<std::string, io::Config>> loaded;
  for (const auto& [n, c] : loaded)
    if (n == name) return c;
  loaded.emplace_back(name, io::load_config(std::string(STRAPDOWN_SOURCE_DIR) + "/configs/" + name));
  return loaded.back().second;
}

static void budget_of(benchmark::State& state, const char* name) {
  // The budget of a config as the CLI computes it: aided when the config
  // has `aiding` (analysis/aided.hpp). The cost of aiding is
  // memo_hg1700_gnss against memo_hg1700 (issue 23's goal: at most 2x).
  const io::Config& cfg = config(name);
  for (auto _ : state)
    benchmark::DoNotOptimize(budget(cfg.mission(), cfg.instruments, default_step_s, Frame::local, cfg.aiding));
  set_counters(state, 81000, sources(cfg.instruments));
}
BENCHMARK_CAPTURE(budget_of, memo_hg1700, "memo_hg1700.yaml")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(budget_of, memo_hg1700_gnss, "memo_hg1700_gnss.yaml")->Unit(benchmark::kMillisecond);

static void budget_random_gnss(benchmark::State& state) {
  // budget_rk4_random's package (17 sources, 15 random terms, six of them
  // Gauss-Markov and three rate random walks: 9 + 17 + 9 filter states)
  // with GNSS position at 1 Hz and every bias estimated.
  const io::Config& cfg = nominal();
  InstrumentErrorsd e = every_random_term();
  for (Coefficient c : memo_coefficients()) e[c] = cfg.instruments[c];
  Aiding a;
  a.gnss = GnssAiding{5.0, 0.0, {}};
  a.estimate = {Coefficient::drift, Coefficient::bias};
  for (auto _ : state) benchmark::DoNotOptimize(budget(cfg.mission(), e, default_step_s, Frame::local, a));
  set_counters(state, 81000, sources(e));
  state.counters["terms"] = double(random_terms(e).size());
}
BENCHMARK(budget_random_gnss)->Unit(benchmark::kMillisecond);

#ifdef STRAPDOWN_HAVE_CVODE
static void budget_cvode(benchmark::State& state) {
  const io::Config& cfg = nominal();
  long steps = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(budget(cfg.mission(), cfg.instruments, CvodePropagator{1e-10, 1e-12}));
  }
  steps = long(CvodePropagator{1e-10, 1e-12}(cfg.mission(), sources(cfg.instruments)).steps);
  set_counters(state, double(steps), sources(cfg.instruments));
}
BENCHMARK(budget_cvode)->Unit(benchmark::kMillisecond);
#endif

static void per_source_table(benchmark::State& state) {
  const io::Config& cfg = nominal();
  for (auto _ : state) benchmark::DoNotOptimize(per_source(cfg.mission(), default_step_s));
  set_counters(state, 81000, unit_sources(Constantsd{}.g0_m_s2));
}
BENCHMARK(per_source_table)->Unit(benchmark::kMillisecond);

// One batch of monte_carlo_lanes samples side by side (the nonlinear
// navigation equations with every coefficient drawn), the truth flown
// beforehand; samples_per_s on one thread.
static void monte_carlo_batch_of(benchmark::State& state, const io::Config& cfg) {
  const NavStated truth = fly_truth(cfg.mission(), default_step_s);
  for (auto _ : state)
    benchmark::DoNotOptimize(
        monte_carlo_samples(cfg.mission(), truth, cfg.instruments, 1, 0, monte_carlo_lanes, default_step_s, 1));
  set_counters(state, 81000, {});
  state.counters["samples_per_s"] = benchmark::Counter(monte_carlo_lanes, benchmark::Counter::kIsIterationInvariantRate);
}

static void monte_carlo_batch(benchmark::State& state) { monte_carlo_batch_of(state, nominal()); }
BENCHMARK(monte_carlo_batch)->Unit(benchmark::kMillisecond);

// One batch of monte_carlo_single_lanes samples in single precision
// (integration.monte_carlo: single), the truth's track recorded beforehand.
static void monte_carlo_single_batch_of(benchmark::State& state, const io::Config& cfg) {
  const NavStated truth = fly_truth(cfg.mission(), default_step_s);
  const TruthTrack track = record_truth(cfg.mission(), default_step_s);
  for (auto _ : state)
    benchmark::DoNotOptimize(monte_carlo_samples(cfg.mission(), truth, cfg.instruments, 1, 0,
                                                 monte_carlo_single_lanes, default_step_s, 1, {}, Frame::local,
                                                 &track));
  set_counters(state, 81000, {});
  state.counters["samples_per_s"] =
      benchmark::Counter(monte_carlo_single_lanes, benchmark::Counter::kIsIterationInvariantRate);
}
static void monte_carlo_single_batch(benchmark::State& state) { monte_carlo_single_batch_of(state, nominal()); }
BENCHMARK(monte_carlo_single_batch)->Unit(benchmark::kMillisecond);

static void monte_carlo_batch_noise(benchmark::State& state) {
  // The HG1700 preset (configs/memo_hg1700.yaml): its six white-noise
  // terms draw six numbers per step and sample.
  static const io::Config cfg = io::load_config(std::string(STRAPDOWN_SOURCE_DIR) + "/configs/memo_hg1700.yaml");
  monte_carlo_batch_of(state, cfg);
}
BENCHMARK(monte_carlo_batch_noise)->Unit(benchmark::kMillisecond);
static void monte_carlo_single_batch_noise(benchmark::State& state) {
  static const io::Config cfg = io::load_config(std::string(STRAPDOWN_SOURCE_DIR) + "/configs/memo_hg1700.yaml");
  monte_carlo_single_batch_of(state, cfg);
}
BENCHMARK(monte_carlo_single_batch_noise)->Unit(benchmark::kMillisecond);

// The sources by the default propagator (the transition method), and each
// in its lane (the direct propagation, the default before issue 21).
static void scaling_sources_of(benchmark::State& state, SourceMethod method) {
  const Missiond& m = nominal().mission();
  const std::vector<Sourced> src = n_sources(int(state.range(0)));
  const Rk4Propagatord p{default_step_s, method};
  for (auto _ : state) benchmark::DoNotOptimize(p(m, src));
  set_counters(state, 81000, src);
}
static void scaling_sources(benchmark::State& state) { scaling_sources_of(state, SourceMethod::transition); }
static void scaling_sources_direct(benchmark::State& state) { scaling_sources_of(state, SourceMethod::direct); }
BENCHMARK(scaling_sources)->Arg(1)->Arg(6)->Arg(12)->Arg(24)->Arg(48)->Arg(64)->Unit(benchmark::kMillisecond);
BENCHMARK(scaling_sources_direct)->Arg(1)->Arg(6)->Arg(12)->Arg(24)->Arg(48)->Arg(64)->Unit(benchmark::kMillisecond);

static void scaling_step(benchmark::State& state) {
  // The memo's 17 sources at steps of 0.04, 0.02, 0.01 and 0.005 s
  // (argument in microseconds).
  const io::Config& cfg = nominal();
  const std::vector<Sourced> src = sources(cfg.instruments);
  const double h = double(state.range(0)) * 1e-6;
  for (auto _ : state) benchmark::DoNotOptimize(propagate(cfg.mission(), src, h));
  set_counters(state, 810.0 / h, src);
}
BENCHMARK(scaling_step)->Arg(40000)->Arg(20000)->Arg(10000)->Arg(5000)->Unit(benchmark::kMillisecond);

// A table as a front end asks for it (io::make_table: the flight and its
// CSV text), the call the Python package makes: scripts/bench_python.py
// sets strapdown.table against these. The monte-carlo case flies 256
// samples on two threads at the config's step.
static void make_table(benchmark::State& state, const char* name) {
  io::TableRequest request;
  request.table = name;
  request.settings.samples = 256;
  request.settings.threads = 2;
  for (auto _ : state) {
    io::TableNotes notes;
    benchmark::DoNotOptimize(io::make_table(nominal(), request, notes));
  }
}
BENCHMARK_CAPTURE(make_table, budget, "budget")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(make_table, per_source, "per-source")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(make_table, monte_carlo, "monte-carlo")->Unit(benchmark::kMillisecond);

// The guided vehicle (configs/guided_two_stage.yaml, its step 0.01 s),
// side by side in one run: its guided nominal; the budget of that nominal
// flown as a program (the unguided budget of the same vehicle) and with
// the guidance (make_table: the guided nominal flown first); the
// dispersion with the law in the loop, given the nominal and as a table;
// and the guided Monte Carlo on two threads (samples/s).
namespace {
const io::Config& guided() {
  static const io::Config cfg =
      io::load_config(std::string(STRAPDOWN_SOURCE_DIR) + "/configs/guided_two_stage.yaml");
  return cfg;
}
const GuidedNominal& guided_flown() {
  static const GuidedNominal g = guided_nominal(guided().mission(), *guided().guidance, guided().integration.step_s);
  return g;
}
}  // namespace

static void guided_nominal_flight(benchmark::State& state) {
  for (auto _ : state)
    benchmark::DoNotOptimize(guided_nominal(guided().mission(), *guided().guidance, guided().integration.step_s));
}
BENCHMARK(guided_nominal_flight)->Unit(benchmark::kMillisecond);

static void guided_vehicle_budget_unguided(benchmark::State& state) {
  const Rk4Propagatord rk4{guided().integration.step_s};
  for (auto _ : state) benchmark::DoNotOptimize(budget(guided_flown().mission, guided().instruments, rk4));
}
BENCHMARK(guided_vehicle_budget_unguided)->Unit(benchmark::kMillisecond);

static void guided_dispersion_of_nominal(benchmark::State& state) {
  const io::Config& c = guided();
  for (auto _ : state)
    benchmark::DoNotOptimize(
        guided_dispersion(guided_flown(), *c.guidance, c.instruments, c.integration.step_s, 1.0, c.vehicle_dispersions));
}
BENCHMARK(guided_dispersion_of_nominal)->Unit(benchmark::kMillisecond);

static void guided_table(benchmark::State& state, const char* name) {
  io::TableRequest request;
  request.table = name;
  for (auto _ : state) {
    io::TableNotes notes;
    benchmark::DoNotOptimize(io::make_table(guided(), request, notes));
  }
}
BENCHMARK_CAPTURE(guided_table, budget, "budget")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(guided_table, dispersion, "dispersion")->Unit(benchmark::kMillisecond);

static void guided_monte_carlo_samples(benchmark::State& state) {
  const io::Config& c = guided();
  Missiond base = guided_flown().mission;
  base.vehicle.stages[c.guidance->stages.back()].cutoff_s = 0.0;
  const std::size_t n = 32;
  for (auto _ : state)
    benchmark::DoNotOptimize(guided_monte_carlo(guided_flown(), base, *c.guidance, c.instruments,
                                                c.vehicle_dispersions, 1, 0, n, c.integration.step_s, 2));
  state.counters["samples_per_s"] = benchmark::Counter(double(n), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(guided_monte_carlo_samples)->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
