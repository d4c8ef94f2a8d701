# SPDX-License-Identifier: MIT
# Checks that the layers of the library point down (the developer guide's rule):
#   core -> model -> control -> sim -> loops -> invariant, reach -> analyses -> scenario -> report -> cli
# Every `#include "quadcert/FOLDER/..."` in SRC_DIR/<folder>/* must name the same folder or one of a
# lower layer. loops/ (layer 4) holds the closed-loop systems every analysis drives and their
# observables (V1, V3, condition (23)). invariant/ (layer 5) certifies invariant sets of those
# loops, for every analysis above it; reach/ (layer 5 too) computes validated flowpipes of
# closed loops (quadcert reach). The analyses are lyapunov and estimators (layer 6),
# then falsify and certify (layer 7: they run lyapunov's subsystems, never each other).
# scenario/ (the TOML readers of the scenario and of the analyses' configuration files) sits
# above the analyses it configures; report/ writes the scenario into summary.json, cli/ parses and dispatches.
# A folder of SRC_DIR that is not in this list fails the check (place it first).
#
#   cmake -DSRC_DIR=<dir> -P CheckLayers.cmake    (exit status 0: every arrow points down)
if(NOT DEFINED SRC_DIR)
  message(FATAL_ERROR "CheckLayers.cmake: pass -DSRC_DIR=<the src folder>")
endif()

set(layer_core 0)
set(layer_model 1)
set(layer_control 2)
set(layer_sim 3)
set(layer_loops 4)
set(layer_invariant 5)
set(layer_reach 5)
set(layer_lyapunov 6)
set(layer_estimators 6)
set(layer_falsify 7)
set(layer_certify 7)
set(layer_scenario 8)
set(layer_report 9)
set(layer_cli 10)

get_filename_component(SRC_DIR "${SRC_DIR}" ABSOLUTE)
file(GLOB folders LIST_DIRECTORIES true RELATIVE ${SRC_DIR} ${SRC_DIR}/*)
set(violations "")
set(checked 0)
foreach(folder IN LISTS folders)
  if(NOT IS_DIRECTORY ${SRC_DIR}/${folder})
    continue()
  endif()
  if(NOT DEFINED layer_${folder})
    string(APPEND violations "  src/${folder}/: a folder with no layer (add it to cmake/CheckLayers.cmake)\n")
    continue()
  endif()
  file(GLOB_RECURSE sources ${SRC_DIR}/${folder}/*.h ${SRC_DIR}/${folder}/*.cc)
  foreach(source IN LISTS sources)
    file(STRINGS ${source} includes REGEX "^[ \t]*#[ \t]*include[ \t]*\"quadcert/[A-Za-z0-9_]+/")
    file(RELATIVE_PATH rel ${SRC_DIR} ${source})
    foreach(line IN LISTS includes)
      string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]*\"quadcert/([A-Za-z0-9_]+)/.*$" "\\1" target "${line}")
      math(EXPR checked "${checked} + 1")
      if(target STREQUAL folder)
        continue()
      endif()
      if(NOT DEFINED layer_${target})
        string(APPEND violations "  src/${rel}: includes \"quadcert/${target}/...\", not a folder of the library\n")
      elseif(NOT layer_${target} LESS layer_${folder})
        string(APPEND violations
               "  src/${rel}: ${folder} (layer ${layer_${folder}}) includes ${target} (layer ${layer_${target}})\n")
      endif()
    endforeach()
  endforeach()
endforeach()

if(NOT violations STREQUAL "")
  message(FATAL_ERROR "Includes that do not point down a layer:\n${violations}")
endif()
message(STATUS "layers point down: ${checked} includes checked")
