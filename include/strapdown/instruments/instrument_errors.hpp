#pragma once
/// @file instruments/instrument_errors.hpp
/// The gyro and accelerometer error model of eqs. 2-7, generalised to every
/// axis (docs/model.md section 4), and the sources of the error budget (the memo's
/// EACCEL subprogram).

#include "strapdown/types.hpp"

#include <array>
#include <cstddef>
#include <limits>
#include <vector>

namespace strapdown {

/// The groups of the budget's rows: the instruments' and the alignment's
/// terms, and `all` for the all-instruments total.
/// The groups of the budget's rows; `vehicle` holds the dispersion
/// table's vehicle dispersions (nominal/vehicle_dispersion.hpp).
enum class Group { gyro, accelerometer, alignment, aiding, all, vehicle };

/// A group's name, as the CSV `group` column writes it.
inline const char* group_name(Group g) {
  switch (g) {
    case Group::gyro: return "gyro";
    case Group::accelerometer: return "accelerometer";
    case Group::alignment: return "alignment";
    case Group::aiding: return "aiding";
    case Group::all: return "all";
    case Group::vehicle: return "vehicle";
  }
  return "all";
}

/// The error terms, in budget order within each group: the memo's seven
/// coefficients and the initial misalignment (enum values 0-7, the memo's
/// order), then a datasheet's terms (docs/model.md section 4). The unit
/// after each is the one a config gives it in (CoefficientInfo::unit); the
/// library holds it in SI (si_per_unit).
enum class Coefficient : int {
  drift = 0,           ///< e0, g-insensitive drift, deg/h
  g_drift,             ///< e1, g-sensitive (mass-unbalance) drift, deg/h/g
  g2_drift,            ///< e2, g^2-sensitive (anisoelastic) drift, deg/h/g^2
  gyro_scale_factor,   ///< eS of the gyros, dimensionless
  bias,                ///< eB, accelerometer bias, g
  pulse_rebalance,     ///< eP, pulse-rebalance electronics error, dimensionless
  accel_scale_factor,  ///< eS of the accelerometers, dimensionless
  misalignment,        ///< initial alignment error about each body axis, deg (not in the memo)
  gyro_misalignment,   ///< 3x3, zero diagonal: dw_i += m_ij w_j, rad
  g_sensitivity,       ///< 3x3: dw_i += G_ij f_j / g0, deg/h/g
  arw,                 ///< angle random walk: white rate noise, deg/sqrt(h)
  gyro_bias_instability,  ///< first-order Gauss-Markov rate bias, deg/h (with a correlation time)
  rate_random_walk,    ///< rate random walk: b' white, deg/h/sqrt(h)
  accel_misalignment,  ///< 3x3, zero diagonal: df_i += m_ij f_j, rad
  second_order,        ///< df_i += K2_i 1e-6 g0 (f_i/g0)^2, ug/g^2
  vrw,                 ///< velocity random walk: white specific-force noise, m/s/sqrt(h)
  accel_bias_instability,  ///< first-order Gauss-Markov force bias, ug (with a correlation time)
};
constexpr std::size_t coefficient_count = 17;
/// The memo's terms and the alignment error: Coefficient values below this.
constexpr std::size_t memo_coefficient_count = 8;

/// How a term's values are laid out: one per body axis, or a 3x3 matrix of
/// (output axis i, input axis j) elements.
enum class Shape { axes, matrix };

/// Deterministic (a fixed unknown, the memo's kind, taken as 1 sigma) or a
/// random process, whose injection error is a covariance.
enum class Kind {
  deterministic,
  white,         ///< white noise of two-sided PSD value^2 (value: the PSD root)
  gauss_markov,  ///< stationary first-order Gauss-Markov, sigma = value, correlation time tau
  random_walk,   ///< b(0) = 0, b' white of PSD value^2
};

/// Names and units of a coefficient, as they appear in YAML and CSV.
struct CoefficientInfo {
  Group group;
  const char* name;        ///< CSV `coefficient`
  const char* key;         ///< YAML key of the base unit under instruments.<group> (alignment: instruments.<key>)
  const char* unit;        ///< CSV `unit` (config units; for a random term the PSD root or sigma)
  double si_factor;        ///< one `unit` in SI but for g0, which si_per_unit(c, g0) adds where `unit` has g
  Shape shape = Shape::axes;
  Kind kind = Kind::deterministic;
};

inline const CoefficientInfo& info(Coefficient c) {
  using units::rad_per_deg, units::rad_s_per_deg_h;
  static const std::array<CoefficientInfo, coefficient_count> table{{
      {Group::gyro, "e0", "drift_deg_h", "deg/h", rad_s_per_deg_h},
      {Group::gyro, "e1", "g_drift_deg_h_g", "deg/h/g", rad_s_per_deg_h},
      {Group::gyro, "e2", "g2_drift_deg_h_g2", "deg/h/g^2", rad_s_per_deg_h},
      {Group::gyro, "scale_factor", "scale_factor", "-", 1.0},
      {Group::accelerometer, "bias", "bias_g", "g", 1.0},
      {Group::accelerometer, "pulse_rebalance", "pulse_rebalance", "-", 1.0},
      {Group::accelerometer, "scale_factor", "scale_factor", "-", 1.0},
      {Group::alignment, "misalignment", "initial_misalignment_deg", "deg", rad_per_deg},
      {Group::gyro, "misalignment", "misalignment_rad", "rad", 1.0, Shape::matrix},
      {Group::gyro, "g_sensitivity", "g_sensitivity_deg_h_g", "deg/h/g", rad_s_per_deg_h, Shape::matrix},
      // N in rad/sqrt(s) = value x (pi/180) / 60
      {Group::gyro, "arw", "arw_deg_rt_h", "deg/sqrt(h)", rad_per_deg / 60.0, Shape::axes, Kind::white},
      {Group::gyro, "bias_instability", "bias_instability_deg_h", "deg/h", rad_s_per_deg_h, Shape::axes,
       Kind::gauss_markov},
      // K in rad/s/sqrt(s) = value x (pi/180)/3600 / 60
      {Group::gyro, "rate_random_walk", "rate_random_walk_deg_h_rt_h", "deg/h/sqrt(h)", rad_s_per_deg_h / 60.0,
       Shape::axes, Kind::random_walk},
      {Group::accelerometer, "misalignment", "misalignment_rad", "rad", 1.0, Shape::matrix},
      {Group::accelerometer, "second_order", "second_order_ug_g2", "ug/g^2", 1e-6},
      // m/s/sqrt(s) = value / 60
      {Group::accelerometer, "vrw", "vrw_m_s_rt_h", "m/s/sqrt(h)", 1.0 / 60.0, Shape::axes,
       Kind::white},
      {Group::accelerometer, "bias_instability", "bias_instability_ug", "ug", 1e-6, Shape::axes,
       Kind::gauss_markov},
  }};
  return table[static_cast<std::size_t>(c)];
}

inline bool is_random(Coefficient c) { return info(c).kind != Kind::deterministic; }

/// One config unit of c (info(c).unit) in SI: rad/s, m/s^2 and rad, per
/// m/s^2 (or its square) for a g-sensitive term, with the unit "g" = g0.
/// The library holds every coefficient in SI; the config reader multiplies
/// by this factor and the CSV writers divide by it.
template <typename T>
T si_per_unit(Coefficient c, T g0) {
  const T si = T(info(c).si_factor);
  switch (c) {
    case Coefficient::g_drift:
    case Coefficient::g_sensitivity:
    case Coefficient::second_order: return si * (T(1) / g0);  // per g; K2 1e-6 g0 (f/g0)^2 = K2 1e-6 f^2 / g0
    case Coefficient::g2_drift: return si * (T(1) / (g0 * g0));
    case Coefficient::bias:
    case Coefficient::accel_bias_instability: return si * g0;
    default: return si;
  }
}

/// Every term in budget order: by group (gyro, accelerometer, alignment),
/// the memo's first, so that the memo's rows keep their order.
inline constexpr std::array<Coefficient, coefficient_count> all_coefficients() {
  return {Coefficient::drift,           Coefficient::g_drift,
          Coefficient::g2_drift,        Coefficient::gyro_scale_factor,
          Coefficient::gyro_misalignment, Coefficient::g_sensitivity,
          Coefficient::arw,             Coefficient::gyro_bias_instability,
          Coefficient::rate_random_walk, Coefficient::bias,
          Coefficient::pulse_rebalance, Coefficient::accel_scale_factor,
          Coefficient::accel_misalignment, Coefficient::second_order,
          Coefficient::vrw,             Coefficient::accel_bias_instability,
          Coefficient::misalignment};
}

/// The memo's terms and the alignment error, in budget order: the rows
/// every budget has, configured or not.
inline constexpr std::array<Coefficient, memo_coefficient_count> memo_coefficients() {
  return {Coefficient::drift,           Coefficient::g_drift,         Coefficient::g2_drift,
          Coefficient::gyro_scale_factor, Coefficient::bias,            Coefficient::pulse_rebalance,
          Coefficient::accel_scale_factor, Coefficient::misalignment};
}

/// Error coefficients per body axis (x, y, z) or per element, SI: rad/s,
/// m/s^2, rad, per m/s^2 for the g-sensitive terms, the PSD root (rad/sqrt(s),
/// m/s/sqrt(s), rad/s/sqrt(s)) or sigma of a random term (si_per_unit).
template <typename T>
struct InstrumentErrors {
  std::array<Vector3<T>, coefficient_count> values{};    ///< per-axis terms
  std::array<Matrix3<T>, coefficient_count> elements{};  ///< 3x3 terms, (output i, input j)
  std::array<Vector3<T>, coefficient_count> correlation_s{};  ///< Gauss-Markov terms: tau per axis, s

  InstrumentErrors() {
    for (Vector3<T>& v : values) v.setZero();
    for (Matrix3<T>& m : elements) m.setZero();
    for (Vector3<T>& v : correlation_s) v.setZero();
  }
  Vector3<T>& operator[](Coefficient c) { return values[static_cast<std::size_t>(c)]; }
  const Vector3<T>& operator[](Coefficient c) const { return values[static_cast<std::size_t>(c)]; }
  Matrix3<T>& matrix(Coefficient c) { return elements[static_cast<std::size_t>(c)]; }
  const Matrix3<T>& matrix(Coefficient c) const { return elements[static_cast<std::size_t>(c)]; }
  Vector3<T>& tau(Coefficient c) { return correlation_s[static_cast<std::size_t>(c)]; }
  const Vector3<T>& tau(Coefficient c) const { return correlation_s[static_cast<std::size_t>(c)]; }

  /// The value of one axis or element.
  T& at(Coefficient c, int axis, int input = -1) {
    return info(c).shape == Shape::matrix ? matrix(c)(axis, input) : (*this)[c](axis);
  }
  T at(Coefficient c, int axis, int input = -1) const {
    return info(c).shape == Shape::matrix ? matrix(c)(axis, input) : (*this)[c](axis);
  }
  /// Whether any axis or element of c is non-zero.
  bool configured(Coefficient c) const {
    return info(c).shape == Shape::matrix ? !matrix(c).isZero(0) : !(*this)[c].isZero(0);
  }
  /// The value cells of c's budget row: per axis, or for a 3x3 term the
  /// largest |element| of each output axis's row.
  Vector3<T> row_values(Coefficient c) const {
    return info(c).shape == Shape::matrix ? Vector3<T>(matrix(c).cwiseAbs().rowwise().maxCoeff()) : (*this)[c];
  }
  /// The largest |value| of c over its axes or elements.
  T largest(Coefficient c) const { return row_values(c).cwiseAbs().maxCoeff(); }
};
using InstrumentErrorsd = InstrumentErrors<double>;

/// Initial attitude error of a package: the alignment angles in rad, so
/// that dC(0) = C0 [phi] (or C'(0) = C0 exp([phi]) in the nonlinear flight).
template <typename T>
Vector3<T> initial_attitude_error(const InstrumentErrors<T>& errors) {
  return errors[Coefficient::misalignment];
}

/// `errors` given in config units (info(c).unit, as a config file writes
/// them), in SI: every value and element times si_per_unit(c, g0); the
/// correlation times are seconds already.
template <typename T>
InstrumentErrors<T> from_config_units(const InstrumentErrors<T>& errors, T g0) {
  InstrumentErrors<T> si = errors;
  for (Coefficient c : all_coefficients()) {
    const T f = si_per_unit(c, g0);
    si[c] = errors[c] * f;
    si.matrix(c) = errors.matrix(c) * f;
  }
  return si;
}

}  // namespace strapdown
