// writeFilesAtomically (compiler/output.h): all files or none, nothing left
// behind. The interrupted cases (signals, a kill in the middle of a write) are
// in tests/cli/interrupt.sh, which needs a process to kill.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "support/output.h"

namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Every name in dir, sorted: a leftover temporary would show here.
std::vector<std::string> names(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

class OutputTest : public ::testing::Test {
protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("gapps-output-test-" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(OutputTest, WritesEveryFileAndCreatesDirectories) {
  fs::path a = dir_ / "sub/deeper/a.v", b = dir_ / "sub/b.json";
  EXPECT_EQ(gapps::writeFilesAtomically({{a.string(), "module a;\n"}, {b.string(), "{}"}}), "");
  EXPECT_EQ(slurp(a), "module a;\n");
  EXPECT_EQ(slurp(b), "{}");
  EXPECT_EQ(names(dir_ / "sub"), (std::vector<std::string>{"b.json", "deeper"}));
  EXPECT_EQ(names(dir_ / "sub/deeper"), (std::vector<std::string>{"a.v"}));
}

TEST_F(OutputTest, ReplacesEarlierOutputsWhole) {
  fs::path a = dir_ / "a.v";
  ASSERT_EQ(gapps::writeFilesAtomically({{a.string(), std::string(100000, 'x')}}), "");
  ASSERT_EQ(gapps::writeFilesAtomically({{a.string(), "short"}}), "");
  EXPECT_EQ(slurp(a), "short");  // replaced, not overwritten in place (no tail of x's)
  EXPECT_EQ(names(dir_), (std::vector<std::string>{"a.v"}));
}

TEST_F(OutputTest, ATargetThatCannotBeReplacedChangesNothing) {
  fs::path a = dir_ / "a.v", b = dir_ / "a.json";
  ASSERT_EQ(gapps::writeFilesAtomically({{a.string(), "old v"}}), "");
  fs::create_directories(b);  // the second target is a directory: rename(2) would fail on it
  std::string err = gapps::writeFilesAtomically({{a.string(), "new v"}, {b.string(), "new json"}});
  EXPECT_NE(err.find("it is a directory"), std::string::npos) << err;
  EXPECT_EQ(slurp(a), "old v");  // the first file was not replaced either
  EXPECT_EQ(names(dir_), (std::vector<std::string>{"a.json", "a.v"}));
}

TEST_F(OutputTest, AnUncreatableDirectoryIsAnError) {
  fs::path blocker = dir_ / "file";
  ASSERT_EQ(gapps::writeFilesAtomically({{blocker.string(), "x"}}), "");
  std::string err = gapps::writeFilesAtomically({{(blocker / "a.v").string(), "y"}});
  EXPECT_NE(err.find("cannot create directory"), std::string::npos) << err;
  EXPECT_EQ(names(dir_), (std::vector<std::string>{"file"}));
}

}  // namespace
