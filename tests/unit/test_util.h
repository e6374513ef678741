// Helpers for the unit tests: compile a program from text and render its pairs
// compactly, so a test states the reduced program it expects.
#pragma once

#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "analysis/check.h"
#include "pipeline/compile.h"
#include "ir/eval.h"

namespace gapps::testing {

inline std::unique_ptr<Compilation> compile(const std::string& text, CompileOptions o = {}) {
  return compileText("test.gapps", text, o);
}

// A value of a type: an extreme (min, max, 0, ±1) one time in three, else uniform.
inline i128 randomValue(const ValueType& t, std::mt19937_64& rng) {
  if (t.kind == VType::Bool) return static_cast<i128>(rng() & 1);
  const i128 lo = t.lo, hi = t.hi;
  if (rng() % 3 == 0) {
    i128 pick[] = {lo, hi, 0, 1, -1, lo + 1, hi - 1};
    i128 v = pick[rng() % 7];
    if (v >= lo && v <= hi) return v;
  }
  unsigned __int128 span = static_cast<unsigned __int128>(hi - lo) + 1;
  unsigned __int128 r = (static_cast<unsigned __int128>(rng()) << 64) | rng();
  return lo + static_cast<i128>(span == 0 ? r : r % span);
}

// A random vector for Evaluator::run: the inputs, then for a program with
// state its states (any state: the combinational view, --any-state).
inline std::vector<i128> randomInputs(const Program& p, std::mt19937_64& rng) {
  std::vector<i128> v;
  for (const InputDecl& in : p.inputs()) v.push_back(randomValue(in.type.valueType(), rng));
  for (const StateDecl& s : p.states()) v.push_back(randomValue(s.type.valueType(), rng));
  return v;
}

// The check options under which random vectors (randomInputs) are a fair
// test: for a program with state, over any state.
inline CheckOptions anyStateOptions(const Program& p) {
  CheckOptions o;
  o.anyState = p.hasState();
  return o;
}

// On n random vectors: where `check` says complete, no vector errs; every pair
// the evaluator chooses (each part's of a product) is one check found live.
inline void expectChosenLive(const Program& p, const CheckResult& r, Evaluator& ev, std::mt19937_64& rng, int n) {
  for (int i = 0; i < n; ++i) {
    EvalResult er = ev.run(randomInputs(p, rng));
    if (r.complete == Verdict::Holds) {
      ASSERT_FALSE(er.error);
    }
    for (uint32_t k : er.chosen) ASSERT_EQ(r.pairs[k].status, PairStatus::Live) << k;
  }
}

// On n random vectors: the -O program q (newIndex: p's pair -> q's) gives p's
// outputs and error, and chooses the same pairs renumbered.
inline void expectSameChoices(const Program& p, const Program& q, const std::vector<int>& newIndex,
                              std::mt19937_64& rng, int n) {
  Evaluator ea(p), eb(q);
  for (int i = 0; i < n; ++i) {
    std::vector<i128> in = randomInputs(p, rng);
    EvalResult ra = ea.run(in), rb = eb.run(in);
    ASSERT_EQ(ra.error, rb.error);
    ASSERT_EQ(ra.fields, rb.fields);
    ASSERT_EQ(ra.chosen.size(), rb.chosen.size());
    for (size_t j = 0; j < ra.chosen.size(); ++j) ASSERT_EQ(newIndex[ra.chosen[j]], static_cast<int>(rb.chosen[j]));
  }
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
