# ph15 runtime: the 1 kHz controller library, linked with the generated model.
#   ph15         static, double  (libph15.a)      ph15_shared  shared, double (libph15.so)
#   ph15f        static, float   (libph15f.a)     ph15f_shared shared, float  (libph15f.so)
cmake_minimum_required(VERSION 3.16)
project(ph15 VERSION 0.1.0 LANGUAGES C)

option(PH15_BUILD_TESTS "Build the cmocka tests" ON)
option(PH15_SANITIZE "Build with ASan + UBSan (float-divide-by-zero, float-cast-overflow)" OFF)
option(PH15_SELFCHECK "Test builds: run the ordered input diagnosis on every sample and abort if it
  disagrees with the fast predicate (on with PH15_SANITIZE; coverage sets it)" ${PH15_SANITIZE})

set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_C_FLAGS_RELEASE "-O2")  # no -ffast-math anywhere: NaN checks must survive

set(PH15_GENERATED_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../generated" CACHE PATH "generated model")
set(PH15_RUNTIME_SOURCES
  src/ph15_config.c src/ph15_info.c src/ph15_laws.c src/ph15_ndob.c
  src/ph15_reference.c src/ph15_safety.c src/ph15_step.c src/ph15_update.c)
# hand-written code: the project's strict set; generated code: the set issue #2 requires
set(PH15_STRICT -Wall -Wextra -Wpedantic -Wconversion -Wdouble-promotion -Wshadow -Werror)
set(PH15_GEN_FLAGS -Wall -Wextra -Wpedantic -Wdouble-promotion -Werror)
set_source_files_properties(${PH15_RUNTIME_SOURCES} PROPERTIES COMPILE_OPTIONS "${PH15_STRICT}")
set_source_files_properties("${PH15_GENERATED_DIR}/ph15_gen.c" "${PH15_GENERATED_DIR}/ph15_genf.c"
  PROPERTIES COMPILE_OPTIONS "${PH15_GEN_FLAGS}")

if(PH15_SELFCHECK)
  add_compile_definitions(PH15_SELFCHECK)
endif()
if(PH15_SANITIZE)
  set(PH15_SAN -fsanitize=address,undefined,float-divide-by-zero,float-cast-overflow
               -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_compile_options(${PH15_SAN})
  add_link_options(${PH15_SAN})
endif()

find_library(PH15_LIBM m)

function(ph15_add_library name kind model_src)
  add_library(${name} ${kind} ${PH15_RUNTIME_SOURCES} ${model_src})
  target_include_directories(${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<BUILD_INTERFACE:${PH15_GENERATED_DIR}>
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  if(PH15_LIBM)
    target_link_libraries(${name} PUBLIC ${PH15_LIBM})
  endif()
  set_target_properties(${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()

ph15_add_library(ph15 STATIC "${PH15_GENERATED_DIR}/ph15_gen.c")
ph15_add_library(ph15_shared SHARED "${PH15_GENERATED_DIR}/ph15_gen.c")
set_target_properties(ph15_shared PROPERTIES OUTPUT_NAME ph15)
ph15_add_library(ph15f STATIC "${PH15_GENERATED_DIR}/ph15_genf.c")
ph15_add_library(ph15f_shared SHARED "${PH15_GENERATED_DIR}/ph15_genf.c")
set_target_properties(ph15f_shared PROPERTIES OUTPUT_NAME ph15f)
foreach(t ph15f ph15f_shared)
  target_compile_definitions(${t} PUBLIC PH15_USE_FLOAT)
endforeach()

if(PH15_BUILD_TESTS)
  enable_testing()
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(CMOCKA REQUIRED IMPORTED_TARGET cmocka)
  file(GLOB PH15_TEST_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.c")
  foreach(src ${PH15_TEST_SOURCES})
    get_filename_component(tname ${src} NAME_WE)
    foreach(variant ph15 ph15f)
      set(exe ${tname}_${variant})
      add_executable(${exe} ${src})
      target_compile_options(${exe} PRIVATE ${PH15_STRICT} -Wno-conversion)
      target_include_directories(${exe} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
      target_link_libraries(${exe} PRIVATE ${variant} PkgConfig::CMOCKA)
      add_test(NAME ${exe} COMMAND ${exe})
    endforeach()
  endforeach()

  # reliability.md (b) row 21: a writer thread publishing parameter sets against the stepping
  # RT loop (tests/stress_update.c), natively in both precisions and under ThreadSanitizer
  # (clang, every runtime source instrumented; tests/run_tsan_stress.sh skips with a message,
  # exit 77, when clang or its TSan runtime is missing)
  find_package(Threads REQUIRED)
  foreach(variant ph15 ph15f)
    add_executable(stress_update_${variant} tests/stress_update.c)
    target_compile_options(stress_update_${variant} PRIVATE ${PH15_STRICT})
    target_link_libraries(stress_update_${variant} PRIVATE ${variant} Threads::Threads)
    add_test(NAME stress_update_${variant} COMMAND stress_update_${variant})
  endforeach()
  find_program(PH15_CLANG NAMES clang clang-18 clang-17 clang-16 clang-15 clang-14)
  if(NOT PH15_CLANG)
    set(PH15_CLANG "")
  endif()
  add_test(NAME stress_update_tsan
    COMMAND sh "${CMAKE_CURRENT_SOURCE_DIR}/tests/run_tsan_stress.sh" "${PH15_CLANG}"
            "${CMAKE_CURRENT_SOURCE_DIR}" "${PH15_GENERATED_DIR}"
            "${CMAKE_CURRENT_BINARY_DIR}/tsan")
  set_tests_properties(stress_update_tsan PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
endif()

# The README's servo-loop example: built and run as a test so the README cannot rot.
add_executable(example_servo_loop examples/servo_loop.c)
target_compile_options(example_servo_loop PRIVATE ${PH15_STRICT})
target_link_libraries(example_servo_loop PRIVATE ph15)
if(PH15_BUILD_TESTS)
  add_test(NAME example_servo_loop COMMAND example_servo_loop)
  # the loop ran to its end with every step OK (not only "it did not crash"): the last
  # status and no fault, as the example prints them
  set_tests_properties(example_servo_loop PROPERTIES
    PASS_REGULAR_EXPRESSION "status PH15_OK, fault none")
  # the same example compiled for float and linked to the double library: a clean refusal
  # by ph15_abi_compatible(), not a crash on wrongly sized structs
  add_executable(example_servo_loop_abi_mismatch examples/servo_loop.c)
  target_compile_options(example_servo_loop_abi_mismatch PRIVATE ${PH15_STRICT})
  target_compile_definitions(example_servo_loop_abi_mismatch PRIVATE PH15_USE_FLOAT)
  target_link_libraries(example_servo_loop_abi_mismatch PRIVATE ph15)
  add_test(NAME example_servo_loop_abi_mismatch COMMAND example_servo_loop_abi_mismatch)
  set_tests_properties(example_servo_loop_abi_mismatch PROPERTIES
    PASS_REGULAR_EXPRESSION "ph15 library mismatch: [0-9.]+ \\(double\\)")
endif()

# ---------------------------------------------------------------------------------------
# Install and export (issue #6). `cmake --install <build> --prefix <dir>` gives
#   include/ph15/ph15.h + the generated headers it needs (ph15_gen_params.h, found next to
#     ph15.h through its quoted #include) and the model's own headers ph15_gen.h (double,
#     in libph15*) and ph15_genf.h (float, in libph15f*): consumers use -I<prefix>/include
#     and `#include "ph15/ph15.h"`;
#   lib/libph15.a, libph15.so (double), libph15f.a, libph15f.so (float; PH15_USE_FLOAT);
#   lib/cmake/ph15/: find_package(ph15) -> ph15::ph15, ph15::ph15f (static),
#     ph15::ph15_shared, ph15::ph15f_shared; PH15_USE_FLOAT travels with the float targets;
#   lib/pkgconfig/ph15.pc, ph15f.pc (relocatable: paths relative to ${pcfiledir}).
# C only: nothing here (or in the build) needs Python or the CAS; generated/ is committed.
# Off when the runtime is a subdirectory of another project (sim/, adapters/).
# ---------------------------------------------------------------------------------------
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(PH15_INSTALL_DEFAULT ON)
else()
  set(PH15_INSTALL_DEFAULT OFF)
endif()
option(PH15_INSTALL "Generate the install rules and the CMake/pkg-config packages"
       ${PH15_INSTALL_DEFAULT})

if(PH15_INSTALL)
  include(GNUInstallDirs)
  include(CMakePackageConfigHelpers)
  set(PH15_CMAKE_DIR "${CMAKE_INSTALL_LIBDIR}/cmake/ph15")

  # soname = the ABI version of ph15.h (bumped on every struct-layout or enum change)
  file(STRINGS "${CMAKE_CURRENT_SOURCE_DIR}/include/ph15/ph15.h" PH15_ABI_LINE
       REGEX "^#define PH15_ABI_VERSION [0-9]+u?$")
  string(REGEX REPLACE "^#define PH15_ABI_VERSION ([0-9]+)u?$" "\\1" PH15_ABI "${PH15_ABI_LINE}")
  if(NOT PH15_ABI MATCHES "^[0-9]+$")
    message(FATAL_ERROR "cannot read PH15_ABI_VERSION from ph15.h")
  endif()
  set_target_properties(ph15_shared ph15f_shared PROPERTIES
    VERSION ${PROJECT_VERSION} SOVERSION ${PH15_ABI})

  # libm by name in the exported interface (the build tree keeps the found absolute path)
  if(PH15_LIBM)
    foreach(t ph15 ph15_shared ph15f ph15f_shared)
      set_property(TARGET ${t} PROPERTY INTERFACE_LINK_LIBRARIES
        "$<BUILD_INTERFACE:${PH15_LIBM}>" "$<INSTALL_INTERFACE:m>")
    endforeach()
    set(PH15_PC_LIBS_PRIVATE "-lm")
  else()
    set(PH15_PC_LIBS_PRIVATE "")
  endif()

  install(TARGETS ph15 ph15_shared ph15f ph15f_shared
    EXPORT ph15Targets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
    INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(FILES
    "${CMAKE_CURRENT_SOURCE_DIR}/include/ph15/ph15.h"
    "${CMAKE_CURRENT_SOURCE_DIR}/include/ph15/ph15_update.h"
    "${PH15_GENERATED_DIR}/ph15_gen_params.h"
    "${PH15_GENERATED_DIR}/ph15_gen.h"
    "${PH15_GENERATED_DIR}/ph15_genf.h"
    DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/ph15)
  install(FILES "${CMAKE_CURRENT_SOURCE_DIR}/../LICENSE" DESTINATION ${CMAKE_INSTALL_DOCDIR})

  install(EXPORT ph15Targets NAMESPACE ph15:: DESTINATION ${PH15_CMAKE_DIR})
  configure_package_config_file(cmake/ph15Config.cmake.in
    "${CMAKE_CURRENT_BINARY_DIR}/ph15Config.cmake" INSTALL_DESTINATION ${PH15_CMAKE_DIR})
  # 0.x: a minor release may change the ABI, so only the same MAJOR.MINOR is compatible
  write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/ph15ConfigVersion.cmake"
    VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
  install(FILES "${CMAKE_CURRENT_BINARY_DIR}/ph15Config.cmake"
                "${CMAKE_CURRENT_BINARY_DIR}/ph15ConfigVersion.cmake"
          DESTINATION ${PH15_CMAKE_DIR})

  # pkg-config: prefix relative to the .pc file, so the installed tree may be moved
  if(IS_ABSOLUTE "${CMAKE_INSTALL_LIBDIR}" OR IS_ABSOLUTE "${CMAKE_INSTALL_INCLUDEDIR}")
    message(FATAL_ERROR "ph15: CMAKE_INSTALL_LIBDIR and CMAKE_INSTALL_INCLUDEDIR must be "
                        "relative to the prefix (the .pc files are relocatable)")
  endif()
  file(RELATIVE_PATH PH15_PC_UP "/r/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/r")
  foreach(pc ph15 ph15f)
    configure_file(cmake/${pc}.pc.in "${CMAKE_CURRENT_BINARY_DIR}/${pc}.pc" @ONLY)
    install(FILES "${CMAKE_CURRENT_BINARY_DIR}/${pc}.pc"
            DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
  endforeach()
endif()
