// Declarations of a program: see module.h.
#include "ir/module.h"

#include <fmt/format.h>

namespace gapps {

std::string TypeSpec::str() const {
  switch (kind) {
    case VType::Bool: return "bool";
    case VType::Str: return "string";
    case VType::Int: return fmt::format("({} {})", isSigned ? "int" : "uint", width);
  }
  return "?";
}

int Module::fieldIndex(const std::string& n) const {
  for (size_t i = 0; i < fields.size(); ++i)
    if (fields[i].name == n) return static_cast<int>(i);
  return -1;
}
int Module::inputIndex(const std::string& n) const {
  for (size_t i = 0; i < inputs.size(); ++i)
    if (inputs[i].name == n) return static_cast<int>(i);
  return -1;
}

int Module::stateIndex(const std::string& n) const {
  for (size_t i = 0; i < states.size(); ++i)
    if (states[i].name == n) return static_cast<int>(i);
  return -1;
}

FieldReadError fieldReadError(const FieldDecl& f) {
  FieldReadError e;
  e.message = fmt::format("'{}' is an action field: fields are outputs, not values a goal or function can read",
                          f.name);
  const std::string mem = "last-" + f.name;
  if (f.type.kind == VType::Str)
    e.note = fmt::format("to remember what it was, declare a state and set it in a defnext, as in "
                         "(declare-state ({} bool)) (defnext {} (= {} \"...\")), then read '{}'",
                         mem, mem, f.name, mem);
  else
    e.note = fmt::format("to remember its value, declare a state and set it in a defnext, as in "
                         "(declare-state ({} {})) (defnext {} {}), then read '{}'",
                         mem, f.type.str(), mem, f.name, mem);
  return e;
}

}  // namespace gapps
