// Diagnostics a generated program repeats (issue 12): a warning of one kind at
// one source location is shown once in full, then as one line "N more like this
// here (values LO to HI)"; past DiagEngine::kShownPerGroup locations of one
// kind, the rest is one summary line; `--strict` still fails on the first.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "gen.h"
#include "test_util.h"

namespace {

using namespace gapps;
using namespace gapps::testing;

size_t lines(const std::string& s) { return static_cast<size_t>(std::count(s.begin(), s.end(), '\n')); }

// One rule whose body stores (+ s ?v): out of (int 8) for each of 40 values of
// ?v, so 40 warnings at one source column.
std::string oneRuleManyValues() {
  std::string top = "(top-goal (or";
  for (int v = 200; v < 240; ++v) top += " (ach (put " + std::to_string(v) + "))";
  return "(declare-inputs (s (int 8)) (p bool))\n(declare-action-vector (a (int 8)))\n"
         "(defgoalr (ach (put ?v)) (if p (do a (+ s ?v))))\n" +
         top + "))\n";
}

TEST(Diagnostics, OneWarningPerPlaceThenACount) {
  auto c = compile(oneRuleManyValues());
  ASSERT_TRUE(c->ok()) << c->diags.render();
  EXPECT_EQ(c->diags.warningCount(), 40);
  std::string out = c->diags.render();
  EXPECT_EQ(lines(out), 4u) << out;  // the warning, its source line and caret, the count
  EXPECT_NE(out.find("test.gapps:3:38: warning: the value '(+ s 200)' in [72, 327] does not fit field 'a'"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("test.gapps:3:38: note: 39 more like this here (values 73 to 366)"), std::string::npos) << out;
}

TEST(Diagnostics, StrictStillFailsOnTheFirst) {
  CompileOptions o;
  o.strict = true;
  auto c = compile(oneRuleManyValues(), o);
  EXPECT_FALSE(c->ok());
  EXPECT_EQ(c->diags.errorCount(), 40);
  std::string out = c->diags.render();
  EXPECT_EQ(lines(out), 4u) << out;
  EXPECT_NE(out.find("test.gapps:3:38: error: the value '(+ s 200)'"), std::string::npos) << out;
}

TEST(Diagnostics, AGeneratedProgramStaysReadable) {
  // bench-rules puts a value that does not fit its field in every rule: over a
  // thousand warnings at as many places, and under 50 lines of messages.
  gen::Options g;
  g.kind = gen::Kind::BenchRules;
  g.size = 10000;
  auto c = compileText("bench.gapps", gen::generate(g), {});
  ASSERT_TRUE(c->ok());
  ASSERT_GT(c->diags.warningCount(), 1000);
  std::string out = c->diags.render();
  EXPECT_LT(lines(out), 50u) << out;
  EXPECT_NE(out.find(fmt::format("gapps: note: {} more warnings of a value that does not fit its field at",
                                 c->diags.warningCount() - 5)),
            std::string::npos)
      << out;
}

}  // namespace
