// core_rank_test_tb.v: exhaustive Icarus Verilog testbench of
// core_rank_test.v (the rank proof's shift K and verdict).
//
// Purpose: every input of the module, L(A_cc) and Lz from 0 to 48, q_r
// and s from 0 to 7 and the saturation flag both ways, against the
// bench's own reading of the documented conditions (docs/numerics.md,
// "The rank proof", step 4; harness/model/src/model/core_model/rank.rs),
// with delta and 2^(E - 1) in real arithmetic:
// - K = E + 2 Lz - 4 - 8 q_r, E = L(A_cc) - 1 - RANK_T;
// - proved = !bad && 6 + 8 q_r <= E + Lz && 7 delta <= 2^(E - 1), delta
//   = 1/2 + N 2^(s - RANK_SH).
// Prints "EMIN e0 .. e7" (the smallest E that meets the delta condition,
// per s, read from the device; the Rust side compares it with
// core_model::rank_e_min), then "PASS <checks> ..." or "FAIL ..."; it
// fails as well when a condition never decided a verdict either way.
`timescale 1ns / 1ps
`default_nettype none

module core_rank_test_tb;
    parameter integer N       = 6;    // beacons
    parameter integer RANK_T  = 33;   // tolerance
    parameter integer RANK_SH = 4;    // A_INT - G_INT + 1

    reg  [5:0]         diag_len = 6'd0;
    reg  [5:0]         len_z = 6'd0;
    reg  [2:0]         q_r = 3'd0;
    reg  [2:0]         shift = 3'd0;
    reg                bad = 1'b0;
    wire signed [11:0] k;
    wire               proved;

    core_rank_test #(.N(N), .RANK_T(RANK_T), .RANK_SH(RANK_SH)) dut (.i_diag_len(diag_len),
        .i_len_z(len_z), .i_q_r(q_r), .i_shift(shift), .i_bad(bad), .o_k(k), .o_proved(proved));

    integer dl, lz, q, s, b, e, want_k, checks, fails;
    integer by_c2, by_c3;            // verdicts that condition 2 / 3 alone decided
    integer emin [0:7];
    reg     c2, c3, want;
    real    delta;

    initial begin
        checks = 0; fails = 0; by_c2 = 0; by_c3 = 0;
        for (s = 0; s < 8; s = s + 1) emin[s] = 99;
        for (s = 0; s < 8; s = s + 1)
            for (q = 0; q < 8; q = q + 1)
                for (dl = 0; dl <= 48; dl = dl + 1)
                    for (lz = 0; lz <= 48; lz = lz + 1)
                        for (b = 0; b < 2; b = b + 1) begin
                            diag_len = dl; len_z = lz; q_r = q; shift = s; bad = b;
                            #1;
                            e      = dl - 1 - RANK_T;
                            want_k = e + 2 * lz - 4 - 8 * q;
                            delta  = 0.5 + N * (2.0 ** (s - RANK_SH));
                            c2     = (6 + 8 * q <= e + lz);
                            c3     = (7.0 * delta <= 2.0 ** (e - 1));
                            want   = !b && c2 && c3;
                            if (!b && c3 && !c2) by_c2 = by_c2 + 1;
                            if (!b && c2 && !c3) by_c3 = by_c3 + 1;
                            if (c3 && e < emin[s]) emin[s] = e;
                            checks = checks + 1;
                            if (k !== want_k[11:0] || proved !== want) begin
                                fails = fails + 1;
                                if (fails <= 5)
                                    $display("FAIL L(A_cc) %0d Lz %0d q_r %0d s %0d bad %0d: K %0d proved %b, expected %0d %b",
                                        dl, lz, q, s, b, k, proved, want_k, want);
                            end
                        end
        $display("EMIN %0d %0d %0d %0d %0d %0d %0d %0d", emin[0], emin[1], emin[2], emin[3],
            emin[4], emin[5], emin[6], emin[7]);
        if (by_c2 == 0 || by_c3 == 0) begin
            fails = fails + 1;
            $display("FAIL a condition never decided: condition 2 %0d, condition 3 %0d", by_c2, by_c3);
        end
        if (fails == 0)
            $display("PASS %0d checks (condition 2 decided %0d, condition 3 %0d)", checks, by_c2, by_c3);
        else
            $display("FAIL %0d of %0d checks", fails, checks);
        $finish;
    end
endmodule

`default_nettype wire
