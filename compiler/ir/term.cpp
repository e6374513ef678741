// Compile-time terms, substitution and unification: see term.h.
#include "ir/term.h"

#include <algorithm>
#include <functional>
#include <map>

namespace gapps {

const std::string& Term::head() const {
  static const std::string empty;
  if (kind == TermKind::List && !kids.empty() && kids[0]->kind == TermKind::Sym) return *kids[0]->name;
  return empty;
}

static uint64_t mix(uint64_t h, uint64_t v) {
  h ^= v + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
  return h;
}

const std::string* TermArena::intern(const std::string& s) { return &*names_.insert(s).first; }

const Term* TermArena::finish(Term&& t) {
  uint64_t h = static_cast<uint64_t>(t.kind) * 1315423911u;
  switch (t.kind) {
    case TermKind::Sym:
    case TermKind::Str: h = mix(h, std::hash<std::string>()(*t.name)); break;
    case TermKind::Int:
      h = mix(h, static_cast<uint64_t>(t.ival));
      h = mix(h, static_cast<uint64_t>(t.ival >> 64));
      break;
    case TermKind::Var:
      h = mix(h, static_cast<uint64_t>(t.var));
      t.ground = false;
      break;
    case TermKind::List:
      for (const Term* k : t.kids) {
        h = mix(h, k->hash);
        t.ground = t.ground && k->ground;
        t.depth = std::max(t.depth, k->depth + 1);
        t.treeSize = static_cast<uint32_t>(std::min<uint64_t>(uint64_t{t.treeSize} + k->treeSize, uint64_t{1} << 31));
      }
      if (checking_ && (t.depth > kMaxTermDepth || t.treeSize > kMaxTermSize)) overflow_ = true;
      break;
  }
  t.hash = h;
  ++termCount_;
  return terms_.make(t);
}

const Term* TermArena::sym(const std::string& s, Loc loc) {
  Term t;
  t.kind = TermKind::Sym;
  t.name = intern(s);
  t.loc = loc;
  return finish(std::move(t));
}
const Term* TermArena::integer(i128 v, Loc loc) {
  Term t;
  t.kind = TermKind::Int;
  t.ival = v;
  t.loc = loc;
  return finish(std::move(t));
}
const Term* TermArena::str(const std::string& s, Loc loc) {
  Term t;
  t.kind = TermKind::Str;
  t.name = intern(s);
  t.loc = loc;
  return finish(std::move(t));
}
const Term* TermArena::var(int id, const std::string* name, Loc loc) {
  Term t;
  t.kind = TermKind::Var;
  t.var = id;
  t.name = name;
  t.loc = loc;
  return finish(std::move(t));
}
const Term* TermArena::list(std::vector<const Term*> kids, Loc loc, bool square) {
  return list(kids.data(), kids.size(), loc, square);
}
const Term* TermArena::list(const Term* const* kids, size_t n, Loc loc, bool square) {
  Term t;
  t.kind = TermKind::List;
  t.kids = TermList(kids_.copy(kids, n), static_cast<uint32_t>(n));
  t.loc = loc;
  t.square = square;
  return finish(std::move(t));
}

Env TermArena::bind(Env env, int var, const Term* val) {
  return bindings_.make(Binding{var, val, env});
}

// O(length of the chain) per lookup; chains hold only the bindings made to
// variables of goals (a rule's own variables are substituted at instantiation).
static const Term* lookup(int var, Env env) {
  for (Env b = env; b; b = b->parent)
    if (b->var == var) return b->val;
  return nullptr;
}

const Term* TermArena::walk(const Term* t, Env env) {
  while (t->kind == TermKind::Var) {
    const Term* v = lookup(t->var, env);
    if (!v) return t;
    t = v;
  }
  return t;
}

// After an overflow (term.h) nothing more is substituted: the caller stops at
// its next check, and until then no call recurses past kMaxTermDepth or spends
// more than O(kMaxTermSize) on a term whose tree is exponentially large.
const Term* TermArena::resolve(const Term* t, Env env) {
  if (t->ground || !env || overflow_) return t;
  t = walk(t, env);
  if (t->kind != TermKind::List || t->ground) return t;
  if (resolveLevel_ >= kMaxTermDepth) {
    overflow_ = true;
    return t;
  }
  const size_t at = scratch_.size();
  bool changed = false;
  ++resolveLevel_;
  for (const Term* k : t->kids) {
    const Term* r = resolve(k, env);
    changed = changed || r != k;
    scratch_.push_back(r);
  }
  --resolveLevel_;
  const Term* out = changed ? list(scratch_.data() + at, t->kids.size(), t->loc, t->square) : t;
  scratch_.resize(at);
  return out;
}

const Term* TermArena::instantiate(const Term* t, int base) {
  if (t->ground) return t;
  if (t->kind == TermKind::Var) return var(base + t->var, t->name, t->loc);
  const size_t at = scratch_.size();
  for (const Term* k : t->kids) scratch_.push_back(instantiate(k, base));
  const Term* out = list(scratch_.data() + at, t->kids.size(), t->loc, t->square);
  scratch_.resize(at);
  return out;
}

// Mirrors resolve() on the instantiated term level by level (the same depth
// count and overflow stop), so the result is the same term.
const Term* TermArena::instantiateResolved(const Term* t, int base, Env env) {
  if (t->ground) return t;
  if (!env || overflow_) return instantiate(t, base);
  if (t->kind == TermKind::Var) {
    // resolve() walks the renamed variable to its value, then resolves that
    const Term* v = lookup(base + t->var, env);
    return v ? resolve(v, env) : var(base + t->var, t->name, t->loc);
  }
  if (resolveLevel_ >= kMaxTermDepth) {
    overflow_ = true;
    return instantiate(t, base);
  }
  const size_t at = scratch_.size();
  ++resolveLevel_;
  for (const Term* k : t->kids) {
    const Term* r = instantiateResolved(k, base, env);
    scratch_.push_back(r);
  }
  --resolveLevel_;
  const Term* out = list(scratch_.data() + at, t->kids.size(), t->loc, t->square);
  scratch_.resize(at);
  return out;
}

bool TermArena::occurs(int v, const Term* t, Env env) {
  t = walk(t, env);
  if (t->kind == TermKind::Var) return t->var == v;
  if (t->kind != TermKind::List || t->ground) return false;
  for (const Term* k : t->kids)
    if (occurs(v, k, env)) return true;
  return false;
}

std::optional<Env> TermArena::unify(const Term* a, const Term* b, Env env) {
  a = walk(a, env);
  b = walk(b, env);
  if (a == b) return env;
  if (a->kind == TermKind::Var) {
    if (b->kind == TermKind::Var && b->var == a->var) return env;
    if (occurs(a->var, b, env)) return std::nullopt;
    return bind(env, a->var, b);
  }
  if (b->kind == TermKind::Var) return unify(b, a, env);
  if (a->kind != b->kind) return std::nullopt;
  switch (a->kind) {
    case TermKind::Sym:
    case TermKind::Str: return a->name == b->name ? std::optional<Env>(env) : std::nullopt;
    case TermKind::Int: return a->ival == b->ival ? std::optional<Env>(env) : std::nullopt;
    case TermKind::List: {
      if (a->kids.size() != b->kids.size()) return std::nullopt;
      if (a->ground && b->ground) return termEqual(a, b) ? std::optional<Env>(env) : std::nullopt;
      for (size_t i = 0; i < a->kids.size(); ++i) {
        auto e = unify(a->kids[i], b->kids[i], env);
        if (!e) return std::nullopt;
        env = *e;
      }
      return env;
    }
    case TermKind::Var: break;
  }
  return std::nullopt;
}

bool termEqual(const Term* a, const Term* b) {
  if (a == b) return true;
  if (a->hash != b->hash || a->kind != b->kind) return false;
  switch (a->kind) {
    case TermKind::Sym:
    case TermKind::Str: return a->name == b->name;
    case TermKind::Int: return a->ival == b->ival;
    case TermKind::Var: return a->var == b->var;
    case TermKind::List:
      if (a->kids.size() != b->kids.size()) return false;
      for (size_t i = 0; i < a->kids.size(); ++i)
        if (!termEqual(a->kids[i], b->kids[i])) return false;
      return true;
  }
  return false;
}

static void print(const Term* t, std::string& out, size_t limit) {
  if (out.size() > limit) return;
  switch (t->kind) {
    case TermKind::Sym: out += *t->name; break;
    case TermKind::Int: out += toString(t->ival); break;
    case TermKind::Var: out += t->name ? *t->name : "?_"; break;
    case TermKind::Str:
      out += '"';
      for (char c : *t->name) {
        if (c == '"' || c == '\\') out += '\\';
        out += c;
      }
      out += '"';
      break;
    case TermKind::List:
      out += t->square ? '[' : '(';
      for (size_t i = 0; i < t->kids.size(); ++i) {
        if (i) out += ' ';
        print(t->kids[i], out, limit);
        if (out.size() > limit) return;
      }
      out += t->square ? ']' : ')';
      break;
  }
}

std::string toString(const Term* t) { return toString(t, SIZE_MAX); }

std::string toString(const Term* t, size_t limit) {
  std::string s;
  print(t, s, limit);
  return s;
}

static void variant(const Term* t, Env env, std::map<int, int>& names, std::string& out) {
  t = TermArena::walk(t, env);
  switch (t->kind) {
    case TermKind::Var: {
      auto it = names.emplace(t->var, static_cast<int>(names.size())).first;
      out += "?" + std::to_string(it->second);
      break;
    }
    case TermKind::List:
      out += '(';
      for (const Term* k : t->kids) {
        variant(k, env, names, out);
        out += ' ';
      }
      out += ')';
      break;
    case TermKind::Str: out += '"' + *t->name + '"'; break;
    default: print(t, out, SIZE_MAX);
  }
}

std::string variantKey(const Term* t, Env env) {
  std::map<int, int> names;
  std::string out;
  variant(t, env, names, out);
  return out;
}

const Term* firstVar(const Term* t, Env env) {
  t = TermArena::walk(t, env);
  if (t->kind == TermKind::Var) return t;
  if (t->kind != TermKind::List || t->ground) return nullptr;
  for (const Term* k : t->kids)
    if (const Term* v = firstVar(k, env)) return v;
  return nullptr;
}

}  // namespace gapps
