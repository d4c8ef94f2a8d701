# SPDX-License-Identifier: MIT
# libFuzzer harnesses of the readers of every input a user hands over (QUADCERT_FUZZ=ON, clang
# only; scripts/fuzz.sh configures, builds and runs them). Each harness is one program,
# fuzz_<reader>, linked with -fsanitize=fuzzer,address,undefined against qc_fuzz_lib: the
# library's sources compiled with -fsanitize=fuzzer-no-link,address,undefined, less those no
# reader reaches (QC_FUZZ_UNUSED: the analyses' runs and reports; measured with the linker's map,
# they are 40 % of the library's compile time). A reader that comes to need one of them fails
# the link with its name: take it out of the list.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "QUADCERT_FUZZ=ON needs clang (libFuzzer): configure with "
                      "CC=clang-14 CXX=clang++-14 (apt-get install clang-14 libclang-rt-14-dev)")
endif()
if(QUADCERT_SANITIZE)
  message(FATAL_ERROR "QUADCERT_FUZZ=ON sets its own sanitizers: leave QUADCERT_SANITIZE OFF")
endif()

set(QC_FUZZ_SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=undefined
                       -fno-omit-frame-pointer)
set(QC_FUZZ_UNUSED
    "/src/lyapunov/(claim_judgement|closed_loop_run|error_system_block|lyapunov_check|lyapunov_options|sampling|trajectory_sampling)\\.cc$"
    "/src/report/(compare_report|estimator_bench_report|falsify_report|lyapunov_report|reach_report|simulation_figures|simulation_report|summary_json|trajectory_csv|verdict_json)\\.cc$"
    "/src/sim/claims\\.cc$" "/src/certify/mpi_exchange\\.cc$" "/src/falsify/worst_case_omega\\.cc$")
set(QC_FUZZ_LIB_SOURCES ${QC_LIB_SOURCES})
foreach(unused IN LISTS QC_FUZZ_UNUSED)
  list(FILTER QC_FUZZ_LIB_SOURCES EXCLUDE REGEX "${unused}")
endforeach()
add_library(qc_fuzz_lib STATIC ${QC_FUZZ_LIB_SOURCES})
# quadcert_lib's include folders, definitions and libraries, so that the sources compile as there.
foreach(property INCLUDE_DIRECTORIES COMPILE_DEFINITIONS LINK_LIBRARIES INTERFACE_INCLUDE_DIRECTORIES
                 INTERFACE_COMPILE_DEFINITIONS INTERFACE_LINK_LIBRARIES)
  get_target_property(value quadcert_lib ${property})
  if(value)
    set_property(TARGET qc_fuzz_lib PROPERTY ${property} ${value})
  endif()
endforeach()
target_compile_options(qc_fuzz_lib PRIVATE -fsanitize=fuzzer-no-link ${QC_FUZZ_SANITIZERS})
target_link_options(qc_fuzz_lib INTERFACE -fsanitize=address,undefined)

# toml++ is Debian's shared library (built with GCC, not instrumented), the parser the program
# runs. QC_FUZZ_TOML_HEADER_ONLY=ON compiles the parser into every source that includes it
# instead, instrumented and sanitized: that is how the two toml++ 3.3.0 bugs of the README's
# Fuzzing section were found; with it every harness soon stops on them.
option(QC_FUZZ_TOML_HEADER_ONLY "Fuzz an instrumented header-only toml++ (stops on its known bugs)"
       OFF)
if(QC_FUZZ_TOML_HEADER_ONLY)
  set_property(TARGET tomlplusplus::tomlplusplus PROPERTY INTERFACE_COMPILE_OPTIONS
                                                          -DTOML_HEADER_ONLY=1)
endif()

set(QC_FUZZ_READERS scenario gain_region_config falsify_problem estimator_bench_config
                    disturbance_csv checkpoint reach_spec)
add_custom_target(fuzz_all)
foreach(reader IN LISTS QC_FUZZ_READERS)
  set(target fuzz_${reader})
  add_executable(${target} ${CMAKE_CURRENT_SOURCE_DIR}/${reader}_fuzz.cc)
  target_link_libraries(${target} PRIVATE qc_fuzz_lib qc_warnings)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer ${QC_FUZZ_SANITIZERS})
  target_link_options(${target} PRIVATE -fsanitize=fuzzer ${QC_FUZZ_SANITIZERS})
  add_dependencies(fuzz_all ${target})
endforeach()
