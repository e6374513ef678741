// Building (or finding in the cache) the Verilator model of one design with the
// co-simulation harness linked in: what `gapps cosim` runs.
//
// A model is an executable built by
//   verilator --cc --exe --build -O3 --x-assign fast --x-initial fast --noassert
// from the design's Verilog, the wrapper, the glue and the configuration that
// sim/glue.h generates, linked with the shared harness library (gapps_harness:
// sim/harness.cpp and the compiler library with the reference evaluator), both
// found through sim/data_dir.h: the installed tree, or this build.
// Builds are cached by content: the key hashes the Verilog, the generated
// sources, sim/model.h (the seam to the harness), the harness library's path,
// the Verilator and compiler versions, every flag and the gapps version, so an
// unchanged design starts at once and a changed one rebuilds; the harness and
// evaluator are loaded from this build at run time, so changing them rebuilds
// nothing. Tracing (--trace) is part of the key: waveform models are separate
// entries.
//
// Cache layout (DIR from --cache-dir, $GAPPS_CACHE_DIR, $XDG_CACHE_HOME/gapps/cosim
// or ~/.cache/gapps/cosim):
//   DIR/model-<key>/    harness (the executable), the sources, build.log
//   DIR/runtime-<key>/  Verilator's runtime objects (verilated.o, ...), built by the
//                       first model and linked by the later ones: they are the
//                       bulk of a small model's compile time
//   DIR/build-*         a build in progress, or a failed one kept for its log
// Entries are published by rename(2), so concurrent runs never see a partial
// entry and two runs building the same key both succeed. The least recently
// used entries beyond kMaxModels are removed.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "sim/glue.h"

namespace gapps::sim {

struct ModelRequest {
  std::string module;        // the design's top module (for messages)
  std::string label;         // e.g. "log selector", for messages
  std::string verilog;       // the design's text
  std::string wrapperModule;
  std::string wrapper, glue, config;  // sim/glue.h
  bool trace = false;
  bool givenVerilog = false;  // a user's file: Verilator warnings are not fatal
  bool rebuild = false;       // ignore a cached entry
  int jobs = 2;               // make -j
  std::string cacheDir;       // empty: the default
  // More C++ sources compiled into the model (a plant: name in the build
  // directory, text) and more headers its key covers (paths): both part of the key.
  std::vector<std::pair<std::string, std::string>> extraSources;
  std::vector<std::string> keyFiles;
};

// A request for the model of `verilog` with the wrapper and glue of `src`; the
// caller sets the cache options and the rest.
inline ModelRequest requestFor(const std::string& module, const std::string& label, const std::string& verilog,
                               const ModelSources& src) {
  ModelRequest r;
  r.module = module;
  r.label = label;
  r.verilog = verilog;
  r.wrapperModule = src.wrapperModule;
  r.wrapper = src.wrapper;
  r.glue = src.glue;
  r.config = src.config;
  return r;
}

// The cache directory to use: `requested` if given, else the default above.
std::string cosimCacheDir(const std::string& requested);

// Finds or builds the model; returns the harness executable's path, or "" with
// *err set (the message names the build log). Progress goes to stderr.
std::string ensureModel(const ModelRequest& r, std::string* err);

}  // namespace gapps::sim
