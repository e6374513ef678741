// The checked program: declarations, rules and the top goal of a .gapps file.
//
// The front end (frontend.cpp) builds a Module from the s-expressions of a file
// and the files it includes. Goals are trees of the goal IR (goal.h), which the
// Module owns; patterns and Rex expressions are Terms (term.h). Compile-time
// variables of a rule are template-local (0..nvars-1) and are renamed apart at
// each use (TermArena::instantiate, GoalArena::instantiate). A rule's Rex
// parameters are template variables too, bound to the caller's Rex expressions
// when the rule is applied, so one substitution mechanism serves both.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "ir/expr.h"
#include "ir/goal.h"
#include "ir/term.h"
#include "support/source.h"

namespace gapps {

struct TypeSpec {
  VType kind = VType::Int;
  int width = 16;
  bool isSigned = true;
  ValueType valueType() const {
    if (kind == VType::Bool) return ValueType::boolean();
    if (kind == VType::Str) return ValueType::string();
    return ValueType::declared(width, isSigned);
  }
  std::string str() const;
};

struct InputDecl {
  std::string name;
  TypeSpec type;
  Loc loc;
};

struct FieldDecl {
  std::string name;
  TypeSpec type;
  Loc loc;
  i128 dflt = 0;             // int and bool fields
  std::string dfltString;    // string fields
};

// (declare-state (NAME TYPE [:init VALUE]) ...) and its (defnext NAME REX):
// a register of the perception component (LANGUAGE.md, "State"). The body is
// a ground Rex term (no ?variable: the front end refuses one), lowered after
// the goals (reduce/finish.h) to the node Program::next holds.
struct StateDecl {
  std::string name;
  TypeSpec type;
  Loc loc;
  i128 init = 0;               // bool: 0/1
  const Term* next = nullptr;  // the defnext's Rex body; nullptr only after an error
  Loc nextLoc;                 // the defnext form
};

struct ConstDecl {
  std::string name;
  const Term* value;  // Int term, or the symbol true/false
  Loc loc;
  bool unusedOk = false;  // written `:unused`: no warning if it is never read
  bool read = false;      // the front end substituted it somewhere
};

// (defrex (NAME ARG...) BODY)
struct RexDef {
  std::string name;
  std::vector<const Term*> args;  // template terms; Rex parameters are template variables
  std::vector<bool> isParam;      // args[i] is a Rex parameter (bound to the caller's expression)
  const Term* body;
  int nvars;
  Loc loc;
  std::string headText;
  bool unusedOk = false;  // written `:unused`: no warning if no call reaches it
  // The first place the body names something that is both an action field and
  // a defconst (the constant was substituted): an error where a defnext calls
  // it (LANGUAGE.md), invalid if none.
  Loc fieldConstClash;
  std::string fieldConstName;
};

// A goal head: (ach PAT PARAMS) or (maint PAT PARAMS).
struct GoalHead {
  bool maint = false;
  const Term* pattern;
  std::vector<int> params;  // template variable of each Rex parameter
};

struct GoalRule {
  std::vector<GoalHead> heads;  // one, or two for a conjunctive head
  const Goal* body;
  int nvars;
  Loc loc;
  std::string headText;
  bool unusedOk = false;  // written `:unused`: no warning if no goal uses it
};

// (defmergeability FIELD (v1 v2) BODY) and (defmerge FIELD (v1 v2) BODY):
// the body is a template with v1 = variable 0, v2 = variable 1.
struct MergeDef {
  const Term* body = nullptr;
  int nvars = 2;
  Loc loc;
};

struct Module {
  std::string name;
  Loc nameLoc;
  std::string mainFile;
  std::vector<InputDecl> inputs;
  std::vector<FieldDecl> fields;
  std::vector<StateDecl> states;  // declaration order, over every declare-state form
  std::map<std::string, ConstDecl> consts;
  std::map<std::string, std::vector<RexDef>> rexdefs;  // by name, in source order
  std::vector<GoalRule> rules;                         // single heads, source order
  std::vector<GoalRule> conjRules;                     // conjunctive heads, source order
  std::vector<MergeDef> mergeability;                  // per field (body null: default)
  std::vector<MergeDef> merge;
  // Each string literal's first place in the source (all files): the order of
  // the string tables, independent of the order the reduction meets them.
  std::map<std::string, Loc> stringFirst;
  const Goal* topGoal = nullptr;
  // The goals of the rules and the top goal (the reducer makes its own).
  std::unique_ptr<GoalArena> goals = std::make_unique<GoalArena>();
  int topVars = 0;
  Loc topLoc;

  int fieldIndex(const std::string& n) const;
  int inputIndex(const std::string& n) const;
  int stateIndex(const std::string& n) const;
  bool hasState() const { return !states.empty(); }
};

}  // namespace gapps
