// transpose.v: the transpose stage, M^T read by addressing.
//
// Purpose: the paper reshuffles H into H^T before its systolic multiply.
// Here the second array pass, [A | b] = H^T G, consumes H^T one word per
// cycle (row j of A, term i: H^T[j][i]), so the transpose needs neither
// storage nor cycles: this module is the read port that turns an index
// pair of M^T into a word of the row-major M. It is a word multiplexer in
// two levels (the column of M, then the word of that column), so that no
// variable bit offset into the flat bus is ever formed (which would
// synthesize into a barrel shifter).
//
// Combinational: o_word follows the indices in the same cycle; the caller
// registers it (the array's operand register).
`default_nettype none

module transpose #(
    parameter integer ROWS = 6,   // rows of M (columns of M^T)
    parameter integer COLS = 6,   // columns of M (rows of M^T)
    parameter integer W    = 32,  // word width
    parameter integer IW   = 8    // index width
) (
    input  wire [ROWS*COLS*W-1:0] i_m_flat,  // M[r][c] at [(COLS*r+c)*W +: W]
    input  wire [IW-1:0]          i_row,     // row of M^T (a column of M), < COLS
    input  wire [IW-1:0]          i_col,     // column of M^T (a row of M), < ROWS
    output wire [W-1:0]           o_word     // M^T[i_row][i_col] = M[i_col][i_row]
);

    // ==================================================================
    // Declarations
    // ==================================================================
    localparam integer RB = (ROWS > 1) ? $clog2(ROWS) : 1;  // row-select bits
    localparam integer CB = (COLS > 1) ? $clog2(COLS) : 1;  // column-select bits

    // the high index bits are out of range by the callers' contract
    /* verilator lint_off UNUSEDSIGNAL */
    wire [IW-1:0] row_idx = i_row;
    wire [IW-1:0] col_idx = i_col;
    /* verilator lint_on UNUSEDSIGNAL */

    // ==================================================================
    // Column of M selected by the row index of M^T, then its word
    // ==================================================================
    wire [W-1:0] col_w [0:COLS-1];   // M[i_col][c] for every c
    wire [W-1:0] sel_w [0:(1<<CB)-1];

    genvar r, c;
    generate
        for (c = 0; c < COLS; c = c + 1) begin : g_col
            wire [W-1:0] words [0:(1<<RB)-1];
            for (r = 0; r < (1 << RB); r = r + 1) begin : g_word
                if (r < ROWS) begin : g_v
                    assign words[r] = i_m_flat[(COLS*r+c)*W +: W];
                end else begin : g_z
                    assign words[r] = {W{1'b0}};
                end
            end
            assign col_w[c] = words[col_idx[RB-1:0]];
        end
        for (c = 0; c < (1 << CB); c = c + 1) begin : g_sel
            if (c < COLS) begin : g_v
                assign sel_w[c] = col_w[c];
            end else begin : g_z
                assign sel_w[c] = {W{1'b0}};
            end
        end
    endgenerate

    assign o_word = sel_w[row_idx[CB-1:0]];

endmodule

`default_nettype wire
