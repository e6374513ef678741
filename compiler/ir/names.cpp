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

// Reading a field where fields are outputs: the message, and a note at the
// field's declaration showing how to remember it in a state.
RexNameLookup fieldRead(const FieldDecl& f) {
  RexNameLookup l{RexNameKind::Field, fmt::format("'{}' is an action field: fields are outputs and cannot be read here",
                                                  f.name), {}};
  const std::string mem = "last-" + f.name;
  if (f.type.kind == VType::Str)
    l.notes.push_back({f.loc, fmt::format("to remember what it was, declare a state and set it in a defnext, as in "
                                          "(declare-state ({} bool)) (defnext {} (= {} \"...\")), then read '{}'",
                                          mem, mem, f.name, mem)});
  else
    l.notes.push_back({f.loc, fmt::format("to remember its value, declare a state and set it in a defnext, as in "
                                          "(declare-state ({} {})) (defnext {} {}), then read '{}'",
                                          mem, stateType(f.type), mem, f.name, mem)});
  return l;
}

}  // namespace

RexNameLookup lookupRexName(const Module& m, const std::string& name, const RexNameScope& s) {
  if (name == "true" || name == "false") return {RexNameKind::Literal, {}, {}};
  if (m.inputIndex(name) >= 0) return {RexNameKind::Input, {}, {}};
  if (m.stateIndex(name) >= 0) return {RexNameKind::State, {}, {}};
  if (m.consts.count(name)) return {RexNameKind::Constant, {}, {}};
  for (const std::string& p : s.params)
    if (p == name) return {RexNameKind::Parameter, {}, {}};
  if (int f = m.fieldIndex(name); f >= 0) {
    if (s.fields != RexNameScope::Fields::No) return {RexNameKind::Field, {}, {}};
    return fieldRead(m.fields[static_cast<size_t>(f)]);
  }
  if (s.functions && s.functions->count(name))
    return {RexNameKind::Function, fmt::format("'{}' is a function: call it as ({} ...)", name, name), {}};
  std::vector<std::string> near;
  for (const InputDecl& in : m.inputs) near.push_back(in.name);
  for (const StateDecl& st : m.states) near.push_back(st.name);
  for (const auto& [n, c] : m.consts) near.push_back(n);
  near.insert(near.end(), s.params.begin(), s.params.end());
  std::string params;
  for (const std::string& p : s.params) params += (params.empty() ? " (parameters here: '" : ", '") + p + "'";
  if (!params.empty()) params += ")";
  return {RexNameKind::Unknown,
          fmt::format("unknown name '{}': not an input{}, constant or Rex parameter in scope{}{}", name,
                      m.states.empty() ? "" : ", state", params, didYouMean(name, near)),
          {}};
}

std::string unknownFunctionMessage(const std::string& name, const RexNameScope& s) {
  std::vector<std::string> near;
  for (const RexOpInfo& r : rexOps()) near.push_back(r.name);
  if (s.functions) near.insert(near.end(), s.functions->begin(), s.functions->end());
  return fmt::format("unknown function '{}': not a built-in operator or a defrex{}", name, didYouMean(name, near));
}

}  // namespace gapps
