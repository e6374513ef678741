// A port of an emitted Verilog module, as the backend made it: the typed port
// list the driver, the co-simulation harness, the synthesis wrapper and the board
// mapping take from the backend (EmitResult::ports), never from re-read JSON.
#pragma once

#include <string>
#include <utility>

namespace gapps {

struct HdlPort {
  HdlPort() = default;
  HdlPort(std::string n, int w, bool input, bool sgn = false, std::string source = "")
      : name(std::move(n)), width(w), isInput(input), isSigned(sgn), sourceName(std::move(source)) {}

  std::string name;         // the Verilog name (VerilogNames)
  int width = 1;
  bool isInput = true;
  bool isSigned = false;
  std::string sourceName;   // the program's name for it; "" for clk, rst and error
};

}  // namespace gapps
