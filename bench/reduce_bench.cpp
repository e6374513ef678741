// gapps_reduce_bench: times compile + reduce of one program in-process.
//
//   gapps_reduce_bench FILE [--runs N]
//
// The file is read once; each run compiles the text from memory (front end,
// reduction, Rex lowering: everything `gapps reduce` does but printing), so the
// figure excludes process start-up, file I/O and output. Prints one line:
//   pairs=P dag_nodes=D rules=R runs=N median_s=T min_s=T max_s=T
// Exit codes: 0 ok, 1 the program does not compile, 2 bad usage.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <fstream>
#include <iostream>
#include <sstream>

#include "compile.h"

int main(int argc, char** argv) {
  CLI::App app{"gapps_reduce_bench: times compile+reduce of a Gapps program in-process (median of N runs)"};
  std::string file;
  int runs = 5;
  app.add_option("FILE", file, "the .gapps program")->required()->check(CLI::ExistingFile);
  app.add_option("--runs", runs, "number of timed runs")->check(CLI::Range(1, 100));
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }
  std::ifstream in(file, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();

  std::vector<double> secs;
  size_t pairs = 0, nodes = 0, rules = 0;
  for (int r = 0; r < runs; ++r) {
    auto t0 = std::chrono::steady_clock::now();
    auto c = gapps::compileText(file, text, {});
    auto t1 = std::chrono::steady_clock::now();
    if (!c->ok()) {
      std::cerr << c->diags.render();
      return 1;
    }
    secs.push_back(std::chrono::duration<double>(t1 - t0).count());
    pairs = c->program->pairs.size();
    nodes = c->program->dag.size();
    rules = c->module->rules.size() + c->module->conjRules.size();
    // The Compilation is destroyed outside the timed region.
  }
  std::sort(secs.begin(), secs.end());
  std::cout << "pairs=" << pairs << " dag_nodes=" << nodes << " rules=" << rules << " runs=" << runs
            << " median_s=" << secs[secs.size() / 2] << " min_s=" << secs.front() << " max_s=" << secs.back() << "\n";
  return 0;
}
