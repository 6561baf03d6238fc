// The library's heaviest instances, compiled once for the programs of this
// project that define STRAPDOWN_SEPARATE_COMPILATION (the CLI, the tests,
// the Python extension: the target strapdown_separate, CMakeLists.txt); the
// headers declare them extern there. Header-only use needs none of this
// (docs/library.md).

#include "strapdown/analysis/aided.hpp"

namespace strapdown {

STRAPDOWN_AIDED_FILTER_INSTANCE()

}  // namespace strapdown
