// Where gapps finds the files it needs at run time (the co-simulation harness
// library, the headers a Verilator model compiles against, hdl/, constraints/):
// in the installed tree beside the executable, else in the build it came from.
//
// Installed layout (`cmake --install build --prefix P`, CMakeLists.txt):
//   P/bin/gapps
//   P/lib/libgapps_harness.so
//   P/share/gapps/sim/model.h, P/share/gapps/hdl/, P/share/gapps/constraints/
// The prefix is found from /proc/self/exe (P/bin/gapps -> P), so an installed
// tree can be moved as a whole. When the executable has no such tree beside it
// (it runs from a build directory), the paths are the build's: its source
// directory and its harness library, compiled in by sim/CMakeLists.txt.
#pragma once

#include <string>

namespace gapps::sim {

struct RuntimeFiles {
  std::string dataDir;         // holds sim/model.h, hdl/, constraints/
  std::string harnessLibrary;  // the shared harness a model links
  bool installed = false;      // the installed tree (else the build tree)
};

// Decided once per process (one readlink and a few stat calls) and cached.
const RuntimeFiles& runtimeFiles();

// The lookup runtimeFiles() makes, for an executable at `exe`: the installed
// tree beside it if it is complete, else the build's paths.
RuntimeFiles locateRuntimeFiles(const std::string& exe);

// runtimeFiles().dataDir + "/" + relative, e.g. installedPath("hdl").
std::string installedPath(const std::string& relative);

}  // namespace gapps::sim
