# ph15 simulator: libph15sim.so = the simulated plant + integrators + the C closed loop,
# linked with the runtime's static double library (ph15, built here from ../runtime with
# the runtime's own flags, so the C loop steps exactly the code libph15.so contains).
#   cmake -S sim -B build/sim -DCMAKE_BUILD_TYPE=Release && cmake --build build/sim
cmake_minimum_required(VERSION 3.16)
project(ph15sim VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_C_FLAGS_RELEASE "-O2")  # as the runtime: no -ffast-math, no -march (bit-identity)

# The runtime without its cmocka tests; EXCLUDE_FROM_ALL: only the target we link is built.
set(PH15_BUILD_TESTS OFF CACHE BOOL "runtime tests are built by the runtime's own build")
add_subdirectory(../runtime runtime EXCLUDE_FROM_ALL)

set(PH15SIM_STRICT -Wall -Wextra -Wpedantic -Wconversion -Wdouble-promotion -Wshadow -Werror)

add_library(ph15sim SHARED c/ph15sim.c)
target_compile_options(ph15sim PRIVATE ${PH15SIM_STRICT})
target_include_directories(ph15sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/c)
# ph15 (static, PIC) brings the runtime, the generated double model and libm.
target_link_libraries(ph15sim PRIVATE ph15)
set_target_properties(ph15sim PROPERTIES C_VISIBILITY_PRESET default)
