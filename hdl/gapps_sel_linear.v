// gapps_sel_linear: the `linear` selector of the gapps circuit, hand-written.
//
// Picks the data of the FIRST valid pair among N (valid[i], data[i*W +: W]) pairs,
// priority index 0 highest; `any` says some pair is valid; when none is, `out` is
// the caller-supplied default `dflt`. Purely combinational, Verilog-2005.
//
// Structure: a priority chain of 2:1 muxes built from the last pair to the first,
//   c[N] = dflt,  c[i] = valid[i] ? data[i] : c[i+1],  out = c[0],
// plus any = |valid (an OR tree).
// Depth: N mux levels (the chain is never rebalanced by yosys/abc), so O(N).
// Size:  N muxes of W bits + (N-1) ORs, i.e. N*W + N - 1 cells after
//        `synth -flatten` (N=16, W=16: 271 cells, depth 16).
// Each chain stage is its own named wire (generate block `stg[i]`), so Verilator
// sees no self-referencing vector (no UNOPTFLAT).
`default_nettype none

module gapps_sel_linear #(
    parameter N = 4,   // number of pairs, N >= 1
    parameter W = 8    // data width, W >= 1
) (
    input  wire [N-1:0]   valid,
    input  wire [N*W-1:0] data,
    input  wire [W-1:0]   dflt,
    output wire           any,
    output wire [W-1:0]   out
);
    genvar i;
    generate
        for (i = 0; i < N; i = i + 1) begin : stg
            wire [W-1:0] c;   // choice among pairs i..N-1, else dflt
            if (i == N - 1) begin : last
                assign c = valid[i] ? data[i*W +: W] : dflt;
            end else begin : mid
                assign c = valid[i] ? data[i*W +: W] : stg[i+1].c;
            end
        end
    endgenerate

    assign any = |valid;
    assign out = stg[0].c;
endmodule

`default_nettype wire
