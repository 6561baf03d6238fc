#pragma once
/// @file io/attitude_formats.hpp
/// How attitude files write a rotation, turned into this project's C_ib
/// (body to inertial) and w_b (body rate, body axes): Euler-angle
/// sequences, the direction of a quaternion, and given rates. Shared by
/// the CCSDS AEM readers (KVN and XML) and the STK attitude reader.
///
/// The conventions (CCSDS 504.0-B-2 annex F; Orekit's reader agrees):
/// - A quaternion q = (Q1, Q2, Q3, QC) is Hamilton's, QC the scalar, and
///   "from A to B" means X_B = R(q)^T X_A, R(q) the rotation matrix of
///   v -> q v q*. Worked example of the annex: a +90 deg turn about Z,
///   q = (0, 0, 0.7071, 0.7071) from A to B, takes X_A = (1, 0, 0) to
///   X_B = (0, -1, 0).
/// - Euler angles (ANGLE_1, ANGLE_2, ANGLE_3) of the sequence k1 k2 k3 are
///   turns of the frame, first about its axis k1 by ANGLE_1, then about the
///   new k2, then the new k3: X_B = P_k3(a3) P_k2(a2) P_k1(a1) X_A, with
///   P_k(a) = R_k(a)^T the frame rotation about axis k.
/// - A spin (SPIN_ALPHA, SPIN_DELTA, SPIN_ANGLE) is the Euler sequence 313
///   of (90 deg + alpha, 90 deg - delta, spin angle): the body's z axis
///   points at right ascension alpha and declination delta.

#include "strapdown/types.hpp"

#include <Eigen/Geometry>

#include <array>
#include <cmath>
#include <optional>
#include <string>

namespace strapdown::io {

/// An Euler sequence: the axes (0 = x, 1 = y, 2 = z) of the three turns.
using EulerSequence = std::array<int, 3>;

/// Reads a sequence written `321` or `ZYX` (either case); nullopt unless it
/// is one of the twelve (consecutive axes differ).
inline std::optional<EulerSequence> parse_euler_sequence(const std::string& s) {
  if (s.size() != 3) return std::nullopt;
  EulerSequence q{};
  for (int k = 0; k < 3; ++k) {
    const char c = s[std::size_t(k)];
    if (c >= '1' && c <= '3') q[std::size_t(k)] = c - '1';
    else if (c == 'X' || c == 'x') q[std::size_t(k)] = 0;
    else if (c == 'Y' || c == 'y') q[std::size_t(k)] = 1;
    else if (c == 'Z' || c == 'z') q[std::size_t(k)] = 2;
    else return std::nullopt;
  }
  if (q[0] == q[1] || q[1] == q[2]) return std::nullopt;
  return q;
}

/// P_k(a): the frame rotation about axis k by a (rad), X_new = P X_old.
inline Matrix3d frame_rotation(int axis, double a_rad) {
  return Eigen::AngleAxisd(a_rad, Vector3d::Unit(axis)).toRotationMatrix().transpose();
}

/// The transform X_to = T X_from of Euler angles (rad) in sequence `seq`.
inline Matrix3d euler_transform(const EulerSequence& seq, const Vector3d& a_rad) {
  return frame_rotation(seq[2], a_rad(2)) * frame_rotation(seq[1], a_rad(1)) * frame_rotation(seq[0], a_rad(0));
}

/// The angular velocity of the "to" frame against the "from" frame, in
/// "to" axes, of Euler angles changing at rates da (rad/s): the three
/// turns' rates, each carried into the final axes.
inline Vector3d euler_rate(const EulerSequence& seq, const Vector3d& a_rad, const Vector3d& da_rad_s) {
  const Matrix3d p3 = frame_rotation(seq[2], a_rad(2));
  const Matrix3d p32 = p3 * frame_rotation(seq[1], a_rad(1));
  return Vector3d::Unit(seq[2]) * da_rad_s(2) + p3 * Vector3d::Unit(seq[1]) * da_rad_s(1) +
         p32 * Vector3d::Unit(seq[0]) * da_rad_s(0);
}

/// The Euler sequence of a spin's angles.
constexpr EulerSequence spin_sequence{2, 0, 2};

/// The spin's angles (rad) as the Euler angles of spin_sequence.
inline Vector3d spin_angles(double alpha_rad, double delta_rad, double spin_rad) {
  const double quarter = units::pi / 2;
  return {quarter + alpha_rad, quarter - delta_rad, spin_rad};
}

/// One attitude as a file gives it: the transform X_to = T X_from of its
/// direction, and optionally the angular velocity of "to" against "from"
/// in "to" axes (rad/s).
struct DirectedAttitude {
  Matrix3d T = Matrix3d::Identity();
  std::optional<Vector3d> w_to;
};

/// Body to inertial of a directed attitude. `to_body`: the direction runs
/// from the inertial frame to the body (A2B with A inertial, or B2A with B
/// inertial); otherwise from the body to the inertial frame.
struct BodyAttitude {
  Eigen::Quaterniond q_ib;
  std::optional<Vector3d> w_b;  ///< body rate against the inertial frame, body axes, rad/s
};

inline BodyAttitude body_attitude(const DirectedAttitude& a, bool to_body) {
  // X_b = T X_i: C_ib = T^T, and "to" is the body. X_i = T X_b: C_ib = T,
  // and the given rate is the inertial frame's against the body, in
  // inertial axes: the body's is its negative, carried into body axes.
  const Matrix3d C_ib = to_body ? Matrix3d(a.T.transpose()) : a.T;
  BodyAttitude out{Eigen::Quaterniond(C_ib).normalized(), std::nullopt};
  if (a.w_to) out.w_b = to_body ? *a.w_to : Vector3d(-(C_ib.transpose() * *a.w_to));
  return out;
}

/// Body rate of a quaternion q (any norm) and its derivative dq (1/s),
/// both already body to inertial: dq = q (0, w) / 2.
inline Vector3d quaternion_rate(const Eigen::Quaterniond& q, const Eigen::Quaterniond& dq) {
  return 2.0 * (q.conjugate() * dq).vec() / q.squaredNorm();
}

}  // namespace strapdown::io
