// Diagnostics a user can act on (issue 23): an `and` emptied by its
// mergeability and a program of no pairs, rules never used and `:unused`,
// near-miss suggestions, one wording for a name that is not a value, a
// bracket error without a cascade, and the reduced program's listing.
#include <gtest/gtest.h>

#include <string>

#include "ir/names.h"
#include "support/suggest.h"
#include "test_util.h"

namespace {

using namespace gapps;
using namespace gapps::testing;

bool has(const std::string& text, const std::string& what) { return text.find(what) != std::string::npos; }

// ---- edit distance and the names it suggests ---------------------------------

TEST(Suggest, EditDistanceCountsATranspositionOnce) {
  EXPECT_EQ(editDistance("range-front", "range-front", 5), 0u);
  EXPECT_EQ(editDistance("rang-front", "range-front", 5), 1u);
  EXPECT_EQ(editDistance("rnage", "range", 5), 1u);   // a transposition
  EXPECT_EQ(editDistance("find-line", "found-line", 5), 2u);
  EXPECT_EQ(editDistance("", "abc", 5), 3u);
  EXPECT_EQ(editDistance("abcdefgh", "z", 2), 3u);  // past the limit: limit + 1
}

TEST(Suggest, NearestWithinAThirdOfTheName) {
  EXPECT_EQ(nearestNames("refl-lef", {"refl-left", "refl-right", "bumper"}), std::vector<std::string>{"refl-left"});
  EXPECT_EQ(nearestNames("lod", {"load", "sun"}), std::vector<std::string>{"load"});
  // Too far, or too short to guess: nothing.
  EXPECT_TRUE(nearestNames("sqrt", {"shr", "shl"}).empty());
  EXPECT_TRUE(nearestNames("x", {"y", "z"}).empty());
  EXPECT_TRUE(nearestNames("heading", {"heading"}).empty());  // the name itself is no suggestion
  // Ties all kept, in order; duplicates once.
  EXPECT_EQ(nearestNames("left-whel", {"left-wheel", "left-wheel", "left-whelk", "left-whee1"}),
            (std::vector<std::string>{"left-wheel", "left-whelk"}));
  EXPECT_EQ(didYouMean("rang-front", {"range-front"}), "; did you mean 'range-front'?");
  EXPECT_EQ(didYouMean("zzz", {"range-front"}), "");
  EXPECT_EQ(quotedList({"a", "b", "c"}), "'a', 'b' or 'c'");
}

// ---- an `and` that reduces to nothing, a program of no pairs ------------------

const char* kPower = R"((module power)
(declare-inputs (load (uint 8)) (sun bool))
(declare-action-vector (power-mw int) (lamp bool))
(defmerge power-mw (a b) (+ a b))
(defgoalr (ach (heater)) (do power-mw 30))
(defgoalr (ach (fan)) (do power-mw 5))
(top-goal (and (ach (heater)) (ach (fan)) (if sun (do lamp true) (do lamp false))))
)";

TEST(Emptied, AnAndEveryCombinationOfWhichIsUnmergeableSaysWhichFieldAndHowToMergeIt) {
  auto c = compile(kPower);
  ASSERT_TRUE(c->ok()) << c->diags.render();
  const std::string out = c->diags.render();
  EXPECT_TRUE(has(out, "test.gapps:7:11: warning: this 'and' reduces to nothing: every combination of its goals is "
                       "unmergeable on the field 'power-mw' (30 and 5)"))
      << out;
  EXPECT_TRUE(has(out, "test.gapps:5:26: note: 'power-mw' is 30 here")) << out;
  EXPECT_TRUE(has(out, "test.gapps:6:23: note: and 5 here")) << out;
  EXPECT_TRUE(has(out, "test.gapps:4:1: note: 'power-mw' has no defmergeability, so two of its values merge only "
                       "where they are equal; (defmergeability power-mw (v1 v2) true) makes any two mergeable (its "
                       "defmerge then combines them)"))
      << out;
  // A program of no pairs is a warning of its own, at the top goal.
  EXPECT_TRUE(has(out, "test.gapps:7:1: warning: the program reduces to no pairs: 'error' is always 1 and every "
                       "field keeps its default"))
      << out;
  // check counts the `and` among the goals that reduced to nothing: the
  // conjunction of its first two goals, which no combination survives.
  ASSERT_EQ(c->program->emptyGoals.size(), 1u);
  EXPECT_EQ(c->program->emptyGoals[0].goal, "(and (ach (heater)) (ach (fan)))");
  CheckResult r = checkProgram(*c->program, {});
  EXPECT_TRUE(has(formatCheck(*c->program, c->sources, r),
                  "test.gapps:7:11: warning: the goal '(and (ach (heater)) (ach (fan)))' reduced to nothing: every "
                  "combination of its goals is unmergeable on the field 'power-mw' (30 and 5)"))
      << formatCheck(*c->program, c->sources, r);
  EXPECT_TRUE(r.anyFinding());
  // With the defmergeability it names, the same program has its pairs and no warning.
  auto fixed = compile(std::string(kPower) + "(defmergeability power-mw (a b) true)\n");
  ASSERT_TRUE(fixed->ok()) << fixed->diags.render();
  EXPECT_EQ(fixed->diags.warningCount(), 0) << fixed->diags.render();
  EXPECT_EQ(fixed->program->pairs.size(), 2u);
}

TEST(Emptied, UnderStrictTheProgramOfNoPairsIsAnError) {
  CompileOptions o;
  o.strict = true;
  auto c = compile(kPower, o);
  EXPECT_FALSE(c->ok());
  EXPECT_TRUE(has(c->diags.render(), "error: the program reduces to no pairs")) << c->diags.render();
}

TEST(Emptied, AFalseDefmergeabilityAndSeveralFieldsAreNamed) {
  auto c = compile(R"((declare-inputs (x (int 8)))
(declare-action-vector (a int) (b bool))
(defmergeability a (u v) (< (abs (- u v)) 2))
(top-goal (and (do a 1) (do a 9) (do b true) (do b false)))
)");
  ASSERT_TRUE(c->ok()) << c->diags.render();
  const std::string out = c->diags.render();
  EXPECT_TRUE(has(out, "test.gapps:4:11: warning: this 'and' reduces to nothing: every combination of its goals is "
                       "unmergeable on the field 'a' (1 and 9)"))
      << out;
  EXPECT_TRUE(has(out, "test.gapps:3:1: note: the defmergeability of 'a' is false for 1 and 9")) << out;
  // The `and` that empties first is the one warned of; its parent's sides are then empty.
  EXPECT_EQ(c->program->emptyGoals.size(), 1u);
  auto two = compile(R"((declare-inputs (x (int 8)))
(declare-action-vector (a int) (b bool))
(top-goal (and (or (do a 1) (do b true)) (and (do a 2) (do b false))))
)");
  ASSERT_TRUE(two->ok()) << two->diags.render();
  EXPECT_TRUE(has(two->diags.render(), "unmergeable on the fields 'a' (1 and 2) and 'b' (true and false)"))
      << two->diags.render();
}

TEST(Emptied, APrioAndsConjunctionIsNamedAsItsOwn) {
  auto c = compile("(declare-inputs (p bool))\n(declare-action-vector (a int))\n(top-goal (prio-and (do a 1) (do a 2)))\n");
  ASSERT_TRUE(c->ok()) << c->diags.render();
  EXPECT_TRUE(has(c->diags.render(), "test.gapps:3:11: warning: the conjunction of the goals of this 'prio-and' "
                                     "reduces to nothing: every combination of its goals is unmergeable on the field "
                                     "'a' (1 and 2)"))
      << c->diags.render();
  EXPECT_EQ(pairs(*c), Strings{"true -> 1"});  // its fallback, the first goal alone
}

TEST(Emptied, AnAndWithSomePairLeftIsNotWarnedOf) {
  auto c = compile(R"((declare-inputs (p bool))
(declare-action-vector (a int))
(top-goal (and (or (do a 1) (do a 2)) (do a 2)))
)");
  ASSERT_TRUE(c->ok()) << c->diags.render();
  EXPECT_EQ(c->diags.warningCount(), 0) << c->diags.render();
  EXPECT_EQ(c->program->pairs.size(), 1u);
}

// ---- rules, functions and constants never used ---------------------------------

const char* kUnused = R"((declare-inputs (x (int 8)) (p bool))
(declare-action-vector (a int) (b int))
(defconst *used* 3)
(defconst *spare* 4)
(defrex (pick one) x)
(defrex (pick two) (+ x 1))
(defrex (half v) (shr v 1))
(defrex (only-in-merge v) (+ v 1))
(defmerge b (u v) (only-in-merge (+ u v)))
(defmergeability b (u v) true)
(defgoalr (ach (go)) (do a (pick one)))
(defgoalr (ach (spare)) (do a *used*))
(defgoalr (and (ach (go)) (ach (stay))) (do a 0))
(top-goal (and (ach (go)) (do b 1) (do b 2)))
)";

TEST(Unused, EachRuleHeadAndConstantNoReductionUsedIsWarnedOfAtItsLine) {
  auto c = compile(kUnused);
  ASSERT_TRUE(c->ok()) << c->diags.render();
  const std::string out = c->diags.render();
  EXPECT_TRUE(has(out, "test.gapps:4:11: warning: the constant '*spare*' is never read")) << out;
  EXPECT_TRUE(has(out, "test.gapps:6:1: warning: the definition '(pick two)' of 'pick' is never used: no call of the "
                       "program matches it first"))
      << out;
  EXPECT_TRUE(has(out, "test.gapps:7:1: warning: the function 'half' is never used: no call of the program reaches it"))
      << out;
  EXPECT_TRUE(has(out, "test.gapps:12:1: warning: the rule for '(ach (spare))' is never used: no goal of the program "
                       "matches it"))
      << out;
  EXPECT_TRUE(has(out, "test.gapps:13:1: warning: the rule for '(and (ach (go)) (ach (stay)))' is never used")) << out;
  EXPECT_TRUE(has(out, "note: (defgoalr HEAD GOAL :unused) keeps a rule without this warning")) << out;
  // Used: a head a call reached, a function called only from a merge function,
  // a constant read only in a rule that is itself unused.
  EXPECT_FALSE(has(out, "'(pick one)'")) << out;
  EXPECT_FALSE(has(out, "only-in-merge")) << out;
  EXPECT_FALSE(has(out, "'*used*'")) << out;
  EXPECT_EQ(c->diags.warningCount(), 5) << out;
  // In source order.
  EXPECT_LT(out.find("*spare*"), out.find("(pick two)"));
  EXPECT_LT(out.find("(pick two)"), out.find("(ach (spare))"));
}

TEST(Unused, ATrailingUnusedSilencesEachOne) {
  std::string text = kUnused;
  auto mark = [&](const std::string& from, const std::string& to) {
    size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
  };
  mark("(defconst *spare* 4)", "(defconst *spare* 4 :unused)");
  mark("(defrex (pick two) (+ x 1))", "(defrex (pick two) (+ x 1) :unused)");
  mark("(defrex (half v) (shr v 1))", "(defrex (half v) (shr v 1) :unused)");
  mark("(defgoalr (ach (spare)) (do a *used*))", "(defgoalr (ach (spare)) (do a *used*) :unused)");
  mark("(defgoalr (and (ach (go)) (ach (stay))) (do a 0))", "(defgoalr (and (ach (go)) (ach (stay))) (do a 0) :unused)");
  auto c = compile(text);
  ASSERT_TRUE(c->ok()) << c->diags.render();
  EXPECT_EQ(c->diags.warningCount(), 0) << c->diags.render();
  // :unused says only that no warning is wanted: a used rule marked so still works.
  auto used = compile("(declare-inputs (x (int 8)))\n(declare-action-vector (a int))\n"
                      "(defgoalr (ach (go)) (do a x) :unused)\n(top-goal (ach (go)))\n");
  ASSERT_TRUE(used->ok()) << used->diags.render();
  EXPECT_EQ(pairs(*used), Strings{"true -> x"});
}

TEST(Unused, UnderStrictAnUnusedRuleIsAnError) {
  CompileOptions o;
  o.strict = true;
  auto c = compile("(declare-inputs (x (int 8)))\n(declare-action-vector (a int))\n"
                   "(defgoalr (ach (spare)) (do a 1))\n(top-goal (do a x))\n",
                   o);
  EXPECT_FALSE(c->ok());
  EXPECT_TRUE(has(c->diags.render(), "test.gapps:3:1: error: the rule for '(ach (spare))' is never used"))
      << c->diags.render();
}

// ---- near misses ----------------------------------------------------------------

const char* kRobot = R"((declare-inputs (range-front (uint 12)) (bumper bool))
(declare-action-vector (left-speed int) (right-speed int))
(defrex (near d) (< range-front d))
(defgoalr (ach (found-line)) (do left-speed 10))
(defgoalr (ach (at ?p) tol) (do right-speed tol))
)";

std::string robot(const std::string& top) { return std::string(kRobot) + top + "\n"; }

TEST(NearMiss, AGoalNoRuleMatchesNamesTheNearestRuleHead) {
  auto c = compile(robot("(top-goal (or (ach (find-line)) (ach (at door1)) (ach (at door1) [1])))"));
  ASSERT_TRUE(c->ok()) << c->diags.render();
  const std::string out = c->diags.render();
  EXPECT_TRUE(has(out, "test.gapps:6:15: warning: no rule matches the goal '(ach (find-line))'; did you mean '(ach "
                       "(found-line))'?"))
      << out;
  EXPECT_TRUE(has(out, "test.gapps:4:1: note: the rule for '(ach (found-line))' is here")) << out;
  // A rule of its name that does not match says why.
  EXPECT_TRUE(has(out, "warning: no rule matches the goal '(ach (at door1))'; the rule for '(ach (at ?p) tol)' has "
                       "its name, but it takes 1 Rex argument and the goal gives 0"))
      << out;
  auto maint = compile(robot("(top-goal (or (maint (found-line)) (ach (at door1) [1])))"));
  EXPECT_TRUE(has(maint->diags.render(), "the rule for '(ach (found-line))' has its name, but it is a rule for an "
                                         "'ach' goal"))
      << maint->diags.render();
}

TEST(NearMiss, UnknownNamesFunctionsFieldsFormsAndTypes) {
  auto name = compile(robot("(top-goal (if (< rang-front 30) (do left-speed 0)))"));
  EXPECT_TRUE(has(name->diags.render(), "test.gapps:6:18: error: unknown name 'rang-front': not an input, constant or "
                                        "Rex parameter in scope; did you mean 'range-front'?"))
      << name->diags.render();
  auto fn = compile(robot("(top-goal (if (nearr 30) (do left-speed 0)))"));
  EXPECT_TRUE(has(fn->diags.render(), "unknown function 'nearr': not a built-in operator or a defrex; did you mean "
                                      "'near'?"))
      << fn->diags.render();
  auto field = compile(robot("(top-goal (do left-sped 0))"));
  EXPECT_TRUE(has(field->diags.render(), "unknown action field 'left-sped' (fields: 'left-speed', 'right-speed'); did "
                                         "you mean 'left-speed'?"))
      << field->diags.render();
  auto form = compile(robot("(top-goal (ahc (found-line)))"));
  EXPECT_TRUE(has(form->diags.render(), "unknown goal form 'ahc': expected do, and, or, not, if, ach, maint, prio or "
                                        "prio-and; did you mean 'ach'?"))
      << form->diags.render();
  auto type = compile("(declare-inputs (x boool))\n(declare-action-vector (a int))\n(top-goal (do a 1))\n");
  EXPECT_TRUE(has(type->diags.render(), "unknown type 'boool': expected bool, int, (int N), (uint N); did you mean "
                                        "'bool'?"))
      << type->diags.render();
  auto top = compile(robot("(top-goal (do left-speed 0))\n(defgaolr (ach (x)) (do left-speed 1))"));
  EXPECT_TRUE(has(top->diags.render(), "did you mean 'defgoalr'?")) << top->diags.render();
}

// ---- a field read where it cannot be: one wording everywhere --------------------

TEST(FieldRead, EveryPlaceANameIsLookedUpSaysItIsAnActionFieldAndHowToRememberIt) {
  const std::string says = "'left-speed' is an action field: fields are outputs and cannot be read here";
  const std::string how =
      "note: to remember its value, declare a state and set it in a defnext, as in (declare-state (last-left-speed "
      "int)) (defnext last-left-speed left-speed), then read 'last-left-speed'";
  const char* places[] = {
      "(top-goal (if (< left-speed 30) (do right-speed 0)))",             // a condition
      "(top-goal (do right-speed (+ left-speed 1)))",                     // a do value
      "(defrex (twice v) (+ v v))\n(top-goal (do right-speed (twice left-speed)))",  // a defrex call's argument
      "(defrex (slower) (- left-speed 10))\n(top-goal (do right-speed (slower)))",   // a defrex body
      "(defmerge right-speed (u v) (+ u left-speed))\n(top-goal (do right-speed 1))",  // a merge function
  };
  for (const char* p : places) {
    auto c = compile(robot(p));
    EXPECT_FALSE(c->ok()) << p;
    EXPECT_TRUE(has(c->diags.render(), says)) << p << "\n" << c->diags.render();
    EXPECT_TRUE(has(c->diags.render(), how)) << p << "\n" << c->diags.render();
  }
  // The lookup itself (ir/names.h), as both the front end and the lowering ask it.
  auto c = compile(robot("(top-goal (do left-speed 1))"));
  ASSERT_TRUE(c->ok()) << c->diags.render();
  const Module& m = *c->program->module;
  EXPECT_TRUE(lookupRexName(m, "range-front", {}).ok());
  EXPECT_EQ(lookupRexName(m, "left-speed", {}).kind, RexNameKind::Field);
  EXPECT_EQ(lookupRexName(m, "left-speed", {}).error, says);
  RexNameScope body;
  body.fields = RexNameScope::Fields::AtCall;  // a defrex body: decided at each call
  EXPECT_TRUE(lookupRexName(m, "left-speed", body).ok());
  RexNameScope next;
  next.fields = RexNameScope::Fields::Yes;  // a defnext
  EXPECT_TRUE(lookupRexName(m, "left-speed", next).ok());
  // A string field is remembered by a bool state of a comparison: the note says so.
  auto s = compile("(declare-inputs (x (int 8)))\n(declare-action-vector (speech string))\n"
                   "(top-goal (if (= speech \"hi\") (do speech \"yo\")))\n");
  EXPECT_TRUE(has(s->diags.render(), "'speech' is an action field: fields are outputs and cannot be read here"))
      << s->diags.render();
  EXPECT_TRUE(has(s->diags.render(), "to remember what it was, declare a state and set it in a defnext, as in "
                                     "(declare-state (last-speech bool)) (defnext last-speech (= speech \"...\"))"))
      << s->diags.render();
}

// ---- a bracket error ends the file's errors there -------------------------------

TEST(Brackets, ADroppedCloseIsOneErrorAtTheLineIndentedAsIfItHadClosed) {
  auto c = compile(R"((module robot)
(declare-inputs (range-front (uint 12)) (bumper bool))
(declare-action-vector (left-speed int) (right-speed int))

(defgoalr (ach (cruise))
  (and (do left-speed 100)
       (do right-speed 100)))

(defgoalr (ach (avoid))
  (if (< range-front 30)
      (and (do left-speed -50)
           (do right-speed 50)
      (ach (cruise))))

(defgoalr (ach (safe))
  (if bumper
      (and (do left-speed 0) (do right-speed 0))
      (ach (avoid))))

(top-goal (ach (safe)))
)");
  EXPECT_EQ(c->diags.errorCount(), 1) << c->diags.render();
  const std::string out = c->diags.render();
  EXPECT_TRUE(has(out, "test.gapps:13:7: error: unterminated list: a ')' is probably missing before this line: it "
                       "starts no further right than the '(' of 'and' at 11:7, which is still open here"))
      << out;
  EXPECT_TRUE(has(out, "test.gapps:11:7: note: the '(' of 'and' opened here")) << out;
  EXPECT_TRUE(has(out, "test.gapps:9:1: note: so the '(' of 'defgoalr' opened here is never closed: the file ends "
                       "inside it"))
      << out;
  EXPECT_FALSE(has(out, "top-goal")) << out;  // no cascade
  // A list left open on the last line has no later line to suggest: the list and the end.
  auto last = compile("(declare-inputs (x (int 8)))\n(declare-action-vector (a int))\n(top-goal (or (do a 1)\n");
  EXPECT_EQ(last->diags.errorCount(), 1) << last->diags.render();
  EXPECT_TRUE(has(last->diags.render(), "test.gapps:3:11: error: unterminated list: the '(' of 'or' opened here is "
                                        "never closed"))
      << last->diags.render();
  // A close of the wrong kind stops there too: the list it cut short is not checked.
  auto wrong = compile("(declare-inputs (x (int 8)))\n(declare-action-vector (a int))\n(top-goal (do a [+ x 1)))\n");
  EXPECT_EQ(wrong->diags.errorCount(), 1) << wrong->diags.render();
}

TEST(Brackets, AWellFormedFileIndentedOddlyIsNotAnError) {
  // The indentation is read only to explain a list never closed.
  auto c = compile("(declare-inputs (x (int 8)))\n(declare-action-vector (a int))\n(top-goal\n(do a\nx))\n");
  EXPECT_TRUE(c->ok()) << c->diags.render();
}

// ---- the listing: the fields a pair sets, merger leaves named one way -----------

TEST(Listing, APairShowsTheFieldsItSetsAndAllFieldsShowsEvery) {
  auto c = compile("(declare-inputs (p bool))\n(declare-action-vector (a int) (b int) (c int))\n"
                   "(top-goal (or (if p (do b 1)) (and (do a 2) (do c 3)) (not (do a 1))))\n");
  ASSERT_TRUE(c->ok()) << c->diags.render();
  const std::string text = printProgram(*c->program, c->sources);
  EXPECT_TRUE(has(text, "[0] p -> b=1  ;")) << text;
  EXPECT_TRUE(has(text, "[1] true -> a=2 c=3  ;")) << text;
  PrintOptions all;
  all.allFields = true;
  const std::string full = printProgram(*c->program, c->sources, all);
  EXPECT_TRUE(has(full, "[0] p -> a=_ b=1 c=_  ;")) << full;
}

TEST(Listing, AMergerUnitsSharedSubexpressionIsDefinedUnderItsProductInTheLeavesNames) {
  // Four parts (the first two goals, of two pairs each, are crossed into one)
  // whose last does not always set power-mw: the fold of the first three is
  // used twice, so it is a definition, in the leaves' names, under the product.
  std::string text = "(declare-inputs (a (int 8)) (b (int 8)) (c (int 8)) (d (int 8)))\n"
                     "(declare-action-vector (fa int) (fb int) (fc int) (fd int) (fe int) (power-mw int))\n"
                     "(defmergeability power-mw (x y) true)\n(defmerge power-mw (x y) (+ x y))\n";
  const char* goal[] = {"a", "b", "c", "e"};
  const char* input[] = {"a", "b", "c", "c"};
  for (int k = 0; k < 4; ++k)
    text += std::string("(defgoalr (ach (g") + goal[k] + ")) (if (< " + input[k] + " " + std::to_string(k) +
            ") (and (do f" + goal[k] + " 1) (do power-mw " + input[k] + ")) (and (do f" + goal[k] +
            " 2) (do power-mw " + std::to_string(k + 3) + "))))\n";
  text += "(defgoalr (ach (gd)) (if (< d 0) (and (do fd 1) (do power-mw d)) (do fd 2)))\n"
          "(top-goal (and (ach (ga)) (ach (gb)) (ach (gc)) (ach (ge)) (ach (gd))))\n";
  auto c = compile(text);
  ASSERT_TRUE(c->ok()) << c->diags.render();
  ASSERT_TRUE(c->program->factored());
  const std::string out = printProgram(*c->program, c->sources);
  EXPECT_FALSE(has(out, "chosen")) << out;
  const std::string fold = " = (+ (+ part1.power-mw part2.power-mw) part3.power-mw)\n";
  const size_t def = out.find(fold);
  ASSERT_NE(def, std::string::npos) << out;
  const size_t line = out.rfind('\n', def) + 1;
  EXPECT_EQ(out.substr(line, 3), "  t") << out;  // indented: under the product, after its parts
  EXPECT_LT(out.find("part 4:"), line) << out;
  const std::string name = out.substr(line + 2, def - line - 2);
  EXPECT_TRUE(has(out, "merge power-mw = (if part4.power-mw? (+ " + name + " part4.power-mw) " + name + ")")) << out;
}

}  // namespace
