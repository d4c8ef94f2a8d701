# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.25)
project(quadcert VERSION 0.2.0 LANGUAGES CXX)

option(QUADCERT_BUILD_TESTS "Build the GoogleTest suite" ON)
option(QUADCERT_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(QUADCERT_WERROR "Treat warnings as errors" OFF)
option(QUADCERT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(QUADCERT_WITH_MPI "Compile in MPI (gain-region under mpirun) when OpenMPI is found" ON)
option(QUADCERT_FUZZ "Build the libFuzzer harnesses of the input readers (fuzz/; clang only)" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(Dependencies)

add_library(qc_warnings INTERFACE)
target_compile_options(qc_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                             -Wno-sign-conversion)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # GCC 12 reports false positives of -Wrestrict inside libstdc++'s std::string operator+
  # (GCC bug 105329); they are not in project code.
  target_compile_options(qc_warnings INTERFACE -Wno-restrict)
endif()
if(QUADCERT_WERROR)
  target_compile_options(qc_warnings INTERFACE -Werror)
endif()
if(QUADCERT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Threads REQUIRED)

# The library: every .cc under src/ except the program's entry point.
file(GLOB_RECURSE QC_LIB_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
list(FILTER QC_LIB_SOURCES EXCLUDE REGEX "/src/cli/")
# Developer option: leave folders out of a local build while they are being rewritten.
set(QUADCERT_DEV_EXCLUDE "" CACHE STRING "Regex of library sources to leave out (development only)")
if(QUADCERT_DEV_EXCLUDE)
  list(FILTER QC_LIB_SOURCES EXCLUDE REGEX "${QUADCERT_DEV_EXCLUDE}")
endif()
add_library(quadcert_lib STATIC ${QC_LIB_SOURCES})
# The AVX2 block of the Lyapunov checker: see the comment at the top of the file.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/lyapunov/error_system_block.cc
                            PROPERTIES COMPILE_OPTIONS "-Wno-psabi")
# Headers are included as "quadcert/<folder>/<file>.h": in the build tree through
# <build>/include/quadcert, a symbolic link to src/ (src/ keeps its layout).
file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/include)
file(CREATE_LINK ${PROJECT_SOURCE_DIR}/src ${PROJECT_BINARY_DIR}/include/quadcert SYMBOLIC)
target_include_directories(quadcert_lib PUBLIC $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
                                               $<INSTALL_INTERFACE:include>)
# No source path is compiled in: the scenarios are found at run time (core/data_dir.h).
target_compile_definitions(quadcert_lib PUBLIC QUADCERT_VERSION="${PROJECT_VERSION}")
# The installed package's target is quadcert::quadcert (libquadcert.a); the same name in the
# build tree is an ALIAS, so that code written against the package builds here too.
# Position-independent, so that it links into shared objects: the Python module (python/) and a
# user's own shared library.
set_target_properties(quadcert_lib PROPERTIES OUTPUT_NAME quadcert EXPORT_NAME quadcert
                                              POSITION_INDEPENDENT_CODE ON)
add_library(quadcert::quadcert ALIAS quadcert_lib)
target_link_libraries(quadcert_lib
  PUBLIC Eigen3::Eigen Boost::headers nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus
         Threads::Threads qc::mpfi
  PRIVATE $<BUILD_INTERFACE:qc_warnings>)
if(TARGET NLopt::nlopt_cxx)
  target_link_libraries(quadcert_lib PUBLIC NLopt::nlopt_cxx)
elseif(TARGET NLopt::nlopt)
  target_link_libraries(quadcert_lib PUBLIC NLopt::nlopt)
endif()
target_link_libraries(quadcert_lib PUBLIC PkgConfig::IPOPT)
# dladdr (core/data_dir.cc: the data folder is looked up next to the binary).
target_link_libraries(quadcert_lib PUBLIC ${CMAKE_DL_LIBS})
if(QC_HAVE_MPI)
  target_link_libraries(quadcert_lib PUBLIC MPI::MPI_CXX)
  target_compile_definitions(quadcert_lib PUBLIC QUADCERT_WITH_MPI=1)
endif()
if(GNUPLOT_EXECUTABLE)
  target_compile_definitions(quadcert_lib PUBLIC QUADCERT_GNUPLOT="${GNUPLOT_EXECUTABLE}")
else()
  target_compile_definitions(quadcert_lib PUBLIC QUADCERT_GNUPLOT="gnuplot")
endif()

# The program: only argument parsing and dispatch.
file(GLOB QC_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/cli/*.cc)
add_executable(quadcert ${QC_CLI_SOURCES})
target_link_libraries(quadcert PRIVATE quadcert_lib CLI11::CLI11 qc_warnings)

include(Install)

# The Python module (python/): built when pybind11, Python 3 and NumPy are found (Debian:
# pybind11-dev python3-dev python3-numpy). Not with the sanitizers or the fuzz harnesses: a
# sanitized extension needs libasan preloaded into python3, and the fuzz tree builds only its
# harnesses.
set(QC_PYTHON_DEFAULT ON)
if(QUADCERT_SANITIZE OR QUADCERT_FUZZ)
  set(QC_PYTHON_DEFAULT OFF)
endif()
option(QUADCERT_PYTHON "Build the Python module quadcert (pybind11)" ${QC_PYTHON_DEFAULT})

if(QUADCERT_BUILD_TESTS)
  enable_testing()
endif()
if(QUADCERT_PYTHON)
  add_subdirectory(python)
endif()
if(QUADCERT_BUILD_TESTS)
  add_subdirectory(tests)
  add_subdirectory(proofs)
endif()
if(QUADCERT_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()

# The API reference from the headers' `///` comments (docs/Doxyfile): `ninja doc` writes
# <build>/api/html; ctest docs.api_reference_builds builds it into a temporary folder and checks
# the page of the user-controller extension point (scripts/test-api-docs.sh, about 3 s).
# Required where the suite is built (its ctest); elsewhere (the fuzz tree) only the doc target
# needs it.
find_program(QC_DOXYGEN doxygen)
set(QC_DOCS_TEST OFF)
if(QUADCERT_BUILD_TESTS AND NOT QUADCERT_FUZZ)
  set(QC_DOCS_TEST ON)
endif()
if(NOT QC_DOXYGEN AND QC_DOCS_TEST)
  message(FATAL_ERROR "doxygen not found: install the Debian package doxygen "
                      "(scripts/install-deps.sh)")
endif()
if(QC_DOXYGEN)
  add_custom_target(doc
    COMMAND sh -c "{ cat docs/Doxyfile; echo 'OUTPUT_DIRECTORY = ${CMAKE_BINARY_DIR}/api'; } | ${QC_DOXYGEN} -"
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
    COMMENT "API reference into ${CMAKE_BINARY_DIR}/api/html"
    VERBATIM)
endif()
if(QC_DOCS_TEST)
  add_test(NAME docs.api_reference_builds
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test-api-docs.sh ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(docs.api_reference_builds PROPERTIES LABELS docs TIMEOUT 120)
endif()
if(QUADCERT_FUZZ)
  add_subdirectory(fuzz)
endif()
