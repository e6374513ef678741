cmake_minimum_required(VERSION 3.18)
# VERSION is what `gapps --version` prints and every generated file records.
project(gapps VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS ON)  # __int128 for exact Rex values
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

# Warnings are set per target (gapps_target_warnings); -Werror is an option so
# that a newer compiler's new warning does not stop a user's build. `make build`
# and `make test` turn it on.
option(GAPPS_WERROR "treat compiler warnings as errors" OFF)
function(gapps_target_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra $<$<BOOL:${GAPPS_WERROR}>:-Werror>)
endfunction()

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
# Every library is linked into the co-simulation harness, a shared library.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
# The programs (gapps, gapps-gen, the tests, the benchmark) at the top of the build tree.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

find_package(fmt REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
# Abseil's flat hash maps: the reduction's caches and memo hold millions of entries;
# std::unordered_map's node per entry was a malloc each and a cache miss per lookup.
find_package(absl REQUIRED)
# Z3 (Debian libz3-dev) decides `gapps check` and `-O`: compiler/analysis alone links it.
find_library(Z3_LIB z3 REQUIRED)
find_path(Z3_INCLUDE_DIR z3++.h REQUIRED)
# jemalloc (Debian libjemalloc-dev) for the tool and the benchmark, with transparent
# huge pages (compiler/driver/jemalloc_conf.cpp says why). Not in the sanitizer
# builds, whose runtimes bring their own allocator.
if(NOT GAPPS_SANITIZE AND NOT GAPPS_FUZZ)
  find_library(JEMALLOC_LIB jemalloc REQUIRED)
endif()

# The compiler, a library per phase (compiler/CMakeLists.txt lists them in
# pipeline order), then the co-simulation library and harness (sim/).
add_subdirectory(compiler)
add_subdirectory(sim)
add_subdirectory(compiler/driver)

# The program generator (tests/gen): the property test, `gapps-gen` and the reduction benchmark.
add_library(gapps_gen STATIC tests/gen/gen.cpp tests/gen/gen_factor.cpp)
gapps_target_warnings(gapps_gen)
target_include_directories(gapps_gen PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/tests/gen)
target_link_libraries(gapps_gen PUBLIC gapps_support)
add_executable(gapps-gen tests/gen/gapps_gen_main.cpp)
gapps_target_warnings(gapps-gen)
target_link_libraries(gapps-gen PRIVATE gapps_gen gapps_support CLI11::CLI11)
add_executable(gapps_reduce_bench bench/reduce_bench.cpp compiler/driver/jemalloc_conf.cpp)
gapps_target_warnings(gapps_reduce_bench)
target_link_libraries(gapps_reduce_bench PRIVATE gapps_pipeline)
if(NOT GAPPS_SANITIZE AND NOT GAPPS_FUZZ)
  target_link_libraries(gapps_reduce_bench PRIVATE ${JEMALLOC_LIB})
endif()

# `cmake --install build --prefix P`: the tool and what `gapps cosim`, `testbench`
# and `synth` read at run time, in the layout sim/data_dir.h looks for beside the
# executable (P/bin/gapps -> P/lib, P/share/gapps). The harness library holds the
# compiler statically, so it and gapps are all that is installed of the build.
install(TARGETS gapps RUNTIME DESTINATION bin)
install(TARGETS gapps_harness LIBRARY DESTINATION lib)
# The headers a Verilator model compiles against (the glue, a plant, the serial
# harness) and the shipped plants.
install(FILES sim/model.h sim/plant.h sim/plant_harness.h sim/uart_model.h DESTINATION share/gapps/sim)
install(DIRECTORY sim/plants/ DESTINATION share/gapps/sim/plants)
install(DIRECTORY hdl/ DESTINATION share/gapps/hdl)
install(DIRECTORY constraints/ DESTINATION share/gapps/constraints)

include(CTest)  # BUILD_TESTING: GoogleTest is needed only for the tests
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()

if(GAPPS_FUZZ)
  add_executable(fuzz_compile fuzz/fuzz_compile.cpp)
  target_link_libraries(fuzz_compile PRIVATE gapps_pipeline)
  target_link_options(fuzz_compile PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(fuzz_compile PRIVATE GAPPS_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
endif()
