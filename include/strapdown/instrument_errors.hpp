#pragma once
/// @file instrument_errors.hpp
/// The gyro and accelerometer error model of eqs. 2-7, generalised to every
/// axis (SPEC section 4), and the sources of the error budget (the memo's
/// EACCEL subprogram).

#include "strapdown/types.hpp"

#include <array>
#include <cstddef>
#include <limits>
#include <vector>

namespace strapdown {

enum class Group { gyro, accelerometer, alignment };

/// The memo's seven error coefficients and the initial misalignment, in budget order.
enum class Coefficient : int {
  drift = 0,           ///< e0, g-insensitive drift, deg/h
  g_drift,             ///< e1, g-sensitive (mass-unbalance) drift, deg/h/g
  g2_drift,            ///< e2, g^2-sensitive (anisoelastic) drift, deg/h/g^2
  gyro_scale_factor,   ///< eS of the gyros, dimensionless
  bias,                ///< eB, accelerometer bias, g
  pulse_rebalance,     ///< eP, pulse-rebalance electronics error, dimensionless
  accel_scale_factor,  ///< eS of the accelerometers, dimensionless
  misalignment,        ///< initial alignment error about each body axis, deg (not in the memo)
};
constexpr std::size_t coefficient_count = 8;

/// Names and units of a coefficient, as they appear in YAML and CSV.
struct CoefficientInfo {
  Group group;
  const char* group_name;  ///< CSV `group`
  const char* name;        ///< CSV `coefficient`
  const char* key;         ///< YAML key under instruments.<group> (alignment: instruments.<key>)
  const char* unit;        ///< CSV `unit` (config units)
  double si_per_unit;      ///< factor from config units to the SI used in eqs. 2-7
};

inline const CoefficientInfo& info(Coefficient c) {
  static const std::array<CoefficientInfo, coefficient_count> table{{
      {Group::gyro, "gyro", "e0", "drift_deg_h", "deg/h", units::rad_s_per_deg_h},
      {Group::gyro, "gyro", "e1", "g_drift_deg_h_g", "deg/h/g", units::rad_s_per_deg_h},
      {Group::gyro, "gyro", "e2", "g2_drift_deg_h_g2", "deg/h/g^2", units::rad_s_per_deg_h},
      {Group::gyro, "gyro", "scale_factor", "scale_factor", "-", 1.0},
      {Group::accelerometer, "accelerometer", "bias", "bias_g", "g", 1.0},
      {Group::accelerometer, "accelerometer", "pulse_rebalance", "pulse_rebalance", "-", 1.0},
      {Group::accelerometer, "accelerometer", "scale_factor", "scale_factor", "-", 1.0},
      {Group::alignment, "alignment", "misalignment", "initial_misalignment_deg", "deg", units::rad_per_deg},
  }};
  return table[static_cast<std::size_t>(c)];
}

inline constexpr std::array<Coefficient, coefficient_count> all_coefficients() {
  return {Coefficient::drift,           Coefficient::g_drift,         Coefficient::g2_drift,
          Coefficient::gyro_scale_factor, Coefficient::bias,            Coefficient::pulse_rebalance,
          Coefficient::accel_scale_factor, Coefficient::misalignment};
}

/// Error coefficients per body axis (x, y, z), in config units.
template <typename T>
struct InstrumentErrors {
  std::array<Vector3<T>, coefficient_count> values{};

  InstrumentErrors() {
    for (Vector3<T>& v : values) v.setZero();
  }
  Vector3<T>& operator[](Coefficient c) { return values[static_cast<std::size_t>(c)]; }
  const Vector3<T>& operator[](Coefficient c) const { return values[static_cast<std::size_t>(c)]; }
};
using InstrumentErrorsd = InstrumentErrors<double>;

/// One (coefficient, axis) pair: the unit of the error budget. A source
/// acts only inside its window [window_begin_s, window_end_s) (the whole
/// flight by default), which splits an error by flight phase; an alignment
/// error acts at launch, so it counts in the window that holds t = 0.
template <typename T>
struct Source {
  Coefficient coefficient = Coefficient::drift;
  int axis = 0;      ///< 0 = x (roll), 1 = y (pitch), 2 = z (yaw)
  T value = T(0);    ///< config units
  T window_begin_s = -std::numeric_limits<T>::infinity();
  T window_end_s = std::numeric_limits<T>::infinity();

  bool active_on(T begin_s, T end_s) const { return begin_s >= window_begin_s && end_s <= window_end_s; }
  bool active_at_launch() const { return window_begin_s <= T(0) && T(0) < window_end_s; }
};
using Sourced = Source<double>;

/// Every (coefficient, axis) with a non-zero value, coefficient-major.
template <typename T>
std::vector<Source<T>> sources(const InstrumentErrors<T>& errors) {
  std::vector<Source<T>> out;
  for (Coefficient c : all_coefficients())
    for (int axis = 0; axis < 3; ++axis)
      if (errors[c](axis) != T(0)) out.push_back(Source<T>{c, axis, errors[c](axis)});
  return out;
}

/// Gyro-rate and specific-force output errors (body axes, SI).
template <typename T>
struct OutputErrors {
  Vector3<T> dw_b = Vector3<T>::Zero();  ///< rad/s
  Vector3<T> df_b = Vector3<T>::Zero();  ///< m/s^2
};

/// What multiplies a coefficient in eqs. 2-7: every term is
/// (value in SI) x (one of these functions of the true w_b, f_b), added to
/// one output channel.
enum class Basis {
  one,      ///< e0:      1
  load_g,   ///< e1:      a_x / g0
  load_g2,  ///< e2:      (a_x / g0)^2
  rate,     ///< kg:      w_i
  gravity,  ///< bias:    g0 (the bias is in g)
  force,    ///< eP, eS:  a_i
  initial,  ///< misalignment: no output error, an initial attitude error
};
constexpr std::size_t basis_count = 7;

/// Where a source enters: output channel 0-2 are the gyro rates about x, y,
/// z; 3-5 the specific forces along x, y, z.
struct SourceInput {
  int channel;
  Basis basis;
};

/// Eqs. 2-7, generalised to every axis:
///   dw_i = e0_i + e1_i (a_x/g0) + e2_i (a_x/g0)^2 + kg_i w_i
///   da_i = bias_i g0 + (pulse_i + ka_i) a_i
inline SourceInput source_input(Coefficient c, int axis) {
  switch (c) {
    case Coefficient::drift: return {axis, Basis::one};
    case Coefficient::g_drift: return {axis, Basis::load_g};
    case Coefficient::g2_drift: return {axis, Basis::load_g2};
    case Coefficient::gyro_scale_factor: return {axis, Basis::rate};
    case Coefficient::bias: return {3 + axis, Basis::gravity};
    case Coefficient::pulse_rebalance:
    case Coefficient::accel_scale_factor: return {3 + axis, Basis::force};
    case Coefficient::misalignment: return {axis, Basis::initial};
  }
  return {axis, Basis::one};
}

/// The value of a basis function at the true rates and specific force;
/// `axis` is the source's body axis.
template <typename T>
T basis_value(Basis b, int axis, const Vector3<T>& w_b, const Vector3<T>& f_b, T g0) {
  const T load_g = f_b(0) / g0;  // thrust-axis load in g
  switch (b) {
    case Basis::one: return T(1);
    case Basis::load_g: return load_g;
    case Basis::load_g2: return load_g * load_g;
    case Basis::rate: return w_b(axis);
    case Basis::gravity: return g0;
    case Basis::force: return f_b(axis);
    case Basis::initial: return T(0);
  }
  return T(0);
}

/// c0 + c1 a + c2 a^2.
template <typename T>
struct Quadratic {
  T c0 = T(0), c1 = T(0), c2 = T(0);
  T operator()(T a) const { return c0 + a * (c1 + a * c2); }
  Quadratic operator*(T s) const { return {s * c0, s * c1, s * c2}; }
  Quadratic& operator+=(const Quadratic& q) {
    c0 += q.c0;
    c1 += q.c1;
    c2 += q.c2;
    return *this;
  }
};

/// A basis function along the flight, as a quadratic in the thrust-axis
/// specific force a: the thrust is along body x (f_b = (a, 0, 0), see
/// true_outputs in propagate.hpp) and the rates w_b are constant between
/// events, so basis_value(b, axis, w_b, (a, 0, 0), g0) == basis_in_thrust(b,
/// axis, w_b, g0)(a) for every a. The propagation uses this form: inside an
/// interval a source's input is three numbers.
template <typename T>
Quadratic<T> basis_in_thrust(Basis b, int axis, const Vector3<T>& w_b, T g0) {
  switch (b) {
    case Basis::one: return {T(1), T(0), T(0)};
    case Basis::load_g: return {T(0), T(1) / g0, T(0)};
    case Basis::load_g2: return {T(0), T(0), T(1) / (g0 * g0)};
    case Basis::rate: return {w_b(axis), T(0), T(0)};
    case Basis::gravity: return {g0, T(0), T(0)};
    case Basis::force: return {T(0), axis == 0 ? T(1) : T(0), T(0)};
    case Basis::initial: return {};
  }
  return {};
}

/// Adds one source's term of eqs. 2-7 to `out`. `value` is in config
/// units, w_b in rad/s, f_b in m/s^2.
template <typename T>
void add_output_error(Coefficient c, int axis, T value, const Vector3<T>& w_b,
                      const Vector3<T>& f_b, T g0, OutputErrors<T>& out) {
  const SourceInput in = source_input(c, axis);
  const T term = value * T(info(c).si_per_unit) * basis_value(in.basis, axis, w_b, f_b, g0);
  if (in.channel < 3) out.dw_b(in.channel) += term;
  else out.df_b(in.channel - 3) += term;
}

/// Output errors of one source (eqs. 2-7 with a single non-zero coefficient).
template <typename T>
OutputErrors<T> output_errors(const Source<T>& s, const Vector3<T>& w_b, const Vector3<T>& f_b,
                              T g0) {
  OutputErrors<T> out;
  add_output_error(s.coefficient, s.axis, s.value, w_b, f_b, g0, out);
  return out;
}

/// Initial attitude error of a package: the alignment angles in rad, so
/// that dC(0) = C0 [phi] (or C'(0) = C0 exp([phi]) in the nonlinear flight).
template <typename T>
Vector3<T> initial_attitude_error(const InstrumentErrors<T>& errors) {
  return errors[Coefficient::misalignment] * T(info(Coefficient::misalignment).si_per_unit);
}

/// Output errors of a whole instrument package, all coefficients at once.
template <typename T>
OutputErrors<T> output_errors(const InstrumentErrors<T>& errors, const Vector3<T>& w_b,
                              const Vector3<T>& f_b, T g0) {
  OutputErrors<T> out;
  for (Coefficient c : all_coefficients())
    for (int axis = 0; axis < 3; ++axis)
      if (errors[c](axis) != T(0)) add_output_error(c, axis, errors[c](axis), w_b, f_b, g0, out);
  return out;
}

}  // namespace strapdown
