# SPDX-License-Identifier: MIT
# Each proofs/*_check.cc is a GiNaC program that checks the algebra of one proof;
# each is a ctest.
file(GLOB QC_PROOF_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_check.cc)
foreach(proof_source IN LISTS QC_PROOF_SOURCES)
  get_filename_component(proof_name ${proof_source} NAME_WE)
  add_executable(proof_${proof_name} ${proof_source})
  target_link_libraries(proof_${proof_name} PRIVATE PkgConfig::GINAC qc_warnings)
  target_include_directories(proof_${proof_name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  add_test(NAME proofs.${proof_name} COMMAND proof_${proof_name})
endforeach()
