// The front end's declarations: module, declare-inputs, declare-action-vector,
// defconst, defrex, defgoalr, defmergeability, defmerge and top-goal, each
// checked and stored in the Module (frontend_impl.h).
#include <fmt/format.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "frontend/frontend_impl.h"
#include "ir/ops.h"
#include "support/suggest.h"

namespace gapps::front {

bool FrontEnd::checkName(const SExpr* e, const char* what) {
  if (!e->isSym() || e->bang) {
    diags_.error(e->loc, fmt::format("expected a {} name, found '{}'", what, toString(e)));
    return false;
  }
  if (e->text[0] == '?') {
    diags_.error(e->loc, fmt::format("a {} name cannot start with '?'", what));
    return false;
  }
  return true;
}

bool FrontEnd::parseType(const SExpr* t, TypeSpec& out, bool allowString) {
  if (t->isSym("bool")) {
    out = {VType::Bool, 1, false};
    return true;
  }
  if (t->isSym("int")) {
    out = {VType::Int, 16, true};
    return true;
  }
  if (t->isSym("string")) {
    if (!allowString) {
      diags_.error(t->loc, "inputs cannot be strings: only action fields have type 'string'");
      return false;
    }
    out = {VType::Str, 1, false};
    return true;
  }
  if (t->isList() && t->size() == 2 && (t->kids[0]->isSym("int") || t->kids[0]->isSym("uint"))) {
    const SExpr* n = t->kids[1];
    if (n->kind != SExprKind::Int) {
      diags_.error(n->loc, "the width of an integer type must be an integer literal");
      return false;
    }
    if (n->ival < 1 || n->ival > 64) {
      diags_.error(n->loc, fmt::format("width {} out of range: integer types are 1 to 64 bits", toString(n->ival)));
      return false;
    }
    out = {VType::Int, static_cast<int>(n->ival), t->kids[0]->isSym("int")};
    return true;
  }
  if (t->isSym("uint"))
    diags_.error(t->loc, "unknown type 'uint': write (uint N) with a width N");
  else
    diags_.error(t->loc, fmt::format("unknown type '{}': expected bool, int, (int N), (uint N){}{}", toString(t),
                                     allowString ? " or string" : "",
                                     t->isSym() ? didYouMean(t->text, allowString ? std::vector<std::string>{"bool", "int", "string"}
                                                                                  : std::vector<std::string>{"bool", "int"})
                                                : std::string()));
  return false;
}

void FrontEnd::declareInputs(const SExpr* f) {
  std::map<std::string, Loc> seen;
  for (size_t i = 1; i < f->size(); ++i) {
    const SExpr* d = f->kids[i];
    if (!d->isList() || d->size() != 2) {
      diags_.error(d->loc, "an input is declared as (NAME TYPE)");
      continue;
    }
    if (!checkName(d->kids[0], "input")) continue;
    TypeSpec t;
    if (!parseType(d->kids[1], t, false)) continue;
    const std::string& n = d->kids[0]->text;
    if (seen.count(n)) {
      diags_.error(d->kids[0]->loc, fmt::format("input '{}' declared twice", n), {{seen[n], "first declared here"}});
      continue;
    }
    seen[n] = d->kids[0]->loc;
    mod_.inputs.push_back({n, t, d->kids[0]->loc});
  }
}

void FrontEnd::declareFields(const SExpr* f) {
  std::map<std::string, Loc> seen;
  for (size_t i = 1; i < f->size(); ++i) {
    const SExpr* d = f->kids[i];
    if (!d->isList() || (d->size() != 2 && d->size() != 4)) {
      diags_.error(d->loc, "an action field is declared as (NAME TYPE) or (NAME TYPE :default VALUE)");
      continue;
    }
    if (!checkName(d->kids[0], "field")) continue;
    FieldDecl fd;
    fd.name = d->kids[0]->text;
    fd.loc = d->kids[0]->loc;
    if (!parseType(d->kids[1], fd.type, true)) continue;
    if (d->size() == 4) {
      if (!d->kids[2]->isSym(":default")) {
        diags_.error(d->kids[2]->loc, fmt::format("expected ':default', found '{}'", toString(d->kids[2])));
        continue;
      }
      parseDefault(d->kids[3], fd);  // on an error the field keeps default 0: no cascade
    }
    if (seen.count(fd.name)) {
      diags_.error(fd.loc, fmt::format("field '{}' declared twice", fd.name), {{seen[fd.name], "first declared here"}});
      continue;
    }
    seen[fd.name] = fd.loc;
    mod_.fields.push_back(std::move(fd));
  }
  if (mod_.fields.empty()) diags_.error(f->loc, "the action vector has no fields");
}

bool FrontEnd::parseDefault(const SExpr* v, FieldDecl& fd) {
  const SExpr* e = v;
  i128 iv = 0;
  bool isInt = false, isBool = false, bv = false;
  if (e->kind == SExprKind::Int) {
    isInt = true;
    iv = e->ival;
  } else if (e->isSym("true") || e->isSym("false")) {
    isBool = true;
    bv = e->isSym("true");
  } else if (const Term* c = e->isSym() ? readConst(e->text) : nullptr) {
    if (c->kind == TermKind::Int) {
      isInt = true;
      iv = c->ival;
    } else {
      isBool = true;
      bv = c->isSym("true");
    }
  }
  switch (fd.type.kind) {
    case VType::Str:
      if (e->kind != SExprKind::String) break;
      fd.dfltString = e->text;
      return true;
    case VType::Bool:
      if (isInt && (iv == 0 || iv == 1)) {
        isBool = true;
        bv = iv == 1;
      }
      if (!isBool) break;
      fd.dflt = bv;
      return true;
    case VType::Int: {
      if (!isInt) break;
      ValueType t = fd.type.valueType();
      if (iv < t.lo || iv > t.hi) {
        diags_.error(e->loc, fmt::format("default {} does not fit the field's type {}", toString(iv), fd.type.str()));
        return false;
      }
      fd.dflt = iv;
      return true;
    }
  }
  diags_.error(e->loc, fmt::format("default '{}' does not have the field's type {}", toString(e), fd.type.str()));
  return false;
}

const Term* FrontEnd::readConst(const std::string& name) {
  auto it = consts_.find(name);
  if (it == consts_.end()) return nullptr;
  mod_.consts[name].read = true;
  return it->second.value;
}

bool FrontEnd::trailingUnused(const SExpr* f, size_t* n) {
  *n = f->size();
  if (*n < 2 || !f->kids[*n - 1]->isSym(":unused")) return false;
  --*n;
  return true;
}

void FrontEnd::defconst(const SExpr* f) {
  size_t size;
  const bool quiet = trailingUnused(f, &size);
  if (size != 3) {
    diags_.error(f->loc, "'defconst' takes a name and a value: (defconst NAME VALUE)");
    return;
  }
  if (!checkName(f->kids[1], "constant")) return;
  const std::string& n = f->kids[1]->text;
  const SExpr* v = f->kids[2];
  const Term* val = nullptr;
  if (v->kind == SExprKind::Int)
    val = terms_.integer(v->ival, v->loc);
  else if (v->isSym("true") || v->isSym("false"))
    val = terms_.sym(v->text, v->loc);
  else if (v->isSym())
    val = readConst(v->text);
  if (!val) {
    diags_.error(v->loc, "a constant's value is an integer, true or false, or an earlier constant");
    return;
  }
  if (consts_.count(n)) {
    diags_.error(f->kids[1]->loc, fmt::format("constant '{}' defined twice", n), {{consts_[n].loc, "first defined here"}});
    return;
  }
  consts_[n] = {n, val, f->kids[1]->loc, quiet};
  mod_.consts[n] = consts_[n];
}

bool FrontEnd::mentions(const SExpr* e, const std::string& name) {
  if (e->isSym()) return e->text == name;
  if (!e->isList()) return false;
  for (size_t i = 0; i < e->size(); ++i) {
    if (i == 0 && !e->square && e->kids[0]->isSym()) continue;  // a call's head is not a mention
    if (mentions(e->kids[i], name)) return true;
  }
  return false;
}

void FrontEnd::defrex(const SExpr* f) {
  size_t size;
  const bool quiet = trailingUnused(f, &size);
  if (size != 3 || !f->kids[1]->isList() || f->kids[1]->size() < 1 || !f->kids[1]->kids[0]->isSym()) {
    diags_.error(f->loc, "'defrex' takes a head and a body: (defrex (NAME ARG...) BODY)");
    return;
  }
  const SExpr* head = f->kids[1];
  RexDef d;
  d.name = head->kids[0]->text;
  d.loc = f->loc;
  d.headText = toString(head);
  d.unusedOk = quiet;
  if (findRexOp(d.name) || d.name == "true" || d.name == "false") {
    diags_.error(head->kids[0]->loc, fmt::format("'{}' is a built-in operator and cannot be redefined", d.name));
    return;
  }
  Scope scope;
  const SExpr* body = f->kids[2];
  for (size_t i = 1; i < head->size(); ++i) {
    const SExpr* a = head->kids[i];
    if (a->isSym() && a->text[0] != '?' && mentions(body, a->text) && !consts_.count(a->text)) {
      d.args.push_back(terms_.var(scope.param(a->text), terms_.intern(a->text), a->loc));
      d.isParam.push_back(true);
    } else {
      d.args.push_back(pattern(a, scope));
      d.isParam.push_back(false);
    }
  }
  rexCtx_ = RexContext::Defrex;
  rexDef_ = &d;
  d.body = rex(body, scope);
  rexCtx_ = RexContext::Goal;
  rexDef_ = nullptr;
  d.nvars = scope.next;
  mod_.rexdefs[d.name].push_back(std::move(d));
}

bool FrontEnd::parseHead(const SExpr* h, Scope& scope, GoalHead& out) {
  if (!h->isList() || (h->head() != "ach" && h->head() != "maint") || h->size() < 2 || h->size() > 3) {
    diags_.error(h->loc, fmt::format("a rule head is (ach PATTERN [PARAMS]), (maint PATTERN [PARAMS]) or (and H1 H2); found '{}'",
                                     toString(h)));
    return false;
  }
  out.maint = h->head() == "maint";
  out.pattern = normalizePattern(pattern(h->kids[1], scope));
  if (h->size() == 3) {
    const SExpr* p = h->kids[2];
    std::vector<const SExpr*> names;
    if (p->isSym())
      names.push_back(p);
    else if (p->isList() && p->square)
      names = p->kids;
    else {
      diags_.error(p->loc, "a rule's Rex parameters are one name or a bracketed list of names, as [a b]");
      return false;
    }
    for (const SExpr* n : names) {
      if (!checkName(n, "Rex parameter")) return false;
      if (scope.params.count(n->text)) {
        diags_.error(n->loc, fmt::format("Rex parameter '{}' appears twice in the head", n->text));
        return false;
      }
      out.params.push_back(scope.param(n->text));
    }
  }
  return true;
}

void FrontEnd::defgoalr(const SExpr* f) {
  size_t size;
  const bool quiet = trailingUnused(f, &size);
  if (size != 3) {
    diags_.error(f->loc, "'defgoalr' takes a head and a body: (defgoalr HEAD GOAL)");
    return;
  }
  GoalRule r;
  r.loc = f->loc;
  r.headText = toString(f->kids[1]);
  r.unusedOk = quiet;
  Scope scope;
  const SExpr* h = f->kids[1];
  if (h->head() == "and") {
    if (h->size() != 3) {
      diags_.error(h->loc, "a conjunctive head joins exactly two goals: (and (ach P1 A1) (ach P2 A2))");
      return;
    }
    GoalHead a, b;
    if (!parseHead(h->kids[1], scope, a) || !parseHead(h->kids[2], scope, b)) return;
    r.heads = {a, b};
  } else {
    GoalHead a;
    if (!parseHead(h, scope, a)) return;
    r.heads = {a};
  }
  r.body = goal(f->kids[2], scope);
  r.nvars = scope.next;
  if (!r.body) return;
  (r.heads.size() == 2 ? mod_.conjRules : mod_.rules).push_back(std::move(r));
}

void FrontEnd::defmergeFn(const SExpr* f, bool isMerge) {
  const char* form = isMerge ? "defmerge" : "defmergeability";
  if (f->size() != 4 || !f->kids[2]->isList() || f->kids[2]->size() != 2) {
    diags_.error(f->loc, fmt::format("'{}' is ({} FIELD (v1 v2) BODY)", form, form));
    return;
  }
  int fi = fieldRef(f->kids[1]);
  if (fi < 0) return;
  Scope scope;
  for (const SExpr* p : f->kids[2]->kids)
    if (!checkName(p, "parameter")) return;
  if (f->kids[2]->kids[0]->text == f->kids[2]->kids[1]->text) {
    diags_.error(f->kids[2]->kids[1]->loc, "the two parameters must have different names");
    return;
  }
  scope.param(f->kids[2]->kids[0]->text);
  scope.param(f->kids[2]->kids[1]->text);
  MergeDef& slot = (isMerge ? mod_.merge : mod_.mergeability)[static_cast<size_t>(fi)];
  if (slot.body) {
    diags_.error(f->loc, fmt::format("a second '{}' for field '{}'", form, mod_.fields[static_cast<size_t>(fi)].name),
                 {{slot.loc, "the first is here"}});
    return;
  }
  slot.body = rex(f->kids[3], scope);
  slot.loc = f->loc;
}

void FrontEnd::topGoal(const SExpr* f) {
  if (f->size() != 2) {
    diags_.error(f->loc, "'top-goal' takes one goal: (top-goal GOAL)");
    return;
  }
  if (sawTopGoal_) {
    diags_.error(f->loc, "a second 'top-goal': a program has exactly one", {{mod_.topLoc, "the first is here"}});
    return;
  }
  sawTopGoal_ = true;
  Scope scope;
  mod_.topGoal = goal(f->kids[1], scope);
  mod_.topVars = scope.next;
  mod_.topLoc = f->loc;
}


}  // namespace gapps::front
