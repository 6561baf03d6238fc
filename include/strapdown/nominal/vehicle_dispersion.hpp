#pragma once
/// @file nominal/vehicle_dispersion.hpp
/// The vehicle's own dispersions (docs/model.md section 9, "The vehicle's
/// own dispersions"): one stage's thrust, specific impulse or thrust
/// misalignment off its nominal, each a source of the dispersion table of
/// its own. The terms:
///   thrust: thrust and mass flow scaled by (1 + k) at fixed Isp, so the
///     stage's propellant lasts burn_s / (1 + k): it burns out earlier, and
///     the stages after it fire earlier by as much;
///   isp: thrust scaled by (1 + k) at fixed mass flow;
///   pitch_misalignment, yaw_misalignment: the thrust tilted off body x by
///     the angle about body y (pitch: x towards -z) then body z (yaw: x
///     towards +y), so its direction is (cos y cos p, sin y cos p, -sin p).

#include "strapdown/nominal/vehicle.hpp"
#include "strapdown/types.hpp"

#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

namespace strapdown {

/// What a vehicle dispersion perturbs.
enum class VehicleTerm { thrust, isp, pitch_misalignment, yaw_misalignment };

/// One vehicle dispersion: 1 sigma of `term` on stage `stage` (an index
/// into Vehicle::stages), SI: a fraction for thrust and isp, radians for
/// the misalignments.
struct VehicleDispersion {
  std::size_t stage = 0;
  VehicleTerm term = VehicleTerm::thrust;
  double sigma = 0.0;
};

/// The term's config key (`vehicle_dispersions` entries), its unit there
/// and one such unit in SI.
struct VehicleTermInfo {
  const char* key;
  const char* unit;
  double si_per_unit;
};

inline VehicleTermInfo vehicle_term_info(VehicleTerm t) {
  switch (t) {
    case VehicleTerm::thrust: return {"thrust_pct", "%", 1e-2};
    case VehicleTerm::isp: return {"isp_pct", "%", 1e-2};
    case VehicleTerm::pitch_misalignment: return {"pitch_misalignment_deg", "deg", units::rad_per_deg};
    case VehicleTerm::yaw_misalignment: return {"yaw_misalignment_deg", "deg", units::rad_per_deg};
  }
  return {"thrust_pct", "%", 1e-2};
}

/// Every term, in the order a stage's rows are listed.
inline const std::vector<VehicleTerm>& vehicle_terms() {
  static const std::vector<VehicleTerm> all{VehicleTerm::thrust, VehicleTerm::isp, VehicleTerm::pitch_misalignment,
                                            VehicleTerm::yaw_misalignment};
  return all;
}

/// The dispersion's row name: `<stage name>.<key>` (for example 2.thrust_pct).
inline std::string vehicle_source_name(const Vehicled& v, const VehicleDispersion& d) {
  return v.stages.at(d.stage).name + "." + vehicle_term_info(d.term).key;
}

/// `stage` with `k` (SI: a fraction, or radians) of `term` applied.
inline void disperse(Staged& stage, VehicleTerm term, double k) {
  switch (term) {
    case VehicleTerm::thrust:
      stage.thrust_tf *= 1.0 + k;
      stage.burn_s /= 1.0 + k;  // the same propellant at (1 + k) times the flow
      break;
    case VehicleTerm::isp: stage.thrust_tf *= 1.0 + k; break;
    case VehicleTerm::pitch_misalignment: {  // about body y: x towards -z
      const Vector3d d = stage.thrust_axis_b;
      stage.thrust_axis_b = Vector3d(std::cos(k) * d(0) + std::sin(k) * d(2), d(1), -std::sin(k) * d(0) + std::cos(k) * d(2));
      break;
    }
    case VehicleTerm::yaw_misalignment: {  // about body z: x towards +y
      const Vector3d d = stage.thrust_axis_b;
      stage.thrust_axis_b = Vector3d(std::cos(k) * d(0) - std::sin(k) * d(1), std::sin(k) * d(0) + std::cos(k) * d(1), d(2));
      break;
    }
  }
}

/// The vehicle `v` with each of `ds` applied at `k[i]` of its sigma (a
/// Monte Carlo draw, or one source at a multiple of its sigma), in the
/// order given (a stage's pitch before its yaw, as listed).
inline Vehicled dispersed_vehicle(Vehicled v, const std::vector<VehicleDispersion>& ds, const std::vector<double>& k) {
  for (std::size_t i = 0; i < ds.size(); ++i) disperse(v.stages.at(ds[i].stage), ds[i].term, k.at(i) * ds[i].sigma);
  return v;
}

}  // namespace strapdown
