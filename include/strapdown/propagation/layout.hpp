#pragma once
/// @file propagation/layout.hpp
/// The packed state vector that the integrators carry: the nominal, then
/// every source's error state in blocks of lane_width lanes; which source
/// sits in which lane; and each source's input in an interval.

#include "strapdown/propagation/error_matrix.hpp"
#include "strapdown/instruments/sources.hpp"
#include "strapdown/nominal/navigation.hpp"
#include "strapdown/nominal/trajectory.hpp"

#include <Eigen/Core>

#include <cstddef>
#include <type_traits>
#include <vector>

namespace strapdown {

/// The packed state: the nominal (C column-major, R, V: 15 numbers), one
/// number of padding, then the sources' error states in blocks of
/// lane_width lanes (see SourceInputs in error_matrix.hpp, and Lanes below
/// for which source is in which lane).
namespace layout {
constexpr Eigen::Index nav_block = 15;
/// Where the blocks begin: at 16 numbers (128 bytes), so that in Eigen's
/// aligned storage every block starts on a vector boundary.
constexpr Eigen::Index error_offset = 16;

template <typename T>
NavState<T> nav_state(const T* p) {
  NavState<T> x;
  x.C_ib = Eigen::Map<const Matrix3<T>>(p);
  x.r_i = Eigen::Map<const Vector3<T>>(p + 9);
  x.v_i = Eigen::Map<const Vector3<T>>(p + 12);
  return x;
}

template <typename T>
void store(const NavState<T>& x, T* p) {
  Eigen::Map<Matrix3<T>>{p} = x.C_ib;
  Eigen::Map<Vector3<T>>{p + 9} = x.r_i;
  Eigen::Map<Vector3<T>>{p + 12} = x.v_i;
}

/// Views of a navigation state inside a packed vector, without copies.
template <typename Scalar>
struct NavMap {
  using T = std::remove_const_t<Scalar>;
  using M = std::conditional_t<std::is_const_v<Scalar>, const Matrix3<T>, Matrix3<T>>;
  using V = std::conditional_t<std::is_const_v<Scalar>, const Vector3<T>, Vector3<T>>;
  explicit NavMap(Scalar* p) : C_ib(p), r_i(p + 9), v_i(p + 12) {}
  Eigen::Map<M> C_ib;
  Eigen::Map<V> r_i;
  Eigen::Map<V> v_i;
};

/// Index in the packed state of component c (0-8: theta, dR, dV) of lane l.
inline std::size_t index(std::size_t l, std::size_t c) {
  return std::size_t(error_offset) + l / lane_width * block_size + c * lane_width + l % lane_width;
}

/// Size of the packed state.
inline Eigen::Index size(const Lanes& lanes) {
  return error_offset + Eigen::Index(error_components * lanes.total);
}

/// Source k from a packed state: theta, dR, dV, and dC = C [theta].
template <typename T>
ErrorState<T> error_state(const T* packed, const Lanes& lanes, std::size_t k) {
  ErrorState<T> s;
  const std::size_t l = lanes.of.at(k);
  if (l == Lanes::none) return s;
  const auto e = [&](std::size_t c) { return packed[index(l, c)]; };
  s.theta_b << e(0), e(1), e(2);
  s.dr_i << e(3), e(4), e(5);
  s.dv_i << e(6), e(7), e(8);
  s.dC = Eigen::Map<const Matrix3<T>>(packed) * skew(s.theta_b);
  return s;
}
}  // namespace layout

/// The packed state at the start: the trajectory's initial state, every
/// error zero (eqs. 24, 26) except theta(0) = phi for an alignment source,
/// so that dC(0) = C0 [phi].
template <typename Trajectory>
Eigen::Matrix<typename Trajectory::Scalar, Eigen::Dynamic, 1> initial_packed(
    const Trajectory& traj, const std::vector<Source<typename Trajectory::Scalar>>& sources, const Lanes& lanes) {
  using T = typename Trajectory::Scalar;
  Eigen::Matrix<T, Eigen::Dynamic, 1> x = Eigen::Matrix<T, Eigen::Dynamic, 1>::Zero(layout::size(lanes));
  layout::store(traj.initial_state(), x.data());
  for (std::size_t k = 0; k < sources.size(); ++k) {
    const Source<T>& s = sources[k];
    const SourceInput in = input_of(s, traj);
    if (lanes.of[k] == Lanes::none || in.basis != Basis::initial) continue;
    x(Eigen::Index(layout::index(lanes.of[k], std::size_t(s.axis)))) = s.value;
  }
  return x;
}

}  // namespace strapdown
