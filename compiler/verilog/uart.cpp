// The serial register interface: see uart.h for the frame format.
//
// The generated top, <module>_uart, is
//
//   rx -> gapps_uart_rx -> frame parser -> shadow bank --commit--> live inputs -> <module> -> outputs
//   tx <- gapps_uart_tx <- replies (ACK/NAK, read bytes) <- read multiplexer <- header, live inputs, outputs
//
// with a power-on reset (15 clocks, from flip-flops initialized to 0, which the
// iCE40 configures as 0) that is also <module>'s rst. The parser is one state
// machine: IDLE, the address and length bytes, DATA (each byte written to the
// shadow bank at the auto-incremented address), COMMIT (one clock: every live
// input register loads its shadow at the same edge), SEND (the status byte,
// then the read bytes, each when the transmitter is free), DISCARD (until the
// line has been idle for TIMEOUT_BITS bit times). Internal names are by index
// (sh_<i>, in_<i>, out_<f>): only <module>'s port names come from the
// program, through VerilogNames, so a change to name legalization needs no
// change here. Cost in logic: two flip-flops per input bit (shadow and live),
// an address comparator per register byte on the write side and a byte
// multiplexer over every readable byte on the read side: O(register bytes).
#include "verilog/uart.h"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "verilog/verilog.h"

namespace gapps {

namespace {

// A file's text; *ok false when it cannot be read.
std::string readText(const std::string& path, bool* ok) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  *ok = static_cast<bool>(in) || in.eof();
  if (!in.is_open()) *ok = false;
  return ss.str();
}

uint32_t fnv1a(const std::string& s) {
  uint32_t h = 2166136261u;
  for (unsigned char c : s) {
    h ^= c;
    h *= 16777619u;
  }
  return h;
}

// A C string literal of `s` (escapes for quotes, backslashes and control bytes).
std::string cString(const std::string& s) {
  std::string out = "\"";
  for (unsigned char c : s) {
    if (c == '"' || c == '\\') out += std::string("\\") + static_cast<char>(c);
    else if (c < 0x20 || c >= 0x7f) out += fmt::format("\\{:03o}", c);
    else out += static_cast<char>(c);
  }
  return out + "\"";
}

std::string upper(std::string s) {
  for (char& c : s)
    if (c >= 'a' && c <= 'z') c = static_cast<char>(c - 'a' + 'A');
  return s;
}

std::string range(int w) { return w == 1 ? "" : fmt::format("[{}:0] ", w - 1); }

const char* kindName(VType k) { return k == VType::Bool ? "bool" : k == VType::Str ? "string" : "int"; }

// `v` extended to `bytes` bytes: the Verilog expression, sign- or zero-extended.
std::string extended(const std::string& v, int width, int bytes, bool isSigned) {
  int pad = 8 * bytes - width;
  if (pad == 0) return v;
  std::string fill = isSigned ? fmt::format("{{{}{{{}[{}]}}}}", pad, v, width - 1) : fmt::format("{}'d0", pad);
  return fmt::format("{{{}, {}}}", fill, v);
}

}  // namespace

std::string uartClocksPerBit(long clockHz, long baud, long* clocks) {
  if (clockHz <= 0 || baud <= 0) return "the clock frequency and the baud rate must be positive";
  long c = (clockHz + baud / 2) / baud;
  if (c < 4)
    return fmt::format("a {} Hz clock is too slow for {} baud: {} clocks per bit, the receiver needs at least 4",
                       clockHz, baud, c);
  double actual = static_cast<double>(clockHz) / static_cast<double>(c);
  double off = std::fabs(actual - static_cast<double>(baud)) / static_cast<double>(baud);
  if (off > 0.02)
    return fmt::format("{} Hz / {} clocks per bit is {:.0f} baud, {:.1f}% off {} (8N1 tolerates about 2%)", clockHz,
                       c, actual, off * 100, baud);
  *clocks = c;
  return "";
}

std::string uartRegisterMap(const Program& p, const VerilogNames& names, UartRegisterMap& out) {
  out = UartRegisterMap{};
  unsigned addr = kUartInputBase;
  for (size_t i = 0; i < p.inputs().size(); ++i) {
    const InputDecl& d = p.inputs()[i];
    UartRegister r;
    r.name = d.name;
    r.port = names.inputs[i];
    r.kind = d.type.kind;
    r.width = d.type.kind == VType::Bool ? 1 : d.type.width;
    r.bytes = (r.width + 7) / 8;
    r.isSigned = d.type.kind == VType::Int && d.type.isSigned;
    r.addr = static_cast<uint16_t>(addr);
    addr += static_cast<unsigned>(r.bytes);
    out.inputs.push_back(r);
  }
  if (addr - kUartInputBase > kUartRegionBytes)
    return fmt::format("the inputs need {} register bytes; the serial interface has room for {}",
                       addr - kUartInputBase, kUartRegionBytes);
  addr = kUartOutputBase;
  for (size_t f = 0; f <= p.fields().size(); ++f) {
    UartRegister r;
    if (f < p.fields().size()) {
      const FieldDecl& d = p.fields()[f];
      r.name = d.name;
      r.port = names.fields[f];
      r.kind = d.type.kind;
      r.width = fieldPortWidth(p, f);
      r.isSigned = d.type.kind == VType::Int && d.type.isSigned;
      if (d.type.kind == VType::Str) r.strings = p.stringTables[f];
    } else {
      r.name = "error";
      r.port = "error";
      r.kind = VType::Bool;
      r.width = 1;
    }
    r.bytes = (r.width + 7) / 8;
    r.addr = static_cast<uint16_t>(addr);
    addr += static_cast<unsigned>(r.bytes);
    out.outputs.push_back(r);
  }
  if (addr - kUartOutputBase > kUartRegionBytes)
    return fmt::format("the outputs need {} register bytes; the serial interface has room for {}",
                       addr - kUartOutputBase, kUartRegionBytes);
  // The signature covers what a host relies on: the order, addresses, widths,
  // signedness, kinds and string tables (names too: a renamed input is another layout).
  std::string canon = fmt::format("gapps-uart-{}|{}|", kUartProtocolVersion, names.module);
  for (const auto* regs : {&out.inputs, &out.outputs})
    for (const UartRegister& r : *regs) {
      canon += fmt::format("{}@{:x}:{}:{}{}:", r.name, r.addr, kindName(r.kind), r.isSigned ? "s" : "u", r.width);
      for (const std::string& s : r.strings) canon += fmt::format("{}:{};", s.size(), s);
      canon += "|";
    }
  out.signature = fnv1a(canon);
  return "";
}

namespace {

std::string headerText(const UartRegisterMap& m, const VerilogNames& names, const UartOptions& o, long clocks,
                       const std::string& top) {
  const std::string M = upper(names.module), lower = names.module;
  std::string h;
  h += fmt::format(
      "/* {0}_regs.h: the serial register interface of '{1}' (module {2}), generated by gapps {3}; do not edit.\n"
      " *\n"
      " * The circuit {2} speaks 8N1 at {4} baud ({5} Hz clock, {6} clocks per bit).\n"
      " * Frames (host -> circuit; the reply follows):\n"
      " *   'W' A_lo A_hi N D0..D(N-1)  -> ACK          write N bytes to the shadow bank from address A\n"
      " *   'U' A_lo A_hi N D0..D(N-1)  -> ACK          the same, then commit: all inputs change at one clock edge\n"
      " *   'C'                         -> ACK          commit the shadow bank\n"
      " *   'R' A_lo A_hi N             -> ACK B0..B(N-1)  read N bytes from address A\n"
      " *   any other first byte        -> NAK, then the line is ignored until idle for {7} bit times\n"
      " * Registers are little-endian, one byte per address, addresses auto-increment; an address\n"
      " * without a register reads 0x00 and ignores writes. Input registers read back the committed\n"
      " * value. Reads extend values to whole bytes (sign-extended when signed); writes keep the low\n"
      " * `width` bits. A frame with a bad stop bit, or with a gap of {7} bit times, is dropped\n"
      " * without a reply; wait for each reply before sending the next frame.\n"
      " * C99 (and C++), no I/O: the frames are built in the caller's buffer. */\n",
      lower, names.module, top, o.toolVersion, o.baud, o.clockHz, clocks, o.timeoutBits);
  h += fmt::format("#ifndef {0}_REGS_H\n#define {0}_REGS_H\n\n#include <stdint.h>\n\n", M);
  h += "#ifndef GAPPS_UART_COMMON\n#define GAPPS_UART_COMMON 1\n";
  h += fmt::format(
      "#define GAPPS_UART_CMD_WRITE 0x{:02X} /* 'W' */\n#define GAPPS_UART_CMD_UPDATE 0x{:02X} /* 'U' */\n"
      "#define GAPPS_UART_CMD_COMMIT 0x{:02X} /* 'C' */\n#define GAPPS_UART_CMD_READ 0x{:02X} /* 'R' */\n"
      "#define GAPPS_UART_ACK 0x{:02X}\n#define GAPPS_UART_NAK 0x{:02X}\n"
      "#define GAPPS_UART_MAGIC 0x{:02X} /* at address 0x0000 */\n#define GAPPS_UART_PROTOCOL_VERSION {}\n"
      "#define GAPPS_UART_ADDR_MAGIC 0x{:04X}\n#define GAPPS_UART_ADDR_VERSION 0x{:04X}\n"
      "#define GAPPS_UART_ADDR_SIGNATURE 0x{:04X} /* 4 bytes */\n#define GAPPS_UART_ADDR_STATUS 0x{:04X} /* bit 0: error */\n"
      "#define GAPPS_UART_ADDR_COMMITS 0x{:04X} /* commits mod 256 */\n#define GAPPS_UART_ADDR_INPUT_COUNT 0x{:04X}\n"
      "#define GAPPS_UART_ADDR_OUTPUT_COUNT 0x{:04X}\n",
      kUartCmdWrite, kUartCmdUpdate, kUartCmdCommit, kUartCmdRead, kUartAck, kUartNak, kUartMagic,
      kUartProtocolVersion, kUartAddrMagic, kUartAddrVersion, kUartAddrSignature, kUartAddrStatus, kUartAddrCommits,
      kUartAddrInputCount, kUartAddrOutputCount);
  h += R"(
enum gapps_uart_kind { GAPPS_UART_BOOL = 0, GAPPS_UART_INT = 1, GAPPS_UART_STRING = 2 };

struct gapps_uart_reg {
  const char *name;              /* the source name */
  uint16_t addr;                 /* first (least significant) byte */
  uint8_t width, bytes, is_signed, kind;
  const char *const *strings;    /* a string field's table (index 0: the default), else 0 */
  uint16_t nstrings;
};

/* A write ('W') or, with commit != 0, an update ('U') frame of n data bytes into buf
   (room for n + 4 bytes); returns the frame's length. */
static inline unsigned gapps_uart_write_frame(uint8_t *buf, uint16_t addr, const uint8_t *data, uint8_t n,
                                              int commit) {
  unsigned i;
  buf[0] = commit ? GAPPS_UART_CMD_UPDATE : GAPPS_UART_CMD_WRITE;
  buf[1] = (uint8_t)(addr & 0xFF);
  buf[2] = (uint8_t)(addr >> 8);
  buf[3] = n;
  for (i = 0; i < n; ++i) buf[4 + i] = data[i];
  return 4u + n;
}

/* A read frame ('R') of n bytes from addr into buf (4 bytes); the reply is ACK and n bytes. */
static inline unsigned gapps_uart_read_frame(uint8_t *buf, uint16_t addr, uint8_t n) {
  buf[0] = GAPPS_UART_CMD_READ;
  buf[1] = (uint8_t)(addr & 0xFF);
  buf[2] = (uint8_t)(addr >> 8);
  buf[3] = n;
  return 4u;
}

/* v as `bytes` little-endian bytes (two's complement). */
static inline void gapps_uart_put(uint8_t *p, int64_t v, unsigned bytes) {
  unsigned i;
  uint64_t u = (uint64_t)v;
  for (i = 0; i < bytes; ++i) p[i] = (uint8_t)(u >> (8 * i));
}

/* The value of a register's `bytes` little-endian bytes as read (already extended). */
static inline int64_t gapps_uart_get(const uint8_t *p, unsigned bytes, int is_signed) {
  unsigned i;
  uint64_t u = 0;
  for (i = 0; i < bytes; ++i) u |= (uint64_t)p[i] << (8 * i);
  if (is_signed && bytes < 8 && (u >> (8 * bytes - 1)) & 1) u |= ~(uint64_t)0 << (8 * bytes);
  return (int64_t)u;
}
#endif /* GAPPS_UART_COMMON */

)";
  unsigned inBytes = 0, outBytes = 0;
  for (const UartRegister& r : m.inputs) inBytes += static_cast<unsigned>(r.bytes);
  for (const UartRegister& r : m.outputs) outBytes += static_cast<unsigned>(r.bytes);
  h += fmt::format("#define {}_UART_BAUD {}\n#define {}_UART_CLOCK_HZ {}\n#define {}_UART_TIMEOUT_BITS {}\n", M,
                   o.baud, M, o.clockHz, M, o.timeoutBits);
  h += fmt::format("#define {}_SIGNATURE 0x{:08X}u /* at GAPPS_UART_ADDR_SIGNATURE, little-endian */\n", M,
                   m.signature);
  h += fmt::format("#define {0}_INPUT_BASE 0x{1:04X}\n#define {0}_INPUT_BYTES {2}\n#define {0}_INPUT_COUNT {3}\n", M,
                   kUartInputBase, inBytes, m.inputs.size());
  h += fmt::format("#define {0}_OUTPUT_BASE 0x{1:04X}\n#define {0}_OUTPUT_BYTES {2}\n#define {0}_OUTPUT_COUNT {3}\n\n",
                   M, kUartOutputBase, outBytes, m.outputs.size());
  auto regDefs = [&](const UartRegister& r, const char* dir) {
    std::string id = fmt::format("{}_{}_{}", M, dir, upper(r.port));
    std::string s = fmt::format("/* {} '{}': {}{}, {} bit{} */\n", dir[0] == 'I' ? "input" : "output",
                                commentSafe(r.name), r.kind == VType::Int ? (r.isSigned ? "signed " : "unsigned ") : "",
                                kindName(r.kind), r.width, r.width == 1 ? "" : "s");
    s += fmt::format("#define {}_ADDR 0x{:04X}\n#define {}_WIDTH {}\n#define {}_BYTES {}\n#define {}_SIGNED {}\n", id,
                     r.addr, id, r.width, id, r.bytes, id, r.isSigned ? 1 : 0);
    for (size_t k = 0; k < r.strings.size(); ++k)
      s += fmt::format("#define {}_STR{} {} /* {} */\n", id, k, k, cString(r.strings[k]));
    return s;
  };
  for (const UartRegister& r : m.inputs) h += regDefs(r, "IN");
  for (const UartRegister& r : m.outputs) h += regDefs(r, "OUT");
  // The tables are defined in the one translation unit that defines <M>_REGS_TABLES before
  // including the header (static tables would be unused-variable warnings in every other one).
  h += fmt::format(
      "\n/* The register tables: declared here, defined where {0}_REGS_TABLES is defined before the\n"
      "   #include (in exactly one C file of the program). */\n",
      M);
  for (const UartRegister& r : m.outputs)
    if (!r.strings.empty()) h += fmt::format("extern const char *const {}_{}_strings[{}];\n", lower, r.port, r.strings.size());
  h += fmt::format("extern const struct gapps_uart_reg {0}_inputs[{1}];\nextern const struct gapps_uart_reg {0}_outputs[{2}];\n",
                   lower, std::max<size_t>(1, m.inputs.size()), m.outputs.size());
  h += fmt::format("#ifdef {}_REGS_TABLES\n", M);
  for (const UartRegister& r : m.outputs) {
    if (r.strings.empty()) continue;
    h += fmt::format("const char *const {}_{}_strings[{}] = {{", lower, r.port, r.strings.size());
    for (size_t k = 0; k < r.strings.size(); ++k) h += (k ? ", " : "") + cString(r.strings[k]);
    h += "};\n";
  }
  auto table = [&](const std::vector<UartRegister>& regs, const char* what) {
    std::string s = fmt::format("const struct gapps_uart_reg {}_{}[{}] = {{\n", lower, what, std::max<size_t>(1, regs.size()));
    for (const UartRegister& r : regs)
      s += fmt::format("  {{{}, 0x{:04X}, {}, {}, {}, {}, {}, {}}},\n", cString(r.name), r.addr, r.width, r.bytes,
                       r.isSigned ? 1 : 0,
                       r.kind == VType::Bool ? "GAPPS_UART_BOOL" : r.kind == VType::Str ? "GAPPS_UART_STRING"
                                                                                         : "GAPPS_UART_INT",
                       r.strings.empty() ? "0" : fmt::format("{}_{}_strings", lower, r.port), r.strings.size());
    if (regs.empty()) s += "  {0, 0, 0, 0, 0, 0, 0, 0},\n";  // C has no empty arrays; the count says 0
    return s + "};\n";
  };
  h += table(m.inputs, "inputs") + table(m.outputs, "outputs");
  h += fmt::format("#endif /* {}_REGS_TABLES */\n", M);
  h += fmt::format("\n#endif /* {}_REGS_H */\n", M);
  return h;
}

}  // namespace

UartEmitResult emitUartTop(const Program& p, const VerilogNames& names, const UartOptions& o) {
  UartEmitResult r;
  long clocks = 0;
  if (std::string e = uartClocksPerBit(o.clockHz, o.baud, &clocks); !e.empty()) {
    r.error = e;
    return r;
  }
  if (o.timeoutBits < 12 || o.timeoutBits > 1000000) {
    r.error = "the frame timeout must be 12 to 1000000 bit times (a frame byte takes 10)";
    return r;
  }
  if (std::string e = uartRegisterMap(p, names, r.map); !e.empty()) {
    r.error = e;
    return r;
  }
  std::string hdl[2];
  const char* files[2] = {"gapps_uart_rx.v", "gapps_uart_tx.v"};
  for (int k = 0; k < 2; ++k) {
    bool ok = false;
    hdl[k] = readText(o.hdlDir + "/" + files[k], &ok);
    if (!ok) {
      r.error = fmt::format("cannot read '{}/{}' (the UART modules are copied from hdl/)", o.hdlDir, files[k]);
      return r;
    }
  }
  const UartRegisterMap& m = r.map;
  r.topModule = names.module + "_uart";
  r.headerName = names.module + "_regs.h";
  const std::string& T = r.topModule;
  std::string v;
  v += fmt::format("// {}.v: the serial register interface of module {}, generated by gapps {}; do not edit.\n", T,
                   names.module, o.toolVersion);
  v += fmt::format(
      "// {0} has only clk, rx, tx (8N1, {1} baud from a {2} Hz clock by default) and error (a LED).\n"
      "// The frame format is in {3} and the README (\"The serial register interface\").\n"
      "// Module {4} itself is in {4}.v (gapps emit); gapps_uart_rx and gapps_uart_tx are copies of\n"
      "// hdl/gapps_uart_rx.v and hdl/gapps_uart_tx.v, appended below.\n"
      "// Layout signature 0x{5:08X}.\n",
      T, o.baud, o.clockHz, r.headerName, names.module, m.signature);
  v += "`default_nettype none\n";
  v += fmt::format(
      "module {} #(\n    parameter integer CLK_HZ = {},\n    parameter integer BAUD = {},\n"
      "    parameter integer TIMEOUT_BITS = {}\n) (\n    input  wire clk,\n    input  wire rx,\n"
      "    output wire tx,\n    output wire error\n);\n",
      T, o.clockHz, o.baud, o.timeoutBits);
  v += "    localparam integer CLKS_PER_BIT = (CLK_HZ + BAUD / 2) / BAUD;\n";
  v += "    localparam integer TIMEOUT_CLKS = TIMEOUT_BITS * CLKS_PER_BIT;\n";
  v += "    localparam integer TW = $clog2(TIMEOUT_CLKS + 1);\n";
  v += "    localparam [TW-1:0] TIMEOUT = TIMEOUT_CLKS[TW-1:0];\n\n";
  v += "    // Power-on reset: 15 clocks from configuration (flip-flops start at 0); also the circuit's rst.\n";
  v += "    reg [3:0] por = 4'd0;\n    wire rst = ~&por;\n";
  v += "    always @(posedge clk) if (rst) por <= por + 4'd1;\n\n";
  v += "    wire rx_valid, rx_err, line_low;\n    wire [7:0] rx_data;\n";
  v += "    gapps_uart_rx #(.CLKS_PER_BIT(CLKS_PER_BIT)) u_rx (\n"
       "        .clk(clk), .rst(rst), .rx(rx), .valid(rx_valid), .frame_err(rx_err), .data(rx_data), "
       ".line_low(line_low));\n";
  v += "    reg tx_start = 1'b0;\n    reg [7:0] tx_data = 8'd0;\n    wire tx_busy;\n";
  v += "    gapps_uart_tx #(.CLKS_PER_BIT(CLKS_PER_BIT)) u_tx (\n"
       "        .clk(clk), .rst(rst), .start(tx_start), .data(tx_data), .busy(tx_busy), .tx(tx));\n\n";

  v += "    // Input registers: sh_<i> is written by 'W'/'U' frames, in_<i> (what the circuit sees) loads it on a commit.\n";
  for (size_t i = 0; i < m.inputs.size(); ++i) {
    const UartRegister& x = m.inputs[i];
    v += fmt::format("    reg {0}sh_{1} = {2}'d0, in_{1} = {2}'d0;  // input '{3}' ({4}{5}, {6} bit{7}) at 0x{8:04X}\n",
                     range(x.width), i, x.width, commentSafe(x.name), x.kind == VType::Int ? (x.isSigned ? "signed " : "unsigned ") : "",
                     kindName(x.kind), x.width, x.width == 1 ? "" : "s", x.addr);
  }
  v += "\n    // The circuit, its outputs registered in it (one clock after the inputs).\n";
  for (size_t f = 0; f < m.outputs.size(); ++f) {
    const UartRegister& x = m.outputs[f];
    v += fmt::format("    wire {}out_{};  // output '{}' at 0x{:04X}\n", range(x.width), f, commentSafe(x.name), x.addr);
  }
  v += fmt::format("    {} core (\n        .clk(clk),\n        .rst(rst)", names.module);
  for (size_t i = 0; i < m.inputs.size(); ++i) v += fmt::format(",\n        .{}(in_{})", m.inputs[i].port, i);
  for (size_t f = 0; f < m.outputs.size(); ++f) v += fmt::format(",\n        .{}(out_{})", m.outputs[f].port, f);
  v += "\n    );\n";
  v += fmt::format("    assign error = out_{};\n\n", m.outputs.size() - 1);

  v += "    // The frame parser (uart.h: the frame format).\n";
  v += "    localparam [2:0] S_IDLE = 3'd0, S_ALO = 3'd1, S_AHI = 3'd2, S_LEN = 3'd3, S_DATA = 3'd4,\n"
       "                     S_COMMIT = 3'd5, S_SEND = 3'd6, S_DISCARD = 3'd7;\n";
  v += "    reg [2:0] state = S_IDLE;\n    reg [7:0] cmd = 8'd0, len = 8'd0, status = 8'd0, commits = 8'd0;\n";
  v += "    reg [15:0] addr = 16'd0;\n    reg status_sent = 1'b0, overrun = 1'b0;\n";
  v += "    reg [TW-1:0] quiet = {TW{1'b0}};  // clocks since the line was last low (saturating)\n";
  v += "    wire timed_out = quiet == TIMEOUT;\n";
  v += "    reg [7:0] rd_byte;\n\n";
  // Read multiplexer.
  v += "    // What a read of `addr` returns: the header, the committed inputs, the outputs; 0x00 elsewhere.\n";
  v += "    always @* begin\n        case (addr)\n";
  v += fmt::format("            16'h{:04X}: rd_byte = 8'h{:02X};\n", kUartAddrMagic, kUartMagic);
  v += fmt::format("            16'h{:04X}: rd_byte = 8'h{:02X};\n", kUartAddrVersion, kUartProtocolVersion);
  for (int k = 0; k < 4; ++k)
    v += fmt::format("            16'h{:04X}: rd_byte = 8'h{:02X};\n", kUartAddrSignature + k,
                     (m.signature >> (8 * k)) & 0xFF);
  v += fmt::format("            16'h{:04X}: rd_byte = {{7'd0, out_{}}};\n", kUartAddrStatus, m.outputs.size() - 1);
  v += fmt::format("            16'h{:04X}: rd_byte = commits;\n", kUartAddrCommits);
  v += fmt::format("            16'h{:04X}: rd_byte = 8'd{};\n", kUartAddrInputCount, m.inputs.size() & 0xFF);
  v += fmt::format("            16'h{:04X}: rd_byte = 8'd{};\n", kUartAddrOutputCount, m.outputs.size() & 0xFF);
  auto readBytes = [&](const UartRegister& x, const std::string& sig) {
    std::string ext = extended(sig, x.width, x.bytes, x.isSigned);
    std::string s;
    for (int b = 0; b < x.bytes; ++b) {
      std::string bits = fmt::format("{}[{}:{}]", sig, 8 * b + 7, 8 * b);
      if (ext != sig) bits = "";  // via the extended wire below
      s += fmt::format("            16'h{:04X}: rd_byte = {};\n", x.addr + b,
                       bits.empty() ? fmt::format("{}_x[{}:{}]", sig, 8 * b + 7, 8 * b) : bits);
    }
    return s;
  };
  for (size_t i = 0; i < m.inputs.size(); ++i) v += readBytes(m.inputs[i], fmt::format("in_{}", i));
  for (size_t f = 0; f < m.outputs.size(); ++f) v += readBytes(m.outputs[f], fmt::format("out_{}", f));
  v += "            default: rd_byte = 8'h00;\n        endcase\n    end\n";
  // The extended copies of registers whose width is not a whole number of bytes.
  std::string ext;
  auto extWire = [&](const UartRegister& x, const std::string& sig) {
    std::string e = extended(sig, x.width, x.bytes, x.isSigned);
    if (e != sig) ext += fmt::format("    wire [{}:0] {}_x = {};\n", 8 * x.bytes - 1, sig, e);
  };
  for (size_t i = 0; i < m.inputs.size(); ++i) extWire(m.inputs[i], fmt::format("in_{}", i));
  for (size_t f = 0; f < m.outputs.size(); ++f) extWire(m.outputs[f], fmt::format("out_{}", f));
  if (!ext.empty()) v += "    // Registers extended to whole bytes for reading (sign-extended when signed).\n" + ext;

  // The sequential part.
  v += "\n    always @(posedge clk) begin\n";
  v += "        tx_start <= 1'b0;\n";
  v += "        if (line_low) quiet <= {TW{1'b0}};\n        else if (!timed_out) quiet <= quiet + 1'b1;\n";
  v += "        if (rst) begin\n            state <= S_IDLE;\n            commits <= 8'd0;\n            overrun <= 1'b0;\n";
  for (size_t i = 0; i < m.inputs.size(); ++i)
    v += fmt::format("            in_{0} <= {1}'d0;\n", i, m.inputs[i].width);
  v += "        end else begin\n            case (state)\n";
  v += fmt::format(
      "                S_IDLE:\n"
      "                    if (rx_valid) begin\n"
      "                        cmd <= rx_data;\n"
      "                        status_sent <= 1'b0;\n"
      "                        overrun <= 1'b0;\n"
      "                        len <= 8'd0;\n"
      "                        status <= 8'h{0:02X};\n"
      "                        case (rx_data)\n"
      "                            8'h{2:02X}, 8'h{3:02X}, 8'h{4:02X}: state <= S_ALO;  // 'W', 'U', 'R'\n"
      "                            8'h{5:02X}: state <= S_COMMIT;  // 'C'\n"
      "                            default: begin  // unknown: NAK, then discard until the line is idle\n"
      "                                status <= 8'h{1:02X};\n"
      "                                overrun <= 1'b1;\n"
      "                                state <= S_SEND;\n"
      "                            end\n"
      "                        endcase\n"
      "                    end else if (rx_err) state <= S_DISCARD;\n",
      kUartAck, kUartNak, kUartCmdWrite, kUartCmdUpdate, kUartCmdRead, kUartCmdCommit);
  v += "                S_ALO, S_AHI, S_LEN, S_DATA:\n"
       "                    if (rx_err) state <= S_DISCARD;  // a bad stop bit: drop the frame\n"
       "                    else if (rx_valid) begin\n"
       "                        case (state)\n"
       "                            S_ALO: begin addr[7:0] <= rx_data; state <= S_AHI; end\n"
       "                            S_AHI: begin addr[15:8] <= rx_data; state <= S_LEN; end\n"
       "                            S_LEN: begin\n"
       "                                len <= rx_data;\n";
  v += fmt::format(
      "                                if (cmd == 8'h{0:02X}) state <= S_SEND;  // 'R': ACK, then the bytes\n"
      "                                else if (rx_data != 8'd0) state <= S_DATA;\n"
      "                                else state <= cmd == 8'h{1:02X} ? S_COMMIT : S_SEND;\n"
      "                            end\n"
      "                            default: begin  // S_DATA: one byte into the shadow bank\n"
      "                                addr <= addr + 16'd1;\n"
      "                                len <= len - 8'd1;\n"
      "                                if (len == 8'd1) state <= cmd == 8'h{1:02X} ? S_COMMIT : S_SEND;\n"
      "                            end\n"
      "                        endcase\n"
      "                    end else if (timed_out) state <= S_IDLE;  // a short frame: dropped, no reply\n",
      kUartCmdRead, kUartCmdUpdate);
  v += "                S_COMMIT: begin  // every input at this one edge\n";
  for (size_t i = 0; i < m.inputs.size(); ++i) v += fmt::format("                    in_{0} <= sh_{0};\n", i);
  v += "                    commits <= commits + 8'd1;\n                    state <= S_SEND;\n                end\n";
  v += "                S_SEND: begin\n"
       "                    if (rx_valid || rx_err) overrun <= 1'b1;  // the host did not wait for the reply\n"
       "                    if (!tx_busy && !tx_start) begin\n"
       "                        if (!status_sent) begin\n"
       "                            tx_data <= status;\n"
       "                            tx_start <= 1'b1;\n"
       "                            status_sent <= 1'b1;\n"
       "                        end else if (len != 8'd0) begin\n"
       "                            tx_data <= rd_byte;\n"
       "                            tx_start <= 1'b1;\n"
       "                            addr <= addr + 16'd1;\n"
       "                            len <= len - 8'd1;\n"
       "                        end else state <= overrun || rx_valid || rx_err ? S_DISCARD : S_IDLE;\n"
       "                    end\n"
       "                end\n"
       "                default:  // S_DISCARD: until the line has been idle for TIMEOUT_BITS bit times\n"
       "                    if (timed_out && !line_low) state <= S_IDLE;\n"
       "            endcase\n"
       "        end\n"
       "    end\n";
  // Shadow writes: a separate block, one comparator per register byte.
  v += "\n    // Shadow writes: the byte at `addr` of a 'W'/'U' frame's data.\n";
  v += "    always @(posedge clk) begin\n        if (rst) begin\n";
  for (size_t i = 0; i < m.inputs.size(); ++i) v += fmt::format("            sh_{} <= {}'d0;\n", i, m.inputs[i].width);
  v += "        end else if (state == S_DATA && rx_valid && !rx_err) begin\n";
  v += "            case (addr)\n";
  for (size_t i = 0; i < m.inputs.size(); ++i) {
    const UartRegister& x = m.inputs[i];
    for (int b = 0; b < x.bytes; ++b) {
      int hi = std::min(x.width, 8 * b + 8) - 1, lo = 8 * b;
      int n = hi - lo + 1;
      std::string dst = x.width == 1 ? fmt::format("sh_{}", i) : fmt::format("sh_{}[{}:{}]", i, hi, lo);
      std::string src = n == 8 ? "rx_data" : n == 1 ? "rx_data[0]" : fmt::format("rx_data[{}:0]", n - 1);
      v += fmt::format("                16'h{:04X}: {} <= {};\n", x.addr + b, dst, src);
    }
  }
  v += "                default: ;\n            endcase\n        end\n    end\n";
  // Bits that no register uses: named unused_* so that lint knows it is on purpose.
  v += "    // cmd's and rx_data's bits are all used above for some programs but not for every one.\n";
  v += "    wire unused_ok = &{1'b0, cmd, rx_data};\n";
  v += "endmodule\n`default_nettype wire\n\n";
  // The copies keep their own module names, which are not this file's: a lint waiver says so.
  v += "// ---- hdl/gapps_uart_rx.v and hdl/gapps_uart_tx.v, copied by gapps ----\n";
  v += "/* verilator lint_off DECLFILENAME */\n" + hdl[0] + "\n" + hdl[1] + "/* verilator lint_on DECLFILENAME */\n";
  r.verilog = v;
  r.header = headerText(m, names, o, clocks, T);
  return r;
}

}  // namespace gapps
