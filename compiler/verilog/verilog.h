// The Verilog backend: a reduced program as a synchronous Verilog-2005 circuit
// (LANGUAGE.md, "The circuit"; issue 3), plus its manifest.
//
// emitVerilog returns the text of one self-contained file holding two modules:
//   <module>       clk, rst (synchronous, active high), the inputs; one registered
//                  output per field and `error`; results one clock after inputs;
//   <module>_core  the combinational core: same inputs, unregistered outputs.
// and a JSON manifest describing the ports, their encodings, the string tables,
// the pairs and their source locations. verilog.cpp documents the lowering; the
// port names come from verilog_names.h.
//
// Port conventions (what a test bench or co-simulation needs):
//   - an input `(int N)` is `signed [N-1:0]`, `(uint N)` is `[N-1:0]`, `bool` is
//     one bit; names from assignVerilogNames (`-` -> `_`, a keyword `dist` -> `dist_`);
//   - an int field is its declared type, the stored value wrapped to its width
//     (two's complement); a bool field one bit; a string field the unsigned
//     index into its table (Program::stringTables[f], index 0 = the default),
//     max(1, ceil(log2(table size))) bits wide;
//   - `error` is 1 when no pair applies (the fields then hold their defaults);
//     under rst every field takes its default and `error` is 0.
#pragma once

#include <string>
#include <vector>

#include "ir/program.h"
#include "verilog/port.h"
#include "support/source.h"

namespace gapps {

enum class SelectorKind { Linear, Log };
const char* selectorName(SelectorKind k);

struct EmitOptions {
  SelectorKind selector = SelectorKind::Log;
  std::string toolVersion;  // written into the header comment and the manifest
  bool optimized = false;   // the program is -O's: said in the header's command line and the manifest
  bool noFactor = false;    // reduced with --no-factor: said there too
};

struct EmitResult {
  std::vector<Diagnostic> errors;  // located; when non-empty nothing else is meaningful
  std::vector<Diagnostic> notes;   // a source name given another Verilog name (a keyword, `error`)
  std::string moduleName;          // the Verilog top module: the files are <moduleName>.v/.json
  std::string verilog;
  std::string manifest;            // JSON, keys in a fixed order, ending in a newline
  std::vector<HdlPort> ports;      // of <moduleName>, in declaration order: clk, rst, inputs, fields, error
  bool ok() const { return errors.empty(); }
};

// Deterministic: the same program and options give byte-identical text.
// Cost: O(nodes the pairs use + pairs x fields) time and output size.
EmitResult emitVerilog(const Program& p, const SourceManager& sm, const EmitOptions& opts);

// The options that decide an emitted file, as written on a command line
// ("--selector log -O"): the header's "Regenerate with:" line and the manifest.
std::string emitOptionsText(const EmitOptions& o);

// Width in bits of field f's port (string fields: of the table index).
int fieldPortWidth(const Program& p, size_t f);

}  // namespace gapps
