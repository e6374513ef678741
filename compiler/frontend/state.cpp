// The front end's state: declare-state and defnext (LANGUAGE.md, "State: the
// perception component's memory"), checked and stored in Module::states
// (frontend_impl.h). Every misuse is a located error: a string state, an
// :init that does not fit, a name another declaration has, a defnext missing,
// repeated or of no state.
#include <fmt/format.h>

#include "frontend/frontend_impl.h"

namespace gapps::front {

void FrontEnd::declareState(const SExpr* f) {
  for (size_t i = 1; i < f->size(); ++i) {
    const SExpr* d = f->kids[i];
    if (!d->isList() || (d->size() != 2 && d->size() != 4)) {
      diags_.error(d->loc, "a state is declared as (NAME TYPE) or (NAME TYPE :init VALUE)");
      continue;
    }
    if (!checkName(d->kids[0], "state")) continue;
    StateDecl sd;
    sd.name = d->kids[0]->text;
    sd.loc = d->kids[0]->loc;
    if (d->kids[1]->isSym("string")) {
      diags_.error(d->kids[1]->loc, fmt::format("state '{}' cannot be a string: a state is bool, int, (int N) or "
                                                "(uint N)",
                                                sd.name));
      continue;
    }
    if (!parseType(d->kids[1], sd.type, false)) continue;
    // After an error in its :init the state is kept (init 0), so that its
    // defnext and its reads are not errors too; one whose name is taken is
    // not, and its defnext is then skipped.
    if (d->size() == 4) {
      if (!d->kids[2]->isSym(":init"))
        diags_.error(d->kids[2]->loc, fmt::format("expected ':init', found '{}'", toString(d->kids[2])));
      else
        parseInit(d->kids[3], sd);
    }
    if (!stateNameFree(d->kids[0])) {
      refusedStates_.insert(sd.name);
      continue;
    }
    mod_.states.push_back(std::move(sd));
  }
}

bool FrontEnd::parseInit(const SExpr* v, StateDecl& sd) {
  i128 iv = 0;
  bool isInt = false, isBool = false;
  if (v->kind == SExprKind::Int) {
    isInt = true;
    iv = v->ival;
  } else if (v->isSym("true") || v->isSym("false")) {
    isBool = true;
    iv = v->isSym("true");
  } else if (const Term* c = v->isSym() ? readConst(v->text) : nullptr) {
    isInt = c->kind == TermKind::Int;
    isBool = !isInt;
    iv = isInt ? c->ival : c->isSym("true");
  } else {
    diags_.error(v->loc, fmt::format("the :init of state '{}' is an integer, true or false, or a constant; found '{}'",
                                     sd.name, toString(v)));
    return false;
  }
  if (sd.type.kind == VType::Bool) {
    if (isInt && (iv == 0 || iv == 1)) isBool = true;  // the literals 0 and 1 stand for false and true
    if (!isBool) {
      diags_.error(v->loc, fmt::format("the :init '{}' of state '{}' does not have its type bool: give true or false",
                                       toString(v), sd.name));
      return false;
    }
    sd.init = iv;
    return true;
  }
  if (!isInt) {
    diags_.error(v->loc, fmt::format("the :init '{}' of state '{}' does not have its type {}", toString(v), sd.name,
                                     sd.type.str()));
    return false;
  }
  const ValueType t = sd.type.valueType();
  if (iv < t.lo || iv > t.hi) {
    diags_.error(v->loc, fmt::format("the :init {} of state '{}' does not fit its type {} (values {} to {})",
                                     toString(iv), sd.name, sd.type.str(), toString(t.lo), toString(t.hi)));
    return false;
  }
  sd.init = iv;
  return true;
}

bool FrontEnd::stateNameFree(const SExpr* name) {
  const std::string& n = name->text;
  auto taken = [&](const char* what, Loc where, const char* noteText) {
    diags_.error(name->loc, fmt::format("state '{}' has the name of {}", n, what), {{where, noteText}});
    return false;
  };
  if (n == "error" || n == "step") {
    diags_.error(name->loc, fmt::format("a state cannot be named '{}': the circuit of a program with state has {} "
                                        "of that name",
                                        n, n == "error" ? "an output" : "an input"));
    return false;
  }
  if (int i = mod_.inputIndex(n); i >= 0)
    return taken("an input", mod_.inputs[static_cast<size_t>(i)].loc, "the input is declared here");
  if (int i = mod_.fieldIndex(n); i >= 0)
    return taken("an action field", mod_.fields[static_cast<size_t>(i)].loc, "the field is declared here");
  if (auto it = consts_.find(n); it != consts_.end())
    return taken("a constant", it->second.loc, "the constant is defined here");
  if (int i = mod_.stateIndex(n); i >= 0) {
    diags_.error(name->loc, fmt::format("state '{}' declared twice", n),
                 {{mod_.states[static_cast<size_t>(i)].loc, "first declared here"}});
    return false;
  }
  return true;
}

void FrontEnd::defnext(const SExpr* f) {
  if (f->size() != 3 || !f->kids[1]->isSym() || f->kids[1]->bang) {
    diags_.error(f->loc, "'defnext' takes a state and a Rex expression: (defnext STATE REX)");
    return;
  }
  const SExpr* name = f->kids[1];
  const std::string& n = name->text;
  int si = mod_.stateIndex(n);
  if (si < 0 && refusedStates_.count(n)) {
    // Its declaration was refused (reported there).
  } else if (si < 0) {
    std::vector<std::pair<Loc, std::string>> notes;
    std::string what = "which is not a declared state";
    if (int i = mod_.fieldIndex(n); i >= 0) {
      what = "an action field, not a state (a field's value is set by the goals)";
      notes.push_back({mod_.fields[static_cast<size_t>(i)].loc, "the field is declared here"});
    } else if (int j = mod_.inputIndex(n); j >= 0) {
      what = "an input, not a state";
      notes.push_back({mod_.inputs[static_cast<size_t>(j)].loc, "the input is declared here"});
    } else {
      std::string names;
      for (const StateDecl& s : mod_.states) names += (names.empty() ? "'" : ", '") + s.name + "'";
      what += fmt::format(" (states: {}); declare it with (declare-state ({} TYPE))", names.empty() ? "none" : names,
                          n);
    }
    diags_.error(name->loc, fmt::format("'defnext' of '{}', {}", n, what), notes);
  } else if (auto it = defnextSeen_.find(n); it != defnextSeen_.end()) {
    diags_.error(f->loc, fmt::format("a second 'defnext' for state '{}': a state has exactly one", n),
                 {{it->second, "the first is here"}});
    si = -1;
  } else {
    defnextSeen_[n] = f->loc;
  }
  // The body is checked either way, so that its own errors are reported too.
  Scope scope;
  rexCtx_ = RexContext::Defnext;
  const Term* body = rex(f->kids[2], scope);
  rexCtx_ = RexContext::Goal;
  if (si < 0) return;
  StateDecl& sd = mod_.states[static_cast<size_t>(si)];
  sd.next = body;
  sd.nextLoc = f->loc;
}

void FrontEnd::checkDefnexts() {
  for (const StateDecl& s : mod_.states)
    if (!defnextSeen_.count(s.name))
      diags_.error(s.loc, fmt::format("state '{}' has no 'defnext': give its value in the next step with "
                                      "(defnext {} EXPR)",
                                      s.name, s.name));
}

}  // namespace gapps::front
