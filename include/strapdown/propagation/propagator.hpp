#pragma once
/// @file propagation/propagator.hpp
/// Propagators: the objects the analyses take to fly a trajectory's
/// nominal and sources to injection (RK4 here, CVODE in cvode.hpp), and
/// what an analysis accepts in their place (a step in seconds).

#include "strapdown/propagation/propagate.hpp"
#include "strapdown/propagation/transition.hpp"

#include <optional>
#include <type_traits>
#include <vector>

namespace strapdown {

/// A *propagator* flies a trajectory's nominal and sources to injection,
/// as an object the analyses take (checked by `is_propagator_v`):
///
///     Propagation<T> operator()(const Trajectory&, const std::vector<Source<T>>&) const;
///     T random_step_s() const;               // the RK4 step of the random terms' covariance beside it
///     std::optional<T> rk4_step_s() const;   // the fixed RK4 step it flies, if it flies RK4 on
///                                            // the timeline (then a budget's sources and random
///                                            // terms share one pass), else nullopt
///
/// Rk4Propagator below and CvodePropagator (cvode.hpp) are the two here.
/// A propagator may also have a member `SourceMethod sources`: how a
/// budget's one pass (propagate_with_covariance) computes the sources.
template <typename T>
struct Rk4Propagator {
  T step_s = T(default_step_s);
  /// The sources by the transition matrix (transition.hpp), or each in a
  /// lane of its own (propagate).
  SourceMethod sources = SourceMethod::transition;
  template <typename Trajectory>
  Propagation<T> operator()(const Trajectory& traj, const std::vector<Source<T>>& src) const {
    if (sources == SourceMethod::direct) return propagate(traj, src, step_s);
    return propagate_by_transition(traj, src, step_s);
  }
  T random_step_s() const { return step_s; }
  std::optional<T> rk4_step_s() const { return step_s; }
};
using Rk4Propagatord = Rk4Propagator<double>;

namespace detail {
template <typename P>
using source_method_of = std::enable_if_t<std::is_same_v<decltype(P::sources), SourceMethod>>;
template <typename P, typename T>
using random_step_of = std::enable_if_t<std::is_convertible_v<decltype(std::declval<const P&>().random_step_s()), T>>;
template <typename P, typename T>
using rk4_step_of =
    std::enable_if_t<std::is_same_v<decltype(std::declval<const P&>().rk4_step_s()), std::optional<T>>>;
template <typename P, typename T, typename = void>
struct propagator_members : std::false_type {};
template <typename P, typename T>
struct propagator_members<P, T, std::void_t<random_step_of<P, T>, rk4_step_of<P, T>>> : std::true_type {};
}  // namespace detail

/// How propagator p computes the sources in a budget's one pass: its
/// member `sources`, else by the transition matrix.
template <typename P>
SourceMethod source_method(const P& p) {
  if constexpr (detail::detected<P, detail::source_method_of>::value) return p.sources;
  else return SourceMethod::transition;
}

/// Whether P is a propagator of scalar T (its call on a given trajectory is
/// checked where it is made, by `check_propagator`).
template <typename P, typename T>
constexpr bool is_propagator_v = detail::propagator_members<P, T>::value;

/// Fails to compile, with a message, unless P propagates Trajectory.
template <typename P, typename Trajectory>
constexpr void check_propagator() {
  using T = typename Trajectory::Scalar;
  static_assert(is_propagator_v<P, T> && std::is_invocable_r_v<Propagation<T>, const P&, const Trajectory&,
                                                               const std::vector<Source<T>>&>,
                "not a propagator: it needs operator()(trajectory, sources) returning a Propagation, "
                "random_step_s() and rk4_step_s() (strapdown/propagation/propagate.hpp)");
}

/// What the analyses' `propagator` argument may be: a propagator, or a
/// number, the step of RK4 (Rk4Propagator) in seconds.
template <typename P, typename T>
constexpr bool is_step_or_propagator_v = std::is_arithmetic_v<P> || is_propagator_v<P, T>;

/// The propagator an analysis was given: `p` itself, or RK4 at the step
/// `p` when it is a number.
template <typename T, typename P>
auto as_propagator(const P& p) {
  static_assert(is_step_or_propagator_v<P, T>, "expected a step in seconds or a propagator (propagate.hpp)");
  if constexpr (std::is_arithmetic_v<P>) return Rk4Propagator<T>{T(p)};
  else return p;
}

}  // namespace strapdown
