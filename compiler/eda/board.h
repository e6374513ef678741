// Boards: mapping the ports of an emitted module to the pins of a real board.
//
// A board is described by a pin constraint file (.pcf) of the ordinary kind
// (`set_io NAME PIN` lines, as nextpnr reads them) with two conventions:
//   - `set_io gpio[K] PIN` lines list the board's free pins, in the order the
//     mapping takes them (K = 0, 1, ...);
//   - any other `set_io NAME PIN` fixes a pin for a module port of that name
//     (`clk` on the board's oscillator, say); a multi-bit port's bits are
//     written `NAME[K]`;
// and three header comments: `# gapps board: NAME`, `# gapps device: DEV`,
// `# gapps package: PKG` (the nextpnr-ice40 device and package the board carries).
// mapPorts() assigns every port bit: fixed pins first by name, then the free
// pins in port order (each port's bits LSB first). A module with more port bits
// than the board has pins is an error that says how many are missing.
#pragma once

#include <string>
#include <vector>

#include "verilog/port.h"

namespace gapps {


struct BoardPin {
  std::string name;  // port name (or `gpio[K]` for a free pin)
  std::string pin;   // package pin, e.g. "J3"
  std::string note;  // the comment after the line, if any
};

struct Board {
  std::string file;
  std::string name;      // from `# gapps board:`, else the file name
  std::string device;    // from `# gapps device:`, may be empty
  std::string package;   // from `# gapps package:`, may be empty
  std::vector<BoardPin> fixed;  // pins tied to a port name
  std::vector<BoardPin> free;   // the gpio[K] pins, by K
};

// Reads a board file. Returns "" on success, else an error message
// `file:line: error: ...` (unreadable file, malformed set_io, gpio numbering
// with a gap, the same pin twice).
std::string loadBoard(const std::string& path, Board& out);

// Maps `ports` (in order) to the board's pins and writes the module's .pcf to
// *pcf. Returns "" on success, else an error naming the module, the number of
// port bits, and the number of pins the board has for them.
std::string mapPorts(const Board& b, const std::string& module, const std::vector<HdlPort>& ports, std::string* pcf);

}  // namespace gapps
