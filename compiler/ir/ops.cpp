// The operator tables (ops.h): one row per DAG operator and per Rex operator.
#include "ir/ops.h"

#include <algorithm>
#include <map>

namespace gapps {

namespace {

// The evaluations, exact over i128 (LANGUAGE.md): every node's range fits in
// 64 bits (ExprDag::make refuses wider ones), so no operation here overflows.
i128 evZero(const i128*, size_t, i128) { return 0; }
i128 evAdd(const i128* a, size_t, i128) { return a[0] + a[1]; }
i128 evSub(const i128* a, size_t, i128) { return a[0] - a[1]; }
i128 evNeg(const i128* a, size_t, i128) { return -a[0]; }
i128 evMul(const i128* a, size_t, i128) { return a[0] * a[1]; }
i128 evAbs(const i128* a, size_t, i128) { return a[0] < 0 ? -a[0] : a[0]; }
i128 evMin(const i128* a, size_t, i128) { return std::min(a[0], a[1]); }
i128 evMax(const i128* a, size_t, i128) { return std::max(a[0], a[1]); }
i128 evShl(const i128* a, size_t, i128 k) { return a[0] * pow2(static_cast<int>(k)); }
i128 evShr(const i128* a, size_t, i128 k) { return a[0] >> static_cast<int>(k); }  // arithmetic: floor(a / 2^k)
i128 evBitAnd(const i128* a, size_t, i128) { return a[0] & a[1]; }
i128 evBitOr(const i128* a, size_t, i128) { return a[0] | a[1]; }
i128 evBitXor(const i128* a, size_t, i128) { return a[0] ^ a[1]; }
// k = 0: the exact -a-1; k = N > 0: 2^N-1-a, the complement within a (uint N)
// input's N bits (LANGUAGE.md, `bitnot`).
i128 evBitNot(const i128* a, size_t, i128 k) { return k > 0 ? pow2(static_cast<int>(k)) - 1 - a[0] : -a[0] - 1; }
i128 evEq(const i128* a, size_t, i128) { return a[0] == a[1]; }
i128 evNe(const i128* a, size_t, i128) { return a[0] != a[1]; }
i128 evLt(const i128* a, size_t, i128) { return a[0] < a[1]; }
i128 evLe(const i128* a, size_t, i128) { return a[0] <= a[1]; }
i128 evAnd(const i128* a, size_t n, i128) {
  for (size_t i = 0; i < n; ++i)
    if (!a[i]) return 0;
  return 1;
}
i128 evOr(const i128* a, size_t n, i128) {
  for (size_t i = 0; i < n; ++i)
    if (a[i]) return 1;
  return 0;
}
i128 evNot(const i128* a, size_t, i128) { return !a[0]; }
i128 evXor(const i128* a, size_t, i128) { return (a[0] != 0) != (a[1] != 0); }
i128 evMux(const i128* a, size_t, i128) { return a[0] ? a[1] : a[2]; }

// In the order of Op: opInfo indexes it (checked by the static_assert below
// and, row by row, by the Ops unit test).
const OpInfo kOps[] = {
    {Op::Const, "const", 0, evZero},    {Op::Input, "input", 0, evZero},    {Op::Add, "+", 2, evAdd},
    {Op::Sub, "-", 2, evSub},           {Op::Neg, "-", 1, evNeg},           {Op::Mul, "*", 2, evMul},
    {Op::Abs, "abs", 1, evAbs},         {Op::Min, "min", 2, evMin},         {Op::Max, "max", 2, evMax},
    {Op::Shl, "shl", 1, evShl},         {Op::Shr, "shr", 1, evShr},         {Op::BitAnd, "bitand", 2, evBitAnd},
    {Op::BitOr, "bitor", 2, evBitOr},   {Op::BitXor, "bitxor", 2, evBitXor}, {Op::BitNot, "bitnot", 1, evBitNot},
    {Op::Eq, "=", 2, evEq},             {Op::Ne, "/=", 2, evNe},            {Op::Lt, "<", 2, evLt},
    {Op::Le, "<=", 2, evLe},            {Op::And, "and", -1, evAnd},        {Op::Or, "or", -1, evOr},
    {Op::Not, "not", 1, evNot},         {Op::Xor, "xor", 2, evXor},         {Op::Mux, "if", 3, evMux},
    {Op::Chosen, "chosen", 0, evZero},  {Op::State, "state", 0, evZero},    {Op::Field, "field", 0, evZero},
};
static_assert(sizeof(kOps) / sizeof(kOps[0]) == static_cast<size_t>(Op::Field) + 1, "kOps: one row per Op");

}  // namespace

const OpInfo& opInfo(Op op) { return kOps[static_cast<size_t>(op)]; }

const std::vector<RexOpInfo>& rexOps() {
  using F = RexForm;
  static const std::vector<RexOpInfo> ops = {
      {"+", 1, -1, F::IntFold, Op::Add},
      {"-", 1, 2, F::Minus, Op::Sub},
      {"*", 2, -1, F::IntFold, Op::Mul},
      {"abs", 1, 1, F::IntOp, Op::Abs},
      {"min", 2, -1, F::IntFold, Op::Min},
      {"max", 2, -1, F::IntFold, Op::Max},
      {"bitand", 2, -1, F::IntFold, Op::BitAnd},
      {"bitor", 2, -1, F::IntFold, Op::BitOr},
      {"bitxor", 2, -1, F::IntFold, Op::BitXor},
      {"bitnot", 1, 1, F::BitNot, Op::BitNot},
      {"shl", 2, 2, F::Shift, Op::Shl},
      {"shr", 2, 2, F::Shift, Op::Shr},
      {"=", 2, 2, F::Compare, Op::Eq},
      {"/=", 2, 2, F::Compare, Op::Ne},
      {"!=", 2, 2, F::Compare, Op::Ne},
      {"<", 2, 2, F::Compare, Op::Lt, true},
      {"<=", 2, 2, F::Compare, Op::Le, true},
      {">", 2, 2, F::Compare, Op::Lt, true, true},
      {">=", 2, 2, F::Compare, Op::Le, true, true},
      {"and", 0, -1, F::BoolNary, Op::And},
      {"or", 0, -1, F::BoolNary, Op::Or},
      {"not", 1, 1, F::BoolOp, Op::Not},
      {"xor", 2, 2, F::BoolOp, Op::Xor},
      {"if", 3, 3, F::If, Op::Mux},
  };
  return ops;
}

const RexOpInfo* findRexOp(const std::string& name) {
  static const std::map<std::string, const RexOpInfo*> byName = [] {
    std::map<std::string, const RexOpInfo*> m;
    for (const RexOpInfo& r : rexOps()) m.emplace(r.name, &r);
    return m;
  }();
  auto it = byName.find(name);
  return it == byName.end() ? nullptr : it->second;
}

}  // namespace gapps
