# Co-simulation (sim/): vectors, model sources and test benches for the driver and
# the tests; and the harness, a shared library that every Verilator model `gapps
# cosim` builds links, so that a model always runs this build's evaluator and a
# change to it rebuilds no model.
add_library(gapps_sim STATIC glue.cpp uart_glue.cpp hash.cpp testbench.cpp testbench_uart.cpp vectors.cpp)
gapps_target_warnings(gapps_sim)
target_include_directories(gapps_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gapps_sim PUBLIC gapps_verilog gapps_ir)
# The harnesses that models link: vectors against the evaluator, the closed loop
# with a plant (plant.h), the serial interface driven bit by bit.
add_library(gapps_harness SHARED harness.cpp plant_harness.cpp uart_harness.cpp)
gapps_target_warnings(gapps_harness)
target_link_libraries(gapps_harness PRIVATE gapps_sim gapps_pipeline gapps_analysis gapps_verilog CLI11::CLI11)
