// The seam between the serial-interface harness (uart_harness.cpp) and the
// glue that `gapps cosim --interface uart` generates around a Verilated
// <module>_uart (uart_glue.h). Like model.h, free of Verilator and compiler
// headers: the model sees only its four ports.
#pragma once

#include <memory>

namespace gapps::sim {

struct UartModelInfo {
  const char* module;       // the circuit's module
  const char* top;          // <module>_uart
  const char* selector;     // "linear" or "log"
  const char* verilogHash;  // hash.h of the Verilog the model was built from
  long clockHz, baud;       // the parameters the wrapper gave the top
  int timeoutBits;
};

class UartModel {
public:
  virtual ~UartModel() = default;
  virtual void setRx(bool level) = 0;
  // One clock period: clk low, eval, clk high, eval.
  virtual void tick() = 0;
  virtual bool tx() = 0;
  virtual bool error() = 0;
};

using UartModelFactory = std::unique_ptr<UartModel> (*)();

// The harness's main, called by the glue's main(); uart_harness.cpp documents it.
int uartHarnessMain(int argc, char** argv, const UartModelInfo& info, UartModelFactory make);

}  // namespace gapps::sim
