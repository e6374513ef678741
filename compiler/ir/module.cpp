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

}  // namespace gapps
