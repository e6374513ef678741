// The run-time file lookup: see data_dir.h. The build-tree fallback comes from
// sim/CMakeLists.txt (GAPPS_SOURCE_DIR, GAPPS_HARNESS_LIB) and is used only when
// no installed tree lies beside the executable.
#include "sim/data_dir.h"

#include <filesystem>
#include <system_error>

#if !defined(GAPPS_SOURCE_DIR) || !defined(GAPPS_HARNESS_LIB)
#error "sim/CMakeLists.txt passes GAPPS_SOURCE_DIR and GAPPS_HARNESS_LIB to gapps_sim"
#endif

namespace gapps::sim {

namespace fs = std::filesystem;

RuntimeFiles locateRuntimeFiles(const std::string& exe) {
  RuntimeFiles f;
  std::error_code ec;
  if (!exe.empty()) {
    // P/bin/gapps -> P; the installed tree is used whole or not at all.
    fs::path prefix = fs::path(exe).parent_path().parent_path();
    fs::path data = prefix / "share" / "gapps";
    fs::path lib = prefix / "lib" / "libgapps_harness.so";
    if (fs::exists(data / "sim" / "model.h", ec) && fs::exists(lib, ec)) {
      f.dataDir = data.lexically_normal().string();
      f.harnessLibrary = lib.lexically_normal().string();
      f.installed = true;
      return f;
    }
  }
  f.dataDir = GAPPS_SOURCE_DIR;
  f.harnessLibrary = GAPPS_HARNESS_LIB;
  return f;
}

const RuntimeFiles& runtimeFiles() {
  static const RuntimeFiles files = [] {
    std::error_code ec;
    fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    return locateRuntimeFiles(ec ? std::string() : exe.string());
  }();
  return files;
}

std::string installedPath(const std::string& relative) { return runtimeFiles().dataDir + "/" + relative; }

}  // namespace gapps::sim
