#pragma once
/// @file analysis/columns.hpp
/// The injection-error columns every table shares, each described once: its
/// CSV name in either frame, its unit, the factor from the SI value a row
/// holds, and what it is. The CSV writers, the requirements and the tests
/// all read this table (docs/csv.md lists it for a reader).

#include "strapdown/errors.hpp"
#include "strapdown/analysis/injection.hpp"
#include "strapdown/types.hpp"

#include <array>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>

namespace strapdown {

/// The axes the error components are given in.
enum class Frame {
  local,    ///< vertical, horizontal (downrange), cross-track at the nominal injection state
  inertial  ///< the Earth-centred inertial axes of the nominal
};

/// An injection error as its table columns (SI): the components in the
/// table's frame, and, in the local frame only, the orbit columns.
template <typename T>
struct ErrorColumns {
  Vector3<T> dv_m_s = Vector3<T>::Zero();  ///< (dVv, dVh, dVc) or (dVx, dVy, dVz)
  Vector3<T> dr_m = Vector3<T>::Zero();    ///< (dRv, dRh, dRc) or (dRx, dRy, dRz)
  T dH_m = T(0);        ///< the memo's orbit error r E
  T E = T(0);           ///< the memo's orbit-error ratio
  T da_m = T(0);        ///< semi-major-axis change
  T de = T(0);          ///< |change of the eccentricity vector|
  T dplane_rad = T(0);  ///< rotation of the orbit normal
};

/// One column: `name` in the local frame, `inertial_name` in the inertial
/// one (nullptr: the column is dropped there); a cell is the SI value
/// divided by si_per_unit.
struct ColumnInfo {
  const char* name;
  const char* inertial_name;
  const char* unit;
  double si_per_unit;
  const char* meaning;
};

constexpr std::size_t column_count = 11;    ///< every column, local frame
constexpr std::size_t component_count = 6;  ///< the dV and dR components, either frame

/// The columns in CSV order: dV (3), dR (3), dH, E, da, de, dplane.
inline const std::array<ColumnInfo, column_count>& columns() {
  static const std::array<ColumnInfo, column_count> table{{
      {"dVv_m_s", "dVx_m_s", "m/s", 1.0, "velocity error, vertical (x inertial)"},
      {"dVh_m_s", "dVy_m_s", "m/s", 1.0, "velocity error, horizontal downrange (y inertial)"},
      {"dVc_m_s", "dVz_m_s", "m/s", 1.0, "velocity error, cross-track (z inertial)"},
      {"dRv_km", "dRx_km", "km", 1e3, "position error, vertical (x inertial)"},
      {"dRh_km", "dRy_km", "km", 1e3, "position error, horizontal downrange (y inertial)"},
      {"dRc_km", "dRz_km", "km", 1e3, "position error, cross-track (z inertial)"},
      {"dH_km", nullptr, "km", 1e3, "the memo's orbit error r E (eq. 31)"},
      {"E", nullptr, "-", 1.0, "the memo's orbit-error ratio"},
      {"da_km", nullptr, "km", 1e3, "semi-major-axis change"},
      {"de", nullptr, "-", 1.0, "magnitude of the eccentricity-vector change"},
      {"dplane_deg", nullptr, "deg", units::rad_per_deg, "rotation of the orbit normal"},
  }};
  return table;
}

/// Which of the columns a table has.
enum class ColumnSet {
  all,         ///< every column of the frame
  no_memo,     ///< without dH and E (per-source: signed errors, no RSS)
  components,  ///< the six components only (history)
};

/// Whether column c is in `set` for `frame`.
inline bool has_column(std::size_t c, Frame frame, ColumnSet set) {
  if (c >= component_count && (frame == Frame::inertial || set == ColumnSet::components)) return false;
  return !(set == ColumnSet::no_memo && (c == 6 || c == 7));
}

/// The header cells of a table's error columns, comma-separated.
inline std::string columns_header(Frame frame, ColumnSet set = ColumnSet::all) {
  std::string out;
  for (std::size_t c = 0; c < column_count; ++c) {
    if (!has_column(c, frame, set)) continue;
    if (!out.empty()) out += ',';
    out += frame == Frame::local ? columns()[c].name : columns()[c].inertial_name;
  }
  return out;
}

/// Column c (CSV order) of a row, SI, to be written.
template <typename T>
T& column_ref(ErrorColumns<T>& row, std::size_t c) {
  if (c < 3) return row.dv_m_s(Eigen::Index(c));
  if (c < 6) return row.dr_m(Eigen::Index(c - 3));
  switch (c) {
    case 6: return row.dH_m;
    case 7: return row.E;
    case 8: return row.da_m;
    case 9: return row.de;
    default: return row.dplane_rad;
  }
}

/// Column c (CSV order) of a row, SI.
template <typename T>
T column_value(const ErrorColumns<T>& row, std::size_t c) {
  return column_ref(const_cast<ErrorColumns<T>&>(row), c);
}

/// Applies f(out_column, in_column) to every column of a row pair, in CSV order.
template <typename T, typename F>
void for_each_column(ErrorColumns<T>& out, const ErrorColumns<T>& in, F&& f) {
  for (int i = 0; i < 3; ++i) f(out.dv_m_s(i), in.dv_m_s(i));
  for (int i = 0; i < 3; ++i) f(out.dr_m(i), in.dr_m(i));
  f(out.dH_m, in.dH_m);
  f(out.E, in.E);
  f(out.da_m, in.da_m);
  f(out.de, in.de);
  f(out.dplane_rad, in.dplane_rad);
}

/// The memo's orbit error from a row's magnitudes (or one error's signed
/// components), with V = |V| and r = |R| at injection:
/// E = sqrt((dVv/V)^2 + (2 dVh/V + dRv/r)^2).
template <typename T>
T memo_orbit_error_ratio(const Vector3<T>& dv_m_s, const Vector3<T>& dr_m, T speed_m_s, T radius_m) {
  const T a = dv_m_s(0) / speed_m_s;
  const T b = T(2) * dv_m_s(1) / speed_m_s + dr_m(0) / radius_m;
  return std::sqrt(a * a + b * b);
}

/// The local frame at the injection state r, v; FrameError when R x V
/// vanishes (to 1e-12 of |R| |V|).
template <typename T>
Matrix3<T> injection_frame(const Vector3<T>& r, const Vector3<T>& v) {
  if (!(r.cross(v).norm() > T(1e-12) * r.norm() * v.norm()))
    throw FrameError("the final velocity is zero or parallel to R, so the local frame (vertical, horizontal, "
                     "cross-track) is undefined (the inertial components are not)");
  return local_frame(r, v);
}

/// The columns of the error (dr_i, dv_i) of the injection state (r, v): the
/// components in `frame`, and in the local frame the memo's orbit error of
/// those signed components and the linear orbit-element changes.
template <typename T>
ErrorColumns<T> error_columns(const Vector3<T>& r, const Vector3<T>& v, const Vector3<T>& dr_i, const Vector3<T>& dv_i,
                              T mu, Frame frame) {
  ErrorColumns<T> out;
  if (frame == Frame::inertial) {
    out.dv_m_s = dv_i;
    out.dr_m = dr_i;
    return out;
  }
  const Matrix3<T> L = injection_frame(r, v);
  out.dv_m_s = L * dv_i;
  out.dr_m = L * dr_i;
  out.E = memo_orbit_error_ratio(out.dv_m_s, out.dr_m, v.norm(), r.norm());
  out.dH_m = r.norm() * out.E;
  const OrbitError<T> o = orbit_error(r, v, dr_i, dv_i, mu);
  out.da_m = o.da_m;
  out.de = o.de;
  out.dplane_rad = o.dplane_rad;
  return out;
}

/// An allowed 1-sigma injection error on one budget column (SI).
struct Tolerance {
  std::size_t column;  ///< index into columns()
  double value_si;
};

}  // namespace strapdown
