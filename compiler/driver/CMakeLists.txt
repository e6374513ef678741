# The command-line tool: a file per command (main.cpp registers them).
add_executable(gapps
  main.cpp common.cpp
  cmd_reduce.cpp cmd_eval.cpp cmd_check.cpp cmd_emit.cpp cmd_testbench.cpp cmd_cosim.cpp cmd_synth.cpp cmd_equiv.cpp
  interface_opt.cpp cosim_loop.cpp emit_both.cpp jemalloc_conf.cpp)
gapps_target_warnings(gapps)
target_link_libraries(gapps PRIVATE gapps_pipeline gapps_analysis gapps_verilog gapps_eda gapps_sim
  CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(gapps PRIVATE GAPPS_VERSION="${PROJECT_VERSION}")
# `gapps cosim` links every model with the harness library (sim/model_cache.cpp),
# so building gapps builds it.
add_dependencies(gapps gapps_harness)
if(NOT GAPPS_SANITIZE AND NOT GAPPS_FUZZ)
  target_link_libraries(gapps PRIVATE ${JEMALLOC_LIB})
endif()
