// The lookup of names read in Rex expressions and its messages: see names.h.
#include "ir/names.h"

#include <fmt/format.h>

#include "ir/ops.h"
#include "support/suggest.h"

namespace gapps {

namespace {

// The field's type as a state declares it: `int` for (int 16), as the field
// was most likely declared.
std::string stateType(const TypeSpec& t) {
  if (t.kind == VType::Int && t.isSigned && t.width == 16) return "int";
  return t.str();
}

std::string fieldMessage(const FieldDecl& f) {
  if (f.type.kind == VType::Str)
    return fmt::format("'{}' is an action field: fields are outputs and cannot be read here (and a string field "
                       "cannot be remembered in a state: a state is bool or an integer)",
                       f.name);
  const std::string state = "last-" + f.name;
  return fmt::format("'{}' is an action field: fields are outputs and cannot be read here; to remember it, declare a "
                     "state and give it the field in a defnext: (declare-state ({} {})) (defnext {} {})",
                     f.name, state, stateType(f.type), state, f.name);
}

}  // namespace

RexNameLookup lookupRexName(const Module& m, const std::string& name, const RexNameScope& s) {
  if (name == "true" || name == "false") return {RexNameKind::Literal, {}};
  if (m.inputIndex(name) >= 0) return {RexNameKind::Input, {}};
  if (m.consts.count(name)) return {RexNameKind::Constant, {}};
  for (const std::string& p : s.params)
    if (p == name) return {RexNameKind::Parameter, {}};
  if (int f = m.fieldIndex(name); f >= 0)
    return {RexNameKind::Field, s.fieldsAtCall ? std::string() : fieldMessage(m.fields[static_cast<size_t>(f)])};
  if (s.functions && s.functions->count(name))
    return {RexNameKind::Function, fmt::format("'{}' is a function: call it as ({} ...)", name, name)};
  std::vector<std::string> near;
  for (const InputDecl& in : m.inputs) near.push_back(in.name);
  for (const auto& [n, c] : m.consts) near.push_back(n);
  near.insert(near.end(), s.params.begin(), s.params.end());
  std::string params;
  for (const std::string& p : s.params) params += (params.empty() ? " (parameters here: '" : ", '") + p + "'";
  if (!params.empty()) params += ")";
  return {RexNameKind::Unknown, fmt::format("unknown name '{}': not an input, constant or Rex parameter in scope{}{}",
                                            name, params, didYouMean(name, near))};
}

std::string unknownFunctionMessage(const std::string& name, const RexNameScope& s) {
  std::vector<std::string> near;
  for (const RexOpInfo& r : rexOps()) near.push_back(r.name);
  if (s.functions) near.insert(near.end(), s.functions->begin(), s.functions->end());
  return fmt::format("unknown function '{}': not a built-in operator or a defrex{}", name, didYouMean(name, near));
}

}  // namespace gapps
