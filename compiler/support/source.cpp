// Source files, locations and diagnostics: see source.h.
#include "support/source.h"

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
  const bool promoted = d.severity == Severity::Warning && werror_;
  if (promoted) d.severity = Severity::Error;
  auto key = std::make_tuple(d.loc.file, d.loc.offset, static_cast<int>(d.severity), d.message);
  if (!seen_.insert(key).second) return false;
  // A generated program can repeat one warning at one place thousands of times
  // (one per distinct value), and one kind of warning at thousands of places:
  // the first at a place is shown and the rest there counted, and past
  // kShownPerGroup places the group's rest is one summary. O(log groups).
  // (Under --strict the group's warnings are errors: the first fails the compile
  // as ever, and the rest are counted as errors but folded the same way.)
  if (!d.group.empty() && d.severity != Severity::Note) {
    auto fold = [&](Folded& f) {
      ++f.more;
      if (d.hasValues) {
        f.lo = f.hasValues ? std::min(f.lo, d.lo) : d.lo;
        f.hi = f.hasValues ? std::max(f.hi, d.hi) : d.hi;
        f.hasValues = true;
      }
    };
    Group& g = groups_[d.group];
    auto at = places_.find(std::make_tuple(d.group, d.loc.file, d.loc.offset));
    if (at != places_.end() || g.shown >= kShownPerGroup) {
      ++(d.severity == Severity::Error ? errors_ : warnings_);
      if (promoted) ++promoted_;
      if (at != places_.end() && at->second != kInSummary) {
        fold(folded_[at->second]);
      } else {
        if (at == places_.end()) {
          places_.emplace(std::make_tuple(d.group, d.loc.file, d.loc.offset), kInSummary);
          ++g.places;
        }
        fold(g.rest);
      }
      return true;
    }
    ++g.shown;
    places_.emplace(std::make_tuple(d.group, d.loc.file, d.loc.offset), diags_.size());
  }
  if (d.severity == Severity::Error) {
    if (errors_ >= kMaxErrors) return false;
    ++errors_;
    if (promoted) ++promoted_;
  } else if (d.severity == Severity::Warning) {
    ++warnings_;
  }
  diags_.push_back(std::move(d));
  folded_.emplace_back();
  return true;
}

// Decimal text of a 128-bit value (source.h does not depend on the expression
// DAG's helpers).
static std::string i128Text(__int128 v) {
  if (v == 0) return "0";
  bool neg = v < 0;
  unsigned __int128 u = neg ? -static_cast<unsigned __int128>(v) : static_cast<unsigned __int128>(v);
  std::string s;
  while (u) {
    s += static_cast<char>('0' + static_cast<int>(u % 10));
    u /= 10;
  }
  if (neg) s += '-';
  return std::string(s.rbegin(), s.rend());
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
  for (size_t i = 0; i < diags_.size(); ++i) {
    out += render(diags_[i]);
    const Folded& f = folded_[i];
    if (f.more == 0) continue;
    std::string values;
    if (f.hasValues)
      values = f.lo == f.hi ? fmt::format(" (value {})", i128Text(f.lo))
                            : fmt::format(" (values {} to {})", i128Text(f.lo), i128Text(f.hi));
    out += fmt::format("{}: note: {} more like this here{}\n", sm_.format(diags_[i].loc), f.more, values);
  }
  for (const auto& [what, g] : groups_) {
    if (g.places == 0) continue;
    const Folded& f = g.rest;
    std::string values;
    if (f.hasValues)
      values = f.lo == f.hi ? fmt::format(", value {}", i128Text(f.lo))
                            : fmt::format(", values {} to {}", i128Text(f.lo), i128Text(f.hi));
    out += fmt::format("gapps: note: {} more {}{} of {} at {} more place{} ({} shown above{})\n", f.more,
                       werror_ ? "error" : "warning", f.more == 1 ? "" : "s", what, g.places,
                       g.places == 1 ? "" : "s", g.shown, values);
  }
  if (errors_ >= kMaxErrors) out += fmt::format("gapps: too many errors ({}), stopping\n", errors_);
  return out;
}

}  // namespace gapps
