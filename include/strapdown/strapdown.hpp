#pragma once
/// @file strapdown.hpp
/// Umbrella header: the whole model of NAL TM-225 and its analyses, Eigen
/// only. The headers are grouped by role, in the order data flows through
/// them (docs/library.md):
///   nominal/      the trajectory the errors are linearised about
///   instruments/  the error terms and the sources they make
///   propagation/  the error-matrix equations and their integration
///   analysis/     the tables at injection
/// What needs more than Eigen is left out: reading configs and files
/// (strapdown/io/, yaml-cpp and pugixml) and CVODE
/// (strapdown/propagation/cvode.hpp, SUNDIALS).

#include "strapdown/types.hpp"
#include "strapdown/version.hpp"
#include "strapdown/so3.hpp"
#include "strapdown/errors.hpp"
#include "strapdown/parallel.hpp"

#include "strapdown/nominal/gravity.hpp"
#include "strapdown/nominal/navigation.hpp"
#include "strapdown/nominal/trajectory.hpp"
#include "strapdown/nominal/vehicle.hpp"
#include "strapdown/nominal/attitude_program.hpp"
#include "strapdown/nominal/mission.hpp"
#include "strapdown/nominal/interpolation.hpp"
#include "strapdown/nominal/sampled.hpp"
#include "strapdown/nominal/guidance_law.hpp"
#include "strapdown/nominal/vehicle_dispersion.hpp"

#include "strapdown/instruments/instrument_errors.hpp"
#include "strapdown/instruments/sources.hpp"

#include "strapdown/propagation/error_matrix.hpp"
#include "strapdown/propagation/layout.hpp"
#include "strapdown/propagation/timeline.hpp"
#include "strapdown/propagation/error_system.hpp"
#include "strapdown/propagation/rk4.hpp"
#include "strapdown/propagation/propagate.hpp"
#include "strapdown/propagation/transition.hpp"
#include "strapdown/propagation/propagator.hpp"
#include "strapdown/propagation/nonlinear_flight.hpp"

#include "strapdown/analysis/injection.hpp"
#include "strapdown/analysis/columns.hpp"
#include "strapdown/analysis/covariance.hpp"
#include "strapdown/analysis/aiding.hpp"
#include "strapdown/analysis/aided.hpp"
#include "strapdown/analysis/budget.hpp"
#include "strapdown/analysis/breakdown.hpp"
#include "strapdown/analysis/requirements.hpp"
#include "strapdown/analysis/monte_carlo.hpp"
#include "strapdown/analysis/validation.hpp"
#include "strapdown/analysis/target.hpp"
#include "strapdown/analysis/targeting.hpp"
#include "strapdown/analysis/guidance.hpp"
#include "strapdown/analysis/dispersion.hpp"
#include "strapdown/analysis/guided_monte_carlo.hpp"
#include "strapdown/analysis/export.hpp"

