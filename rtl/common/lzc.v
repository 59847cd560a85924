// lzc.v: leading-zero counter.
//
// Purpose: combinational count of the leading zeros of i_data, used by the
// normalizers of the floating-point units. An all-zero input gives WIDTH.
//
// Parameters:
//   WIDTH : width of the input vector
//   CW    : width of the count (derived; wide enough to hold WIDTH)
`default_nettype none

module lzc #(
    parameter integer WIDTH = 32,                // input width in bits
    parameter integer CW    = $clog2(WIDTH + 1)  // count width (do not override)
) (
    input  wire [WIDTH-1:0] i_data,   // vector to scan, MSB first
    output reg  [CW-1:0]    o_count   // number of leading zeros (WIDTH if zero)
);

    // ------------------------------------------------------------------
    // A binary tree over the input padded to P = 2^LOGP > WIDTH bits with
    // ones below the LSB (so the root always finds a one, and an all-zero
    // input counts WIDTH). Heap numbering: node 1 is the root, nodes 2i and
    // 2i+1 are the MSB-side and LSB-side halves of node i, and leaf P + k
    // is padded bit P-1-k. A node at level lv (2^lv bits) holds "has a one"
    // and the leading-zero count of its bits: the MSB half's count if that
    // half has a one, else 2^(lv-1) plus the LSB half's. Depth: LOGP 2:1
    // muxes. The node values are word arrays, so that a simulator updates
    // each alone instead of reassembling one long vector.
    // ------------------------------------------------------------------
    localparam integer LOGP = $clog2(WIDTH + 1);  // tree levels
    localparam integer P    = 1 << LOGP;          // padded width

    wire [P-1:0]    pad = {i_data, {(P - WIDTH){1'b1}}};
    wire            v [1:2*P-1] /* verilator split_var */;  // node has a one
    wire [LOGP-1:0] c [1:2*P-1] /* verilator split_var */;  // node's leading zeros

    genvar lv, k;
    generate
        for (k = 0; k < P; k = k + 1) begin : g_leaf
            assign v[P + k] = pad[P - 1 - k];
            assign c[P + k] = {LOGP{1'b0}};
        end
        for (lv = 1; lv <= LOGP; lv = lv + 1) begin : g_level
            localparam [LOGP-1:0] HALF = 1 << (lv - 1);  // bits per child
            for (k = 0; k < (P >> lv); k = k + 1) begin : g_node
                localparam integer I = (P >> lv) + k;    // this node
                assign v[I] = v[2*I] | v[2*I + 1];
                assign c[I] = v[2*I] ? c[2*I] : (c[2*I + 1] | HALF);
            end
        end
    endgenerate

    // The count is at most WIDTH < 2^CW (CW = LOGP). The root's "has a
    // one" is always 1 (the padding), so nothing reads it.
    /* verilator lint_off UNUSEDSIGNAL */
    wire            root_v = v[1];
    /* verilator lint_on UNUSEDSIGNAL */
    wire [LOGP-1:0] root_c = c[1];
    always @(*) o_count = root_c[CW-1:0];

`ifdef FORMAL
    // ==================================================================
    // Formal properties
    // ==================================================================
    // Proved for every input (`ivisnav formal --source rtl/common/lzc.v
    // --param WIDTH=...`; harness/cli/tests/formal.rs proves the widths
    // the units use, 27, 48 and 100, and a few more): the tree's count
    // equals a plain scan from the MSB, the definition above.
    integer f_i;            // bit scanned
    integer f_n;            // leading zeros found so far
    reg     f_one;          // a one has been seen
    always @(*) begin
        f_n   = 0;
        f_one = 1'b0;
        for (f_i = WIDTH - 1; f_i >= 0; f_i = f_i - 1) begin
            f_one = f_one | i_data[f_i];
            if (!f_one)
                f_n = f_n + 1;
        end
    end

    // No assumption restricts the input, so the proof cannot be vacuous
    // and there is no cover point (ABC's bmc3 takes none of a network
    // without state either).
    always @(*)
        assert(o_count == f_n[CW-1:0]);
`endif

endmodule

`default_nettype wire
