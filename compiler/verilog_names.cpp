// Verilog names for a program's ports: legalization, keywords, reserved names,
// collisions (see verilog_names.h).
//
// Symbol characters (LANGUAGE.md allows `- * ? ! + < > = / _ .` and the reader
// `:`): `-` and `.` become `_`; the others become `_` and a mnemonic, with a
// further `_` when a letter or digit follows, so the result stays readable:
//     ?  _p (a Lisp predicate)   !  _bang    *  _star    +  _plus
//     <  _lt    >  _gt    =  _eq    /  _slash    :  _colon
// Several symbols can map to one name (`a-b` and `a_b`): that is an error at the
// second declaration, as is a keyword or a reserved name.
//
// Reserved names are the ones the backend generates beside the user's ports, in
// both modules (verilog.cpp); a user name may not take them even where this
// program would not generate that exact wire, so that renaming or adding a pair
// never turns a valid program into an invalid one:
//     clk rst error            ports of the circuit
//     t<N>, t<N>_...           one wire per expression node (N: the node id that
//                              `gapps reduce` prints as tN), per-field encodings
//     p<N>_...                 pair N's condition and action wires,
//                              p<N>_<goal>_cond and p<N>_<goal>_<field>
//     sel_...                  the selector's wires
//     core, core_...           the core instance and its outputs in the top module
//     unused_bits              the sink of bits no output depends on
// and a field may not be named `cond` (p<N>_<goal>_cond is pair N's condition).
#include "verilog_names.h"

#include <fmt/format.h>

#include <cctype>
#include <unordered_map>
#include <unordered_set>

namespace gapps {

namespace {

// IEEE 1364-2005 Annex B.
const char* const kVerilog2005[] = {
    "always", "and", "assign", "automatic", "begin", "buf", "bufif0", "bufif1", "case", "casex", "casez", "cell",
    "cmos", "config", "deassign", "default", "defparam", "design", "disable", "edge", "else", "end", "endcase",
    "endconfig", "endfunction", "endgenerate", "endmodule", "endprimitive", "endspecify", "endtable", "endtask",
    "event", "for", "force", "forever", "fork", "function", "generate", "genvar", "highz0", "highz1", "if",
    "ifnone", "incdir", "include", "initial", "inout", "input", "instance", "integer", "join", "large",
    "liblist", "library", "localparam", "macromodule", "medium", "module", "nand", "negedge", "nmos", "nor",
    "noshowcancelled", "not", "notif0", "notif1", "or", "output", "parameter", "pmos", "posedge", "primitive",
    "pull0", "pull1", "pulldown", "pullup", "pulsestyle_onevent", "pulsestyle_ondetect", "rcmos", "real",
    "realtime", "reg", "release", "repeat", "rnmos", "rpmos", "rtran", "rtranif0", "rtranif1", "scalared",
    "showcancelled", "signed", "small", "specify", "specparam", "strong0", "strong1", "supply0", "supply1",
    "table", "task", "time", "tran", "tranif0", "tranif1", "tri", "tri0", "tri1", "triand", "trior", "trireg",
    "unsigned", "use", "uwire", "vectored", "wait", "wand", "weak0", "weak1", "while", "wire", "wor", "xnor",
    "xor"};

// IEEE 1800-2017 Annex B, the keywords it adds to 1364-2005.
const char* const kSystemVerilog[] = {
    "accept_on", "alias", "always_comb", "always_ff", "always_latch", "assert", "assume", "before", "bind",
    "bins", "binsof", "bit", "break", "byte", "chandle", "checker", "class", "clocking", "const", "constraint",
    "context", "continue", "cover", "covergroup", "coverpoint", "cross", "dist", "do", "endchecker", "endclass",
    "endclocking", "endgroup", "endinterface", "endpackage", "endprogram", "endproperty", "endsequence", "enum",
    "eventually", "expect", "export", "extends", "extern", "final", "first_match", "foreach", "forkjoin",
    "global", "iff", "ignore_bins", "illegal_bins", "implements", "implies", "import", "inside", "int",
    "interconnect", "interface", "intersect", "join_any", "join_none", "let", "local", "logic", "longint",
    "matches", "modport", "nettype", "new", "nexttime", "null", "package", "packed", "priority", "program",
    "property", "protected", "pure", "rand", "randc", "randcase", "randsequence", "ref", "reject_on",
    "restrict", "return", "s_always", "s_eventually", "s_nexttime", "s_until", "s_until_with", "sequence",
    "shortint", "shortreal", "soft", "solve", "static", "string", "strong", "struct", "super",
    "sync_accept_on", "sync_reject_on", "tagged", "this", "throughout", "timeprecision", "timeunit", "type",
    "typedef", "union", "unique", "unique0", "until", "until_with", "untyped", "var", "virtual", "void",
    "wait_order", "weak", "wildcard", "with", "within"};

const char* mnemonic(char c) {
  switch (c) {
    case '?': return "p";
    case '!': return "bang";
    case '*': return "star";
    case '+': return "plus";
    case '<': return "lt";
    case '>': return "gt";
    case '=': return "eq";
    case '/': return "slash";
    case ':': return "colon";
    default: return nullptr;
  }
}

bool digitsThen(const std::string& id, size_t from, bool needUnderscore) {
  size_t i = from;
  while (i < id.size() && std::isdigit(static_cast<unsigned char>(id[i]))) ++i;
  if (i == from) return false;
  if (i == id.size()) return !needUnderscore;
  return id[i] == '_';
}

bool startsWith(const std::string& s, const char* p) { return s.rfind(p, 0) == 0; }

// Why `id` cannot be a Verilog port name at all, or "".
std::string problem(const std::string& id, bool isField) {
  if (id.empty() || !(std::isalpha(static_cast<unsigned char>(id[0])) || id[0] == '_'))
    return fmt::format("'{}' is not a legal Verilog name: it must start with a letter or '_'", id);
  if (const char* std = keywordStandard(id)) return fmt::format("'{}' is a {} keyword", id, std);
  if (const char* why = reservedFor(id, isField))
    return fmt::format("'{}' is reserved for {}", id, why);
  return "";
}

}  // namespace

std::string legalizeIdentifier(const std::string& symbol) {
  std::string out;
  for (size_t i = 0; i < symbol.size(); ++i) {
    char c = symbol[i];
    if (std::isalnum(static_cast<unsigned char>(c)) || c == '_') {
      out += c;
    } else if (c == '-' || c == '.') {
      out += '_';
    } else if (const char* m = mnemonic(c)) {
      out += '_';
      out += m;
      if (i + 1 < symbol.size() && std::isalnum(static_cast<unsigned char>(symbol[i + 1]))) out += '_';
    } else {
      // Not a symbol character the reader accepts; spell its code so that the
      // result is still an identifier and the error message can show it.
      out += fmt::format("_x{:02x}", static_cast<unsigned char>(c));
    }
  }
  return out;
}

const char* keywordStandard(const std::string& id) {
  static const std::unordered_map<std::string, const char*> table = [] {
    std::unordered_map<std::string, const char*> t;
    for (const char* k : kVerilog2005) t.emplace(k, "Verilog-2005");
    for (const char* k : kSystemVerilog) t.emplace(k, "SystemVerilog");
    return t;
  }();
  auto it = table.find(id);
  return it == table.end() ? nullptr : it->second;
}

const char* reservedFor(const std::string& id, bool isField) {
  if (id == "clk") return "the clock port";
  if (id == "rst") return "the reset port";
  if (id == "error") return "the port that says no pair applies";
  if (id == "core" || startsWith(id, "core_")) return "the core instance and its outputs in the top module";
  if (id == "unused_bits") return "the sink of bits no output depends on";
  if (startsWith(id, "sel_")) return "the selector's wires";
  if (id.size() > 1 && id[0] == 't' && digitsThen(id, 1, false)) return "the expression wires t<N>";
  if (id.size() > 1 && id[0] == 't' && digitsThen(id, 1, true)) return "the expression wires t<N>_<field>";
  if (id.size() > 1 && id[0] == 'p' && digitsThen(id, 1, true)) return "the pair wires p<N>_...";
  if (isField && id == "cond") return "the pair condition wires p<N>_<goal>_cond";
  return nullptr;
}

VerilogNames assignVerilogNames(const Program& p, const SourceManager& sm, std::vector<Diagnostic>* errors) {
  const Module& m = *p.module;
  VerilogNames names;
  std::unordered_map<std::string, std::pair<std::string, Loc>> taken;  // Verilog name -> (source name, loc)

  auto usable = [&](const std::string& id, bool isField) {
    return problem(id, isField).empty() && !taken.count(id);
  };
  // A source name that would work, for the message: the name with a suffix
  // (or, where a reserved prefix is the trouble, a prefix), then numbered.
  auto suggest = [&](const std::string& src, const char* tag, bool isField) {
    std::vector<std::string> cands = {src + "-" + tag, std::string(tag) + "-" + src};
    for (int k = 2; k < 100; ++k) cands.push_back(fmt::format("{}-{}{}", src, tag, k));
    for (const std::string& c : cands)
      if (usable(legalizeIdentifier(c), isField)) return c;
    return cands[0];
  };

  auto port = [&](const std::string& src, const Loc& loc, const char* what, const char* tag, bool isField) {
    std::string id = legalizeIdentifier(src);
    std::string why = problem(id, isField);
    std::string as = id == src ? "" : fmt::format(" (its Verilog name is '{}')", id);
    if (!why.empty()) {
      errors->push_back({Severity::Error, loc,
                         fmt::format("{} '{}' cannot be a Verilog port{}: {}; rename it, e.g. '{}'", what, src, as,
                                     why, suggest(src, tag, isField)),
                         {}});
    } else if (auto it = taken.find(id); it != taken.end()) {
      errors->push_back({Severity::Error, loc,
                         fmt::format("{} '{}' has the Verilog name '{}', already taken by '{}'; rename it, e.g. '{}'",
                                     what, src, id, it->second.first, suggest(src, tag, isField)),
                         {{it->second.second, fmt::format("'{}' declared here", it->second.first)}}});
    } else {
      taken.emplace(id, std::make_pair(src, loc));
    }
    return id;
  };

  for (const InputDecl& in : m.inputs) names.inputs.push_back(port(in.name, in.loc, "input", "in", false));
  for (const FieldDecl& f : m.fields) names.fields.push_back(port(f.name, f.loc, "field", "out", true));
  names.pairs.reserve(p.pairs.size());
  for (size_t k = 0; k < p.pairs.size(); ++k) names.pairs.push_back(pairWireStem(k, p.pairs[k].origin.head));

  // The module name lives in Verilog's definitions name space: only a keyword or
  // an illegal start is a problem. A name taken from the file's stem has no
  // declaration; the error then points at the start of the main file.
  names.module = legalizeIdentifier(m.name);
  names.core = names.module + "_core";
  Loc loc = m.nameLoc;
  if (!loc.valid())
    for (int i = 0; i < sm.count(); ++i)
      if (sm.file(i).path == m.mainFile) {
        loc = Loc{i, 1, 1, 0};
        break;
      }
  std::string why;
  const std::string& id = names.module;
  if (id.empty() || !(std::isalpha(static_cast<unsigned char>(id[0])) || id[0] == '_'))
    why = fmt::format("'{}' is not a legal Verilog name: it must start with a letter or '_'", id);
  else if (const char* std = keywordStandard(id))
    why = fmt::format("'{}' is a {} keyword", id, std);
  if (!why.empty()) {
    std::string from = m.nameLoc.valid() ? "" : " (taken from the file name)";
    std::string fix = m.name + "-ctl";
    if (!(std::isalpha(static_cast<unsigned char>(fix[0])) || fix[0] == '_')) fix = "m-" + m.name;
    errors->push_back({Severity::Error, loc,
                       fmt::format("module name '{}'{} cannot be a Verilog module name: {}; name it with "
                                   "(module {})",
                                   m.name, from, why, fix),
                       {}});
  }
  return names;
}

// Cost: O(length of the head).
std::string pairGoalStem(const std::string& head) {
  constexpr size_t kMaxStem = 40;
  std::string stem = legalizeIdentifier(head);
  // legalizeIdentifier leaves letters, digits and '_': only the start needs a letter.
  if (stem.empty() || !std::isalpha(static_cast<unsigned char>(stem[0]))) stem = "g" + stem;
  if (stem.size() > kMaxStem) stem.resize(kMaxStem);
  while (stem.size() > 1 && stem.back() == '_') stem.pop_back();
  return stem;
}

std::string pairWireStem(size_t k, const std::string& head) {
  return fmt::format("p{}_{}", k, pairGoalStem(head));
}

std::string commentSafe(const std::string& s) {
  std::string out;
  for (char c : s) {
    unsigned char u = static_cast<unsigned char>(c);
    out += (u < 0x20 || u == 0x7f) ? ' ' : c;
  }
  return out;
}

}  // namespace gapps
