// Source files, locations and diagnostics: see source.h.
#include "source.h"

#include <fmt/format.h>

#include <algorithm>

namespace gapps {

int SourceManager::add(std::string path, std::string text) {
  files_.push_back({std::move(path), std::move(text)});
  return static_cast<int>(files_.size()) - 1;
}

std::string_view SourceManager::lineText(const Loc& loc) const {
  if (!loc.valid()) return {};
  const std::string& t = files_[loc.file].text;
  size_t off = std::min<size_t>(loc.offset, t.size());
  size_t b = t.rfind('\n', off == 0 ? 0 : off - 1);
  b = (b == std::string::npos || off == 0) ? 0 : b + 1;
  if (off > 0 && t[off - 1] == '\n') b = off;
  size_t e = t.find('\n', off);
  if (e == std::string::npos) e = t.size();
  return std::string_view(t).substr(b, e - b);
}

std::string SourceManager::format(const Loc& loc) const {
  if (!loc.valid()) return "<builtin>";
  return fmt::format("{}:{}:{}", files_[loc.file].path, loc.line, loc.col);
}

bool DiagEngine::report(Diagnostic d) {
  if (d.severity == Severity::Warning && werror_) d.severity = Severity::Error;
  auto key = std::make_tuple(d.loc.file, d.loc.offset, static_cast<int>(d.severity), d.message);
  if (!seen_.insert(key).second) return false;
  if (d.severity == Severity::Error) {
    if (errors_ >= kMaxErrors) return false;
    ++errors_;
  } else if (d.severity == Severity::Warning) {
    ++warnings_;
  }
  diags_.push_back(std::move(d));
  return true;
}

static std::string renderOne(const SourceManager& sm, const Loc& loc, const char* kind,
                             const std::string& msg) {
  if (!loc.valid() && std::string(kind) == "note") return fmt::format("note: {}\n", msg);
  // No location (a file that cannot be read): the program's name stands in front.
  std::string out = fmt::format("{}: {}: {}\n", loc.valid() ? sm.format(loc) : "gapps", kind, msg);
  if (loc.valid()) {
    std::string_view line = sm.lineText(loc);
    // A long line (a generated or garbage file can be one line of megabytes) is
    // shown as a window of kWindow bytes around the column, so that a message
    // costs O(1) and not the length of the line.
    constexpr int kWindow = 160;
    int col = loc.col;
    std::string prefix, suffix;
    if (static_cast<int>(line.size()) > kWindow) {
      size_t from = static_cast<size_t>(std::max(0, std::min(col - 1 - kWindow / 2, static_cast<int>(line.size()) - kWindow)));
      if (from > 0) prefix = "...";
      if (from + kWindow < line.size()) suffix = "...";
      line = line.substr(from, kWindow);
      col -= static_cast<int>(from) - static_cast<int>(prefix.size());
    }
    // Control bytes would garble a terminal: show them as '?'.
    std::string shown = prefix + std::string(line) + suffix;
    for (char& c : shown)
      if (static_cast<unsigned char>(c) < 0x20 && c != '\t') c = '?';
    out += fmt::format("  {}\n  ", shown);
    for (int i = 1; i < col && i - 1 < static_cast<int>(shown.size()); ++i)
      out += shown[i - 1] == '\t' ? '\t' : ' ';
    out += "^\n";
  }
  return out;
}

std::string DiagEngine::render(const Diagnostic& d) const {
  const char* kind = d.severity == Severity::Error     ? "error"
                     : d.severity == Severity::Warning ? "warning"
                                                       : "note";
  std::string out = renderOne(sm_, d.loc, kind, d.message);
  for (const auto& [loc, msg] : d.notes) out += renderOne(sm_, loc, "note", msg);
  return out;
}

std::string DiagEngine::render() const {
  std::string out;
  for (const auto& d : diags_) out += render(d);
  if (errors_ >= kMaxErrors) out += fmt::format("gapps: too many errors ({}), stopping\n", errors_);
  return out;
}

}  // namespace gapps
