// core_rank_seed.v: the rank proof's seed coordinate and its diagonal
// word (after a failed certificate).
//
// Purpose: the rank proof (docs/numerics.md, "The rank proof";
// harness/model/src/model/core_model/rank.rs) seeds its Rayleigh quotient
// with column c of P_fx, c the row of the first entry of P (upper
// triangle, row-major) whose biased exponent is E_max, and bounds its
// tolerance by A's diagonal word c at the run's A shift. At i_take (the
// certificate's verdict) c is registered from P's exponents; in the next
// cycle the bit length of A[c][c] (0 unless it is positive). Both hold
// until the next i_take. P, E_max and A do not change in between (INV,
// PC and NORM are done when the certificate's verdict comes).
`default_nettype none

module core_rank_seed #(
    parameter integer WA = 52            // width of A's words (a bit length fits 6 bits: WA <= 63)
) (
    input  wire               i_clk,      // clock
    input  wire               i_take,     // the certificate's verdict: take c now
    input  wire [21*32-1:0]   i_p_flat,   // P (binary32), entry k at [k*32 +: 32]
    input  wire [7:0]         i_e_max,    // E_max, the largest biased exponent of P
    input  wire [6*WA-1:0]    i_diag_flat,// A[j][j] at the run's A shift, at [j*WA +: WA]
    output reg  [2:0]         o_c,        // the seed's coordinate (from the cycle after i_take)
    output reg  [5:0]         o_len       // the bit length of A[c][c], 0 unless positive (one cycle later)
);

    // ==================================================================
    // Declarations
    // ==================================================================
    // entry k of the upper triangle is in row tri_row(k)
    function [2:0] tri_row(input integer k);
        integer i, first;
        begin
            tri_row = 3'd0;
            first   = 0;
            for (i = 0; i < 6; i = i + 1) begin
                if (k >= first) tri_row = i[2:0];
                first = first + 6 - i;
            end
        end
    endfunction

    // ==================================================================
    // c: the row of the first entry whose exponent is E_max (a priority
    // over the 21 entries; the row of the last one with none, which cannot
    // happen: E_max is one of them)
    // ==================================================================
    reg  [2:0] c_next;
    integer k;
    always @(*) begin
        c_next = 3'd0;
        for (k = 20; k >= 0; k = k - 1)
            if (i_p_flat[k*32 + 23 +: 8] == i_e_max) c_next = tri_row(k);
    end

    // ==================================================================
    // A[c][c]'s bit length (a word multiplexer, then a leading-zero count)
    // ==================================================================
    wire [WA-1:0] diag [0:7];
    genvar gd;
    generate
        for (gd = 0; gd < 8; gd = gd + 1) begin : g_diag
            if (gd < 6) begin : g_w
                assign diag[gd] = i_diag_flat[gd*WA +: WA];
            end else begin : g_z
                assign diag[gd] = {WA{1'b0}};
            end
        end
    endgenerate
    wire [WA-1:0] a_cc = diag[o_c];
    wire [5:0]  lz;
    lzc #(.WIDTH(WA)) u_lz (.i_data(a_cc), .o_count(lz));
    wire        pos = !a_cc[WA-1] && (|a_cc);
    localparam [5:0] WA6 = WA[5:0];

    // ==================================================================
    // Register logic
    // ==================================================================
    reg take_d;
    always @(posedge i_clk) begin
        take_d <= i_take;
        if (i_take) o_c <= c_next;
        if (take_d) o_len <= pos ? (WA6 - lz) : 6'd0;
    end

endmodule

`default_nettype wire
