// Verilog names for a program's module, inputs and fields (LANGUAGE.md, "The
// circuit": `-` becomes `_`; a name that collides or is a keyword is a compile
// error with a suggestion).
//
// The Verilog backend (verilog.h) and the co-simulation harness both name ports
// through assignVerilogNames, so they cannot disagree. The mapping of symbol
// characters and the names reserved for generated wires are documented in
// verilog_names.cpp.
#pragma once

#include <string>
#include <vector>

#include "program.h"
#include "source.h"

namespace gapps {

struct VerilogNames {
  std::string module;               // the registered top module
  std::string core;                 // module + "_core": the combinational core
  std::vector<std::string> inputs;  // per input, in declaration order
  std::vector<std::string> fields;  // per field, in declaration order
  // Per pair k: the stem of its wires, p<k>_<goal> (pairWireStem); the condition
  // is <stem>_cond, field f's action <stem>_<fields[f]>.
  std::vector<std::string> pairs;
};

// The part of a pair's wire names that says which goal it came from: the head
// of its origin (Origin::head, made by the reduction: `ach_at` for (ach (at
// door1) [5]), `ach_have_and_ach_have` for a conjunctive head, `top`) legalized,
// at most 40 characters, always starting with a letter. Not unique: the p<k>_
// in front of it makes the names unique.
std::string pairGoalStem(const std::string& head);

// p<k>_<pairGoalStem(goal)>. A Verilog name that no port can take (p<N>_ is
// reserved) and no other pair's wire has (the digits after `p` end at the
// first `_`, and the stem starts with a letter).
std::string pairWireStem(size_t k, const std::string& head);

// The Verilog spelling of one gapps symbol: letters, digits and `_` stay, `-`
// and `.` become `_`, the other symbol characters become `_` plus a mnemonic
// (`ready?` -> `ready_p`, `a+b` -> `a_plus_b`). Never fails; the result may still
// be illegal (a leading digit) or a keyword: assignVerilogNames checks that.
std::string legalizeIdentifier(const std::string& symbol);

// "Verilog-2005" or "SystemVerilog" when `id` is a keyword of IEEE 1364-2005 or
// IEEE 1800-2017 (Verilator reads .v files as SystemVerilog, so both count),
// nullptr otherwise.
const char* keywordStandard(const std::string& id);

// Text safe inside a `//` comment: one line, every control byte a space. Used by
// the backend and the test bench writer (sim/testbench.cpp).
std::string commentSafe(const std::string& s);

// Why `id` is reserved for a port or wire the backend generates, or nullptr.
// `isField`: a field name is also reserved where it would complete a generated
// pair wire name (`cond`: p<k>_<goal>_cond).
const char* reservedFor(const std::string& id, bool isField);

// Names every port of the program's circuit. Each problem (illegal, keyword,
// reserved, two names mapping to one) is appended to *errors as an error at the
// declaration, with a suggested source name; the names are meaningful only when
// no error was added. Cost: O(total name length) with one hash set.
VerilogNames assignVerilogNames(const Program& p, const SourceManager& sm, std::vector<Diagnostic>* errors);

}  // namespace gapps
