// A self-checking Verilog-2005 test bench for the serial top (`gapps testbench
// --interface uart`): <module>_uart_tb.v and <module>_uart_vectors.hex, for
// Icarus or any simulator, with golden values from the reference evaluator.
//
// Each row of the vector file is one vector: the input register bytes in the
// order a 'U' frame sends them, then the output register bytes a read of the
// output region must return (verilog/uart.h), byte 0 first. The bench drives
// rx bit by bit (a 'U' frame per row, then an 'R' frame of the outputs), decodes
// tx in a process of its own, checks the ACKs, the bytes read and the error pin,
// prints the first mismatches, then `N vectors, M mismatches` and PASS or FAIL.
// Malformed frames are the Verilator co-simulation's (uart_harness.cpp).
#pragma once

#include <cstdint>
#include <string>

#include "ir/program.h"
#include "verilog/verilog_names.h"
#include "verilog/uart.h"

namespace gapps::sim {

struct UartTestbenchOptions {
  uint64_t vectors = 200;
  uint64_t seed = 1;
  long clockHz = 12000000, baud = 115200;
  int timeoutBits = 256;
  std::string toolVersion;
};

struct UartTestbench {
  std::string module, tbFile, vectorFile, tb, hex;
};

// Cost: one evaluator run per vector; O(vectors x register bytes) text.
UartTestbench generateUartTestbench(const Program& p, const VerilogNames& names, const UartEmitResult& top,
                                    const UartTestbenchOptions& o);

}  // namespace gapps::sim
