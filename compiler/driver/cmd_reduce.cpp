// `gapps reduce FILE`: the reduced program on stdout (see printProgram).
#include <iostream>

#include "analysis/optimize.h"
#include "driver/commands.h"

namespace gapps::driver {

void registerReduce(CLI::App& app, int& exitCode) {
  // Shared with the callback, which the App owns: freed when the App is.
  auto opts = std::make_shared<CommonOptions>();
  static bool optimize = false;
  CLI::App* sub = app.add_subcommand("reduce", "reduce a program to its condition-action pairs and print them");
  addCommonOptions(sub, *opts);
  sub->add_flag("-O,--optimize", optimize, "print the program -O makes (dead pairs and implied conjuncts dropped)");
  sub->callback([opts, &exitCode] {
    auto c = compileOrReport(*opts);
    if (!c) {
      exitCode = 1;
      return;
    }
    if (optimize) *c->program = optimizeProgram(*c->program, CheckOptions{});
    std::cout << printProgram(*c->program, c->sources);
    exitCode = 0;
  });
}

}  // namespace gapps::driver
