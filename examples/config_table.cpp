// A config file to a table through strapdown::io, as the CLI does:
// load the YAML, ask the table registry for a table, print its CSV.
//   config_table CONFIG [TABLE]   (TABLE: budget by default)
#include <strapdown/io/config.hpp>
#include <strapdown/io/tables.hpp>

#include <cstdio>
#include <exception>
#include <string>

int main(int argc, char** argv) {
  namespace io = strapdown::io;
  if (argc < 2 || argc > 3) {
    std::fprintf(stderr, "usage: config_table CONFIG [TABLE]\n");
    return 2;
  }
  try {
    const io::Config config = io::load_config(argv[1]);
    io::TableRequest request;
    if (argc == 3) request.table = argv[2];
    io::TableNotes notes;
    const io::TableOutput out = io::make_table(config, request, notes);
    std::fputs(out.table.c_str(), stdout);
    for (const std::string& w : io::warnings(notes)) std::fprintf(stderr, "%s\n", w.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "config_table: %s\n", e.what());
    return 3;
  }
  return 0;
}
