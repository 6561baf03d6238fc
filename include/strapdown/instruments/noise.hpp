#pragma once
/// @file instruments/noise.hpp
/// The random terms' noise on a package's outputs, drawn step by step for
/// the nonlinear flights (propagation/nonlinear_flight.hpp).

#include "strapdown/instruments/instrument_errors.hpp"
#include "strapdown/instruments/random_terms.hpp"
#include "strapdown/instruments/sources.hpp"
#include "strapdown/random.hpp"

#include <array>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <vector>

namespace strapdown {

/// The random terms' noise on the instrument outputs during the flights in
/// the lanes of T (double: one), held constant over each RK4 step
/// (zero-order hold): white noise of PSD q as one sample of variance q/h
/// per step of h; a Gauss-Markov bias by its exact discretisation
/// b' = e^(-h/tau) b + sigma sqrt(1 - e^(-2h/tau)) w, from b(0) ~ N(0, sigma^2);
/// a random walk b' = b + sqrt(q h) w from b(0) = 0. A step holds the bias
/// at its start. Every lane has the same terms, each its own stream's
/// numbers. The factors of a step's length are kept from the last step of
/// that length.
template <typename T>
class InstrumentNoise {
 public:
  InstrumentNoise() = default;
  InstrumentNoise(const InstrumentErrorsd& errors, NoiseStreams<T>* streams) : streams_(streams) {
    for (const RandomTerm<double>& t : random_terms(errors)) {
      const SourceInput in = source_input(t.coefficient, t.axis, own_axis);
      terms_.push_back({info(t.coefficient).kind, in.channel, t.value, t.tau_s});
    }
    if (!terms_.empty() && !streams_)
      throw std::invalid_argument("an instrument package with random terms needs a random stream to be flown");
  }

  bool empty() const { return terms_.empty(); }

  /// Draws the outputs' noise for the next step, of length h.
  void step(double h) {
    out_.fill(T(0));
    for (Term& t : terms_) {
      switch (t.kind) {
        case Kind::white:
          if (h != t.factor_h) t.set_factors(h);
          out_[std::size_t(t.channel)] += t.white * (*streams_)();
          break;
        case Kind::gauss_markov:
          if (t.first) {
            t.state = t.root * (*streams_)();
          } else {
            if (t.last_h != t.factor_h) t.set_factors(t.last_h);
            t.state = t.decay * t.state + t.driven * (*streams_)();
          }
          out_[std::size_t(t.channel)] += t.state;
          break;
        case Kind::random_walk:
          if (!t.first) {
            if (t.last_h != t.factor_h) t.set_factors(t.last_h);
            t.state += t.driven * (*streams_)();
          }
          out_[std::size_t(t.channel)] += t.state;
          break;
        case Kind::deterministic: break;
      }
      t.first = false;
      t.last_h = h;
    }
  }

  /// dw_b (0-2) and df_b (3-5) during the current step, SI.
  const std::array<T, 6>& outputs() const { return out_; }

 private:
  struct Term {
    Kind kind;
    int channel;
    double root;  ///< SI PSD root, or sigma
    double tau;
    T state = T(0);
    bool first = true;
    double last_h = 0.0;
    double factor_h = -1.0;  ///< the step length the factors are for
    double white = 0.0, decay = 0.0, driven = 0.0;
    /// The factors of a step of length `of` (for white noise, the step
    /// being drawn; for a bias, the step just taken).
    void set_factors(double of) {
      factor_h = of;
      white = root * std::sqrt(1.0 / of);
      if (kind == Kind::gauss_markov) {
        decay = std::exp(-of / tau);
        driven = root * std::sqrt(-std::expm1(-2.0 * of / tau));
      } else {
        driven = root * std::sqrt(of);
      }
    }
  };
  std::vector<Term> terms_;
  NoiseStreams<T>* streams_ = nullptr;
  std::array<T, 6> out_{};
};

}  // namespace strapdown
