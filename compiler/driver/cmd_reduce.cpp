// `gapps reduce FILE`: the reduced program on stdout (see printProgram).
#include <iostream>

#include "driver/commands.h"
#include "ir/flatten.h"

namespace gapps::driver {

void registerReduce(CLI::App& app, int& exitCode) {
  // Shared with the callback, which the App owns: freed when the App is.
  auto opts = std::make_shared<CommonOptions>();
  auto optimize = std::make_shared<bool>(false);
  auto flat = std::make_shared<bool>(false);
  auto print = std::make_shared<PrintOptions>();
  CLI::App* sub = app.add_subcommand("reduce", "reduce a program to its condition-action pairs and print them");
  addCommonOptions(sub, *opts);
  sub->add_flag("-O,--optimize", *optimize, "print the program -O makes (dead pairs and implied conjuncts dropped)");
  sub->add_flag("--flat", *flat,
                "print the flat list of a factored program: every combination of every product's parts, in "
                "LANGUAGE.md's order (the indices `gapps eval` gives), subject to --max-pairs");
  sub->add_flag("--all-fields", print->allFields,
                "show every field of each pair, `_` where the pair leaves it unset (default: the fields it sets)");
  sub->callback([opts, optimize, flat, print, &exitCode] {
    CompiledProgram c = compileOrReport(*opts, *optimize);
    if (!c.ok()) {
      exitCode = 1;
      return;
    }
    if (*flat) {
      Program listed;
      std::string why;
      if (!flattenProgram(c.design(), opts->maxPairs, &listed, &why)) {
        std::cerr << opts->file << ": error: " << why << "\n" << failureEpilogue(1);
        exitCode = 1;
        return;
      }
      std::cout << printProgram(listed, c.sources(), *print);
      exitCode = 0;
      return;
    }
    std::cout << printProgram(c.design(), c.sources(), *print);
    exitCode = 0;
  });
}

}  // namespace gapps::driver
