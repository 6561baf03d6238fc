// The aided filter's instance (io/instances.hpp), in a file of its own: it
// is the largest single instance, and compiles beside the others.

#include "strapdown/io/instances.hpp"

namespace strapdown {

template AidedCovariance<double> detail::aided_filter<double>(NodeFlight<double>, int,
    const std::vector<Impulse<double>>&, const InstrumentErrors<double>&, const Aiding&, const std::vector<Sourced>&,
    const std::vector<double>&);

}  // namespace strapdown
