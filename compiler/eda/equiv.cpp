// Formal equivalence with yosys's miter and SAT solver: see equiv.h.
#include "eda/equiv.h"

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "eda/eda.h"
#include "support/output.h"

namespace gapps::equiv {

namespace {

// A quoted file name for a yosys script (yosys reads "..." as one argument).
std::string quoted(const std::string& path) { return "\"" + path + "\""; }

std::string buildScript(const Side& a, const Side& b, const std::string& module, Kind kind) {
  std::string top = kind == Kind::Core ? module + "_core" : module;
  std::string s;
  for (const auto& [side, name] : {std::pair{&a, "gold"}, std::pair{&b, "gate"}}) {
    s += fmt::format("# {}: {}\n", name, side->label);
    s += fmt::format("read_verilog {}\n", quoted(side->verilog));
    s += fmt::format("hierarchy -check -top {}\n", top);
    s += "proc\nflatten\n";
    s += fmt::format("design -stash {}\n", name);
  }
  s += fmt::format("design -copy-from gold -as gold {}\n", top);
  s += fmt::format("design -copy-from gate -as gate {}\n", top);
  s += "miter -equiv -flatten -make_assert -make_outputs gold gate miter\n";
  s += "hierarchy -top miter\n";
  if (kind == Kind::Core)
    s += "sat -verify -prove-asserts -show-ports miter\n";
  else
    s += "sat -verify -prove-asserts -tempinduct -set-at 1 in_rst 1 -seq 1 -show-ports miter\n";
  return s;
}

// What sat prints when it has a real counterexample: for a plain proof, and
// for the base case of temporal induction (a failed induction *step* also
// prints a model, of an unreachable state; that one proves nothing).
const char* const kModelMarks[] = {"SAT proof finished - model found: FAIL!",
                                   "SAT temporal induction proof finished - model found for base case: FAIL!"};

// The value table that follows the counterexample mark in a yosys sat log.
std::vector<Value> parseModel(const std::string& log) {
  size_t at = std::string::npos;
  for (const char* m : kModelMarks)
    if (size_t p = log.rfind(m); p != std::string::npos) at = p;
  std::vector<Value> vals;
  if (at == std::string::npos) return vals;
  std::istringstream in(log.substr(at));
  static const std::regex row(R"(^\s*(init|\d+)?\s*\\(\S+)\s+(\S+)\s+(\S+)\s+(\S+)\s*$)");
  std::string line;
  std::smatch m;
  while (std::getline(in, line)) {
    if (line.rfind("ERROR", 0) == 0) break;
    if (!std::regex_match(line, m, row)) continue;
    if (m[1] == "init") continue;  // register initial values: internal
    Value v;
    v.step = m[1].matched ? std::stoi(m[1]) : 0;
    v.name = m[2];
    v.dec = m[3] == "--" ? "0x" + std::string(m[4]) : std::string(m[3]);
    vals.push_back(v);
  }
  return vals;
}

}  // namespace

Check prove(const Side& a, const Side& b, const std::string& module, Kind kind, const std::string& workDir) {
  Check c;
  c.kind = kind;
  std::string tag = kind == Kind::Core ? "core" : "registered";
  c.scriptFile = "equiv_" + tag + ".ys";
  c.log = "equiv_" + tag + ".log";
  c.script = buildScript(a, b, module, kind);
  if (std::string e = writeFilesAtomically({{workDir + "/" + c.scriptFile, c.script}}); !e.empty()) {
    c.error = e;
    return c;
  }
  // yosys writes the log itself (-l): its console output would interleave
  // buffered stdout with the unbuffered ERROR line and cut the model short.
  std::string errFile = "equiv_" + tag + ".err";
  std::remove((workDir + "/" + c.log).c_str());
  std::remove((workDir + "/" + errFile).c_str());
  eda::RunResult r = eda::run({"yosys", "-q", "-l", c.log, "-s", c.scriptFile}, workDir, errFile);
  c.seconds = r.seconds;
  if (!r.started) {
    c.error = r.error;
    return c;
  }
  std::string log = eda::readFile(workDir + "/" + c.log);
  bool success = log.find("SUCCESS!") != std::string::npos;
  bool failed = false;
  for (const char* m : kModelMarks) failed = failed || log.find(m) != std::string::npos;
  if (!failed && log.find("Reached maximum number of time steps") != std::string::npos) {
    c.error = fmt::format("temporal induction did not close within yosys's step limit (no counterexample either); "
                          "log: {}/{}",
                          workDir, c.log);
    return c;
  }
  if (r.exitCode == 0 && success) {
    c.proved = true;
    return c;
  }
  if (failed) {
    c.refuted = true;
    c.counterexample = parseModel(log);
    // miter -make_outputs names: in_<port>, gold_<port>, gate_<port>, trigger
    for (Value& v : c.counterexample) {
      if (v.name.rfind("gold_", 0) == 0) {
        v.name = v.name.substr(5);
        v.side = 1;
      } else if (v.name.rfind("gate_", 0) == 0) {
        v.name = v.name.substr(5);
        v.side = 2;
      } else if (v.name.rfind("in_", 0) == 0) {
        v.name = v.name.substr(3);
      }
    }
    return c;
  }
  std::istringstream in(log);
  std::string line, err;
  while (std::getline(in, line))
    if (line.rfind("ERROR", 0) == 0) err = line;
  c.error = fmt::format("yosys failed (exit {}){}; log: {}/{}", r.exitCode, err.empty() ? "" : ": " + err, workDir,
                        c.log);
  return c;
}

namespace {

// yosys's unsigned decimal as two's complement of `width` bits.
std::string asSigned(const std::string& dec, int width) {
  if (width < 1 || width > 64 || dec.empty() || dec.find_first_not_of("0123456789") != std::string::npos) return dec;
  unsigned __int128 u = 0;
  for (char ch : dec) u = u * 10 + static_cast<unsigned>(ch - '0');
  unsigned __int128 half = static_cast<unsigned __int128>(1) << (width - 1);
  if (u < half) return dec;
  __int128 v = static_cast<__int128>(u) - static_cast<__int128>(half << 1);
  return "-" + std::to_string(static_cast<unsigned long long>(-v));
}

}  // namespace

std::string formatCounterexample(const Check& c, const Side& a, const Side& b,
                                 const std::map<std::string, PortInfo>* ports) {
  auto shown = [&](const Value& v) {
    if (!ports) return v.dec;
    auto it = ports->find(v.name);
    return it != ports->end() && it->second.isSigned ? asSigned(v.dec, it->second.width) : v.dec;
  };
  std::map<int, std::vector<const Value*>> inputs;                    // step -> inputs, in order
  std::map<int, std::map<std::string, std::string>> outA, outB;       // step -> port -> value
  std::set<int> triggered;                                            // steps whose assertion fails
  std::vector<std::string> outNames;                                  // output ports, first-seen order
  for (const Value& v : c.counterexample) {
    if (v.side == 0 && v.name == "trigger") {
      if (v.dec != "0") triggered.insert(v.step);
    } else if (v.side != 0) {
      (v.side == 1 ? outA : outB)[v.step][v.name] = shown(v);
      if (std::find(outNames.begin(), outNames.end(), v.name) == outNames.end()) outNames.push_back(v.name);
    } else if (v.name != "clk") {
      inputs[v.step].push_back(&v);
    }
  }
  auto diffs = [&](int step) {
    std::string s;
    for (const std::string& p : outNames) {
      const std::string& va = outA[step][p];
      const std::string& vb = outB[step][p];
      if (va != vb) s += fmt::format("{}{}: {} {}, {} {}", s.empty() ? "" : "; ", p, a.label, va, b.label, vb);
    }
    return s;
  };
  auto ins = [&](int step) {
    std::string s;
    for (const Value* v : inputs[step]) s += fmt::format("{}{}={}", s.empty() ? "" : " ", v->name, shown(*v));
    return s;
  };
  std::string out = ports ? "" : "  (values unsigned, as yosys prints them)\n";
  if (c.kind == Kind::Core) {
    out += "  inputs: " + ins(0) + "\n";
    out += "  differs: " + diffs(0) + "\n";
    return out;
  }
  out += "  (cycle by cycle; the outputs of cycle k are registered from the inputs of cycle k-1)\n";
  int last = triggered.empty() ? 0 : *triggered.rbegin();
  for (const auto& [step, vs] : inputs) {
    if (last > 0 && step > last) break;
    out += fmt::format("  cycle {}: {}", step, ins(step));
    if (step > 1 && triggered.count(step)) out += "   -> differs: " + diffs(step);
    out += "\n";
  }
  return out;
}

}  // namespace gapps::equiv
