#pragma once
/// @file strapdown.hpp
/// Umbrella header: the model of NAL TM-225 (Eigen only). YAML reading lives
/// in strapdown/io/config.hpp and CSV writing in strapdown/io/csv.hpp.

#include "strapdown/types.hpp"
#include "strapdown/vehicle.hpp"
#include "strapdown/attitude_program.hpp"
#include "strapdown/instrument_errors.hpp"
#include "strapdown/nominal.hpp"
#include "strapdown/error_matrix.hpp"
#include "strapdown/rk4.hpp"
#include "strapdown/propagate.hpp"
#include "strapdown/injection.hpp"
#include "strapdown/budget.hpp"
