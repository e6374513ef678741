// Synthesis reports: yosys (and, for iCE40, nextpnr-ice40 and icepack) on the
// emitted Verilog of a program, one column per selector.
//
// The flows, run in one directory per selector (yosys logs go to files there):
//   generic  yosys: read_verilog M.v; synth -flatten -top M_core;
//            stat -json (cells by type); ltp -noff (depth: cells on the
//            longest path). synth's own abc step maps to simple gates and 2:1
//            muxes; nothing maps a second time (which would double both).
//   ice40    yosys: synth_ice40 -top M_core, stat -json, ltp -noff and the
//            netlist, from which the LUT depth (SB_LUT4 cells on the longest
//            path, SB_CARRY hops not counted) is computed here; then the full
//            synchronous module M in a wrapper that registers its inputs (so
//            every path through the core runs register to register):
//            synth_ice40 -top M_pnr, nextpnr-ice40 for each seed (Fmax =
//            median), and with a board file, icepack to a bitstream.
// The wrapper: with a board (--pcf), M's own ports on the board's pins, inputs
// registered once more; without one, a scan chain (scan_in shifts the input
// register, scan_load captures the outputs that scan_out shifts out), so that
// a module with more port bits than the package has pins still places.
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "eda/board.h"

namespace gapps::synth {

enum class Target { Generic, Ice40 };

// One emitted design: `dir` holds `<module>.v` with modules `<module>`
// (synchronous) and `<module>_core` (combinational); `ports` are <module>'s.
struct Design {
  std::string selector;  // "linear" or "log": the column label
  std::string dir;       // absolute
  std::string module;
  std::vector<HdlPort> ports;
  // Place and route this module instead of <module> (the serial top of
  // `--interface uart`, verilog/uart.h), with these ports, defined in these
  // files of `dir` besides <module>.v; empty: <module> itself.
  std::string pnrTop;
  std::vector<HdlPort> pnrPorts;
  std::vector<std::string> extraFiles;
};

struct Cells {
  std::map<std::string, long> byType;
  long total = 0;
  long count(const std::string& type) const;
  long countPrefix(const std::string& prefix) const;  // e.g. all SB_DFF* kinds
};

// The ends of ltp's longest path: net names as yosys gives them (a port bit
// such as "heading [3]", or an internal net).
struct PathEnds {
  std::string from, to;
};

struct GenericResult {
  Cells cells;
  int depth = 0;  // ltp -noff
  PathEnds path;
};

struct PnrSeed {
  int seed = 0;
  double fmaxMHz = 0;
  std::string log;
};

struct Ice40Result {
  Cells core;          // synth_ice40 -top M_core
  int lutDepth = 0;    // SB_LUT4 cells on the longest path of the core
  int levels = 0;      // ltp -noff of the core: every cell on the longest path
  PathEnds path;       // of that ltp path
  bool pnr = false;    // place and route was run
  std::string wrapper; // "direct" (board pins) or "scan"
  std::string top;     // the module placed in the wrapper: <module>, or Design::pnrTop
  Cells module;        // synth_ice40 -top M_pnr: the module in its wrapper
  std::vector<PnrSeed> seeds;
  double fmaxMHz = 0;  // median over the seeds
  std::string pcf;     // the module's pin file (direct wrapper), relative to dir
  std::string bitstream;  // relative to dir, when a board was given
};

struct Options {
  Target target = Target::Generic;
  bool pnr = true;             // ice40: place and route too
  std::string device = "hx8k"; // nextpnr-ice40 --<device>
  std::string package = "ct256";
  std::optional<Board> board;  // map to these pins and write a bitstream
  std::vector<int> seeds = {1, 2, 3};
  double freqMHz = 12;         // nextpnr's target (the placer's timing goal)
};

struct SelectorResult {
  std::string selector;
  std::string dir;
  std::optional<GenericResult> generic;
  std::optional<Ice40Result> ice40;
};

struct Report {
  std::string source;  // the .gapps file
  std::string module;
  size_t pairs = 0;
  bool optimized = false;          // -O: `pairs` are those of the optimised program
  std::string command;             // the command line that remakes the report (its deciding options)
  size_t pairsBeforeOptimize = 0;  // with -O: the reduced program's
  Options options;
  std::map<std::string, std::string> tools;    // tool -> version line
  std::map<std::string, std::string> scripts;  // script file name -> exact text
  std::vector<std::string> commands;           // each command line, in order, for one selector
  std::string workDir;
  bool workDirKept = true;
  std::vector<SelectorResult> selectors;
};

// Runs the flow of `opts.target` on one design; appends the scripts and the
// commands it ran to `rep` (the first design's only: the others differ in
// their directory alone). Returns "" on success, else a message that names the
// failing tool and its log.
std::string runDesign(const Design& d, const Options& opts, SelectorResult& out, Report& rep);

// The tool versions for `opts.target`, into rep.tools (one process per tool).
void recordTools(const Options& opts, Report& rep);

// The tools `opts.target` needs that are not on PATH.
std::vector<std::string> missingTools(const Options& opts);

// The report as text (a side-by-side table, then tools, scripts and logs), as
// JSON and as Markdown.
std::string formatText(const Report& r);
nlohmann::json toJson(const Report& r);
std::string formatMarkdown(const Report& r);

// Longest path counted in cells whose type is in `weighted` (each counts 1,
// every other cell 0) through the combinational cells of `module` in a yosys
// JSON netlist (write_json); flip-flops (types starting with SB_DFF or $_DFF,
// $dff) cut paths. Exposed for the unit tests. Sets *error on a malformed netlist.
int longestWeightedPath(const nlohmann::json& netlist, const std::string& module,
                        const std::vector<std::string>& weighted, std::string* error);

// Verilog of the P&R wrapper `<module>_pnr` around `<module>`.
std::string wrapperVerilog(const std::string& module, const std::vector<HdlPort>& ports, bool scan);

}  // namespace gapps::synth
