// The tests' main: Catch's, or the CLI's when the executable carries the CLI
// and was started as strapdown_budget (cli_entry.hpp).
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

#include "cli_entry.hpp"

#include <cstring>

int (*test::cli_main)(int, char**) = nullptr;

int main(int argc, char** argv) {
  const char* slash = argc > 0 ? std::strrchr(argv[0], '/') : nullptr;
  const char* name = slash ? slash + 1 : argc > 0 ? argv[0] : "";
  if (test::cli_main && std::strcmp(name, "strapdown_budget") == 0) return test::cli_main(argc, argv);
  return Catch::Session().run(argc, argv);
}
