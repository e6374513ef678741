// The front end's state and passes (internal to compiler/frontend/): one
// FrontEnd per file read, its members in three files by job:
//
//   frontend.cpp      files, includes and the two passes over the forms
//   declarations.cpp  module, inputs, fields, constants, defrex, defgoalr, merges, top-goal
//   state.cpp         declare-state and defnext (LANGUAGE.md, "State")
//   syntax.cpp        the syntax of patterns, Rex expressions and goals, to template terms
//                     and goal trees (ir/goal.h)
#pragma once

#include <map>
#include <set>
#include <string>
#include <vector>

#include "frontend/sexpr.h"
#include "ir/module.h"
#include "ir/names.h"
#include "support/source.h"

namespace gapps::front {

// Variables and Rex parameters of one rule or function, numbered from 0.
struct Scope {
  std::map<std::string, int> vars;    // ?x -> template variable
  std::map<std::string, int> params;  // Rex parameter -> template variable
  int next = 0;
  int var(const std::string& n) {
    auto it = vars.find(n);
    if (it != vars.end()) return it->second;
    vars[n] = next;
    return next++;
  }
  int param(const std::string& n) {
    params[n] = next;
    return next++;
  }
};

class FrontEnd {
public:
  FrontEnd(SourceManager& sm, TermArena& ta, DiagEngine& d) : sm_(sm), terms_(ta), diags_(d) {}

  // Reads the forms of file mainFile (named path) and its includes into the Module.
  Module run(int mainFile, const std::string& path);
  static int readFile(const std::string& path, SourceManager& sm, DiagEngine& diags, const Loc& from);

private:
  // ---- files and passes (frontend.cpp) ---------------------------------------
  static std::string canonical(const std::string& p);
  void expand(int file, std::vector<const SExpr*>& out, std::vector<std::string>& stack);
  void pass1(const std::vector<const SExpr*>& forms);
  void pass2(const std::vector<const SExpr*>& forms);

  // ---- declarations (declarations.cpp) ---------------------------------------
  bool checkName(const SExpr* e, const char* what);
  bool parseType(const SExpr* t, TypeSpec& out, bool allowString);
  void declareInputs(const SExpr* f);
  void declareFields(const SExpr* f);
  bool parseDefault(const SExpr* v, FieldDecl& fd);
  void defconst(const SExpr* f);
  // The value of the constant `name`, marked read (the reducer warns of one
  // never read); nullptr if there is none.
  const Term* readConst(const std::string& name);
  // A form ending in `:unused` (docs/language.md): true, *n its size without it.
  static bool trailingUnused(const SExpr* f, size_t* n);
  static bool mentions(const SExpr* e, const std::string& name);
  void defrex(const SExpr* f);
  bool parseHead(const SExpr* h, Scope& scope, GoalHead& out);
  void defgoalr(const SExpr* f);
  void defmergeFn(const SExpr* f, bool isMerge);
  void topGoal(const SExpr* f);

  // ---- state (state.cpp) -------------------------------------------------------
  void declareState(const SExpr* f);
  bool parseInit(const SExpr* v, StateDecl& sd);
  // A state's name against every other kind of name (after pass 1).
  bool stateNameFree(const SExpr* name);
  void defnext(const SExpr* f);
  // Every state has its defnext (after pass 2).
  void checkDefnexts();

  // ---- syntax of patterns, Rex and goals (syntax.cpp) ------------------------
  int fieldRef(const SExpr* e);
  const Term* normalizePattern(const Term* p);
  const Term* stringTerm(const SExpr* e);
  const Term* pattern(const SExpr* e, Scope& scope);
  const Term* rex(const SExpr* e, Scope& scope);
  const Term* callArg(const SExpr* e, Scope& scope);
  // A symbol bound in this scope: a ?variable, a Rex parameter or a defconst
  // (its value); nullptr for any other symbol.
  const Term* boundSymbol(const SExpr* e, Scope& scope);
  // The scope of a name read in Rex (ir/names.h): the parameters here and the defrex names.
  RexNameScope nameScope(const Scope& s) const;
  const Goal* goal(const SExpr* e, Scope& scope);

  SourceManager& sm_;
  // The s-expressions live only as long as the front end: the Module holds terms,
  // goals and strings, never an SExpr, so they are freed before the reduction starts
  // (O(source size), tens of bytes a node: memory the reduction then reuses
  // instead of faulting in; bench/results/history.md).
  SExprArena sarena_;
  TermArena& terms_;
  DiagEngine& diags_;
  Module mod_;
  std::map<std::string, ConstDecl> consts_;
  std::set<std::string> rexNames_;
  std::set<std::string> included_;
  bool sawTopGoal_ = false;
  bool broken_ = false;  // a file read had a bracket error (readForms): no form is checked
  // Where the Rex expression being read stands: what it may read (fields in
  // a defnext; ?variables not there) and what a defrex body records.
  enum class RexContext { Goal, Defrex, Defnext };
  RexContext rexCtx_ = RexContext::Goal;
  RexDef* rexDef_ = nullptr;  // the defrex whose body is being read
  std::vector<const SExpr*> stateForms_;  // pass 1: read once every constant is known
  std::map<std::string, Loc> defnextSeen_;  // state -> its defnext
  std::set<std::string> refusedStates_;     // declared with an error: their defnext is not one more
};

}  // namespace gapps::front
