// The closed-loop harness: a Verilated circuit driving a plant (plant.h), with
// the reference evaluator checking the circuit at every control step.
//
// Command line (run by `gapps cosim FILE --plant PLANT.cpp`):
//
//   MODEL FILE [--max-depth D --max-pairs P --strict] [--start K] [--steps N]
//         [--trace F.csv] [--svg F.svg]
//
// For each start pose (all of them, or K): the plant is reset to it and the
// circuit gets two clocks with rst; then each step feeds the plant's sensor
// values to the circuit (one clock: set, clk low, eval, clk high, eval; the
// registered outputs are then the result for these inputs) and to the
// evaluator, compares the fields and `error`, and hands the circuit's outputs
// to the plant. A run ends when the plant's status is Reached or Failed, or
// after N steps (a failure: the goal was not reached).
//
// Output: a line per start (reached at which step, or why not), then a summary
// line; exit 0 when every run reached the goal with no mismatch, 1 otherwise
// (a mismatch, a failed run, a plant error). Errors in the plant (an
// exception, a sensor value outside its input's type, a missing sensor) stop
// everything with a message that names the start and the step, and nothing is
// written. Otherwise the trace (CSV: start, step, pose, the pair the circuit
// chose, every input and field) and the picture (SVG: the scene, each run's
// path colored by the pair that was active on each step, the starts and the
// target) are written together, atomically (output.h), also when a run failed:
// the picture shows where it went wrong. Cost: O(steps x (pairs + ports)).
#include "sim/plant_harness.h"

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <iostream>
#include <stdexcept>

#include "support/cli_parse.h"
#include "sim/harness_program.h"
#include "ir/eval.h"
#include "support/output.h"
#include "sim/vectors.h"
#include "verilog/verilog.h"
#include "verilog/verilog_names.h"

namespace gapps::sim {

namespace {

struct Options {
  HarnessProgram program;  // FILE and its compile options
  int start = -1;
  uint64_t steps = 3000;
  std::string trace, svg;
};

struct Sample {
  int start = 0;
  uint64_t step = 0;
  Pose pose;
  int pair = -1;
  std::vector<i128> inputs, fields;
  bool error = false;
};

struct RunResult {
  int start = 0;
  std::string name;
  PlantStatus status;
  uint64_t steps = 0;
};

// A plant-side failure: the message names the start and the step.
struct PlantError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::string typeText(const TypeSpec& t) {
  if (t.kind == VType::Bool) return "bool";
  return fmt::format("({} {})", t.isSigned ? "int" : "uint", t.width);
}

void typeRange(const TypeSpec& t, i128& lo, i128& hi) {
  if (t.kind == VType::Bool) {
    lo = 0;
    hi = 1;
  } else if (t.isSigned) {
    lo = -(static_cast<i128>(1) << (t.width - 1));
    hi = (static_cast<i128>(1) << (t.width - 1)) - 1;
  } else {
    lo = 0;
    hi = (static_cast<i128>(1) << t.width) - 1;
  }
}

// A palette of distinguishable colors for the pairs (cycled beyond 12).
const char* const kPalette[] = {"#d62728", "#1f77b4", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b",
                                "#e377c2", "#17becf", "#bcbd22", "#7f7f7f", "#393b79", "#637939"};

std::string xmlEscape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<') o += "&lt;";
    else if (c == '>') o += "&gt;";
    else if (c == '&') o += "&amp;";
    else if (c == '"') o += "&quot;";
    else o += c;
  }
  return o;
}

std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string o = "\"";
  for (char c : s) o += c == '"' ? std::string("\"\"") : std::string(1, c);
  return o + "\"";
}

class PlantHarness {
public:
  PlantHarness(const Options& o, const ModelInfo& info, const Program& p, const SourceManager& sm)
      : o_(o), info_(info), p_(p), sm_(sm), ev_(p) {}

  int run(Model& m, Plant& plant) {
    const size_t ni = p_.inputs().size(), nf = p_.fields().size();
    int first = 0, last = plant.startCount() - 1;
    if (plant.startCount() <= 0) {
      std::cerr << fmt::format("gapps cosim: error: plant '{}' has no start poses\n", plant.name());
      return 1;
    }
    if (o_.start >= 0) {
      if (o_.start > last) {
        std::cerr << fmt::format("gapps cosim: error: --start {}: plant '{}' has start poses 0..{}\n", o_.start,
                                 plant.name(), last);
        return 2;
      }
      first = last = o_.start;
    }
    std::vector<uint64_t> raw(ni), out(nf + 1);
    std::vector<i128> in(ni);
    EvalResult r;
    uint64_t mismatches = 0, totalSteps = 0;
    std::vector<RunResult> results;
    try {
      for (int k = first; k <= last; ++k) {
        RunResult rr;
        rr.start = k;
        rr.name = plant.startName(k);
        guard(k, 0, "reset", [&] { plant.reset(k); });
        // Two reset clocks: the circuit starts from its defaults.
        for (int c = 0; c < 2; ++c) {
          for (size_t i = 0; i < ni; ++i) raw[i] = 0;
          m.setInputs(raw.data());
          m.setClockReset(false, true);
          m.eval();
          m.setClockReset(true, true);
          m.eval();
        }
        samples_.push_back(sample(k, 0, plant, -1, {}, {}, false));
        uint64_t s = 0;
        PlantStatus st = guarded<PlantStatus>(k, 0, "status", [&] { return plant.status(); });
        for (; st.kind == PlantStatus::Running && s < o_.steps; ++s) {
          Signals sensors;
          guard(k, s, "sense", [&] { plant.sense(sensors); });
          for (size_t i = 0; i < ni; ++i) {
            const InputDecl& d = p_.inputs()[i];
            auto it = sensors.find(d.name);
            if (it == sensors.end())
              throw PlantError(fmt::format("start {}, step {}: plant '{}' gave no value for input '{}'", k, s,
                                           plant.name(), d.name));
            i128 lo, hi, v = it->second;
            typeRange(d.type, lo, hi);
            if (v < lo || v > hi)
              throw PlantError(fmt::format(
                  "start {}, step {}: plant '{}' gave input '{}' the value {}, outside its type {} ({}..{})", k, s,
                  plant.name(), d.name, toString(v), typeText(d.type), toString(lo), toString(hi)));
            in[i] = v;
            raw[i] = rawBits(v, info_.inputs[i].width);
          }
          m.setInputs(raw.data());
          m.setClockReset(false, false);
          m.eval();
          m.setClockReset(true, false);
          m.eval();
          m.readOutputs(out.data());
          ev_.run(in, r);
          Signals act;
          std::map<std::string, std::string> text;
          std::vector<i128> fields(nf);
          bool same = (out[nf] & 1) == (r.error ? 1u : 0u);
          for (size_t f = 0; f < nf; ++f) {
            const FieldDecl& fd = p_.fields()[f];
            fields[f] = fromRaw(out[f], info_.fields[f].width, info_.fields[f].isSigned);
            if (rawBits(r.fields[f], info_.fields[f].width) != rawBits(fields[f], info_.fields[f].width)) same = false;
            act[fd.name] = static_cast<int64_t>(fields[f]);
            if (fd.type.kind == VType::Str) {
              const auto& table = p_.stringTables[f];
              text[fd.name] = fields[f] >= 0 && static_cast<size_t>(fields[f]) < table.size()
                                  ? table[static_cast<size_t>(fields[f])]
                                  : "";
            }
          }
          if (!same) {
            ++mismatches;
            if (mismatches <= 5) reportMismatch(k, s, in, fields, out[nf] & 1, r);
          }
          guard(k, s, "step", [&] { plant.step(act, text); });
          // The pair of the program's tree (for a product, its first part's):
          // the trace and the picture name pairs of `gapps reduce`.
          const int chosen = r.chosen.empty() ? -1 : static_cast<int>(r.chosen[0]);
          samples_.push_back(sample(k, s + 1, plant, chosen, in, fields, out[nf] & 1));
          st = guarded<PlantStatus>(k, s + 1, "status", [&] { return plant.status(); });
        }
        rr.steps = s;
        totalSteps += s;
        if (st.kind == PlantStatus::Running) {
          st.kind = PlantStatus::Failed;
          st.why = fmt::format("the goal did not hold within {} steps", o_.steps);
        }
        rr.status = st;
        results.push_back(rr);
      }
    } catch (const PlantError& e) {
      std::cerr << "gapps cosim: error: " << e.what() << "; nothing written\n";
      return 1;
    }
    int reached = 0;
    double dt = plant.stepSeconds();
    for (const RunResult& rr : results) {
      bool ok = rr.status.kind == PlantStatus::Reached;
      reached += ok;
      std::string t = dt > 0 ? fmt::format(" ({:.1f} s)", dt * static_cast<double>(rr.steps)) : "";
      std::cout << fmt::format("  start {} ({}): {} at step {}{}: {}\n", rr.start, rr.name,
                               ok ? "goal reached" : "goal NOT reached", rr.steps, t, rr.status.why);
    }
    bool allOk = reached == static_cast<int>(results.size()) && mismatches == 0;
    std::cout << fmt::format("closed loop {} with plant '{}' ({} selector): {} of {} start poses reached the goal; "
                             "{} steps, {} mismatches between the circuit and the evaluator\n",
                             info_.module, plant.name(), info_.selector, reached, results.size(), totalSteps,
                             mismatches);
    std::vector<OutputFile> files;
    if (!o_.trace.empty()) files.push_back({o_.trace, csv(plant)});
    if (!o_.svg.empty()) files.push_back({o_.svg, svg(plant, results)});
    if (!files.empty()) {
      std::string err = writeFilesAtomically(files);
      if (!err.empty()) {
        std::cerr << "gapps cosim: error: " << err << "\n";
        return 1;
      }
      for (const OutputFile& f : files) std::cout << "  wrote " << f.path << "\n";
    }
    return allOk ? 0 : 1;
  }

private:
  template <typename F>
  void guard(int k, uint64_t s, const char* what, F f) {
    guarded<int>(k, s, what, [&] {
      f();
      return 0;
    });
  }
  template <typename T, typename F>
  T guarded(int k, uint64_t s, const char* what, F f) {
    try {
      return f();
    } catch (const PlantError&) {
      throw;
    } catch (const std::exception& e) {
      throw PlantError(fmt::format("start {}, step {}: the plant's {}() threw: {}", k, s, what, e.what()));
    } catch (...) {
      throw PlantError(fmt::format("start {}, step {}: the plant's {}() threw a non-standard exception", k, s, what));
    }
  }

  Sample sample(int k, uint64_t s, const Plant& plant, int pair, const std::vector<i128>& in,
                const std::vector<i128>& fields, bool error) {
    Sample x;
    x.start = k;
    x.step = s;
    x.pose = guarded<Pose>(k, s, "pose", [&] { return plant.pose(); });
    x.pair = pair;
    x.inputs = in;
    x.fields = fields;
    x.error = error;
    return x;
  }

  void reportMismatch(int k, uint64_t s, const std::vector<i128>& in, const std::vector<i128>& fields, bool err,
                      const EvalResult& r) {
    std::string ins, exp, act;
    for (size_t i = 0; i < in.size(); ++i) ins += fmt::format("{}{}={}", i ? " " : "", p_.inputs()[i].name, toString(in[i]));
    for (size_t f = 0; f < fields.size(); ++f) {
      exp += fmt::format("{}={} ", p_.fields()[f].name, ev_.format(f, r.fields[f]));
      act += fmt::format("{}={} ", p_.fields()[f].name, toString(fields[f]));
    }
    std::cout << fmt::format("mismatch: start {}, step {}\n  inputs    {}\n  expected  {}error={} (pair {})\n  actual    "
                             "{}error={}\n",
                             k, s, ins, exp, r.error ? "true" : "false", r.pair, act, err ? "true" : "false");
  }

  std::string csv(const Plant&) const {
    std::string s = "start,step,pose_x,pose_y,pose_heading,pair";
    for (const InputDecl& d : p_.inputs()) s += "," + csvField(d.name);
    for (const FieldDecl& f : p_.fields()) s += "," + csvField(f.name);
    s += ",error\n";
    for (const Sample& x : samples_) {
      s += fmt::format("{},{},{:.2f},{:.2f},{:.1f},{}", x.start, x.step, x.pose.x, x.pose.y, x.pose.headingDeg,
                       x.pair < 0 ? std::string() : std::to_string(x.pair));
      for (size_t i = 0; i < p_.inputs().size(); ++i) s += "," + (x.inputs.empty() ? "" : toString(x.inputs[i]));
      for (size_t f = 0; f < p_.fields().size(); ++f)
        s += "," + (x.fields.empty() ? "" : csvField(fieldText(f, x.fields[f])));
      s += x.fields.empty() ? ",\n" : (x.error ? ",1\n" : ",0\n");
    }
    return s;
  }

  // A field's value for the CSV: a string field's text (unquoted), else the number.
  std::string fieldText(size_t f, i128 v) const {
    if (p_.fields()[f].type.kind != VType::Str) return ev_.format(f, v);
    const auto& table = p_.stringTables[f];
    return v >= 0 && static_cast<size_t>(v) < table.size() ? table[static_cast<size_t>(v)] : toString(v);
  }

  std::string svg(const Plant& plant, const std::vector<RunResult>& results) const {
    Scene sc = plant.scene();
    const double scale = 700.0 / std::max(1.0, std::max(sc.width, sc.height));
    const double W = sc.width * scale, H = sc.height * scale, legendW = 640;
    auto X = [&](double x) { return fmt::format("{:.1f}", 10 + x * scale); };
    auto Y = [&](double y) { return fmt::format("{:.1f}", 40 + (sc.height - y) * scale); };
    std::string s = fmt::format(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{:.0f}\" height=\"{:.0f}\" font-family=\"sans-serif\" "
        "font-size=\"12\">\n",
        W + 30 + legendW, H + 60);
    s += "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
    s += fmt::format("<text x=\"10\" y=\"24\" font-size=\"15\">{}</text>\n",
                     xmlEscape(sc.title.empty() ? plant.name() : sc.title));
    s += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"#f7f7f2\" stroke=\"none\"/>\n",
                     X(0), Y(sc.height), W, H);
    for (const auto& w : sc.walls)
      s += fmt::format("<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"#222\" stroke-width=\"4\"/>\n", X(w.x0),
                       Y(w.y0), X(w.x1), Y(w.y1));
    for (const auto& b : sc.obstacles)
      s += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"#888\"/>\n", X(b.x0),
                       Y(b.y1), (b.x1 - b.x0) * scale, (b.y1 - b.y0) * scale);
    for (const auto& d : sc.discs)
      s += fmt::format("<circle cx=\"{}\" cy=\"{}\" r=\"{:.1f}\" fill=\"#888\"/>\n", X(d.x), Y(d.y), d.r * scale);
    if (sc.target.r > 0)
      s += fmt::format(
          "<circle cx=\"{}\" cy=\"{}\" r=\"{:.1f}\" fill=\"none\" stroke=\"#2ca02c\" stroke-width=\"2\" "
          "stroke-dasharray=\"4 3\"/>\n<text x=\"{}\" y=\"{}\" fill=\"#2ca02c\">target</text>\n",
          X(sc.target.x), Y(sc.target.y), sc.target.r * scale, X(sc.target.x + sc.target.r + 2), Y(sc.target.y));
    // Each step's segment in the color of the pair the circuit chose for it.
    // A dot where a step hardly moved (a turn in place), which would not show as a segment.
    std::map<int, size_t> used;         // pair -> steps
    std::map<int, const Sample*> firstOf;  // pair -> its first step, for the legend's example
    std::string dots;
    for (size_t i = 1; i < samples_.size(); ++i) {
      const Sample &a = samples_[i - 1], &b = samples_[i];
      if (a.start != b.start) continue;
      const char* color = b.pair < 0 ? "#000" : kPalette[static_cast<size_t>(b.pair) % std::size(kPalette)];
      if (used[b.pair]++ == 0) firstOf[b.pair] = &b;
      s += fmt::format("<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"{}\" stroke-width=\"2.5\" "
                       "stroke-linecap=\"round\"/>\n",
                       X(a.pose.x), Y(a.pose.y), X(b.pose.x), Y(b.pose.y), color);
      if (std::hypot(b.pose.x - a.pose.x, b.pose.y - a.pose.y) * scale < 1.5)
        dots += fmt::format("<circle cx=\"{}\" cy=\"{}\" r=\"3.5\" fill=\"{}\"/>\n", X(a.pose.x), Y(a.pose.y), color);
    }
    s += dots;
    for (const RunResult& rr : results) {
      for (const Sample& x : samples_) {
        if (x.start != rr.start || x.step != 0) continue;
        double hx = x.pose.x + std::sin(x.pose.headingDeg * M_PI / 180) * sc.bodyRadius * 1.6;
        double hy = x.pose.y + std::cos(x.pose.headingDeg * M_PI / 180) * sc.bodyRadius * 1.6;
        s += fmt::format(
            "<circle cx=\"{}\" cy=\"{}\" r=\"{:.1f}\" fill=\"none\" stroke=\"#000\"/>\n<line x1=\"{}\" y1=\"{}\" "
            "x2=\"{}\" y2=\"{}\" stroke=\"#000\"/>\n<text x=\"{}\" y=\"{}\">{}{}</text>\n",
            X(x.pose.x), Y(x.pose.y), std::max(3.0, sc.bodyRadius * scale), X(x.pose.x), Y(x.pose.y), X(hx), Y(hy),
            X(x.pose.x + sc.bodyRadius + 3), Y(x.pose.y - sc.bodyRadius - 8), rr.start,
            rr.status.kind == PlantStatus::Reached ? "" : " (failed)");
      }
    }
    // The legend: each pair that was active, its color, its goal and how many steps.
    double lx = W + 30, ly = 50;
    s += fmt::format("<text x=\"{:.0f}\" y=\"{:.0f}\" font-size=\"13\">active pair (steps)</text>\n", lx, ly);
    for (const auto& [pair, n] : used) {
      ly += 18;
      const char* color = pair < 0 ? "#000" : kPalette[static_cast<size_t>(pair) % std::size(kPalette)];
      std::string label = pair < 0 ? "no pair (error)"
                                   : fmt::format("[{}] {}", pair, p_.pairs[static_cast<size_t>(pair)].origin.goal);
      if (label.size() > 40) label = label.substr(0, 37) + "...";
      // What the pair did the first time it was chosen: its outputs then.
      std::string example;
      for (size_t f = 0; f < p_.fields().size(); ++f) {
        std::string t = fieldText(f, firstOf.at(pair)->fields[f]);
        if (p_.fields()[f].type.kind == VType::Str) t = "\"" + t + "\"";
        example += fmt::format("{}{}={}", f ? " " : "", p_.fields()[f].name, t);
      }
      if (example.size() > 60) example = example.substr(0, 57) + "...";
      label += ", e.g. " + example;
      s += fmt::format(
          "<line x1=\"{0:.0f}\" y1=\"{1:.0f}\" x2=\"{2:.0f}\" y2=\"{1:.0f}\" stroke=\"{3}\" stroke-width=\"4\"/>"
          "<text x=\"{4:.0f}\" y=\"{5:.0f}\">{6} ({7})</text>\n",
          lx, ly - 4, lx + 20, color, lx + 26, ly, xmlEscape(label), n);
    }
    ly += 30;
    for (const RunResult& rr : results) {
      s += fmt::format("<text x=\"{:.0f}\" y=\"{:.0f}\">start {}: {}, step {}</text>\n", lx, ly, rr.start,
                       xmlEscape(rr.status.why), rr.steps);
      ly += 16;
    }
    return s + "</svg>\n";
  }

  const Options& o_;
  const ModelInfo& info_;
  const Program& p_;
  const SourceManager& sm_;
  Evaluator ev_;
  std::vector<Sample> samples_;
};

}  // namespace

int plantHarnessMain(int argc, char** argv, const ModelInfo& info, ModelFactory make, PlantFactory makePlant) {
  Options o;
  CLI::App app{fmt::format("gapps closed-loop harness for '{}' ({}): the Verilated circuit driving a plant, checked "
                           "against the reference evaluator; run by `gapps cosim --plant`",
                           info.module, info.selector)};
  addProgramOptions(app, o.program);
  app.add_option("--start", o.start, "run only this start pose (default: all)")->check(CLI::NonNegativeNumber);
  app.add_option("--steps", o.steps, "control steps per start pose before giving up (default 3000)")
      ->check(CLI::Range(static_cast<uint64_t>(1), static_cast<uint64_t>(100000000)));
  app.add_option("--trace", o.trace, "write the trajectory as CSV");
  app.add_option("--svg", o.svg, "write the trajectory as an SVG picture");
  if (auto rc = parseCommandLine(app, argc, argv)) return *rc;
  CompiledProgram c = compileHarnessProgram(o.program);
  if (!c.ok()) return 1;
  const Program& p = c.design();
  std::vector<Diagnostic> errs;
  VerilogNames names = assignVerilogNames(p, c.sources(), &errs);
  if (!errs.empty() || names.module != info.module || static_cast<size_t>(info.inputCount) != p.inputs().size() ||
      static_cast<size_t>(info.fieldCount) != p.fields().size() ||
      static_cast<size_t>(info.pairCount) != p.pairs.size()) {
    std::cerr << fmt::format("gapps cosim: error: {}: the model was not built from this program\n", o.program.file);
    return 1;
  }
  std::unique_ptr<Plant> plant;
  try {
    plant = makePlant();
  } catch (const std::exception& e) {
    std::cerr << "gapps cosim: error: the plant's constructor threw: " << e.what() << "; nothing written\n";
    return 1;
  }
  std::unique_ptr<Model> m = make();
  PlantHarness h(o, info, p, c.sources());
  return h.run(*m, *plant);
}

}  // namespace gapps::sim
