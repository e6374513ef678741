// Board pin files and the port-to-pin mapping: see board.h.
#include "eda/board.h"

#include <fmt/format.h>

#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "eda/eda.h"

namespace gapps {

namespace {

std::string trim(const std::string& s) {
  size_t b = s.find_first_not_of(" \t\r"), e = s.find_last_not_of(" \t\r");
  return b == std::string::npos ? "" : s.substr(b, e - b + 1);
}

// "gpio[12]" -> 12; -1 for any other name.
long gpioIndex(const std::string& name) {
  if (name.rfind("gpio[", 0) != 0 || name.back() != ']') return -1;
  std::string digits = name.substr(5, name.size() - 6);
  if (digits.empty() || digits.size() > 6 || digits.find_first_not_of("0123456789") != std::string::npos) return -1;
  return std::stol(digits);
}

}  // namespace

std::string loadBoard(const std::string& path, Board& out) {
  bool ok = false;
  std::string text = eda::readFile(path, &ok);
  if (!ok) return fmt::format("{}: error: cannot read the board file", path);
  out = Board{};
  out.file = path;
  out.name = std::filesystem::path(path).filename().string();
  std::map<long, BoardPin> gpio;
  std::map<std::string, int> pinLine;  // pin -> line that used it
  std::set<std::string> names;
  std::istringstream in(text);
  std::string raw;
  int line = 0;
  while (std::getline(in, raw)) {
    ++line;
    std::string code = raw, note;
    size_t hash = raw.find('#');
    if (hash != std::string::npos) {
      code = raw.substr(0, hash);
      note = trim(raw.substr(hash + 1));
    }
    code = trim(code);
    if (code.empty()) {
      // header comments
      for (const char* key : {"gapps board:", "gapps device:", "gapps package:"}) {
        if (note.rfind(key, 0) == 0) {
          std::string v = trim(note.substr(std::string(key).size()));
          if (key[6] == 'b') out.name = v;
          if (key[6] == 'd') out.device = v;
          if (key[6] == 'p') out.package = v;
        }
      }
      continue;
    }
    std::istringstream ls(code);
    std::vector<std::string> tok;
    for (std::string t; ls >> t;) tok.push_back(t);
    if (tok[0] == "set_frequency") continue;  // a timing hint for nextpnr, not a pin
    if (tok[0] != "set_io")
      return fmt::format("{}:{}: error: expected 'set_io NAME PIN', found '{}'", path, line, tok[0]);
    size_t i = 1;
    while (i < tok.size() && tok[i][0] == '-') {
      // -nowarn takes no value; -pullup, -pullup_resistor and -io_std take one
      i += tok[i] == "-nowarn" ? 1 : 2;
    }
    if (i + 2 != tok.size()) return fmt::format("{}:{}: error: expected 'set_io NAME PIN'", path, line);
    BoardPin bp{tok[i], tok[i + 1], note};
    auto [it, fresh] = pinLine.emplace(bp.pin, line);
    if (!fresh)
      return fmt::format("{}:{}: error: pin '{}' is already assigned on line {}", path, line, bp.pin, it->second);
    if (!names.insert(bp.name).second)
      return fmt::format("{}:{}: error: '{}' is assigned twice", path, line, bp.name);
    long k = gpioIndex(bp.name);
    if (k >= 0)
      gpio[k] = bp;
    else
      out.fixed.push_back(bp);
  }
  long expect = 0;
  for (auto& [k, bp] : gpio) {
    if (k != expect) return fmt::format("{}: error: the free pins skip gpio[{}]", path, expect);
    out.free.push_back(bp);
    ++expect;
  }
  return "";
}

std::string mapPorts(const Board& b, const std::string& module, const std::vector<HdlPort>& ports, std::string* pcf) {
  std::map<std::string, const BoardPin*> fixed;
  for (const BoardPin& p : b.fixed) fixed[p.name] = &p;
  // First pass: count the bits that need a free pin, so that the error can
  // give the whole shortfall rather than stop at the first bit that misses.
  auto bitName = [](const HdlPort& p, int k) { return p.width == 1 ? p.name : fmt::format("{}[{}]", p.name, k); };
  size_t needFree = 0, total = 0;
  for (const HdlPort& p : ports)
    for (int k = 0; k < p.width; ++k, ++total)
      if (!fixed.count(bitName(p, k))) ++needFree;
  if (needFree > b.free.size()) {
    return fmt::format(
        "module '{}' has {} port bits, {} of them to place on free pins, but board '{}' ({}) has {} free pins: "
        "{} too many (reduce the input or field widths, or use a board with more pins)",
        module, total, needFree, b.name, b.file, b.free.size(), needFree - b.free.size());
  }
  std::string text = fmt::format("# Pins of module '{}' on {} (from {}), written by gapps synth.\n", module, b.name,
                                 b.file);
  size_t next = 0;
  for (const HdlPort& p : ports) {
    for (int k = 0; k < p.width; ++k) {
      std::string n = bitName(p, k);
      auto it = fixed.find(n);
      const BoardPin& bp = it != fixed.end() ? *it->second : b.free[next++];
      std::string where = bp.name == n ? bp.note : bp.name + (bp.note.empty() ? "" : " " + bp.note);
      text += fmt::format("set_io {} {}{}\n", n, bp.pin, where.empty() ? "" : "  # " + where);
    }
  }
  *pcf = text;
  return "";
}

}  // namespace gapps
