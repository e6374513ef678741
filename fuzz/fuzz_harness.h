// The body of the libFuzzer target (fuzz_compile.cpp), shared with the unit test
// that replays tests/fuzz/regressions/ in every build (fuzz_regressions_test.cpp),
// so a crash found once is checked forever, with or without clang.
//
// One input is compiled with compileText (reader, includes, checks, reduction,
// Rex lowering) under small limits, so that one run costs milliseconds; a
// compiled program is printed and run on a few input vectors by the reference
// evaluator. Besides the sanitizers, the harness checks what must hold for any
// input, and aborts (a crash libFuzzer records) where it does not:
//   - a compilation that fails has at least one error, and every error is located
//     (a valid file:line:col inside the text it names);
//   - the evaluator picks a pair in range, and every field value is in its type.
// Includes: the input is named fuzz/include/input.gapps, so `(include "x")`
// reads the small fixtures in fuzz/include/ (a declaration file, a file that
// includes itself). An input that has both "include" and a '/' is skipped, so
// the fuzzer cannot read any other file (/dev/zero, /dev/tty, the tree).
#pragma once

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "pipeline/compile.h"
#include "ir/eval.h"

#ifndef GAPPS_SOURCE_DIR
#error "GAPPS_SOURCE_DIR must be defined (the fixtures of fuzz/include/ are found through it)"
#endif

namespace gapps::fuzz {

// Small limits: an input that reduces past them stops with an error quickly.
// Cost of one input: O(kMaxPairs * depth of a derivation) at most.
constexpr size_t kMaxPairs = 2000;
constexpr int kMaxDepth = 32;
constexpr size_t kMaxInput = 1024 * 1024;  // fuzzing itself uses -max_len=16384; replays may be larger

[[noreturn]] inline void fail(const char* what, const std::string& detail) {
  std::fprintf(stderr, "gapps fuzz: invariant broken: %s\n%s\n", what, detail.c_str());
  std::fflush(stderr);
  std::abort();
}

inline void checkLocated(const Compilation& c, const Loc& loc, const std::string& rendered) {
  if (!loc.valid()) fail("an error without a location", rendered);
  if (loc.file >= c.sources.count()) fail("a location in an unknown file", rendered);
  const SourceFile& f = c.sources.file(loc.file);
  if (loc.line < 1 || loc.col < 1 || loc.offset < 0 || static_cast<size_t>(loc.offset) > f.text.size())
    fail("a location outside its file", rendered);
}

// Returns 0 (libFuzzer: keep the input) or -1 (skipped: not added to the corpus).
inline int runOne(const uint8_t* data, size_t size) {
  if (size > kMaxInput) return -1;
  std::string text(reinterpret_cast<const char*>(data), size);
  if (text.find("include") != std::string::npos && text.find('/') != std::string::npos) return -1;
  CompileOptions opts;
  opts.reduce.maxPairs = kMaxPairs;
  opts.reduce.maxDepth = kMaxDepth;
  opts.strict = size % 2 == 1;  // both modes, chosen by the input itself (reproducible)
  auto c = compileText(std::string(GAPPS_SOURCE_DIR) + "/fuzz/include/input.gapps", text, opts);
  if (!c) fail("compileText returned null", "");
  std::string rendered = c->diags.render();
  if (!c->ok()) {
    if (!c->diags.hasErrors()) fail("a failed compilation without an error", rendered);
    for (const Diagnostic& d : c->diags.all())
      if (d.severity == Severity::Error) checkLocated(*c, d.loc, c->diags.render(d));
    return 0;
  }
  const Program& p = *c->program;
  (void)printProgram(p, c->sources);
  // Input vectors: all zero, all at their minimum, all at their maximum, and a
  // mix chosen by the bytes of the input; the states after the inputs, alike.
  Evaluator ev(p);
  std::vector<ValueType> leaves;
  for (const InputDecl& d : p.inputs()) leaves.push_back(d.type.valueType());
  for (const StateDecl& d : p.states()) leaves.push_back(d.type.valueType());
  for (int v = 0; v < 4; ++v) {
    std::vector<i128> in;
    for (size_t i = 0; i < leaves.size(); ++i) {
      const ValueType& t = leaves[i];
      i128 x = v == 0 ? (t.lo <= 0 && 0 <= t.hi ? 0 : t.lo) : v == 1 ? t.lo : t.hi;
      if (v == 3) x = (data[i % size] & 1) ? t.hi : t.lo;
      in.push_back(x);
    }
    EvalResult r = ev.run(in);
    // pair: the flat index (a factored program's may pass its pair count, or
    // not fit: -2); chosen: the pairs of the tree, one per part of a product.
    const uint64_t flat = flatCount(p, p.topBlock());
    if (r.pair < -2 || (r.pair >= 0 && static_cast<uint64_t>(r.pair) >= flat))
      fail("the evaluator chose no such pair", "");
    if (!p.factored() && r.pair == -2) fail("a flat program's pair index did not fit", "");
    for (uint32_t k : r.chosen)
      if (k >= p.pairs.size()) fail("the evaluator chose no such pair of the tree", "");
    if (r.error != (r.pair == -1) || r.error != r.chosen.empty()) fail("error is set iff no pair is chosen", "");
    for (size_t f = 0; f < p.fields().size(); ++f) {
      const TypeSpec& ft = p.fields()[f].type;
      i128 x = r.fields[f];
      bool inType = ft.kind == VType::Str ? x >= 0 && x < static_cast<i128>(p.stringTables[f].size())
                                          : x >= ft.valueType().lo && x <= ft.valueType().hi;
      if (!inType) fail("a field value outside its type", p.fields()[f].name);
      (void)ev.format(f, x);
    }
    if (r.next.size() != p.states().size()) fail("a next value missing", "");
    for (size_t s = 0; s < r.next.size(); ++s) {
      const ValueType t = p.states()[s].type.valueType();
      if (r.next[s] < t.lo || r.next[s] > t.hi) fail("a next state outside its type", p.states()[s].name);
    }
  }
  return 0;
}

}  // namespace gapps::fuzz
