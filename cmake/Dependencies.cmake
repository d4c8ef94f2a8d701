# SPDX-License-Identifier: MIT
# Every dependency is a Debian 12 package; a missing one stops the build with
# the name of the package that provides it.
include_guard(GLOBAL)
find_package(PkgConfig QUIET)

macro(qc_require_package found debian_package what)
  if(NOT ${found})
    message(FATAL_ERROR
      "quadcert needs ${what}. Install it with:  apt-get install ${debian_package}")
  endif()
endmacro()

find_package(Eigen3 3.3 QUIET NO_MODULE)
qc_require_package(Eigen3_FOUND libeigen3-dev "Eigen 3.4")

find_package(Boost 1.74 QUIET)
qc_require_package(Boost_FOUND libboost-dev "Boost (Odeint, Interval)")

find_package(nlohmann_json 3 QUIET)
qc_require_package(nlohmann_json_FOUND nlohmann-json3-dev "nlohmann-json")

find_package(tomlplusplus 3 QUIET)
qc_require_package(tomlplusplus_FOUND libtomlplusplus-dev "toml++")

find_package(CLI11 QUIET)
qc_require_package(CLI11_FOUND libcli11-dev "CLI11")

find_package(NLopt QUIET)
qc_require_package(NLopt_FOUND libnlopt-cxx-dev "NLopt (C++ API)")

if(PkgConfig_FOUND)
  pkg_check_modules(IPOPT QUIET IMPORTED_TARGET ipopt)
  pkg_check_modules(GINAC QUIET IMPORTED_TARGET ginac)
endif()
qc_require_package(IPOPT_FOUND coinor-libipopt-dev "Ipopt")
# Ipopt's pkg-config file names libraries that coinor-libipopt-dev does not depend on (the
# development symlinks liblapack.so and libblas.so): check that each one can be linked, so that
# a missing package stops CMake with its name instead of failing the link.
set(QC_IPOPT_LINK_PACKAGES "lapack=liblapack-dev" "blas=libblas-dev" "dmumps_seq=libmumps-seq-dev"
                           "gfortran=libgfortran-12-dev" "quadmath=libquadmath0")
foreach(lib IN LISTS IPOPT_LIBRARIES)
  find_library(QC_IPOPT_LIB_${lib} NAMES ${lib} HINTS ${IPOPT_LIBRARY_DIRS})
  if(NOT QC_IPOPT_LIB_${lib})
    set(pkg "the package that provides lib${lib}.so")
    foreach(entry IN LISTS QC_IPOPT_LINK_PACKAGES)
      string(REPLACE "=" ";" pair "${entry}")
      list(GET pair 0 name)
      list(GET pair 1 debian)
      if(name STREQUAL lib)
        set(pkg ${debian})
      endif()
    endforeach()
    message(FATAL_ERROR "quadcert needs lib${lib}.so, which Ipopt links against. Install it "
                        "with:  apt-get install ${pkg}")
  endif()
endforeach()
qc_require_package(GINAC_FOUND libginac-dev "GiNaC")

# MPFI (interval arithmetic over MPFR, core/mpfi_interval.h) ships no pkg-config file: find
# its header and the three libraries directly. libmpfi-dev pulls in libmpfr-dev and libgmp-dev.
find_path(MPFI_INCLUDE_DIR mpfi.h)
find_path(MPFR_INCLUDE_DIR mpfr.h)
find_library(MPFI_LIBRARY mpfi)
find_library(MPFR_LIBRARY mpfr)
find_library(GMP_LIBRARY gmp)
foreach(mpfi_part MPFI_INCLUDE_DIR MPFR_INCLUDE_DIR MPFI_LIBRARY MPFR_LIBRARY GMP_LIBRARY)
  if(${mpfi_part})
    set(${mpfi_part}_OK TRUE)
  else()
    set(${mpfi_part}_OK FALSE)
  endif()
  qc_require_package(${mpfi_part}_OK libmpfi-dev "MPFI, MPFR and GMP (${mpfi_part} not found)")
endforeach()
if(NOT TARGET qc::mpfi)
  add_library(qc::mpfi INTERFACE IMPORTED)
  target_include_directories(qc::mpfi INTERFACE ${MPFI_INCLUDE_DIR} ${MPFR_INCLUDE_DIR})
  target_link_libraries(qc::mpfi INTERFACE ${MPFI_LIBRARY} ${MPFR_LIBRARY} ${GMP_LIBRARY})
endif()

# MPI is optional (gain-region across processes, certify/mpi_exchange.h): compiled in only when
# found. Only MPI's C API is used, so the deprecated C++ bindings are skipped.
set(QC_HAVE_MPI FALSE)
if(QUADCERT_WITH_MPI)
  set(MPI_CXX_SKIP_MPICXX ON)
  find_package(MPI QUIET COMPONENTS CXX)
  if(MPI_CXX_FOUND)
    set(QC_HAVE_MPI TRUE)
    message(STATUS "quadcert: MPI found (${MPIEXEC_EXECUTABLE}): gain-region runs under mpirun")
  else()
    message(STATUS "quadcert: MPI not found (apt-get install libopenmpi-dev openmpi-bin): "
                   "gain-region runs in one process only")
  endif()
endif()

if(QUADCERT_BUILD_TESTS)
  find_package(GTest QUIET)
  qc_require_package(GTest_FOUND "libgtest-dev libgmock-dev" "GoogleTest")
endif()
if(QUADCERT_BUILD_BENCHMARKS)
  find_package(benchmark QUIET)
  qc_require_package(benchmark_FOUND libbenchmark-dev "Google Benchmark")
endif()

find_program(GNUPLOT_EXECUTABLE gnuplot)
if(NOT GNUPLOT_EXECUTABLE)
  message(WARNING "gnuplot not found (apt-get install gnuplot-nox): quadcert will write "
                  "CSV and JSON but report that PNG plots could not be rendered.")
endif()
