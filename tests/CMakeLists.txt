find_package(Catch2 2 REQUIRED)
include(Catch)

# What every test executable compiles with and links.
add_library(strapdown_test_deps INTERFACE)
target_link_libraries(strapdown_test_deps INTERFACE strapdown::io Catch2::Catch2
                      $<TARGET_NAME_IF_EXISTS:strapdown_cvode>)
target_compile_definitions(strapdown_test_deps INTERFACE STRAPDOWN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           STRAPDOWN_TEST_SCRATCH="${CMAKE_CURRENT_BINARY_DIR}/scratch")
# test_propagate's budget in long double against double (the library's
# second scalar type): the whole model instantiated again, 86 of the 334 s
# the sanitized test_propagate.cpp took to compile alone. The sanitizer pass
# of .ci/run leaves it out (the same templates as in double); the README's
# build runs it.
option(STRAPDOWN_TEST_LONG_DOUBLE "Test the budget in long double against double (test_propagate)" ON)
target_compile_definitions(strapdown_test_deps INTERFACE STRAPDOWN_TEST_LONG_DOUBLE=$<BOOL:${STRAPDOWN_TEST_LONG_DOUBLE}>)
# And the two files each links, compiled once: Catch's main (catch_main.cpp)
# and the tests' config helpers (support.cpp, support_config.hpp).
set(strapdown_test_common catch_main.cpp support.cpp)
# Catch's main holds the whole of Catch (CATCH_CONFIG_RUNNER), not this
# project's code: compiled without optimisation (27 s against 48 s at -O3;
# the runner's speed is no test's) and, in a build with sanitizers (.ci/run),
# without them (68 s there): ASan takes uninstrumented files, whose
# allocations it still checks.
set(strapdown_catch_main_options -O0)
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=")
  list(APPEND strapdown_catch_main_options -fno-sanitize=all)
endif()
set_source_files_properties(catch_main.cpp PROPERTIES COMPILE_OPTIONS "${strapdown_catch_main_options}")

# In this order two batches (-DSTRAPDOWN_TEST_BATCHES=2), thirteen files
# each, take about as long to compile sanitized: test_aided, test_cli,
# test_ephemeris and test_cvode compile longest (clang's -fsyntax-only of
# each file alone: 37, 34, 33 and 30 s against 19 s for test_gravity).
set(strapdown_test_names paper propagate instrument_errors error_matrix injection budget requirements breakdown
    validation config monte_carlo aided ephemeris cli sampled gravity ccsds covariance datasheet launch_site
    targeting random rk4 vehicle navigation guidance)
if(TARGET strapdown_cvode)
  list(APPEND strapdown_test_names cvode)
endif()

# Each test runs with --warn NoTests: a name that matches no test case (a
# ';' in a test's name cuts it short in CMake's lists) fails instead of
# passing with nothing run.
# The test files are built as one executable, test_all, compiled as a unity
# build in STRAPDOWN_TEST_BATCHES batches: each heavy template (the
# propagation, the budget, the covariance, the nonlinear flight, for each
# trajectory type) is then instantiated once per batch instead of once per
# file. Measured on two cores at -O3: the test objects in 74 s against 333 s
# for one executable per file. One batch (the default) is 22 % less
# compile than two at -O3 and 27 % less under the sanitizers, and on two
# cores it compiles beside strapdown_budget and the two common files (in
# the sanitizer pass of .ci/run, which has no CLI, beside the separate
# instances). Every ctest name still carries its
# file's family as a prefix ("paper: ..."): each file's tests are discovered
# by Catch's file-name tag (-# gives [#test_paper]), so `ctest -R paper` runs
# one family. -DSTRAPDOWN_TEST_UNITY=OFF builds one executable per file
# (test_<name>) instead, the quicker rebuild while editing one file.
option(STRAPDOWN_TEST_UNITY "Build the tests as one unity-built executable, test_all" ON)
set(STRAPDOWN_TEST_BATCHES 1 CACHE STRING "The unity batches of test_all (STRAPDOWN_TEST_UNITY)")
if(NOT STRAPDOWN_TEST_BATCHES MATCHES "^[1-9][0-9]*$")
  message(FATAL_ERROR "STRAPDOWN_TEST_BATCHES is '${STRAPDOWN_TEST_BATCHES}': a count of batches, 1 or more")
endif()
if(NOT TARGET strapdown_budget)
  message(FATAL_ERROR "the tests run strapdown_budget: configure with -DSTRAPDOWN_BUILD_CLI=ON")
endif()
function(strapdown_test_target target)
  target_link_libraries(${target} PRIVATE strapdown_test_deps)
  target_compile_options(${target} PRIVATE ${strapdown_flags})
  # The CLI tests run strapdown_budget, which the default target builds
  # beside the tests. Not a target dependency: that would hold every test
  # object back until the CLI is linked.
  target_compile_definitions(${target} PRIVATE STRAPDOWN_BUDGET_EXE="$<TARGET_FILE:strapdown_budget>")
endfunction()
if(STRAPDOWN_TEST_UNITY)
  list(TRANSFORM strapdown_test_names PREPEND test_ OUTPUT_VARIABLE strapdown_test_files)
  list(TRANSFORM strapdown_test_files APPEND .cpp)
  list(LENGTH strapdown_test_files strapdown_test_count)
  math(EXPR strapdown_batch "(${strapdown_test_count} + ${STRAPDOWN_TEST_BATCHES} - 1) / ${STRAPDOWN_TEST_BATCHES}")
  # The two common files are test_all's own sources, outside the batches:
  # as a library they held the batches back in a Makefile build (which
  # compiles a target's objects only once the libraries it links are
  # built), 3 min of the sanitizer pass.
  add_executable(test_all ${strapdown_test_files} ${strapdown_test_common})
  set_source_files_properties(${strapdown_test_common} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
  set_target_properties(test_all PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${strapdown_batch})
  strapdown_test_target(test_all)
  foreach(name ${strapdown_test_names})
    catch_discover_tests(test_all TEST_SPEC "-#" "[#test_${name}]" TEST_PREFIX "${name}: "
                         TEST_LIST strapdown_${name}_tests EXTRA_ARGS --warn NoTests)
  endforeach()
else()
  add_library(strapdown_test_common STATIC ${strapdown_test_common})
  target_link_libraries(strapdown_test_common PUBLIC strapdown_test_deps)
  target_compile_options(strapdown_test_common PRIVATE ${strapdown_flags})
  foreach(name ${strapdown_test_names})
    add_executable(test_${name} test_${name}.cpp)
    strapdown_test_target(test_${name})
    target_link_libraries(test_${name} PRIVATE strapdown_test_common)
    catch_discover_tests(test_${name} TEST_PREFIX "${name}: " EXTRA_ARGS --warn NoTests)
  endforeach()
endif()

# The installed package works for a consumer: install to a scratch prefix,
# build examples/ against it with find_package(strapdown), run the example.
set(consumer_dir ${CMAKE_CURRENT_BINARY_DIR}/consumer)
add_test(NAME package_install
  COMMAND ${CMAKE_COMMAND} --install ${PROJECT_BINARY_DIR} --prefix ${consumer_dir}/prefix)
add_test(NAME package_configure_example
  COMMAND ${CMAKE_COMMAND} -S ${PROJECT_SOURCE_DIR}/examples -B ${consumer_dir}/build
          -DCMAKE_PREFIX_PATH=${consumer_dir}/prefix -DCMAKE_BUILD_TYPE=Release)
# Its two examples compile a budget each at the consumer's -O3 (about a
# minute apiece, most of it the templates' instantiation): on both cores,
# and first of the suite (COST), it no longer ends ctest a minute after the
# other tests (122 s of the 123 s ctest -j2 took, serial and last).
add_test(NAME package_build_example
  COMMAND ${CMAKE_COMMAND} --build ${consumer_dir}/build --parallel 2)
add_test(NAME package_run_example COMMAND ${consumer_dir}/build/memo_budget)
# A nominal handed over as arrays (examples/own_trajectory.cpp): a coast in
# LVLH against the Clohessy-Wiltshire closed form.
add_test(NAME package_run_own_trajectory COMMAND ${consumer_dir}/build/own_trajectory)
set_tests_properties(package_run_own_trajectory PROPERTIES
  FIXTURES_REQUIRED built PASS_REGULAR_EXPRESSION "Clohessy-Wiltshire .*: match")
# A config to a table through the installed strapdown::io (examples/config_table.cpp):
# the memo's config, whose all,total dH (the 13th column) must be the memo's 11.15 km
# to the model's accuracy, as package_run_example's.
add_test(NAME package_run_config_table
  COMMAND ${consumer_dir}/build/config_table ${PROJECT_SOURCE_DIR}/configs/nominal.yaml)
set_tests_properties(package_run_config_table PROPERTIES
  FIXTURES_REQUIRED built PASS_REGULAR_EXPRESSION "all,total,,,,,[^,]*,[^,]*,[^,]*,[^,]*,[^,]*,[^,]*,1[01]\\.[0-9]+,")
set_tests_properties(package_install package_configure_example package_build_example PROPERTIES COST 1000)
set_tests_properties(package_install PROPERTIES FIXTURES_SETUP installed)
set_tests_properties(package_configure_example PROPERTIES
  FIXTURES_REQUIRED installed FIXTURES_SETUP configured)
set_tests_properties(package_build_example PROPERTIES
  FIXTURES_REQUIRED configured FIXTURES_SETUP built)
# The example prints the all-instruments row; it must be the memo's 11.15 km
# dH to the model's accuracy (docs/reproduction.md: 2 %).
set_tests_properties(package_run_example PROPERTIES
  FIXTURES_REQUIRED built PASS_REGULAR_EXPRESSION "all instruments: .* dH = 1[01]\\.[0-9]+ km")

# The include graph by floors (scripts/include_graph.py): no header includes
# one of a higher floor.
find_package(Python3 COMPONENTS Interpreter QUIET)
if(Python3_Interpreter_FOUND)
  add_test(NAME include_graph COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/include_graph.py
                                      ${PROJECT_SOURCE_DIR})
  set_tests_properties(include_graph PROPERTIES PASS_REGULAR_EXPRESSION "^0 back-arrows")
endif()

# scripts/plot.py, tested with pytest on real output of strapdown_budget.
# Debian's python3 (/usr/bin) has python3-matplotlib, python3-numpy,
# python3-yaml and python3-pytest; another python3 on PATH may not.
find_program(STRAPDOWN_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(STRAPDOWN_PYTHON)
  execute_process(COMMAND ${STRAPDOWN_PYTHON} -c "import matplotlib, numpy, yaml, pytest"
                  RESULT_VARIABLE strapdown_python_missing OUTPUT_QUIET ERROR_QUIET)
endif()
if(STRAPDOWN_PYTHON AND NOT strapdown_python_missing)
  add_test(NAME plot_pytest
           COMMAND ${STRAPDOWN_PYTHON} -m pytest -q -p no:cacheprovider --basetemp=${CMAKE_CURRENT_BINARY_DIR}/pytest-tmp
                   ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(plot_pytest PROPERTIES ENVIRONMENT "STRAPDOWN_BUDGET=$<TARGET_FILE:strapdown_budget>")
else()
  message(STATUS "plot tests off: /usr/bin/python3 with matplotlib, numpy, yaml and pytest not found "
                 "(Debian: python3-matplotlib python3-numpy python3-yaml python3-pytest)")
endif()
