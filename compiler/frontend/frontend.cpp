// The front end: s-expressions of a file (and its includes) to a checked Module.
//
//   file  --reader-->  forms  --includes expanded-->  forms
//   pass 1: module, declare-inputs, declare-action-vector, defconst, the names
//           of defrex functions (so that any form may use any of them), then
//           declare-state (once every constant its :init may name is known)
//   pass 2: defrex, defgoalr, defmergeability, defmerge, top-goal, defnext; every
//           goal and Rex form is checked for shape (arity, known names) and
//           converted to a template Term (module.h); then every state has its defnext
// Goals are normalized on the way: `(do FIELD x)` names its field by index, ARGS
// is always a bracketed list, and n-ary `and` folds left. Every error is located
// and the passes go on after one, so that independent errors are all reported.
#include <fmt/format.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "frontend/frontend.h"
#include "frontend/frontend_impl.h"
#include "support/suggest.h"

namespace gapps::front {

namespace fs = std::filesystem;

Module FrontEnd::run(int mainFile, const std::string& path) {
  mod_.mainFile = path;
  mod_.name = fs::path(path).stem().string();
  std::vector<const SExpr*> forms;
  std::vector<std::string> stack = {canonical(path)};
  included_.insert(stack.back());
  expand(mainFile, forms, stack);
  // A bracket error leaves the structure of the rest unknown: checking the
  // forms would report what the lost bracket did (a form cut short, no
  // top-goal), not what the user wrote. The reader's error says it all.
  if (broken_) return std::move(mod_);
  pass1(forms);
  pass2(forms);
  checkDefnexts();
  if (!sawTopGoal_) diags_.error(Loc{mainFile, 1, 1, 0}, "the program has no 'top-goal'");
  return std::move(mod_);
}

// Reads a file into the source manager; -1 (with an error at `from`) if it cannot be read.
int FrontEnd::readFile(const std::string& path, SourceManager& sm, DiagEngine& diags, const Loc& from) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    diags.error(from, fmt::format("'{}' is a directory, not a .gapps file", path));
    return -1;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    diags.error(from, fmt::format("cannot open '{}': {}", path, std::strerror(errno)));
    return -1;
  }
  // Read in chunks up to a limit: a device that never ends (/dev/zero) or a
  // runaway generated file stops with an error instead of exhausting memory.
  constexpr size_t kMaxSourceBytes = size_t{64} << 20;
  std::string text;
  char buf[1 << 16];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    text.append(buf, static_cast<size_t>(in.gcount()));
    if (text.size() > kMaxSourceBytes) {
      diags.error(from, fmt::format("'{}' is larger than {} MiB: not read", path, kMaxSourceBytes >> 20));
      return -1;
    }
  }
  if (in.bad()) {
    diags.error(from, fmt::format("cannot read '{}': {}", path, std::strerror(errno)));
    return -1;
  }
  return sm.add(path, std::move(text));
}

std::string FrontEnd::canonical(const std::string& p) {
  std::error_code ec;
  auto c = fs::weakly_canonical(p, ec);
  return ec ? p : c.string();
}

void FrontEnd::expand(int file, std::vector<const SExpr*>& out, std::vector<std::string>& stack) {
  bool broken = false;
  std::vector<const SExpr*> read = readForms(file, sm_, sarena_, diags_, &broken);
  broken_ = broken_ || broken;
  for (const SExpr* f : read) {
    if (broken_) return;  // an include read so far had a bracket error: nothing more is checked
    if (f->head() != "include") {
      out.push_back(f);
      continue;
    }
    if (f->size() != 2 || f->kids[1]->kind != SExprKind::String) {
      diags_.error(f->loc, "'include' takes one string: (include \"file.gapps\")");
      continue;
    }
    fs::path base = fs::path(sm_.file(file).path).parent_path();
    std::string target = (base / f->kids[1]->text).lexically_normal().string();
    std::string canon = canonical(target);
    if (std::find(stack.begin(), stack.end(), canon) != stack.end()) {
      diags_.error(f->kids[1]->loc, fmt::format("include cycle: '{}' includes itself", target));
      continue;
    }
    if (!included_.insert(canon).second) continue;  // included once already (a diamond)
    int idx = readFile(target, sm_, diags_, f->kids[1]->loc);
    if (idx < 0) continue;
    stack.push_back(canon);
    expand(idx, out, stack);
    stack.pop_back();
  }
}

void FrontEnd::pass1(const std::vector<const SExpr*>& forms) {
  bool sawModule = false, sawInputs = false, sawFields = false;
  for (const SExpr* f : forms) {
    const std::string& h = f->head();
    if (h == "module") {
      if (sawModule) diags_.error(f->loc, "a second 'module' declaration");
      sawModule = true;
      if (f->size() != 2 || !f->kids[1]->isSym()) {
        diags_.error(f->loc, "'module' takes one name: (module NAME)");
        continue;
      }
      mod_.name = f->kids[1]->text;
      mod_.nameLoc = f->kids[1]->loc;
    } else if (h == "declare-inputs") {
      if (sawInputs) diags_.error(f->loc, "a second 'declare-inputs': declare every input in one form");
      sawInputs = true;
      declareInputs(f);
    } else if (h == "declare-action-vector") {
      if (sawFields) diags_.error(f->loc, "a second 'declare-action-vector'");
      sawFields = true;
      declareFields(f);
    } else if (h == "defconst") {
      defconst(f);
    } else if (h == "defrex") {
      if (f->size() >= 2 && f->kids[1]->isList() && f->kids[1]->size() >= 1 && f->kids[1]->kids[0]->isSym())
        rexNames_.insert(f->kids[1]->kids[0]->text);
    } else if (h == "declare-state") {
      stateForms_.push_back(f);
    }
  }
  for (const SExpr* f : stateForms_) declareState(f);
  mod_.mergeability.resize(mod_.fields.size());
  mod_.merge.resize(mod_.fields.size());
}

namespace {

// The top-level forms, in the order the error for an unknown one lists them.
const std::vector<std::string> kTopLevelForms = {"module", "declare-inputs", "declare-action-vector",
                                                 "declare-state", "defconst", "defrex", "defgoalr",
                                                 "defmergeability", "defmerge", "defnext", "top-goal", "include"};

// "a, b or c"
std::string wordList(const std::vector<std::string>& words) {
  std::string s;
  for (size_t i = 0; i < words.size(); ++i) s += (i == 0 ? "" : i + 1 == words.size() ? " or " : ", ") + words[i];
  return s;
}

}  // namespace

void FrontEnd::pass2(const std::vector<const SExpr*>& forms) {
  for (const SExpr* f : forms) {
    if (diags_.tooMany()) throw FatalError{};
    const std::string& h = f->head();
    if (h == "module" || h == "declare-inputs" || h == "declare-action-vector" || h == "defconst" ||
        h == "declare-state")
      continue;
    if (h == "defrex")
      defrex(f);
    else if (h == "defgoalr")
      defgoalr(f);
    else if (h == "defmergeability" || h == "defmerge")
      defmergeFn(f, h == "defmerge");
    else if (h == "top-goal")
      topGoal(f);
    else if (h == "defnext")
      defnext(f);
    else if (f->isList())
      diags_.error(f->loc, fmt::format("unknown top-level form '{}': expected {}{}", h.empty() ? toString(f) : h,
                                       wordList(kTopLevelForms), didYouMean(h, kTopLevelForms)));
    else
      diags_.error(f->loc, fmt::format("unexpected '{}' at top level: every top-level form is a list", toString(f)));
  }
}

}  // namespace gapps::front

namespace gapps {

using front::FrontEnd;

Module loadModule(const std::string& path, SourceManager& sm, TermArena& terms, DiagEngine& diags) {
  int idx = FrontEnd::readFile(path, sm, diags, Loc{});
  if (idx < 0) throw FatalError{};
  return FrontEnd(sm, terms, diags).run(idx, path);
}

Module loadModuleText(const std::string& path, std::string text, SourceManager& sm, TermArena& terms,
                      DiagEngine& diags) {
  int idx = sm.add(path, std::move(text));
  return FrontEnd(sm, terms, diags).run(idx, path);
}

}  // namespace gapps
