// gapps_sel_log: the `log` selector of the gapps circuit, hand-written.
//
// Same function and ports as gapps_sel_linear: picks the data of the FIRST valid
// pair among N (valid[i], data[i*W +: W]) pairs, priority index 0 highest; `any`
// says some pair is valid; when none is, `out` is the caller's default `dflt`.
// Purely combinational, Verilog-2005; any N >= 1 (not only powers of two).
//
// Structure: a balanced binary tree of first-valid nodes. Level 0 holds the N
// pairs; level l holds ceil(N / 2^l) nodes, node j of level l combining nodes
// 2j (left, higher priority) and 2j+1 (right) of level l-1:
//   (v, d) = (v1 | v2, v1 ? d1 : d2)
// A node without a right sibling (odd count) is passed through unchanged (no
// cells). The root is level L = ceil(log2 N); then
//   any = v_root,  out = v_root ? d_root : dflt.
// The operator is associative, so the tree equals the chain for any shape.
// Depth: L tree levels + 1 final mux = ceil(log2(2N)) levels of 2-input gates
//        or muxes (N=16: 5, N=64: 7, N=256: 9).
// Size:  N-1 muxes of W bits + N-1 ORs + W final muxes, i.e. N*W + N - 1 cells,
//        the same as the chain.
// One named wire per tree node (generate blocks lvl[l].node[j], wires nv, nd):
// packing the tree into one vector would make Verilator report UNOPTFLAT.
// `gapps emit` generates its selector per program instead (compiler/verilog.cpp):
// a tree of the same nodes with the defaults as its last leaf, the largest power
// of two of leaves on each node's right, ceil(log2(N+1)) levels and no more
// iCE40 LUTs than the chain (bench/results/selector.md); this module is the
// textbook tree, for use in hand-written designs.
`default_nettype none

module gapps_sel_log #(
    parameter N = 4,   // number of pairs, N >= 1
    parameter W = 8    // data width, W >= 1
) (
    input  wire [N-1:0]   valid,
    input  wire [N*W-1:0] data,
    input  wire [W-1:0]   dflt,
    output wire           any,
    output wire [W-1:0]   out
);
    // number of tree levels above the leaves: ceil(log2 N), 0 for N = 1
    localparam integer L = (N > 1) ? $clog2(N) : 0;

    genvar l, j;
    generate
        for (l = 0; l <= L; l = l + 1) begin : lvl
            // level l has ceil(N / 2^l) nodes; level l-1 has ceil(N / 2^(l-1))
            for (j = 0; j < ((N + (1 << l) - 1) >> l); j = j + 1) begin : node
                wire         nv;   // some pair under this node is valid
                wire [W-1:0] nd;   // data of the first valid pair under this node
                if (l == 0) begin : leaf
                    assign nv = valid[j];
                    assign nd = data[j*W +: W];
                end else if (2*j + 1 < ((N + (1 << (l-1)) - 1) >> (l-1))) begin : pair
                    assign nv = lvl[l-1].node[2*j].nv | lvl[l-1].node[2*j+1].nv;
                    assign nd = lvl[l-1].node[2*j].nv ? lvl[l-1].node[2*j].nd
                                                      : lvl[l-1].node[2*j+1].nd;
                end else begin : pass
                    assign nv = lvl[l-1].node[2*j].nv;
                    assign nd = lvl[l-1].node[2*j].nd;
                end
            end
        end
    endgenerate

    assign any = lvl[L].node[0].nv;
    assign out = lvl[L].node[0].nv ? lvl[L].node[0].nd : dflt;
endmodule

`default_nettype wire
