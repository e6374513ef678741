# The command-line tool: a file per command (main.cpp registers them).
add_executable(gapps
  main.cpp common.cpp
  cmd_reduce.cpp cmd_eval.cpp cmd_check.cpp cmd_emit.cpp cmd_testbench.cpp cmd_cosim.cpp cmd_synth.cpp cmd_equiv.cpp
  interface_opt.cpp cosim_model.cpp cosim_loop.cpp emit_both.cpp jemalloc_conf.cpp)
gapps_target_warnings(gapps)
target_link_libraries(gapps PRIVATE gapps_pipeline gapps_analysis gapps_verilog gapps_eda gapps_sim
  CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(gapps PRIVATE GAPPS_VERSION="${PROJECT_VERSION}" GAPPS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# What `gapps cosim` links a model with (cosim_model.cpp): this build's harness.
add_dependencies(gapps gapps_harness)
set(GAPPS_SIM_SANITIZE "")
if(GAPPS_SANITIZE OR GAPPS_FUZZ)
  set(GAPPS_SIM_SANITIZE "-fsanitize=address,undefined")
endif()
target_compile_definitions(gapps PRIVATE GAPPS_HARNESS_LIB="$<TARGET_FILE:gapps_harness>"
  GAPPS_SIM_LINK_EXTRA="${GAPPS_SIM_SANITIZE}" GAPPS_SIM_CXX="${CMAKE_CXX_COMPILER}")
if(NOT GAPPS_SANITIZE AND NOT GAPPS_FUZZ)
  target_link_libraries(gapps PRIVATE ${JEMALLOC_LIB})
endif()
