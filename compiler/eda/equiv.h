// Formal equivalence of two Verilog versions of one emitted module, with yosys.
//
// Both files define `<module>` (synchronous) and `<module>_core`
// (combinational) with the same ports, e.g. the linear and the log selector.
// Each is read into a design of its own and renamed apart (`design -stash`,
// then `design -copy-from ... -as gold|gate`), then
//   miter -equiv -flatten -make_assert -make_outputs gold gate miter
// builds one circuit whose assertion says every output agrees, and
//   core:        sat -verify -prove-asserts -show-ports miter
//                (a SAT proof over every input: the two cores are the same function)
//   registered:  sat -verify -prove-asserts -tempinduct -set-at 1 in_rst 1 -seq 1
//                (temporal induction: after a reset in cycle 1 the outputs
//                agree in every later cycle, for every input sequence)
// proves it or finds a counterexample, which is read back from the log and
// printed port by port.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace gapps::equiv {

struct Side {
  std::string label;    // e.g. "linear"; names the side in the counterexample
  std::string verilog;  // path of the .v file (absolute, or relative to the work dir)
};

enum class Kind { Core, Registered };

// One value of the counterexample: a port at a time step (0 for the core).
struct Value {
  int step = 0;
  std::string name;  // port name (the miter's `trigger` too)
  std::string dec;   // unsigned decimal as yosys prints it (0x... hex beyond 64 bits)
  int side = 0;      // 0: an input; 1: an output of side a; 2: of side b
};

struct Check {
  Kind kind = Kind::Core;
  bool proved = false;
  bool refuted = false;      // a counterexample was found
  std::string error;         // yosys failed for another reason (bad Verilog, ...)
  std::string script;        // the exact yosys script
  std::string scriptFile, log;  // relative to the work dir
  double seconds = 0;
  std::vector<Value> counterexample;
};

// Proves `a` and `b` equivalent (`kind` picks the module) with yosys, running
// in `workDir` (the script and the log go there).
Check prove(const Side& a, const Side& b, const std::string& module, Kind kind, const std::string& workDir);

// What the counterexample printer knows of a port (from the manifest): a
// signed port's values are printed in two's complement.
struct PortInfo {
  int width = 1;
  bool isSigned = false;
};

// The counterexample as text: the inputs (cycle by cycle for the registered
// module) and each output on which the two sides differ. With `ports`, signed
// ports print signed; without, every value is unsigned as yosys prints it.
std::string formatCounterexample(const Check& c, const Side& a, const Side& b,
                                 const std::map<std::string, PortInfo>* ports = nullptr);

}  // namespace gapps::equiv
