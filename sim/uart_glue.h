// The per-program sources of a serial-interface model (`gapps cosim
// --interface uart`): a wrapper `gapps_cosim_uart_top` (ports clk, rx, tx,
// err) that instantiates <module>_uart with the run's clock, baud and timeout
// parameters, and glue.cpp implementing uart_model.h over it. The design
// Verilog is <module>.v followed by <module>_uart.v.
#pragma once

#include <string>

#include "sim/glue.h"
#include "verilog/verilog_names.h"

namespace gapps::sim {

struct UartGlueOptions {
  std::string topModule;  // <module>_uart
  std::string selector;
  long clockHz = 12000000, baud = 115200;
  int timeoutBits = 256;
  std::string verilogHash;
};

// Cost: O(1) text.
ModelSources generateUartModelSources(const VerilogNames& names, const UartGlueOptions& o);

}  // namespace gapps::sim
