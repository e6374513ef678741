// The command-line parse every gapps executable does (gapps, the co-simulation
// harness, gapps-gen, the reduction benchmark), with the project's exit codes:
// --help and --version print and exit 0, bad usage prints and exits 2 (CLI11's
// own codes for it are in the hundreds). Header-only: for the targets that link
// CLI11.
#pragma once

#include <CLI/CLI.hpp>
#include <optional>

namespace gapps {

// Parses; nullopt to go on, or the code to exit with.
inline std::optional<int> parseCommandLine(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {  // --help, --help-all, --version
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }
  return std::nullopt;
}

}  // namespace gapps
