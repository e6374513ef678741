// Emitting a program with each selector into a directory of its own, for the
// commands that hand the Verilog to external tools (`gapps synth`, `gapps equiv`).
#pragma once

#include <string>
#include <vector>

#include "eda/board.h"
#include "pipeline/pipeline.h"
#include "verilog/verilog.h"

namespace gapps::driver {

struct EmittedDesign {
  std::string selector;  // "linear" or "log"
  std::string dir;       // absolute; holds <module>.v and <module>.json
  std::string module;
  std::string verilog;   // absolute path of <module>.v
  std::vector<HdlPort> ports;  // of <module>, from the backend, in order
};

// Emits c's design (lowerCircuit) with selector `k` into `dir` (created).
// Diagnostics go to stderr; returns false when nothing could be emitted or written.
bool emitInto(const CompiledProgram& c, SelectorKind k, const std::string& dir, EmittedDesign& out);

// The ports of a manifest's "ports" array (of a Verilog file the user gave, with
// its manifest beside it); "" or an error message.
std::string portsFromManifest(const std::string& manifest, std::vector<HdlPort>& out);

}  // namespace gapps::driver
