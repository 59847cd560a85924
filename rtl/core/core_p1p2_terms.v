// core_p1p2_terms.v: the terms the sequencer presents to the MAC array in
// P1 (G = W [H | y]) and P2 ([A | b] = H^T G), and the diagonal-W test.
//
// Purpose: in P1, row i, term k: a = W[i][k], b = [H | y][k] (a diagonal W:
// only k = i, one term per row, first and last at once); in P2, row i,
// term k: a = H[k][i] (H^T by addressing), b = G[k]. Q1.31 inputs are
// sign-extended to 48 bits. Combinational: the array registers its
// operands.
//
// Each operand comes through a small multiplexer over one index (row k,
// or column k) per column, instead of a full multiplexer over a whole
// matrix per operand; the flat buses are split into word arrays once, so
// that every variable-index read is a word multiplexer (a bit-offset
// select on a flat bus would synthesize into a barrel shifter per read).
`default_nettype none

module core_p1p2_terms #(
    parameter integer N  = 6,   // rows of H
    parameter integer NC = 7,   // array columns: [H | y]
    parameter integer CW = 8    // width of the row and term counters
) (
    input  wire [N*6*32-1:0]  i_h_flat,    // H[i][j] at [(6*i+j)*32 +: 32]
    input  wire [N*N*32-1:0]  i_w_flat,    // W[i][j] at [(N*i+j)*32 +: 32]
    input  wire [N*32-1:0]    i_y_flat,    // y[i] at [i*32 +: 32]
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
    output wire [NC*48-1:0]   o_b,         // operand b of column c at [c*48 +: 48]
    output wire               o_w_is_diag  // every word of W above the diagonal is zero
);

    // ==================================================================
    // Declarations: word views of the inputs
    // ==================================================================
    localparam integer  NM1_I = N - 1;
    localparam [CW-1:0] NM1   = NM1_I[CW-1:0];
    wire [31:0] h_w [0:N*6-1];
    wire [31:0] w_w [0:N*N-1];
    wire [31:0] y_w [0:N-1];
    wire [47:0] g_w [0:N*NC-1];
    genvar gi, sc, sr;
    generate
        for (gi = 0; gi < N * 6; gi = gi + 1) begin : g_hw
            assign h_w[gi] = i_h_flat[gi*32 +: 32];
        end
        for (gi = 0; gi < N * N; gi = gi + 1) begin : g_ww
            assign w_w[gi] = i_w_flat[gi*32 +: 32];
        end
        for (gi = 0; gi < N; gi = gi + 1) begin : g_yw
            assign y_w[gi] = i_y_flat[gi*32 +: 32];
        end
        for (gi = 0; gi < N * NC; gi = gi + 1) begin : g_gw
            assign g_w[gi] = i_g_flat[gi*48 +: 48];
        end
    endgenerate
    function [47:0] sx32(input [31:0] v);
        sx32 = {{16{v[31]}}, v};
    endfunction

    // ==================================================================
    // The diagonal-W test: the triangle the core reads, above the diagonal
    // ==================================================================
    wire [N*N-1:0] w_upper_nz;
    generate
        for (gi = 0; gi < N * N; gi = gi + 1) begin : g_wnz
            if ((gi % N) > (gi / N)) begin : g_up
                assign w_upper_nz[gi] = |w_w[gi];
            end else begin : g_lo
                assign w_upper_nz[gi] = 1'b0;
            end
        end
    endgenerate
    assign o_w_is_diag = ~|w_upper_nz;

    // ==================================================================
    // Selection networks
    //   W[i][k], y[k]   P1's a and b_6 (wires, not functions: a function
    //                   reading w_w in a continuous assignment would not be
    //                   re-evaluated when W changes under Icarus)
    //   hsel[c] = H[k][c]   P1's b_c
    //   gsel[c] = G[k][c]   P2's b_c
    //   h_t = H[k][i]       P2's a (the transpose stage)
    // ==================================================================
    wire [2*CW-1:0] w_idx = i_row * N[CW-1:0] + {{CW{1'b0}}, i_term};
    wire [31:0]     w_sel = w_w[{{(32-2*CW){1'b0}}, w_idx}];
    wire [31:0]     y_sel = y_w[{{(32-CW){1'b0}}, i_term}];
    wire [31:0]     hsel [0:5];
    wire [47:0]     gsel [0:NC-1];
    wire [31:0]     h_t;
    transpose #(.ROWS(N), .COLS(6), .W(32), .IW(CW)) u_transpose (
        .i_m_flat(i_h_flat), .i_row(i_row), .i_col(i_term), .o_word(h_t));
    generate
        for (sc = 0; sc < 6; sc = sc + 1) begin : g_hsel
            wire [31:0] col [0:N-1];
            for (sr = 0; sr < N; sr = sr + 1) begin : g_r
                assign col[sr] = h_w[sr*6 + sc];
            end
            assign hsel[sc] = col[i_term[$clog2(N)-1:0]];
        end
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
    assign o_a     = i_p1 ? sx32(w_sel) : sx32(h_t);
    generate
        for (sc = 0; sc < 6; sc = sc + 1) begin : g_b
            assign o_b[sc*48 +: 48] = i_p1 ? sx32(hsel[sc]) : gsel[sc];
        end
    endgenerate
    assign o_b[6*48 +: 48] = i_p1 ? sx32(y_sel) : gsel[6];

endmodule

`default_nettype wire
