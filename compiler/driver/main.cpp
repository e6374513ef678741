// gapps: the command-line driver. Parses the command line with CLI11 and runs
// one command; the commands are registered by their own files (cmd_*.cpp).
#include <iostream>

#include "driver/commands.h"
#include "support/cli_parse.h"

int main(int argc, char** argv) {
  using namespace gapps::driver;
  CLI::App app{"gapps: compiles Gapps goal-reduction programs (Kaelbling, AAAI-88) to digital logic"};
  app.set_version_flag("--version", std::string("gapps ") + kVersion);
  app.require_subcommand(1);
  int exitCode = 0;
  registerReduce(app, exitCode);
  registerEval(app, exitCode);
  registerEmit(app, exitCode);
  registerCheck(app, exitCode);
  registerCosim(app, exitCode);
  registerTestbench(app, exitCode);
  registerSynth(app, exitCode);
  registerEquiv(app, exitCode);
  if (auto rc = gapps::parseCommandLine(app, argc, argv)) return *rc;
  return exitCode;
}
