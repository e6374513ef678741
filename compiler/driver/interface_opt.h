// `--interface uart` (and its --baud, --clock-hz, --uart-timeout): the options
// that wrap a command's circuit in the serial register interface
// (compiler/verilog/uart.h), shared by emit, synth, cosim and testbench.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "ir/program.h"
#include "support/source.h"
#include "verilog/uart.h"

namespace gapps::driver {

struct InterfaceOptions {
  std::string kind = "none";  // "none" or "uart"
  long baud = 115200;
  long clockHz = 12000000;
  int timeoutBits = 256;
  bool uart() const { return kind == "uart"; }
};

// Adds --interface, --baud, --clock-hz and --uart-timeout to a subcommand.
void addInterfaceOptions(CLI::App* sub, InterfaceOptions& o);

// The UART top and header of p (names from assignVerilogNames). Diagnostics
// go to stderr, prefixed with `command`; false when nothing could be made.
bool emitUartFor(const Program& p, const SourceManager& sm, const InterfaceOptions& o, const std::string& command,
                 UartEmitResult& out);

// hdl/ of the source tree this gapps was built from, or $GAPPS_HDL_DIR.
std::string hdlDirectory();

}  // namespace gapps::driver
