// Replays every input the fuzzer once crashed on (tests/fuzz/regressions/)
// through the fuzz harness (fuzz/fuzz_harness.h), in every build: the harness
// aborts on a broken invariant, and the ASan/UBSan build (`make test-asan`)
// catches the memory and undefined-behaviour bugs these inputs found. Each
// input must also finish well within the fuzzer's own limit of 10 s.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "../../fuzz/fuzz_harness.h"

namespace fs = std::filesystem;

namespace {

std::vector<fs::path> regressions() {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(fs::path(GAPPS_SOURCE_DIR) / "tests/fuzz/regressions"))
    if (e.is_regular_file()) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

TEST(FuzzRegressions, EveryInputReplaysCleanly) {
  auto files = regressions();
  ASSERT_FALSE(files.empty()) << "tests/fuzz/regressions/ is empty or missing";
  for (const fs::path& f : files) {
    SCOPED_TRACE(f.filename().string());
    std::ifstream in(f, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    std::string data = ss.str();
    auto t0 = std::chrono::steady_clock::now();
    gapps::fuzz::runOne(reinterpret_cast<const uint8_t*>(data.data()), data.size());
    double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_LT(secs, 10.0);
  }
}

// The harness's own checks must be able to fail: an error without a location
// is caught (this is what keeps "every error is located" from being vacuous).
TEST(FuzzRegressions, HarnessCatchesAnUnlocatedError) {
  gapps::Compilation c;
  c.sources.add("x.gapps", "(x)");
  EXPECT_DEATH(gapps::fuzz::checkLocated(c, gapps::Loc{}, "unlocated"), "an error without a location");
  EXPECT_DEATH(gapps::fuzz::checkLocated(c, gapps::Loc{0, 1, 1, 99}, "outside"), "a location outside its file");
}

}  // namespace

// Programs with state through the harness (the vector has their states too,
// and every next value must lie in its state's type): the seed the fuzzer
// starts from and the examples.
TEST(FuzzRegressions, ProgramsWithStateReplay) {
  for (const char* rel : {"fuzz/corpus/state.gapps", "rules/line_follower.gapps", "rules/door.gapps"}) {
    SCOPED_TRACE(rel);
    std::ifstream in(fs::path(GAPPS_SOURCE_DIR) / rel, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    const std::string data = ss.str();
    ASSERT_FALSE(data.empty());
    // Both of the harness's modes: it takes --strict from the input's length.
    gapps::fuzz::runOne(reinterpret_cast<const uint8_t*>(data.data()), data.size());
    const std::string more = data + " ";
    gapps::fuzz::runOne(reinterpret_cast<const uint8_t*>(more.data()), more.size());
  }
}
