// Verilog names for a program's ports and for the compiler's own wires (see
// verilog_names.h).
//
// Symbol characters (LANGUAGE.md allows `- * ? ! + < > = / _ .` and the reader
// `:`): `-` and `.` become `_`; the others become `_` and a mnemonic, with a
// further `_` when a letter or digit follows, so the result stays readable:
//     ?  _p (a Lisp predicate)   !  _bang    *  _star    +  _plus
//     <  _lt    >  _gt    =  _eq    /  _slash    :  _colon
//
// A user's name is never refused because of Verilog or of the compiler
// (LANGUAGE.md, "The circuit"): a Verilog-2005 or SystemVerilog keyword, or one of
// the circuit's own ports clk, rst and error, gets a trailing `_` (`dist` ->
// `dist_`, `error` -> `error_`), and a name that cannot start a Verilog
// identifier (a digit) gets a leading `_`; each such rename is a note. Only two
// source names that still become one Verilog name (`a-b` and `a_b`) are an error,
// at the second declaration, with a suggestion.
//
// The compiler's own wires give way to the user's names instead. Each class has
// a prefix (or, for the condition wires, a suffix) that gets one more `_` until
// no port of the program has that class's form:
//     <expr><N>, <expr><N>_<field>   expression wires ("t": t12, t12_speech)
//     <pair><k>_<goal>_...           pair k's wires ("p": p0_top_cond)
//     ..._<cond>                     a pair's condition ("cond"; a field may be `cond`)
//     <sel>...                       the selector's wires ("sel_": sel_any)
//     <core>, <core>_...             the core instance and its outputs in the top ("core")
//     <unused>                       the sink of bits no output depends on ("unused_bits")
// so a program whose names do not have these forms gets exactly the names it
// always had, and one that has an input `t0` gets expression wires t_0, t_1, ...
#include "verilog/verilog_names.h"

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

// id is <prefix><digits>, or <prefix><digits>_... when `thenUnderscore`
// (with `orEnd`: <prefix><digits> alone too).
bool numbered(const std::string& id, const std::string& prefix, bool thenUnderscore, bool orEnd) {
  if (id.rfind(prefix, 0) != 0) return false;
  size_t i = prefix.size(), from = i;
  while (i < id.size() && std::isdigit(static_cast<unsigned char>(id[i]))) ++i;
  if (i == from) return false;
  if (i == id.size()) return orEnd;
  return thenUnderscore && id[i] == '_';
}

bool startsWith(const std::string& s, const std::string& p) { return s.rfind(p, 0) == 0; }

bool legalStart(const std::string& id) {
  return !id.empty() && (std::isalpha(static_cast<unsigned char>(id[0])) || id[0] == '_');
}

// The module's own ports, which keep their names: a source name equal to one of
// them is renamed like a keyword.
bool isFixedPort(const std::string& id) { return id == "clk" || id == "rst" || id == "error"; }

// The prefix (or suffix) of one class of the compiler's names, lengthened by `_`
// until no user name has the class's form. O(ports x tries); a try is needed only
// per user name of that form, so in practice O(ports).
template <class Has>
std::string giveWay(std::string base, const std::vector<std::string>& users, Has has) {
  for (;;) {
    bool clash = false;
    for (const std::string& u : users)
      if (has(u, base)) {
        clash = true;
        break;
      }
    if (!clash) return base;
    base += '_';
  }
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

VerilogNames assignVerilogNames(const Program& p, const SourceManager& sm, std::vector<Diagnostic>* errors) {
  const Module& m = *p.module;
  VerilogNames names;
  std::unordered_map<std::string, std::pair<std::string, Loc>> taken;  // Verilog name -> (source name, loc)

  // The Verilog name of a source name, and why it differs from the plain
  // legalization ("" when it does not).
  auto spell = [](const std::string& src, std::string* why) {
    std::string id = legalizeIdentifier(src);
    if (!legalStart(id)) {
      *why = fmt::format("'{}' cannot start a Verilog name", id);
      id = "_" + id;
    }
    for (;;) {
      if (const char* std = keywordStandard(id)) {
        if (why->empty()) *why = fmt::format("'{}' is a {} keyword", id, std);
      } else if (isFixedPort(id)) {
        if (why->empty()) *why = fmt::format("'{}' is one of the module's own ports", id);
      } else {
        return id;
      }
      id += '_';
    }
  };
  // A source name that would work, for the message: the name with a suffix, then numbered.
  auto suggest = [&](const std::string& src, const char* tag) {
    std::vector<std::string> cands = {src + "-" + tag};
    for (int k = 2; k < 100; ++k) cands.push_back(fmt::format("{}-{}{}", src, tag, k));
    for (const std::string& c : cands) {
      std::string why;
      if (!taken.count(spell(c, &why))) return c;
    }
    return cands[0];
  };

  auto port = [&](const std::string& src, const Loc& loc, const char* what, const char* tag) {
    std::string why;
    std::string id = spell(src, &why);
    if (auto it = taken.find(id); it != taken.end()) {
      errors->push_back({Severity::Error, loc,
                         fmt::format("{} '{}' has the Verilog name '{}', already taken by '{}'; rename it, e.g. '{}'",
                                     what, src, id, it->second.first, suggest(src, tag)),
                         {{it->second.second, fmt::format("'{}' declared here", it->second.first)}}});
    } else {
      taken.emplace(id, std::make_pair(src, loc));
      if (!why.empty())
        names.renamed.push_back({Severity::Note, loc,
                                 fmt::format("{} '{}' is port '{}' in the Verilog: {}", what, src, id, why), {}});
    }
    return id;
  };

  for (const InputDecl& in : m.inputs) names.inputs.push_back(port(in.name, in.loc, "input", "in"));
  for (const FieldDecl& f : m.fields) names.fields.push_back(port(f.name, f.loc, "field", "out"));

  // The compiler's own names give way to the user's (the header comment above).
  std::vector<std::string> users = names.inputs;
  users.insert(users.end(), names.fields.begin(), names.fields.end());
  names.expr = giveWay("t", users, [](const std::string& u, const std::string& b) {
    return numbered(u, b, true, true);
  });
  names.pair = giveWay("p", users, [](const std::string& u, const std::string& b) {
    return numbered(u, b, true, false);
  });
  names.cond = giveWay("cond", names.fields, [](const std::string& u, const std::string& b) { return u == b; });
  names.sel = giveWay("sel_", users, [](const std::string& u, const std::string& b) { return startsWith(u, b); });
  names.coreInst = giveWay("core", users, [](const std::string& u, const std::string& b) {
    return u == b || startsWith(u, b + "_");
  });
  names.unused = giveWay("unused_bits", users, [](const std::string& u, const std::string& b) { return u == b; });
  names.pairs.reserve(p.pairs.size());
  for (size_t k = 0; k < p.pairs.size(); ++k)
    names.pairs.push_back(fmt::format("{}{}_{}", names.pair, k, pairGoalStem(p.pairs[k].origin.head)));

  // The module name lives in Verilog's definitions name space: only a keyword or
  // an illegal start matters, and it is renamed the same way. A name taken from
  // the file's stem has no declaration; the note then points at the start of the
  // main file.
  std::string why;
  names.module = legalizeIdentifier(m.name);
  if (!legalStart(names.module)) {
    why = fmt::format("'{}' cannot start a Verilog name", names.module);
    names.module = "_" + names.module;
  }
  while (const char* std = keywordStandard(names.module)) {
    if (why.empty()) why = fmt::format("'{}' is a {} keyword", names.module, std);
    names.module += '_';
  }
  names.core = names.module + "_core";
  if (!why.empty()) {
    Loc loc = m.nameLoc;
    if (!loc.valid())
      for (int i = 0; i < sm.count(); ++i)
        if (sm.file(i).path == m.mainFile) {
          loc = Loc{i, 1, 1, 0};
          break;
        }
    names.renamed.push_back({Severity::Note, loc,
                             fmt::format("module '{}'{} is module '{}' in the Verilog: {}", m.name,
                                         m.nameLoc.valid() ? "" : " (named after the file)", names.module, why),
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

std::string commentSafe(const std::string& s) {
  std::string out;
  for (char c : s) {
    unsigned char u = static_cast<unsigned char>(c);
    out += (u < 0x20 || u == 0x7f) ? ' ' : c;
  }
  return out;
}

}  // namespace gapps
