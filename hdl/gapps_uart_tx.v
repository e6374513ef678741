// gapps_uart_tx: an 8N1 serial transmitter (hand-written; gapps copies it into
// the <module>_uart.v files it emits, see compiler/verilog_uart.h).
//
// `start` with `data` begins a frame when `busy` is 0 (a start while busy is
// ignored): a start bit, 8 data bits LSB first, a stop bit, each CLKS_PER_BIT
// clocks. `busy` is high from the clock after `start` to the end of the stop
// bit. The line idles high, also in reset. Cost: a clog2(CLKS_PER_BIT)-bit
// counter, a 4-bit bit counter, a 9-bit shift register.
`default_nettype none
module gapps_uart_tx #(
    parameter integer CLKS_PER_BIT = 104
) (
    input  wire       clk,
    input  wire       rst,
    input  wire       start,
    input  wire [7:0] data,
    output wire       busy,
    output wire       tx
);
    localparam integer CW = CLKS_PER_BIT < 2 ? 1 : $clog2(CLKS_PER_BIT);
    localparam [CW-1:0] FULL = CLKS_PER_BIT[CW-1:0] - 1'b1;

    reg [8:0] shift = 9'h1FF;  // shift[0] is on the line
    reg [3:0] left = 4'd0;     // bits still to send after the current one; 0 with active=0: idle
    reg       active = 1'b0;
    reg [CW-1:0] count = {CW{1'b0}};

    assign tx = shift[0];
    assign busy = active;

    always @(posedge clk) begin
        if (rst) begin
            shift <= 9'h1FF;
            left <= 4'd0;
            active <= 1'b0;
            count <= {CW{1'b0}};
        end else if (!active) begin
            if (start) begin
                shift <= {data, 1'b0};  // the start bit first
                left <= 4'd9;           // 8 data bits and the stop bit follow
                active <= 1'b1;
                count <= {CW{1'b0}};
            end
        end else if (count == FULL) begin
            count <= {CW{1'b0}};
            if (left == 4'd0) active <= 1'b0;  // the stop bit has had its full period
            else begin
                shift <= {1'b1, shift[8:1]};  // ones shift in: the stop bit and idle
                left <= left - 1'b1;
            end
        end else count <= count + 1'b1;
    end
endmodule
`default_nettype wire
