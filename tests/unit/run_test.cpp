// Unit tests of the one subprocess runner (eda.h, RunOptions) in the modes the
// EDA tests of synth_test.cpp do not cover: output inherited (how `gapps cosim`
// runs the harness) and a child killed by a signal; and of the run-time file
// lookup (sim/data_dir.h): an installed tree beside the executable, or the build.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "eda/eda.h"
#include "sim/data_dir.h"

namespace fs = std::filesystem;
using namespace gapps;

namespace {

struct TempDir {
  std::string path = eda::makeTempDir("gapps-run-test-");
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

// Runs `argv` with inherited output while this process's stdout and stderr go
// to `file`; restores them afterwards.
eda::RunResult runInherited(const std::vector<std::string>& argv, const std::string& cwd, const std::string& file) {
  std::fflush(stdout);
  std::fflush(stderr);
  int saved1 = ::dup(1), saved2 = ::dup(2);
  int fd = ::open(file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  ::dup2(fd, 1);
  ::dup2(fd, 2);
  ::close(fd);
  eda::RunOptions o;
  o.cwd = cwd;
  eda::RunResult r = eda::run(argv, o);
  ::dup2(saved1, 1);
  ::dup2(saved2, 2);
  ::close(saved1);
  ::close(saved2);
  return r;
}

void touch(const fs::path& p) {
  fs::create_directories(p.parent_path());
  std::ofstream(p.string()) << "x";
}

}  // namespace

TEST(Run, InheritedOutputReachesThisProcessesStdoutAndStderr) {
  TempDir t;
  ASSERT_FALSE(t.path.empty());
  eda::RunResult r = runInherited({"sh", "-c", "pwd; echo to-stderr >&2; exit 4"}, t.path, t.path + "/seen.txt");
  ASSERT_TRUE(r.started) << r.error;
  EXPECT_EQ(r.exitCode, 4);
  EXPECT_EQ(r.signal, 0);
  std::string seen = eda::readFile(t.path + "/seen.txt");
  EXPECT_NE(seen.find(fs::canonical(t.path).string()), std::string::npos) << seen;
  EXPECT_NE(seen.find("to-stderr"), std::string::npos) << seen;
  // No log file was made: the output went where this process's goes.
  EXPECT_EQ(std::distance(fs::directory_iterator(t.path), fs::directory_iterator()), 1);
}

TEST(Run, AChildKilledByASignalIsReportedAsSuch) {
  eda::RunResult r = eda::run({"sh", "-c", "kill -TERM $$"}, eda::RunOptions{});
  ASSERT_TRUE(r.started) << r.error;
  EXPECT_EQ(r.signal, SIGTERM);
  EXPECT_EQ(r.exitCode, 128 + SIGTERM);
  EXPECT_FALSE(r.ok());
  // An exit status of 128+N is not a signal.
  eda::RunResult e = eda::run({"sh", "-c", "exit 143"}, eda::RunOptions{});
  EXPECT_EQ(e.exitCode, 143);
  EXPECT_EQ(e.signal, 0);
}

TEST(Run, APathThatCannotBeExecutedIsNotStarted) {
  TempDir t;
  eda::RunResult r = eda::run({t.path + "/no-harness"}, eda::RunOptions{});
  EXPECT_FALSE(r.started);
  EXPECT_EQ(r.error, "cannot run '" + t.path + "/no-harness': No such file or directory");
}

TEST(RuntimeFiles, AnInstalledTreeBesideTheExecutableIsUsed) {
  TempDir t;
  const fs::path p = t.path;
  touch(p / "bin" / "gapps");
  touch(p / "lib" / "libgapps_harness.so");
  touch(p / "share" / "gapps" / "sim" / "model.h");
  sim::RuntimeFiles f = sim::locateRuntimeFiles((p / "bin" / "gapps").string());
  EXPECT_TRUE(f.installed);
  EXPECT_EQ(f.dataDir, (p / "share" / "gapps").string());
  EXPECT_EQ(f.harnessLibrary, (p / "lib" / "libgapps_harness.so").string());
}

TEST(RuntimeFiles, AnIncompleteTreeFallsBackToTheBuild) {
  TempDir t;
  const fs::path p = t.path;
  touch(p / "bin" / "gapps");
  touch(p / "share" / "gapps" / "sim" / "model.h");  // no harness library
  sim::RuntimeFiles f = sim::locateRuntimeFiles((p / "bin" / "gapps").string());
  EXPECT_FALSE(f.installed);
  EXPECT_EQ(f.dataDir, GAPPS_SOURCE_DIR);
  // The test executable runs from the build: the build's files, which exist.
  const sim::RuntimeFiles& self = sim::runtimeFiles();
  EXPECT_FALSE(self.installed);
  EXPECT_EQ(self.dataDir, GAPPS_SOURCE_DIR);
  EXPECT_TRUE(fs::exists(sim::installedPath("sim/model.h")));
  EXPECT_TRUE(fs::exists(sim::installedPath("hdl/gapps_sel_log.v")));
  EXPECT_EQ(self.harnessLibrary, f.harnessLibrary);
}
