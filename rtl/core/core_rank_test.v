// core_rank_test.v: the rank proof's shift and verdict (after a failed
// certificate), from the test pass's small integers.
//
// Purpose: docs/numerics.md, "The rank proof", step 4;
// harness/model/src/model/core_model/rank.rs, `rank_deficient`. With E =
// L(A_cc) - 1 - RANK_T and Lz the bit length of the seed's max |z|:
// - o_k = K = E + 2 Lz - 4 - 8 q_r, DXS's sh + 48 for the test pass (its
//   lane c must not saturate negative at that shift: i_bad);
// - o_proved = !i_bad && 6 + 8 q_r <= E + Lz && E >= E_MIN(s), E_MIN(s)
//   the smallest E with 7 delta <= 2^(E - 1), delta = 1/2 + N 2^(s -
//   RANK_SH) (in integers: 7 (2^RANK_SH + 2 N 2^s) <= 2^(E + RANK_SH)).
// Combinational; every operand is at most 7 bits, the sums 12-bit signed.
`default_nettype none

module core_rank_test #(
    parameter integer N       = 6,   // beacons (delta's N)
    parameter integer RANK_T  = 33,  // the tolerance: lambda_min <= 2^-RANK_T A_cc (core_cert.vh)
    parameter integer RANK_SH = 4    // A_INT - G_INT + 1 (delta = 1/2 + N 2^(s - RANK_SH))
) (
    input  wire [5:0]         i_diag_len, // L(A_cc), 0 unless A_cc is positive
    input  wire [5:0]         i_len_z,    // Lz
    input  wire [2:0]         i_q_r,      // the test residual's block exponent
    input  wire [2:0]         i_shift,    // s, the run's A shift
    input  wire               i_bad,      // lane c saturated negative at K
    output wire signed [11:0] o_k,        // K (DXS's sh + 48)
    output wire               o_proved    // the image is proved numerically rank deficient
);

    // ==================================================================
    // E_MIN(s), a table of constants (elaboration only)
    // ==================================================================
    // (E <= 20: 2^(E + RANK_SH) stays within 32 bits; E_MIN is 9 at most
    // for N <= 16, s <= 6)
    function integer e_min(input integer s);
        integer e, need;
        begin
            need  = 7 * ((1 << RANK_SH) + ((2 * N) << s));
            e_min = 21;
            for (e = 20; e >= 0; e = e - 1)
                if ((1 << (e + RANK_SH)) >= need) e_min = e;
        end
    endfunction
    localparam integer EM0 = e_min(0), EM1 = e_min(1), EM2 = e_min(2), EM3 = e_min(3);
    localparam integer EM4 = e_min(4), EM5 = e_min(5), EM6 = e_min(6), EM7 = e_min(7);
    // (a continuous assignment, not a process: it holds from time 0 in
    // every simulator, whether or not s ever changes)
    wire signed [11:0] emin_s = (i_shift == 3'd0) ? EM0[11:0]
                              : (i_shift == 3'd1) ? EM1[11:0]
                              : (i_shift == 3'd2) ? EM2[11:0]
                              : (i_shift == 3'd3) ? EM3[11:0]
                              : (i_shift == 3'd4) ? EM4[11:0]
                              : (i_shift == 3'd5) ? EM5[11:0]
                              : (i_shift == 3'd6) ? EM6[11:0]
                              :                     EM7[11:0];

    // ==================================================================
    // K and the verdict
    // ==================================================================
    localparam integer RT1_I = RANK_T + 1;
    localparam [11:0]  RT1   = RT1_I[11:0];
    wire signed [11:0] e   = $signed({6'd0, i_diag_len}) - $signed(RT1);
    wire signed [11:0] lz  = $signed({6'd0, i_len_z});
    wire signed [11:0] q8  = $signed({6'd0, i_q_r, 3'b000});
    assign o_k      = e + (lz <<< 1) - 12'sd4 - q8;
    assign o_proved = !i_bad && (q8 + 12'sd6 <= e + lz) && (e >= emin_s);

endmodule

`default_nettype wire
