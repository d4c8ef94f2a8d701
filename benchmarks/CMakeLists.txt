# SPDX-License-Identifier: MIT
file(GLOB QC_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cc)
foreach(bench_source IN LISTS QC_BENCH_SOURCES)
  get_filename_component(bench_name ${bench_source} NAME_WE)
  add_executable(${bench_name} ${bench_source})
  target_link_libraries(${bench_name} PRIVATE quadcert_lib benchmark::benchmark qc_warnings)
endforeach()
