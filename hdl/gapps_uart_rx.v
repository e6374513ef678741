// gapps_uart_rx: an 8N1 serial receiver (hand-written; gapps copies it into the
// <module>_uart.v files it emits, see compiler/verilog_uart.h).
//
// CLKS_PER_BIT clocks per bit (12 MHz / 115200 -> 104, a 0.16% rate error).
// The line is synchronized by two flip-flops (rx is asynchronous to clk). A
// start bit is a falling edge held low to its middle (a glitch shorter than
// half a bit is ignored); the 8 data bits (LSB first) and the stop bit are
// sampled at their middles. `valid` pulses one clock with `data` when the stop
// bit is 1; `frame_err` pulses instead when it is 0 (a bad stop bit or a break).
// After a frame error the receiver waits for the line to return high before it
// looks for the next start bit, so a line held low cannot produce a stream of
// bytes. `line_low` is the synchronized line inverted, for the caller's idle
// timeout. Cost: a clog2(CLKS_PER_BIT)-bit counter, a 4-bit bit counter, 8 data
// and about 5 control flip-flops.
`default_nettype none
module gapps_uart_rx #(
    parameter integer CLKS_PER_BIT = 104
) (
    input  wire       clk,
    input  wire       rst,
    input  wire       rx,
    output reg        valid,
    output reg        frame_err,
    output reg  [7:0] data,
    output wire       line_low
);
    localparam integer CW = CLKS_PER_BIT < 2 ? 1 : $clog2(CLKS_PER_BIT);
    localparam [CW-1:0] FULL = CLKS_PER_BIT[CW-1:0] - 1'b1;
    localparam integer HALF_I = CLKS_PER_BIT / 2 - 1;
    localparam [CW-1:0] HALF = HALF_I[CW-1:0];
    localparam [1:0] IDLE = 2'd0, START = 2'd1, BITS = 2'd2, WAIT_HIGH = 2'd3;

    reg       sync0 = 1'b1, sync1 = 1'b1;
    reg [1:0] state = IDLE;
    reg [CW-1:0] count = {CW{1'b0}};
    reg [3:0] nbit = 4'd0;  // 0..7 data bits, 8 the stop bit
    reg [7:0] shift = 8'd0;

    assign line_low = ~sync1;

    always @(posedge clk) begin
        sync0 <= rx;
        sync1 <= sync0;
        valid <= 1'b0;
        frame_err <= 1'b0;
        if (rst) begin
            state <= IDLE;
            count <= {CW{1'b0}};
            nbit <= 4'd0;
            data <= 8'd0;
        end else begin
            case (state)
                IDLE:
                    if (!sync1) begin
                        state <= START;
                        count <= {CW{1'b0}};
                    end
                START:  // to the middle of the start bit
                    if (sync1) state <= IDLE;  // a glitch, not a start bit
                    else if (count == HALF) begin
                        state <= BITS;
                        count <= {CW{1'b0}};
                        nbit <= 4'd0;
                    end else count <= count + 1'b1;
                BITS:   // one bit period from middle to middle
                    if (count == FULL) begin
                        count <= {CW{1'b0}};
                        if (nbit == 4'd8) begin
                            if (sync1) begin
                                valid <= 1'b1;
                                data <= shift;
                                state <= IDLE;
                            end else begin
                                frame_err <= 1'b1;
                                state <= WAIT_HIGH;
                            end
                        end else begin
                            shift <= {sync1, shift[7:1]};
                            nbit <= nbit + 1'b1;
                        end
                    end else count <= count + 1'b1;
                default:  // WAIT_HIGH: after a frame error, until the line is idle again
                    if (sync1) state <= IDLE;
            endcase
        end
    end
endmodule
`default_nettype wire
