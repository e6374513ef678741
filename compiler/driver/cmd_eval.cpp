// `gapps eval FILE NAME=VALUE ...` and `gapps eval FILE --csv IN.csv`: the
// reference evaluator on one or many input vectors. A program with state:
// NAME may name a state too (an unnamed state is its :init), and the states'
// next values follow `error=`; a CSV's rows are successive steps from reset,
// each row's state printed after `error` (STATE.md, "One step").
#include <fmt/format.h>

#include <fstream>
#include <iostream>
#include <sstream>

#include "ir/eval.h"
#include "driver/commands.h"
#include "support/suggest.h"

namespace gapps::driver {

namespace {

// The chosen pair of the flat program (`gapps reduce --flat`'s index), "-" if
// none; where a factored program's flat index does not fit 63 bits, the tuple
// of the tree's chosen pairs, "(k1 k2 ..)".
std::string pairField(const EvalResult& r) {
  if (r.pair == -1) return "-";
  if (r.pair >= 0) return std::to_string(r.pair);
  std::string t = "(";
  for (size_t i = 0; i < r.chosen.size(); ++i) t += (i ? " " : "") + std::to_string(r.chosen[i]);
  return t + ")";
}


// What a name that is not an input may have meant: the near inputs, or the
// word that a field is an output (eval sets inputs only).
// With `states`, the program's states count as names that may be given too
// (an assignment of `gapps eval`; a CSV's header names inputs only).
std::string inputHint(const Program& p, const std::string& name, bool states) {
  if (p.module->fieldIndex(name) >= 0) return ": it is an action field, an output of the program";
  std::vector<std::string> inputs;
  for (const InputDecl& in : p.inputs()) inputs.push_back(in.name);
  if (states)
    for (const StateDecl& st : p.states()) inputs.push_back(st.name);
  std::string hint = didYouMean(name, inputs);
  if (!hint.empty()) return hint;
  std::string all;
  for (size_t k = 0; k < inputs.size() && k < 12; ++k) all += (all.empty() ? "" : ", ") + inputs[k];
  if (inputs.size() > 12) all += fmt::format(", ... {} in all", inputs.size());
  return fmt::format(" ({}: {})", states && p.hasState() ? "inputs and states" : "inputs", all.empty() ? "none" : all);
}

struct EvalOptions {
  CommonOptions common;
  std::vector<std::string> assigns;
  std::string csv;
};

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> cells;
  std::string cur;
  for (char c : line) {
    if (c == ',') {
      cells.push_back(cur);
      cur.clear();
    } else if (c != '\r') {
      cur += c;
    }
  }
  cells.push_back(cur);
  for (auto& s : cells) {
    size_t b = s.find_first_not_of(" \t"), e = s.find_last_not_of(" \t");
    s = b == std::string::npos ? "" : s.substr(b, e - b + 1);
  }
  return cells;
}

int runOne(const Program& p, const EvalOptions& o) {
  std::vector<i128> in(p.inputs().size(), 0);
  for (const StateDecl& s : p.states()) in.push_back(s.init);  // the evaluator's vector: inputs, then states
  bool bad = false;
  for (const std::string& a : o.assigns) {
    size_t eq = a.find('=');
    if (eq == std::string::npos) {
      std::cerr << fmt::format("gapps eval: '{}' is not NAME=VALUE\n", a);
      bad = true;
      continue;
    }
    std::string name = a.substr(0, eq);
    int i = p.module->inputIndex(name);
    const int s = p.module->stateIndex(name);
    if (i < 0 && s < 0) {
      std::cerr << fmt::format("gapps eval: '{}' is not an input{} of '{}'{}\n", name, p.hasState() ? " or a state" : "",
                               p.module->name, inputHint(p, name, true));
      bad = true;
      continue;
    }
    std::string err =
        i >= 0 ? parseInputValue(p.inputs()[static_cast<size_t>(i)], a.substr(eq + 1), &in[static_cast<size_t>(i)])
               : parseStateValue(p.states()[static_cast<size_t>(s)], a.substr(eq + 1),
                                 &in[p.inputs().size() + static_cast<size_t>(s)]);
    if (!err.empty()) {
      std::cerr << "gapps eval: " << err << "\n";
      bad = true;
    }
  }
  if (bad) return 2;
  Evaluator ev(p);
  EvalResult r = ev.run(in);
  for (size_t f = 0; f < p.fields().size(); ++f)
    std::cout << p.fields()[f].name << "=" << ev.format(f, r.fields[f]) << "\n";
  std::cout << "pair=" << pairField(r) << "\n";
  if (p.factored()) {
    // The pairs of the tree chosen (`gapps reduce` numbers them): one per part.
    std::string chosen;
    for (uint32_t k : r.chosen) chosen += (chosen.empty() ? "" : " ") + std::to_string(k);
    std::cout << "chosen=" << (chosen.empty() ? "-" : chosen) << "\n";
  }
  std::cout << "error=" << (r.error ? "true" : "false") << "\n";
  for (size_t s = 0; s < p.states().size(); ++s)
    std::cout << "next." << p.states()[s].name << "=" << ev.formatState(s, r.next[s]) << "\n";
  return 0;
}

int runCsv(const Program& p, const std::string& path) {
  std::ifstream f(path);
  if (!f) {
    std::cerr << fmt::format("gapps eval: cannot open '{}'\n", path);
    return 2;
  }
  std::string line;
  if (!std::getline(f, line)) {
    std::cerr << fmt::format("{}:1:1: error: the CSV file is empty: it needs a header of input names\n", path);
    return 1;
  }
  std::vector<std::string> header = splitCsv(line);
  std::vector<int> col;
  for (size_t c = 0; c < header.size(); ++c) {
    int i = p.module->inputIndex(header[c]);
    if (i < 0 && p.module->stateIndex(header[c]) >= 0) {
      std::cerr << fmt::format("{}:1:{}: error: '{}' is a state of '{}': the rows are the inputs of successive steps "
                               "from reset, and each step's state comes from the steps before it\n",
                               path, c + 1, header[c], p.module->name);
      return 1;
    }
    if (i < 0) {
      std::cerr << fmt::format("{}:1:{}: error: '{}' is not an input of '{}'{}\n", path, c + 1, header[c],
                               p.module->name, inputHint(p, header[c], false));
      return 1;
    }
    col.push_back(i);
  }
  // Parse everything first: nothing is printed for a file with an error.
  std::vector<std::vector<i128>> rows;
  int lineNo = 1;
  while (std::getline(f, line)) {
    ++lineNo;
    if (line.empty() || line == "\r") continue;
    std::vector<std::string> cells = splitCsv(line);
    if (cells.size() != header.size()) {
      std::cerr << fmt::format("{}:{}:1: error: {} cells, but the header has {}\n", path, lineNo, cells.size(),
                               header.size());
      return 1;
    }
    std::vector<i128> in(p.inputs().size(), 0);
    for (size_t c = 0; c < cells.size(); ++c) {
      std::string err = parseInputValue(p.inputs()[static_cast<size_t>(col[c])], cells[c], &in[static_cast<size_t>(col[c])]);
      if (!err.empty()) {
        std::cerr << fmt::format("{}:{}:{}: error: {}\n", path, lineNo, c + 1, err);
        return 1;
      }
    }
    rows.push_back(std::move(in));
  }
  Evaluator ev(p);
  std::string out;
  for (const auto& fd : p.fields()) out += fd.name + ",";
  out += "pair,error";
  for (const StateDecl& s : p.states()) out += "," + s.name;
  out += "\n";
  // Row k is step k from reset: its state is the one the steps before it left.
  std::vector<i128> state = ev.initialState();
  EvalResult r;
  for (const auto& in : rows) {
    const std::vector<i128> during = state;
    ev.step(in, state, r);
    for (size_t fi = 0; fi < p.fields().size(); ++fi) out += ev.format(fi, r.fields[fi]) + ",";
    out += pairField(r) + "," + (r.error ? "true" : "false");
    for (size_t s = 0; s < during.size(); ++s) out += "," + ev.formatState(s, during[s]);
    out += "\n";
  }
  std::cout << out;
  return 0;
}

}  // namespace

void registerEval(CLI::App& app, int& exitCode) {
  // Shared with the callback, which the App owns: freed when the App is.
  auto o = std::make_shared<EvalOptions>();
  CLI::App* sub = app.add_subcommand("eval", "run the reference evaluator on input vectors");
  addCommonOptions(sub, o->common);
  sub->add_option("ASSIGN", o->assigns,
                  "input and state values as NAME=VALUE (inputs not named are 0 or false, states their :init)");
  sub->add_option("--csv", o->csv,
                  "a CSV file: a header of input names, then one vector a line (with state: successive steps from "
                  "reset)");
  sub->callback([o, &exitCode] {
    if (!o->csv.empty() && !o->assigns.empty()) {
      std::cerr << "gapps eval: give NAME=VALUE assignments or --csv, not both\n";
      exitCode = 2;
      return;
    }
    CompiledProgram c = compileOrReport(o->common);
    if (!c.ok()) {
      exitCode = 1;
      return;
    }
    exitCode = o->csv.empty() ? runOne(c.design(), *o) : runCsv(c.design(), o->csv);
  });
}

}  // namespace gapps::driver
