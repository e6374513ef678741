// Random and benchmark Gapps programs: see gen.h for the kinds and the
// restrictions the property test relies on.
//
// Determinism: one 64-bit generator (splitmix64) and our own bounded draws, so a
// seed gives the same program on every platform and library version.
// Cost: linear in the size of the program produced.
#include "gen.h"

#include <algorithm>
#include <cassert>
#include <map>
#include <sstream>

namespace gapps::gen {

const std::vector<std::string> kObjs = {"oa", "ob", "oc"};
const std::vector<int64_t> kNums = {1, 2, 5};

std::optional<Kind> parseKind(const std::string& s) {
  if (s == "random") return Kind::Random;
  if (s == "bench-rules") return Kind::BenchRules;
  if (s == "bench-deep") return Kind::BenchDeep;
  if (s == "bench-wide") return Kind::BenchWide;
  if (s == "factor") return Kind::Factor;
  if (s == "bench-factor") return Kind::BenchFactor;
  if (s == "bench-merge") return Kind::BenchMerge;
  if (s == "state") return Kind::State;
  return std::nullopt;
}

namespace {

class Rng {
public:
  explicit Rng(uint64_t seed) : s_(seed * 0x9e3779b97f4a7c15ULL + 0x1234567ULL) {}
  uint64_t next() {
    uint64_t z = (s_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  // Uniform in [0, n); the modulo bias is irrelevant at these sizes.
  int below(int n) { return n <= 1 ? 0 : static_cast<int>(next() % static_cast<uint64_t>(n)); }
  int between(int lo, int hi) { return lo + below(hi - lo + 1); }
  bool chance(int percent) { return below(100) < percent; }
  template <class T>
  const T& pick(const std::vector<T>& v) { return v[static_cast<size_t>(below(static_cast<int>(v.size())))]; }

private:
  uint64_t s_;
};

// ---- the random kind ----------------------------------------------------------

using i128 = __int128;
struct Range {
  i128 lo = 0, hi = 0;
};
constexpr i128 kLimit = static_cast<i128>(1) << 40;  // |value| bound of every generated intermediate
constexpr int64_t kParamBound = 4096;               // Rex parameters are clamped to [-4096, 4096]

bool fits(const Range& r) { return r.lo >= -kLimit && r.hi <= kLimit; }

RexP mkInt(int64_t v, bool bang = false) {
  auto r = std::make_shared<Rex>();
  r->kind = Rex::IntLit;
  r->ival = v;
  r->bang = bang && v >= 0;
  return r;
}
RexP mkBool(bool b) {
  auto r = std::make_shared<Rex>();
  r->kind = Rex::BoolLit;
  r->ival = b;
  return r;
}
RexP mkOp(const std::string& op, std::vector<RexP> args, int shift = 0) {
  auto r = std::make_shared<Rex>();
  r->kind = Rex::Op;
  r->text = op;
  r->args = std::move(args);
  r->shift = shift;
  return r;
}
RexP mkNamed(Rex::Kind k, const std::string& name, int index = 0) {
  auto r = std::make_shared<Rex>();
  r->kind = k;
  r->text = name;
  r->index = index;
  return r;
}

enum Form { kAch, kMaint, kAchNot, kMaintNot };
Form dual(Form f) {
  switch (f) {
    case kAch: return kMaintNot;     // not (ach P) = maint (not P)
    case kMaint: return kAchNot;     // not (maint P) = ach (not P)
    case kAchNot: return kMaint;     // not (ach (not P)) = maint P
    case kMaintNot: return kAch;
  }
  return kAch;
}

struct Pred {
  std::string name;
  std::vector<Sort> sorts;
  int nparams = 0;
  bool bare = false;
  int level = 0;
  bool forms[4] = {true, false, false, false};
};

struct ConjRule {
  size_t rule;     // index in p.rules
  size_t x, y;     // the predicates of its two heads
};

struct Scope {
  std::vector<std::pair<std::string, Sort>> vars;  // compile-time variables in scope
  std::vector<std::string> params;                 // Rex parameters in scope (range kParamBound)
  int level = -1;                                  // refer only to predicates of a deeper level
  int famLimit = 0;                                // defrex families callable: index < famLimit
  bool neg = false;                                // under an odd number of `not`s
  bool inNot = false;                              // under a `not`: no prio
  // A defrex body must not mention its head's constant symbols: a plain symbol
  // of a head that the body mentions is a Rex parameter (LANGUAGE.md).
  std::vector<std::string> avoidObjs;
  bool fields = false;  // a defnext body: the action fields are values
};

class RandomGen {
public:
  // withState: Kind::State. Every draw for the state is made only then, so
  // that the random kind's programs are the same as without it.
  RandomGen(uint64_t seed, int size, bool withState = false)
      : rng_(seed), size_(std::max(1, std::min(size, 6))), withState_(withState) {}

  RandomProgram run() {
    genDecls();
    if (withState_) genStates();
    genFamilies();
    genPreds();
    genRules();
    genMerges();
    Scope top;
    top.famLimit = static_cast<int>(p_.families.size());
    // The top goal is never a bare `do`: it should reach the rules.
    for (int attempt = 0; attempt < 100; ++attempt) {
      p_.top = genGoal(top, rng_.between(2, 3));
      double e = est(*p_.top, false);
      if (p_.top->kind != Goal::Do && e >= 1 && e <= kTopCap) break;
    }
    if (withState_) genNexts();
    return std::move(p_);
  }

private:
  // ---- declarations --------------------------------------------------------

  void genDecls() {
    int nb = rng_.between(1, 2), ni = rng_.between(1, 3);
    for (int i = 0; i < nb; ++i) p_.inputs.push_back({"b" + std::to_string(i), Type::Bool, 1, false});
    for (int i = 0; i < ni; ++i) {
      InputSpec in{"x" + std::to_string(i), Type::Int, 8, true};
      in.isSigned = rng_.chance(60);
      in.width = rng_.chance(15) ? 16 : rng_.between(3, 8);
      p_.inputs.push_back(in);
    }
    int nf = rng_.chance(20) ? 1 : rng_.between(2, 3);
    int ints = 0, bools = 0, strs = 0;
    for (int i = 0; i < nf; ++i) {
      int t = i == 0 ? rng_.below(4) : rng_.below(3);  // the first field is an int half the time
      FieldSpec f;
      if (t == 0 || t == 3) {
        f.type = Type::Int;
        f.name = "v" + std::to_string(ints++);
        if (rng_.chance(40)) {
          f.width = 16;
          f.isSigned = true;
        } else {
          f.width = rng_.between(4, 10);
          f.isSigned = rng_.chance(60);
        }
        if (rng_.chance(30)) {
          f.writeDefault = true;
          f.dflt = rng_.between(0, 5);
        }
        f.preferred = {rng_.between(0, 4), rng_.between(-3, 9)};
      } else if (t == 1) {
        f.type = Type::Bool;
        f.name = "flag" + std::to_string(bools++);
        f.width = 1;
        if (rng_.chance(30)) {
          f.writeDefault = true;
          f.dflt = rng_.below(2);
        }
      } else {
        f.type = Type::Str;
        f.name = "say" + std::to_string(strs++);
        std::vector<std::string> pool = {"go", "stop", "left", "right"};
        if (rng_.chance(30)) {
          f.writeDefault = true;
          f.dfltStr = "idle";
        }
        f.strings.push_back(f.dfltStr);
        int n = rng_.between(2, 3);
        for (int k = 0; k < n; ++k) f.strings.push_back(pool[static_cast<size_t>(k)]);
      }
      p_.fields.push_back(f);
    }
    int nc = rng_.between(0, 2);
    for (int i = 0; i < nc; ++i) p_.consts.push_back({"*k" + std::to_string(i) + "*", rng_.between(-10, 20)});
  }

  std::vector<int> inputsOf(Type t) const {
    std::vector<int> v;
    for (size_t i = 0; i < p_.inputs.size(); ++i)
      if (p_.inputs[i].type == t) v.push_back(static_cast<int>(i));
    return v;
  }
  Range inputRange(int i) const {
    const InputSpec& in = p_.inputs[static_cast<size_t>(i)];
    if (in.isSigned) return {-(static_cast<i128>(1) << (in.width - 1)), (static_cast<i128>(1) << (in.width - 1)) - 1};
    return {0, (static_cast<i128>(1) << in.width) - 1};
  }

  // ---- state (Kind::State) -------------------------------------------------

  static Range typeRange(int width, bool isSigned) {
    if (isSigned) return {-(static_cast<i128>(1) << (width - 1)), (static_cast<i128>(1) << (width - 1)) - 1};
    return {0, (static_cast<i128>(1) << width) - 1};
  }

  // One to three registers of the kinds gen.h lists; their defnexts come last (genNexts).
  void genStates() {
    static const char* kinds[] = {"timer", "latch", "counter", "copy", "expression"};
    int n = rng_.between(1, 3);
    for (int i = 0; i < n; ++i) {
      StateSpec s;
      s.name = "s" + std::to_string(i);
      s.kind = kinds[rng_.below(5)];
      if (s.kind == "latch") {
        s.type = Type::Bool;
        s.width = 1;
      } else if (s.kind == "copy") {
        const FieldSpec& f = p_.fields[static_cast<size_t>(rng_.below(static_cast<int>(p_.fields.size())))];
        s.type = f.type == Type::Int ? Type::Int : Type::Bool;  // a string field's copy: whether it said a string
        s.width = f.type == Type::Int ? f.width : 1;
        s.isSigned = f.type == Type::Int && f.isSigned;
        copyOf_.push_back(static_cast<int>(&f - p_.fields.data()));
      } else if (s.kind == "expression" && rng_.chance(30)) {
        s.type = Type::Bool;
        s.width = 1;
      } else {
        s.type = Type::Int;
        s.isSigned = s.kind != "timer" && rng_.chance(30);
        s.width = rng_.between(2, 5);
      }
      if (s.kind != "copy") copyOf_.push_back(-1);
      if (rng_.chance(50)) {
        s.writeInit = true;
        const Range r = s.type == Type::Bool ? Range{0, 1} : typeRange(s.width, s.isSigned);
        s.init = static_cast<int64_t>(r.lo) + rng_.below(static_cast<int>(r.hi - r.lo + 1));
      }
      p_.states.push_back(s);
    }
  }

  RexP stateRef(size_t i) { return mkNamed(Rex::State, p_.states[i].name, static_cast<int>(i)); }
  RexP fieldRef(size_t f) { return mkNamed(Rex::Field, p_.fields[f].name, static_cast<int>(f)); }

  // An int state, or in a defnext an int field as stored; nullptr if none.
  std::pair<RexP, Range> stateIntLeaf(const Scope& sc) {
    std::vector<std::pair<RexP, Range>> c;
    for (size_t i = 0; i < p_.states.size(); ++i)
      if (p_.states[i].type == Type::Int) c.push_back({stateRef(i), typeRange(p_.states[i].width, p_.states[i].isSigned)});
    for (size_t f = 0; sc.fields && f < p_.fields.size(); ++f)
      if (p_.fields[f].type == Type::Int) c.push_back({fieldRef(f), typeRange(p_.fields[f].width, p_.fields[f].isSigned)});
    if (c.empty()) return {nullptr, {}};
    return c[static_cast<size_t>(rng_.below(static_cast<int>(c.size())))];
  }

  // A bool state, or in a defnext a bool field, or a string field compared
  // with one of its strings or one it never takes; nullptr if none.
  RexP stateBoolLeaf(const Scope& sc) {
    std::vector<RexP> c;
    for (size_t i = 0; i < p_.states.size(); ++i)
      if (p_.states[i].type == Type::Bool) c.push_back(stateRef(i));
    for (size_t f = 0; sc.fields && f < p_.fields.size(); ++f)
      if (p_.fields[f].type == Type::Bool) c.push_back(fieldRef(f));
      else if (p_.fields[f].type == Type::Str) c.push_back(sayTest(f));
    if (c.empty()) return nullptr;
    return c[static_cast<size_t>(rng_.below(static_cast<int>(c.size())))];
  }

  RexP sayTest(size_t f) {
    auto lit = std::make_shared<Rex>();
    lit->kind = Rex::StrLit;
    lit->text = rng_.chance(15) ? std::string("never") : rng_.pick(p_.fields[f].strings);
    return mkOp(rng_.chance(70) ? "=" : "/=", {fieldRef(f), lit});
  }

  // Each state's defnext, by its kind: a timer set by a condition and counting
  // down, a latch set and cleared, a counter (saturating, or wrapping at the
  // store), a copy of a field, or an expression over everything a defnext reads.
  void genNexts() {
    Scope sc;
    sc.famLimit = static_cast<int>(p_.families.size());
    sc.fields = true;
    for (size_t i = 0; i < p_.states.size(); ++i) {
      StateSpec& s = p_.states[i];
      const RexP self = stateRef(i);
      const Range r = s.type == Type::Bool ? Range{0, 1} : typeRange(s.width, s.isSigned);
      if (s.kind == "timer") {
        s.next = mkOp("if", {genBool(sc, 1), mkInt(rng_.between(1, static_cast<int>(r.hi))),
                             mkOp("max", {mkInt(0), mkOp("-", {self, mkInt(1)})})});
      } else if (s.kind == "latch") {
        s.next = mkOp("if", {genBool(sc, 1), mkBool(true), mkOp("if", {genBool(sc, 1), mkBool(false), self})});
      } else if (s.kind == "counter") {
        RexP up = mkOp("+", {self, mkInt(1)});
        if (rng_.chance(50)) up = mkOp("min", {mkInt(static_cast<int64_t>(r.hi)), up});  // else it wraps at the store
        s.next = mkOp("if", {genBool(sc, 1), up, rng_.chance(50) ? self : mkInt(0)});
      } else if (s.kind == "copy") {
        const size_t f = static_cast<size_t>(copyOf_[i]);
        if (p_.fields[f].type == Type::Str)
          s.next = sayTest(f);
        else if (p_.fields[f].type == Type::Bool && rng_.chance(50))
          s.next = mkOp("or", {fieldRef(f), self});
        else
          s.next = fieldRef(f);
      } else {
        s.next = s.type == Type::Bool ? genBool(sc, 2, true) : genInt(sc, 2).first;  // wraps at the store
      }
    }
  }

  // ---- Rex expressions -----------------------------------------------------

  std::pair<RexP, Range> intLeaf(const Scope& sc) {
    if (withState_ && rng_.chance(25))
      if (auto l = stateIntLeaf(sc); l.first) return l;
    for (int attempt = 0; attempt < 4; ++attempt) {
      int c = rng_.below(10);
      if (c <= 2) {
        int64_t v = rng_.between(-10, 20);
        return {mkInt(v, rng_.chance(10)), {v, v}};
      }
      if (c <= 5) {
        auto ins = inputsOf(Type::Int);
        int i = rng_.pick(ins);
        return {mkNamed(Rex::Input, p_.inputs[static_cast<size_t>(i)].name, i), inputRange(i)};
      }
      if (c == 6 && !p_.consts.empty()) {
        const auto& k = rng_.pick(p_.consts);
        return {mkNamed(Rex::Const, k.first), {k.second, k.second}};
      }
      if (c == 7 && !sc.params.empty())
        return {mkNamed(Rex::Param, rng_.pick(sc.params)), {-kParamBound, kParamBound}};
      if (c == 8) {
        std::vector<std::string> nums;
        for (const auto& v : sc.vars)
          if (v.second == Sort::Num) nums.push_back(v.first);
        if (!nums.empty()) {
          auto [lo, hi] = std::minmax_element(kNums.begin(), kNums.end());
          return {mkNamed(Rex::Var, rng_.pick(nums)), {*lo, *hi}};
        }
      }
      if (c == 9) {
        auto call = genCall(sc, Type::Int);
        if (call.first) return call;
      }
    }
    int64_t v = rng_.between(0, 9);
    return {mkInt(v), {v, v}};
  }

  // Clamps an argument bound to a Rex parameter into the parameter range.
  RexP clampParam(std::pair<RexP, Range> e) {
    if (e.second.lo >= -kParamBound && e.second.hi <= kParamBound) return e.first;
    return mkOp("max", {mkInt(-kParamBound), mkOp("min", {mkInt(kParamBound), e.first})});
  }

  std::pair<RexP, Range> genCall(const Scope& sc, Type t) {
    std::vector<int> cands;
    for (int i = 0; i < sc.famLimit; ++i)
      if (p_.families[static_cast<size_t>(i)].result == t) cands.push_back(i);
    if (cands.empty()) return {nullptr, {}};
    int fi = rng_.pick(cands);
    const RexFamily& f = p_.families[static_cast<size_t>(fi)];
    auto r = std::make_shared<Rex>();
    r->kind = Rex::Call;
    r->index = fi;
    r->text = f.name;
    std::vector<std::string> objVars;
    for (const auto& v : sc.vars)
      if (v.second == Sort::Obj) objVars.push_back(v.first);
    for (bool isParam : f.isParam) {
      Rex::CallArg a;
      a.rex = isParam;
      if (isParam) {
        Scope inner = sc;
        a.expr = clampParam(genInt(inner, 1));
      } else if (!objVars.empty() && rng_.chance(50)) {
        a.atom = {Atom::Var, rng_.pick(objVars), 0};
      } else {
        std::vector<std::string> objs;
        for (const std::string& o : kObjs)
          if (std::find(sc.avoidObjs.begin(), sc.avoidObjs.end(), o) == sc.avoidObjs.end()) objs.push_back(o);
        a.atom = {Atom::Sym, rng_.pick(objs), 0};
      }
      r->callArgs.push_back(a);
    }
    return {r, famRange_[static_cast<size_t>(fi)]};
  }

  std::pair<RexP, Range> genInt(const Scope& sc, int depth) {
    if (depth <= 0 || rng_.chance(30)) return intLeaf(sc);
    for (int attempt = 0; attempt < 3; ++attempt) {
      int c = rng_.below(12);
      auto a = genInt(sc, depth - 1);
      Range ra = a.second, out;
      RexP e;
      if (c <= 2) {  // + with 2 or 3 operands
        std::vector<RexP> args = {a.first};
        out = ra;
        int n = rng_.chance(25) ? 3 : 2;
        for (int k = 1; k < n; ++k) {
          auto b = genInt(sc, depth - 1);
          args.push_back(b.first);
          out = {out.lo + b.second.lo, out.hi + b.second.hi};
        }
        e = mkOp("+", std::move(args));
      } else if (c == 3) {
        auto b = genInt(sc, depth - 1);
        out = {ra.lo - b.second.hi, ra.hi - b.second.lo};
        e = mkOp("-", {a.first, b.first});
      } else if (c == 4) {
        out = {-ra.hi, -ra.lo};
        e = mkOp("-", {a.first});
      } else if (c == 5) {
        auto b = genInt(sc, depth - 1);
        i128 ps[4] = {ra.lo * b.second.lo, ra.lo * b.second.hi, ra.hi * b.second.lo, ra.hi * b.second.hi};
        out = {*std::min_element(ps, ps + 4), *std::max_element(ps, ps + 4)};
        e = mkOp("*", {a.first, b.first});
      } else if (c == 6) {
        i128 m = std::max(ra.hi < 0 ? -ra.hi : ra.hi, ra.lo < 0 ? -ra.lo : ra.lo);
        i128 lo = (ra.lo <= 0 && ra.hi >= 0) ? 0 : std::min(ra.lo < 0 ? -ra.lo : ra.lo, ra.hi < 0 ? -ra.hi : ra.hi);
        out = {lo, m};
        e = mkOp("abs", {a.first});
      } else if (c == 7) {
        auto b = genInt(sc, depth - 1);
        bool mn = rng_.chance(50);
        out = mn ? Range{std::min(ra.lo, b.second.lo), std::min(ra.hi, b.second.hi)}
                 : Range{std::max(ra.lo, b.second.lo), std::max(ra.hi, b.second.hi)};
        e = mkOp(mn ? "min" : "max", {a.first, b.first});
      } else if (c == 8) {
        int k = rng_.between(1, 3);
        bool left = rng_.chance(50);
        out = left ? Range{ra.lo * (1 << k), ra.hi * (1 << k)}
                   : Range{ra.lo >> k, ra.hi >> k};  // arithmetic: floor
        e = mkOp(left ? "shl" : "shr", {a.first}, k);
      } else if (c == 9 && rng_.chance(25)) {
        // bitnot (LANGUAGE.md): 2^N-1-a of a (uint N) input, named directly or
        // through a Rex parameter; the exact -a-1 of anything else.
        const Rex& x = *a.first;
        if (x.kind == Rex::Input && !p_.inputs[static_cast<size_t>(x.index)].isSigned) {
          i128 m = (static_cast<i128>(1) << p_.inputs[static_cast<size_t>(x.index)].width) - 1;
          out = {m - ra.hi, m - ra.lo};
        } else if (x.kind == Rex::State && p_.states[static_cast<size_t>(x.index)].type == Type::Int &&
                   !p_.states[static_cast<size_t>(x.index)].isSigned) {  // of a (uint N) state too
          i128 m = (static_cast<i128>(1) << p_.states[static_cast<size_t>(x.index)].width) - 1;
          out = {m - ra.hi, m - ra.lo};
        } else if (x.kind == Rex::Param) {
          out = {-kParamBound - 1, 65535};  // either form: a parameter may stand for a (uint 16) input
        } else {
          out = {-ra.hi - 1, -ra.lo - 1};
        }
        e = mkOp("bitnot", {a.first});
      } else if (c == 9) {
        auto b = genInt(sc, depth - 1);
        // The result lies in the smallest two's complement type holding both ranges.
        i128 m = 1;
        int w = 1;
        auto need = [&](const Range& r) {
          while (!(r.lo >= -(m) && r.hi <= m - 1)) {
            m <<= 1;
            ++w;
          }
        };
        need(ra);
        need(b.second);
        out = {-m, m - 1};
        static const char* ops[] = {"bitand", "bitor", "bitxor"};
        e = mkOp(ops[rng_.below(3)], {a.first, b.first});
      } else {
        auto cnd = genBool(sc, depth - 1);
        auto b = genInt(sc, depth - 1);
        out = {std::min(ra.lo, b.second.lo), std::max(ra.hi, b.second.hi)};
        e = mkOp("if", {cnd, a.first, b.first});
      }
      if (fits(out)) return {e, out};
    }
    return intLeaf(sc);
  }

  // `intFormOk`: a place where a bool is expected by its syntax (a condition, a
  // bool field's value, an operand of and/or/not/xor), where the literals 0 and 1
  // stand for false and true; not a defrex body or a multiplexer's branch.
  RexP boolLeaf(const Scope& sc, bool intFormOk) {
    if (withState_ && rng_.chance(25))
      if (RexP l = stateBoolLeaf(sc)) return l;
    int c = rng_.below(10);
    if (c <= 3) {
      auto bs = inputsOf(Type::Bool);
      int i = rng_.pick(bs);
      return mkNamed(Rex::Input, p_.inputs[static_cast<size_t>(i)].name, i);
    }
    if (c == 4 && rng_.chance(30)) {
      auto r = std::make_shared<Rex>();
      r->kind = Rex::BoolLit;
      r->ival = rng_.below(2);
      r->intForm = intFormOk && rng_.chance(50);  // the literals 0 and 1 stand for false and true
      r->bang = r->intForm && rng_.chance(50);
      return r;
    }
    if (c == 5) {
      auto call = genCall(sc, Type::Bool);
      if (call.first) return call.first;
    }
    return cmp(sc, 0);
  }

  static bool mentionsInput(const Rex& r) {
    if (r.kind == Rex::Input || r.kind == Rex::Param || r.kind == Rex::Call || r.kind == Rex::State ||
        r.kind == Rex::Field)
      return true;
    for (const RexP& a : r.args)
      if (mentionsInput(*a)) return true;
    return false;
  }

  // A comparison whose left side depends on the inputs (a constant one would
  // only be folded away, and its branch with it).
  RexP cmp(const Scope& sc, int depth) {
    static const char* ops[] = {"=", "/=", "!=", "<", "<=", ">", ">="};
    auto a = genInt(sc, depth);
    for (int attempt = 0; attempt < 3 && !mentionsInput(*a.first); ++attempt) a = genInt(sc, depth);
    if (!mentionsInput(*a.first)) {
      auto ins = inputsOf(Type::Int);
      int i = rng_.pick(ins);
      a = {mkNamed(Rex::Input, p_.inputs[static_cast<size_t>(i)].name, i), inputRange(i)};
    }
    auto b = rng_.chance(60) ? intLeaf(sc) : genInt(sc, depth);
    return mkOp(ops[rng_.below(7)], {a.first, b.first});
  }

  RexP genBool(const Scope& sc, int depth, bool intFormOk = false) {
    if (depth <= 0 || rng_.chance(25)) return boolLeaf(sc, intFormOk);
    int c = rng_.below(10);
    if (c <= 3) return cmp(sc, depth - 1);
    if (c <= 5) {
      std::vector<RexP> args;
      int n = rng_.chance(25) ? 3 : 2;
      for (int k = 0; k < n; ++k) args.push_back(genBool(sc, depth - 1, true));
      return mkOp(rng_.chance(50) ? "and" : "or", std::move(args));
    }
    if (c == 6) return mkOp("not", {genBool(sc, depth - 1, true)});
    if (c == 7) return mkOp("xor", {genBool(sc, depth - 1, true), genBool(sc, depth - 1, true)});
    if (c == 8) return mkOp("if", {genBool(sc, depth - 1, true), genBool(sc, depth - 1), genBool(sc, depth - 1)});
    auto call = genCall(sc, Type::Bool);
    return call.first ? call.first : boolLeaf(sc, intFormOk);
  }

  RexP genValue(const Scope& sc, const FieldSpec& f) {
    switch (f.type) {
      case Type::Int:
        // Mostly one of two values per field, so that conjoined `do`s often agree.
        if (rng_.chance(60)) return mkInt(rng_.pick(f.preferred));
        return genInt(sc, rng_.between(1, 2)).first;
      case Type::Bool:
        if (rng_.chance(50)) return mkBool(rng_.chance(50));
        return genBool(sc, 1, true);
      case Type::Str: {
        auto lit = [&] {
          auto r = std::make_shared<Rex>();
          r->kind = Rex::StrLit;
          r->text = rng_.pick(f.strings);
          return RexP(r);
        };
        if (rng_.chance(80)) {
          auto r = std::make_shared<Rex>();
          r->kind = Rex::StrLit;
          r->text = f.strings[static_cast<size_t>(rng_.below(std::min<int>(3, static_cast<int>(f.strings.size()))))];
          return RexP(r);
        }
        return mkOp("if", {genBool(sc, 1), lit(), lit()});
      }
    }
    return mkInt(0);
  }

  // ---- defrex families -----------------------------------------------------

  void genFamilies() {
    int n = rng_.between(1, 2) + size_ / 2;
    for (int i = 0; i < n; ++i) {
      RexFamily f;
      f.result = rng_.chance(60) ? Type::Int : Type::Bool;
      f.name = (f.result == Type::Int ? "sense" : "ok") + std::to_string(i);
      int nd = rng_.between(1, 2), np = rng_.chance(35) ? 1 : 0;
      for (int k = 0; k < nd; ++k) f.isParam.push_back(false);
      if (np) f.isParam.insert(f.isParam.begin() + rng_.below(nd + 1), true);
      int nspec = rng_.between(0, 2);
      Range fr{0, 0};
      bool first = true;
      for (int h = 0; h <= nspec; ++h) {
        bool catchAll = h == nspec;
        RexHead head;
        Scope sc;
        sc.famLimit = i;
        int vi = 0, pi = 0;
        for (bool isParam : f.isParam) {
          if (isParam) {
            std::string pn = "k" + std::to_string(pi++);
            head.args.push_back({Atom::Sym, pn, 0});
            sc.params.push_back(pn);
          } else if (catchAll || rng_.chance(30)) {
            std::string vn = "o" + std::to_string(vi++);
            head.args.push_back({Atom::Var, vn, 0});
            sc.vars.push_back({vn, Sort::Obj});
          } else {
            head.args.push_back({Atom::Sym, rng_.pick(kObjs), 0});
            sc.avoidObjs.push_back(head.args.back().name);
          }
        }
        // The body, mentioning every Rex parameter (else the symbol would be a constant).
        Scope bodySc = sc;
        bodySc.params.clear();  // the parameter is placed explicitly below
        std::pair<RexP, Range> body;
        if (f.result == Type::Int) {
          body = genInt(bodySc, rng_.between(0, 2));
          for (const std::string& pn : sc.params) {
            RexP k = mkNamed(Rex::Param, pn);
            Range kr{-kParamBound, kParamBound}, br = body.second;
            int c = rng_.below(3);
            if (c == 0) {
              body = {mkOp("+", {body.first, k}), {br.lo + kr.lo, br.hi + kr.hi}};
            } else if (c == 1) {
              body = {mkOp("-", {body.first, k}), {br.lo - kr.hi, br.hi - kr.lo}};
            } else {
              body = {mkOp("max", {body.first, k}), {std::max(br.lo, kr.lo), std::max(br.hi, kr.hi)}};
            }
          }
        } else {
          RexP b = genBool(bodySc, rng_.between(0, 2));
          for (const std::string& pn : sc.params) {
            static const char* ops[] = {"<", "<=", ">", "="};
            RexP t = mkOp(ops[rng_.below(4)], {genInt(bodySc, 1).first, mkNamed(Rex::Param, pn)});
            b = rng_.chance(50) ? t : mkOp(rng_.chance(50) ? "and" : "or", {b, t});
          }
          body = {b, {0, 1}};
        }
        head.body = body.first;
        if (first) {
          fr = body.second;
          first = false;
        } else {
          fr = {std::min(fr.lo, body.second.lo), std::max(fr.hi, body.second.hi)};
        }
        f.heads.push_back(std::move(head));
      }
      famRange_.push_back(fr);
      p_.families.push_back(std::move(f));
    }
  }

  // ---- predicates and rules ------------------------------------------------

  void genPreds() {
    levels_ = std::min(4, 1 + (size_ + 1) / 2);
    int perLevel = std::min(4, 1 + size_ / 2);
    int id = 0;
    for (int l = 0; l < levels_; ++l) {
      int n = rng_.between(std::max(1, perLevel - 1), perLevel);
      for (int i = 0; i < n; ++i) {
        Pred pr;
        pr.name = "goal" + std::to_string(id++);
        pr.level = l;
        int arity = rng_.between(0, 2);
        for (int k = 0; k < arity; ++k) pr.sorts.push_back(rng_.chance(65) ? Sort::Obj : Sort::Num);
        pr.bare = arity == 0 && rng_.chance(50);
        pr.nparams = rng_.chance(60) ? 0 : rng_.between(1, 2);
        pr.forms[kAch] = true;
        pr.forms[kMaint] = rng_.chance(50);
        pr.forms[kAchNot] = rng_.chance(30);
        pr.forms[kMaintNot] = rng_.chance(40);
        preds_.push_back(pr);
      }
    }
  }

  Pattern patternOf(const Pred& pr, bool negated, const std::vector<Atom>& args) {
    Pattern pat;
    pat.negated = negated;
    pat.pred = pr.name;
    pat.bare = pr.bare;
    pat.args = args;
    return pat;
  }

  // A head for the predicate: each argument a constant or a fresh variable.
  Head genHead(const Pred& pr, Form form, Scope& sc, int& varId, int& paramId) {
    Head h;
    h.maint = form == kMaint || form == kMaintNot;
    std::vector<Atom> args;
    for (Sort s : pr.sorts) {
      if (rng_.chance(60)) {
        std::string vn = "a" + std::to_string(varId++);
        args.push_back({Atom::Var, vn, 0});
        sc.vars.push_back({vn, s});
      } else if (s == Sort::Obj) {
        args.push_back({Atom::Sym, rng_.pick(kObjs), 0});
      } else {
        args.push_back({Atom::Int, "", rng_.pick(kNums)});
      }
    }
    h.pat = patternOf(pr, form == kAchNot || form == kMaintNot, args);
    for (int k = 0; k < pr.nparams; ++k) {
      std::string pn = "p" + std::to_string(paramId++);
      h.params.push_back(pn);
      sc.params.push_back(pn);
    }
    return h;
  }

  void genRules() {
    // Binder facts: ground heads, so that (ach (pick-obj ?v)) binds ?v.
    for (int s = 0; s < 2; ++s) {
      Pred pr;
      pr.name = s == 0 ? "pick-obj" : "pick-num";
      pr.sorts = {s == 0 ? Sort::Obj : Sort::Num};
      pr.level = levels_;
      int n = rng_.between(1, 3);
      for (int k = 0; k < n; ++k) {
        Rule r;
        Head h;
        Atom a = s == 0 ? Atom{Atom::Sym, kObjs[static_cast<size_t>(k)], 0} : Atom{Atom::Int, "", kNums[static_cast<size_t>(k)]};
        h.pat = patternOf(pr, false, {a});
        r.heads.push_back(h);
        Scope sc;
        sc.level = levels_;
        sc.famLimit = static_cast<int>(p_.families.size());
        r.body = genGoal(sc, 1);
        estOf_[{pr.name, kAch}] += est(*r.body, false);
        p_.rules.push_back(std::move(r));
      }
    }
    // Heads first, bodies second: a body's references are then instantiated to
    // match a head of the goal they name (a reference to a deeper level's goal
    // whose rules are not written yet).
    std::vector<std::pair<size_t, Scope>> pending;
    for (size_t pi = 0; pi < preds_.size(); ++pi) {
      const Pred& pr = preds_[pi];
      for (int f = 0; f < 4; ++f) {
        if (!pr.forms[f]) continue;
        int n = rng_.chance(30) ? 2 : 1;
        for (int k = 0; k < n; ++k) {
          Rule r;
          Scope sc;
          sc.level = pr.level;
          sc.famLimit = static_cast<int>(p_.families.size());
          int varId = 0, paramId = 0;
          r.heads.push_back(genHead(pr, static_cast<Form>(f), sc, varId, paramId));
          heads_[{pi, f}].push_back(r.heads[0].pat);
          pending.push_back({p_.rules.size(), sc});
          p_.rules.push_back(std::move(r));
        }
      }
    }
    // Conjunctive rules over two predicates of the same level (deeper than 0, so
    // that shallower bodies and the top goal can name them in an `and`).
    if (levels_ >= 2 && rng_.chance(45)) {
      std::vector<size_t> cands;
      for (size_t i = 0; i < preds_.size(); ++i)
        if (preds_[i].level >= 1) cands.push_back(i);
      if (!cands.empty()) {
        size_t x = rng_.pick(cands), y = rng_.pick(cands);
        if (preds_[x].level != preds_[y].level) y = x;
        Rule r;
        Scope sc;
        sc.level = preds_[x].level;
        sc.famLimit = static_cast<int>(p_.families.size());
        int varId = 0, paramId = 0;
        Form fx = preds_[x].forms[kMaint] && rng_.chance(40) ? kMaint : kAch;
        Form fy = preds_[y].forms[kMaint] && rng_.chance(50) ? kMaint : kAch;
        r.heads.push_back(genHead(preds_[x], fx, sc, varId, paramId));
        r.heads.push_back(genHead(preds_[y], fy, sc, varId, paramId));
        conj_.push_back({p_.rules.size(), x, y});
        pending.push_back({p_.rules.size(), sc});
        p_.rules.push_back(std::move(r));
      }
    }
    // Deepest level first, so that every body's references have estimates.
    std::stable_sort(pending.begin(), pending.end(),
                     [](const auto& a, const auto& b) { return a.second.level > b.second.level; });
    for (auto& [ri, sc] : pending) {
      Rule& r = p_.rules[ri];
      r.body = genBody(sc, r);
      double e = est(*r.body, false);
      if (r.heads.size() == 2)
        conjEst_ += e;
      else
        estOf_[{r.heads[0].pat.pred, formOf(r.heads[0].maint, r.heads[0].pat.negated)}] += e;
    }
  }

  // ---- size estimates ------------------------------------------------------
  //
  // An upper bound on the pairs a goal's reduction can build before false
  // conditions are dropped (the reducer drops them only at the end, so this is
  // what its time and memory follow): products for `and`, sums elsewhere, a
  // reference the sum over all rules of its form. Bodies are estimated as they
  // are generated, deepest level first; a goal whose estimate passes kCap is
  // turned into a cheaper one, so that no random program explodes.
  static constexpr double kCap = 48, kTopCap = 1500;

  static int formOf(bool maint, bool negated) {
    return maint ? (negated ? kMaintNot : kMaint) : (negated ? kAchNot : kAch);
  }

  double est(const Goal& g, bool neg) const {
    switch (g.kind) {
      case Goal::Do: return neg ? 0 : 1;
      case Goal::Not: return est(*g.kids[0], !neg);
      case Goal::If:
      case Goal::Prio: {
        double t = 0;
        for (const GoalP& k : g.kids) t += est(*k, neg);
        return t;
      }
      case Goal::Or:
      case Goal::And: {
        bool product = (g.kind == Goal::And) != neg;  // De Morgan swaps them
        double t = product ? 1 : 0;
        for (const GoalP& k : g.kids) t = product ? t * est(*k, neg) : t + est(*k, neg);
        if (g.kind == Goal::And && !neg && g.kids.size() == 2) t += conjEst_;
        return t;
      }
      case Goal::PrioAnd: {
        double t = 0, prod = 1;
        for (const GoalP& k : g.kids) {
          prod *= est(*k, neg);
          t += prod;
        }
        return t;
      }
      case Goal::Ach:
      case Goal::Maint: {
        int f = formOf(g.kind == Goal::Maint, g.pat.negated);
        if (neg) f = dual(static_cast<Form>(f));
        auto it = estOf_.find({g.pat.pred, f});
        return it == estOf_.end() ? 0 : it->second;
      }
    }
    return 0;
  }

  // Keeps a generated goal under kCap: a too large `and` becomes an `or` (under
  // an odd number of `not`s, the other way round), a too large prio-and a prio,
  // and failing that the goal is replaced by its first operand.
  GoalP bounded(std::shared_ptr<Goal> g, const Scope& sc) {
    if (est(*g, sc.neg) <= kCap) return g;
    if (g->kind == Goal::And || g->kind == Goal::Or) g->kind = g->kind == Goal::And ? Goal::Or : Goal::And;
    else if (g->kind == Goal::PrioAnd) g->kind = Goal::Prio;
    if (est(*g, sc.neg) <= kCap || g->kids.empty()) return g;
    return g->kids[0];
  }

  GoalP genBody(Scope sc, Rule& r) {
    int depth = rng_.between(1, 3);
    if (rng_.chance(20)) {
      // (and (ach (pick-SORT ?z)) REST): ?z bound by the binder's facts.
      Sort s = rng_.chance(60) ? Sort::Obj : Sort::Num;
      std::string vn = "z0";
      sc.vars.push_back({vn, s});
      r.bodyVars.push_back({vn, s});
      auto bind = std::make_shared<Goal>();
      bind->kind = Goal::Ach;
      bind->pat.pred = s == Sort::Obj ? "pick-obj" : "pick-num";
      bind->pat.args = {{Atom::Var, vn, 0}};
      auto g = std::make_shared<Goal>();
      g->kind = Goal::And;
      g->kids = {bind, genGoal(sc, depth)};
      return g;
    }
    return genGoal(sc, depth);
  }

  // ---- goals ---------------------------------------------------------------

  GoalP genDo(const Scope& sc) {
    auto g = std::make_shared<Goal>();
    g->kind = Goal::Do;
    g->field = rng_.below(static_cast<int>(p_.fields.size()));
    g->fieldByIndex = rng_.chance(10);
    g->value = genValue(sc, p_.fields[static_cast<size_t>(g->field)]);
    return g;
  }

  std::vector<Atom> argsFor(const Scope& sc, const std::vector<Sort>& sorts) {
    std::vector<Atom> args;
    for (Sort s : sorts) {
      std::vector<std::string> vs;
      for (const auto& v : sc.vars)
        if (v.second == s) vs.push_back(v.first);
      if (!vs.empty() && rng_.chance(55))
        args.push_back({Atom::Var, rng_.pick(vs), 0});
      else if (s == Sort::Obj)
        args.push_back({Atom::Sym, rng_.pick(kObjs), 0});
      else
        args.push_back({Atom::Int, "", rng_.pick(kNums)});
    }
    return args;
  }

  // A goal written as `form` (after the enclosing negations), spelled directly or
  // through a `not` of its dual.
  GoalP spell(const Pred& pr, Form effective, const Scope& sc, std::vector<RexP> rexArgs, std::vector<Atom> args) {
    Form written = sc.neg ? dual(effective) : effective;
    bool viaNot = rng_.chance(20);
    Form plain = viaNot ? dual(written) : written;
    auto g = std::make_shared<Goal>();
    g->kind = (plain == kMaint || plain == kMaintNot) ? Goal::Maint : Goal::Ach;
    g->pat = patternOf(pr, plain == kAchNot || plain == kMaintNot, args);
    g->args = std::move(rexArgs);
    if (!viaNot) return g;
    auto n = std::make_shared<Goal>();
    n->kind = Goal::Not;
    n->kids = {g};
    return n;
  }

  GoalP genRef(const Scope& sc) {
    std::vector<size_t> cands;
    for (size_t i = 0; i < preds_.size(); ++i)
      if (preds_[i].level > sc.level && preds_[i].level <= sc.level + 2) cands.push_back(i);
    if (cands.empty()) return nullptr;
    size_t pi = rng_.pick(cands);
    const Pred& pr = preds_[pi];
    std::vector<Form> forms;
    for (int f = 0; f < 4; ++f)
      if (pr.forms[f] || (sc.level >= 0 && rng_.chance(3))) forms.push_back(static_cast<Form>(f));  // rarely one without rules
    Form f = rng_.pick(forms);
    std::vector<RexP> rexArgs;
    for (int k = 0; k < pr.nparams; ++k) rexArgs.push_back(clampParam(genInt(sc, 1)));
    std::vector<Atom> args = argsFor(sc, pr.sorts);
    auto it = heads_.find({pi, static_cast<int>(f)});
    if (it != heads_.end() && rng_.chance(95)) {
      // Mostly the constants of one of its heads, so that the rule matches.
      const Pattern& h = rng_.pick(it->second);
      for (size_t k = 0; k < args.size(); ++k)
        if (h.args[k].kind != Atom::Var) args[k] = h.args[k];
    }
    return spell(pr, f, sc, std::move(rexArgs), std::move(args));
  }

  // An `and` that a conjunctive rule may match: its two heads instantiated.
  GoalP genConjRef(const Scope& sc) {
    if (sc.neg || sc.inNot) return nullptr;
    std::vector<size_t> cands;
    for (size_t ci = 0; ci < conj_.size(); ++ci) {
      int level = preds_[conj_[ci].x].level;
      if (level > sc.level && level <= sc.level + 2) cands.push_back(ci);
    }
    if (cands.empty()) return nullptr;
    const ConjRule& cr = conj_[rng_.pick(cands)];
    const Rule& r = p_.rules[cr.rule];
    std::vector<GoalP> kids;
    for (size_t hi = 0; hi < 2; ++hi) {
      const Head& h = r.heads[hi];
      auto g = std::make_shared<Goal>();
      g->kind = h.maint ? Goal::Maint : Goal::Ach;
      g->pat = h.pat;
      // Arguments of the predicate's sorts; where the head has a constant, mostly that one (a match).
      std::vector<Atom> args = argsFor(sc, preds_[hi == 0 ? cr.x : cr.y].sorts);
      for (size_t k = 0; k < args.size(); ++k)
        if (h.pat.args[k].kind != Atom::Var && rng_.chance(75)) args[k] = h.pat.args[k];
      g->pat.args = args;
      for (size_t k = 0; k < h.params.size(); ++k) g->args.push_back(clampParam(genInt(sc, 1)));
      kids.push_back(g);
    }
    if (rng_.chance(50)) std::swap(kids[0], kids[1]);
    auto g = std::make_shared<Goal>();
    g->kind = Goal::And;
    g->kids = std::move(kids);
    return g;
  }

  GoalP genGoal(const Scope& sc, int depth) {
    if (depth <= 0) {
      if (rng_.chance(sc.inNot ? 85 : 50))
        if (GoalP r = genRef(sc)) return r;
      return genDo(sc);
    }
    for (;;) {
      int c = rng_.below(100);
      if (c < 14 && (!sc.inNot || rng_.chance(25))) return genDo(sc);  // (not (do ..)) is empty
      if (c < 38) {
        if (GoalP r = genRef(sc)) return r;
        continue;
      }
      auto g = std::make_shared<Goal>();
      if (c < 53) {
        if (rng_.chance(25))
          if (GoalP r = genConjRef(sc)) return r;
        g->kind = Goal::And;
        int n = rng_.chance(25) ? 3 : 2;
        for (int k = 0; k < n; ++k) g->kids.push_back(genGoal(sc, depth - 1));
      } else if (c < 65) {
        g->kind = Goal::Or;
        int n = rng_.between(2, 3);
        for (int k = 0; k < n; ++k) g->kids.push_back(genGoal(sc, depth - 1));
      } else if (c < 80) {
        g->kind = Goal::If;
        g->cond = genBool(sc, rng_.between(0, 2), true);
        g->kids.push_back(genGoal(sc, depth - 1));
        if (rng_.chance(65)) g->kids.push_back(genGoal(sc, depth - 1));
      } else if (c < 89) {
        g->kind = Goal::Not;
        Scope inner = sc;
        inner.neg = !sc.neg;
        inner.inNot = true;
        g->kids.push_back(genGoal(inner, depth - 1));
      } else {
        if (sc.inNot) continue;  // `not` over prio is a compile error
        g->kind = c < 96 ? Goal::Prio : Goal::PrioAnd;
        int n = rng_.between(2, 3);
        for (int k = 0; k < n; ++k) g->kids.push_back(genGoal(sc, depth - 1));
      }
      return bounded(g, sc);
    }
  }

  // ---- user mergeability and merge -----------------------------------------

  void genMerges() {
    p_.mergeability.assign(p_.fields.size(), nullptr);
    p_.merge.assign(p_.fields.size(), nullptr);
    if (!rng_.chance(25)) return;
    size_t f = static_cast<size_t>(rng_.below(static_cast<int>(p_.fields.size())));
    const FieldSpec& fs = p_.fields[f];
    RexP v1 = mkNamed(Rex::Param, "v1"), v2 = mkNamed(Rex::Param, "v2");
    bool both = rng_.chance(50);
    if (fs.type == Type::Int) {
      if (both || rng_.chance(50))
        p_.mergeability[f] = rng_.chance(50) ? mkOp("<", {mkOp("abs", {mkOp("-", {v1, v2})}), mkInt(3)})
                                             : mkBool(true);
      if (both || !p_.mergeability[f]) p_.merge[f] = mkOp(rng_.chance(50) ? "max" : "min", {v1, v2});
    } else if (fs.type == Type::Bool) {
      if (both || rng_.chance(50)) p_.mergeability[f] = mkBool(true);
      if (both || !p_.mergeability[f]) p_.merge[f] = mkOp(rng_.chance(50) ? "or" : "and", {v1, v2});
    } else {
      p_.mergeability[f] = mkOp("=", {v1, v2});
    }
  }

  Rng rng_;
  int size_;
  bool withState_ = false;
  std::vector<int> copyOf_;  // per state: the field a copy copies, else -1
  int levels_ = 1;
  RandomProgram p_;
  std::vector<Range> famRange_;
  std::vector<Pred> preds_;
  std::vector<ConjRule> conj_;
  std::map<std::pair<size_t, int>, std::vector<Pattern>> heads_;  // (predicate, form) -> its rules' heads
  std::map<std::pair<std::string, int>, double> estOf_;            // (predicate, form) -> estimated pairs
  double conjEst_ = 0;                                             // all conjunctive bodies
};

// ---- rendering -----------------------------------------------------------------

std::string quote(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    o += c;
  }
  return o + "\"";
}

std::string typeText(Type t, int width, bool isSigned) {
  if (t == Type::Bool) return "bool";
  if (t == Type::Str) return "string";
  if (width == 16 && isSigned) return "int";
  return std::string("(") + (isSigned ? "int " : "uint ") + std::to_string(width) + ")";
}

const Subst kNoSubst = [](const std::string&, bool) -> std::optional<std::string> { return std::nullopt; };

}  // namespace

RandomProgram generateRandom(uint64_t seed, int size) { return RandomGen(seed, size).run(); }
RandomProgram generateRandomState(uint64_t seed, int size) { return RandomGen(seed, size, true).run(); }

std::string renderAtom(const Atom& a, const Subst& s) {
  switch (a.kind) {
    case Atom::Sym: return a.name;
    case Atom::Int: return std::to_string(a.value);
    case Atom::Var:
      if (auto r = s(a.name, true)) return *r;
      return "?" + a.name;
  }
  return "?";
}

std::string renderRex(const RandomProgram& p, const Rex& r, const Subst& s) {
  switch (r.kind) {
    case Rex::IntLit: return (r.bang ? "!" : "") + std::to_string(r.ival);
    case Rex::BoolLit:
      if (r.intForm) return (r.bang ? "!" : "") + std::to_string(r.ival);
      return r.ival ? "true" : "false";
    case Rex::StrLit: return quote(r.text);
    case Rex::Input:
    case Rex::Const:
    case Rex::State:
    case Rex::Field: return r.text;
    case Rex::Param:
      if (auto t = s(r.text, false)) return *t;
      return r.text;
    case Rex::Var:
      if (auto t = s(r.text, true)) return *t;
      return "?" + r.text;
    case Rex::Op: {
      std::string o = "(" + r.text;
      for (const RexP& a : r.args) o += " " + renderRex(p, *a, s);
      if (r.text == "shl" || r.text == "shr") o += " " + std::to_string(r.shift);
      return o + ")";
    }
    case Rex::Call: {
      std::string o = "(" + p.families[static_cast<size_t>(r.index)].name;
      for (const Rex::CallArg& a : r.callArgs) o += " " + (a.rex ? renderRex(p, *a.expr, s) : renderAtom(a.atom, s));
      return o + ")";
    }
  }
  return "?";
}

std::string renderPattern(const Pattern& pat, const Subst& s) {
  std::string o;
  if (pat.bare && pat.args.empty()) {
    o = pat.pred;
  } else {
    o = "(" + pat.pred;
    for (const Atom& a : pat.args) o += " " + renderAtom(a, s);
    o += ")";
  }
  return pat.negated ? "(not " + o + ")" : o;
}

std::string renderGoal(const RandomProgram& p, const Goal& g, const Subst& s) {
  auto kids = [&](const char* h) {
    std::string o = std::string("(") + h;
    for (const GoalP& k : g.kids) o += " " + renderGoal(p, *k, s);
    return o + ")";
  };
  switch (g.kind) {
    case Goal::Do:
      return "(do " + (g.fieldByIndex ? std::to_string(g.field) : p.fields[static_cast<size_t>(g.field)].name) + " " +
             renderRex(p, *g.value, s) + ")";
    case Goal::And: return kids("and");
    case Goal::Or: return kids("or");
    case Goal::Not: return kids("not");
    case Goal::Prio: return kids("prio");
    case Goal::PrioAnd: return kids("prio-and");
    case Goal::If: {
      std::string o = "(if " + renderRex(p, *g.cond, s);
      for (const GoalP& k : g.kids) o += " " + renderGoal(p, *k, s);
      return o + ")";
    }
    case Goal::Ach:
    case Goal::Maint: {
      std::string o = std::string("(") + (g.kind == Goal::Ach ? "ach " : "maint ") + renderPattern(g.pat, s);
      if (!g.args.empty()) {
        o += " [";
        for (size_t k = 0; k < g.args.size(); ++k) o += (k ? " " : "") + renderRex(p, *g.args[k], s);
        o += "]";
      }
      return o + ")";
    }
  }
  return "?";
}

std::string render(const RandomProgram& p, const std::string* topOverride) {
  std::ostringstream o;
  o << "; generated by gapps-gen (" << (p.states.empty() ? "random" : "state") << " kind)\n(declare-inputs";
  for (const InputSpec& in : p.inputs) o << "\n  (" << in.name << " " << typeText(in.type, in.width, in.isSigned) << ")";
  o << ")\n(declare-action-vector";
  for (const FieldSpec& f : p.fields) {
    o << "\n  (" << f.name << " " << typeText(f.type, f.width, f.isSigned);
    if (f.writeDefault) {
      if (f.type == Type::Str) o << " :default " << quote(f.dfltStr);
      else if (f.type == Type::Bool) o << " :default " << (f.dflt ? "true" : "false");
      else o << " :default " << f.dflt;
    }
    o << ")";
  }
  o << ")\n";
  if (!p.states.empty()) {
    o << "(declare-state";
    for (const StateSpec& s : p.states) {
      o << "\n  (" << s.name << " " << typeText(s.type, s.width, s.isSigned);
      if (s.writeInit) o << " :init " << (s.type == Type::Bool ? (s.init ? "true" : "false") : std::to_string(s.init));
      o << ")  ; " << s.kind;
    }
    o << "\n)\n";
  }
  for (const auto& c : p.consts) o << "(defconst " << c.first << " " << c.second << ")\n";
  for (const RexFamily& f : p.families)
    for (const RexHead& h : f.heads) {
      o << "(defrex (" << f.name;
      for (const Atom& a : h.args) o << " " << renderAtom(a, kNoSubst);
      o << ") " << renderRex(p, *h.body, kNoSubst) << ")\n";
    }
  for (size_t f = 0; f < p.fields.size(); ++f) {
    if (p.mergeability[f])
      o << "(defmergeability " << p.fields[f].name << " (v1 v2) " << renderRex(p, *p.mergeability[f], kNoSubst) << ")\n";
    if (p.merge[f]) o << "(defmerge " << p.fields[f].name << " (v1 v2) " << renderRex(p, *p.merge[f], kNoSubst) << ")\n";
  }
  for (const Rule& r : p.rules) {
    auto head = [&](const Head& h) {
      std::string s = std::string("(") + (h.maint ? "maint " : "ach ") + renderPattern(h.pat, kNoSubst);
      if (h.params.size() == 1) {
        s += " " + h.params[0];
      } else if (!h.params.empty()) {
        s += " [";
        for (size_t k = 0; k < h.params.size(); ++k) s += (k ? " " : "") + h.params[k];
        s += "]";
      }
      return s + ")";
    };
    o << "(defgoalr ";
    if (r.heads.size() == 2)
      o << "(and " << head(r.heads[0]) << " " << head(r.heads[1]) << ")";
    else
      o << head(r.heads[0]);
    o << "\n  " << renderGoal(p, *r.body, kNoSubst) << ")\n";
  }
  for (const StateSpec& s : p.states) o << "(defnext " << s.name << " " << renderRex(p, *s.next, kNoSubst) << ")\n";
  o << "(top-goal " << (topOverride ? *topOverride : renderGoal(p, *p.top, kNoSubst)) << ")\n";
  return o.str();
}

// ---- the benchmark kinds ---------------------------------------------------------
//
// Each builds a tree of `or` rules (fan-out 8) above its leaves, so that the top
// goal stays small and the rule count grows with the size:
//   bench-rules: size/2 leaf rules of two pairs each, with distinct functors, a
//     defrex with compile-time dispatch and a Rex parameter;
//   bench-deep: chains of 100 nested rule applications, two pairs per level;
//   bench-wide: conjunctions of 24 goals over 12 fields, four pairs each.

namespace {

const char* kBenchDecls =
    "(declare-inputs (x0 (int 16)) (x1 (int 16)) (x2 (uint 12)) (x3 (uint 12)) (b0 bool) (b1 bool))\n";

// The `or` tree over `leaves` goals named leafName(i); returns the root goal.
std::string orTree(std::ostringstream& o, const std::string& prefix, int leaves,
                   const std::function<std::string(int)>& leafGoal) {
  std::vector<std::string> level;
  for (int i = 0; i < leaves; ++i) level.push_back(leafGoal(i));
  int id = 0;
  while (level.size() > 1) {
    std::vector<std::string> up;
    for (size_t i = 0; i < level.size(); i += 8) {
      std::string name = prefix + "-n" + std::to_string(id++);
      o << "(defgoalr (ach " << name << ")\n  (or";
      for (size_t k = i; k < std::min(level.size(), i + 8); ++k) o << " " << level[k];
      o << "))\n";
      up.push_back("(ach " + name + ")");
    }
    level = std::move(up);
  }
  return level.empty() ? "(do 0 0)" : level[0];
}

std::string benchRules(Rng& rng, int size) {
  std::ostringstream o;
  o << "; generated by gapps-gen (bench-rules): many rules\n" << kBenchDecls;
  o << "(declare-action-vector (vx int) (vy int) (mode string) (flag bool))\n";
  o << "(defrex (sensor oa) x0)\n(defrex (sensor ob) x1)\n(defrex (sensor ?o) (- x2 x3))\n";
  o << "(defrex (near ?o d) (< (abs (- (sensor ?o) d)) 8))\n";
  static const char* objs[] = {"oa", "ob", "oc"};
  static const char* modes[] = {"\"go\"", "\"stop\"", "\"turn\""};
  int leaves = std::max(1, size / 2);
  std::vector<const char*> leafObj;
  for (int i = 0; i < leaves; ++i) {
    int k = rng.between(-500, 500);
    const char* ob = objs[rng.below(3)];
    leafObj.push_back(ob);
    o << "(defgoalr (ach (leaf" << i << " " << ob << ") d)\n  ";
    switch (i % 3) {
      case 0:
        o << "(if (near " << ob << " d) (do vx " << k << ") (and (do vx (+ (sensor " << ob << ") " << k
          << ")) (do flag b0))))\n";
        break;
      case 1:
        o << "(if (< x0 d) (and (do vy d) (do mode " << modes[rng.below(3)] << ")) (do vy (- d " << k << "))))\n";
        break;
      default:
        o << "(or (if b1 (do vx (max x0 " << k << "))) (if (not b1) (do vy (min x1 d)))))\n";
        break;
    }
  }
  std::string root = orTree(o, "rules", leaves, [&](int i) {
    return "(ach (leaf" + std::to_string(i) + " " + leafObj[static_cast<size_t>(i)] + ") " +
           std::to_string(rng.between(-100, 100)) + ")";
  });
  o << "(top-goal " << root << ")\n";
  return o.str();
}

std::string benchDeep(Rng& rng, int size) {
  const int depth = 100;  // nested rule applications per chain (--max-depth is 256)
  std::ostringstream o;
  o << "; generated by gapps-gen (bench-deep): chains of " << depth << " nested rule applications\n" << kBenchDecls;
  o << "(declare-action-vector (vx int) (vy int) (flag bool))\n";
  int chains = std::max(1, size / (2 * depth));
  for (int c = 0; c < chains; ++c) {
    for (int k = 0; k < depth; ++k) {
      int t = rng.between(-1000, 1000);
      o << "(defgoalr (ach (d" << c << "-" << k << " ?w))\n  ";
      std::string next = k + 1 < depth ? "(ach (d" + std::to_string(c) + "-" + std::to_string(k + 1) + " ?w))"
                                       : "(and (do vx ?w) (do flag true))";
      const char* x = (k % 2) ? "x0" : "x1";
      o << "(if (< " << x << " " << t << ") (or (do vx " << t << ") (and (do vy ?w) (do flag b0))) " << next << "))\n";
    }
  }
  std::string root = orTree(o, "deep", chains, [&](int c) {
    return "(ach (d" + std::to_string(c) + "-0 " + std::to_string(rng.between(1, 9)) + "))";
  });
  o << "(top-goal " << root << ")\n";
  return o.str();
}

std::string benchWide(Rng& rng, int size) {
  const int width = 24, fields = 12;
  std::ostringstream o;
  o << "; generated by gapps-gen (bench-wide): conjunctions of " << width << " goals\n" << kBenchDecls;
  o << "(declare-action-vector";
  for (int f = 0; f < fields; ++f) o << " (f" << f << " (int 12))";
  o << ")\n";
  // Conjunct kinds, each over field ?f: one pair, or two (a branch on an input).
  o << "(defrex (speed ?s) (+ x2 ?s))\n";
  int groups = std::max(1, size / 4);
  for (int j = 0; j < groups; ++j) {
    o << "(defgoalr (ach (w" << j << "))\n  (and";
    std::vector<int> last(fields, 0);
    for (int i = 0; i < width; ++i) {
      int v = rng.between(0, 200);
      if (i < 2) {
        // Two conjuncts of two pairs each (a branch on an input): four pairs per group.
        o << "\n    (if (< x" << i << " " << v << ") (do f" << i << " " << v << ") (do f" << i << " (speed " << v << ")))";
      } else if (i < fields) {
        last[static_cast<size_t>(i)] = v;
        o << "\n    (do f" << i << " " << v << ")";
      } else {
        // A field again with the same value: mergeable, decided at compile time.
        int f = 2 + (i - fields) % (fields - 2);
        o << "\n    (do f" << f << " " << last[static_cast<size_t>(f)] << ")";
      }
    }
    o << "))\n";
  }
  std::string root = orTree(o, "wide", groups, [](int j) { return "(ach (w" + std::to_string(j) + "))"; });
  o << "(top-goal " << root << ")\n";
  return o.str();
}

}  // namespace

std::string generate(const Options& opts) {
  Rng rng(opts.seed);
  switch (opts.kind) {
    case Kind::Random: return render(generateRandom(opts.seed, opts.size));
    case Kind::BenchRules: return benchRules(rng, opts.size);
    case Kind::BenchDeep: return benchDeep(rng, opts.size);
    case Kind::BenchWide: return benchWide(rng, opts.size);
    case Kind::Factor: return randomFactor(opts.seed, opts.size);
    case Kind::BenchFactor: return benchFactor(opts.seed, opts.size);
    case Kind::BenchMerge: return benchMerge(opts.seed, opts.size);
    case Kind::State: return render(generateRandomState(opts.seed, opts.size));
  }
  return "";
}

}  // namespace gapps::gen
