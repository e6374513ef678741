// S-expressions: what the reader produces and the front end consumes.
//
// A node is a list (opened by `(` or `[`, closed by the same kind), a symbol, an
// integer or a string, with the location of its first character. `!x` (the paper's
// mark of a Rex literal) is read as x with `bang` set. Nodes are owned by an
// SExprArena and never freed before it.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "support/int128.h"
#include "support/source.h"

namespace gapps {

enum class SExprKind { List, Symbol, Int, String };

struct SExpr {
  SExprKind kind = SExprKind::List;
  Loc loc;
  bool square = false;  // list opened with '['
  bool bang = false;    // written with a leading '!'
  i128 ival = 0;
  std::string text;     // symbol name or string contents (escapes resolved)
  std::vector<const SExpr*> kids;

  bool isList() const { return kind == SExprKind::List; }
  bool isSym() const { return kind == SExprKind::Symbol; }
  bool isSym(const char* s) const { return kind == SExprKind::Symbol && text == s; }
  // The head symbol of a list, or "" if none.
  const std::string& head() const;
  size_t size() const { return kids.size(); }
  const SExpr* operator[](size_t i) const { return kids[i]; }
};

// Prints an s-expression back as text (for messages and goal chains).
std::string toString(const SExpr* e);

// Nodes in blocks of kBlock: a deque's 512-byte blocks held 4 nodes, a malloc
// per 4 nodes of the source.
class SExprArena {
public:
  SExpr* make(SExprKind k, Loc loc) {
    if (used_ == kBlock) {
      blocks_.emplace_back(new SExpr[kBlock]);
      used_ = 0;
    }
    SExpr* e = &blocks_.back()[used_++];
    e->kind = k;
    e->loc = loc;
    return e;
  }

private:
  static constexpr size_t kBlock = 1024;
  std::vector<std::unique_ptr<SExpr[]>> blocks_;
  size_t used_ = kBlock;
};

// Reads every top-level form of a file's text. Errors go to `diags`; the reader
// goes on after a bad token, and stops at a bracket error (a close with no open
// list or of the wrong kind, a list never closed: its error says where a lost
// close most likely was), setting *broken: the forms before it are returned,
// and nothing after it means anything. Iterative: nesting depth is limited to
// kMaxNesting with a located error, never by the C++ stack.
constexpr int kMaxNesting = 1000;
std::vector<const SExpr*> readForms(int fileIndex, const SourceManager& sm, SExprArena& arena, DiagEngine& diags,
                                    bool* broken = nullptr);

}  // namespace gapps
