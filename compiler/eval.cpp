// The reference evaluator: see eval.h. O(nodes the pairs use) per vector.
#include "eval.h"

#include <fmt/format.h>

namespace gapps {

Evaluator::Evaluator(const Program& p) : p_(p), values_(p.dag.size(), 0) {
  std::vector<char> need(p.dag.size(), 0);
  for (const Pair& pr : p.pairs) {
    need[static_cast<size_t>(pr.cond)] = 1;
    for (NodeId a : pr.action)
      if (a != kNoNode) need[static_cast<size_t>(a)] = 1;
  }
  // Operands have smaller ids, so one backward sweep marks everything needed.
  for (size_t i = p.dag.size(); i-- > 0;)
    if (need[i])
      for (NodeId a : p.dag.node(static_cast<NodeId>(i)).args) need[static_cast<size_t>(a)] = 1;
  for (size_t i = 0; i < p.dag.size(); ++i)
    if (need[i]) order_.push_back(static_cast<NodeId>(i));
}

EvalResult Evaluator::run(const std::vector<i128>& inputs) {
  const ExprDag& dag = p_.dag;
  std::vector<i128> args;
  std::vector<ValueType> types;
  for (NodeId id : order_) {
    const Node& n = dag.node(id);
    i128& v = values_[static_cast<size_t>(id)];
    switch (n.op) {
      case Op::Const: v = n.value; break;
      case Op::Input: v = inputs[static_cast<size_t>(n.value)]; break;
      case Op::Mux:
        v = values_[static_cast<size_t>(n.args[0])] ? values_[static_cast<size_t>(n.args[1])]
                                                    : values_[static_cast<size_t>(n.args[2])];
        break;
      default:
        args.clear();
        types.clear();
        for (NodeId a : n.args) {
          args.push_back(values_[static_cast<size_t>(a)]);
          types.push_back(dag.node(a).type);
        }
        v = ExprDag::apply(n.op, args, n.value, n.type, types);
    }
  }
  EvalResult r;
  const auto& fields = p_.fields();
  r.fields.resize(fields.size());
  for (size_t f = 0; f < fields.size(); ++f) r.fields[f] = fields[f].type.kind == VType::Str ? 0 : fields[f].dflt;
  for (size_t k = 0; k < p_.pairs.size(); ++k) {
    const Pair& pr = p_.pairs[k];
    if (!values_[static_cast<size_t>(pr.cond)]) continue;
    r.pair = static_cast<int>(k);
    for (size_t f = 0; f < fields.size(); ++f) {
      NodeId a = pr.action[f];
      if (a == kNoNode) continue;
      i128 v = values_[static_cast<size_t>(a)];
      const TypeSpec& t = fields[f].type;
      if (t.kind == VType::Int)
        v = wrapTo(v, t.width, t.isSigned);
      else if (t.kind == VType::Str)
        v = p_.stringIndex(f, dag.stringOf(v));
      r.fields[f] = v;
    }
    return r;
  }
  r.error = true;
  return r;
}

std::string Evaluator::format(size_t field, i128 v) const {
  const FieldDecl& f = p_.fields()[field];
  switch (f.type.kind) {
    case VType::Bool: return v ? "true" : "false";
    case VType::Int: return toString(v);
    case VType::Str: {
      std::string s = "\"";
      for (char c : p_.stringTables[field][static_cast<size_t>(v)]) {
        if (c == '"' || c == '\\') s += '\\';
        s += c;
      }
      return s + "\"";
    }
  }
  return "?";
}

std::string parseInputValue(const InputDecl& in, const std::string& text, i128* out) {
  if (in.type.kind == VType::Bool) {
    if (text == "true" || text == "1") *out = 1;
    else if (text == "false" || text == "0") *out = 0;
    else return fmt::format("input '{}' is a bool: give true or false, not '{}'", in.name, text);
    return "";
  }
  std::optional<i128> v;
  if (text.size() > 2 && text[0] == '#' && (text[1] == 'x' || text[1] == 'b')) {
    int base = text[1] == 'x' ? 16 : 2;
    i128 acc = 0;
    bool ok = true;
    for (size_t i = 2; i < text.size() && ok; ++i) {
      char c = static_cast<char>(std::tolower(static_cast<unsigned char>(text[i])));
      int d = (c >= '0' && c <= '9') ? c - '0' : (c >= 'a' && c <= 'f') ? c - 'a' + 10 : 99;
      ok = d < base && acc < pow2(100);
      acc = acc * base + d;
    }
    if (ok) v = acc;
  } else {
    v = parseDecimal(text);
  }
  if (!v) return fmt::format("input '{}': '{}' is not an integer", in.name, text);
  ValueType t = in.type.valueType();
  if (*v < t.lo || *v > t.hi)
    return fmt::format("input '{}' of type {}: {} is out of range [{}, {}]", in.name, in.type.str(), text,
                       toString(t.lo), toString(t.hi));
  *out = *v;
  return "";
}

}  // namespace gapps
