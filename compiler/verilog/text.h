// Small Verilog text helpers shared by the backend's writers: sized literals,
// bit selections of constants, string quoting and wire declarations.
#pragma once

#include <cstdint>
#include <string>

#include "support/int128.h"

namespace gapps::vlog {

i128 lowMask(int w);
// The bits lo..hi set (0 <= lo <= hi).
uint64_t rangeMask(int lo, int hi);
// A value that fits w bits (signed or unsigned view) as a sized literal; negative
// values as a negated unsigned literal, parenthesized so that it reads as a unit.
std::string valueLit(i128 v, int w);
// Bits hi..lo of constant v's infinite two's complement.
std::string constBits(i128 v, int hi, int lo);
// A Verilog string literal: quotes, backslashes and control bytes escaped.
std::string quote(const std::string& s);
// The type part of a declaration: "signed [W-1:0] ", "" for a scalar.
std::string decl(int width, bool isSigned, bool scalar);

}  // namespace gapps::vlog
