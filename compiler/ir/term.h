// Compile-time terms: patterns, goals and (not yet resolved) Rex expressions.
//
// A Term is an s-expression with logic variables (`?x`), built by the front end
// from the source and by the reducer through substitution. Terms are immutable
// and arena-owned; each caches whether it is ground (no variables) and a
// structural hash, so ground terms are never walked by substitution and goals can
// be memoized by value. Bindings form a persistent chain (Env): extending one is
// O(1) and leaves every earlier environment intact, which is what Prolog-style
// backtracking over several alternatives at once needs.
#pragma once

#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <unordered_set>
#include <vector>

#include "support/arena.h"
#include "support/int128.h"
#include "support/source.h"

namespace gapps {

enum class TermKind : uint8_t { Sym, Int, Str, Var, List };

struct Term;

// A list term's children: a view of an array the arena owns (arena.h says why).
class TermList {
public:
  TermList() = default;
  TermList(const Term* const* p, uint32_t n) : p_(p), n_(n) {}
  const Term* const* begin() const { return p_; }
  const Term* const* end() const { return p_ + n_; }
  size_t size() const { return n_; }
  bool empty() const { return n_ == 0; }
  const Term* operator[](size_t i) const { return p_[i]; }
  const Term* back() const { return p_[n_ - 1]; }

private:
  const Term* const* p_ = nullptr;
  uint32_t n_ = 0;
};

struct Term {
  // Fields ordered for size (80 bytes): a large reduction holds millions of terms.
  TermKind kind = TermKind::Sym;
  bool square = false;  // list written with [ ]
  bool ground = true;
  int var = -1;                       // Var: global id (template-local in rule templates)
  const std::string* name = nullptr;  // Sym, Str, and Var (for messages): interned
  i128 ival = 0;
  Loc loc;
  TermList kids;
  uint64_t hash = 0;
  int depth = 1;           // nesting of lists: an atom is 1
  uint32_t treeSize = 1;   // nodes as a tree (shared subterms counted at each use), saturating

  bool isSym() const { return kind == TermKind::Sym; }
  bool isSym(const std::string& s) const { return kind == TermKind::Sym && *name == s; }
  bool isList() const { return kind == TermKind::List; }
  // The head symbol name of a list, or "" if none.
  const std::string& head() const;
  size_t size() const { return kids.size(); }
  const Term* operator[](size_t i) const { return kids[i]; }
};

// One binding in a persistent chain.
struct Binding {
  int var;
  const Term* val;
  const Binding* parent;
};
using Env = const Binding*;  // nullptr: no bindings

// Limits on the terms substitution builds. A term grows without end by a rule
// that wraps its variable (ach (count (s ?n))), and exponentially in size (a
// shared subterm used twice at each step, (p (f ?t ?t))); the functions on terms
// recurse on the depth and walk the tree. The arena flags a term past either
// limit (overflowed()), resolve() stops substituting from then on, and the
// reducer and the Rex lowering stop there with a located error. Source forms
// nest at most kMaxNesting (sexpr.h); an n-ary `and` folds into depth n. The
// terms the front end builds from the source are not checked (their size is
// the source's); the reducer turns the checks on (enableGrowthChecks()).
constexpr int kMaxTermDepth = 10000;
constexpr uint32_t kMaxTermSize = 1000000;

class TermArena {
public:
  const std::string* intern(const std::string& s);
  const Term* sym(const std::string& s, Loc loc);
  const Term* integer(i128 v, Loc loc);
  const Term* str(const std::string& s, Loc loc);
  const Term* var(int id, const std::string* name, Loc loc);
  const Term* list(std::vector<const Term*> kids, Loc loc, bool square = false);

  Env bind(Env env, int var, const Term* val);
  int freshVars(int n) {
    int b = nextVar_;
    nextVar_ += n;
    return b;
  }

  // Follows variable bindings at the top of `t`.
  static const Term* walk(const Term* t, Env env);
  // Substitutes every bound variable, recursively. Ground subterms are shared.
  const Term* resolve(const Term* t, Env env);
  // Renames template-local variables v to base+v (rule instantiation).
  const Term* instantiate(const Term* t, int base);
  // resolve(instantiate(t, base), env) in one pass: the renamed copy of t's
  // variable-holding spine is built once, resolved, instead of once renamed
  // and again resolved (half the terms a rule application makes). O(size of
  // that spine plus the resolved values).
  const Term* instantiateResolved(const Term* t, int base, Env env);
  // Most general unifier extending env, with occurs check; nullopt if none.
  std::optional<Env> unify(const Term* a, const Term* b, Env env);

  size_t termCount() const { return termCount_; }
  // A term past kMaxTermDepth or kMaxTermSize has been built (or resolve() would
  // have recursed past kMaxTermDepth). Sticky.
  bool overflowed() const { return overflow_; }
  void enableGrowthChecks() { checking_ = true; }
  // Something built as a list term of this depth and tree size would be (a goal
  // node, goal.h) is checked against the limits as that term would be. O(1).
  void checkBuilt(int depth, uint32_t treeSize) {
    if (checking_ && (depth > kMaxTermDepth || treeSize > kMaxTermSize)) overflow_ = true;
  }
  // True once after an overflow, for the one place that reports it.
  bool takeOverflowReport() {
    bool first = overflow_ && !overflowReported_;
    overflowReported_ = overflowReported_ || overflow_;
    return first;
  }

private:
  const Term* finish(Term&& t);
  bool occurs(int var, const Term* t, Env env);
  const Term* list(const Term* const* kids, size_t n, Loc loc, bool square);
  ArrayArena<Term> terms_;
  size_t termCount_ = 0;
  ArrayArena<const Term*> kids_;  // the children of list terms
  // resolve() and instantiate() gather a list's new children here (a stack shared
  // by the recursion, addressed by index), not in a vector per list.
  std::vector<const Term*> scratch_;
  ArrayArena<Binding> bindings_;
  std::unordered_set<std::string> names_;
  int nextVar_ = 0;
  bool overflow_ = false;
  bool checking_ = false;
  bool overflowReported_ = false;
  int resolveLevel_ = 0;
};

bool termEqual(const Term* a, const Term* b);
struct TermHash {
  size_t operator()(const Term* t) const { return t->hash; }
};
struct TermEq {
  bool operator()(const Term* a, const Term* b) const { return termEqual(a, b); }
};

std::string toString(const Term* t);
// The text of t, stopping soon after it passes `limit` bytes: O(limit).
std::string toString(const Term* t, size_t limit);
// A key equal for two terms iff they are the same up to renaming of variables.
std::string variantKey(const Term* t, Env env);
// The first variable in t (after env), or nullptr.
const Term* firstVar(const Term* t, Env env);

}  // namespace gapps
