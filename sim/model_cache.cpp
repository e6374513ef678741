// The co-simulation model cache: see model_cache.h.
//
// The harness library (a shared library holding the harness and the compiler
// library) and the directory of sim/model.h come from sim/data_dir.h; the C++
// compiler CMake used, the sanitizer flags of a GAPPS_SANITIZE build and the
// gapps version from sim/CMakeLists.txt. A model links the harness library by
// path, with an rpath to it, so it always runs this installation's (or build's)
// harness and evaluator: they are not part of the cache key, and a change to
// them rebuilds no model. The seam between the model and the harness is
// sim/model.h, whose text is part of the key.
#include "sim/model_cache.h"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <vector>

#include "eda/eda.h"
#include "support/output.h"
#include "sim/data_dir.h"
#include "sim/hash.h"

#if !defined(GAPPS_VERSION) || !defined(GAPPS_SIM_LINK_EXTRA) || !defined(GAPPS_SIM_CXX)
#error "sim/CMakeLists.txt passes GAPPS_VERSION, GAPPS_SIM_LINK_EXTRA and GAPPS_SIM_CXX to gapps_sim"
#endif

namespace gapps::sim {

namespace fs = std::filesystem;

namespace {

constexpr size_t kMaxModels = 64;
const char* const kCacheFormat = "gapps-cosim-model-2";

// The directory of model.h, which the model's glue includes (-I).
std::string simIncludeDir() { return installedPath("sim"); }

std::vector<std::string> splitWords(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  std::string w;
  while (in >> w) out.push_back(w);
  return out;
}

std::string joinWords(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& w : v) s += (s.empty() ? "" : " ") + w;
  return s;
}

// The libraries and flags a model links after its own objects, in link order.
std::vector<std::string> linkItems() {
  const std::string lib = runtimeFiles().harnessLibrary;
  std::vector<std::string> v = {lib, "-Wl,-rpath," + fs::path(lib).parent_path().string()};
  for (const std::string& w : splitWords(GAPPS_SIM_LINK_EXTRA)) v.push_back(w);
  return v;
}

const char* cxxFlags() { return "-std=gnu++17"; }

// The runtime object names (without .o) listed in Verilator's Vdut_classes.mk.
std::vector<std::string> globalObjects(const std::string& classesMk) {
  std::vector<std::string> out;
  std::istringstream in(classesMk);
  std::string line;
  bool inList = false;
  while (std::getline(in, line)) {
    if (line.rfind("VM_GLOBAL_FAST +=", 0) == 0 || line.rfind("VM_GLOBAL_SLOW +=", 0) == 0) {
      inList = true;
      continue;
    }
    if (!inList) continue;
    std::vector<std::string> w = splitWords(line);
    if (w.empty()) {
      inList = false;
      continue;
    }
    for (const std::string& x : w)
      if (x != "\\") out.push_back(x);
  }
  return out;
}

std::string tailOfFile(const std::string& path, size_t lines) {
  std::string text = eda::readFile(path);
  std::vector<std::string> all;
  std::istringstream in(text);
  std::string l;
  while (std::getline(in, l)) all.push_back(l);
  std::string s;
  for (size_t i = all.size() > lines ? all.size() - lines : 0; i < all.size(); ++i) s += "    " + all[i] + "\n";
  return s;
}

bool isExecutable(const std::string& p) { return ::access(p.c_str(), X_OK) == 0; }

// A fresh directory name under dir; the pid and a clock reading keep
// concurrent runs apart.
std::string freshDir(const std::string& dir, const std::string& prefix) {
  auto t = std::chrono::steady_clock::now().time_since_epoch().count();
  return fmt::format("{}/{}{}-{:x}", dir, prefix, ::getpid(), static_cast<unsigned long long>(t));
}

// Publishes `from` as `to`; if another run published `to` first, that one is
// kept (same key, same content) and `from` removed.
bool publish(const std::string& from, const std::string& to) {
  std::error_code ec;
  fs::rename(from, to, ec);
  if (!ec) return true;
  if (fs::exists(to)) {
    fs::remove_all(from, ec);
    return true;
  }
  return false;
}

void touch(const std::string& p) {
  std::error_code ec;
  fs::last_write_time(p, fs::file_time_type::clock::now(), ec);
}

// Removes the least recently used model entries beyond kMaxModels, and build
// directories older than a day (failed builds kept for their logs).
void trimCache(const std::string& dir) {
  std::error_code ec;
  std::vector<std::pair<fs::file_time_type, fs::path>> models;
  auto now = fs::file_time_type::clock::now();
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    std::string name = e.path().filename().string();
    auto t = fs::last_write_time(e.path(), ec);
    if (ec) continue;
    if (name.rfind("model-", 0) == 0) models.push_back({t, e.path()});
    if (name.rfind("build-", 0) == 0 && now - t > std::chrono::hours(24)) fs::remove_all(e.path(), ec);
  }
  if (models.size() <= kMaxModels) return;
  std::sort(models.begin(), models.end());
  for (size_t i = 0; i + kMaxModels < models.size(); ++i) fs::remove_all(models[i].second, ec);
}

}  // namespace

std::string cosimCacheDir(const std::string& requested) {
  std::string d = requested;
  if (d.empty())
    if (const char* e = std::getenv("GAPPS_CACHE_DIR"); e && *e) d = e;
  if (d.empty())
    if (const char* e = std::getenv("XDG_CACHE_HOME"); e && *e) d = std::string(e) + "/gapps/cosim";
  if (d.empty())
    if (const char* e = std::getenv("HOME"); e && *e) d = std::string(e) + "/.cache/gapps/cosim";
  if (d.empty()) d = fmt::format("/tmp/gapps-cosim-cache-{}", ::getuid());
  std::error_code ec;
  fs::path abs = fs::absolute(d, ec);
  return ec ? d : abs.lexically_normal().string();
}

std::string ensureModel(const ModelRequest& r, std::string* err) {
  const std::string dir = cosimCacheDir(r.cacheDir);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) {
    *err = fmt::format("cannot create the cache directory '{}': {}", dir, ec.message());
    return "";
  }
  for (const std::string& f : {runtimeFiles().harnessLibrary, simIncludeDir() + "/model.h"})
    if (!fs::exists(f)) {
      *err = fmt::format("'{}' is missing: gapps is neither installed with its run-time files nor run from its build", f);
      return "";
    }
  if (!eda::onPath("verilator")) {
    *err = "verilator is not on PATH (Debian package verilator)";
    return "";
  }
  // Two processes (about 0.1 s): a new Verilator or compiler means new objects.
  const std::string verilatorVersion = eda::versionLine({"verilator", "--version"});
  const std::string cxxVersion = eda::versionLine({GAPPS_SIM_CXX, "--version"});
  const std::vector<std::string> link = linkItems();

  // The runtime objects depend on Verilator, the compiler, the flags and tracing only.
  ContentHash rt;
  rt.add(kCacheFormat).add(verilatorVersion).add(GAPPS_SIM_CXX).add(cxxVersion).add(cxxFlags()).add(uint64_t{r.trace});
  const std::string rtDir = dir + "/runtime-" + rt.hex();
  std::vector<std::string> rtObjects;
  if (fs::exists(rtDir + "/objects")) {
    for (const std::string& o : splitWords(eda::readFile(rtDir + "/objects"))) rtObjects.push_back(rtDir + "/" + o + ".o");
    for (const std::string& o : rtObjects)
      if (!fs::exists(o)) rtObjects.clear();
  }

  ContentHash key;
  key.add(kCacheFormat).add(GAPPS_VERSION).add(verilatorVersion).add(GAPPS_SIM_CXX).add(cxxVersion).add(cxxFlags());
  key.add(r.verilog).add(r.wrapperModule).add(r.wrapper).add(r.glue).add(r.config);
  key.add(uint64_t{r.trace}).add(uint64_t{r.givenVerilog});
  for (const std::string& l : link) key.add(l);
  key.addFile(simIncludeDir() + "/model.h");
  for (const auto& [name, text] : r.extraSources) key.add(name).add(text);
  for (const std::string& f : r.keyFiles) key.addFile(f);
  const std::string entry = dir + "/model-" + key.hex();
  const std::string harness = entry + "/harness";
  if (!r.rebuild && isExecutable(harness)) {
    touch(entry);
    return harness;
  }

  const std::string build = freshDir(dir, "build-");
  std::vector<OutputFile> sources = {{build + "/dut.v", r.verilog},
                                     {build + "/wrapper.v", r.wrapper},
                                     {build + "/glue.cpp", r.glue},
                                     {build + "/model.vlt", r.config}};
  for (const auto& [name, text] : r.extraSources) sources.push_back({build + "/" + name, text});
  std::string werr = writeFilesAtomically(sources);
  if (!werr.empty()) {
    *err = werr;
    return "";
  }
  std::vector<std::string> ldflags = link;
  std::string makeflags = fmt::format("CXX={} LINK={}", GAPPS_SIM_CXX, GAPPS_SIM_CXX);
  if (!rtObjects.empty()) {
    // Link the cached runtime instead of compiling it again.
    makeflags += " VM_GLOBAL_FAST= VM_GLOBAL_SLOW=";
    ldflags.insert(ldflags.begin(), rtObjects.begin(), rtObjects.end());
  }
  std::vector<std::string> argv = {"verilator", "--cc", "--exe", "--build", "-O3", "--x-assign", "fast",
                                   "--x-initial", "fast", "--noassert"};
  if (r.trace) argv.push_back("--trace");
  if (r.givenVerilog) argv.push_back("-Wno-fatal");
  for (const char* a : {"--prefix", "Vdut", "--top-module"}) argv.push_back(a);
  argv.push_back(r.wrapperModule);
  for (const char* a : {"-Mdir", "obj", "-o", "harness", "-j"}) argv.push_back(a);
  argv.push_back(std::to_string(std::max(1, r.jobs)));
  argv.push_back("-CFLAGS");
  argv.push_back(fmt::format("{} -I{}", cxxFlags(), simIncludeDir()));
  argv.push_back("-LDFLAGS");
  argv.push_back(joinWords(ldflags));
  argv.push_back("-MAKEFLAGS");
  argv.push_back(makeflags);
  for (const char* a : {"model.vlt", "dut.v", "wrapper.v", "glue.cpp"}) argv.push_back(a);
  for (const auto& src : r.extraSources) argv.push_back(src.first);

  std::cerr << fmt::format("gapps cosim: building the Verilator model of '{}' ({}){}; log in {}/build.log\n",
                           r.module, r.label, rtObjects.empty() ? ", with Verilator's runtime" : "", build);
  {
    // The command first in the build's log (the run appends to it), so that what
    // the model was built with (the speed flags, --trace or not) can be read back.
    std::ofstream log(build + "/build.log", std::ios::app);
    log << "$ " << joinWords(argv) << "\n";
  }
  eda::RunResult run = eda::run(argv, build, "build.log");
  if (!run.ok() || !isExecutable(build + "/obj/harness")) {
    *err = run.started ? fmt::format("the Verilator build failed (exit {}); the end of {}/build.log:\n{}",
                                     run.exitCode, build, tailOfFile(build + "/build.log", 25))
                       : run.error;
    return "";
  }
  std::cerr << fmt::format("gapps cosim: built in {:.1f} s\n", run.seconds);

  if (rtObjects.empty()) {
    // Keep this build's runtime objects for the next models.
    std::vector<std::string> names = globalObjects(eda::readFile(build + "/obj/Vdut_classes.mk"));
    std::string rtBuild = freshDir(dir, "build-runtime-");
    fs::create_directories(rtBuild, ec);
    bool ok = !ec && !names.empty();
    for (const std::string& n : names) {
      if (!ok) break;
      fs::copy_file(build + "/obj/" + n + ".o", rtBuild + "/" + n + ".o", ec);
      ok = !ec;
    }
    std::string list;
    for (const std::string& n : names) list += n + "\n";
    if (ok) ok = writeFilesAtomically({{rtBuild + "/objects", list}}).empty();
    if (!ok || !publish(rtBuild, rtDir)) fs::remove_all(rtBuild, ec);
  }
  // The entry keeps the executable, the sources and the log; the objects go.
  fs::rename(build + "/obj/harness", build + "/harness", ec);
  if (!ec) fs::remove_all(build + "/obj", ec);
  if (ec || !publish(build, entry)) {
    *err = fmt::format("cannot publish the model in the cache directory '{}'", dir);
    return "";
  }
  trimCache(dir);
  return harness;
}

}  // namespace gapps::sim
