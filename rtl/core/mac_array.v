// mac_array.v: linear systolic multiply-accumulate array.
//
// Purpose: COLS processing elements (mac_pe) share a broadcast operand a;
// element c multiplies it by its own operand b_c and accumulates, so one
// pass of K terms computes a row vector times a K x COLS matrix:
//   acc_c = sum_k a_k * B[k][c].
// The core uses it for G = W [H | y] (a = W_ik, B = [H | y]), for
// [A | b] = H^T G (a = H_ij, B = G), and through matvec_mac for the
// residual A x (a = x_l, B = A^T) and the correction P r (a = r_l,
// B = P). All sums are exact.
//
// Latency: 4 (mac_pe). o_valid pulses once per finished row.
`default_nettype none

module mac_array #(
    parameter integer COLS = 7,    // processing elements
    parameter integer AW   = 48,   // broadcast operand width (signed)
    parameter integer BW   = 48,   // per-element operand width (signed)
    parameter integer ACCW = 100   // accumulator width (signed)
) (
    input  wire                 i_clk,     // clock
    input  wire                 i_reset,   // synchronous, active high
    input  wire                 i_valid,   // a term is presented
    input  wire                 i_first,   // first term of a row
    input  wire                 i_last,    // last term of a row
    input  wire [AW-1:0]        i_a,       // broadcast operand
    input  wire [COLS*BW-1:0]   i_b,       // operand of element c at [c*BW +: BW]
    output wire                 o_valid,   // a row of sums is ready
    output wire [COLS*ACCW-1:0] o_acc      // sum of element c at [c*ACCW +: ACCW]
);

    wire [COLS-1:0] v;

    genvar c;
    generate
        for (c = 0; c < COLS; c = c + 1) begin : g_pe
            mac_pe #(.AW(AW), .BW(BW), .ACCW(ACCW)) u_pe (
                .i_clk(i_clk), .i_reset(i_reset), .i_valid(i_valid),
                .i_first(i_first), .i_last(i_last),
                .i_a(i_a), .i_b(i_b[c*BW +: BW]),
                .o_valid(v[c]), .o_acc(o_acc[c*ACCW +: ACCW]));
        end
    endgenerate

    // every element sees the same control, so they finish together
    assign o_valid = v[0];

    // only element 0's valid is needed; the others are identical
    /* verilator lint_off UNUSEDSIGNAL */
    wire unused_v = ^v[COLS-1:1];
    /* verilator lint_on UNUSEDSIGNAL */

endmodule

`default_nettype wire
