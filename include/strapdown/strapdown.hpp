#pragma once
/// @file strapdown.hpp
/// Umbrella header: the model of NAL TM-225 (Eigen only). YAML reading lives
/// in strapdown/io/config.hpp (trajectory files in io/trajectory_csv.hpp and
/// io/ccsds.hpp), CSV writing in strapdown/io/csv.hpp, CVODE in
/// strapdown/cvode.hpp.

#include "strapdown/types.hpp"
#include "strapdown/gravity.hpp"
#include "strapdown/nominal.hpp"
#include "strapdown/trajectory.hpp"
#include "strapdown/vehicle.hpp"
#include "strapdown/attitude_program.hpp"
#include "strapdown/mission.hpp"
#include "strapdown/sampled.hpp"
#include "strapdown/instrument_errors.hpp"
#include "strapdown/error_matrix.hpp"
#include "strapdown/layout.hpp"
#include "strapdown/timeline.hpp"
#include "strapdown/error_system.hpp"
#include "strapdown/rk4.hpp"
#include "strapdown/propagate.hpp"
#include "strapdown/nonlinear_flight.hpp"
#include "strapdown/injection.hpp"
#include "strapdown/columns.hpp"
#include "strapdown/covariance.hpp"
#include "strapdown/budget.hpp"
#include "strapdown/targeting.hpp"
