#pragma once
// The CLI inside a test executable (STRAPDOWN_CLI_IN_TESTS, tests/CMakeLists.txt):
// the sanitizer pass builds no strapdown_budget of its own, and test_cli's
// runs of it start the test executable through a link named strapdown_budget.

namespace test {

/// The CLI's main (src/main.cpp's strapdown_budget::run) when this executable
/// carries it, else null; set by test_cli.cpp before main.
extern int (*cli_main)(int argc, char** argv);

}  // namespace test
