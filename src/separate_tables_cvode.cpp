// The table registry's writers flown by CVODE (io/tables.hpp: write_table
// for each of the config's trajectories), compiled once where SUNDIALS is
// found; see src/separate_tables.cpp.

#include "strapdown/io/tables.hpp"

namespace strapdown::io {

#ifdef STRAPDOWN_HAVE_CVODE
STRAPDOWN_WRITE_TABLE_CVODE_INSTANCES()
#endif

}  // namespace strapdown::io
