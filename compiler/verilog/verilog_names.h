// Verilog names for a program's module, ports and the compiler's own wires
// (LANGUAGE.md, "The circuit": `-` becomes `_`; a keyword gets a trailing `_`;
// two source names that become one Verilog name are a compile error with a
// suggestion).
//
// Everything that names a port or a generated wire (the Verilog backend, the
// manifest, the co-simulation glue, the test bench, the synthesis wrapper) takes
// the names from one VerilogNames made by assignVerilogNames, so they cannot
// disagree. verilog_names.cpp documents the mapping and how the compiler's own
// names give way to the user's.
#pragma once

#include <string>
#include <vector>

#include "ir/program.h"
#include "support/source.h"

namespace gapps {

struct VerilogNames {
  std::string module;               // the registered top module
  std::string core;                 // module + "_core": the combinational core
  std::vector<std::string> inputs;  // per input, in declaration order
  std::vector<std::string> fields;  // per field, in declaration order
  // Per pair k: the stem of its wires, <pair><k>_<goal> (pairGoalStem); the
  // condition is condWire(k), field f's action actionWire(k, f).
  std::vector<std::string> pairs;
  // The compiler's own names, chosen after the user's so that they never take one
  // (each gets underscores until no port has its form; verilog_names.cpp):
  std::string expr = "t";             // expression wires <expr><N>, <expr><N>_<field>
  std::string pair = "p";             // pair wires <pair><k>_<goal>_...
  std::string cond = "cond";          // a pair's condition wire is <stem>_<cond>
  std::string sel = "sel_";           // selector wires <sel>any, <sel>out, ...
  std::string coreInst = "core";      // the core instance and its outputs <coreInst>_<field>
  std::string unused = "unused_bits"; // the sink of bits no output depends on
  // One note per source name whose Verilog name is not its plain legalization
  // (a keyword, clk/rst/error, a leading digit), at its declaration.
  std::vector<Diagnostic> renamed;

  std::string condWire(size_t k) const { return pairs[k] + "_" + cond; }
  std::string actionWire(size_t k, size_t f) const { return pairs[k] + "_" + fields[f]; }
};

// The part of a pair's wire names that says which goal it came from: the head
// of its origin (Origin::head, made by the reduction: `ach_at` for (ach (at
// door1) [5]), `ach_have_and_ach_have` for a conjunctive head, `top`) legalized,
// at most 40 characters, always starting with a letter. Not unique: the p<k>_
// in front of it makes the names unique.
std::string pairGoalStem(const std::string& head);

// The Verilog spelling of one gapps symbol: letters, digits and `_` stay, `-`
// and `.` become `_`, the other symbol characters become `_` plus a mnemonic
// (`ready?` -> `ready_p`, `a+b` -> `a_plus_b`). Never fails; the result may still
// be illegal (a leading digit) or a keyword: assignVerilogNames renames those.
std::string legalizeIdentifier(const std::string& symbol);

// "Verilog-2005" or "SystemVerilog" when `id` is a keyword of IEEE 1364-2005 or
// IEEE 1800-2017 (Verilator reads .v files as SystemVerilog, so both count),
// nullptr otherwise.
const char* keywordStandard(const std::string& id);

// Text safe inside a `//` comment: one line, every control byte a space. Used by
// the backend and the test bench writer (sim/testbench.cpp).
std::string commentSafe(const std::string& s);

// Names every port and generated wire of the program's circuit. Two source names
// that map to one Verilog name are appended to *errors as an error at the second
// declaration, with a suggested source name; the names are meaningful only when
// no error was added. Cost: O(total name length) with one hash set, plus a pass
// over the ports per class of generated names.
VerilogNames assignVerilogNames(const Program& p, const SourceManager& sm, std::vector<Diagnostic>* errors);

}  // namespace gapps
