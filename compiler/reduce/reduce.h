// Goal reduction: the top goal and the rules to the reduced program (§2.2).
//
// Entry point: reduce(). See reduce.cpp for the evaluation rules in tree form.
#pragma once

#include <cstddef>
#include <memory>

#include "ir/program.h"

namespace gapps {

struct ReduceOptions {
  int maxDepth = 256;          // nested rule applications
  size_t maxPairs = 1000000;   // pairs in any intermediate program
  // Keep an `and` of independent sides as a product (LANGUAGE.md, "Independent
  // conjunctions"); false: every `and` a cross product, the flat program (--no-factor).
  bool factor = true;
};

// Reduces mod's top goal. Errors and warnings go to diags; the program is
// complete only when diags has no errors.
std::unique_ptr<Program> reduce(std::shared_ptr<const Module> mod, TermArena& terms, DiagEngine& diags,
                                const ReduceOptions& opts);

}  // namespace gapps
