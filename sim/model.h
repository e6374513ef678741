// The seam between the generic co-simulation harness (harness.cpp) and the
// per-program glue that `gapps cosim` generates around a Verilated model.
//
// The harness is compiled once, with the compiler library, by CMake (library
// gapps_sim); the glue is generated for each program (glue.cpp in this folder
// writes it) and compiled by Verilator's makefile together with the model.
// This header is the only thing both sides include, so it stays free of
// Verilator and compiler headers and the glue compiles in a second.
//
// Ports cross the seam as raw bits in uint64_t (every port is 1..64 bits wide,
// LANGUAGE.md): an input's bits masked to its width, an output's bits as the
// model holds them. The glue drives a Verilog wrapper whose ports are named
// in0.., out0.., err (glue.h), so the C++ names never depend on the program's.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

namespace gapps::sim {

struct PortInfo {
  const char* name;  // the Verilog port name of the design (legalized)
  int width;         // 1..64
  bool isSigned;
};

// What the model was built from: the harness checks it against the program it
// compiles, so that a stale or mismatched model is refused rather than trusted.
struct ModelInfo {
  const char* module;          // the design's top module
  const char* selector;        // "linear", "log", or "given" (a Verilog file from --verilog)
  const char* verilogHash;     // content hash (hash.h) of the Verilog text the model was built from
  const char* toolVersion;     // the gapps version that emitted it (part of the emitted text)
  bool emitted;                // the Verilog is what `gapps emit` writes for this program and selector
  bool trace;                  // built with --trace (waveforms)
  int inputCount;
  const PortInfo* inputs;
  int fieldCount;
  const PortInfo* fields;      // the field outputs; `error` follows them in readOutputs
  int pairCount;
  const char* const* condWires;  // per pair: its condition wire in the core, p<k>_<goal>_cond
};

class Model {
public:
  virtual ~Model() = default;
  // raw[i]: input i's bits, masked to its width.
  virtual void setInputs(const uint64_t* raw) = 0;
  virtual void setClockReset(bool clk, bool rst) = 0;
  virtual void eval() = 0;
  // out[f]: field f's bits (f < fieldCount); out[fieldCount]: error.
  virtual void readOutputs(uint64_t* out) = 0;
  // The first pair whose condition wire (condWires) is 1 in the combinational core for the
  // current inputs, -1 if none, -2 when the wires are not visible (a given
  // Verilog file without them). Only for diagnostics: O(pairs).
  virtual int firstTrueCondition() = 0;
  // Waveforms (models built with trace only): open, dump one time step, close.
  virtual bool openTrace(const std::string& path, std::string* err) = 0;
  virtual void dumpTrace(uint64_t time) = 0;
  virtual void closeTrace() = 0;
};

using ModelFactory = std::unique_ptr<Model> (*)();

// The harness's main, called by the glue's main(). Parses the command line
// (harness.cpp documents it), compiles the program, checks it against `info`,
// drives the vectors and returns the process exit code.
int harnessMain(int argc, char** argv, const ModelInfo& info, ModelFactory make);

}  // namespace gapps::sim
