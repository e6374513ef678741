// A self-checking Verilog-2005 test bench for a user's own simulator, with
// golden vectors computed by the reference evaluator (`gapps testbench`).
//
// Two files besides the design: <module>_tb.v and <module>_vectors.hex, one row
// per clock cycle read with $readmemh: {rst, the inputs, the expected fields,
// the expected error, the expected pair + 1 (0: none)}, most significant first.
// The vectors are those of co-simulation (sim/vectors.h): corners, then random;
// reset rows come twice at the start and then every `resetEvery` vectors. The
// bench checks what the co-simulation harness checks: just before each rising
// edge the outputs still hold the previous row's expected values (registered,
// synchronous reset), and just after it they hold this row's. It prints the
// first mismatches in full, then `N vectors, M mismatches` and PASS or FAIL, and
// calls $finish. `+vectors=FILE` names another vector file; defining
// GAPPS_TB_NO_PROBE leaves out the hierarchical references to dut.core.p<k>_<goal>_cond
// (which report the pair the circuit chose) for a netlist without them.
#pragma once

#include <cstdint>
#include <string>

#include "ir/program.h"
#include "verilog/verilog_names.h"

namespace gapps::sim {

struct TestbenchOptions {
  uint64_t vectors = 1000;
  uint64_t seed = 1;
  uint64_t resetEvery = 250;  // 0: only the two reset rows at the start
  std::string toolVersion;
  std::string selector;       // of the design written beside it, for the header comment
  bool noFactor = false;      // the design was reduced with --no-factor (the header comment)
};

struct Testbench {
  std::string module;      // <module>_tb
  std::string tbFile;      // <module>_tb.v
  std::string vectorFile;  // <module>_vectors.hex
  std::string tb;          // text of the bench
  std::string hex;         // text of the vector file
  uint64_t rows = 0;       // reset rows + vectors
};

// Cost: one evaluator run per vector; the vector file is O(rows x row width).
Testbench generateTestbench(const Program& p, const VerilogNames& names, const TestbenchOptions& o);

}  // namespace gapps::sim
