// Random and benchmark Gapps programs, deterministic per seed.
//
// One generator serves the property test (tests/unit/property_test.cpp), the
// reduction benchmark (bench/reduce.bench.sh) and the `gapps-gen` CLI:
//   - Kind::Random: a small, valid program over a few bool and (int N)/(uint N)
//     inputs and 1-3 fields, using every goal form. Besides its text, it is
//     returned as a model (RandomProgram) so that a test can interpret the
//     goals itself, independently of the compiler;
//   - Kind::State: a random program as above with state (LANGUAGE.md,
//     "State"): one to three registers, each a timer, a latch, a counter, an
//     efference copy of a field or a general expression, read by the goals,
//     defrex and merge bodies like inputs, and a defnext each that may read
//     the action fields (directly, never through a defrex); the property test
//     runs it as sequences of steps;
//   - Kind::BenchRules / BenchDeep / BenchWide: large programs whose reduced
//     size grows linearly with `size` (about `size` pairs): many rules, deep
//     chains of rule applications, wide conjunctions.
//
// Restrictions of the random kind, which keep an independent interpreter small
// (the property test relies on them):
//   - the rules are acyclic: a predicate's rules refer only to predicates of a
//     deeper level, so every reduction terminates well within --max-depth;
//   - every ach/maint goal is ground when it is reduced (after the caller's
//     bindings), except the "binder" goals (ach (pick-obj ?v)) / (ach (pick-num ?v)):
//     they stand only as the left operand of an `and` that opens a rule body,
//     and their rules are all ground facts, so ?v is bound by unification with a
//     fact's head before the rest of the body is reduced;
//   - compile-time variables have a sort: obj (the symbols oa ob oc, used for
//     defrex dispatch and pattern arguments) or num (the integers of kNums, also
//     usable as Rex constants); Rex parameters are integers;
//   - every defrex family ends with a catch-all head, and each head's body
//     mentions all of its Rex parameters (so a plain symbol is never a constant);
//   - Rex value ranges are tracked while generating so that no intermediate needs
//     more than about 40 bits (LANGUAGE.md refuses more than 64).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace gapps::gen {

enum class Kind { Random, BenchRules, BenchDeep, BenchWide, Factor, BenchFactor, BenchMerge, State };

// "random", "bench-rules", "bench-deep", "bench-wide", "factor", "bench-factor", "bench-merge", "state";
// nullopt if unknown.
std::optional<Kind> parseKind(const std::string& s);

struct Options {
  uint64_t seed = 1;
  int size = 3;  // Random: 1..6, the number of predicate levels and their width; Bench*: about the pairs produced
  Kind kind = Kind::Random;
};

// The program text for any kind.
std::string generate(const Options& o);

// Conjunctions over separately controlled fields (gen_factor.cpp): bench-factor,
// `m` independent goals of 4 alternatives each; factor, a seeded mix of every
// case the factoring of an `and` must get right, coupled ones included.
std::string benchFactor(uint64_t seed, int m);
std::string benchMerge(uint64_t seed, int m);
std::string randomFactor(uint64_t seed, int size);

// ---- the model of a random program ------------------------------------------

enum class Sort { Obj, Num };
enum class Type { Bool, Int, Str };

// A compile-time argument: a constant symbol, an integer, or a variable `?name`.
struct Atom {
  enum Kind { Sym, Int, Var } kind = Sym;
  std::string name;   // Sym: the symbol; Var: the name without '?'
  int64_t value = 0;  // Int
  bool operator==(const Atom& o) const { return kind == o.kind && name == o.name && value == o.value; }
};

struct Rex;
using RexP = std::shared_ptr<const Rex>;

// A run-time expression.
struct Rex {
  enum Kind {
    IntLit,   // ival; `bang`: written !ival
    BoolLit,  // ival 0/1; `intForm`: written as the literal 0/1 (or !0/!1 with bang)
    StrLit,   // text
    Input,    // index into inputs
    Const,    // text: a defconst name
    Param,    // text: a Rex parameter of the enclosing rule, defrex or merge body
    Var,      // text: a compile-time variable of sort num (stands for its integer)
    Op,       // text: the operator; args; shift for shl/shr
    Call,     // index: the defrex family; callArgs
    State,    // index into states (its current value); text: its name
    Field,    // index into fields: the action as stored this step (defnext bodies only); text: its name
  } kind = IntLit;
  int64_t ival = 0;
  bool bang = false;
  bool intForm = false;
  std::string text;
  int index = 0;
  int shift = 0;
  std::vector<RexP> args;
  struct CallArg {
    bool rex = false;  // a Rex parameter position (else a dispatch position)
    Atom atom;
    RexP expr;
  };
  std::vector<CallArg> callArgs;
};

struct Pattern {
  bool negated = false;  // (not P)
  std::string pred;
  bool bare = false;      // arity 0 written as the symbol alone
  std::vector<Atom> args;
};

struct Goal;
using GoalP = std::shared_ptr<const Goal>;

struct Goal {
  enum Kind { Do, And, Or, Not, If, Ach, Maint, Prio, PrioAnd } kind = Do;
  int field = 0;             // Do
  bool fieldByIndex = false; // Do: written as the 0-based position
  RexP value;                // Do
  RexP cond;                 // If
  std::vector<GoalP> kids;   // And/Or/Prio/PrioAnd: n-ary; Not: 1; If: 1 or 2
  Pattern pat;               // Ach/Maint
  std::vector<RexP> args;    // Ach/Maint: Rex arguments
};

struct Head {
  bool maint = false;
  Pattern pat;
  std::vector<std::string> params;  // Rex parameters (integers)
};

struct Rule {
  std::vector<Head> heads;  // 1, or 2 for a conjunctive head
  GoalP body;
  // Variables of the body that no head mentions (bound by a binder goal), with
  // their sort: the rule holds for every grounding of them.
  std::vector<std::pair<std::string, Sort>> bodyVars;
};

struct RexHead {
  std::vector<Atom> args;  // dispatch positions: constant or variable; parameter positions: Sym (the name)
  RexP body;
};

struct RexFamily {
  std::string name;
  Type result = Type::Int;
  std::vector<bool> isParam;  // per position
  std::vector<RexHead> heads; // source order; the last is the catch-all
};

struct InputSpec {
  std::string name;
  Type type = Type::Int;  // Bool or Int
  int width = 8;
  bool isSigned = true;
};

struct FieldSpec {
  std::string name;
  Type type = Type::Int;
  int width = 16;
  bool isSigned = true;
  bool writeDefault = false;  // emit :default
  int64_t dflt = 0;           // Int/Bool
  std::string dfltStr;        // Str
  std::vector<std::string> strings;  // Str: the literals the generator may use
  std::vector<int64_t> preferred;    // Int: the constants `do` mostly gives it
};

// A register (Kind::State): its type (Bool or Int), :init, and defnext.
struct StateSpec {
  std::string name;
  Type type = Type::Int;
  int width = 4;
  bool isSigned = false;
  int64_t init = 0;
  bool writeInit = false;  // emit :init
  std::string kind;        // timer, latch, counter, copy or expression (for the test's counts)
  RexP next;
};

struct RandomProgram {
  std::vector<InputSpec> inputs;
  std::vector<FieldSpec> fields;
  std::vector<StateSpec> states;  // Kind::State only
  std::vector<std::pair<std::string, int64_t>> consts;
  std::vector<RexFamily> families;
  std::vector<Rule> rules;      // single and conjunctive heads, in source order
  std::vector<RexP> mergeability;  // per field, null: default; body over params v1 v2
  std::vector<RexP> merge;         // per field, null: default
  GoalP top;
};

// The objects and numbers compile-time variables range over.
extern const std::vector<std::string> kObjs;
extern const std::vector<int64_t> kNums;

RandomProgram generateRandom(uint64_t seed, int size);
// Kind::State's program: the random kind with registers.
RandomProgram generateRandomState(uint64_t seed, int size);

// Text of a random program; with `topOverride`, that goal text replaces the top goal.
std::string render(const RandomProgram& p, const std::string* topOverride = nullptr);

// Substitution used while rendering: a compile-time variable (isVar) or a Rex
// parameter's replacement text, or nullopt to leave the name as it is.
using Subst = std::function<std::optional<std::string>(const std::string& name, bool isVar)>;
std::string renderGoal(const RandomProgram& p, const Goal& g, const Subst& s);
std::string renderRex(const RandomProgram& p, const Rex& r, const Subst& s);
std::string renderAtom(const Atom& a, const Subst& s);
std::string renderPattern(const Pattern& pat, const Subst& s);

}  // namespace gapps::gen
