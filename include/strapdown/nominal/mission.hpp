#pragma once
/// @file nominal/mission.hpp
/// The memo's vehicle as a trajectory (see trajectory.hpp): stages, the
/// body-rate program and the launch elevation; thrust along body x. Its C,
/// R, V are integrated (eqs. 9 and 14) alongside the errors.

#include "strapdown/nominal/attitude_program.hpp"
#include "strapdown/nominal/gravity.hpp"
#include "strapdown/nominal/navigation.hpp"
#include "strapdown/nominal/trajectory.hpp"
#include "strapdown/nominal/vehicle.hpp"

#include <algorithm>
#include <optional>
#include <string>
#include <vector>

namespace strapdown {

/// Everything that defines the built-in nominal flight.
template <typename T>
struct Mission {
  using Scalar = T;

  Constants<T> constants;
  GravityModel gravity = GravityModel::point_mass;
  /// The g-sensitive drifts are those of the load along the thrust axis.
  int g_sensitive_axis = thrust_axis;
  T elevation_rad = T(0);  ///< launch elevation alpha0 (eq. 25)
  Vehicle<T> vehicle;
  AttitudeProgram<T> program;

  /// A launch site (latitude, longitude, azimuth, the Earth's rotation);
  /// without one, the memo's frame.
  std::optional<LaunchSite<T>> site;

  /// Launch state: R(0) = (0, 0, R_e), V(0) = 0, C(0) = C0 (eqs. 22, 23,
  /// 25); or at the site (site_launch_state).
  NavState<T> launch() const {
    if (site) return site_launch_state(*site, elevation_rad, constants.earth_radius_m, constants.earth_rate_rad_s);
    return launch_state(elevation_rad, constants.earth_radius_m);
  }
  NavState<T> initial_state() const { return launch(); }

  /// Every event from launch to injection, in time order: phase boundaries
  /// and the rate changes strictly inside the flight.
  std::vector<Event<T>> events() const {
    const std::vector<Phase<T>> phases = vehicle.phases();
    if (phases.empty()) throw TimelineError("the vehicle has no stages");
    std::vector<Event<T>> out;
    for (const Phase<T>& p : phases) {
      const std::string name = "stage '" + vehicle.stages[p.stage].name + "' " + (p.burning() ? "burn" : "coast");
      out.push_back({p.begin_s, name + " start"});
      out.push_back({p.end_s, name + " end"});
    }
    const T end = phases.back().end_s;
    for (const RateSegment<T>& s : program.segments)
      for (T t : {s.from_s, s.to_s})
        if (t > T(0) && t < end) out.push_back({t, "attitude-rate change"});
    std::stable_sort(out.begin(), out.end(), [](const Event<T>& a, const Event<T>& b) { return a.time_s < b.time_s; });
    return out;
  }

  /// What holds inside an interval: the thrust phase and the body rates.
  struct Segment {
    Phase<T> phase;
    Vector3<T> w_b = Vector3<T>::Zero();
  };

  Segment segment(const Interval<T>& iv) const {
    const std::vector<Phase<T>> phases = vehicle.phases();
    const T mid = (iv.begin_s + iv.end_s) / T(2);
    std::size_t k = 0;
    while (k + 1 < phases.size() && mid >= phases[k].end_s) ++k;
    return {phases[k], program.rates_at(mid)};
  }

  /// The rates of the program and the thrust's specific force (T g0/m
  /// along the stage's thrust axis: (T g0/m, 0, 0) unless dispersed).
  STRAPDOWN_INLINE TrueOutputs<T> outputs(const Segment& s, T t) const {
    return {s.w_b, vehicle.thrust_specific_force(s.phase, t, constants.g0_m_s2)};
  }

  /// Bounds of |w_b| and |f_b| per axis over an interval (the thrust
  /// acceleration is largest at burnout).
  TrueOutputs<T> peak_outputs(const Segment& s) const {
    return {s.w_b.cwiseAbs(), vehicle.thrust_specific_force(s.phase, s.phase.end_s, constants.g0_m_s2).cwiseAbs()};
  }

  /// The built-in vehicle's burns are finite: no impulses.
  std::vector<Impulse<T>> impulses() const { return {}; }

  /// The named phases of the flight: `<stage name> burn` and `<stage name> coast`.
  std::vector<FlightPhase<T>> phases() const {
    std::vector<FlightPhase<T>> out;
    for (const Phase<T>& p : vehicle.phases())
      out.push_back({vehicle.stages[p.stage].name + (p.burning() ? " burn" : " coast"), p.begin_s, p.end_s});
    return out;
  }
};
using Missiond = Mission<double>;
static_assert(is_trajectory_v<Missiond> && !gives_state_v<Missiond>, "the built-in vehicle is a trajectory whose state is integrated");

}  // namespace strapdown
