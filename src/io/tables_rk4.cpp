// The table registry compiled for the config's two trajectories flown by
// RK4 (write_table, table_registry.hpp); CVODE's are tables_cvode.cpp.

#include "table_registry.hpp"

#include <string>

namespace strapdown::io {

TableOutput write_table(const std::string& name, const TableInput<Missiond, Rk4Propagatord>& f, TableNotes& notes) {
  return write_registered(name, f, notes);
}

TableOutput write_table(const std::string& name, const TableInput<SampledTrajectoryd, Rk4Propagatord>& f,
                        TableNotes& notes) {
  return write_registered(name, f, notes);
}

}  // namespace strapdown::io
