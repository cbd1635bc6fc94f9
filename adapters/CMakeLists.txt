# ph15 adapters: thin host integrations of the runtime (unit and convention conversion
# lives here, not in the core). Built and tested in CI without any proprietary SDK:
#   openhaptics/  HD servo callback; tested against fake/HD/hd.h (a recording fake)
#   simulink/     pure POD entry points for C Caller / C Function blocks
#   ros2/         an ament package (not built here); its ROS-free core is tested by
#                 adapters/tests/test_adapters.py with g++
#   cmake -S adapters -B build/adapters -DCMAKE_BUILD_TYPE=Release && cmake --build build/adapters
#   (cd build/adapters && ctest --output-on-failure)
# -DPH15_OPENHAPTICS_SDK=ON additionally builds the adapter against the real SDK (HD_ROOT).
cmake_minimum_required(VERSION 3.16)
project(ph15_adapters VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_C_FLAGS_RELEASE "-O2")  # as the runtime: no -ffast-math

option(PH15_ADAPTERS_TESTS "Build the adapters' cmocka tests" ON)
option(PH15_OPENHAPTICS_SDK "Also build the OpenHaptics adapter against the real SDK" OFF)

# The runtime (ph15, ph15f) from ../runtime with its own flags, without its tests.
set(PH15_BUILD_TESTS OFF CACHE BOOL "runtime tests are built by the runtime's own build")
add_subdirectory(../runtime runtime EXCLUDE_FROM_ALL)

set(PH15AD_STRICT -Wall -Wextra -Wpedantic -Wconversion -Wdouble-promotion -Wshadow -Werror)
set(OH_DIR ${CMAKE_CURRENT_SOURCE_DIR}/openhaptics)
set(SL_DIR ${CMAKE_CURRENT_SOURCE_DIR}/simulink)

# the recording fake of the HD API (test double; independent of the real type)
add_library(hd_fake STATIC ${OH_DIR}/fake/hd_fake.c)
target_include_directories(hd_fake PUBLIC ${OH_DIR}/fake)
target_compile_options(hd_fake PRIVATE ${PH15AD_STRICT})

if(PH15_ADAPTERS_TESTS)
  enable_testing()
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(CMOCKA REQUIRED IMPORTED_TARGET cmocka)
endif()

foreach(variant ph15 ph15f)
  # OpenHaptics adapter, against the fake
  add_library(${variant}_openhaptics_fake STATIC ${OH_DIR}/ph15_openhaptics.c)
  target_include_directories(${variant}_openhaptics_fake PUBLIC ${OH_DIR})
  target_compile_options(${variant}_openhaptics_fake PRIVATE ${PH15AD_STRICT})
  target_link_libraries(${variant}_openhaptics_fake PUBLIC ${variant} hd_fake)

  # Simulink wrappers
  add_library(${variant}_simulink STATIC ${SL_DIR}/ph15_sl.c)
  target_include_directories(${variant}_simulink PUBLIC ${SL_DIR})
  target_compile_options(${variant}_simulink PRIVATE ${PH15AD_STRICT})
  target_link_libraries(${variant}_simulink PUBLIC ${variant})

  if(PH15_ADAPTERS_TESTS)
    foreach(t openhaptics simulink)
      if(t STREQUAL "openhaptics")
        set(src ${OH_DIR}/tests/test_openhaptics.c)
        set(lib ${variant}_openhaptics_fake)
      else()
        set(src ${SL_DIR}/tests/test_simulink.c)
        set(lib ${variant}_simulink)
      endif()
      add_executable(test_${t}_${variant} ${src})
      # tests: the strict set except -Wconversion (as runtime/tests)
      target_compile_options(test_${t}_${variant} PRIVATE ${PH15AD_STRICT} -Wno-conversion)
      target_link_libraries(test_${t}_${variant} PRIVATE ${lib} PkgConfig::CMOCKA)
      add_test(NAME test_${t}_${variant} COMMAND test_${t}_${variant})
    endforeach()
  endif()
endforeach()

if(PH15_ADAPTERS_TESTS)
  # a float-compiled wrapper linked against the double runtime: ph15_sl_init refuses
  add_executable(test_simulink_abi_mismatch ${SL_DIR}/tests/test_simulink_abi.c
                 ${SL_DIR}/ph15_sl.c)
  target_include_directories(test_simulink_abi_mismatch PRIVATE ${SL_DIR})
  target_compile_definitions(test_simulink_abi_mismatch PRIVATE PH15_USE_FLOAT)
  target_compile_options(test_simulink_abi_mismatch PRIVATE ${PH15AD_STRICT} -Wno-conversion)
  target_link_libraries(test_simulink_abi_mismatch PRIVATE ph15 PkgConfig::CMOCKA)
  add_test(NAME test_simulink_abi_mismatch COMMAND test_simulink_abi_mismatch)
endif()

if(PH15_OPENHAPTICS_SDK)
  set(HD_ROOT "" CACHE PATH "OpenHaptics installation (include/HD/hd.h, lib/libHD)")
  find_path(HD_INCLUDE_DIR HD/hd.h HINTS ${HD_ROOT} ENV OH_SDK_BASE PATH_SUFFIXES include)
  find_library(HD_LIBRARY NAMES HD hd HINTS ${HD_ROOT} ENV OH_SDK_BASE PATH_SUFFIXES lib lib/x64)
  if(NOT HD_INCLUDE_DIR OR NOT HD_LIBRARY)
    message(FATAL_ERROR "PH15_OPENHAPTICS_SDK: HD/hd.h or libHD not found (set HD_ROOT)")
  endif()
  add_library(ph15_openhaptics STATIC ${OH_DIR}/ph15_openhaptics.c)
  target_include_directories(ph15_openhaptics PUBLIC ${OH_DIR} ${HD_INCLUDE_DIR})
  target_compile_options(ph15_openhaptics PRIVATE ${PH15AD_STRICT})
  target_link_libraries(ph15_openhaptics PUBLIC ph15 ${HD_LIBRARY})
endif()
