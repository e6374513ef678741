// The flat program of a factored one (Program::factored): every combination of
// every product's parts, in LANGUAGE.md's order (the first part outermost),
// the list `gapps reduce --flat` prints and whose indices `gapps eval` gives.
#pragma once

#include <cstdint>
#include <string>

#include "ir/program.h"

namespace gapps {

// The flat list of p (p itself, copied, when it has no products). A
// combination keeps its place even when its condition simplifies to false,
// so that index k here is the flat index the evaluator reports. Its
// condition is the product's and its parts' pairs' conditions conjoined, its
// action per field the first part's value that sets it. O(flat pairs x
// fields); fails (returns false, *why set) past maxPairs pairs.
bool flattenProgram(const Program& p, uint64_t maxPairs, Program* out, std::string* why);

}  // namespace gapps
