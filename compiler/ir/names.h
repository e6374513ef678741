// What a name read in a Rex expression is, and the one wording of the errors
// for a name that cannot be read there.
//
// A name is looked up in conditions, `do` values, defrex bodies and the
// arguments of their calls, and merge functions, by the front end (before
// defrex calls are expanded) and by the Rex lowering (after: a call's argument
// substituted into a body). Both ask lookupRexName, so a name means the same
// everywhere and its error reads the same: an action field is an output (and
// the message shows how to remember one in a state), a defrex name is a
// function, and an unknown name gets the near names in scope. A defnext body
// (LANGUAGE.md, "State") is the one place that may read a field, directly or
// through a defrex it calls: that rule is RexNameScope::fields, here and
// nowhere else.
#pragma once

#include <set>
#include <string>
#include <vector>

#include "ir/module.h"

namespace gapps {

enum class RexNameKind {
  Literal,   // true, false
  Input,     // a declared input
  State,     // a declared state: its value in the current step, read as an input is
  Constant,  // a defconst (the front end substitutes its value)
  Parameter, // a Rex parameter in scope (the front end binds it)
  Field,     // an action field: readable only where RexNameScope::fields allows
  Function,  // a defrex name used as a value
  Unknown,
};

// Where the name is read: the Rex parameters in scope (a rule's, a defrex's
// or a merge function's; none after expansion) and the defrex names.
struct RexNameScope {
  std::vector<std::string> params;
  const std::set<std::string>* functions = nullptr;
  // Whether an action field may be read: not in a goal's expressions (No);
  // in a defrex body, decided at each call by this same lookup where the body
  // is expanded (AtCall: a defnext's call may, a goal's may not, STATE.md); in
  // a defnext, and in a defrex body expanded from one (Yes).
  enum class Fields { No, AtCall, Yes } fields = Fields::No;
};

struct RexNameLookup {
  RexNameKind kind = RexNameKind::Unknown;
  std::string error;  // "" when the name may stand here; else the message for its place
  std::vector<std::pair<Loc, std::string>> notes;  // with an error: where to look (a field's declaration)
  bool ok() const { return error.empty(); }
};

// What `name` is in a Rex expression read in scope s. O(inputs + fields)
// for a name that is readable; an error also ranks the names in scope by edit
// distance for its "did you mean".
RexNameLookup lookupRexName(const Module& m, const std::string& name, const RexNameScope& s);

// The message for a call of `name` that is neither a built-in operator nor a
// defrex, with the near ones of both.
std::string unknownFunctionMessage(const std::string& name, const RexNameScope& s);

}  // namespace gapps
