# The Python extension strapdown._strapdown (nanobind, from PyPI: pip
# install . builds it with scikit-build-core, pyproject.toml). The package's
# Python code is python/strapdown/.
find_package(Python 3.8 REQUIRED COMPONENTS Interpreter Development.Module)
execute_process(COMMAND "${Python_EXECUTABLE}" -m nanobind --cmake_dir
                OUTPUT_STRIP_TRAILING_WHITESPACE OUTPUT_VARIABLE nanobind_ROOT RESULT_VARIABLE strapdown_no_nanobind)
if(strapdown_no_nanobind)
  message(FATAL_ERROR "the Python extension needs nanobind for ${Python_EXECUTABLE} (pip install nanobind), "
                      "or configure with -DSTRAPDOWN_BUILD_PYTHON=OFF")
endif()
find_package(nanobind CONFIG REQUIRED)

# NB_STATIC: nanobind's runtime inside this one extension; NOMINSIZE: -O3,
# not nanobind's default -Os, whose other code gives other last bits. The flags are
# the CLI's (strapdown_flags: -march=native unless STRAPDOWN_NATIVE=OFF,
# which a wheel for other machines needs), so Python runs the same code.
nanobind_add_module(_strapdown NB_STATIC NOMINSIZE src/_strapdown.cpp)
target_link_libraries(_strapdown PRIVATE strapdown::io)
target_compile_options(_strapdown PRIVATE ${strapdown_flags})
install(TARGETS _strapdown LIBRARY DESTINATION strapdown)

# The extension's type stubs, from the built module (nanobind's stubgen).
nanobind_add_stub(_strapdown_stub MODULE _strapdown OUTPUT _strapdown.pyi
                  PYTHON_PATH $<TARGET_FILE_DIR:_strapdown> DEPENDS _strapdown)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/_strapdown.pyi DESTINATION strapdown)
