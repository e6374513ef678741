// Helpers for the unit tests: compile a program from text and render its pairs
// compactly, so a test states the reduced program it expects.
#pragma once

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "pipeline/compile.h"
#include "ir/eval.h"

namespace gapps::testing {

inline std::unique_ptr<Compilation> compile(const std::string& text, CompileOptions o = {}) {
  return compileText("test.gapps", text, o);
}

// "cond -> f1 f2 ..." per pair, ⊥ as _.
inline std::vector<std::string> pairs(const Compilation& c) {
  std::vector<std::string> out;
  if (!c.program) return out;
  const Program& p = *c.program;
  auto names = p.inputNames();
  for (const Pair& pr : p.pairs) {
    std::string s = p.dag.print(pr.cond, names) + " ->";
    for (NodeId a : pr.action) s += " " + (a == kNoNode ? std::string("_") : p.dag.print(a, names));
    out.push_back(s);
  }
  return out;
}

// Compiles, expecting success; returns the pairs.
inline std::vector<std::string> reduceOk(const std::string& text) {
  auto c = compile(text);
  EXPECT_TRUE(c->ok()) << c->diags.render();
  return pairs(*c);
}

// Compiles, expecting failure; returns the rendered diagnostics.
inline std::string reduceErr(const std::string& text, CompileOptions o = {}) {
  auto c = compile(text, o);
  EXPECT_FALSE(c->ok()) << "expected an error; pairs: " << pairs(*c).size();
  return c->diags.render();
}

using Strings = std::vector<std::string>;

}  // namespace gapps::testing
