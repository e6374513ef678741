// Running subprocesses: the one runner for every external program gapps starts
// (yosys, nextpnr-ice40, icepack, Verilator builds, the co-simulation harness).
//
// `gapps synth` and `gapps equiv` drive the EDA tools on emitted Verilog, and
// `gapps cosim` builds and runs Verilator models; every run goes through run().
// A tool's stdout and stderr go either to a log file of its own (never to the
// terminal) or, for the harness, to this process's; it runs in a given working
// directory so that its scripts can name files relatively, and the caller gets
// the exit status back. No shell is involved: arguments are passed as they are,
// so a path with spaces or quotes cannot change the command.
#pragma once

#include <string>
#include <vector>

namespace gapps::eda {

struct RunResult {
  bool started = false;  // false: the tool could not be executed (not on PATH, ...)
  int exitCode = -1;     // the tool's exit status; 128+N when killed by signal N
  int signal = 0;        // N when killed by signal N (exitCode is then 128+N), else 0
  double seconds = 0;    // wall-clock time of the run
  std::string error;     // why it did not start, empty otherwise
  bool ok() const { return started && exitCode == 0; }
};

struct RunOptions {
  // The child's working directory; empty: this process's.
  std::string cwd;
  // Where stdout and stderr go: appended to this file (created if needed; a
  // relative path is taken relative to `cwd`), with stdin from /dev/null, since
  // no tool gapps logs reads input. Empty: this process's stdin, stdout and
  // stderr are inherited (the harness prints its report to the user's terminal).
  std::string logPath;
};

// Runs argv (argv[0] looked up on PATH unless it contains a '/') as `o` says.
// Blocks until the child exits. Signals are left alone: the child is in this
// process's group, so a Ctrl-C reaches both, and one that kills the child is
// reported in RunResult::signal. Cost: one fork and exec, the child's run time.
RunResult run(const std::vector<std::string>& argv, const RunOptions& o);

// The same, output to `logPath` in `cwd`: what the EDA tools use.
inline RunResult run(const std::vector<std::string>& argv, const std::string& cwd, const std::string& logPath) {
  return run(argv, RunOptions{cwd, logPath});
}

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
