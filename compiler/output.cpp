// Atomic output: see output.h.
#include "output.h"

#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace gapps {

namespace fs = std::filesystem;

std::string writeFilesAtomically(const std::vector<OutputFile>& files) {
  std::vector<std::string> temps;
  auto cleanup = [&] {
    for (const auto& t : temps) std::remove(t.c_str());
  };
  for (const OutputFile& f : files) {
    fs::path p(f.path);
    std::error_code ec;
    if (p.has_parent_path()) fs::create_directories(p.parent_path(), ec);
    if (ec) {
      cleanup();
      return fmt::format("cannot create directory '{}': {}", p.parent_path().string(), ec.message());
    }
    std::string tmp = fmt::format("{}.tmp.{}", f.path, static_cast<long>(getpid()));
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) {
      cleanup();
      return fmt::format("cannot write '{}': {}", tmp, std::strerror(errno));
    }
    temps.push_back(tmp);
    out << f.content;
    out.close();
    if (!out) {
      cleanup();
      return fmt::format("cannot write '{}': {}", tmp, std::strerror(errno));
    }
  }
  for (size_t i = 0; i < files.size(); ++i) {
    if (std::rename(temps[i].c_str(), files[i].path.c_str()) != 0) {
      std::string err = fmt::format("cannot rename '{}' to '{}': {}", temps[i], files[i].path, std::strerror(errno));
      cleanup();
      return err;
    }
  }
  return "";
}

}  // namespace gapps
