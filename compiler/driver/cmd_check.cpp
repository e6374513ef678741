// `gapps check FILE`: completeness, dead pairs and empty goals, proved by Z3
// (analysis/check.h); for a program with state over the steps reachable from
// reset, by k-induction (--depth, --any-state); with -O, also what the
// optimisation removes, and a formal proof that the optimised program behaves
// the same.
#include <iostream>

#include "analysis/check.h"
#include "analysis/optimize.h"
#include "driver/commands.h"

namespace gapps::driver {

namespace {

struct CheckCmdOptions {
  CommonOptions common;
  unsigned timeoutMs = 10000;
  bool optimize = false;
  int depth = 20;
  bool anyState = false;
};

}  // namespace

void registerCheck(CLI::App& app, int& exitCode) {
  // Shared with the callback, which the App owns: freed when the App is.
  auto o = std::make_shared<CheckCmdOptions>();
  CLI::App* sub = app.add_subcommand(
      "check", "prove with Z3 whether some pair applies to every input, and find dead pairs and empty goals");
  addCommonOptions(sub, o->common);
  sub->get_option("--strict")
      ->description(
          "exit 1 when anything is found: incompleteness, a dead pair, an empty goal, an unknown "
          "answer or a compile warning");
  sub->add_option("--timeout-ms", o->timeoutMs, "time budget of each solver query in ms; 0: none (default 10000)")
      ->check(CLI::Range(0u, 86400000u));
  sub->add_flag("-O,--optimize", o->optimize,
                "also report the pairs and conjuncts -O drops, and prove the optimised program equivalent");
  sub->add_option("--depth", o->depth,
                  "a program with state: the largest k of the k-induction over the steps reachable from reset "
                  "(default 20)")
      ->check(CLI::Range(0, 1000));
  sub->add_flag("--any-state", o->anyState,
                "a program with state: decide over any state (the states as free inputs), not only the reachable "
                "ones");
  sub->callback([o, &exitCode] {
    // The compile itself is not strict: a goal no rule matches is a finding
    // to report here, not a reason to stop.
    CommonOptions co = o->common;
    co.strict = false;
    CheckOptions opts;
    opts.timeoutMs = o->timeoutMs;
    opts.depth = o->depth;
    opts.anyState = o->anyState;
    CompiledProgram c = compileOrReport(co, o->optimize, opts);
    if (!c.ok()) {
      exitCode = 1;
      return;
    }
    const Program& p = c.reduced();
    CheckResult r = checkProgram(p, opts);
    std::cout << formatCheck(p, c.sources(), r);
    bool bad = !r.internalErrors.empty();
    bool found = r.anyFinding() || c.compilation->diags.warningCount() > 0;
    if (c.isOptimized()) {
      std::cout << formatOptimizeReport(p, c.optimizeReport);
      EquivResult eq = checkEquivalent(p, c.design(), opts);
      if (eq.equal == Verdict::Holds) {
        std::cout << (p.hasState() ? "-O: the optimised program is equivalent (proved for every input and state, "
                                     "the next states too)\n"
                                   : "-O: the optimised program is equivalent (proved for every input)\n");
      } else if (eq.equal == Verdict::Unknown) {
        std::cout << "-O: equivalence of the optimised program unknown: the solver ran out of time\n";
        found = true;
      } else {
        std::cout << "gapps: internal error: the optimised program differs at " << formatInputs(p, eq.counterexample)
                  << "\n";
        bad = true;
      }
    }
    exitCode = bad || (o->common.strict && found) ? 1 : 0;
  });
}

}  // namespace gapps::driver
