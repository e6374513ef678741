// The front end: source text to a checked Module (ir/module.h). It reads the
// s-expressions (reader.cpp, sexpr.h), checks every declaration and the syntax
// of every goal and Rex form, and turns them into compile-time terms.
#pragma once

#include <string>

#include "ir/module.h"
#include "support/source.h"

namespace gapps {

// Reads `path` and everything it includes, checks the declarations and the
// syntax of every goal and Rex form, and builds the Module. Errors go to diags;
// the result is meaningful only when diags has no errors. The s-expressions it
// reads are freed on return (the Module holds none).
Module loadModule(const std::string& path, SourceManager& sm, TermArena& terms, DiagEngine& diags);
// The same from text in memory (tests, fuzzing); `path` names it in messages.
Module loadModuleText(const std::string& path, std::string text, SourceManager& sm, TermArena& terms,
                      DiagEngine& diags);

}  // namespace gapps
