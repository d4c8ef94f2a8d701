# SPDX-License-Identifier: MIT
# One test program per test file: tests/<folder>/<name>_test.cc tests src/<folder>/<name>.
include(GoogleTest)
file(GLOB_RECURSE QC_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
# Tests of MPI runs (`mpirun -n 2 quadcert ...`) exist only in builds with MPI.
if(NOT QC_HAVE_MPI)
  list(FILTER QC_TEST_SOURCES EXCLUDE REGEX "_mpi_cli_test\\.cc$")
endif()
foreach(test_source IN LISTS QC_TEST_SOURCES)
  get_filename_component(test_name ${test_source} NAME_WE)
  get_filename_component(test_dir ${test_source} DIRECTORY)
  get_filename_component(test_folder ${test_dir} NAME)
  set(target "${test_folder}_${test_name}")
  add_executable(${target} ${test_source})
  target_link_libraries(${target} PRIVATE quadcert_lib GTest::gtest GTest::gtest_main qc_warnings)
  target_compile_definitions(${target} PRIVATE
    QUADCERT_BINARY="$<TARGET_FILE:quadcert>"
    QUADCERT_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    QUADCERT_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/scenarios")
  if(QC_HAVE_MPI)
    target_compile_definitions(${target} PRIVATE QUADCERT_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  endif()
  if(QUADCERT_SANITIZE)
    # Sanitised builds run the long sweeps (interval_soundness_test) on fewer points.
    target_compile_definitions(${target} PRIVATE QUADCERT_SANITIZED=1)
  endif()
  add_dependencies(${target} quadcert)
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endforeach()

# Layers point down (cmake/CheckLayers.cmake); the second test shows the check can fail: the
# fixture folder tests/layering/upward has core/ including sim/.
add_test(NAME layers.src_includes_point_down
         COMMAND ${CMAKE_COMMAND} -DSRC_DIR=${CMAKE_SOURCE_DIR}/src
                 -P ${CMAKE_SOURCE_DIR}/cmake/CheckLayers.cmake)
add_test(NAME layers.check_rejects_an_upward_include
         COMMAND ${CMAKE_COMMAND} -DSRC_DIR=${CMAKE_CURRENT_SOURCE_DIR}/layering/upward
                 -P ${CMAKE_SOURCE_DIR}/cmake/CheckLayers.cmake)
set_tests_properties(layers.check_rejects_an_upward_include PROPERTIES
                     PASS_REGULAR_EXPRESSION "core \\(layer 0\\) includes sim \\(layer 3\\)")

# The README's examples (scripts/check-readme-examples.sh): the quick ones rerun and compared with
# their quotes, so that a change that makes a quote stale fails here (about 40 s; the long ones,
# lyapunov-check, the resume after SIGINT, mpirun and v1-ultimate-bound, run from the script
# without --quick); the second test alters one quoted digit in a copy and requires the check
# to fail. Not in the sanitized build: the same program, several times slower there, and the
# quotes are the Release build's output.
if(NOT QUADCERT_SANITIZE)
  add_test(NAME readme.quick_examples_match_their_quotes
           COMMAND ${CMAKE_SOURCE_DIR}/scripts/check-readme-examples.sh --quick
                   --quadcert $<TARGET_FILE:quadcert> --readme ${CMAKE_SOURCE_DIR}/README.md)
  add_test(NAME readme.check_detects_an_altered_quote
           COMMAND ${CMAKE_SOURCE_DIR}/scripts/check-readme-examples.sh --self-test
                   --quadcert $<TARGET_FILE:quadcert> --readme ${CMAKE_SOURCE_DIR}/README.md)
  set_tests_properties(readme.quick_examples_match_their_quotes
                       readme.check_detects_an_altered_quote PROPERTIES LABELS readme TIMEOUT 300)
  set_tests_properties(readme.check_detects_an_altered_quote PROPERTIES
                       PASS_REGULAR_EXPRESSION "the altered quote of README line [0-9]+ was detected")
endif()

# The installed package: `cmake --install` into a temporary prefix, then examples/consumer,
# copied alone into a clean folder, configured with only that prefix, built, installed and run
# (scripts/test-installed-consumer.sh). Not in the sanitized build: its archive needs the
# sanitizer runtimes, which the package does not export (the package is the Release build).
if(NOT QUADCERT_SANITIZE)
  add_test(NAME package.consumer_builds_against_the_installed_tree
           COMMAND ${CMAKE_SOURCE_DIR}/scripts/test-installed-consumer.sh
                   ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR} ${CMAKE_CXX_COMPILER})
  set_tests_properties(package.consumer_builds_against_the_installed_tree PROPERTIES
                       LABELS package TIMEOUT 600
                       PASS_REGULAR_EXPRESSION "consumer: the installed package works")
endif()
