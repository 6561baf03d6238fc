// The io functions this project's programs call whole (the config reader,
// the table registry's entry points: STRAPDOWN_IO_INLINE, io/config.hpp),
// compiled once for the programs that define STRAPDOWN_SEPARATE_COMPILATION;
// the headers give the others their declarations alone (docs/library.md).

#define STRAPDOWN_IO_DEFINITIONS 1
#include "strapdown/io/tables.hpp"
