// The front end: s-expressions of a file (and its includes) to a checked Module.
//
//   file  --reader-->  forms  --includes expanded-->  forms
//   pass 1: module, declare-inputs, declare-action-vector, defconst, and the names
//           of defrex functions (so that any form may use any of them)
//   pass 2: defrex, defgoalr, defmergeability, defmerge, top-goal; every goal and
//           Rex form is checked for shape (arity, known names) and converted to a
//           template Term (module.h)
// Goals are normalized on the way: `(do FIELD x)` names its field by index, ARGS
// is always a bracketed list, and n-ary `and` folds left. Every error is located
// and the passes go on after one, so that independent errors are all reported.
#include <fmt/format.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "frontend/frontend.h"
#include "frontend/sexpr.h"

namespace gapps {

namespace fs = std::filesystem;

namespace {

struct BuiltinArity {
  int min, max;  // max -1: any
};
const std::map<std::string, BuiltinArity>& builtins() {
  static const std::map<std::string, BuiltinArity> b = {
      {"+", {1, -1}},      {"-", {1, 2}},       {"*", {2, -1}},      {"abs", {1, 1}},
      {"min", {2, -1}},    {"max", {2, -1}},    {"shl", {2, 2}},     {"shr", {2, 2}},
      {"bitand", {2, -1}}, {"bitor", {2, -1}},  {"bitxor", {2, -1}}, {"bitnot", {1, 1}},
      {"=", {2, 2}},       {"/=", {2, 2}},      {"!=", {2, 2}},      {"<", {2, 2}},
      {"<=", {2, 2}},      {">", {2, 2}},       {">=", {2, 2}},      {"and", {0, -1}},
      {"or", {0, -1}},     {"not", {1, 1}},     {"xor", {2, 2}},     {"if", {3, 3}},
  };
  return b;
}

const std::set<std::string> kGoalForms = {"do", "and", "or", "not", "if", "ach", "maint", "prio", "prio-and"};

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

  Module run(int mainFile, const std::string& path) {
    mod_.mainFile = path;
    mod_.name = fs::path(path).stem().string();
    std::vector<const SExpr*> forms;
    std::vector<std::string> stack = {canonical(path)};
    included_.insert(stack.back());
    expand(mainFile, forms, stack);
    pass1(forms);
    pass2(forms);
    if (!sawTopGoal_) diags_.error(Loc{mainFile, 1, 1, 0}, "the program has no 'top-goal'");
    return std::move(mod_);
  }

  // Reads a file into the source manager; -1 (with an error at `from`) if it cannot be read.
  static int readFile(const std::string& path, SourceManager& sm, DiagEngine& diags, const Loc& from) {
    std::error_code ec;
    if (fs::is_directory(path, ec)) {
      diags.error(from, fmt::format("'{}' is a directory, not a .gapps file", path));
      return -1;
    }
    std::ifstream in(path, std::ios::binary);
    if (!in) {
      diags.error(from, fmt::format("cannot open '{}': {}", path, std::strerror(errno)));
      return -1;
    }
    // Read in chunks up to a limit: a device that never ends (/dev/zero) or a
    // runaway generated file stops with an error instead of exhausting memory.
    constexpr size_t kMaxSourceBytes = size_t{64} << 20;
    std::string text;
    char buf[1 << 16];
    while (in.read(buf, sizeof buf) || in.gcount() > 0) {
      text.append(buf, static_cast<size_t>(in.gcount()));
      if (text.size() > kMaxSourceBytes) {
        diags.error(from, fmt::format("'{}' is larger than {} MiB: not read", path, kMaxSourceBytes >> 20));
        return -1;
      }
    }
    if (in.bad()) {
      diags.error(from, fmt::format("cannot read '{}': {}", path, std::strerror(errno)));
      return -1;
    }
    return sm.add(path, std::move(text));
  }

private:
  static std::string canonical(const std::string& p) {
    std::error_code ec;
    auto c = fs::weakly_canonical(p, ec);
    return ec ? p : c.string();
  }

  void expand(int file, std::vector<const SExpr*>& out, std::vector<std::string>& stack) {
    for (const SExpr* f : readForms(file, sm_, sarena_, diags_)) {
      if (f->head() != "include") {
        out.push_back(f);
        continue;
      }
      if (f->size() != 2 || f->kids[1]->kind != SExprKind::String) {
        diags_.error(f->loc, "'include' takes one string: (include \"file.gapps\")");
        continue;
      }
      fs::path base = fs::path(sm_.file(file).path).parent_path();
      std::string target = (base / f->kids[1]->text).lexically_normal().string();
      std::string canon = canonical(target);
      if (std::find(stack.begin(), stack.end(), canon) != stack.end()) {
        diags_.error(f->kids[1]->loc, fmt::format("include cycle: '{}' includes itself", target));
        continue;
      }
      if (!included_.insert(canon).second) continue;  // included once already (a diamond)
      int idx = readFile(target, sm_, diags_, f->kids[1]->loc);
      if (idx < 0) continue;
      stack.push_back(canon);
      expand(idx, out, stack);
      stack.pop_back();
    }
  }

  // ---- pass 1: declarations -------------------------------------------------

  void pass1(const std::vector<const SExpr*>& forms) {
    bool sawModule = false, sawInputs = false, sawFields = false;
    for (const SExpr* f : forms) {
      const std::string& h = f->head();
      if (h == "module") {
        if (sawModule) diags_.error(f->loc, "a second 'module' declaration");
        sawModule = true;
        if (f->size() != 2 || !f->kids[1]->isSym()) {
          diags_.error(f->loc, "'module' takes one name: (module NAME)");
          continue;
        }
        mod_.name = f->kids[1]->text;
        mod_.nameLoc = f->kids[1]->loc;
      } else if (h == "declare-inputs") {
        if (sawInputs) diags_.error(f->loc, "a second 'declare-inputs': declare every input in one form");
        sawInputs = true;
        declareInputs(f);
      } else if (h == "declare-action-vector") {
        if (sawFields) diags_.error(f->loc, "a second 'declare-action-vector'");
        sawFields = true;
        declareFields(f);
      } else if (h == "defconst") {
        defconst(f);
      } else if (h == "defrex") {
        if (f->size() >= 2 && f->kids[1]->isList() && f->kids[1]->size() >= 1 && f->kids[1]->kids[0]->isSym())
          rexNames_.insert(f->kids[1]->kids[0]->text);
      }
    }
    mod_.mergeability.resize(mod_.fields.size());
    mod_.merge.resize(mod_.fields.size());
  }

  bool checkName(const SExpr* e, const char* what) {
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

  bool parseType(const SExpr* t, TypeSpec& out, bool allowString) {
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
      diags_.error(t->loc, fmt::format("unknown type '{}': expected bool, int, (int N), (uint N){}", toString(t),
                                       allowString ? " or string" : ""));
    return false;
  }

  void declareInputs(const SExpr* f) {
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

  void declareFields(const SExpr* f) {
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

  bool parseDefault(const SExpr* v, FieldDecl& fd) {
    const SExpr* e = v;
    i128 iv = 0;
    bool isInt = false, isBool = false, bv = false;
    if (e->kind == SExprKind::Int) {
      isInt = true;
      iv = e->ival;
    } else if (e->isSym("true") || e->isSym("false")) {
      isBool = true;
      bv = e->isSym("true");
    } else if (e->isSym() && consts_.count(e->text)) {
      const Term* c = consts_[e->text].value;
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

  void defconst(const SExpr* f) {
    if (f->size() != 3) {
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
    else if (v->isSym() && consts_.count(v->text))
      val = consts_[v->text].value;
    if (!val) {
      diags_.error(v->loc, "a constant's value is an integer, true or false, or an earlier constant");
      return;
    }
    if (consts_.count(n)) {
      diags_.error(f->kids[1]->loc, fmt::format("constant '{}' defined twice", n), {{consts_[n].loc, "first defined here"}});
      return;
    }
    consts_[n] = {n, val, f->kids[1]->loc};
    mod_.consts[n] = consts_[n];
  }

  // ---- pass 2: rules, functions, top goal ----------------------------------

  void pass2(const std::vector<const SExpr*>& forms) {
    for (const SExpr* f : forms) {
      if (diags_.tooMany()) throw FatalError{};
      const std::string& h = f->head();
      if (h == "module" || h == "declare-inputs" || h == "declare-action-vector" || h == "defconst") continue;
      if (h == "defrex")
        defrex(f);
      else if (h == "defgoalr")
        defgoalr(f);
      else if (h == "defmergeability" || h == "defmerge")
        defmergeFn(f, h == "defmerge");
      else if (h == "top-goal")
        topGoal(f);
      else if (f->isList())
        diags_.error(f->loc, fmt::format("unknown top-level form '{}': expected module, declare-inputs, "
                                         "declare-action-vector, defconst, defrex, defgoalr, "
                                         "defmergeability, defmerge, top-goal or include",
                                         h.empty() ? toString(f) : h));
      else
        diags_.error(f->loc, fmt::format("unexpected '{}' at top level: every top-level form is a list", toString(f)));
    }
  }

  static bool mentions(const SExpr* e, const std::string& name) {
    if (e->isSym()) return e->text == name;
    if (!e->isList()) return false;
    for (size_t i = 0; i < e->size(); ++i) {
      if (i == 0 && !e->square && e->kids[0]->isSym()) continue;  // a call's head is not a mention
      if (mentions(e->kids[i], name)) return true;
    }
    return false;
  }

  void defrex(const SExpr* f) {
    if (f->size() != 3 || !f->kids[1]->isList() || f->kids[1]->size() < 1 || !f->kids[1]->kids[0]->isSym()) {
      diags_.error(f->loc, "'defrex' takes a head and a body: (defrex (NAME ARG...) BODY)");
      return;
    }
    const SExpr* head = f->kids[1];
    RexDef d;
    d.name = head->kids[0]->text;
    d.loc = f->loc;
    d.headText = toString(head);
    if (builtins().count(d.name) || d.name == "true" || d.name == "false") {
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
    d.body = rex(body, scope);
    d.nvars = scope.next;
    mod_.rexdefs[d.name].push_back(std::move(d));
  }

  bool parseHead(const SExpr* h, Scope& scope, GoalHead& out) {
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

  void defgoalr(const SExpr* f) {
    if (f->size() != 3) {
      diags_.error(f->loc, "'defgoalr' takes a head and a body: (defgoalr HEAD GOAL)");
      return;
    }
    GoalRule r;
    r.loc = f->loc;
    r.headText = toString(f->kids[1]);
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

  void defmergeFn(const SExpr* f, bool isMerge) {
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

  void topGoal(const SExpr* f) {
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

  int fieldRef(const SExpr* e) {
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
      std::string names;
      for (const auto& fd : mod_.fields) names += (names.empty() ? "'" : ", '") + fd.name + "'";
      diags_.error(e->loc, fmt::format("unknown action field '{}' (fields: {})", e->text, names.empty() ? "none" : names));
      return -1;
    }
    diags_.error(e->loc, fmt::format("expected an action field name or index, found '{}'", toString(e)));
    return -1;
  }

  // Double negation cancels in patterns: (not (not P)) is P.
  const Term* normalizePattern(const Term* p) {
    while (p->head() == "not" && p->size() == 2 && p->kids[1]->head() == "not" && p->kids[1]->size() == 2)
      p = p->kids[1]->kids[1];
    return p;
  }

  const Term* pattern(const SExpr* e, Scope& scope) {
    switch (e->kind) {
      case SExprKind::Int: return terms_.integer(e->ival, e->loc);
      case SExprKind::String: return terms_.str(e->text, e->loc);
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

  // A Rex expression: shape checked, parameters and ?variables made template
  // variables, constants substituted. Returns a term even after an error (a
  // placeholder 0) so that checking goes on.
  const Term* rex(const SExpr* e, Scope& scope) {
    switch (e->kind) {
      case SExprKind::Int: return terms_.integer(e->ival, e->loc);
      case SExprKind::String: return terms_.str(e->text, e->loc);
      case SExprKind::Symbol: {
        const std::string& n = e->text;
        if (n[0] == '?') return terms_.var(scope.var(n), terms_.intern(n), e->loc);
        if (auto it = scope.params.find(n); it != scope.params.end())
          return terms_.var(it->second, terms_.intern(n), e->loc);
        if (auto it = consts_.find(n); it != consts_.end()) {
          const Term* v = it->second.value;
          return v->kind == TermKind::Int ? terms_.integer(v->ival, e->loc) : terms_.sym(*v->name, e->loc);
        }
        if (n == "true" || n == "false" || mod_.inputIndex(n) >= 0) return terms_.sym(n, e->loc);
        if (rexNames_.count(n))
          diags_.error(e->loc, fmt::format("'{}' is a function: call it as ({} ...)", n, n));
        else
          diags_.error(e->loc, fmt::format("unknown name '{}': not an input, constant or Rex parameter in scope{}", n,
                                           scopeList(scope)));
        return terms_.integer(0, e->loc);
      }
      case SExprKind::List: {
        if (e->size() == 0 || !e->kids[0]->isSym() || e->square) {
          diags_.error(e->loc, fmt::format("expected a Rex expression (an operator or function call), found '{}'", toString(e)));
          return terms_.integer(0, e->loc);
        }
        const std::string& op = e->kids[0]->text;
        int argc = static_cast<int>(e->size()) - 1;
        auto b = builtins().find(op);
        if (b != builtins().end()) {
          if (argc < b->second.min || (b->second.max >= 0 && argc > b->second.max)) {
            std::string want = b->second.max < 0 ? fmt::format("at least {}", b->second.min)
                               : b->second.min == b->second.max ? std::to_string(b->second.min)
                                                                : fmt::format("{} or {}", b->second.min, b->second.max);
            diags_.error(e->loc, fmt::format("'{}' takes {} operand{}, given {}", op, want,
                                             want == "1" ? "" : "s", argc));
            return terms_.integer(0, e->loc);
          }
        } else if (!rexNames_.count(op)) {
          if (kGoalForms.count(op) && op != "and" && op != "or" && op != "not" && op != "if")
            diags_.error(e->loc, fmt::format("'{}' is a goal form, not a Rex expression", op));
          else
            diags_.error(e->kids[0]->loc, fmt::format("unknown function '{}': not a built-in operator or a defrex", op));
          return terms_.integer(0, e->loc);
        }
        std::vector<const Term*> kids = {terms_.sym(op, e->kids[0]->loc)};
        bool isCall = b == builtins().end();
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
  const Term* callArg(const SExpr* e, Scope& scope) {
    if (e->isSym()) {
      const std::string& n = e->text;
      if (n[0] == '?') return terms_.var(scope.var(n), terms_.intern(n), e->loc);
      if (auto it = scope.params.find(n); it != scope.params.end())
        return terms_.var(it->second, terms_.intern(n), e->loc);
      if (auto it = consts_.find(n); it != consts_.end()) {
        const Term* v = it->second.value;
        return v->kind == TermKind::Int ? terms_.integer(v->ival, e->loc) : terms_.sym(*v->name, e->loc);
      }
      return terms_.sym(n, e->loc);
    }
    if (e->isList() && !e->square && e->size() > 0 && e->kids[0]->isSym() &&
        (builtins().count(e->kids[0]->text) || rexNames_.count(e->kids[0]->text)))
      return rex(e, scope);
    if (e->isList()) {
      std::vector<const Term*> kids;
      for (const SExpr* k : e->kids) kids.push_back(callArg(k, scope));
      return terms_.list(std::move(kids), e->loc, e->square);
    }
    return rex(e, scope);
  }

  std::string scopeList(const Scope& s) {
    if (s.params.empty()) return "";
    std::string out = " (parameters here: ";
    bool first = true;
    for (const auto& [n, v] : s.params) {
      out += (first ? "'" : ", '") + n + "'";
      first = false;
    }
    return out + ")";
  }

  // A goal expression, normalized. nullptr after an error.
  const Term* goal(const SExpr* e, Scope& scope) {
    if (!e->isList() || e->size() == 0 || !e->kids[0]->isSym() || e->square) {
      diags_.error(e->loc, fmt::format("expected a goal (do, and, or, not, if, ach, maint, prio, prio-and), found '{}'",
                                       toString(e)));
      return nullptr;
    }
    const std::string& h = e->kids[0]->text;
    const Term* headSym = terms_.sym(h, e->kids[0]->loc);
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
      return terms_.list({headSym, terms_.integer(fi, e->kids[1]->loc), v}, e->loc);
    }
    if (h == "and" || h == "or" || h == "prio" || h == "prio-and") {
      if (!need(n >= 1, "at least one goal")) return nullptr;
      std::vector<const Term*> gs;
      bool ok = true;
      for (size_t i = 1; i < e->size(); ++i) {
        const Term* g = goal(e->kids[i], scope);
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
        const Term* acc = gs[0];
        for (size_t i = 1; i < gs.size(); ++i) acc = terms_.list({headSym, acc, gs[i]}, e->loc);
        return acc;
      }
      gs.insert(gs.begin(), headSym);
      return terms_.list(std::move(gs), e->loc);
    }
    if (h == "not") {
      if (!need(n == 1, "(not GOAL)")) return nullptr;
      const Term* g = goal(e->kids[1], scope);
      return g ? terms_.list({headSym, g}, e->loc) : nullptr;
    }
    if (h == "if") {
      if (!need(n == 2 || n == 3, "(if REX GOAL [GOAL])")) return nullptr;
      const Term* c = rex(e->kids[1], scope);
      const Term* a = goal(e->kids[2], scope);
      const Term* b = n == 3 ? goal(e->kids[3], scope) : nullptr;
      if (!a || (n == 3 && !b)) return nullptr;
      std::vector<const Term*> kids = {headSym, c, a};
      if (b) kids.push_back(b);
      return terms_.list(std::move(kids), e->loc);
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
      return terms_.list({headSym, pat, terms_.list(std::move(args), aloc, true)}, e->loc);
    }
    diags_.error(e->kids[0]->loc, fmt::format("unknown goal form '{}': expected do, and, or, not, if, ach, maint, "
                                              "prio or prio-and",
                                              h));
    return nullptr;
  }

  SourceManager& sm_;
  // The s-expressions live only as long as the front end: the Module holds terms
  // and strings, never an SExpr, so they are freed before the reduction starts
  // (about 120 bytes a node: 350 MB for the 12 MB source of a 100,000-pair
  // benchmark program, memory the reduction then reuses instead of faulting in).
  SExprArena sarena_;
  TermArena& terms_;
  DiagEngine& diags_;
  Module mod_;
  std::map<std::string, ConstDecl> consts_;
  std::set<std::string> rexNames_;
  std::set<std::string> included_;
  bool sawTopGoal_ = false;
};

}  // namespace

Module loadModule(const std::string& path, SourceManager& sm, TermArena& terms, DiagEngine& diags) {
  int idx = FrontEnd::readFile(path, sm, diags, Loc{});
  if (idx < 0) throw FatalError{};
  return FrontEnd(sm, terms, diags).run(idx, path);
}

Module loadModuleText(const std::string& path, std::string text, SourceManager& sm, TermArena& terms,
                      DiagEngine& diags) {
  int idx = sm.add(path, std::move(text));
  return FrontEnd(sm, terms, diags).run(idx, path);
}

}  // namespace gapps
