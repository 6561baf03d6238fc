#pragma once
/// @file analysis/guided_monte_carlo.hpp
/// The guided vehicle's Monte Carlo (docs/model.md section 9): each sample
/// draws every configured deterministic coefficient (draw_errors: the
/// unguided Monte Carlo's draws, from its stream) and then, from the same
/// stream, each vehicle dispersion, and flies the nonlinear guided flight
/// with everything in the loop (fly_guided: the navigation computer's
/// equations, the law solved every cycle from the navigated state, the
/// dispersed vehicle flown and the nominal one the law's model). Its true
/// error is the true state where its engine stops less the nominal's at
/// its cutoff (the dispersion table's quantity), its navigation error the
/// navigated state less the true one there (the budget's).

#include "strapdown/analysis/guidance.hpp"
#include "strapdown/analysis/monte_carlo.hpp"
#include "strapdown/nominal/vehicle_dispersion.hpp"
#include "strapdown/parallel.hpp"
#include "strapdown/random.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace strapdown {

/// One guided sample's errors at its cutoff.
struct GuidedSample {
  MonteCarloSample truth;       ///< true less nominal, in the nominal's local frame at injection (or inertial)
  MonteCarloSample navigation;  ///< navigated less true, in the true state's local frame (or inertial)
  double dtc_s = 0.0;           ///< the cutoff's change
  double propellant_kg = 0.0;   ///< left at cutoff; negative: the sample's stage ran out before it
  bool out_of_propellant() const { return propellant_kg < 0.0; }
};

/// Sample `index` of the sequence of `seed`: its coefficients (sigma),
/// then its vehicle terms (vd, each N(0, 1) times its sigma), from
/// GaussianStream(seed, index); flown about the guided nominal gn of base
/// with guidance g by RK4 at step_s. `nominal_end` is the nominal's state
/// at cutoff (fly_truth of gn.mission).
inline GuidedSample guided_sample(const GuidedNominal& gn, const Missiond& base, const Guidance& g,
                                  const NavState<double>& nominal_end, const InstrumentErrorsd& sigma,
                                  const std::vector<VehicleDispersion>& vd, std::uint64_t seed, std::uint64_t index,
                                  double step_s, Frame frame) {
  GaussianStream normal(seed, index);
  const InstrumentErrorsd package = draw_errors(sigma, normal);
  std::vector<double> k(vd.size());
  for (double& x : k) x = normal();
  const Vehicled vehicle = dispersed_vehicle(base.vehicle, vd, k);
  const GuidedFlight f = fly_guided(gn, base, g, package, step_s, &vehicle);
  const double mu = base.constants.mu_m3_s2;
  GuidedSample s;
  s.truth = sample_errors(nominal_end, f.truth, mu, frame);
  s.navigation = sample_errors(f.truth, f.navigated, mu, frame);
  s.dtc_s = f.cutoff_s - gn.cutoff_s;
  s.propellant_kg = f.propellant_kg;
  return s;
}

/// A guided Monte Carlo: its samples, the RMS of each column over those
/// that reached cutoff with propellant left (the others counted, not in
/// the RMS), and the cutoff's RMS change.
struct GuidedMonteCarlo {
  std::vector<GuidedSample> samples;
  std::size_t out_of_propellant = 0;
  BudgetRowd truth_rms, navigation_rms;
  double dtc_rms_s = 0.0;
};

/// Samples first to first + count - 1 of the sequence of `seed`
/// (guided_sample), on `threads` threads: a sample's bits do not depend
/// on them.
/// @throws std::invalid_argument for a package with random terms
/// (fly_guided's).
inline GuidedMonteCarlo guided_monte_carlo(const GuidedNominal& gn, const Missiond& base, const Guidance& g,
                                           const InstrumentErrorsd& sigma, const std::vector<VehicleDispersion>& vd,
                                           std::uint64_t seed, std::uint64_t first, std::size_t count, double step_s,
                                           unsigned threads = 0, const Progress& progress = {},
                                           Frame frame = Frame::local) {
  if (!random_terms(sigma).empty())
    throw std::invalid_argument("the guided Monte Carlo draws the deterministic coefficients only: the package has "
                                "random terms (not yet flown with the guidance)");
  const NavState<double> nominal_end = fly_truth(gn.mission, step_s);
  GuidedMonteCarlo mc;
  mc.samples.resize(count);
  parallel_for(count, threads, [&](std::size_t i) {
    mc.samples[i] = guided_sample(gn, base, g, nominal_end, sigma, vd, seed, first + i, step_s, frame);
  }, progress);
  std::vector<MonteCarloSample> truth, navigation;
  double dtc = 0.0;
  for (const GuidedSample& s : mc.samples) {  // in sample order: the same bits whatever the threads
    if (s.out_of_propellant()) {
      ++mc.out_of_propellant;
      continue;
    }
    truth.push_back(s.truth);
    navigation.push_back(s.navigation);
    dtc += s.dtc_s * s.dtc_s;
  }
  mc.truth_rms = sample_rms(truth);
  mc.navigation_rms = sample_rms(navigation);
  mc.dtc_rms_s = truth.empty() ? 0.0 : std::sqrt(dtc / double(truth.size()));
  return mc;
}

}  // namespace strapdown
