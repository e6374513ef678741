# Co-simulation (sim/): vectors, model sources, test benches and the Verilator
# model cache for the driver and the tests; and the harness, a shared library that
# every Verilator model `gapps cosim` builds links, so that a model always runs
# this build's (or installation's) evaluator and a change to it rebuilds no model.
add_library(gapps_sim STATIC glue.cpp uart_glue.cpp hash.cpp testbench.cpp testbench_uart.cpp vectors.cpp data_dir.cpp
  model_cache.cpp)
gapps_target_warnings(gapps_sim)
target_include_directories(gapps_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gapps_sim PUBLIC gapps_verilog gapps_ir PRIVATE gapps_eda)
# What a model build compiles and links with (model_cache.cpp): this build's C++
# compiler and sanitizer flags, and the version in the cache key. The build-tree
# fallback of data_dir.cpp: this source tree and this build's harness, used when
# no installed tree lies beside the executable. (TARGET_FILE here adds no target
# dependency; the gapps target depends on gapps_harness itself.)
set(GAPPS_SIM_SANITIZE "")
if(GAPPS_SANITIZE OR GAPPS_FUZZ)
  set(GAPPS_SIM_SANITIZE "-fsanitize=address,undefined")
endif()
target_compile_definitions(gapps_sim PRIVATE GAPPS_VERSION="${PROJECT_VERSION}"
  GAPPS_SIM_LINK_EXTRA="${GAPPS_SIM_SANITIZE}" GAPPS_SIM_CXX="${CMAKE_CXX_COMPILER}"
  GAPPS_SOURCE_DIR="${PROJECT_SOURCE_DIR}" GAPPS_HARNESS_LIB="$<TARGET_FILE:gapps_harness>")
# The harnesses that models link: vectors against the evaluator, the closed loop
# with a plant (plant.h), the serial interface driven bit by bit.
add_library(gapps_harness SHARED harness.cpp plant_harness.cpp uart_harness.cpp)
gapps_target_warnings(gapps_harness)
target_link_libraries(gapps_harness PRIVATE gapps_sim gapps_pipeline gapps_analysis gapps_verilog CLI11::CLI11)
