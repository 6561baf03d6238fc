cmake_minimum_required(VERSION 3.16)
# The version is written once, in include/strapdown/version.hpp.
file(STRINGS "${CMAKE_CURRENT_SOURCE_DIR}/include/strapdown/version.hpp" strapdown_version_line
     REGEX "^#define STRAPDOWN_VERSION_STRING \"[0-9]+\\.[0-9]+\\.[0-9]+\"$")
string(REGEX MATCH "[0-9]+\\.[0-9]+\\.[0-9]+" strapdown_version "${strapdown_version_line}")
project(strapdown VERSION ${strapdown_version} LANGUAGES CXX)

# Optimised by default: a budget is ~10^5 RK4 steps of a few hundred states.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(STRAPDOWN_BUILD_CLI "Build the strapdown_budget executable (needs yaml-cpp and pugixml)" ON)
option(STRAPDOWN_BUILD_TESTS "Build the test suite (needs Catch2 v2)" ON)
option(STRAPDOWN_WITH_CVODE "Build the CVODE integrator (strapdown/propagation/cvode.hpp) when SUNDIALS is found" ON)
option(STRAPDOWN_FUZZ "Build the libFuzzer targets fuzz_config and fuzz_trajectory (needs clang)" OFF)
option(STRAPDOWN_NATIVE "Compile this project's executables for the build machine's CPU (-march=native)" ON)
option(STRAPDOWN_BUILD_BENCHMARKS "Define the target strapdown_bench, bench/ (needs Google Benchmark), when it is found" ON)
if(SKBUILD)  # pip install . (pyproject.toml): the extension, nothing else
  set(strapdown_python_default ON)
else()
  set(strapdown_python_default OFF)
endif()
option(STRAPDOWN_BUILD_PYTHON "Build the Python extension (needs nanobind; pip install . builds it)" ${strapdown_python_default})
option(STRAPDOWN_STATIC_CLI "Link strapdown_budget with the static yaml-cpp, pugixml, SUNDIALS and libstdc++ where they are installed" ON)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)

# The model: headers only, Eigen only.
add_library(strapdown INTERFACE)
add_library(strapdown::strapdown ALIAS strapdown)
target_include_directories(strapdown INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(strapdown INTERFACE Eigen3::Eigen)
target_compile_features(strapdown INTERFACE cxx_std_17)

set(strapdown_export_targets strapdown)

# The CVODE integrator (strapdown/propagation/cvode.hpp): the model plus SUNDIALS.
if(STRAPDOWN_WITH_CVODE)
  find_package(SUNDIALS 6 QUIET COMPONENTS cvode nvecserial)
  if(SUNDIALS_FOUND)
    add_library(strapdown_cvode INTERFACE)
    add_library(strapdown::cvode ALIAS strapdown_cvode)
    set_target_properties(strapdown_cvode PROPERTIES EXPORT_NAME cvode)
    target_link_libraries(strapdown_cvode INTERFACE strapdown SUNDIALS::cvode SUNDIALS::nvecserial)
    target_compile_definitions(strapdown_cvode INTERFACE STRAPDOWN_HAVE_CVODE=1)
    list(APPEND strapdown_export_targets strapdown_cvode)
    message(STATUS "CVODE integrator: on (SUNDIALS ${SUNDIALS_VERSION})")
  else()
    message(STATUS "CVODE integrator: off (SUNDIALS not found; Debian: libsundials-dev)")
  endif()
endif()

# -fno-math-errno: nothing here reads errno, and without it every sqrt on
# the nominal's critical path carries a branch (about 20 % of the nominal).
set(strapdown_flags -Wall -Wextra -Wpedantic -fno-math-errno)
# The loop over sources vectorises; wider vectors pay (AVX2/AVX-512 against
# the x86-64 baseline's SSE2). Only this project's own executables get the
# flag: the installed INTERFACE target leaves flags to its users.
include(CheckCXXCompilerFlag)
if(STRAPDOWN_NATIVE)
  check_cxx_compiler_flag(-march=native strapdown_has_march_native)
  if(strapdown_has_march_native)
    list(APPEND strapdown_flags -march=native)
  endif()
endif()

# What is not the model (strapdown/io/: the config reader, the readers and
# writers of other tools' files, the table registry) is a compiled library,
# strapdown::io, from src/io/: the model plus, private to src/io/, yaml-cpp
# (the YAML config), pugixml (CCSDS OEM and AEM in XML) and, where SUNDIALS
# is found, the registry's tables flown by CVODE. Static and
# position-independent: the CLI, the tests, the benchmark and the Python
# extension (a shared object) link it. Compiled with this project's flags
# (-march=native unless STRAPDOWN_NATIVE=OFF).
find_package(yaml-cpp QUIET)
find_package(pugixml QUIET)
if(TARGET yaml-cpp AND TARGET pugixml::pugixml)
  # Longest to compile first (make compiles a target's files in this order).
  set(strapdown_io_sources src/io/instances.cpp src/io/instances_aided.cpp src/io/tables_rk4.cpp src/io/tables.cpp
                           src/io/config_vehicle.cpp src/io/config_instruments.cpp src/io/config_trajectory.cpp
                           src/io/config.cpp src/io/yaml_reader.cpp src/io/aem.cpp src/io/stk.cpp
                           src/io/ephemeris_merge.cpp src/io/ccsds_xml.cpp src/io/oem.cpp src/io/ephemeris.cpp
                           src/io/kvn.cpp src/io/epoch.cpp src/io/ccsds_writer.cpp src/io/ccsds_frames.cpp
                           src/io/csv.cpp src/io/samples.cpp src/io/trajectory_csv.cpp src/io/text_file.cpp
                           src/io/format.cpp)
  if(TARGET strapdown_cvode)
    list(INSERT strapdown_io_sources 3 src/io/tables_cvode.cpp)
  endif()
  add_library(strapdown_io STATIC ${strapdown_io_sources})
  add_library(strapdown::io ALIAS strapdown_io)
  set_target_properties(strapdown_io PROPERTIES EXPORT_NAME io POSITION_INDEPENDENT_CODE ON)
  target_link_libraries(strapdown_io PUBLIC strapdown PRIVATE yaml-cpp pugixml::pugixml)
  if(TARGET strapdown_cvode)
    target_link_libraries(strapdown_io PRIVATE strapdown_cvode)
  endif()
  target_compile_options(strapdown_io PRIVATE ${strapdown_flags})
  # Eigen aligns its fixed-size vectorisable types (Quaterniond, in every
  # trajectory sample) to what the CPU flags allow: a program that shares
  # them with strapdown::io is compiled for the library's CPU, or a vector
  # allocated on one side is freed with another alignment on the other
  # (ASan: new-delete-type-mismatch). This project's programs have the flag
  # already (strapdown_flags); an installed package's consumers get it.
  if("-march=native" IN_LIST strapdown_flags)
    target_compile_options(strapdown_io INTERFACE $<INSTALL_INTERFACE:-march=native>)
  endif()
  list(APPEND strapdown_export_targets strapdown_io)
  set(strapdown_has_io ON)
endif()

if(STRAPDOWN_BUILD_CLI)
  if(NOT TARGET strapdown_io)
    message(FATAL_ERROR "strapdown_budget needs yaml-cpp and pugixml (Debian: libyaml-cpp-dev libpugixml-dev) and CLI11 (libcli11-dev), "
                        "or configure with -DSTRAPDOWN_BUILD_CLI=OFF")
  endif()
  # The command line is parsed by CLI11 (Debian: libcli11-dev), headers only.
  find_package(CLI11 2 REQUIRED CONFIG)
  add_executable(strapdown_budget src/main.cpp src/cli_options.cpp)
  # Static where the archives are installed (Debian's -dev packages ship
  # them): loading the shared yaml-cpp, pugixml, SUNDIALS and libstdc++ and
  # relocating against them cost each run 1.1 ms of its 2.5 ms start
  # (`--version`, median of 41 runs; docs/speed.md).
  set(strapdown_static_libs "")
  if(STRAPDOWN_STATIC_CLI)
    foreach(lib yaml-cpp pugixml sundials_cvode sundials_nvecserial)
      find_library(strapdown_static_${lib} NAMES lib${lib}.a)
      if(strapdown_static_${lib})
        list(APPEND strapdown_static_libs ${strapdown_static_${lib}})
      endif()
    endforeach()
    list(LENGTH strapdown_static_libs strapdown_static_count)
    if(NOT (strapdown_static_count EQUAL 4 OR (strapdown_static_count EQUAL 2 AND NOT TARGET strapdown_cvode)))
      set(strapdown_static_libs "")
    endif()
  endif()
  if(strapdown_static_libs)
    # strapdown::io's archive, and the static archives in place of the
    # shared libraries it links.
    target_link_libraries(strapdown_budget PRIVATE strapdown CLI11::CLI11 $<TARGET_FILE:strapdown_io>
                          ${strapdown_static_libs} -static-libstdc++ -static-libgcc)
    add_dependencies(strapdown_budget strapdown_io)
    message(STATUS "strapdown_budget: static yaml-cpp, pugixml, SUNDIALS and libstdc++")
  else()
    target_link_libraries(strapdown_budget PRIVATE strapdown::io CLI11::CLI11)
  endif()
  target_compile_options(strapdown_budget PRIVATE ${strapdown_flags})
  install(TARGETS strapdown_budget RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

if(STRAPDOWN_BUILD_PYTHON)
  if(NOT TARGET strapdown_io)
    message(FATAL_ERROR "the Python extension needs yaml-cpp and pugixml (Debian: libyaml-cpp-dev libpugixml-dev)")
  endif()
  add_subdirectory(python)
endif()

# Installation with an exported package: find_package(strapdown) gives
# strapdown::strapdown (and strapdown::io where yaml-cpp and pugixml were found).
# A wheel (SKBUILD) holds the Python package only.
if(NOT SKBUILD)
install(DIRECTORY include/strapdown DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS ${strapdown_export_targets} EXPORT strapdownTargets)
set(strapdown_cmake_dir ${CMAKE_INSTALL_DATADIR}/strapdown/cmake)
install(EXPORT strapdownTargets NAMESPACE strapdown:: DESTINATION ${strapdown_cmake_dir})
configure_package_config_file(cmake/strapdownConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/strapdownConfig.cmake
  INSTALL_DESTINATION ${strapdown_cmake_dir})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/strapdownConfigVersion.cmake
  COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/strapdownConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/strapdownConfigVersion.cmake
        DESTINATION ${strapdown_cmake_dir})
endif()

if(STRAPDOWN_BUILD_BENCHMARKS AND TARGET strapdown_io)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    # Outside the default build (scripts/bench.sh builds it): it is no test,
    # and its one TU was a fifth of the build's compile time.
    add_executable(strapdown_bench EXCLUDE_FROM_ALL bench/bench_budget.cpp)
    target_link_libraries(strapdown_bench PRIVATE strapdown::io benchmark::benchmark
                          $<TARGET_NAME_IF_EXISTS:strapdown_cvode>)
    target_compile_options(strapdown_bench PRIVATE ${strapdown_flags})
    target_compile_definitions(strapdown_bench PRIVATE STRAPDOWN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  else()
    message(STATUS "Google Benchmark not found (Debian: libbenchmark-dev): no strapdown_bench")
  endif()
endif()

if(STRAPDOWN_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "STRAPDOWN_FUZZ needs clang: configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # fuzz_config: the config loader; fuzz_trajectory: the trajectory CSV, OEM and AEM readers.
  # The readers they call are strapdown::io's, instrumented for the fuzzer's
  # coverage and checked by the same sanitizers.
  target_compile_options(strapdown_io PRIVATE -g -fsanitize=fuzzer-no-link,address,undefined)
  foreach(target fuzz_config fuzz_trajectory)
    add_executable(${target} fuzz/${target}.cpp)
    target_link_libraries(${target} PRIVATE strapdown::io)
    target_compile_options(${target} PRIVATE ${strapdown_flags} -g -O1 -fsanitize=fuzzer,address,undefined)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
  endforeach()
endif()

if(STRAPDOWN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
