// core_p1p2_terms.v: the terms the sequencer presents to the MAC array in
// P1 (G = W [H | y]) and P2 ([A | b] = H^T G), and the read of the inputs
// they come from.
//
// Purpose: in P1, row i, term k: a = W[i][k], b = [H | y][k] (a diagonal W:
// only k = i, one term per row, first and last at once); in P2, row i,
// term k: a = H[k][i] (H^T by addressing), b = G[k]. The inputs are read
// from the register file's bank (regs_input_bank) at row i = i_row and term
// k = i_term: o_in_row and o_in_term are those counters, and the words come
// back in the same cycle (H's row k, W[i][k], y[k]). Q1.31 inputs are
// sign-extended to 48 bits. Combinational: the array registers its
// operands.
//
// G's operands come through a small multiplexer over one index (row k)
// per column, instead of a full multiplexer over the whole matrix; the
// flat bus is split into a word array once, so that every variable-index
// read is a word multiplexer (a bit-offset select on a flat bus would
// synthesize into a barrel shifter per read).
`default_nettype none

module core_p1p2_terms #(
    parameter integer N  = 6,   // rows of H
    parameter integer NC = 7,   // array columns: [H | y]
    parameter integer CW = 8    // width of the row and term counters
) (
    output wire [CW-1:0]      o_in_row,    // the inputs' read: row i ...
    output wire [CW-1:0]      o_in_term,   // ... and term k
    input  wire [6*32-1:0]    i_in_h,      // H[k][j] at [j*32 +: 32]
    input  wire [31:0]        i_in_w,      // W[i][k]
    input  wire [31:0]        i_in_y,      // y[k]
    input  wire [N*NC*48-1:0] i_g_flat,    // G[i][c] at word NC i + c
    input  wire               i_p1,        // P1 issues this cycle
    input  wire               i_p2,        // P2 issues this cycle
    input  wire               i_w_diag,    // this run's W is diagonal (latched at START)
    input  wire [CW-1:0]      i_row,       // row i
    input  wire [CW-1:0]      i_term,      // term k
    output wire               o_valid,     // a term for the array
    output wire               o_first,     // first term of its sum
    output wire               o_last,      // last term of its sum
    output wire [47:0]        o_a,         // operand a, broadcast
    output wire [NC*48-1:0]   o_b          // operand b of column c at [c*48 +: 48]
);

    // ==================================================================
    // Declarations: word views of the inputs
    // ==================================================================
    localparam integer  NM1_I = N - 1;
    localparam [CW-1:0] NM1   = NM1_I[CW-1:0];
    wire [31:0] h_w [0:7];                 // H[k][j] (j = 6, 7: 0)
    wire [47:0] g_w [0:N*NC-1];
    genvar gi, sc, sr;
    generate
        for (gi = 0; gi < 6; gi = gi + 1) begin : g_hw
            assign h_w[gi] = i_in_h[gi*32 +: 32];
        end
        assign h_w[6] = 32'd0;
        assign h_w[7] = 32'd0;
        for (gi = 0; gi < N * NC; gi = gi + 1) begin : g_gw
            assign g_w[gi] = i_g_flat[gi*48 +: 48];
        end
    endgenerate
    function [47:0] sx32(input [31:0] v);
        sx32 = {{16{v[31]}}, v};
    endfunction
    assign o_in_row  = i_row;
    assign o_in_term = i_term;

    // ==================================================================
    // Selection networks
    //   H[k][c]             P1's b_c (the read's row k, word c)
    //   gsel[c] = G[k][c]   P2's b_c
    //   h_t = H[k][i]       P2's a (the read's row k, word i: the transpose)
    // ==================================================================
    wire [47:0]     gsel [0:NC-1];
    wire [31:0]     h_t = h_w[i_row[2:0]];
    generate
        for (sc = 0; sc < NC; sc = sc + 1) begin : g_gsel
            wire [47:0] col [0:N-1];
            for (sr = 0; sr < N; sr = sr + 1) begin : g_r
                assign col[sr] = g_w[sr*NC + sc];
            end
            assign gsel[sc] = col[i_term[$clog2(N)-1:0]];
        end
    endgenerate

    // ==================================================================
    // The term of this cycle
    // ==================================================================
    assign o_valid = i_p1 || i_p2;
    assign o_first = (i_p1 && i_w_diag) || (i_term == {CW{1'b0}});
    assign o_last  = (i_p1 && i_w_diag) || (i_term == NM1);
    assign o_a     = i_p1 ? sx32(i_in_w) : sx32(h_t);
    generate
        for (sc = 0; sc < 6; sc = sc + 1) begin : g_b
            assign o_b[sc*48 +: 48] = i_p1 ? sx32(h_w[sc]) : gsel[sc];
        end
    endgenerate
    assign o_b[6*48 +: 48] = i_p1 ? sx32(i_in_y) : gsel[6];

endmodule

`default_nettype wire
