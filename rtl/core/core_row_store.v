// core_row_store.v: the rows of G (P1) and [A | b] (P2) as the MAC array
// finishes them, rounded half up to 48-bit words; G's first 21 words
// double as P_fx once G is dead.
//
// Purpose: sums of a run come out of the array a row at a time, one word
// per column: G[i][c] = rhu(sum, G_SH) for the first N rows (i_g_we), then
// [A | b][j][c] = rhu(sum, A_SH) for the next 6 (i_ab_we), row i_row.
// After P2, PC writes P in block fixed point (P_fx) into G's words 0..20,
// LANES words a step (step m: words LANES m .. LANES m + LANES - 1).
// Every word has one source and a row enable: plain registers.
`default_nettype none

module core_row_store #(
    parameter integer N     = 6,    // rows of G
    parameter integer NC    = 7,    // words per row (array columns: [H | y])
    parameter integer RW    = 100,  // width of the array's sums
    parameter integer G_SH  = 18,   // rounding shift of G's sums
    parameter integer A_SH  = 34,   // rounding shift of A's and b's sums
    parameter integer LANES = 3     // P_fx words written per PC step
) (
    input  wire                  i_clk,      // clock
    input  wire [NC*RW-1:0]      i_acc,      // the array's sums, column c at [c*RW +: RW]
    input  wire                  i_g_we,     // the sums are G's row i_row
    input  wire                  i_ab_we,    // the sums are [A | b]'s row i_row
    input  wire [7:0]            i_row,      // the row
    input  wire                  i_pfx_we,   // a PC step is written back
    input  wire [2:0]            i_pfx_step, // which step
    input  wire [LANES*48-1:0]   i_pfx,      // its words, lane l at [l*48 +: 48]
    output wire [N*NC*48-1:0]    o_g_flat,   // G[i][c] (P_fx[k] for k < 21) at word NC i + c
    output wire [6*NC*48-1:0]    o_ab_flat   // [A | b][j][l] at word NC j + l (l = 6 is b)
);

    // round half up and keep 48 bits: floor(v / 2^s + 1/2)
    // (only the low 48 bits of the shifted sum are kept: the caller's bound
    // guarantees the rounded value fits)
    function [47:0] rhu(input [RW-1:0] v, input integer s);
        /* verilator lint_off UNUSEDSIGNAL */
        reg [RW-1:0] t;
        /* verilator lint_on UNUSEDSIGNAL */
        begin
            t   = $signed(v + ({{(RW-1){1'b0}}, 1'b1} << (s - 1))) >>> s;
            rhu = t[47:0];
        end
    endfunction

    // One process over every word: the hardware is the same registers,
    // each with one source and a row enable (word NC i + c of G loads
    // rhu(column c, G_SH) when i_g_we and i_row = i, or its P_fx lane when
    // i_pfx_we and i_pfx_step is its PC step; [A | b]'s likewise with
    // A_SH), and each column's rounding is one adder shared by its rows.
    // Written so, a simulator forms the roundings only in the cycles that
    // store them (docs/architecture.md, "Simulation speed").
    reg [N*NC*48-1:0] g_q;    // G[i][c] (P_fx[k] for k < 21) at word NC i + c
    reg [6*NC*48-1:0] ab_q;   // [A | b][j][l] at word NC j + l
    integer r, c;

    always @(posedge i_clk) begin
        if (i_g_we || i_pfx_we)
            for (r = 0; r < N; r = r + 1)
                for (c = 0; c < NC; c = c + 1)
                    if (i_g_we && {24'd0, i_row} == r)
                        g_q[(r*NC + c)*48 +: 48] <= rhu(i_acc[c*RW +: RW], G_SH);
                    else if (i_pfx_we && r*NC + c < 21 && {29'd0, i_pfx_step} == (r*NC + c) / LANES)
                        g_q[(r*NC + c)*48 +: 48] <= i_pfx[((r*NC + c) % LANES)*48 +: 48];
        if (i_ab_we)
            for (r = 0; r < 6; r = r + 1)
                for (c = 0; c < NC; c = c + 1)
                    if ({24'd0, i_row} == r)
                        ab_q[(r*NC + c)*48 +: 48] <= rhu(i_acc[c*RW +: RW], A_SH);
    end

    assign o_g_flat  = g_q;
    assign o_ab_flat = ab_q;

endmodule

`default_nettype wire
