# SPDX-License-Identifier: MIT
# The installed package (`cmake --install build --prefix PREFIX`):
#   PREFIX/bin/quadcert                      the program
#   PREFIX/lib/libquadcert.a                 the library, target quadcert::quadcert
#   PREFIX/include/quadcert/<folder>/*.h     its headers (src/ less cli/)
#   PREFIX/lib/cmake/quadcert/               quadcertConfig.cmake, its version file, the targets
#   PREFIX/share/quadcert/                   the data folder read at run time (core/data_dir.h):
#     scenarios/                  scenarios/*.toml and scenarios/reach/*.toml
#     configs/gain-region/        the example gain-region configurations (reports/gain-region/configs)
#     configs/estimator-bench/    estimator-bench's default configuration
#     falsify-problems/           example falsify problem files (fuzz/seeds/falsify_problem)
# The gain-region presets are compiled into the library (scenario/gain_region_toml.cc).
# The build tree has the same data folder, <build>/share/quadcert, made of symbolic links to the
# source folders, so that the program, the tests and the Python module find it the same way.
include_guard(GLOBAL)
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(QC_DATA_SUBDIR ${CMAKE_INSTALL_DATADIR}/quadcert)
set(QC_DATA_FOLDERS
    "scenarios=${PROJECT_SOURCE_DIR}/scenarios"
    "configs/gain-region=${PROJECT_SOURCE_DIR}/reports/gain-region/configs"
    "falsify-problems=${PROJECT_SOURCE_DIR}/fuzz/seeds/falsify_problem")
set(QC_BUILD_DATA_DIR ${PROJECT_BINARY_DIR}/share/quadcert)
file(MAKE_DIRECTORY ${QC_BUILD_DATA_DIR}/configs/estimator-bench)
foreach(entry IN LISTS QC_DATA_FOLDERS)
  string(REPLACE "=" ";" pair "${entry}")
  list(GET pair 0 name)
  list(GET pair 1 source)
  file(CREATE_LINK ${source} ${QC_BUILD_DATA_DIR}/${name} SYMBOLIC)
  install(DIRECTORY ${source}/ DESTINATION ${QC_DATA_SUBDIR}/${name}
          FILES_MATCHING PATTERN "*.toml" PATTERN "*.md")
endforeach()
set(QC_ESTIMATOR_BENCH_CONFIG ${PROJECT_SOURCE_DIR}/reports/estimator-bench/default-config.toml)
file(CREATE_LINK ${QC_ESTIMATOR_BENCH_CONFIG}
     ${QC_BUILD_DATA_DIR}/configs/estimator-bench/default-config.toml SYMBOLIC)
install(FILES ${QC_ESTIMATOR_BENCH_CONFIG} DESTINATION ${QC_DATA_SUBDIR}/configs/estimator-bench)

# The include folder is the target's $<INSTALL_INTERFACE:include> (CMakeLists.txt).
install(TARGETS quadcert_lib EXPORT quadcertTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS quadcert RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/src/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/quadcert
        FILES_MATCHING PATTERN "*.h" PATTERN "cli" EXCLUDE)

set(QC_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/quadcert)
install(EXPORT quadcertTargets NAMESPACE quadcert:: DESTINATION ${QC_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/quadcertConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/quadcertConfig.cmake
                              INSTALL_DESTINATION ${QC_CMAKE_DIR}
                              PATH_VARS QC_DATA_SUBDIR)
# 0.x: a minor version may change the API, so only the same minor version is compatible.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/quadcertConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/quadcertConfig.cmake
              ${PROJECT_BINARY_DIR}/quadcertConfigVersion.cmake
        DESTINATION ${QC_CMAKE_DIR})
