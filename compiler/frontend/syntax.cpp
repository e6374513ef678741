// The front end's syntax checks: patterns, Rex expressions and goals checked
// for shape (arity, known names) and converted to template terms and goal trees
// (frontend_impl.h).
#include <fmt/format.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "frontend/frontend_impl.h"
#include "ir/names.h"
#include "ir/ops.h"
#include "support/suggest.h"

namespace gapps::front {

int FrontEnd::fieldRef(const SExpr* e) {
  if (e->kind == SExprKind::Int) {
    if (e->ival < 0 || e->ival >= static_cast<i128>(mod_.fields.size())) {
      diags_.error(e->loc, fmt::format("field index {} out of range: the action vector has {} fields", toString(e->ival),
                                       mod_.fields.size()));
      return -1;
    }
    return static_cast<int>(e->ival);
  }
  if (e->isSym()) {
    int i = mod_.fieldIndex(e->text);
    if (i >= 0) return i;
    if (int si = mod_.stateIndex(e->text); si >= 0) {
      diags_.error(e->loc,
                   fmt::format("'{}' is a state, not an action field: a state takes its next value from its "
                               "'defnext' alone",
                               e->text),
                   {{mod_.states[static_cast<size_t>(si)].loc, "the state is declared here"}});
      return -1;
    }
    std::string names;
    std::vector<std::string> fields;
    for (const auto& fd : mod_.fields) {
      names += (names.empty() ? "'" : ", '") + fd.name + "'";
      fields.push_back(fd.name);
    }
    diags_.error(e->loc, fmt::format("unknown action field '{}' (fields: {}){}", e->text, names.empty() ? "none" : names,
                                     didYouMean(e->text, fields)));
    return -1;
  }
  diags_.error(e->loc, fmt::format("expected an action field name or index, found '{}'", toString(e)));
  return -1;
}

// Double negation cancels in patterns: (not (not P)) is P.
const Term* FrontEnd::normalizePattern(const Term* p) {
  while (p->head() == "not" && p->size() == 2 && p->kids[1]->head() == "not" && p->kids[1]->size() == 2)
    p = p->kids[1]->kids[1];
  return p;
}

// A string literal, its first place in the source recorded: the string tables
// of the fields are in that order (Module::stringFirst), whatever order the
// reduction lowers them in.
const Term* FrontEnd::stringTerm(const SExpr* e) {
  auto [it, fresh] = mod_.stringFirst.emplace(e->text, e->loc);
  if (!fresh && e->loc < it->second) it->second = e->loc;
  return terms_.str(e->text, e->loc);
}

const Term* FrontEnd::pattern(const SExpr* e, Scope& scope) {
  switch (e->kind) {
    case SExprKind::Int: return terms_.integer(e->ival, e->loc);
    case SExprKind::String: return stringTerm(e);
    case SExprKind::Symbol:
      if (e->text[0] == '?') return terms_.var(scope.var(e->text), terms_.intern(e->text), e->loc);
      return terms_.sym(e->text, e->loc);
    case SExprKind::List: {
      std::vector<const Term*> kids;
      for (const SExpr* k : e->kids) kids.push_back(pattern(k, scope));
      return terms_.list(std::move(kids), e->loc, e->square);
    }
  }
  return nullptr;
}

const Term* FrontEnd::boundSymbol(const SExpr* e, Scope& scope) {
  const std::string& n = e->text;
  if (n[0] == '?') {
    if (rexCtx_ == RexContext::Defnext) {
      diags_.error(e->loc, fmt::format("compile-time variable '{}' in a 'defnext': a next value is one run-time "
                                       "expression, and nothing binds a variable there",
                                       n));
      return terms_.integer(0, e->loc);
    }
    return terms_.var(scope.var(n), terms_.intern(n), e->loc);
  }
  if (auto it = scope.params.find(n); it != scope.params.end()) return terms_.var(it->second, terms_.intern(n), e->loc);
  if (const Term* v = readConst(n)) {
    if (int fi = mod_.fieldIndex(n); fi >= 0) {
      // In a defnext a field's name reads the field: a constant of that name
      // too is ambiguous there (LANGUAGE.md), where everywhere else the
      // constant is meant (fields are no values outside a defnext).
      if (rexCtx_ == RexContext::Defnext) {
        diags_.error(e->loc,
                     fmt::format("'{}' is both an action field and a constant: a 'defnext' reads fields by name, "
                                 "so rename one of them",
                                 n),
                     {{mod_.fields[static_cast<size_t>(fi)].loc, "the field is declared here"},
                      {mod_.consts.at(n).loc, "the constant is defined here"}});
        return terms_.integer(0, e->loc);
      }
      if (rexCtx_ == RexContext::Defrex && rexDef_ && !rexDef_->fieldConstClash.valid()) {
        rexDef_->fieldConstClash = e->loc;
        rexDef_->fieldConstName = n;
      }
    }
    return v->kind == TermKind::Int ? terms_.integer(v->ival, e->loc) : terms_.sym(*v->name, e->loc);
  }
  return nullptr;
}

// A Rex expression: shape checked, parameters and ?variables made template
// variables, constants substituted. Returns a term even after an error (a
// placeholder 0) so that checking goes on.
const Term* FrontEnd::rex(const SExpr* e, Scope& scope) {
  switch (e->kind) {
    case SExprKind::Int: return terms_.integer(e->ival, e->loc);
    case SExprKind::String: return stringTerm(e);
    case SExprKind::Symbol: {
      const std::string& n = e->text;
      if (const Term* b = boundSymbol(e, scope)) return b;
      if (n == "error" && rexCtx_ == RexContext::Defnext) {
        diags_.error(e->loc, "'error' cannot be read in a 'defnext': it is an output of the circuit, and a "
                             "defnext reads the inputs, the states and the action fields");
        return terms_.integer(0, e->loc);
      }
      // The one lookup of a name read in Rex (ir/names.h), as the lowering does after expansion.
      RexNameLookup l = lookupRexName(mod_, n, nameScope(scope));
      if (l.ok()) return terms_.sym(n, e->loc);
      diags_.error(e->loc, l.error, l.notes);
      return terms_.integer(0, e->loc);
    }
    case SExprKind::List: {
      if (e->size() == 0 || !e->kids[0]->isSym() || e->square) {
        diags_.error(e->loc, fmt::format("expected a Rex expression (an operator or function call), found '{}'", toString(e)));
        return terms_.integer(0, e->loc);
      }
      const std::string& op = e->kids[0]->text;
      int argc = static_cast<int>(e->size()) - 1;
      const RexOpInfo* b = findRexOp(op);  // the operator table, ir/ops.h
      if (b) {
        if (argc < b->minArgs || (b->maxArgs >= 0 && argc > b->maxArgs)) {
          std::string want = b->maxArgs < 0 ? fmt::format("at least {}", b->minArgs)
                             : b->minArgs == b->maxArgs ? std::to_string(b->minArgs)
                                                        : fmt::format("{} or {}", b->minArgs, b->maxArgs);
          diags_.error(e->loc, fmt::format("'{}' takes {} operand{}, given {}", op, want,
                                           want == "1" ? "" : "s", argc));
          return terms_.integer(0, e->loc);
        }
      } else if (!rexNames_.count(op)) {
        if (goalFormOf(op) && op != "and" && op != "or" && op != "not" && op != "if")
          diags_.error(e->loc, fmt::format("'{}' is a goal form, not a Rex expression", op));
        else
          diags_.error(e->kids[0]->loc, unknownFunctionMessage(op, nameScope(scope)));
        return terms_.integer(0, e->loc);
      }
      std::vector<const Term*> kids = {terms_.sym(op, e->kids[0]->loc)};
      bool isCall = !b;
      for (size_t i = 1; i < e->size(); ++i)
        kids.push_back(isCall ? callArg(e->kids[i], scope) : rex(e->kids[i], scope));
      return terms_.list(std::move(kids), e->loc);
    }
  }
  return nullptr;
}

// An argument of a defrex call is matched against the function's heads, so it
// may be a compile-time term (a place such as door1) as well as a Rex
// expression; only names bound in this scope are substituted here.
const Term* FrontEnd::callArg(const SExpr* e, Scope& scope) {
  if (e->isSym()) {
    if (const Term* b = boundSymbol(e, scope)) return b;
    return terms_.sym(e->text, e->loc);
  }
  if (e->isList() && !e->square && e->size() > 0 && e->kids[0]->isSym() &&
      (findRexOp(e->kids[0]->text) || rexNames_.count(e->kids[0]->text)))
    return rex(e, scope);
  if (e->isList()) {
    std::vector<const Term*> kids;
    for (const SExpr* k : e->kids) kids.push_back(callArg(k, scope));
    return terms_.list(std::move(kids), e->loc, e->square);
  }
  return rex(e, scope);
}

RexNameScope FrontEnd::nameScope(const Scope& s) const {
  RexNameScope out;
  for (const auto& [n, v] : s.params) out.params.push_back(n);
  out.functions = &rexNames_;
  out.fields = rexCtx_ == RexContext::Defnext  ? RexNameScope::Fields::Yes
               : rexCtx_ == RexContext::Defrex ? RexNameScope::Fields::AtCall
                                               : RexNameScope::Fields::No;
  return out;
}

namespace {

std::vector<std::string> goalFormNames() {
  std::vector<std::string> names;
  for (size_t i = 0; i < kGoalFormCount; ++i) names.push_back(goalFormName(static_cast<GoalForm>(i)));
  return names;
}

}  // namespace

// A goal expression, normalized, as a goal tree (goal.h): an n-ary and folded
// left into binary ones. nullptr after an error.
const Goal* FrontEnd::goal(const SExpr* e, Scope& scope) {
  if (!e->isList() || e->size() == 0 || !e->kids[0]->isSym() || e->square) {
    diags_.error(e->loc, fmt::format("expected a goal (do, and, or, not, if, ach, maint, prio, prio-and), found '{}'",
                                     toString(e)));
    return nullptr;
  }
  const std::string& h = e->kids[0]->text;
  GoalArena& goals = *mod_.goals;
  size_t n = e->size() - 1;
  auto need = [&](bool ok, const char* shape) {
    if (!ok) diags_.error(e->loc, fmt::format("malformed '{}': expected {}", h, shape));
    return ok;
  };
  if (h == "do") {
    if (!need(n == 2, "(do FIELD REX)")) return nullptr;
    int fi = fieldRef(e->kids[1]);
    const Term* v = rex(e->kids[2], scope);
    if (fi < 0) return nullptr;
    return goals.doGoal(static_cast<uint32_t>(fi), v, e->loc, terms_);
  }
  if (h == "and" || h == "or" || h == "prio" || h == "prio-and") {
    if (!need(n >= 1, "at least one goal")) return nullptr;
    std::vector<const Goal*> gs;
    bool ok = true;
    for (size_t i = 1; i < e->size(); ++i) {
      const Goal* g = goal(e->kids[i], scope);
      ok = ok && g;
      gs.push_back(g);
    }
    if (!ok) return nullptr;
    // An n-ary and folds into a chain n deep (and prio-and into n of them):
    // bounded so that the goal stays within kMaxTermDepth (term.h).
    constexpr size_t kMaxConjuncts = kMaxTermDepth / 2;
    if ((h == "and" || h == "prio-and") && gs.size() > kMaxConjuncts) {
      diags_.error(e->loc, fmt::format("'{}' of {} goals: at most {} (it folds into a chain that deep); group "
                                       "them in rules",
                                       h, gs.size(), kMaxConjuncts));
      return nullptr;
    }
    if (gs.size() == 1 && h != "prio" && h != "prio-and") return gs[0];
    if (h == "and") {
      // n-ary and folds left: (and (and A B) C)
      const Goal* acc = gs[0];
      for (size_t i = 1; i < gs.size(); ++i) acc = goals.node(GoalForm::And, {acc, gs[i]}, e->loc, terms_);
      return acc;
    }
    const GoalForm f = h == "or" ? GoalForm::Or : h == "prio" ? GoalForm::Prio : GoalForm::PrioAnd;
    return goals.node(f, gs.data(), gs.size(), e->loc, terms_);
  }
  if (h == "not") {
    if (!need(n == 1, "(not GOAL)")) return nullptr;
    const Goal* g = goal(e->kids[1], scope);
    return g ? goals.node(GoalForm::Not, {g}, e->loc, terms_) : nullptr;
  }
  if (h == "if") {
    if (!need(n == 2 || n == 3, "(if REX GOAL [GOAL])")) return nullptr;
    const Term* c = rex(e->kids[1], scope);
    const Goal* a = goal(e->kids[2], scope);
    const Goal* b = n == 3 ? goal(e->kids[3], scope) : nullptr;
    if (!a || (n == 3 && !b)) return nullptr;
    return goals.ifGoal(c, a, b, e->loc, terms_);
  }
  if (h == "ach" || h == "maint") {
    if (!need(n == 1 || n == 2, "(ach PATTERN [ARGS])")) return nullptr;
    const Term* pat = normalizePattern(pattern(e->kids[1], scope));
    std::vector<const Term*> args;
    if (n == 2) {
      const SExpr* a = e->kids[2];
      if (a->isList() && a->square)
        for (const SExpr* x : a->kids) args.push_back(rex(x, scope));
      else
        args.push_back(rex(a, scope));
    }
    Loc aloc = n == 2 ? e->kids[2]->loc : e->loc;
    // The goal stays the term (ach PAT [ARGS]): it is what the reducer unifies
    // with rule heads, memoizes and prints.
    const Term* t = terms_.list({terms_.sym(h, e->kids[0]->loc), pat, terms_.list(std::move(args), aloc, true)}, e->loc);
    return goals.achGoal(h == "maint", t, terms_);
  }
  diags_.error(e->kids[0]->loc, fmt::format("unknown goal form '{}': expected do, and, or, not, if, ach, maint, "
                                            "prio or prio-and{}",
                                            h, didYouMean(h, goalFormNames())));
  return nullptr;
}

}  // namespace gapps::front
