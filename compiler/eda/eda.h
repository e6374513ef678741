// Running the external EDA tools (yosys, nextpnr-ice40, icepack) as subprocesses.
//
// `gapps synth` and `gapps equiv` drive these tools on emitted Verilog. Every
// run goes through run(): the tool's stdout and stderr go to a log file of its
// own (never to the terminal), it runs in a given working directory so that its
// scripts can name files relatively, and the caller gets the exit status back.
// No shell is involved: arguments are passed as they are, so a path with spaces
// or quotes cannot change the command.
#pragma once

#include <string>
#include <vector>

namespace gapps::eda {

struct RunResult {
  bool started = false;  // false: the tool could not be executed (not on PATH, ...)
  int exitCode = -1;     // the tool's exit status; 128+N when killed by signal N
  double seconds = 0;    // wall-clock time of the run
  std::string error;     // why it did not start, empty otherwise
  bool ok() const { return started && exitCode == 0; }
};

// Runs argv (argv[0] looked up on PATH) in directory `cwd`, stdin from
// /dev/null, stdout and stderr appended to `logPath` (created if needed; a
// relative path is taken relative to `cwd`). Blocks until the tool exits.
RunResult run(const std::vector<std::string>& argv, const std::string& cwd, const std::string& logPath);

// True when `tool` is an executable file in a directory of $PATH.
bool onPath(const std::string& tool);

// The first non-empty line a tool prints for `argv` (e.g. {"yosys", "-V"}),
// without trailing blanks; "unknown" when it cannot be run. Costs one process.
std::string versionLine(const std::vector<std::string>& argv);

// A fresh directory under $TMPDIR (or /tmp) whose name starts with `prefix`;
// empty on failure.
std::string makeTempDir(const std::string& prefix);

// The whole content of a file; sets *ok to false (when given) if it cannot be read.
std::string readFile(const std::string& path, bool* ok = nullptr);

// Median of a non-empty list (the mean of the two middle values for an even count).
double median(std::vector<double> v);

}  // namespace gapps::eda
