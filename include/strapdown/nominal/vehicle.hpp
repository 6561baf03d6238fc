#pragma once
/// @file nominal/vehicle.hpp
/// Stages, the burn/coast timeline and the thrust acceleration (the memo's
/// THRUST and NACCEL subprograms, Table 1).

#include "strapdown/types.hpp"

#include <cstddef>
#include <string>
#include <vector>

namespace strapdown {

/// One stage as in the memo's Table 1. Masses include the upper stages.
template <typename T>
struct Stage {
  std::string name;
  T total_mass_t = T(0);    ///< mass at ignition, tonnes
  T burnout_mass_t = T(0);  ///< mass at burnout, tonnes
  T thrust_tf = T(0);       ///< thrust, tonne-force (so T g0 / m is m/s^2)
  T isp_s = T(0);           ///< specific impulse, s (consistency check only)
  T burn_s = T(0);          ///< burn time, s: the propellant's (the mass falls to burnout_mass_t over it)
  T coast_s = T(0);         ///< coast after burnout, s
  /// A cutoff by guidance, s after ignition (0: none, the stage burns its
  /// propellant): the burn ends there, the mass still falling at the rate
  /// of burn_s.
  T cutoff_s = T(0);
  /// The thrust's direction in body axes (unit): body x, the memo's, unless
  /// a vehicle dispersion tilts it (vehicle_dispersion.hpp).
  Vector3<T> thrust_axis_b = Vector3<T>::UnitX();

  /// Propellant mass implied by thrust, burn time and Isp, tonnes.
  T propellant_from_isp_t() const { return thrust_tf * burn_s / isp_s; }
  /// The burn's length: to cutoff, or to burnout.
  T burn_end_s() const { return cutoff_s > T(0) ? cutoff_s : burn_s; }
  /// The propellant's mass flow, t/s (over burn_s).
  T flow_t_s() const { return (total_mass_t - burnout_mass_t) / burn_s; }
  /// The mass t s after ignition, tonnes.
  T mass_t(T t) const { return total_mass_t - (total_mass_t - burnout_mass_t) * t / burn_s; }
};
using Staged = Stage<double>;

/// A stretch of the timeline: one stage's burn or the coast after it.
template <typename T>
struct Phase {
  enum class Kind { burn, coast };
  Kind kind = Kind::burn;
  std::size_t stage = 0;  ///< index into Vehicle::stages
  T begin_s = T(0);
  T end_s = T(0);
  bool burning() const { return kind == Kind::burn; }
};

/// The stages in firing order; each burns, then coasts. Injection is the end
/// of the last phase.
template <typename T>
struct Vehicle {
  std::vector<Stage<T>> stages;

  /// The burn and coast phases in time order (zero-length coasts omitted).
  std::vector<Phase<T>> phases() const {
    std::vector<Phase<T>> out;
    T t = T(0);
    for (std::size_t k = 0; k < stages.size(); ++k) {
      const Stage<T>& s = stages[k];
      out.push_back({Phase<T>::Kind::burn, k, t, t + s.burn_end_s()});
      t += s.burn_end_s();
      if (s.coast_s > T(0)) {
        out.push_back({Phase<T>::Kind::coast, k, t, t + s.coast_s});
        t += s.coast_s;
      }
    }
    return out;
  }

  /// Time of injection: the end of the timeline, s.
  T injection_time_s() const {
    T t = T(0);
    for (const Stage<T>& s : stages) t += s.burn_end_s() + s.coast_s;
    return t;
  }

  /// Mass at injection, tonnes: the last stage's at burnout, or at cutoff.
  T final_mass_t() const {
    if (stages.empty()) return T(0);
    const Stage<T>& s = stages.back();
    return s.cutoff_s > T(0) ? s.mass_t(s.cutoff_s) : s.burnout_mass_t;
  }

  /// Thrust-axis specific force a_x at time t inside `phase`, m/s^2. The mass
  /// falls linearly over the burn, so a_x varies continuously inside a step.
  T thrust_acceleration(const Phase<T>& phase, T t, T g0) const {
    if (!phase.burning()) return T(0);
    const Stage<T>& s = stages[phase.stage];
    const T mass_t =
        s.total_mass_t - (s.total_mass_t - s.burnout_mass_t) * (t - phase.begin_s) / s.burn_s;
    return s.thrust_tf * g0 / mass_t;
  }

  /// The specific force of the thrust at t inside `phase`, body axes, m/s^2:
  /// thrust_acceleration along the stage's thrust_axis_b.
  Vector3<T> thrust_specific_force(const Phase<T>& phase, T t, T g0) const {
    const T a = thrust_acceleration(phase, t, g0);
    const Vector3<T>& d = stages[phase.stage].thrust_axis_b;
    return Vector3<T>(a * d(0), a * d(1), a * d(2));
  }
};
using Vehicled = Vehicle<double>;

}  // namespace strapdown
