// Property test of the paper's correctness theorem (§2.1-2.2), on random programs,
// and of state (LANGUAGE.md, "State"): random programs with state as sequences
// of steps (StepSequencesAgreeWithTheModel, below).
//
// For random small programs (tests/gen, kind random) and random input vectors:
//   (a) the action the evaluator chooses leads to the top goal, by the leads-to
//       relation of §2.1, computed here by an interpreter of the generator's own
//       model of the program (it shares no code with reduce.cpp or lower_rex.cpp):
//         a ~> (do i x)        iff a_i = x (the value stored into field i)
//         a ~> (and A B)       iff a ~> A and a ~> B, or a ~> the body of a
//                              conjunctive rule matching (A, B) or (B, A)
//         a ~> (or A B ..)     iff a leads to one of them
//         a ~> (if p A B)      iff p ? a ~> A : a ~> B   (no B: false when not p)
//         a ~> (not G)         through one step of the negation normal form
//                              ((not (do ..)) leads nowhere: its program is empty)
//         a ~> (ach/maint P)   iff a ~> the body of some rule whose head matches,
//                              for some grounding of the body's own variables
//         a ~> (prio G1 .. Gn) iff cond(dom Π1, a ~> G1, cond(dom Π2, a ~> G2, .. a ~> Gn)),
//                              dom Πi computed by compiling Gi (instantiated) as the
//                              top goal of a program of its own and evaluating it
//       Fields with a user defmergeability or defmerge are not checked (their
//       merged values are the user's functions, not equal to either side).
//       For programs without prio, every pair whose condition is true is checked
//       (weak satisfaction: ∀i. ci → ai ~> G), not only the chosen one.
//   (c) exactness, by a second, concrete reading of §2.2 (Interp::offers): the
//       actions the true pairs offer at the input are computed on values (cross
//       products of values, user mergeability and merge evaluated, `prio` taking
//       the first alternative that offers anything); `error` must be true exactly
//       when nothing is offered, the chosen pair's action must be offered, and
//       without prio the true pairs' actions must be exactly the offered ones.
//       The dom of each prio alternative is taken from this, and cross-checked
//       against the alternative compiled as a program of its own.
//       (Leads-to alone is soundness: a reducer that offers too little, e.g. one
//       whose De Morgan turns (not (and A B)) into (and ¬A ¬B), still passes (a).)
//   (b) `error` is true exactly when no pair's condition is true, `pair` is the
//       first true one and the outputs are its action stored into the fields:
//       every condition and action is evaluated again by a direct recursive walk
//       of the DAG (ExprDag::apply per node), independently of the Evaluator.
//
// The interpreter relies on the generator's restrictions (gen.h): acyclic rules,
// goals ground when reduced except the binder goals, compile-time variables
// ranging over small finite sets (so "some grounding" is an enumeration).
//
// Cost: programs x inputs x the size of the expanded goal tree; about 10 s in a
// Release build on a loaded 2-core machine. Sanitizer and Debug builds run a
// tenth of the programs.
// GAPPS_PROPERTY_PROGRAMS=N overrides the number of programs, GAPPS_PROPERTY_SEED
// the first seed (program i has seed SEED+i and size 1 + i % 6: reproduce one with
// `gapps-gen --seed S --size N`).
#include <gtest/gtest.h>

#include <cstdlib>
#include <map>
#include <set>
#include <sstream>

#include "pipeline/compile.h"
#include "ir/eval.h"
#include "ir/flatten.h"
#include "gen.h"

namespace {

using namespace gapps;
namespace gen = gapps::gen;

#if defined(__SANITIZE_ADDRESS__) || !defined(NDEBUG)
constexpr int kDefaultPrograms = 100;
#else
constexpr int kDefaultPrograms = 1000;
#endif
constexpr int kInputsPerProgram = 40;

int envInt(const char* name, int dflt) {
  const char* v = std::getenv(name);
  return v && *v ? std::atoi(v) : dflt;
}

std::string str(i128 v) { return toString(v); }

// A value of the interpreter: integers and bools exact (bools 0/1), strings as text.
struct Val {
  i128 v = 0;
  std::string s;
  bool isStr = false;
  int uintWidth = 0;  // N where the value is a (uint N) input's, named or through a Rex parameter
};

struct ParamVal {
  Val v;
  std::string text;  // the argument as ground Rex text (for the dom programs)
};

struct Scope {
  std::map<std::string, gen::Atom> vars;  // compile-time variables, bound to ground atoms
  std::map<std::string, ParamVal> params;
};

// The value stored into a field of `width` bits: modulo 2^width, two's complement.
i128 wrap(i128 v, int width, bool isSigned) {
  i128 m = static_cast<i128>(1) << width;
  i128 r = v % m;
  if (r < 0) r += m;
  if (isSigned && r >= m / 2) r -= m;
  return r;
}

class Failure : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

// ---- the interpreter of the leads-to relation ----------------------------------

class Interp {
public:
  Interp(const gen::RandomProgram& p, const Program& prog) : p_(p), prog_(prog) {
    for (size_t f = 0; f < p.fields.size(); ++f) excepted_.push_back(p.mergeability[f] || p.merge[f]);
  }

  bool excepted(size_t f) const { return excepted_[f]; }

  // Does `action` (stored field values) lead to the top goal under `inputs`?
  bool leadsTop(const std::vector<i128>& inputs, const std::vector<i128>& action) {
    in_ = &inputs;
    act_ = &action;
    return leads(*p_.top, Scope{});
  }

  // The states' next values: each defnext on values, over the inputs and
  // current states (`leaves`) and the action as stored, wrapped into its
  // state's type; every defnext reads the current values (LANGUAGE.md).
  std::vector<i128> nextState(const std::vector<i128>& leaves, const std::vector<i128>& action) {
    in_ = &leaves;
    act_ = &action;
    std::vector<i128> out;
    for (const gen::StateSpec& s : p_.states) {
      const i128 v = rex(*s.next, Scope{}).v;
      out.push_back(s.type == gen::Type::Bool ? (v != 0) : wrap(v, s.width, s.isSigned));
    }
    act_ = nullptr;
    return out;
  }

  int domCompiles() const { return static_cast<int>(dom_.size()); }
  int prioDecisions() const { return prioDecisions_; }

private:
  // ---- Rex ----

  Val rex(const gen::Rex& r, const Scope& sc) const {
    Val out;
    switch (r.kind) {
      case gen::Rex::IntLit:
      case gen::Rex::BoolLit: out.v = r.ival; return out;
      case gen::Rex::StrLit:
        out.isStr = true;
        out.s = r.text;
        return out;
      case gen::Rex::Input: {
        out.v = (*in_)[static_cast<size_t>(r.index)];
        const gen::InputSpec& spec = p_.inputs[static_cast<size_t>(r.index)];
        if (spec.type == gen::Type::Int && !spec.isSigned) out.uintWidth = spec.width;
        return out;
      }
      case gen::Rex::State: {  // the vector: the inputs, then the states' current values
        out.v = (*in_)[p_.inputs.size() + static_cast<size_t>(r.index)];
        const gen::StateSpec& spec = p_.states[static_cast<size_t>(r.index)];
        if (spec.type == gen::Type::Int && !spec.isSigned) out.uintWidth = spec.width;  // as of an input
        return out;
      }
      case gen::Rex::Field: {  // a defnext's: the action as stored this step
        const size_t f = static_cast<size_t>(r.index);
        if (!act_) throw Failure("interpreter: a field read outside a defnext");
        if (p_.fields[f].type == gen::Type::Str) {
          out.isStr = true;
          out.s = prog_.stringTables[f][static_cast<size_t>((*act_)[f])];
          return out;
        }
        out.v = (*act_)[f];
        return out;
      }
      case gen::Rex::Const:
        for (const auto& c : p_.consts)
          if (c.first == r.text) out.v = c.second;
        return out;
      case gen::Rex::Param: {
        auto it = sc.params.find(r.text);
        if (it == sc.params.end()) throw Failure("interpreter: unbound Rex parameter " + r.text);
        return it->second.v;
      }
      case gen::Rex::Var: {
        gen::Atom a = atom({gen::Atom::Var, r.text, 0}, sc);
        if (a.kind != gen::Atom::Int) throw Failure("interpreter: variable ?" + r.text + " is not an integer");
        out.v = a.value;
        return out;
      }
      case gen::Rex::Call: {
        Val v = call(r, sc);
        v.uintWidth = 0;  // a call is an expression, even where its body is a parameter
        return v;
      }
      case gen::Rex::Op: break;
    }
    const std::string& op = r.text;
    std::vector<Val> a;
    if (op == "if") {  // a multiplexer: only the chosen side matters
      Val v = rex(*r.args[0], sc).v ? rex(*r.args[1], sc) : rex(*r.args[2], sc);
      v.uintWidth = 0;  // an expression, whichever side it takes
      return v;
    }
    for (const gen::RexP& x : r.args) a.push_back(rex(*x, sc));
    auto b = [](bool x) {
      Val v;
      v.v = x ? 1 : 0;
      return v;
    };
    auto n = [](i128 x) {
      Val v;
      v.v = x;
      return v;
    };
    if (op == "+") {
      i128 t = 0;
      for (const Val& x : a) t += x.v;
      return n(t);
    }
    if (op == "-") return n(a.size() == 1 ? -a[0].v : a[0].v - a[1].v);
    if (op == "*") return n(a[0].v * a[1].v);
    if (op == "abs") return n(a[0].v < 0 ? -a[0].v : a[0].v);
    if (op == "min") return n(std::min(a[0].v, a[1].v));
    if (op == "max") return n(std::max(a[0].v, a[1].v));
    if (op == "shl") return n(a[0].v * (static_cast<i128>(1) << r.shift));
    if (op == "shr") {  // floor division by 2^k (arithmetic on negative values)
      i128 d = static_cast<i128>(1) << r.shift, q = a[0].v / d;
      if (a[0].v % d != 0 && a[0].v < 0) --q;
      return n(q);
    }
    if (op == "bitand") return n(a[0].v & a[1].v);
    if (op == "bitor") return n(a[0].v | a[1].v);
    if (op == "bitxor") return n(a[0].v ^ a[1].v);
    if (op == "bitnot")  // LANGUAGE.md: 2^N-1-a of a (uint N) input, else the exact -a-1
      return n(a[0].uintWidth ? (static_cast<i128>(1) << a[0].uintWidth) - 1 - a[0].v : -a[0].v - 1);
    if (op == "=") return b(a[0].isStr ? a[0].s == a[1].s : a[0].v == a[1].v);
    if (op == "/=" || op == "!=") return b(a[0].isStr ? a[0].s != a[1].s : a[0].v != a[1].v);
    if (op == "<") return b(a[0].v < a[1].v);
    if (op == "<=") return b(a[0].v <= a[1].v);
    if (op == ">") return b(a[0].v > a[1].v);
    if (op == ">=") return b(a[0].v >= a[1].v);
    if (op == "and") {
      bool t = true;
      for (const Val& x : a) t = t && x.v;
      return b(t);
    }
    if (op == "or") {
      bool t = false;
      for (const Val& x : a) t = t || x.v;
      return b(t);
    }
    if (op == "not") return b(!a[0].v);
    if (op == "xor") return b((a[0].v != 0) != (a[1].v != 0));
    throw Failure("interpreter: unknown operator " + op);
  }

  // defrex: the first head, in source order, whose dispatch arguments match.
  Val call(const gen::Rex& r, const Scope& sc) const {
    const gen::RexFamily& f = p_.families[static_cast<size_t>(r.index)];
    for (const gen::RexHead& h : f.heads) {
      Scope inner;
      bool ok = true;
      for (size_t k = 0; k < h.args.size() && ok; ++k) {
        const gen::Rex::CallArg& a = r.callArgs[k];
        if (f.isParam[k]) {
          inner.params[h.args[k].name] = {rex(*a.expr, sc), ""};
          continue;
        }
        ok = matchAtom(h.args[k], atom(a.atom, sc), inner.vars);
      }
      if (ok) return rex(*h.body, inner);
    }
    throw Failure("interpreter: no defrex head matches a call of " + f.name);
  }

  gen::Atom atom(const gen::Atom& a, const Scope& sc) const {
    if (a.kind != gen::Atom::Var) return a;
    auto it = sc.vars.find(a.name);
    if (it == sc.vars.end()) throw Failure("interpreter: unbound compile-time variable ?" + a.name);
    return it->second;
  }

  // One-way match of a head atom against a ground atom, extending `binds`.
  static bool matchAtom(const gen::Atom& head, const gen::Atom& ground, std::map<std::string, gen::Atom>& binds) {
    if (head.kind != gen::Atom::Var) return head == ground;
    auto it = binds.find(head.name);
    if (it != binds.end()) return it->second == ground;
    binds[head.name] = ground;
    return true;
  }

  std::string atomText(const gen::Atom& a) const { return gen::renderAtom(a, [](const std::string&, bool) { return std::nullopt; }); }

  gen::Subst substOf(const Scope& sc) const {
    return [this, &sc](const std::string& name, bool isVar) -> std::optional<std::string> {
      if (isVar) {
        auto it = sc.vars.find(name);
        if (it == sc.vars.end()) return std::nullopt;
        return atomText(it->second);
      }
      auto it = sc.params.find(name);
      if (it == sc.params.end()) return std::nullopt;
      return it->second.text;
    };
  }

  // ---- goals ----

  i128 stored(size_t f, const Val& v) const {
    const gen::FieldSpec& fs = p_.fields[f];
    if (fs.type == gen::Type::Int) return wrap(v.v, fs.width, fs.isSigned);
    if (fs.type == gen::Type::Bool) return v.v ? 1 : 0;
    // A string the field's table lacks is one no pair can output: it never equals the output.
    return prog_.stringIndex(f, v.s);
  }

  static gen::GoalP notOf(const gen::GoalP& g) {
    auto n = std::make_shared<gen::Goal>();
    n->kind = gen::Goal::Not;
    n->kids = {g};
    return n;
  }

  // (not g) pushed one level inward, as LANGUAGE.md states it; nullptr: the empty program.
  static gen::GoalP negate(const gen::Goal& g) {
    auto out = std::make_shared<gen::Goal>();
    switch (g.kind) {
      case gen::Goal::Do: return nullptr;
      case gen::Goal::Not: return g.kids[0];
      case gen::Goal::And:  // (and (and A B) C): (or (not (and A B)) (not C)) ~ (or ¬A ¬B ¬C)
        out->kind = gen::Goal::Or;
        for (const gen::GoalP& k : g.kids) out->kids.push_back(notOf(k));
        return out;
      case gen::Goal::Or:  // (and (and ¬A ¬B) ¬C): operands are `not`s, no conjunctive rule applies
        out->kind = gen::Goal::And;
        for (const gen::GoalP& k : g.kids) out->kids.push_back(notOf(k));
        return out;
      case gen::Goal::If:
        out->kind = gen::Goal::If;
        out->cond = g.cond;
        for (const gen::GoalP& k : g.kids) out->kids.push_back(notOf(k));
        return out;
      case gen::Goal::Ach:
      case gen::Goal::Maint:
        *out = g;
        out->kind = g.kind == gen::Goal::Ach ? gen::Goal::Maint : gen::Goal::Ach;
        out->pat.negated = !g.pat.negated;
        return out;
      case gen::Goal::Prio:
      case gen::Goal::PrioAnd: throw Failure("interpreter: `not` over prio (the generator must not write it)");
    }
    return nullptr;
  }

  bool leads(const gen::Goal& g, const Scope& sc) {
    switch (g.kind) {
      case gen::Goal::Do: {
        size_t f = static_cast<size_t>(g.field);
        if (excepted_[f]) return true;
        return (*act_)[f] == stored(f, rex(*g.value, sc));
      }
      case gen::Goal::And: return leadsAnd(g.kids, g.kids.size(), sc);
      case gen::Goal::Or:
        for (const gen::GoalP& k : g.kids)
          if (leads(*k, sc)) return true;
        return false;
      case gen::Goal::Not: {
        gen::GoalP n = negate(*g.kids[0]);
        return n && leads(*n, sc);
      }
      case gen::Goal::If:
        if (rex(*g.cond, sc).v) return leads(*g.kids[0], sc);
        return g.kids.size() == 2 && leads(*g.kids[1], sc);
      case gen::Goal::Ach:
      case gen::Goal::Maint: return leadsGoal(g, sc);
      case gen::Goal::Prio: {
        std::vector<std::vector<gen::GoalP>> alts;
        for (const gen::GoalP& k : g.kids) alts.push_back({k});
        return leadsPrio(alts, sc);
      }
      case gen::Goal::PrioAnd: {
        // (prio (and G1 .. Gn) (and G1 .. Gn-1) .. G1)
        std::vector<std::vector<gen::GoalP>> alts;
        for (size_t n = g.kids.size(); n >= 1; --n) alts.push_back(std::vector<gen::GoalP>(g.kids.begin(), g.kids.begin() + static_cast<long>(n)));
        return leadsPrio(alts, sc);
      }
    }
    return false;
  }

  // The n-ary `and` of kids[0..n), folded left: (and (and k0 k1) k2) ..
  bool leadsAnd(const std::vector<gen::GoalP>& kids, size_t n, const Scope& sc) {
    if (n == 1) return leads(*kids[0], sc);
    if (leadsAnd(kids, n - 1, sc) && leads(*kids[n - 1], sc)) return true;
    return n == 2 && leadsConj(*kids[0], *kids[1], sc);
  }

  static bool isGoal(const gen::Goal& g) { return g.kind == gen::Goal::Ach || g.kind == gen::Goal::Maint; }

  // The ground pattern of an ach/maint goal under sc.
  gen::Pattern groundPattern(const gen::Goal& g, const Scope& sc) const {
    gen::Pattern p = g.pat;
    for (gen::Atom& a : p.args) a = atom(a, sc);
    return p;
  }

  bool matchHead(const gen::Head& h, const gen::Goal& g, const gen::Pattern& gp, std::map<std::string, gen::Atom>& binds) const {
    if (h.maint != (g.kind == gen::Goal::Maint)) return false;
    if (h.pat.pred != gp.pred || h.pat.negated != gp.negated || h.pat.args.size() != gp.args.size()) return false;
    if (h.params.size() != g.args.size()) return false;
    for (size_t k = 0; k < gp.args.size(); ++k)
      if (!matchAtom(h.pat.args[k], gp.args[k], binds)) return false;
    return true;
  }

  void bindParams(const gen::Head& h, const gen::Goal& g, const Scope& caller, Scope& inner) const {
    for (size_t k = 0; k < h.params.size(); ++k)
      inner.params[h.params[k]] = {rex(*g.args[k], caller), gen::renderRex(p_, *g.args[k], substOf(caller))};
  }

  // The rule's body under `inner`, for some grounding of its own variables.
  bool leadsBody(const gen::Rule& r, Scope inner, size_t k = 0) {
    if (k == r.bodyVars.size()) return leads(*r.body, inner);
    const auto& [name, sort] = r.bodyVars[k];
    if (sort == gen::Sort::Obj) {
      for (const std::string& o : gen::kObjs) {
        inner.vars[name] = {gen::Atom::Sym, o, 0};
        if (leadsBody(r, inner, k + 1)) return true;
      }
    } else {
      for (int64_t v : gen::kNums) {
        inner.vars[name] = {gen::Atom::Int, "", v};
        if (leadsBody(r, inner, k + 1)) return true;
      }
    }
    return false;
  }

  bool leadsGoal(const gen::Goal& g, const Scope& sc) {
    gen::Pattern gp = groundPattern(g, sc);
    for (const gen::Rule& r : p_.rules) {
      if (r.heads.size() != 1) continue;
      Scope inner;
      if (!matchHead(r.heads[0], g, gp, inner.vars)) continue;
      bindParams(r.heads[0], g, sc, inner);
      if (leadsBody(r, inner)) return true;
    }
    return false;
  }

  // The conjunctive rules matching (A, B), else (B, A), each at most once.
  bool leadsConj(const gen::Goal& a, const gen::Goal& b, const Scope& sc) {
    if (!isGoal(a) || !isGoal(b)) return false;
    gen::Pattern pa = groundPattern(a, sc), pb = groundPattern(b, sc);
    for (const gen::Rule& r : p_.rules) {
      if (r.heads.size() != 2) continue;
      for (int order = 0; order < 2; ++order) {
        const gen::Goal& x = order == 0 ? a : b;
        const gen::Goal& y = order == 0 ? b : a;
        Scope inner;
        if (!matchHead(r.heads[0], x, order == 0 ? pa : pb, inner.vars) ||
            !matchHead(r.heads[1], y, order == 0 ? pb : pa, inner.vars))
          continue;
        bindParams(r.heads[0], x, sc, inner);
        bindParams(r.heads[1], y, sc, inner);
        if (leadsBody(r, inner)) return true;
        break;
      }
    }
    return false;
  }

  bool leadsPrio(const std::vector<std::vector<gen::GoalP>>& alts, const Scope& sc) {
    for (size_t i = 0; i + 1 < alts.size(); ++i) {
      ++prioDecisions_;
      if (domOf(alts[i], sc)) return leadsAnd(alts[i], alts[i].size(), sc);
    }
    return leadsAnd(alts.back(), alts.back().size(), sc);
  }

  // dom(Π) of an alternative: computed from the concrete semantics below, and
  // checked against the compiler's own program for that goal (compiled alone).
  bool domOf(const std::vector<gen::GoalP>& conj, const Scope& sc) {
    bool concrete = !offersAnd(conj, conj.size(), sc).empty();
    if (dom(conj, sc) != concrete)
      throw Failure("dom of the prio alternative " + lastDomText_ + ": its program compiled alone says " +
                    (concrete ? "false" : "true") + ", the concrete semantics " + (concrete ? "true" : "false"));
    return concrete;
  }

public:
  // ---- the concrete semantics of eval (§2.2) at one input ----
  //
  // offers(G): the actions of the pairs of eval(G) whose condition is true at the
  // input, as partial vectors of exact values (nullopt: ⊥), in order. It follows
  // the paper's definitions on values instead of expressions: `and` crosses the
  // offers (mergeable: equal values, or the user's defmergeability, evaluated;
  // merged: the user's defmerge, evaluated, else the left value), `or` and ach/maint
  // concatenate, `if` picks a side, `prio` gives the first alternative that offers
  // anything. So the true pairs of the reduced program must offer exactly these
  // actions, and `error` must be true exactly when there are none.
  using Act = std::vector<std::optional<Val>>;

  std::vector<Act> offersTop(const std::vector<i128>& inputs) {
    in_ = &inputs;
    return offers(*p_.top, Scope{});
  }

  // A partial action as stored values (wrapped ints, 0/1, string table indices);
  // ⊥ is kBottom.
  static constexpr i128 kBottom = -(static_cast<i128>(1) << 100);
  std::vector<i128> storedAct(const Act& a) const {
    std::vector<i128> v;
    for (size_t f = 0; f < a.size(); ++f) v.push_back(a[f] ? stored(f, *a[f]) : kBottom);
    return v;
  }

private:
  static bool sameVal(const Val& a, const Val& b) { return a.isStr ? a.s == b.s : a.v == b.v; }

  std::vector<Act> offers(const gen::Goal& g, const Scope& sc) {
    std::vector<Act> out;
    switch (g.kind) {
      case gen::Goal::Do: {
        Act a(p_.fields.size());
        a[static_cast<size_t>(g.field)] = rex(*g.value, sc);
        out.push_back(a);
        return out;
      }
      case gen::Goal::And: return offersAnd(g.kids, g.kids.size(), sc);
      case gen::Goal::Or:
        for (const gen::GoalP& k : g.kids) {
          std::vector<Act> o = offers(*k, sc);
          out.insert(out.end(), o.begin(), o.end());
        }
        return out;
      case gen::Goal::Not: {
        gen::GoalP n = negate(*g.kids[0]);
        return n ? offers(*n, sc) : out;
      }
      case gen::Goal::If:
        if (rex(*g.cond, sc).v) return offers(*g.kids[0], sc);
        return g.kids.size() == 2 ? offers(*g.kids[1], sc) : out;
      case gen::Goal::Ach:
      case gen::Goal::Maint: {
        gen::Pattern gp = groundPattern(g, sc);
        for (const gen::Rule& r : p_.rules) {
          if (r.heads.size() != 1) continue;
          Scope inner;
          if (!matchHead(r.heads[0], g, gp, inner.vars)) continue;
          bindParams(r.heads[0], g, sc, inner);
          offersBody(r, inner, 0, out);
        }
        return out;
      }
      case gen::Goal::Prio:
        for (const gen::GoalP& k : g.kids) {
          out = offers(*k, sc);
          if (!out.empty()) return out;
        }
        return out;
      case gen::Goal::PrioAnd:
        for (size_t n = g.kids.size(); n >= 1; --n) {
          out = offersAnd(std::vector<gen::GoalP>(g.kids.begin(), g.kids.begin() + static_cast<long>(n)), n, sc);
          if (!out.empty()) return out;
        }
        return out;
    }
    return out;
  }

  // Every grounding of the rule's own variables, in order.
  void offersBody(const gen::Rule& r, Scope inner, size_t k, std::vector<Act>& out) {
    if (k == r.bodyVars.size()) {
      std::vector<Act> o = offers(*r.body, inner);
      out.insert(out.end(), o.begin(), o.end());
      return;
    }
    const auto& [name, sort] = r.bodyVars[k];
    if (sort == gen::Sort::Obj) {
      for (const std::string& o : gen::kObjs) {
        inner.vars[name] = {gen::Atom::Sym, o, 0};
        offersBody(r, inner, k + 1, out);
      }
    } else {
      for (int64_t v : gen::kNums) {
        inner.vars[name] = {gen::Atom::Int, "", v};
        offersBody(r, inner, k + 1, out);
      }
    }
  }

  // (and k0 .. kn-1) folded left; a binary and of two ach/maint goals that some
  // conjunctive rule matches is the union of those rules' bodies instead.
  std::vector<Act> offersAnd(const std::vector<gen::GoalP>& kids, size_t n, const Scope& sc) {
    if (n == 1) return offers(*kids[0], sc);
    if (n == 2 && isGoal(*kids[0]) && isGoal(*kids[1])) {
      std::vector<Act> out;
      if (offersConj(*kids[0], *kids[1], sc, out)) return out;
    }
    std::vector<Act> left = offersAnd(kids, n - 1, sc), right = offers(*kids[n - 1], sc), out;
    for (const Act& a : left)
      for (const Act& b : right) {
        Act m(a.size());
        bool ok = true;
        for (size_t f = 0; f < a.size() && ok; ++f) {
          if (!a[f] || !b[f]) {
            m[f] = a[f] ? a[f] : b[f];
            continue;
          }
          Scope vs;
          vs.params["v1"] = {*a[f], ""};
          vs.params["v2"] = {*b[f], ""};
          ok = p_.mergeability[f] ? rex(*p_.mergeability[f], vs).v != 0 : sameVal(*a[f], *b[f]);
          m[f] = p_.merge[f] ? rex(*p_.merge[f], vs) : *a[f];
        }
        if (ok) out.push_back(std::move(m));
      }
    return out;
  }

  // The conjunctive rules matching (A, B), else (B, A), each at most once, in
  // source order; false if none matches.
  bool offersConj(const gen::Goal& a, const gen::Goal& b, const Scope& sc, std::vector<Act>& out) {
    gen::Pattern pa = groundPattern(a, sc), pb = groundPattern(b, sc);
    bool any = false;
    for (const gen::Rule& r : p_.rules) {
      if (r.heads.size() != 2) continue;
      for (int order = 0; order < 2; ++order) {
        const gen::Goal& x = order == 0 ? a : b;
        const gen::Goal& y = order == 0 ? b : a;
        Scope inner;
        if (!matchHead(r.heads[0], x, order == 0 ? pa : pb, inner.vars) ||
            !matchHead(r.heads[1], y, order == 0 ? pb : pa, inner.vars))
          continue;
        bindParams(r.heads[0], x, sc, inner);
        bindParams(r.heads[1], y, sc, inner);
        offersBody(r, inner, 0, out);
        any = true;
        break;
      }
    }
    return any;
  }

  // dom(Π) of the `and` of `conj` (one goal: that goal), instantiated under sc:
  // true iff its program, compiled on its own, has a true condition here.
  bool dom(const std::vector<gen::GoalP>& conj, const Scope& sc) {
    std::string text;
    if (conj.size() == 1) {
      text = gen::renderGoal(p_, *conj[0], substOf(sc));
    } else {
      text = "(and";
      for (const gen::GoalP& k : conj) text += " " + gen::renderGoal(p_, *k, substOf(sc));
      text += ")";
    }
    lastDomText_ = text;
    auto it = dom_.find(text);
    if (it == dom_.end()) {
      DomProgram d;
      d.c = compileText("dom.gapps", gen::render(p_, &text), {});
      if (!d.c->ok()) throw Failure("the dom program of " + text + " does not compile:\n" + d.c->diags.render());
      d.ev = std::make_unique<Evaluator>(*d.c->program);
      it = dom_.emplace(text, std::move(d)).first;
    }
    return !it->second.ev->run(*in_).error;
  }

  struct DomProgram {
    std::unique_ptr<Compilation> c;
    std::unique_ptr<Evaluator> ev;
  };

  const gen::RandomProgram& p_;
  const Program& prog_;
  std::vector<bool> excepted_;
  const std::vector<i128>* in_ = nullptr;
  const std::vector<i128>* act_ = nullptr;
  std::map<std::string, DomProgram> dom_;
  std::string lastDomText_;
  int prioDecisions_ = 0;
};

// ---- the DAG, evaluated again -----------------------------------------------------

class DagWalk {
public:
  DagWalk(const ExprDag& dag, const std::vector<i128>& inputs) : dag_(dag), in_(inputs), memo_(dag.size()) {}
  i128 value(NodeId id) {
    auto& m = memo_[static_cast<size_t>(id)];
    if (m) return *m;
    const Node& n = dag_.node(id);
    i128 v;
    if (n.op == Op::Const) {
      v = n.value;
    } else if (n.op == Op::Input || n.op == Op::State) {  // the inputs, then the states
      v = in_[static_cast<size_t>(n.op == Op::State ? dag_.inputCount() + n.value : n.value)];
    } else if (n.op == Op::Mux) {
      v = value(n.args[0]) ? value(n.args[1]) : value(n.args[2]);
    } else {
      std::vector<i128> a;
      for (NodeId x : n.args) a.push_back(value(x));
      v = ExprDag::apply(n.op, a, n.value, n.type);
    }
    m = v;
    return v;
  }

private:
  const ExprDag& dag_;
  const std::vector<i128>& in_;
  std::vector<std::optional<i128>> memo_;
};

bool hasPrio(const gen::Goal& g) {
  if (g.kind == gen::Goal::Prio || g.kind == gen::Goal::PrioAnd) return true;
  for (const gen::GoalP& k : g.kids)
    if (hasPrio(*k)) return true;
  return false;
}

uint64_t mix(uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// Random inputs, biased toward small values and the edges of the range, where
// the generated comparisons (constants in [-10, 20]) change outcome.
std::vector<i128> randomInputs(const gen::RandomProgram& p, uint64_t& state) {
  std::vector<i128> v;
  for (const gen::InputSpec& in : p.inputs) {
    uint64_t r = mix(state++);
    if (in.type == gen::Type::Bool) {
      v.push_back(r & 1);
      continue;
    }
    i128 lo = in.isSigned ? -(static_cast<i128>(1) << (in.width - 1)) : 0;
    i128 hi = in.isSigned ? (static_cast<i128>(1) << (in.width - 1)) - 1 : (static_cast<i128>(1) << in.width) - 1;
    i128 x;
    switch (r % 5) {
      case 0:
      case 1: x = static_cast<i128>((r >> 8) % 31) - 10; break;  // [-10, 20]
      case 2: x = (r >> 8) % 2 ? lo : hi; break;
      default: x = lo + static_cast<i128>((r >> 8) % static_cast<uint64_t>(hi - lo + 1)); break;
    }
    v.push_back(std::max(lo, std::min(hi, x)));
  }
  return v;
}

std::string inputText(const gen::RandomProgram& p, const std::vector<i128>& in) {
  std::string s;
  for (size_t i = 0; i < in.size(); ++i) s += " " + p.inputs[i].name + "=" + str(in[i]);
  return s;
}

// The checks (a), (b) and (c) of the banner for one vector `in` (the inputs,
// then any states) and the evaluator's result r on it; throws Failure.
struct Counts {
  int chosenChecked = 0, allPairsChecked = 0;
};
void checkVector(const gen::RandomProgram& model, const Program& prog, Interp& interp, bool prio,
                 const std::vector<i128>& in, const EvalResult& r, Counts& counts) {
  // (b) error, pair and outputs by a direct walk of the DAG.
  DagWalk walk(prog.dag, in);
  int first = -1;
  std::vector<size_t> truePairs;
  for (size_t q = 0; q < prog.pairs.size(); ++q)
    if (walk.value(prog.pairs[q].cond)) {
      if (first < 0) first = static_cast<int>(q);
      truePairs.push_back(q);
    }
  // A pair's action as stored values; ⊥ as the field's default, or kBottom if `partial`.
  auto actionOf = [&](int q, bool partial = false) {
    std::vector<i128> a;
    for (size_t f = 0; f < model.fields.size(); ++f) {
      const gen::FieldSpec& fs = model.fields[f];
      NodeId n = q < 0 ? kNoNode : prog.pairs[static_cast<size_t>(q)].action[f];
      if (n == kNoNode) {
        a.push_back(partial ? Interp::kBottom : fs.type == gen::Type::Str ? 0 : (fs.writeDefault ? fs.dflt : 0));
        continue;
      }
      i128 v = walk.value(n);
      if (fs.type == gen::Type::Int) v = wrap(v, fs.width, fs.isSigned);
      if (fs.type == gen::Type::Str) v = prog.stringIndex(f, prog.dag.stringOf(v));
      a.push_back(v);
    }
    return a;
  };
  std::vector<i128> expect = actionOf(first);
  if (r.error != (first < 0) || r.pair != first || r.fields != expect) {
    std::ostringstream m;
    m << "evaluator disagrees with the DAG: error=" << r.error << " pair=" << r.pair << ", expected error="
      << (first < 0) << " pair=" << first << "; fields";
    for (size_t f = 0; f < expect.size(); ++f) m << " " << str(r.fields[f]) << "/" << str(expect[f]);
    throw Failure(m.str());
  }
  // (c) the true pairs offer what the concrete semantics offers: the chosen
  // pair's action is one of those actions, none exactly when `error`; without
  // prio (whose dropped guards leave later pairs true), the true pairs' actions
  // are exactly those actions, with multiplicity.
  std::vector<Interp::Act> offered = interp.offersTop(in);
  std::vector<std::vector<i128>> want;
  for (const Interp::Act& a : offered) want.push_back(interp.storedAct(a));
  if (r.error != want.empty())
    throw Failure("error=" + std::string(r.error ? "true" : "false") + " but the concrete semantics offers " +
                  std::to_string(want.size()) + " actions");
  if (!r.error && std::find(want.begin(), want.end(), actionOf(first, true)) == want.end())
    throw Failure("the chosen action (pair " + std::to_string(first) + ") is not one the concrete semantics offers");
  if (!prio) {
    std::vector<std::vector<i128>> got;
    for (size_t q : truePairs) got.push_back(actionOf(static_cast<int>(q), true));
    std::sort(got.begin(), got.end());
    std::sort(want.begin(), want.end());
    if (got != want)
      throw Failure(std::to_string(got.size()) + " true pairs, but the concrete semantics offers " +
                    std::to_string(want.size()) + " actions (or other ones)");
  }
  // (a) the chosen action leads to the top goal; without prio, every true pair's does.
  if (!r.error) {
    ++counts.chosenChecked;
    if (!interp.leadsTop(in, r.fields))
      throw Failure("the chosen action (pair " + std::to_string(r.pair) + ") does not lead to the top goal");
    if (!prio)
      for (size_t q : truePairs) {
        ++counts.allPairsChecked;
        if (!interp.leadsTop(in, actionOf(static_cast<int>(q))))
          throw Failure("pair " + std::to_string(q) + " is true but its action does not lead to the top goal");
      }
  }
}

TEST(Property, ChosenActionLeadsToTopGoalAndErrorIsExact) {
  const int programs = envInt("GAPPS_PROPERTY_PROGRAMS", kDefaultPrograms);
  const int firstSeed = envInt("GAPPS_PROPERTY_SEED", 1);
  int evaluations = 0, failures = 0, nonEmpty = 0, prioDecisions = 0, factoredPrograms = 0;
  Counts counts;
  int ran = 0;
  for (int i = 0; i < programs && failures < 5; ++i, ++ran) {
    const uint64_t seed = static_cast<uint64_t>(firstSeed + i);
    const int size = 1 + i % 6;
    gen::RandomProgram model = gen::generateRandom(seed, size);
    const std::string text = gen::render(model);
    const std::string where = "program: gapps-gen --seed " + std::to_string(seed) + " --size " + std::to_string(size);
    auto c = compileText("random.gapps", text, {});
    if (!c->ok()) {
      ADD_FAILURE() << where << " does not compile:\n" << c->diags.render() << "\n" << text;
      ++failures;
      continue;
    }
    // A factored program (products kept, LANGUAGE.md "Independent
    // conjunctions") is evaluated on its tree; the checks below read the flat
    // list of pairs, ir/flatten.h's, whose indices the evaluator reports.
    Program listed;
    if (c->program->factored()) {
      std::string why;
      ASSERT_TRUE(flattenProgram(*c->program, 1u << 20, &listed, &why)) << where << ": " << why;
      ++factoredPrograms;
    }
    const Program& prog = c->program->factored() ? listed : *c->program;
    nonEmpty += !prog.pairs.empty();
    Evaluator ev(*c->program);
    Interp interp(model, prog);
    const bool prio = hasPrio(*model.top) || std::any_of(model.rules.begin(), model.rules.end(),
                                                         [](const gen::Rule& r) { return hasPrio(*r.body); });
    uint64_t state = seed * 7919;
    for (int k = 0; k < kInputsPerProgram && failures < 5; ++k) {
      std::vector<i128> in = randomInputs(model, state);
      EvalResult r = ev.run(in);
      ++evaluations;
      std::ostringstream ctx;
      ctx << where << ", inputs" << inputText(model, in) << "\n";
      try {
        checkVector(model, prog, interp, prio, in, r, counts);
      } catch (const Failure& e) {
        ++failures;
        ADD_FAILURE() << ctx.str() << e.what() << "\n" << text << "\n" << printProgram(prog, c->sources);
      }
    }
    prioDecisions += interp.prioDecisions();
  }
  // The test must not pass vacuously: most programs have pairs, and many inputs choose one.
  EXPECT_GE(nonEmpty * 10, ran * 7) << "too many random programs reduce to nothing";
  EXPECT_GE(counts.chosenChecked * 4, evaluations)
      << "too few inputs choose a pair: " << counts.chosenChecked << "/" << evaluations;
  EXPECT_GT(prioDecisions, 0);
  // About 1 in 125 random programs keeps a product (tests/unit/factor_test.cpp
  // has programs made for it): the Release run's 1,000 must have some.
  if (ran >= 1000) {
    EXPECT_GT(factoredPrograms, 0) << "no random program kept a product: the tree goes unchecked";
  }
  std::cout << "[property] " << ran << " programs (" << factoredPrograms << " factored), " << evaluations
            << " evaluations, " << counts.chosenChecked << " chosen actions and " << counts.allPairsChecked
            << " further true pairs checked, " << prioDecisions << " prio decisions\n";
}

// Random programs with state (gapps-gen --kind state: timers, latches,
// counters, efference copies of fields, general expressions) run as sequences
// of steps from reset. At every step: (a), (b) and (c) above at the step's
// state (the interpreter reads a state as the generator's model says, from
// the vector after the inputs); then (d) the next state is computed again
// from the model, each defnext interpreted on values over the inputs, the
// current states and the action as stored, wrapped into its state's type, and
// must be the evaluator's, by run() and by step(); the sequence goes on from
// it. Inputs are held for several steps at times, so that timers run out and
// latches hold. GAPPS_PROPERTY_STATE_PROGRAMS=N overrides the number of programs
// (program i: gapps-gen --kind state --seed SEED+i --size 1+i%5).
TEST(Property, StepSequencesAgreeWithTheModel) {
#if defined(__SANITIZE_ADDRESS__) || !defined(NDEBUG)
  constexpr int kDefault = 30;
#else
  constexpr int kDefault = 300;
#endif
  constexpr int kSteps = 60;
  const int programs = envInt("GAPPS_PROPERTY_STATE_PROGRAMS", kDefault);
  const int firstSeed = envInt("GAPPS_PROPERTY_SEED", 1);
  int failures = 0, steps = 0, moved = 0, withDefaults = 0, held = 0, factored = 0;
  std::map<std::string, int> kinds;
  Counts counts;
  for (int i = 0; i < programs && failures < 5; ++i) {
    const uint64_t seed = static_cast<uint64_t>(firstSeed + i);
    const int size = 1 + i % 5;
    gen::RandomProgram model = gen::generateRandomState(seed, size);
    const std::string text = gen::render(model);
    const std::string where =
        "program: gapps-gen --kind state --seed " + std::to_string(seed) + " --size " + std::to_string(size);
    auto c = compileText("random.gapps", text, {});
    if (!c->ok()) {
      ADD_FAILURE() << where << " does not compile:\n" << c->diags.render() << "\n" << text;
      ++failures;
      continue;
    }
    ASSERT_EQ(c->program->states().size(), model.states.size()) << where;
    Program listed;
    if (c->program->factored()) {
      std::string why;
      ASSERT_TRUE(flattenProgram(*c->program, 1u << 20, &listed, &why)) << where << ": " << why;
      ++factored;
    }
    const Program& prog = c->program->factored() ? listed : *c->program;
    for (const gen::StateSpec& st : model.states) ++kinds[st.kind];
    Evaluator ev(*c->program), stepper(*c->program);
    Interp interp(model, prog);
    const bool prio = hasPrio(*model.top) || std::any_of(model.rules.begin(), model.rules.end(),
                                                         [](const gen::Rule& r) { return hasPrio(*r.body); });
    // Reset: every state at its :init, by the model.
    std::vector<i128> state, stepState;
    for (const gen::StateSpec& st : model.states) state.push_back(st.writeInit ? st.init : 0);
    stepState = stepper.initialState();
    if (stepState != state) {
      ADD_FAILURE() << where << ": the evaluator's reset state is not the :init values";
      ++failures;
      continue;
    }
    uint64_t rs = seed * 104729;
    std::vector<i128> inputs = randomInputs(model, rs);
    for (int k = 0; k < kSteps && failures < 5; ++k, ++steps) {
      if (k > 0 && mix(rs++) % 2 == 0)
        inputs = randomInputs(model, rs);
      else
        held += k > 0;
      std::vector<i128> leaves = inputs;
      leaves.insert(leaves.end(), state.begin(), state.end());
      const EvalResult r = ev.run(leaves);
      std::ostringstream ctx;
      ctx << where << ", step " << k << " from reset, inputs" << inputText(model, inputs) << ", states";
      for (size_t s = 0; s < state.size(); ++s) ctx << " " << model.states[s].name << "=" << str(state[s]);
      ctx << "\n";
      try {
        checkVector(model, prog, interp, prio, leaves, r, counts);
        // (d) the next state, from the model.
        const std::vector<i128> want = interp.nextState(leaves, r.fields);
        if (r.next != want) {
          std::ostringstream m;
          m << "next state: the evaluator gives";
          for (i128 v : r.next) m << " " << str(v);
          m << ", the model";
          for (i128 v : want) m << " " << str(v);
          throw Failure(m.str());
        }
        EvalResult rs2;
        stepper.step(inputs, stepState, rs2);
        if (rs2.fields != r.fields || stepState != want) throw Failure("step() and run() disagree");
        withDefaults += r.error;
        moved += want != state;
        state = want;
      } catch (const Failure& e) {
        ++failures;
        ADD_FAILURE() << ctx.str() << e.what() << "\n" << text << "\n" << printProgram(*c->program, c->sources);
      }
    }
  }
  // Not vacuous: the states move on most sequences, every kind of register
  // is generated, and many steps choose a pair.
  EXPECT_GE(moved * 5, steps) << "the states rarely change: " << moved << " of " << steps << " steps";
  for (const char* k : {"timer", "latch", "counter", "copy", "expression"}) {
    EXPECT_GT(kinds[k], 0) << "no " << k << " state generated";
  }
  EXPECT_GE(counts.chosenChecked * 4, steps) << counts.chosenChecked << " of " << steps << " steps choose a pair";
  std::cout << "[property] " << programs << " programs with state (" << factored << " factored), " << steps
            << " steps (" << held << " with the inputs held, " << moved << " moving the state, " << withDefaults
            << " with error=1), registers:";
  for (const auto& [k, n] : kinds) std::cout << " " << n << " " << k;
  std::cout << "\n";
}

// The generator is deterministic per seed (the benchmark and reproductions rely on it).
TEST(Property, GeneratorIsDeterministic) {
  for (uint64_t s = 1; s <= 20; ++s) {
    EXPECT_EQ(gen::generate({s, 4, gen::Kind::Random}), gen::generate({s, 4, gen::Kind::Random}));
    EXPECT_EQ(gen::generate({s, 200, gen::Kind::BenchWide}), gen::generate({s, 200, gen::Kind::BenchWide}));
    EXPECT_EQ(gen::generate({s, 4, gen::Kind::State}), gen::generate({s, 4, gen::Kind::State}));
  }
  EXPECT_NE(gen::generate({1, 4, gen::Kind::Random}), gen::generate({2, 4, gen::Kind::Random}));
}

// The benchmark kinds compile, and their pairs grow with the size.
TEST(Property, BenchKindsCompileAndScale) {
  for (gen::Kind k : {gen::Kind::BenchRules, gen::Kind::BenchDeep, gen::Kind::BenchWide}) {
    size_t last = 0;
    for (int size : {400, 2000}) {
      auto c = compileText("bench.gapps", gen::generate({7, size, k}), {});
      ASSERT_TRUE(c->ok()) << c->diags.render();
      size_t n = c->program->pairs.size();
      EXPECT_GT(n, last);
      EXPECT_GE(n * 3, static_cast<size_t>(size)) << "kind " << static_cast<int>(k);
      EXPECT_LE(n, static_cast<size_t>(size) * 2) << "kind " << static_cast<int>(k);
      last = n;
    }
  }
}

}  // namespace
