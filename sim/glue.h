// The per-program sources of a co-simulation model, besides the design itself:
//   - a Verilog wrapper module whose ports are in0.., out0.., err, clk, rst,
//     connected by name to the design's ports; the C++ names Verilator gives
//     them therefore never depend on the program's names (Verilator renames
//     ports that are C++ words, e.g. `delete`), and a port the design lacks or
//     declares at another width is a Verilator error rather than a silent
//     mismatch;
//   - glue.cpp, implementing model.h's Model over the Verilated wrapper, with
//     the ModelInfo the harness checks, and main() calling harnessMain;
//   - a Verilator configuration file making the core's p<k>_<goal>_cond wires
//     readable (public_flat_rd), which the harness reads to report the pair the
//     circuit chose. Only those wires: making everything public would slow the
//     model down.
#pragma once

#include <string>

#include "ir/program.h"
#include "verilog/verilog_names.h"

namespace gapps::sim {

struct GlueOptions {
  std::string selector;     // "linear", "log" or "given"
  std::string verilogHash;  // hashText() of the design's Verilog
  bool emitted = true;      // the design is `gapps emit` output for this program
  std::string toolVersion;  // the gapps version that emitted it
  // Closed loop (plant_harness.h): main() runs plantHarnessMain with the plant that
  // the model's plant source defines, instead of the vector harness.
  bool plant = false;
};

struct ModelSources {
  std::string wrapperModule;  // the Verilator top module
  std::string wrapper;        // Verilog text of the wrapper
  std::string glue;           // C++ text
  std::string config;         // Verilator configuration (.vlt) text
};

// Cost: O(ports + pairs) text.
ModelSources generateModelSources(const Program& p, const VerilogNames& names, const GlueOptions& o);

// Port width of input i (1 for a bool).
int inputPortWidth(const Program& p, size_t i);

}  // namespace gapps::sim
