// The serial register interface (issue 15): a top module `<module>_uart` around
// the emitted circuit whose only ports are clk, rx, tx and error, and the host
// header `<module>_regs.h` that a C program on a PC or a microcontroller includes.
//
// The host writes the circuit's inputs as registers and reads its outputs as
// registers over an 8N1 serial line. Every byte address holds one byte of one
// register (little-endian); writes go to a shadow bank that a commit copies to
// the circuit's inputs at one clock edge, so a multi-byte value or a set of
// inputs is never seen half written. The frame format (README.md, "The serial
// register interface", and the generated header say the same):
//
//   host -> circuit                      circuit -> host
//   'W' A_lo A_hi N D0 .. D(N-1)          ACK            write N bytes to the shadow bank from A
//   'U' A_lo A_hi N D0 .. D(N-1)          ACK            the same, then commit (one frame, atomic)
//   'C'                                   ACK            commit: shadow -> the circuit's inputs
//   'R' A_lo A_hi N                       ACK B0..B(N-1) read N bytes from A
//   any other first byte                  NAK            then ignore the line until it is idle
//
// ACK is 0x06, NAK 0x15. Addresses auto-increment; a byte address that holds no
// register reads as 0x00 and ignores writes. Map: 0x0000 'G' (0x47), 0x0001
// the protocol version (1), 0x0002..0x0005 the layout signature (FNV-1a of the
// register table, as in the header), 0x0006 bit 0 the circuit's error output,
// 0x0007 the count of commits (mod 256), 0x0008 the number of input registers,
// 0x0009 the number of output registers; the inputs (the committed values)
// from 0x1000, the outputs (the fields, then `error`) from 0x2000, each
// register ceil(width / 8) bytes in declaration order. A value wider than its
// register's width is truncated on write; reads extend it to whole bytes
// (sign-extended for signed registers). A frame whose byte has a bad stop bit,
// or whose next byte does not arrive within TIMEOUT_BITS bit times, is dropped
// without a reply (a dropped 'U' commits nothing; the shadow bytes it already
// wrote stay written); after a bad stop bit or a NAK the receiver ignores
// everything until the line has been idle for TIMEOUT_BITS bit times, so that
// the rest of a broken frame is never read as commands. Bytes that arrive while
// a reply is being sent are dropped the same way (the host waits for replies).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ir/program.h"
#include "verilog/verilog_names.h"

namespace gapps {

constexpr uint8_t kUartCmdWrite = 'W', kUartCmdUpdate = 'U', kUartCmdCommit = 'C', kUartCmdRead = 'R';
constexpr uint8_t kUartAck = 0x06, kUartNak = 0x15;
constexpr uint8_t kUartMagic = 0x47, kUartProtocolVersion = 1;
constexpr uint16_t kUartAddrMagic = 0x0000, kUartAddrVersion = 0x0001, kUartAddrSignature = 0x0002,
                   kUartAddrStatus = 0x0006, kUartAddrCommits = 0x0007, kUartAddrInputCount = 0x0008,
                   kUartAddrOutputCount = 0x0009;
constexpr uint16_t kUartInputBase = 0x1000, kUartOutputBase = 0x2000, kUartRegionBytes = 0x1000;

struct UartRegister {
  std::string name;  // the source name (`range-front`; `error` for the error output)
  std::string port;  // the Verilog port of <module> it connects to (verilog_names.h)
  VType kind = VType::Int;
  int width = 1;     // bits of the port
  int bytes = 1;     // ceil(width / 8)
  bool isSigned = false;
  uint16_t addr = 0;  // its first (least significant) byte
  std::vector<std::string> strings;  // a string field's table, index 0 the default
};

struct UartRegisterMap {
  std::vector<UartRegister> inputs;   // in declaration order, from kUartInputBase
  std::vector<UartRegister> outputs;  // the fields in order, then `error`, from kUartOutputBase
  uint32_t signature = 0;             // FNV-1a (32 bits) of the table's canonical text
};

// The register map of a program; "" or an error when the inputs or the
// outputs need more than kUartRegionBytes bytes. Port names come from `names`
// (assignVerilogNames), never derived here. Cost: O(ports + string tables).
std::string uartRegisterMap(const Program& p, const VerilogNames& names, UartRegisterMap& out);

struct UartOptions {
  long clockHz = 12000000;  // the board's oscillator (iCE40-HX8K breakout: 12 MHz)
  long baud = 115200;
  int timeoutBits = 256;    // idle bit times that end a broken frame (2.2 ms at 115200)
  std::string hdlDir;       // where hdl/gapps_uart_rx.v and hdl/gapps_uart_tx.v are read from
  std::string toolVersion;
};

struct UartEmitResult {
  std::string error;      // non-empty: nothing else is meaningful
  std::string topModule;  // <module>_uart
  std::string verilog;    // <module>_uart.v: the top, then copies of the two hdl/ modules
  std::string header;     // <module>_regs.h
  std::string headerName; // <module>_regs.h
  UartRegisterMap map;
};

// The UART top of the circuit `names.module` (which <module>.v, emitted apart,
// defines) and its host header. Deterministic. Cost: O(register bytes) text.
UartEmitResult emitUartTop(const Program& p, const VerilogNames& names, const UartOptions& o);

// Clocks per bit the top uses: round(clockHz / baud); an error when below 4 or
// when the rate it gives is more than 2% off `baud`.
std::string uartClocksPerBit(long clockHz, long baud, long* clocks);

}  // namespace gapps
