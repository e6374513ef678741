// The serial register interface's register map and generator (compiler/verilog/uart.h):
// addresses, byte counts, the layout signature, the clocks per bit, the generated
// top's ports and the header's tables. Runs under ASan/UBSan with the unit suite;
// the circuit itself is tested bit by bit in tests/cosim/uart.sh.
#include <gtest/gtest.h>

#include "test_util.h"
#include "verilog/verilog_names.h"
#include "verilog/uart.h"

namespace gapps {
namespace {

const char* kProgram = R"(
(module regs)
(declare-inputs (a bool) (b (int 12)) (c (uint 16)) (d (int 64)))
(declare-action-vector (x (int 9)) (s string))
(top-goal (if a (and (do x b) (do s "yes")) (and (do x 1) (do s "no"))))
)";

struct Fixture {
  std::unique_ptr<Compilation> c;
  VerilogNames names;
};

Fixture build(const std::string& text) {
  Fixture f;
  f.c = testing::compile(text);
  EXPECT_TRUE(f.c->ok()) << f.c->diags.render();
  std::vector<Diagnostic> errs;
  f.names = assignVerilogNames(*f.c->program, f.c->sources, &errs);
  EXPECT_TRUE(errs.empty());
  return f;
}

TEST(Uart, RegisterMapLaysOutBytesInDeclarationOrder) {
  Fixture f = build(kProgram);
  UartRegisterMap m;
  ASSERT_EQ(uartRegisterMap(*f.c->program, f.names, m), "");
  ASSERT_EQ(m.inputs.size(), 4u);
  EXPECT_EQ(m.inputs[0].addr, kUartInputBase);
  EXPECT_EQ(m.inputs[0].bytes, 1);
  EXPECT_EQ(m.inputs[1].addr, kUartInputBase + 1);
  EXPECT_EQ(m.inputs[1].bytes, 2);
  EXPECT_TRUE(m.inputs[1].isSigned);
  EXPECT_EQ(m.inputs[2].addr, kUartInputBase + 3);
  EXPECT_FALSE(m.inputs[2].isSigned);
  EXPECT_EQ(m.inputs[3].addr, kUartInputBase + 5);
  EXPECT_EQ(m.inputs[3].bytes, 8);
  // The fields, then error.
  ASSERT_EQ(m.outputs.size(), 3u);
  EXPECT_EQ(m.outputs[0].width, 9);
  EXPECT_EQ(m.outputs[0].bytes, 2);
  EXPECT_EQ(m.outputs[1].addr, kUartOutputBase + 2);
  EXPECT_EQ(m.outputs[1].strings, (std::vector<std::string>{"", "yes", "no"}));
  EXPECT_EQ(m.outputs[2].name, "error");
  EXPECT_EQ(m.outputs[2].addr, kUartOutputBase + 3);
  // The ports are the names the emitter uses.
  EXPECT_EQ(m.inputs[0].port, f.names.inputs[0]);
  EXPECT_EQ(m.outputs[1].port, f.names.fields[1]);
}

TEST(Uart, SignatureIsStableAndFollowsTheLayout) {
  Fixture f1 = build(kProgram), f2 = build(kProgram);
  std::string other = kProgram;
  other.replace(other.find("(c (uint 16))"), 13, "(c (uint 15))");
  Fixture f3 = build(other);
  UartRegisterMap m1, m2, m3;
  ASSERT_EQ(uartRegisterMap(*f1.c->program, f1.names, m1), "");
  ASSERT_EQ(uartRegisterMap(*f2.c->program, f2.names, m2), "");
  ASSERT_EQ(uartRegisterMap(*f3.c->program, f3.names, m3), "");
  EXPECT_EQ(m1.signature, m2.signature);
  EXPECT_NE(m1.signature, m3.signature);
}

TEST(Uart, ClocksPerBit) {
  long c = 0;
  EXPECT_EQ(uartClocksPerBit(12000000, 115200, &c), "");
  EXPECT_EQ(c, 104);
  EXPECT_EQ(uartClocksPerBit(12000000, 1000000, &c), "");
  EXPECT_EQ(c, 12);
  EXPECT_NE(uartClocksPerBit(100000, 115200, &c), "");     // under 4 clocks a bit
  EXPECT_NE(uartClocksPerBit(1000000, 230400, &c), "");    // 4 clocks: 250000 baud, 8.5% off
  EXPECT_NE(uartClocksPerBit(0, 115200, &c), "");
}

TEST(Uart, TopAndHeader) {
  Fixture f = build(kProgram);
  UartOptions o;
  o.hdlDir = std::string(GAPPS_SOURCE_DIR) + "/hdl";
  o.toolVersion = "test";
  UartEmitResult r = emitUartTop(*f.c->program, f.names, o);
  ASSERT_EQ(r.error, "");
  EXPECT_EQ(r.topModule, "regs_uart");
  EXPECT_NE(r.verilog.find("module regs_uart #("), std::string::npos);
  EXPECT_NE(r.verilog.find("input  wire rx"), std::string::npos);
  EXPECT_NE(r.verilog.find("module gapps_uart_rx"), std::string::npos);
  EXPECT_NE(r.verilog.find("module gapps_uart_tx"), std::string::npos);
  EXPECT_NE(r.verilog.find(".error(out_2)"), std::string::npos);
  EXPECT_NE(r.header.find("#define REGS_IN_D_ADDR 0x1005"), std::string::npos);
  EXPECT_NE(r.header.find("#define REGS_OUT_S_STR1 1 /* \"yes\" */"), std::string::npos);
  // Deterministic.
  EXPECT_EQ(emitUartTop(*f.c->program, f.names, o).verilog, r.verilog);
  // A missing hdl/ is an error, not a partial file.
  o.hdlDir = "/nonexistent";
  EXPECT_NE(emitUartTop(*f.c->program, f.names, o).error, "");
  o.hdlDir = std::string(GAPPS_SOURCE_DIR) + "/hdl";
  o.timeoutBits = 5;
  EXPECT_NE(emitUartTop(*f.c->program, f.names, o).error, "");
}

}  // namespace
}  // namespace gapps
