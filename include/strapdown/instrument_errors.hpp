#pragma once
/// @file instrument_errors.hpp
/// The gyro and accelerometer error model of eqs. 2-7, generalised to every
/// axis (SPEC section 4), and the sources of the error budget (the memo's
/// EACCEL subprogram).

#include "strapdown/types.hpp"

#include <array>
#include <cstddef>
#include <vector>

namespace strapdown {

enum class Group { gyro, accelerometer };

/// The memo's seven error coefficients, in budget order.
enum class Coefficient : int {
  drift = 0,           ///< e0, g-insensitive drift, deg/h
  g_drift,             ///< e1, g-sensitive (mass-unbalance) drift, deg/h/g
  g2_drift,            ///< e2, g^2-sensitive (anisoelastic) drift, deg/h/g^2
  gyro_scale_factor,   ///< eS of the gyros, dimensionless
  bias,                ///< eB, accelerometer bias, g
  pulse_rebalance,     ///< eP, pulse-rebalance electronics error, dimensionless
  accel_scale_factor,  ///< eS of the accelerometers, dimensionless
};
constexpr std::size_t coefficient_count = 7;

/// Names and units of a coefficient, as they appear in YAML and CSV.
struct CoefficientInfo {
  Group group;
  const char* group_name;  ///< CSV `group`
  const char* name;        ///< CSV `coefficient`
  const char* key;         ///< YAML key under instruments.<group>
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
  }};
  return table[static_cast<std::size_t>(c)];
}

inline constexpr std::array<Coefficient, coefficient_count> all_coefficients() {
  return {Coefficient::drift,      Coefficient::g_drift,         Coefficient::g2_drift,
          Coefficient::gyro_scale_factor, Coefficient::bias, Coefficient::pulse_rebalance,
          Coefficient::accel_scale_factor};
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

/// One (coefficient, axis) pair: the unit of the error budget.
template <typename T>
struct Source {
  Coefficient coefficient = Coefficient::drift;
  int axis = 0;      ///< 0 = x (roll), 1 = y (pitch), 2 = z (yaw)
  T value = T(0);    ///< config units
};
using Sourced = Source<double>;

/// Every (coefficient, axis) with a non-zero value, coefficient-major.
template <typename T>
std::vector<Source<T>> sources(const InstrumentErrors<T>& errors) {
  std::vector<Source<T>> out;
  for (Coefficient c : all_coefficients())
    for (int axis = 0; axis < 3; ++axis)
      if (errors[c](axis) != T(0)) out.push_back({c, axis, errors[c](axis)});
  return out;
}

/// Gyro-rate and specific-force output errors (body axes, SI).
template <typename T>
struct OutputErrors {
  Vector3<T> dw_b = Vector3<T>::Zero();  ///< rad/s
  Vector3<T> df_b = Vector3<T>::Zero();  ///< m/s^2
};

/// Adds one source's term of eqs. 2-7 to `out`:
///   dw_i = e0_i + e1_i (a_x/g0) + e2_i (a_x/g0)^2 + kg_i w_i
///   da_i = bias_i g0 + (pulse_i + ka_i) a_i
/// `value` is in config units, w_b in rad/s, f_b in m/s^2.
template <typename T>
void add_output_error(Coefficient c, int i, T value, const Vector3<T>& w_b,
                      const Vector3<T>& f_b, T g0, OutputErrors<T>& out) {
  const T k = value * T(info(c).si_per_unit);
  const T load_g = f_b(0) / g0;  // thrust-axis load in g
  switch (c) {
    case Coefficient::drift: out.dw_b(i) += k; break;
    case Coefficient::g_drift: out.dw_b(i) += k * load_g; break;
    case Coefficient::g2_drift: out.dw_b(i) += k * load_g * load_g; break;
    case Coefficient::gyro_scale_factor: out.dw_b(i) += k * w_b(i); break;
    case Coefficient::bias: out.df_b(i) += k * g0; break;
    case Coefficient::pulse_rebalance:
    case Coefficient::accel_scale_factor: out.df_b(i) += k * f_b(i); break;
  }
}

/// Output errors of one source (eqs. 2-7 with a single non-zero coefficient).
template <typename T>
OutputErrors<T> output_errors(const Source<T>& s, const Vector3<T>& w_b, const Vector3<T>& f_b,
                              T g0) {
  OutputErrors<T> out;
  add_output_error(s.coefficient, s.axis, s.value, w_b, f_b, g0, out);
  return out;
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
