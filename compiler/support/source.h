// Source files, locations and diagnostics.
//
// Every IR node of gapps carries a Loc into a SourceManager-owned buffer. The
// DiagEngine prints clang-style messages: `file:line:col: error: message`, the
// source line, a caret under the column, then `note:` lines for secondary places
// (the rule being applied, the chain of goals). Diagnostics are collected, so that
// independent errors are all reported in one run; duplicates (the same message at
// the same place, as a rule body reduced under many bindings gives) are printed once.
#pragma once

#include <cstdint>
#include <memory>
#include <map>
#include <set>
#include <string>
#include <string_view>
#include <tuple>
#include <vector>

namespace gapps {

struct Loc {
  int32_t file = -1;  // index in SourceManager; -1: no location (built in)
  int32_t line = 0;   // 1-based
  int32_t col = 0;    // 1-based, in bytes
  int32_t offset = 0; // byte offset in the file
  bool valid() const { return file >= 0; }
  bool operator<(const Loc& o) const {
    return std::tie(file, offset) < std::tie(o.file, o.offset);
  }
  bool operator==(const Loc& o) const { return file == o.file && offset == o.offset; }
};

struct SourceFile {
  std::string path;     // as given (relative paths stay relative: output is stable)
  std::string text;
};

class SourceManager {
public:
  // Adds a file's text; returns its index.
  int add(std::string path, std::string text);
  const SourceFile& file(int i) const { return files_[i]; }
  int count() const { return static_cast<int>(files_.size()); }
  // The text of the line holding `loc`, without its newline.
  std::string_view lineText(const Loc& loc) const;
  // "path:line:col"
  std::string format(const Loc& loc) const;

private:
  std::vector<SourceFile> files_;
};

enum class Severity { Error, Warning, Note };

struct Diagnostic {
  Severity severity;
  Loc loc;
  std::string message;
  std::vector<std::pair<Loc, std::string>> notes;
  // A warning with a group (its kind in words, e.g. "a value that does not fit its
  // field") is shown in full the first time at its location; the later ones of
  // that group there are folded into one line "N more like this here (values LO
  // to HI)", the values from [lo, hi]. Past kShownPerGroup locations, the rest of
  // the group is one line at the end (DiagEngine::render).
  std::string group = {};
  bool hasValues = false;
  __int128 lo = 0, hi = 0;
};

class DiagEngine {
public:
  explicit DiagEngine(const SourceManager& sm) : sm_(sm) {}

  // Reports a diagnostic; returns false if it was a duplicate and dropped.
  bool report(Diagnostic d);
  void error(const Loc& loc, std::string msg, std::vector<std::pair<Loc, std::string>> notes = {}) {
    report({Severity::Error, loc, std::move(msg), std::move(notes)});
  }
  void warning(const Loc& loc, std::string msg, std::vector<std::pair<Loc, std::string>> notes = {}) {
    report({Severity::Warning, loc, std::move(msg), std::move(notes)});
  }

  // --strict: warnings count as errors.
  void setWarningsAsErrors(bool on) { werror_ = on; }
  int errorCount() const { return errors_; }
  // The errors that are warnings made errors by --strict: the rest are errors of their own.
  int promotedCount() const { return promoted_; }
  int warningCount() const { return warnings_; }
  bool hasErrors() const { return errors_ > 0; }
  const std::vector<Diagnostic>& all() const { return diags_; }

  // Renders every diagnostic in report order.
  std::string render() const;
  std::string render(const Diagnostic& d) const;

  // Stops collecting after this many errors (a runaway input must not print forever).
  static constexpr int kMaxErrors = 50;
  // Locations shown in full per group of warnings (a generated program can put one
  // kind of warning at thousands of places).
  static constexpr size_t kShownPerGroup = 5;
  bool tooMany() const { return errors_ >= kMaxErrors; }

private:
  // The warnings folded into diags_[i]: how many, and the span of their values.
  struct Folded {
    size_t more = 0;
    bool hasValues = false;
    __int128 lo = 0, hi = 0;
  };
  const SourceManager& sm_;
  std::vector<Diagnostic> diags_;
  struct Group {
    size_t shown = 0;   // locations shown in full
    size_t places = 0;  // further locations, folded into the summary line
    Folded rest;        // the warnings at those locations
  };
  static constexpr size_t kInSummary = ~static_cast<size_t>(0);
  std::vector<Folded> folded_;  // parallel to diags_
  // (group, file, offset) -> index in diags_, or kInSummary
  std::map<std::tuple<std::string, int, int>, size_t> places_;
  std::map<std::string, Group> groups_;
  std::set<std::tuple<int, int, int, std::string>> seen_;
  int errors_ = 0;
  int warnings_ = 0;
  int promoted_ = 0;
  bool werror_ = false;
};

// Thrown to abandon a phase when the error limit is reached or an error makes
// going on pointless (a missing file). The diagnostics are already in the engine.
struct FatalError {};

}  // namespace gapps
