// `gapps reduce FILE`: the reduced program on stdout (see printProgram).
#include <iostream>

#include "commands.h"

namespace gapps::driver {

void registerReduce(CLI::App& app, int& exitCode) {
  auto* opts = new CommonOptions;  // lives as long as the process
  CLI::App* sub = app.add_subcommand("reduce", "reduce a program to its condition-action pairs and print them");
  addCommonOptions(sub, *opts);
  sub->callback([opts, &exitCode] {
    auto c = compileOrReport(*opts);
    if (!c) {
      exitCode = 1;
      return;
    }
    std::cout << printProgram(*c->program, c->sources);
    exitCode = 0;
  });
}

}  // namespace gapps::driver
