// The synthesis report in its three forms (see synth.h): text for the terminal,
// JSON for tools, Markdown for bench/results; the same rows in each.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>
#include <nlohmann/json.hpp>

#include "eda/synth.h"

namespace gapps::synth {

using nlohmann::json;

namespace {

const char* targetName(Target t) { return t == Target::Generic ? "generic" : "ice40"; }

std::string num(double v) {
  if (std::floor(v) == v && std::fabs(v) < 1e15) return fmt::format("{}", static_cast<long long>(v));
  return fmt::format("{:.1f}", v);
}

// A row of the side-by-side table: a label and one value per selector
// (nullopt: not measured).
struct Row {
  std::string label;
  std::vector<std::optional<double>> values;
  bool section = false;  // a heading line, no values
  std::string key;       // the JSON name of its ratio, e.g. "generic.depth"
};

std::vector<Row> buildRows(const Report& r) {
  std::vector<Row> rows;
  auto add = [&](std::string key, std::string label, auto get) {
    Row row{std::move(label), {}, false, std::move(key)};
    for (const SelectorResult& s : r.selectors) row.values.push_back(get(s));
    rows.push_back(row);
  };
  auto heading = [&](std::string label) { rows.push_back(Row{std::move(label), {}, true, ""}); };
  std::set<std::string> types;
  const std::string& M = r.module;
  if (r.options.target == Target::Generic) {
    for (const auto& s : r.selectors)
      if (s.generic)
        for (const auto& [t, c] : s.generic->cells.byType) types.insert(t);
    heading(fmt::format("generic: synth -flatten -top {}_core", M));
    add("generic.cells", "cells", [](const SelectorResult& s) -> std::optional<double> {
      return s.generic ? std::optional<double>(s.generic->cells.total) : std::nullopt;
    });
    for (const auto& t : types)
      add("generic.cellsByType." + t, "  " + t, [t](const SelectorResult& s) -> std::optional<double> {
        return s.generic ? std::optional<double>(s.generic->cells.count(t)) : std::nullopt;
      });
    add("generic.depth", "depth (ltp -noff)", [](const SelectorResult& s) -> std::optional<double> {
      return s.generic ? std::optional<double>(s.generic->depth) : std::nullopt;
    });
    return rows;
  }
  for (const auto& s : r.selectors)
    if (s.ice40)
      for (const auto& [t, c] : s.ice40->core.byType) types.insert(t);
  auto ice = [](auto f) {
    return [f](const SelectorResult& s) -> std::optional<double> {
      return s.ice40 ? std::optional<double>(f(*s.ice40)) : std::nullopt;
    };
  };
  heading(fmt::format("ice40 core: synth_ice40 -top {}_core", M));
  add("ice40.core.cells", "cells", ice([](const Ice40Result& x) { return x.core.total; }));
  for (const auto& t : types)
    add("ice40.core.cellsByType." + t, "  " + t, ice([t](const Ice40Result& x) { return x.core.count(t); }));
  add("ice40.core.lutDepth", "LUT depth (SB_LUT4 on the longest path)", ice([](const Ice40Result& x) { return x.lutDepth; }));
  add("ice40.core.levels", "logic levels (ltp -noff, all cells)", ice([](const Ice40Result& x) { return x.levels; }));
  bool pnr = false;
  std::string wrapper, top = M;
  for (const auto& s : r.selectors)
    if (s.ice40 && s.ice40->pnr) {
      pnr = true;
      wrapper = s.ice40->wrapper;
      if (!s.ice40->top.empty()) top = s.ice40->top;
    }
  if (!pnr) return rows;
  heading(fmt::format("ice40 module {0} in its {1} wrapper: synth_ice40 -top {0}_pnr", top, wrapper));
  add("ice40.module.cells", "cells", ice([](const Ice40Result& x) { return x.module.total; }));
  add("ice40.module.lut4", "  SB_LUT4", ice([](const Ice40Result& x) { return x.module.count("SB_LUT4"); }));
  add("ice40.module.carry", "  SB_CARRY", ice([](const Ice40Result& x) { return x.module.count("SB_CARRY"); }));
  add("ice40.module.dff", "  flip-flops (SB_DFF*)", ice([](const Ice40Result& x) { return x.module.countPrefix("SB_DFF"); }));
  heading(fmt::format("place and route: nextpnr-ice40 --{} --package {} --freq {:g}", r.options.device,
                      r.options.package, r.options.freqMHz));
  for (size_t i = 0; i < r.options.seeds.size(); ++i)
    add(fmt::format("ice40.fmaxMHz.seed{}", r.options.seeds[i]), fmt::format("Fmax, seed {} (MHz)", r.options.seeds[i]),
        ice([i](const Ice40Result& x) { return i < x.seeds.size() ? x.seeds[i].fmaxMHz : 0.0; }));
  add("ice40.fmaxMHz",
      r.options.seeds.size() == 1 ? std::string("Fmax (MHz)")
                                  : fmt::format("Fmax, median of {} seeds (MHz)", r.options.seeds.size()),
      ice([](const Ice40Result& x) { return x.fmaxMHz; }));
  return rows;
}

bool hasRatio(const Report& r) {
  return r.selectors.size() == 2 && r.selectors[0].selector == "linear" && r.selectors[1].selector == "log";
}

std::string ratio(const std::optional<double>& lin, const std::optional<double>& log) {
  if (!lin || !log || *lin == 0) return "-";
  return fmt::format("{:.2f}", *log / *lin);
}

std::string indent(const std::string& text, const std::string& pad) {
  std::string out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out += pad + line + "\n";
  return out;
}

// " after -O, of 22" after the pair count of an optimised report: "9 pairs after -O, of 22".
std::string optimizedNote(const Report& r) {
  return r.optimized ? fmt::format(" after -O, of {}", r.pairsBeforeOptimize) : "";
}

}  // namespace

std::string formatText(const Report& r) {
  std::string out = fmt::format("gapps synth: {} (module {}, {} pair{}{}), target {}\n\n", r.source, r.module, r.pairs,
                                r.pairs == 1 ? "" : "s", optimizedNote(r), targetName(r.options.target));
  if (!r.command.empty()) out += "command: " + r.command + "\n\n";
  std::vector<Row> rows = buildRows(r);
  size_t w = 8;
  for (const Row& row : rows)
    if (!row.section) w = std::max(w, row.label.size() + 2);
  bool ratioCol = hasRatio(r);
  std::string head = fmt::format("{:<{}}", "", w);
  for (const auto& s : r.selectors) head += fmt::format("  {:>9}", s.selector);
  if (ratioCol) head += fmt::format("  {:>10}", "log/linear");
  out += head + "\n";
  for (const Row& row : rows) {
    if (row.section) {
      out += row.label + "\n";
      continue;
    }
    std::string line = fmt::format("  {:<{}}", row.label, w - 2);
    for (const auto& v : row.values) line += fmt::format("  {:>9}", v ? num(*v) : "-");
    if (ratioCol) line += fmt::format("  {:>10}", ratio(row.values[0], row.values[1]));
    out += line + "\n";
  }
  for (const auto& s : r.selectors) {
    const PathEnds* p = s.generic ? &s.generic->path : s.ice40 ? &s.ice40->path : nullptr;
    if (p && !p->from.empty()) out += fmt::format("longest path ({}): {} -> {}\n", s.selector, p->from, p->to);
  }
  for (const auto& s : r.selectors)
    if (s.ice40 && !s.ice40->bitstream.empty())
      out += fmt::format("bitstream ({}): {}/{} (pins: {}/{})\n", s.selector, s.dir, s.ice40->bitstream, s.dir,
                         s.ice40->pcf);
  out += "\ntools\n";
  for (const auto& [tool, v] : r.tools) out += fmt::format("  {}: {}\n", tool, v);
  out += "commands, run in each selector's directory\n";
  for (const auto& c : r.commands) out += "  " + c + "\n";
  for (const auto& [name, text] : r.scripts) out += "script " + name + "\n" + indent(text, "  ");
  if (r.workDirKept) {
    out += "work directory (Verilog, scripts, logs): " + r.workDir + "\n";
    for (const auto& s : r.selectors) out += fmt::format("  {}: {}\n", s.selector, s.dir);
  } else {
    out += "logs: removed with the temporary work directory (give -o DIR to keep them)\n";
  }
  return out;
}

json toJson(const Report& r) {
  json j;
  j["source"] = r.source;
  j["module"] = r.module;
  j["pairs"] = r.pairs;
  j["optimized"] = r.optimized;
  j["command"] = r.command;
  if (r.optimized) j["pairsBeforeOptimize"] = r.pairsBeforeOptimize;
  j["target"] = targetName(r.options.target);
  j["tools"] = r.tools;
  j["scripts"] = r.scripts;
  j["commands"] = r.commands;
  j["workDir"] = r.workDirKept ? json(r.workDir) : json(nullptr);
  if (r.options.target == Target::Ice40 && r.options.pnr) {
    j["pnr"] = {{"device", r.options.device},
                {"package", r.options.package},
                {"freqMHz", r.options.freqMHz},
                {"seeds", r.options.seeds},
                {"board", r.options.board ? json(r.options.board->name) : json(nullptr)}};
  }
  auto cellsJson = [](const Cells& c) { return json{{"total", c.total}, {"byType", c.byType}}; };
  json sel = json::object();
  for (const SelectorResult& s : r.selectors) {
    json x;
    if (r.workDirKept) x["dir"] = s.dir;
    auto pathJson = [](const PathEnds& p) { return json{{"from", p.from}, {"to", p.to}}; };
    if (s.generic)
      x["generic"] = {
          {"cells", cellsJson(s.generic->cells)}, {"depth", s.generic->depth}, {"longestPath", pathJson(s.generic->path)}};
    if (s.ice40) {
      const Ice40Result& i = *s.ice40;
      x["ice40"]["core"] = {{"cells", cellsJson(i.core)},
                            {"lut4", i.core.count("SB_LUT4")},
                            {"carry", i.core.count("SB_CARRY")},
                            {"lutDepth", i.lutDepth},
                            {"levels", i.levels},
                            {"longestPath", pathJson(i.path)}};
      if (i.pnr) {
        json seeds = json::array();
        for (const auto& sd : i.seeds) seeds.push_back({{"seed", sd.seed}, {"fmaxMHz", sd.fmaxMHz}});
        x["ice40"]["module"] = {{"wrapper", i.wrapper},
                                {"top", i.top},
                                {"cells", cellsJson(i.module)},
                                {"lut4", i.module.count("SB_LUT4")},
                                {"carry", i.module.count("SB_CARRY")},
                                {"dff", i.module.countPrefix("SB_DFF")},
                                {"seeds", seeds},
                                {"fmaxMHz", i.fmaxMHz}};
        if (!i.bitstream.empty() && r.workDirKept) {
          x["ice40"]["module"]["bitstream"] = s.dir + "/" + i.bitstream;
          x["ice40"]["module"]["pcf"] = s.dir + "/" + i.pcf;
        }
      }
    }
    sel[s.selector] = x;
  }
  j["selectors"] = sel;
  if (hasRatio(r)) {
    json ratios = json::object();
    for (const Row& row : buildRows(r)) {
      if (row.section || !row.values[0] || !row.values[1] || *row.values[0] == 0) continue;
      ratios[row.key] = *row.values[1] / *row.values[0];
    }
    j["ratioLogOverLinear"] = ratios;
  }
  return j;
}

std::string formatMarkdown(const Report& r) {
  std::string out = fmt::format("## gapps synth: `{}` ({} pair{}{}, target {})\n\n", r.module, r.pairs,
                                r.pairs == 1 ? "" : "s", optimizedNote(r), targetName(r.options.target));
  out += fmt::format("Source: `{}`.\n\n", r.source);
  if (!r.command.empty()) out += fmt::format("Command: `{}`.\n\n", r.command);
  bool ratioCol = hasRatio(r);
  std::string head = "| |", rule = "|---|";
  for (const auto& s : r.selectors) {
    head += " " + s.selector + " |";
    rule += "---:|";
  }
  if (ratioCol) {
    head += " log/linear |";
    rule += "---:|";
  }
  out += head + "\n" + rule + "\n";
  for (const Row& row : buildRows(r)) {
    if (row.section) {
      out += "| **" + row.label + "** |";
      for (size_t i = 0; i < r.selectors.size() + (ratioCol ? 1 : 0); ++i) out += " |";
      out += "\n";
      continue;
    }
    std::string label = row.label;
    size_t lead = label.find_first_not_of(' ');
    label = (lead > 0 ? std::string("&nbsp;&nbsp;") : std::string()) + label.substr(lead);
    std::string line = "| " + label + " |";
    for (const auto& v : row.values) line += " " + (v ? num(*v) : std::string("-")) + " |";
    if (ratioCol) line += " " + ratio(row.values[0], row.values[1]) + " |";
    out += line + "\n";
  }
  out += "\nTools: ";
  bool first = true;
  for (const auto& [tool, v] : r.tools) {
    out += (first ? "" : "; ") + v;
    first = false;
  }
  out += ".\n\nCommands (in each selector's directory):\n\n```\n";
  for (const auto& c : r.commands) out += c + "\n";
  out += "```\n";
  for (const auto& [name, text] : r.scripts) out += "\n`" + name + "`:\n\n```\n" + text + "```\n";
  return out;
}

}  // namespace gapps::synth
