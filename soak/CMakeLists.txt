# ph15 soak: soak/soak.c (the 10^7-step closed-loop soak, reliability.md (b) row 20) linked
# with the runtime's static double library (ph15, built here from ../runtime with the
# runtime's own flags, as sim/CMakeLists.txt does) and the simulated plant compiled in
# (../sim/c/ph15sim.c), plus the heap-call counter alloc_count.c through --wrap.
#   cmake -S soak -B build/soak -DCMAKE_BUILD_TYPE=Release && cmake --build build/soak
cmake_minimum_required(VERSION 3.16)
project(ph15soak VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_C_FLAGS_RELEASE "-O2")  # as the runtime: no -ffast-math, no -march (bit-identity)

set(PH15_BUILD_TESTS OFF CACHE BOOL "runtime tests are built by the runtime's own build")
add_subdirectory(../runtime runtime EXCLUDE_FROM_ALL)

set(SOAK_STRICT -Wall -Wextra -Wpedantic -Wdouble-promotion -Wshadow -Werror)
add_executable(soak soak.c alloc_count.c ../sim/c/ph15sim.c)
target_compile_options(soak PRIVATE ${SOAK_STRICT})
target_include_directories(soak PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ../sim/c ../runtime/src)
# Threads: the --param-writer thread (row 21, concurrent parameter update)
find_package(Threads REQUIRED)
target_link_libraries(soak PRIVATE ph15 Threads::Threads)
# every heap call of an object linked into the executable goes through alloc_count.c
target_link_options(soak PRIVATE
  "LINKER:--wrap=malloc,--wrap=calloc,--wrap=realloc,--wrap=free"
  "LINKER:--wrap=aligned_alloc,--wrap=posix_memalign")
