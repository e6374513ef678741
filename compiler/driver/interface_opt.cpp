// The --interface options: see interface_opt.h.
#include "driver/interface_opt.h"

#include <fmt/format.h>

#include <cstdlib>
#include <iostream>

#include "verilog/verilog_names.h"
#include "driver/commands.h"
#include "sim/data_dir.h"

namespace gapps::driver {

// $GAPPS_HDL_DIR overrides it: the tests plant a fault in a copy of the UART
// modules there, to show that the serial co-simulation catches it.
std::string hdlDirectory() {
  if (const char* e = std::getenv("GAPPS_HDL_DIR"); e && *e) return e;
  return sim::installedPath("hdl");
}

void addInterfaceOptions(CLI::App* sub, InterfaceOptions& o) {
  CLI::Option* kind = sub->add_option("--interface", o.kind,
                  "none (the circuit's own ports) or uart: also the top <module>_uart with only clk, rx, tx and "
                  "error, the inputs and outputs as registers over 8N1 serial frames (README: the serial register "
                  "interface), and the host header <module>_regs.h")
      ->check(CLI::IsMember({"none", "uart"}));
  sub->add_option("--baud", o.baud, "uart: the baud rate (default 115200)")->check(CLI::Range(300L, 10000000L))->needs(kind);
  sub->add_option("--clock-hz", o.clockHz, "uart: the clock frequency in Hz (default 12000000, the board's)")
      ->check(CLI::Range(1000L, 1000000000L))
      ->needs(kind);
  sub->add_option("--uart-timeout", o.timeoutBits,
                  "uart: idle bit times after which a partial frame is dropped (default 256)")
      ->check(CLI::Range(12, 1000000))
      ->needs(kind);
}

bool emitUartFor(const Program& p, const SourceManager& sm, const InterfaceOptions& o, const std::string& command,
                 UartEmitResult& out) {
  std::vector<Diagnostic> errors;
  VerilogNames names = assignVerilogNames(p, sm, &errors);
  if (!errors.empty()) {
    DiagEngine diags(sm);
    for (auto& d : errors) diags.report(std::move(d));
    std::cerr << diags.render();
    return false;
  }
  UartOptions uo;
  uo.baud = o.baud;
  uo.clockHz = o.clockHz;
  uo.timeoutBits = o.timeoutBits;
  uo.hdlDir = hdlDirectory();
  uo.toolVersion = kVersion;
  out = emitUartTop(p, names, uo);
  if (!out.error.empty()) {
    std::cerr << fmt::format("gapps {}: error: --interface uart: {}\n", command, out.error);
    return false;
  }
  return true;
}

}  // namespace gapps::driver
