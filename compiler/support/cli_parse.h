// The command-line parse every gapps executable does (gapps, the co-simulation
// harness, gapps-gen, the reduction benchmark), with the project's exit codes:
// --help and --version print and exit 0, bad usage prints and exits 2 (CLI11's
// own codes for it are in the hundreds). An option or command that does not
// exist but is near one that does gets a "did you mean" (support/suggest.h).
// Header-only: for the targets that link CLI11 (and gapps_support).
#pragma once

#include <CLI/CLI.hpp>
#include <algorithm>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "support/suggest.h"

namespace gapps {

// After a failed parse, a line per argument that was not expected and is near
// what was: an option (`--all-field`) near one of its command's options, or a
// first argument near a command's name (`redcue`). Empty when none is near.
inline std::vector<std::string> nearMissHints(CLI::App& app) {
  std::vector<CLI::App*> parsed = app.get_subcommands();
  CLI::App* cmd = parsed.empty() ? &app : parsed.back();
  std::string who = app.get_name();
  if (size_t slash = who.rfind('/'); slash != std::string::npos) who = who.substr(slash + 1);
  if (cmd != &app) who += " " + cmd->get_name();
  // Options compared without their dashes (`-x` is not a near miss of `-h`).
  std::vector<std::string> options, written;
  for (const CLI::Option* o : cmd->get_options()) {
    for (const std::string& n : o->get_lnames()) options.push_back(n), written.push_back("--" + n);
    for (const std::string& n : o->get_snames()) options.push_back(n), written.push_back("-" + n);
  }
  std::vector<std::string> commands;
  for (const CLI::App* s : app.get_subcommands([](const CLI::App*) { return true; })) commands.push_back(s->get_name());
  std::vector<std::string> hints;
  std::vector<std::string> extras = app.remaining(true);
  for (const std::string& x : extras) {
    const bool option = x.size() > 1 && x[0] == '-' && !(x[1] >= '0' && x[1] <= '9');
    if (option) {
      const std::string name = x.substr(0, x.find('='));
      const size_t dashes = std::min(name.find_first_not_of('-'), name.size());
      std::vector<std::string> near;
      for (const std::string& n : nearestNames(name.substr(dashes), options))
        for (size_t k = 0; k < options.size(); ++k)
          if (options[k] == n && std::find(near.begin(), near.end(), written[k]) == near.end()) near.push_back(written[k]);
      if (near.size() > 3) near.resize(3);
      if (!near.empty()) hints.push_back(who + ": unknown option '" + name + "'; did you mean " + quotedList(near) + "?");
    } else if (parsed.empty() && !commands.empty()) {
      std::string near = didYouMean(x, commands);
      if (!near.empty()) hints.push_back(who + ": unknown command '" + x + "'" + near);
    }
  }
  return hints;
}

// Parses; nullopt to go on, or the code to exit with.
inline std::optional<int> parseCommandLine(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {  // --help, --help-all, --version
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::vector<std::string> hints = nearMissHints(app);
    if (hints.empty()) {
      app.exit(e);
    } else {
      for (const std::string& h : hints) std::cerr << h << "\n";
      std::cerr << "Run with --help for more information.\n";
    }
    return 2;
  }
  return std::nullopt;
}

}  // namespace gapps
