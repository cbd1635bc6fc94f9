# A project OUTSIDE the ph15 source tree that uses an installed ph15 (packaging/tests
# copies this directory elsewhere and points CMAKE_PREFIX_PATH at the installed prefix):
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<prefix> [-DPH15_TARGET=ph15f]
cmake_minimum_required(VERSION 3.16)
project(ph15_consumer LANGUAGES C)

set(PH15_TARGET ph15 CACHE STRING "ph15 target to link: ph15, ph15f, ph15_shared, ph15f_shared")
set(PH15_MIN_VERSION 0.1 CACHE STRING "version asked of find_package(ph15)")
find_package(ph15 ${PH15_MIN_VERSION} REQUIRED)
message(STATUS "ph15 ${ph15_VERSION} from ${ph15_DIR}")

add_executable(ph15_consumer ph15_consumer.c)
set_target_properties(ph15_consumer PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
                                               C_EXTENSIONS OFF)
target_compile_options(ph15_consumer PRIVATE
  -Wall -Wextra -Wpedantic -Wconversion -Wdouble-promotion -Werror)
target_link_libraries(ph15_consumer PRIVATE ph15::${PH15_TARGET})
