#pragma once
/// @file error_matrix.hpp
/// The error-matrix equations: linear variations of the navigation equations
/// about the nominal (eqs. 11, 12, 15; the memo's EDIRIX and EGRAV).

#include "strapdown/types.hpp"

namespace strapdown {

/// Linear errors of one source: attitude error matrix dC and the inertial
/// position and velocity errors dR, dV. All zero at launch (eqs. 24, 26).
template <typename T>
struct ErrorState {
  Matrix3<T> dC = Matrix3<T>::Zero();
  Vector3<T> dr_i = Vector3<T>::Zero();  ///< m
  Vector3<T> dv_i = Vector3<T>::Zero();  ///< m/s
};
using ErrorStated = ErrorState<double>;

/// Time derivative of one source's errors about the nominal (C, R, w, a):
///   dC' = dC [w] + C [dw]                            (eq. 15)
///   dA  = dC a + C da                                (eq. 12)
///   dR'' = dA - mu/|R|^3 (dR - 3 (R.dR) R / |R|^2)   (eq. 11)
template <typename T>
void error_derivative(const Matrix3<T>& C_ib, const Vector3<T>& r_i, const Vector3<T>& w_b,
                      const Vector3<T>& f_b, T mu, const Matrix3<T>& dC, const Vector3<T>& dr_i,
                      const Vector3<T>& dv_i, const Vector3<T>& dw_b, const Vector3<T>& df_b,
                      Matrix3<T>& ddC, Vector3<T>& ddr_i, Vector3<T>& ddv_i) {
  ddC.noalias() = dC * skew(w_b);
  ddC.noalias() += C_ib * skew(dw_b);
  const T r2 = r_i.squaredNorm();
  const T r = std::sqrt(r2);
  const T mu_r3 = mu / (r2 * r);
  ddr_i = dv_i;
  ddv_i.noalias() = dC * f_b;
  ddv_i.noalias() += C_ib * df_b;
  ddv_i -= mu_r3 * (dr_i - (T(3) * r_i.dot(dr_i) / r2) * r_i);
}

}  // namespace strapdown
