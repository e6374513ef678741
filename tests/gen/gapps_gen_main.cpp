// gapps-gen: writes a generated Gapps program (tests/gen/gen.h) to stdout or a file.
//
//   gapps-gen --seed S --size N [--kind random|state|bench-rules|bench-deep|bench-wide|factor|bench-factor|bench-merge] [-o FILE]
//
// The same seed, size and kind always give the same program. Exit codes: 0 ok,
// 1 the output file could not be written, 2 bad usage.
#include <CLI/CLI.hpp>
#include <iostream>

#include "gen.h"
#include "support/output.h"
#include "support/cli_parse.h"

int main(int argc, char** argv) {
  CLI::App app{"gapps-gen: writes a random or benchmark Gapps program, deterministic per seed"};
  uint64_t seed = 1;
  int size = 3;
  std::string kindText = "random";
  std::string out;
  app.add_option("--seed", seed, "the seed (same seed, same program)");
  app.add_option("--size", size,
                 "random: 1..6, the number of predicate levels and their width; bench-*: about the pairs produced")
      ->check(CLI::PositiveNumber);
  app.add_option("--kind", kindText,
                 "random, state (random with registers), bench-rules, bench-deep, bench-wide, factor, bench-factor or "
                 "bench-merge")
      ->check(CLI::IsMember(
          {"random", "state", "bench-rules", "bench-deep", "bench-wide", "factor", "bench-factor", "bench-merge"}));
  app.add_option("-o,--output", out, "write the program to FILE (atomically) instead of stdout");
  if (auto rc = gapps::parseCommandLine(app, argc, argv)) return *rc;
  gapps::gen::Options o;
  o.seed = seed;
  o.size = size;
  o.kind = *gapps::gen::parseKind(kindText);
  std::string text = gapps::gen::generate(o);
  if (out.empty()) {
    std::cout << text;
    return 0;
  }
  std::string err = gapps::writeFilesAtomically({{out, text}});
  if (!err.empty()) {
    std::cerr << "gapps-gen: error: " << err << "\n";
    return 1;
  }
  return 0;
}
