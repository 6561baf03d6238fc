// The table registry's writers (io/tables.hpp: write_table for each of the
// config's trajectories and propagators), compiled once for the programs of
// this project that define STRAPDOWN_SEPARATE_COMPILATION; the headers
// declare them extern there (docs/library.md).

#include "strapdown/io/tables.hpp"

namespace strapdown::io {

STRAPDOWN_WRITE_TABLE_RK4_INSTANCES()
#ifdef STRAPDOWN_HAVE_CVODE
STRAPDOWN_WRITE_TABLE_CVODE_INSTANCES()
#endif

}  // namespace strapdown::io
