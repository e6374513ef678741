// Emitting a program with each selector into a directory of its own, for the
// commands that hand the Verilog to external tools (`gapps synth`, `gapps equiv`).
#pragma once

#include <string>
#include <vector>

#include "eda/board.h"
#include "pipeline/compile.h"
#include "verilog/verilog.h"

namespace gapps::driver {

struct EmittedDesign {
  std::string selector;  // "linear" or "log"
  std::string dir;       // absolute; holds <module>.v and <module>.json
  std::string module;
  std::string verilog;   // absolute path of <module>.v
  std::vector<HdlPort> ports;  // of <module>, from the manifest, in order
};

// Emits c's program with selector `k` into `dir` (created). Diagnostics go to
// stderr; returns false when nothing could be emitted or written.
bool emitInto(const Compilation& c, SelectorKind k, bool optimized, const std::string& dir, EmittedDesign& out);

// The ports of the manifest's "ports" array; "" or an error message. With
// `isSigned`, also each port's signedness, in the same order.
std::string portsFromManifest(const std::string& manifest, std::vector<HdlPort>& out,
                              std::vector<bool>* isSigned = nullptr);

}  // namespace gapps::driver
