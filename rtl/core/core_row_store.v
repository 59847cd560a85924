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

    genvar gr, gc;
    generate
        for (gc = 0; gc < NC; gc = gc + 1) begin : g_col
            wire [47:0] g_val  = rhu(i_acc[gc*RW +: RW], G_SH);
            wire [47:0] ab_val = rhu(i_acc[gc*RW +: RW], A_SH);
            for (gr = 0; gr < N; gr = gr + 1) begin : g_g
                localparam integer GW = gr * NC + gc;   // word index
                localparam integer GS = GW / LANES;     // its PC step (GW < 21)
                reg [47:0] q;
                if (GW < 21) begin : g_pfx
                    always @(posedge i_clk)
                        if (i_g_we && i_row == gr) q <= g_val;
                        else if (i_pfx_we && i_pfx_step == GS[2:0])
                            q <= i_pfx[(GW % LANES)*48 +: 48];
                end else begin : g_only
                    always @(posedge i_clk)
                        if (i_g_we && i_row == gr) q <= g_val;
                end
                assign o_g_flat[GW*48 +: 48] = q;
            end
            for (gr = 0; gr < 6; gr = gr + 1) begin : g_ab
                reg [47:0] q;
                always @(posedge i_clk)
                    if (i_ab_we && i_row == gr) q <= ab_val;
                assign o_ab_flat[(gr*NC + gc)*48 +: 48] = q;
            end
        end
    endgenerate

endmodule

`default_nettype wire
