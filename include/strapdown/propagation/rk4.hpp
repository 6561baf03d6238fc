#pragma once
/// @file propagation/rk4.hpp
/// A generic fixed-step fourth-order Runge-Kutta kernel in the shape of
/// Boost.Odeint: a system `sys(const State& x, State& dxdt, T t)` and an
/// observer `obs(const State& x, T t)`. It knows nothing about rockets.

#include <cstddef>

namespace strapdown {

/// Classical RK4 for Eigen vector states. The four stage derivatives and the
/// stage state are members, sized on first use, so a step allocates nothing.
template <typename State>
class Rk4 {
 public:
  using Scalar = typename State::Scalar;

  /// Advances x from t to t + h.
  template <typename System>
  void do_step(System&& sys, State& x, Scalar t, Scalar h) {
    resize_like(x);
    const Scalar h2 = h / Scalar(2);
    sys(x, k1_, t);
    tmp_ = x + h2 * k1_;
    sys(tmp_, k2_, t + h2);
    tmp_ = x + h2 * k2_;
    sys(tmp_, k3_, t + h2);
    tmp_ = x + h * k3_;
    sys(tmp_, k4_, t + h);
    x += (h / Scalar(6)) * (k1_ + Scalar(2) * (k2_ + k3_) + k4_);
  }

 private:
  void resize_like(const State& x) {
    if (k1_.size() == x.size()) return;
    k1_.resize(x.size());
    k2_.resize(x.size());
    k3_.resize(x.size());
    k4_.resize(x.size());
    tmp_.resize(x.size());
  }

  State k1_, k2_, k3_, k4_, tmp_;
};

/// Takes n steps of h from t0, calling obs(x, t) after each; returns the end
/// time, computed as t0 + n h (not by accumulation) so it lands on events.
template <typename Stepper, typename System, typename State, typename T, typename Observer>
T integrate_n_steps(Stepper& stepper, System&& sys, State& x, T t0, T h, std::size_t n,
                    Observer&& obs) {
  for (std::size_t j = 0; j < n; ++j) {
    const T t = t0 + static_cast<T>(j) * h;
    stepper.do_step(sys, x, t, h);
    obs(static_cast<const State&>(x), t0 + static_cast<T>(j + 1) * h);
  }
  return t0 + static_cast<T>(n) * h;
}

/// integrate_n_steps without an observer.
template <typename Stepper, typename System, typename State, typename T>
T integrate_n_steps(Stepper& stepper, System&& sys, State& x, T t0, T h, std::size_t n) {
  return integrate_n_steps(stepper, sys, x, t0, h, n, [](const State&, T) {});
}

}  // namespace strapdown
