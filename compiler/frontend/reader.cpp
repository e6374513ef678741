// The s-expression reader: text to SExpr forms.
//
// One pass over the bytes with an explicit stack of open lists, so input nesting
// costs heap, not C++ stack; O(n) in the file size. Error recovery: on a bad token
// the reader reports it and goes on; a bracket error (a close that matches no
// open list or the wrong kind, a list never closed) ends the file's reading
// there, since what follows no longer has a known structure: the front end
// then checks nothing more (no cascade of errors from one lost bracket).
//
// A list never closed is usually a close lost inside it, many lines before
// the end of the file. Lisp indentation says where: a line's first element
// stands to the right of the brackets that enclose it, so the first line that
// starts no further right than a list still open there (and opened on an
// earlier line) is where that list should have closed. The reader keeps the
// first such line since the last top-level form ended, in O(log depth) a line
// (the open lists' opening columns as a running maximum, searched by bisection).
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cstring>

#include "frontend/sexpr.h"

namespace gapps {

const std::string& SExpr::head() const {
  static const std::string empty;
  if (kind == SExprKind::List && !kids.empty() && kids[0]->kind == SExprKind::Symbol)
    return kids[0]->text;
  return empty;
}

static void print(const SExpr* e, std::string& out) {
  if (e->bang) out += '!';
  switch (e->kind) {
    case SExprKind::Symbol: out += e->text; break;
    case SExprKind::Int: out += toString(e->ival); break;
    case SExprKind::String: {
      out += '"';
      for (char c : e->text) {
        if (c == '"' || c == '\\') out += '\\';
        out += c;
      }
      out += '"';
      break;
    }
    case SExprKind::List: {
      out += e->square ? '[' : '(';
      for (size_t i = 0; i < e->kids.size(); ++i) {
        if (i) out += ' ';
        print(e->kids[i], out);
      }
      out += e->square ? ']' : ')';
      break;
    }
  }
}

std::string toString(const SExpr* e) {
  std::string s;
  print(e, s);
  return s;
}

// Letters, digits and -*?!+<>=/_.: (":" for keywords such as :default), ASCII
// only, by a table: the reader asks it of every byte of the source.
struct SymbolChars {
  bool in[256] = {};
  SymbolChars() {
    for (int c = 'a'; c <= 'z'; ++c) in[c] = true;
    for (int c = 'A'; c <= 'Z'; ++c) in[c] = true;
    for (int c = '0'; c <= '9'; ++c) in[c] = true;
    for (const char* p = "-*?!+<>=/_.:"; *p; ++p) in[static_cast<unsigned char>(*p)] = true;
  }
};
static const SymbolChars kSymbolChars;
static bool isSymbolChar(unsigned char c) { return kSymbolChars.in[c]; }

namespace {
class Reader {
public:
  Reader(int file, const SourceManager& sm, SExprArena& arena, DiagEngine& diags)
      : file_(file), text_(sm.file(file).text), arena_(arena), diags_(diags) {}

  std::vector<const SExpr*> run() {
    std::vector<const SExpr*> top;
    // The elements of the open lists are gathered on one stack (`open`, each
    // list from its `start`) and copied into the list, at its exact size, when
    // it closes: one allocation per list, not one per doubling of its vector.
    struct Open {
      SExpr* list;
      size_t start;
      int32_t maxCol;  // the largest opening column of this list and those enclosing it
    };
    std::vector<Open> stack;
    // The first line (its first element) indented no deeper than a list still
    // open there, and that list: where a lost close most likely belongs.
    struct Suspect {
      Loc line;
      const SExpr* list = nullptr;
    } suspect;
    int32_t lastLine = 0;  // the line of the last element or bracket read
    std::vector<const SExpr*> open;
    auto emit = [&](SExpr* e) {
      if (stack.empty())
        top.push_back(e);
      else
        open.push_back(e);
    };
    auto close = [&]() {
      Open o = stack.back();
      stack.pop_back();
      o.list->kids.assign(open.begin() + static_cast<std::ptrdiff_t>(o.start), open.end());
      open.resize(o.start);
      return o.list;
    };
    while (true) {
      skipSpace();
      if (pos_ >= text_.size()) break;
      if (diags_.tooMany()) throw FatalError{};
      unsigned char c = text_[pos_];
      Loc loc = here();
      if (loc.line != lastLine && c != ')' && c != ']' && !stack.empty() && !suspect.list &&
          stack.back().maxCol >= loc.col) {
        // The outermost open list whose '(' is at this column or right of it.
        auto it = std::partition_point(stack.begin(), stack.end(), [&](const Open& o) { return o.maxCol < loc.col; });
        suspect = {loc, it->list};
      }
      lastLine = loc.line;
      if (c == '(' || c == '[') {
        if (static_cast<int>(stack.size()) >= kMaxNesting) {
          diags_.error(loc, fmt::format("lists nested deeper than {} levels", kMaxNesting));
          throw FatalError{};
        }
        SExpr* l = arena_.make(SExprKind::List, loc);
        l->square = c == '[';
        advance();
        stack.push_back({l, open.size(), std::max(loc.col, stack.empty() ? 0 : stack.back().maxCol)});
        continue;
      }
      if (c == ')' || c == ']') {
        advance();
        if (stack.empty()) {
          diags_.error(loc, fmt::format("unexpected '{}' with no open list", static_cast<char>(c)));
          broken_ = true;
          return top;
        }
        SExpr* l = stack.back().list;
        bool wantSquare = l->square;
        if (wantSquare != (c == ']')) {
          diags_.error(loc,
                       fmt::format("'{}' closes a list opened with '{}'", static_cast<char>(c),
                                   wantSquare ? '[' : '('),
                       {{l->loc, "the list opened here"}});
          broken_ = true;
          return top;
        }
        emit(close());
        if (stack.empty()) suspect = {};  // a top-level form ended: its lines are past
        continue;
      }
      SExpr* atom = readAtom();
      if (atom) emit(atom);
    }
    if (!stack.empty()) {
      unterminated(stack.front().list, stack.back().list, suspect.list, suspect.line);
      broken_ = true;
    }
    return top;
  }

  bool broken() const { return broken_; }

private:
  // The bracket that opens (or closes) the list l.
  static std::string bracketOf(const SExpr* l, bool open) { return l->square ? (open ? "[" : "]") : (open ? "(" : ")"); }
  // The list l for a message, with its head symbol if it has one: "the '(' of 'defgoalr'".
  std::string describe(const SExpr* l) const {
    std::string s = fmt::format("the '{}'", bracketOf(l, true));
    // The list's elements are not gathered yet (it is open): its head is read from the text.
    size_t p = static_cast<size_t>(l->loc.offset) + 1;
    size_t b = p;
    while (p < text_.size() && isSymbolChar(static_cast<unsigned char>(text_[p]))) ++p;
    if (p > b && p - b <= 40) s += fmt::format(" of '{}'", text_.substr(b, p - b));
    return s;
  }
  // The error for the lists left open at the end of the file, `outer` the
  // outermost and `inner` the innermost; `list`, if not null, the list still
  // open at `line` that this line is indented as a sibling of (the banner).
  void unterminated(const SExpr* outer, const SExpr* inner, const SExpr* list, Loc line) {
    if (!list) {
      diags_.error(inner->loc, fmt::format("unterminated list: {} opened here is never closed", describe(inner)),
                   {{here(), "the file ends here"}});
      return;
    }
    std::vector<std::pair<Loc, std::string>> notes;
    if (list != outer) notes.push_back({list->loc, fmt::format("{} opened here", describe(list))});
    notes.push_back({outer->loc, fmt::format("so {} opened here is never closed: the file ends inside it", describe(outer))});
    diags_.error(line,
                 fmt::format("unterminated list: a '{}' is probably missing before this line: it starts no further "
                             "right than {} at {}:{}, which is still open here",
                             bracketOf(list, false), describe(list), list->loc.line, list->loc.col),
                 notes);
  }

  Loc here() const { return Loc{file_, line_, col_, static_cast<int32_t>(pos_)}; }
  void advance() {
    if (text_[pos_] == '\n') {
      ++line_;
      col_ = 1;
    } else {
      ++col_;
    }
    ++pos_;
  }
  void skipSpace() {
    while (pos_ < text_.size()) {
      unsigned char c = text_[pos_];
      if (c == ';') {
        while (pos_ < text_.size() && text_[pos_] != '\n') advance();
      } else if (std::isspace(c)) {
        advance();
      } else {
        break;
      }
    }
  }

  SExpr* readAtom() {
    Loc loc = here();
    unsigned char c = text_[pos_];
    bool bang = false;
    if (c == '!' && pos_ + 1 < text_.size() && text_[pos_ + 1] != '=' &&
        (isSymbolChar(text_[pos_ + 1]) || text_[pos_ + 1] == '"' || text_[pos_ + 1] == '#')) {
      bang = true;
      advance();
      c = text_[pos_];
    }
    SExpr* e = nullptr;
    if (c == '"') {
      e = readString(loc);
    } else if (c == '#') {
      e = readRadix(loc);
    } else if (isSymbolChar(c)) {
      size_t b = pos_;
      while (pos_ < text_.size() && isSymbolChar(text_[pos_])) advance();
      std::string tok = text_.substr(b, pos_ - b);
      bool numeric = std::isdigit(static_cast<unsigned char>(tok[0])) ||
                     ((tok[0] == '-' || tok[0] == '+') && tok.size() > 1 &&
                      std::isdigit(static_cast<unsigned char>(tok[1])));
      if (numeric) {
        auto v = parseDecimal(tok);
        if (!v) {
          bool digits = tok.find_first_not_of("0123456789", tok[0] == '-' || tok[0] == '+' ? 1 : 0) == std::string::npos;
          std::string shown = tok.size() > 40 ? tok.substr(0, 37) + "..." : tok;
          diags_.error(loc, digits ? fmt::format("integer literal '{}' does not fit in 64 bits", shown)
                                   : fmt::format("malformed integer '{}'", shown));
          return makeInt(loc, 0, tok);  // a placeholder: the enclosing form is not reported again
        }
        e = makeInt(loc, *v, tok);
      } else {
        e = arena_.make(SExprKind::Symbol, loc);
        e->text = std::move(tok);
      }
    } else {
      if (c >= 0x20 && c < 0x7f)
        diags_.error(loc, fmt::format("unexpected character '{}'", static_cast<char>(c)));
      else
        diags_.error(loc, fmt::format("unexpected byte 0x{:02x}", c));
      advance();
      // Skip the rest of a run of garbage bytes: one error is enough.
      while (pos_ < text_.size() && !std::isspace(static_cast<unsigned char>(text_[pos_])) &&
             !isSymbolChar(text_[pos_]) && (text_[pos_] == 0 || !std::strchr("()[]\";", text_[pos_])))
        advance();
      return nullptr;
    }
    if (e) e->bang = bang;
    return e;
  }

  SExpr* makeInt(Loc loc, i128 v, const std::string& tok) {
    // Literals must fit a 64-bit type, signed or unsigned.
    if (v < -pow2(63) || v > pow2(64) - 1) {
      diags_.error(loc, fmt::format("integer literal '{}' does not fit in 64 bits", tok));
      v = 0;
    }
    SExpr* e = arena_.make(SExprKind::Int, loc);
    e->ival = v;
    return e;
  }

  SExpr* readRadix(Loc loc) {
    advance();  // '#'
    if (pos_ >= text_.size()) {
      diags_.error(loc, "'#' must be followed by x or b and digits");
      return nullptr;
    }
    char r = text_[pos_];
    int base = (r == 'x' || r == 'X') ? 16 : (r == 'b' || r == 'B') ? 2 : 0;
    size_t b = pos_;
    while (pos_ < text_.size() && isSymbolChar(text_[pos_])) advance();
    std::string tok = "#" + text_.substr(b, pos_ - b);
    if (base == 0 || tok.size() < 3) {
      diags_.error(loc, fmt::format("malformed integer '{}': expected #x or #b and digits", tok));
      return makeInt(loc, 0, tok);
    }
    i128 v = 0;
    for (size_t i = 2; i < tok.size(); ++i) {
      int d = std::isdigit(static_cast<unsigned char>(tok[i])) ? tok[i] - '0'
              : std::isxdigit(static_cast<unsigned char>(tok[i]))
                  ? std::tolower(static_cast<unsigned char>(tok[i])) - 'a' + 10
                  : 99;
      if (d >= base) {
        diags_.error(loc, fmt::format("malformed integer '{}'", tok));
        return makeInt(loc, 0, tok);
      }
      v = v * base + d;
      if (v > pow2(100)) {
        diags_.error(loc, fmt::format("integer literal '{}' does not fit in 64 bits", tok));
        return makeInt(loc, 0, tok);
      }
    }
    return makeInt(loc, v, tok);
  }

  SExpr* readString(Loc loc) {
    advance();  // opening quote
    std::string s;
    while (true) {
      if (pos_ >= text_.size()) {
        diags_.error(loc, "unterminated string");
        throw FatalError{};  // everything after the quote was swallowed: nothing more to say
      }
      char c = text_[pos_];
      if (c == '"') {
        advance();
        break;
      }
      if (c == '\\') {
        Loc el = here();
        advance();
        if (pos_ >= text_.size()) continue;
        char n = text_[pos_];
        if (n != '"' && n != '\\') diags_.error(el, fmt::format("unknown escape '\\{}' in string", n));
        s += n;
        advance();
        continue;
      }
      s += c;
      advance();
    }
    SExpr* e = arena_.make(SExprKind::String, loc);
    e->text = std::move(s);
    return e;
  }

  int file_;
  const std::string& text_;
  SExprArena& arena_;
  DiagEngine& diags_;
  size_t pos_ = 0;
  bool broken_ = false;  // a bracket error ended the reading
  int32_t line_ = 1;
  int32_t col_ = 1;
};
}  // namespace

std::vector<const SExpr*> readForms(int fileIndex, const SourceManager& sm, SExprArena& arena, DiagEngine& diags,
                                    bool* broken) {
  Reader r(fileIndex, sm, arena, diags);
  std::vector<const SExpr*> forms = r.run();
  if (broken) *broken = r.broken();
  return forms;
}

}  // namespace gapps
