// The `gapps` command line: shared options and the registration of each command.
//
// Each command lives in a file of its own (cmd_*.cpp) and registers a CLI11
// subcommand whose callback sets the process exit code: 0 success, 1 a compile
// error or failed check, 2 bad usage.
#pragma once

#include <CLI/CLI.hpp>
#include <memory>
#include <string>

#include "pipeline/pipeline.h"

namespace gapps::driver {

struct CommonOptions {
  std::string file;
  int maxDepth = 256;
  size_t maxPairs = 1000000;
  bool noFactor = false;
  bool strict = false;
};

// Adds FILE and --max-depth/--max-pairs/--no-factor/--strict to a subcommand.
void addCommonOptions(CLI::App* sub, CommonOptions& o);
// Compiles o.file (and with `optimize`, applies -O: pipeline.h) and prints its
// diagnostics to stderr; on an error also the epilogue, and then !ok().
CompiledProgram compileOrReport(const CommonOptions& o, bool optimize = false, const CheckOptions& optimizeWith = {});

// Each command registers itself; `exitCode` is set by its callback.
void registerReduce(CLI::App& app, int& exitCode);
void registerEval(CLI::App& app, int& exitCode);
void registerEmit(CLI::App& app, int& exitCode);
void registerCheck(CLI::App& app, int& exitCode);
void registerCosim(CLI::App& app, int& exitCode);
void registerTestbench(CLI::App& app, int& exitCode);
void registerSynth(CLI::App& app, int& exitCode);
void registerEquiv(CLI::App& app, int& exitCode);

extern const char* const kVersion;

}  // namespace gapps::driver
