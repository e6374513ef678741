// The serial top's test bench: see testbench_uart.h.
#include "sim/testbench_uart.h"

#include <fmt/format.h>

#include "ir/eval.h"
#include "sim/vectors.h"

namespace gapps::sim {

UartTestbench generateUartTestbench(const Program& p, const VerilogNames& names, const UartEmitResult& top,
                                    const UartTestbenchOptions& o) {
  (void)names;
  const UartRegisterMap& m = top.map;
  UartTestbench t;
  t.module = top.topModule + "_tb";
  t.tbFile = t.module + ".v";
  t.vectorFile = top.topModule + "_vectors.hex";
  size_t inBytes = 0, outBytes = 0;
  for (const UartRegister& r : m.inputs) inBytes += static_cast<size_t>(r.bytes);
  for (const UartRegister& r : m.outputs) outBytes += static_cast<size_t>(r.bytes);
  const size_t rowBytes = inBytes + outBytes;
  // The vectors and their golden bytes.
  Evaluator ev(p);
  VectorSource src(p.inputs(), o.seed, o.vectors);
  std::vector<i128> in;
  EvalResult r;
  for (uint64_t v = 0; v < o.vectors; ++v) {
    src.at(v, in);
    ev.run(in, r);
    std::string line;
    auto put = [&](i128 value, const UartRegister& reg) {
      uint64_t u = rawBits(value, 8 * reg.bytes >= 64 ? 64 : 8 * reg.bytes);
      for (int b = 0; b < reg.bytes; ++b) line += fmt::format("{:02x}", (u >> (8 * b)) & 0xFF);
    };
    for (size_t i = 0; i < in.size(); ++i) put(fromRaw(rawBits(in[i], m.inputs[i].width), m.inputs[i].width, m.inputs[i].isSigned), m.inputs[i]);
    for (size_t f = 0; f < m.outputs.size(); ++f)
      put(f < p.fields().size() ? r.fields[f] : (r.error ? 1 : 0), m.outputs[f]);
    t.hex += line + "\n";
  }
  long cpb = (o.clockHz + o.baud / 2) / o.baud;
  std::string& s = t.tb;
  s += fmt::format("// {}: the self-checking test bench of {} (the serial interface of {}), written by gapps {}.\n",
                   t.tbFile, top.topModule, names.module, o.toolVersion);
  s += fmt::format("// Vectors: {} ({} rows: {} input bytes, then {} expected output bytes). Run:\n", t.vectorFile,
                   o.vectors, inBytes, outBytes);
  s += fmt::format("//   iverilog -g2005 -o {0}.vvp {1} {2}.v {3}.v && vvp -n {0}.vvp\n", t.module, t.tbFile,
                   names.module, top.topModule);
  s += "`default_nettype none\n";
  s += fmt::format("module {};\n", t.module);
  s += fmt::format(
      "    localparam integer CLK_HZ = {}, BAUD = {}, TIMEOUT_BITS = {};\n"
      "    localparam integer CPB = {};  // clocks per bit, as the top computes it\n"
      "    localparam integer NROWS = {}, IN_BYTES = {}, OUT_BYTES = {}, ROW_BYTES = {};\n",
      o.clockHz, o.baud, o.timeoutBits, cpb, o.vectors, inBytes, outBytes, rowBytes);
  s += "    reg clk = 1'b0;\n    always #5 clk = ~clk;\n    reg rx = 1'b1;\n    wire tx, error;\n";
  s += fmt::format("    {} #(.CLK_HZ(CLK_HZ), .BAUD(BAUD), .TIMEOUT_BITS(TIMEOUT_BITS)) dut (\n"
                   "        .clk(clk), .rx(rx), .tx(tx), .error(error));\n",
                   top.topModule);
  s += "    reg [8*ROW_BYTES-1:0] rows [0:NROWS-1];\n";
  s += R"(    // The receiver: decodes tx into a queue, in a process of its own.
    reg [7:0] rxq [0:1023];
    integer rxq_w = 0, rxq_r = 0, bad_stops = 0, mismatches = 0;
    reg [7:0] rsh;
    integer ri;
    initial begin : receiver
        forever begin
            @(negedge tx);
            repeat (CPB / 2) @(posedge clk);
            for (ri = 0; ri < 8; ri = ri + 1) begin
                repeat (CPB) @(posedge clk);
                rsh[ri] = tx;
            end
            repeat (CPB) @(posedge clk);
            if (!tx) bad_stops = bad_stops + 1;
            else begin
                rxq[rxq_w % 1024] = rsh;
                rxq_w = rxq_w + 1;
            end
        end
    end
    integer si;
    task send_byte(input [7:0] b);
        begin
            rx = 1'b0;
            repeat (CPB) @(posedge clk);
            for (si = 0; si < 8; si = si + 1) begin
                rx = b[si];
                repeat (CPB) @(posedge clk);
            end
            rx = 1'b1;
            repeat (CPB) @(posedge clk);
        end
    endtask
    integer waited;
    // Waits for n bytes (up to 11 bit times a byte, for the gaps between them, and 40 more); ok = 1 when they came.
    task wait_bytes(input integer n, output ok);
        begin
            waited = 0;
            while (rxq_w - rxq_r < n && waited < (11 * n + 40) * CPB) begin
                @(posedge clk);
                waited = waited + 1;
            end
            ok = rxq_w - rxq_r >= n;
        end
    endtask
    reg [8*ROW_BYTES-1:0] row;
    reg ok;
    reg [7:0] got;
    integer v, k;
    initial begin
        $readmemh(")";
  s += t.vectorFile;
  s += fmt::format(R"(", rows);
        repeat (20 * CPB) @(posedge clk);  // the power-on reset, a quiet line
        for (v = 0; v < NROWS; v = v + 1) begin
            row = rows[v];
            send_byte(8'h{:02X});  // 'U': the inputs, then commit
            send_byte(8'h{:02X});
            send_byte(8'h{:02X});
            send_byte(IN_BYTES[7:0]);
            for (k = 0; k < IN_BYTES; k = k + 1) send_byte(row[8 * (ROW_BYTES - 1 - k) +: 8]);
            wait_bytes(1, ok);
            if (!ok || rxq[rxq_r % 1024] !== 8'h{:02X}) begin
                mismatches = mismatches + 1;
                if (mismatches <= 5) $display("mismatch: vector %0d: the update frame was not acknowledged", v);
            end
            rxq_r = rxq_w;
            send_byte(8'h{:02X});  // 'R': the outputs
            send_byte(8'h{:02X});
            send_byte(8'h{:02X});
            send_byte(OUT_BYTES[7:0]);
            wait_bytes(1 + OUT_BYTES, ok);
            if (!ok) begin
                mismatches = mismatches + 1;
                if (mismatches <= 5) $display("mismatch: vector %0d: the read frame was not answered", v);
            end else begin
                for (k = 0; k < OUT_BYTES; k = k + 1) begin
                    got = rxq[(rxq_r + 1 + k) % 1024];
                    if (got !== row[8 * (OUT_BYTES - 1 - k) +: 8]) begin
                        mismatches = mismatches + 1;
                        if (mismatches <= 5)
                            $display("mismatch: vector %0d: output byte %0d is %h, expected %h", v, k, got,
                                     row[8 * (OUT_BYTES - 1 - k) +: 8]);
                    end
                end
                if (error !== row[0]) begin
                    mismatches = mismatches + 1;
                    if (mismatches <= 5) $display("mismatch: vector %0d: the error pin is %b", v, error);
                end
            end
            rxq_r = rxq_w;
        end
        if (bad_stops != 0) mismatches = mismatches + 1;
        $display("%0d vectors, %0d mismatches", NROWS, mismatches);
        if (mismatches == 0) $display("PASS");
        else $display("FAIL");
        $finish;
    end
endmodule
`default_nettype wire
)",
                   kUartCmdUpdate, kUartInputBase & 0xFF, kUartInputBase >> 8, kUartAck, kUartCmdRead,
                   kUartOutputBase & 0xFF, kUartOutputBase >> 8);
  return t;
}

}  // namespace gapps::sim
