cmake_minimum_required(VERSION 3.18)
project(gapps CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS ON)  # __int128 for exact Rex values
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
add_compile_options(-Wall -Wextra -Werror)

option(GAPPS_SANITIZE "build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(GAPPS_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
# The libFuzzer target fuzz/fuzz_compile.cpp (clang only: CC=clang CXX=clang++);
# everything is instrumented for coverage and built with ASan and UBSan.
option(GAPPS_FUZZ "build the libFuzzer target fuzz_compile (needs clang)" OFF)
if(GAPPS_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(fmt REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(GTest REQUIRED)

# The compiler as a library: the driver, the tests and the co-simulation harness link it.
file(GLOB GAPPS_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/compiler/*.cpp)
add_library(gapps_core STATIC ${GAPPS_CORE_SOURCES})
target_include_directories(gapps_core PUBLIC ${CMAKE_SOURCE_DIR}/compiler)
target_link_libraries(gapps_core PUBLIC fmt::fmt nlohmann_json::nlohmann_json)
# Z3 (Debian libz3-dev) decides `gapps check` and `-O`; only smt/check/optimize use its headers.
find_library(Z3_LIB z3 REQUIRED)
find_path(Z3_INCLUDE_DIR z3++.h REQUIRED)
target_include_directories(gapps_core PRIVATE ${Z3_INCLUDE_DIR})
target_link_libraries(gapps_core PRIVATE ${Z3_LIB})

file(GLOB GAPPS_DRIVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/compiler/driver/*.cpp)
add_executable(gapps ${GAPPS_DRIVER_SOURCES})
target_link_libraries(gapps PRIVATE gapps_core CLI11::CLI11)
target_compile_definitions(gapps PRIVATE GAPPS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

enable_testing()
file(GLOB GAPPS_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/unit/*.cpp)
add_executable(gapps_tests ${GAPPS_TEST_SOURCES})
target_link_libraries(gapps_tests PRIVATE gapps_core GTest::gtest GTest::gtest_main)
target_compile_definitions(gapps_tests PRIVATE GAPPS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
include(GoogleTest)
gtest_discover_tests(gapps_tests DISCOVERY_TIMEOUT 60)

add_test(NAME golden COMMAND ${CMAKE_SOURCE_DIR}/tests/golden/run.sh $<TARGET_FILE:gapps>)
add_test(NAME cli COMMAND ${CMAKE_SOURCE_DIR}/tests/cli/run.sh $<TARGET_FILE:gapps>)
if(GAPPS_FUZZ)
  add_executable(fuzz_compile ${CMAKE_SOURCE_DIR}/fuzz/fuzz_compile.cpp)
  target_link_libraries(fuzz_compile PRIVATE gapps_core)
  target_link_options(fuzz_compile PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(fuzz_compile PRIVATE GAPPS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  # The regressions again, through the fuzz binary itself (-runs=0: each file once).
  add_test(NAME fuzz_regressions COMMAND fuzz_compile -runs=0 ${CMAKE_SOURCE_DIR}/tests/fuzz/regressions)
endif()
