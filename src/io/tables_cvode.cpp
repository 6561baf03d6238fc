// The table registry compiled for the config's two trajectories flown by
// CVODE (write_table, table_registry.hpp); compiled where SUNDIALS is found.

#include "table_registry.hpp"

#include <string>

namespace strapdown::io {

TableOutput write_table(const std::string& name, const TableInput<Missiond, CvodePropagator>& f, TableNotes& notes) {
  return write_registered(name, f, notes);
}

TableOutput write_table(const std::string& name, const TableInput<SampledTrajectoryd, CvodePropagator>& f,
                        TableNotes& notes) {
  return write_registered(name, f, notes);
}

}  // namespace strapdown::io
