// The co-simulation harness: a Verilated model of an emitted circuit driven
// cycle by cycle against the reference evaluator (compiler/ir/eval.h).
//
// It is the shared library every model `gapps cosim` builds links (the glue's
// main() calls harnessMain), and it compiles the .gapps file itself, so the
// expected values come from the evaluator in this process, never from a file.
// Command line:
//
//   HARNESS FILE [--max-depth D --max-pairs P --strict]   compile options, as gapps
//           [--optimize]
//           [--vectors N] [--seed S] [--vcd F] [--show K]
//           [--reset-every R] [--only model|evaluator] [--no-progress]
//
// With --optimize the model is the circuit of the -O program (optimize.h): the
// harness optimises FILE's program again, to check the model against it (pair
// count, Verilog text), and runs the evaluator on the unoptimised program, so
// the co-simulation checks -O against the original semantics.
//
// Each cycle c drives one vector v_c (or, on a reset cycle, rst = 1 with random
// inputs) and checks twice:
//   1. inputs and rst set, clk low, eval: the outputs must not have moved since
//      the last edge. A combinational path to an output, an asynchronous reset
//      or zero latency shows up here;
//   2. clk high, eval: the outputs must be f(v_c), the evaluator's result (on a
//      reset cycle: every field its default and error 0). A latency of two
//      clocks, or any wrong value, shows up here.
// Together: outputs are registered and each result appears exactly one clock
// after its inputs; outputs hold their defaults while rst is high. Reset cycles
// come twice at the start (the state before the first reset is not checked)
// and then once every R vectors (default 1,000).
//
// The vectors and the evaluator's results are computed a batch at a time, then
// the model is clocked through the batch and compared, in order, all on one
// thread. Since the evaluator computes only the conditions up to the first true
// pair and that pair's action (eval.h), it is not the slower side
// (bench/results/cosim.md), so a second thread for it would not pay: on two
// shared cores it made the loop slower (handing batches over costs about what it
// saves).
//
// `--only model` and `--only evaluator` run one side of the same loop alone, for
// the benchmark (bench/cosim.bench.sh): the vectors are generated in all three
// modes, so the ratios compare like with like.
#include <fmt/format.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <iostream>

#include "sim/harness_program.h"
#include "ir/eval.h"
#include "sim/hash.h"
#include "sim/model.h"
#include "sim/vectors.h"
#include "verilog/verilog.h"
#include "verilog/verilog_names.h"
#include "support/cli_parse.h"

namespace gapps::sim {

namespace {

using Clock = std::chrono::steady_clock;

struct Options {
  HarnessProgram program;  // FILE and its compile options
  bool optimize = false;
  bool flatReference = false;
  uint64_t vectors = 100000;
  uint64_t seed = 1;
  std::string vcd;
  int show = 5;
  uint64_t resetEvery = 1000;
  std::string only;
  bool noProgress = false;
};

// The outputs of one cycle as raw bits: fields, then error.
using Outputs = std::vector<uint64_t>;

// Vectors per batch: the evaluator fills a batch, then the model runs through
// it; a batch bounds the memory and sets how often progress is looked at.
constexpr uint64_t kBatch = 1024;

struct Batch {
  uint64_t first = 0, count = 0;
  std::vector<i128> inputs;  // count x inputs
  Outputs exp;               // count x (fields + 1): the evaluator's outputs as raw bits
};

class Harness {
public:
  // `circuitPair`: with --optimize, the model's pair k is the program's pair
  // circuitPair[k]; empty when the model has the program's pairs.
  Harness(const Options& o, const ModelInfo& info, const Program& p, const SourceManager& sm,
          std::vector<int> circuitPair)
      : o_(o), info_(info), p_(p), sm_(sm), ev_(p), nf_(p.fields().size()), circuitPair_(std::move(circuitPair)) {
    for (size_t f = 0; f < nf_; ++f) {
      const TypeSpec& t = p.fields()[f].type;
      width_.push_back(fieldPortWidth(p, f));
      signed_.push_back(t.kind == VType::Int && t.isSigned);
    }
    defaults_.assign(nf_ + 1, 0);
    for (size_t f = 0; f < nf_; ++f)
      if (p.fields()[f].type.kind != VType::Str) defaults_[f] = rawBits(p.fields()[f].dflt, width_[f]);
    label_ = fmt::format("cosim {} ({}{})", info.module, info.selector, o.optimize ? ", -O" : "");
  }

  int run(Model& m) {
    if (!o_.vcd.empty()) {
      std::string err;
      if (!m.openTrace(o_.vcd, &err)) {
        std::cerr << "gapps cosim: error: " << err << "\n";
        return 1;
      }
    }
    const VectorSource src(p_.inputs(), o_.seed, o_.vectors);
    const bool useModel = o_.only != "evaluator", useEval = o_.only != "model";
    const size_t ni = p_.inputs().size(), no = nf_ + 1;
    std::vector<i128> in(ni);
    std::vector<uint64_t> raw(ni);
    Outputs exp(no), held(no), act(no);
    bool prevValid = false;
    uint64_t done = 0, cycle = 0, resets = 0, checksum = 0;
    const uint64_t startResets = 2;

    // Vectors and their expected outputs are computed a batch at a time (by an
    // Evaluator of their own: ev_ serves the mismatch reports), then the model
    // is driven through the batch and compared, in vector order.
    Evaluator ev(p_);
    Batch bt;
    auto fill = [&](uint64_t b) {
      bt.first = b * kBatch;
      bt.count = std::min<uint64_t>(kBatch, o_.vectors - bt.first);
      bt.inputs.resize(bt.count * ni);
      bt.exp.resize(bt.count * no);
      std::vector<i128> v;
      // One result for the batch, filled in place: no allocation per vector.
      EvalResult r;
      for (uint64_t j = 0; j < bt.count; ++j) {
        src.at(bt.first + j, v);
        std::copy(v.begin(), v.end(), bt.inputs.begin() + static_cast<std::ptrdiff_t>(j * ni));
        if (useEval) {
          ev.run(v, r);
          encode(r, bt.exp.data() + j * no);
        }
      }
    };
    const uint64_t batches = (o_.vectors + kBatch - 1) / kBatch;

    auto t0 = Clock::now(), lastReport = t0;
    bool reported = false;
    // One clock cycle: inputs `in`, expected outputs `exp`.
    auto step = [&](bool reset) {
      if (useModel) {
        for (size_t i = 0; i < ni; ++i) raw[i] = rawBits(in[i], info_.inputs[i].width);
        m.setInputs(raw.data());
        m.setClockReset(false, reset);
        m.eval();
        m.dumpTrace(2 * cycle);
        if (useEval && prevValid) {
          // The outputs must not have moved since the last edge (compared with
          // what they were then, so that a wrong value is not reported twice).
          m.readOutputs(act.data());
          if (!same(act, held)) {
            reportUnheld(in, reset, held, act, done, cycle);
            counted_ = cycle;
          }
        }
        m.setClockReset(true, reset);
        m.eval();
        m.dumpTrace(2 * cycle + 1);
        m.readOutputs(act.data());
        if (useEval) {
          if (!same(act, exp))
            report(m, reset ? "after the clock edge, in reset" : "after the clock edge", in, reset, exp, act, done,
                   cycle);
          held = act;
        } else {
          for (uint64_t v : act) checksum = checksum * 31 + v;
        }
      } else {
        for (uint64_t v : exp) checksum = checksum * 31 + v;
      }
      prevValid = true;
      ++cycle;
    };

    for (uint64_t b = 0; b < batches; ++b) {
      fill(b);
      for (uint64_t j = 0; j < bt.count; ++j) {
        while (cycle < startResets || (o_.resetEvery && done > 0 && done % o_.resetEvery == 0 && lastResetAt_ != done)) {
          if (cycle >= startResets) lastResetAt_ = done;
          src.sideAt(resets++, in);
          exp = defaults_;
          step(true);
        }
        std::copy(bt.inputs.begin() + static_cast<std::ptrdiff_t>(j * ni),
                  bt.inputs.begin() + static_cast<std::ptrdiff_t>((j + 1) * ni), in.begin());
        if (useEval)
          std::copy(bt.exp.begin() + static_cast<std::ptrdiff_t>(j * no),
                    bt.exp.begin() + static_cast<std::ptrdiff_t>((j + 1) * no), exp.begin());
        step(false);
        ++done;
      }
      if (!o_.noProgress) {
        auto now = Clock::now();
        if (now - lastReport >= std::chrono::seconds(2)) {
          lastReport = now;
          progress(done, now - t0);
          reported = true;
        }
      }
    }
    double secs = std::chrono::duration<double>(Clock::now() - t0).count();
    if (reported && isatty(2)) std::cerr << "\n";
    m.closeTrace();
    double rate = secs > 0 ? static_cast<double>(done) / secs : 0;
    if (!useModel || !useEval) {
      std::cout << fmt::format("{} alone: {} vectors in {:.3f} s, {:.0f} vectors/s (checksum {:x})\n",
                               useModel ? "model" : "evaluator", done, secs, rate, checksum);
      return 0;
    }
    std::cout << fmt::format("{}: {} vectors, {} mismatches\n", label_, done, mismatches_);
    std::cout << fmt::format(
        "  {}; {} reset cycles; every output and error checked before and after each clock edge; {:.3f} s, "
        "{:.0f} vectors/s\n",
        src.describe(), resets, secs, rate);
    if (mismatches_ > static_cast<uint64_t>(o_.show) && o_.show > 0)
      std::cout << fmt::format("  (the first {} mismatches are shown)\n", o_.show);
    return mismatches_ ? 1 : 0;
  }

private:
  void encode(const EvalResult& r, uint64_t* out) const {
    for (size_t f = 0; f < nf_; ++f) out[f] = rawBits(r.fields[f], width_[f]);
    out[nf_] = r.error ? 1 : 0;
  }

  bool same(const Outputs& a, const Outputs& b) const {
    for (size_t f = 0; f < nf_; ++f)
      if (rawBits(static_cast<i128>(a[f]), width_[f]) != b[f]) return false;
    return (a[nf_] & 1) == b[nf_];
  }

  std::string formatInputs(const std::vector<i128>& in) const {
    std::string s;
    for (size_t i = 0; i < in.size(); ++i) {
      const InputDecl& d = p_.inputs()[i];
      s += fmt::format("{}{}={}", i ? " " : "", d.name,
                       d.type.kind == VType::Bool ? (in[i] ? "true" : "false") : toString(in[i]));
    }
    return s.empty() ? "(no inputs)" : s;
  }

  std::string formatOutputs(const Outputs& o) const {
    std::string s;
    for (size_t f = 0; f < nf_; ++f) {
      const FieldDecl& fd = p_.fields()[f];
      i128 v = fromRaw(o[f], width_[f], signed_[f]);
      std::string text;
      if (fd.type.kind == VType::Str && (v < 0 || static_cast<size_t>(v) >= p_.stringTables[f].size()))
        text = fmt::format("<index {} outside the table>", toString(v));
      else
        text = ev_.format(f, v);
      s += fmt::format("{}={} ", fd.name, text);
    }
    return s + "error=" + ((o[nf_] & 1) ? "true" : "false");
  }

  std::string pairText(size_t k) const {
    const Pair& pr = p_.pairs[k];
    return fmt::format("pair {}, {} at {}", k, pr.origin.goal, sm_.format(pr.origin.formLoc));
  }
  // The chosen pair, or for a product the pair chosen in each part.
  std::string pairsText(const std::vector<uint32_t>& ks) const {
    if (ks.size() == 1) return pairText(ks[0]);
    std::string s = "the product of";
    for (size_t i = 0; i < ks.size(); ++i) s += (i ? "; " : " ") + pairText(ks[i]);
    return s;
  }

  // The pairs whose action (as the evaluator computes it for the vector last
  // run) equals the outputs `o`; up to three, as text.
  std::string actionsMatching(const Outputs& o) {
    if (o[nf_] & 1) return "";
    std::vector<int> hits;
    size_t total = 0;
    Outputs a(nf_ + 1, 0);
    for (size_t k = 0; k < p_.pairs.size(); ++k) {
      const Pair& pr = p_.pairs[k];
      for (size_t f = 0; f < nf_; ++f) {
        NodeId n = pr.action[f];
        if (n == kNoNode) {
          a[f] = defaults_[f];
          continue;
        }
        i128 v = ev_.value(n);
        const TypeSpec& t = p_.fields()[f].type;
        if (t.kind == VType::Int) v = wrapTo(v, t.width, t.isSigned);
        else if (t.kind == VType::Str) v = p_.stringIndex(f, p_.dag.stringOf(v));
        a[f] = rawBits(v, width_[f]);
      }
      if (same(o, a)) {
        ++total;
        if (hits.size() < 3) hits.push_back(static_cast<int>(k));
      }
    }
    if (hits.empty()) return "; the outputs are no pair's action";
    std::string s = hits.size() == 1 && total == 1 ? "; the outputs are the action of pair " : "; the outputs are the action of pairs ";
    for (size_t i = 0; i < hits.size(); ++i) s += (i ? ", " : "") + std::to_string(hits[i]);
    if (total > hits.size()) s += fmt::format(" (and {} more)", total - hits.size());
    return s;
  }

  std::string differing(const Outputs& a, const Outputs& b) const {
    std::string d;
    for (size_t f = 0; f < nf_; ++f)
      if (rawBits(static_cast<i128>(a[f]), width_[f]) != rawBits(static_cast<i128>(b[f]), width_[f]))
        d += (d.empty() ? "" : ", ") + p_.fields()[f].name;
    if ((a[nf_] & 1) != (b[nf_] & 1)) d += (d.empty() ? "" : ", ") + std::string("error");
    return d;
  }

  // The outputs moved while clk stayed low.
  void reportUnheld(const std::vector<i128>& in, bool reset, const Outputs& held, const Outputs& now, uint64_t vector,
                    uint64_t cycle) {
    ++mismatches_;
    if (mismatches_ > static_cast<uint64_t>(o_.show)) return;
    std::string out;
    out += fmt::format(
        "mismatch {}: cycle {} ({}), before the clock edge: the outputs changed without a clock edge (they "
        "must be registered: one clock of latency, synchronous reset)\n",
        mismatches_, cycle, reset ? std::string("a reset cycle") : fmt::format("vector {}", vector));
    out += fmt::format("  inputs    {}{} (just applied, clk low)\n", reset ? "rst=1 " : "", formatInputs(in));
    out += fmt::format("  held      {}\n", formatOutputs(held));
    out += fmt::format("  now       {}\n", formatOutputs(now));
    out += fmt::format("  differ    {}\n", differing(held, now));
    std::cout << out;
  }

  void report(Model& m, const char* when, const std::vector<i128>& in, bool reset, const Outputs& exp,
              const Outputs& act, uint64_t vector, uint64_t cycle) {
    // One count per cycle, even when both checks of the cycle fail.
    if (counted_ == cycle) return;
    ++mismatches_;
    if (mismatches_ > static_cast<uint64_t>(o_.show)) return;
    std::string out;
    out += fmt::format("mismatch {}: cycle {} ({}), {}\n", mismatches_, cycle,
                       reset ? std::string("a reset cycle") : fmt::format("vector {}", vector), when);
    out += fmt::format("  inputs    {}{}\n", reset ? "rst=1 " : "", formatInputs(in));
    // The evaluator's node values for `in`, for the pair and action texts:
    // every node's (runAll), since actionsMatching reads every pair's action.
    std::vector<uint32_t> expPairs;  // the chosen pair, or one per part of a product
    if (!reset) expPairs = ev_.runAll(in).chosen;
    out += fmt::format("  expected  {}\n", formatOutputs(exp));
    if (reset)
      out += "            the defaults, in reset\n";
    else
      out += fmt::format("            {}\n", expPairs.empty() ? std::string("no pair applies: error") : pairsText(expPairs));
    out += fmt::format("  actual    {}\n", formatOutputs(act));
    int c = m.firstTrueCondition();
    std::string chosen = c == -2   ? "the circuit's pair conditions are not visible"
                         : c == -1 ? "no pair condition is true in the circuit"
                                   : fmt::format("the first true condition in the circuit is {}", info_.condWires[c]);
    if (c >= 0 && static_cast<size_t>(c) < circuitPair_.size())
      chosen += fmt::format(" (pair {} before -O)", circuitPair_[static_cast<size_t>(c)]);
    out += fmt::format("            {}{}\n", chosen, reset ? "" : actionsMatching(act));
    out += fmt::format("  differ    {}\n", differing(exp, act));
    std::cout << out;
  }

  void progress(uint64_t done, Clock::duration elapsed) const {
    double secs = std::chrono::duration<double>(elapsed).count();
    std::string line = fmt::format("{}: {}% ({}/{} vectors), {} mismatches, {:.0f} vectors/s", label_,
                                   done * 100 / std::max<uint64_t>(o_.vectors, 1), done, o_.vectors, mismatches_,
                                   secs > 0 ? static_cast<double>(done) / secs : 0);
    if (isatty(2))
      std::cerr << "\r" << line << std::flush;
    else
      std::cerr << line << "\n";
  }

  const Options& o_;
  const ModelInfo& info_;
  const Program& p_;
  const SourceManager& sm_;
  Evaluator ev_;
  const size_t nf_;
  std::vector<int> width_;
  std::vector<bool> signed_;
  Outputs defaults_;
  const std::vector<int> circuitPair_;
  std::string label_;
  uint64_t mismatches_ = 0;
  uint64_t counted_ = ~uint64_t{0};
  uint64_t lastResetAt_ = ~uint64_t{0};
};

// The model must have been built for this program: same ports, same widths,
// and, for emitted Verilog, the very text the pipeline lowers the design to now.
std::string checkModel(const ModelInfo& info, const CompiledProgram& c) {
  const Program& p = c.design();
  const bool optimized = c.isOptimized();
  // The circuit as the pipeline makes it now, with the model's selector: its
  // names, typed ports and text are what the model must have been built from.
  EmitResult r = lowerCircuit(c, std::string(info.selector) == "linear" ? SelectorKind::Linear : SelectorKind::Log,
                              info.toolVersion);
  if (!r.ok()) return "the program's names cannot be Verilog names (see `gapps emit`)";
  if (r.moduleName != info.module)
    return fmt::format("the model is of module '{}', the program's is '{}'", info.module, r.moduleName);
  std::vector<HdlPort> ins, outs;
  for (const HdlPort& port : r.ports) {
    if (port.sourceName.empty()) continue;  // clk, rst, error
    (port.isInput ? ins : outs).push_back(port);
  }
  auto ports = [](const char* what, int count, const PortInfo* got, const std::vector<HdlPort>& want) -> std::string {
    if (static_cast<size_t>(count) != want.size())
      return fmt::format("the model has {} {}, the program {}", count, what, want.size());
    for (size_t i = 0; i < want.size(); ++i)
      if (want[i].name != got[i].name || want[i].width != got[i].width || want[i].isSigned != got[i].isSigned)
        return fmt::format("{} {} differ: the model's is '{}' ({} bits), the program's '{}' ({} bits)", what, i,
                           got[i].name, got[i].width, want[i].name, want[i].width);
    return "";
  };
  std::string e = ports("inputs", info.inputCount, info.inputs, ins);
  if (!e.empty()) return e;
  e = ports("fields", info.fieldCount, info.fields, outs);
  if (!e.empty()) return e;
  if (static_cast<size_t>(info.pairCount) != p.pairs.size())
    return fmt::format("the model has {} pairs, the program {}", info.pairCount, p.pairs.size());
  if (info.emitted && hashText(r.verilog) != info.verilogHash)
    return optimized ? "the model was built from other Verilog than the -O program emits here (a stale model, "
                       "or a solver query near its time budget answered otherwise than in gapps: run again)"
                     : "the model was built from other Verilog than the program emits now (a stale model)";
  return "";
}

}  // namespace

int harnessMain(int argc, char** argv, const ModelInfo& info, ModelFactory make) {
  Options o;
  CLI::App app{fmt::format("gapps co-simulation harness for '{}' ({}): the Verilated circuit against the "
                           "reference evaluator; run by `gapps cosim`",
                           info.module, info.selector)};
  addProgramOptions(app, o.program);
  app.add_flag("--optimize", o.optimize,
               "the model is the circuit of the -O program; the evaluator still runs the unoptimised one");
  app.add_flag("--flat-reference", o.flatReference,
               "the evaluator runs the flat program (every `and` a cross product, --no-factor); the model is "
               "the factored circuit");
  app.add_option("--vectors", o.vectors, "input vectors to drive (default 100000)");
  app.add_option("--seed", o.seed, "seed of the random vectors (default 1)");
  app.add_option("--vcd", o.vcd, "write a waveform (models built with --trace)");
  app.add_option("--show", o.show, "mismatches to print in full (default 5)")->check(CLI::NonNegativeNumber);
  app.add_option("--reset-every", o.resetEvery, "a reset cycle every R vectors; 0: only at the start (default 1000)");
  app.add_option("--only", o.only, "run one side alone and report its speed: model or evaluator")
      ->check(CLI::IsMember({"model", "evaluator"}));
  app.add_flag("--no-progress", o.noProgress, "no progress lines on stderr");
  if (auto rc = parseCommandLine(app, argc, argv)) return *rc;
  // With --optimize the model is checked against the -O program and driven
  // against the evaluator of the original: -O must not change what the
  // circuit computes. Cost: the solver queries of -O once more (optimize.h).
  CompiledProgram c = compileHarnessProgram(o.program, o.optimize);
  if (!c.ok()) return 1;
  std::vector<int> circuitPair;
  if (c.isOptimized())
    for (size_t k = 0; k < c.optimizeReport.newIndex.size(); ++k)
      if (c.optimizeReport.newIndex[k] >= 0) circuitPair.push_back(static_cast<int>(k));
  std::string err = checkModel(info, c);
  if (!err.empty()) {
    std::cerr << fmt::format("gapps cosim: error: {}: {}\n", o.program.file, err);
    return 1;
  }
  if (!o.vcd.empty() && !info.trace) {
    std::cerr << "gapps cosim: error: --vcd needs a model built with tracing\n";
    return 2;
  }
  // With --flat-reference the vectors are checked against the meaning of the
  // program, the flat list (LANGUAGE.md, "Independent conjunctions"), not the
  // tree the circuit was built from. Cost: the flat program's reduction.
  CompiledProgram flat;
  if (o.flatReference) {
    flat = compileHarnessProgram(o.program, false, true);
    if (!flat.ok()) return 1;
    circuitPair.clear();
  }
  std::unique_ptr<Model> m = make();
  Harness h(o, info, o.flatReference ? flat.reduced() : c.reduced(), c.sources(), std::move(circuitPair));
  return h.run(*m);
}

}  // namespace gapps::sim
