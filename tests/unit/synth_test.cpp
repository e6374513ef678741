// Unit tests of the synthesis support that runs without yosys: subprocesses
// (eda.h), board files and the port-to-pin mapping (board.h), the longest
// weighted path of a netlist and the P&R wrapper (synth.h), and the
// counterexample printer of `gapps equiv` (equiv.h). The flows themselves are
// tested end to end with the tools in tests/synth/*.sh.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "eda/board.h"
#include "eda/eda.h"
#include "eda/equiv.h"
#include "eda/synth.h"

namespace fs = std::filesystem;
using namespace gapps;
using nlohmann::json;

namespace {

std::string writeTemp(const std::string& dir, const std::string& name, const std::string& text) {
  std::string p = dir + "/" + name;
  std::ofstream(p) << text;
  return p;
}

struct TempDir {
  std::string path = eda::makeTempDir("gapps-synth-test-");
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

}  // namespace

TEST(Eda, RunsInItsDirectoryWithOutputToTheLog) {
  TempDir t;
  ASSERT_FALSE(t.path.empty());
  eda::RunResult r = eda::run({"sh", "-c", "pwd; echo to-stderr >&2; exit 3"}, t.path, "out.log");
  ASSERT_TRUE(r.started) << r.error;
  EXPECT_EQ(r.exitCode, 3);
  EXPECT_FALSE(r.ok());
  std::string log = eda::readFile(t.path + "/out.log");
  EXPECT_NE(log.find(fs::canonical(t.path).string()), std::string::npos) << log;
  EXPECT_NE(log.find("to-stderr"), std::string::npos) << log;
}

TEST(Eda, AMissingToolIsAnErrorNotACrash) {
  TempDir t;
  eda::RunResult r = eda::run({"gapps-no-such-tool-xyz"}, t.path, "x.log");
  EXPECT_FALSE(r.started);
  EXPECT_NE(r.error.find("cannot run 'gapps-no-such-tool-xyz'"), std::string::npos) << r.error;
  EXPECT_FALSE(eda::onPath("gapps-no-such-tool-xyz"));
  EXPECT_TRUE(eda::onPath("sh"));
}

TEST(Eda, Median) {
  EXPECT_EQ(eda::median({3, 1, 2}), 2);
  EXPECT_EQ(eda::median({10, 1, 7, 2}), 4.5);
  EXPECT_EQ(eda::median({5}), 5);
}

TEST(Board, TheHx8kBreakoutFile) {
  Board b;
  std::string err = loadBoard(std::string(GAPPS_SOURCE_DIR) + "/constraints/ice40-hx8k-breakout.pcf", b);
  ASSERT_EQ(err, "");
  EXPECT_EQ(b.name, "iCE40-HX8K Breakout Board (ICE40HX8K-B-EVN)");
  EXPECT_EQ(b.device, "hx8k");
  EXPECT_EQ(b.package, "ct256");
  EXPECT_EQ(b.free.size(), 69u);
  ASSERT_GE(b.fixed.size(), 1u);
  EXPECT_EQ(b.fixed[0].name, "clk");
  EXPECT_EQ(b.fixed[0].pin, "J3");
}

TEST(Board, MapsFixedPinsByNameAndTheRestInPortOrder) {
  TempDir t;
  std::string f = writeTemp(t.path, "b.pcf",
                            "# gapps board: Test board\n"
                            "set_io clk J3  # oscillator\n"
                            "set_io -nowarn error B5\n"
                            "set_io gpio[1] A2\nset_io gpio[0] A1\nset_io gpio[2] A3\nset_io gpio[3] A4\n");
  Board b;
  ASSERT_EQ(loadBoard(f, b), "");
  EXPECT_EQ(b.name, "Test board");
  ASSERT_EQ(b.free.size(), 4u);
  EXPECT_EQ(b.free[0].pin, "A1");  // ordered by index, not by line
  std::vector<HdlPort> ports{{"clk", 1, true}, {"rst", 1, true}, {"x", 2, true}, {"error", 1, false}};
  std::string pcf;
  ASSERT_EQ(mapPorts(b, "m", ports, &pcf), "");
  EXPECT_NE(pcf.find("set_io clk J3  # oscillator\n"), std::string::npos) << pcf;
  EXPECT_NE(pcf.find("set_io rst A1  # gpio[0]\n"), std::string::npos) << pcf;
  EXPECT_NE(pcf.find("set_io x[0] A2  # gpio[1]\n"), std::string::npos) << pcf;
  EXPECT_NE(pcf.find("set_io x[1] A3  # gpio[2]\n"), std::string::npos) << pcf;
  EXPECT_NE(pcf.find("set_io error B5\n"), std::string::npos) << pcf;
  EXPECT_EQ(pcf.find("A4"), std::string::npos) << pcf;

  ports.push_back({"y", 3, false});  // rst, x, y: 1 + 2 + 3 = 6 bits for 4 free pins
  std::string e = mapPorts(b, "m", ports, &pcf);
  EXPECT_NE(e.find("module 'm' has 8 port bits, 6 of them to place on free pins, but board 'Test board'"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("has 4 free pins: 2 too many"), std::string::npos) << e;
}

TEST(Board, MalformedFilesAreLocatedErrors) {
  TempDir t;
  Board b;
  auto load = [&](const std::string& text) { return loadBoard(writeTemp(t.path, "x.pcf", text), b); };
  EXPECT_NE(load("set_io clk\n").find("x.pcf:1: error: expected 'set_io NAME PIN'"), std::string::npos);
  EXPECT_NE(load("set_io a A1\nset_io b A1\n").find("x.pcf:2: error: pin 'A1' is already assigned on line 1"),
            std::string::npos);
  EXPECT_NE(load("set_io a A1\nset_io a A2\n").find("x.pcf:2: error: 'a' is assigned twice"), std::string::npos);
  EXPECT_NE(load("set_io gpio[0] A1\nset_io gpio[2] A2\n").find("skip gpio[1]"), std::string::npos);
  EXPECT_NE(load("set_location x 1 2 3\n").find("x.pcf:1: error: expected 'set_io NAME PIN', found 'set_location'"),
            std::string::npos);
  EXPECT_NE(loadBoard(t.path + "/none.pcf", b).find("cannot read the board file"), std::string::npos);
}

// A netlist in yosys's write_json form: a -> LUT l1 -> CARRY c -> LUT l2 -> y,
// and a flip-flop q whose output feeds LUT l3 -> z; l3 also reads a.
static json netlist() {
  auto cell = [](const std::string& type, json dirs, json conns) {
    return json{{"type", type}, {"port_directions", dirs}, {"connections", conns}};
  };
  json cells = {
      {"l1", cell("SB_LUT4", {{"I0", "input"}, {"O", "output"}}, {{"I0", {2}}, {"O", {3}}})},
      {"c", cell("SB_CARRY", {{"I0", "input"}, {"CI", "input"}, {"CO", "output"}},
                 {{"I0", {3}}, {"CI", json::array({"0"})}, {"CO", {4}}})},
      {"l2", cell("SB_LUT4", {{"I0", "input"}, {"I1", "input"}, {"O", "output"}},
                  {{"I0", {4}}, {"I1", {3}}, {"O", {5}}})},
      {"q", cell("SB_DFF", {{"D", "input"}, {"C", "input"}, {"Q", "output"}}, {{"D", {5}}, {"C", {9}}, {"Q", {6}}})},
      {"l3", cell("SB_LUT4", {{"I0", "input"}, {"I1", "input"}, {"O", "output"}},
                  {{"I0", {6}}, {"I1", {2}}, {"O", {7}}})},
  };
  return json{{"modules", {{"m", {{"cells", cells}}}}}};
}

TEST(Synth, LongestWeightedPathCountsOnlyTheWeightedCellsAndStopsAtFlipFlops) {
  std::string err;
  json n = netlist();
  EXPECT_EQ(synth::longestWeightedPath(n, "m", {"SB_LUT4"}, &err), 2);  // l1, (c), l2
  EXPECT_EQ(err, "");
  EXPECT_EQ(synth::longestWeightedPath(n, "m", {"SB_LUT4", "SB_CARRY"}, &err), 3);
  // a loop through combinational cells is reported, not followed forever
  n["modules"]["m"]["cells"]["l1"]["connections"]["I0"] = {5};
  synth::longestWeightedPath(n, "m", {"SB_LUT4"}, &err);
  EXPECT_NE(err.find("combinational loop"), std::string::npos);
  err.clear();
  synth::longestWeightedPath(n, "other", {"SB_LUT4"}, &err);
  EXPECT_NE(err.find("no module 'other'"), std::string::npos);
}

TEST(Synth, LongestWeightedPathOfALongChain) {
  // A chain of 20000 LUTs (as long as the linear selector's at n = 1024 has
  // cells), named so that the search starts at its far end and walks the whole
  // chain back in one depth-first descent.
  json cells = json::object();
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    char name[16];
    std::snprintf(name, sizeof name, "l%06d", n - 1 - i);
    cells[name] = {{"type", "SB_LUT4"},
                   {"port_directions", {{"I0", "input"}, {"O", "output"}}},
                   {"connections", {{"I0", {i + 2}}, {"O", {i + 3}}}}};
  }
  json net{{"modules", {{"m", {{"cells", cells}}}}}};
  std::string err;
  EXPECT_EQ(synth::longestWeightedPath(net, "m", {"SB_LUT4"}, &err), n);
  EXPECT_EQ(err, "");
}

TEST(Synth, WrapperNamesNeverCollideWithPorts) {
  std::vector<HdlPort> ports{{"clk", 1, true}, {"rst", 1, true}, {"pnr_x", 4, true}, {"y", 2, false}};
  std::string v = synth::wrapperVerilog("m", ports, false);
  EXPECT_NE(v.find("module m_pnr ("), std::string::npos);
  EXPECT_NE(v.find("reg  [3:0] pnr__pnr_x;"), std::string::npos) << v;  // one more underscore
  EXPECT_NE(v.find("pnr__pnr_x <= pnr_x;"), std::string::npos) << v;
  EXPECT_NE(v.find("assign y = pnr__y;"), std::string::npos) << v;
  std::string s = synth::wrapperVerilog("m", ports, true);
  EXPECT_NE(s.find("input  wire scan_in"), std::string::npos);
  EXPECT_NE(s.find("pnr__in <= {pnr__in[2:0], scan_in};"), std::string::npos) << s;  // 4 input bits
  EXPECT_NE(s.find("pnr__out <= scan_load ? {pnr__y} : {pnr__out[0:0], 1'b0};"), std::string::npos) << s;
  EXPECT_NE(s.find("assign scan_out = pnr__out[1];"), std::string::npos) << s;
}

TEST(Equiv, CounterexamplesPrintSignedPortsSigned) {
  equiv::Check c;
  c.kind = equiv::Kind::Core;
  c.refuted = true;
  c.counterexample = {{0, "x", "65535", 0}, {0, "b", "1", 0}, {0, "y", "65386", 1}, {0, "y", "65486", 2},
                      {0, "e", "0", 1},     {0, "e", "0", 2}, {0, "trigger", "1", 0}};
  equiv::Side a{"linear", "a.v"}, b{"log", "b.v"};
  std::map<std::string, equiv::PortInfo> ports{{"x", {16, true}}, {"y", {16, true}}, {"b", {1, false}}};
  std::string s = equiv::formatCounterexample(c, a, b, &ports);
  EXPECT_NE(s.find("inputs: x=-1 b=1\n"), std::string::npos) << s;
  EXPECT_NE(s.find("differs: y: linear -150, log -50\n"), std::string::npos) << s;
  EXPECT_EQ(s.find("e:"), std::string::npos) << s;  // equal outputs are not listed
  std::string u = equiv::formatCounterexample(c, a, b);
  EXPECT_NE(u.find("values unsigned"), std::string::npos) << u;
  EXPECT_NE(u.find("y: linear 65386, log 65486"), std::string::npos) << u;
}
