// The table registry's writers flown by RK4 (io/tables.hpp: write_table
// for each of the config's trajectories), compiled once for the programs of
// this project that define STRAPDOWN_SEPARATE_COMPILATION; the headers
// declare them extern there (docs/library.md). Those flown by CVODE are
// src/separate_tables_cvode.cpp: as one file the registry compiled longest
// of these (4 min alone in the sanitizer pass), so it is two.

#include "strapdown/io/tables.hpp"

namespace strapdown::io {

STRAPDOWN_WRITE_TABLE_RK4_INSTANCES()

}  // namespace strapdown::io
