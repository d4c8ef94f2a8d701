# SPDX-License-Identifier: MIT
# A program outside quadcert that links the INSTALLED package:
#   cmake -S examples/consumer -B build-consumer -DCMAKE_PREFIX_PATH=<prefix of cmake --install>
cmake_minimum_required(VERSION 3.25)
project(quadcert_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(quadcert 0.2 REQUIRED CONFIG)
message(STATUS "quadcert ${quadcert_VERSION} from ${quadcert_DIR}, data in ${quadcert_DATA_DIR}")

add_executable(check_gains check_gains.cc)
target_link_libraries(check_gains PRIVATE quadcert::quadcert)
target_compile_options(check_gains PRIVATE -Wall -Wextra -Werror)
# A user's own attitude controller (linear_adrc.h) in simulate, falsify and gain-region's
# performance condition, through the library's extension point (quadcert/control/user_attitude.h).
add_executable(ladrc_circle ladrc_circle.cc)
target_link_libraries(ladrc_circle PRIVATE quadcert::quadcert)
target_compile_options(ladrc_circle PRIVATE -Wall -Wextra -Werror)
install(TARGETS check_gains ladrc_circle RUNTIME DESTINATION bin)
