# SPDX-License-Identifier: MIT
# The Python module quadcert: the package python/quadcert/ (pure Python) and the extension
# _quadcert (module.cc, pybind11), laid out in <build>/python/quadcert/ so that
# PYTHONPATH=<build>/python imports it from the build tree, and installed into
# PREFIX/lib/python3.X/dist-packages/quadcert (on Debian's sys.path for PREFIX = /usr/local).
# Debian's python3 (/usr/bin/python3) is preferred to another python3 first in PATH (pyenv):
# pybind11-dev, python3-numpy and python3-pytest are installed for it.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 3.9 QUIET COMPONENTS Interpreter Development.Module NumPy)
qc_require_package(Python3_FOUND "python3-dev python3-numpy"
                   "Python 3 with its headers and NumPy (or configure with -DQUADCERT_PYTHON=OFF)")
find_package(pybind11 2.6 QUIET CONFIG)
qc_require_package(pybind11_FOUND pybind11-dev "pybind11 (or configure with -DQUADCERT_PYTHON=OFF)")

set(QC_PYTHON_BUILD_DIR ${PROJECT_BINARY_DIR}/python)
pybind11_add_module(quadcert_python MODULE module.cc)
set_target_properties(quadcert_python PROPERTIES OUTPUT_NAME _quadcert
                      LIBRARY_OUTPUT_DIRECTORY ${QC_PYTHON_BUILD_DIR}/quadcert)
target_link_libraries(quadcert_python PRIVATE quadcert_lib qc_warnings)
file(MAKE_DIRECTORY ${QC_PYTHON_BUILD_DIR}/quadcert)
file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/quadcert/__init__.py
     ${QC_PYTHON_BUILD_DIR}/quadcert/__init__.py SYMBOLIC)

set(QUADCERT_PYTHON_INSTALL_DIR
    "${CMAKE_INSTALL_LIBDIR}/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages"
    CACHE STRING "Where the Python package quadcert is installed (relative: to the prefix)")
install(TARGETS quadcert_python LIBRARY DESTINATION ${QUADCERT_PYTHON_INSTALL_DIR}/quadcert)
install(FILES quadcert/__init__.py DESTINATION ${QUADCERT_PYTHON_INSTALL_DIR}/quadcert)

if(QUADCERT_BUILD_TESTS)
  # pytest (python3-pytest): the module's results against the program's files from the same run
  # (python/tests/test_quadcert.py), with PYTHONPATH on the build tree.
  add_test(NAME python.pytest
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  # The example script (examples/python/check_and_plot.py): a check and a matplotlib figure.
  add_test(NAME python.example_check_and_plot
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/check_and_plot.py
                   --out ${PROJECT_BINARY_DIR}/python-example)
  # The paper's ADRC in plain Python (examples/python/python_controller.py): its trajectory
  # equals the built-in one to the last bit (exit 1 otherwise), and its cost per sample.
  add_test(NAME python.example_python_controller
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/python_controller.py
                   --repeat 1)
  set_tests_properties(python.pytest python.example_check_and_plot
                       python.example_python_controller PROPERTIES
    LABELS python TIMEOUT 600
    ENVIRONMENT "PYTHONPATH=${QC_PYTHON_BUILD_DIR};QUADCERT_BINARY=$<TARGET_FILE:quadcert>;MPLBACKEND=Agg;PYTHONDONTWRITEBYTECODE=1")
  set_tests_properties(python.example_check_and_plot PROPERTIES
                       PASS_REGULAR_EXPRESSION "wrote .*roll_rate\\.png")
endif()
