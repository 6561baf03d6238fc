// The flights' instances every program of this project shares (the
// transition pass, the random terms' covariance, the Monte Carlo's samples,
// targeting: strapdown/instances.hpp), compiled once for the programs that
// define STRAPDOWN_SEPARATE_COMPILATION; the headers declare them extern
// there (docs/library.md).

#include "strapdown/instances.hpp"

namespace strapdown {

STRAPDOWN_FLIGHT_INSTANCES(, Missiond)
STRAPDOWN_FLIGHT_INSTANCES(, SampledTrajectoryd)
STRAPDOWN_SCALAR_INSTANCES()

}  // namespace strapdown
