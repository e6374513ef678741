// gapps_reduce_bench: times the front end and the reduction of one program in-process.
//
//   gapps_reduce_bench FILE [--runs N]
//
// The file is read once; each run checks the text from memory (reader and front
// end: loadModuleText) and reduces it (goal reduction, Rex lowering, dropping
// false pairs: reduce()), timing the two phases apart, so that the figures
// exclude process start-up, file I/O and printing. Prints one line of medians:
//   pairs=P dag_nodes=D terms=T rules=R runs=N frontend_s=T reduce_s=T total_s=T reduce_cpu_s=T total_cpu_s=T
//   reduce_min_s=T reduce_max_s=T reduce_user_s=T reduce_sys_s=T
// (wall-clock seconds, and CPU seconds of the process for the same phases; the
// reduction's CPU time also split into user and system time: the system time
// is mostly the kernel's first touch of the memory, zeroing huge pages, and
// varies from run to run on a shared machine far more than the user time).
// Exit codes: 0 ok, 1 the program does not compile, 2 bad usage.
#include <CLI/CLI.hpp>
#include <sys/resource.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <iostream>
#include <sstream>
#include <utility>
#include <vector>

#include "frontend/frontend.h"
#include "pipeline/compile.h"
#include "support/cli_parse.h"

namespace {

// CPU time of this process: less disturbed than wall time by other jobs on a
// shared machine (the benchmark is single-threaded).
double cpuSeconds() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

// User and system CPU time of this process (getrusage), seconds.
std::pair<double, double> userSysSeconds() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  auto sec = [](const timeval& t) { return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_usec) * 1e-6; };
  return {sec(ru.ru_utime), sec(ru.ru_stime)};
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"gapps_reduce_bench: times the front end and the reduction of a Gapps program (median of N runs)"};
  std::string file;
  int runs = 5;
  app.add_option("FILE", file, "the .gapps program")->required()->check(CLI::ExistingFile);
  app.add_option("--runs", runs, "number of timed runs")->check(CLI::Range(1, 100));
  if (auto rc = gapps::parseCommandLine(app, argc, argv)) return *rc;
  std::ifstream in(file, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();

  using Clock = std::chrono::steady_clock;
  auto secs = [](Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); };
  std::vector<double> front, red, total, redCpu, totalCpu, redUser, redSys;
  size_t pairs = 0, nodes = 0, rules = 0, termCount = 0;
  for (int r = 0; r < runs; ++r) {
    gapps::SourceManager sm;
    gapps::DiagEngine diags(sm);
    gapps::TermArena terms;
    double c0 = cpuSeconds();
    auto t0 = Clock::now();
    gapps::Module m = gapps::loadModuleText(file, text, sm, terms, diags);
    auto t1 = Clock::now();
    double c1 = cpuSeconds();
    auto us1 = userSysSeconds();
    if (diags.hasErrors()) {
      std::cerr << diags.render();
      return 1;
    }
    auto mod = std::make_shared<const gapps::Module>(std::move(m));
    std::unique_ptr<gapps::Program> prog = gapps::reduce(mod, terms, diags, gapps::ReduceOptions{});
    auto t2 = Clock::now();
    double c2 = cpuSeconds();
    auto us2 = userSysSeconds();
    if (diags.hasErrors()) {
      std::cerr << diags.render();
      return 1;
    }
    front.push_back(secs(t0, t1));
    red.push_back(secs(t1, t2));
    total.push_back(secs(t0, t2));
    redCpu.push_back(c2 - c1);
    redUser.push_back(us2.first - us1.first);
    redSys.push_back(us2.second - us1.second);
    totalCpu.push_back(c2 - c0);
    pairs = prog->pairs.size();
    nodes = prog->dag.size();
    rules = mod->rules.size() + mod->conjRules.size();
    termCount = terms.termCount();
    // Everything is destroyed outside the timed region.
  }
  std::cout << "pairs=" << pairs << " dag_nodes=" << nodes << " terms=" << termCount << " rules=" << rules << " runs=" << runs
            << " frontend_s=" << median(front) << " reduce_s=" << median(red) << " total_s=" << median(total)
            << " reduce_cpu_s=" << median(redCpu) << " total_cpu_s=" << median(totalCpu)
            << " reduce_min_s=" << *std::min_element(red.begin(), red.end())
            << " reduce_max_s=" << *std::max_element(red.begin(), red.end()) << " reduce_user_s=" << median(redUser)
            << " reduce_sys_s=" << median(redSys) << "\n";
  return 0;
}
