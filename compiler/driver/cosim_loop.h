// The two co-simulations of issue 15 that `gapps cosim` runs besides the
// vector harness: the closed loop with a plant (--plant, sim/plant.h) and the
// serial register interface driven bit by bit (--interface uart,
// sim/uart_harness.cpp). Each builds (or finds in the cache) its own model
// through sim/model_cache.h and runs it.
#pragma once

#include <string>
#include <vector>

#include "driver/commands.h"
#include "driver/interface_opt.h"
#include "sim/model_cache.h"

namespace gapps::driver {

struct LoopOptions {
  std::string plant;   // --plant PLANT.cpp
  uint64_t steps = 3000;
  int start = -1;
  std::string trace, svg;
};

struct ModelBuildOptions {
  std::string selector;  // "linear" or "log"
  std::string cacheDir;
  int jobs = 2;
  bool rebuild = false;
  bool noProgress = false;
  uint64_t vectors = 1000;
  uint64_t seed = 1;
  int show = 5;
};

// `gapps cosim FILE --plant PLANT.cpp`: exit code (0 every start reached the goal).
int runClosedLoop(const CommonOptions& c, const LoopOptions& l, const ModelBuildOptions& b);

// `gapps cosim FILE --interface uart`: exit code (0 no mismatch).
int runUartCosim(const CommonOptions& c, const InterfaceOptions& i, const ModelBuildOptions& b);

// Finds or builds the model of `req` with these cache options; its harness, or ""
// after saying why on stderr.
std::string buildModel(sim::ModelRequest req, const std::string& cacheDir, int jobs, bool rebuild);

// The harness's command line up to its own options: the model, FILE and the
// compile options it must compile FILE with (sim/harness_program.h).
std::vector<std::string> compileArgs(const std::string& harness, const CommonOptions& co);

// Runs a built model (a harness) with this process's stdout and stderr; its exit status.
int runHarnessProcess(const std::vector<std::string>& argv);

}  // namespace gapps::driver
