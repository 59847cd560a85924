// core_cert_check.v: the inverse's certificate, the rank test of a run
// whose pivot or variance tests flagged A (CERT; docs/numerics.md, "The
// certificate (CERT)").
//
// Purpose: from the six columns of r = 2^S I - A P_fx (matvec_mac's sums,
// one column c at a time, lane j holding r_jc), decides whether
// |I - A_img P~|_inf < 1: per row j (lane j, summed over the columns), m
// + sum_c e_jc < 2^(S - CERT_LSB),
// with e_jc = (h ^ sign(h)) + 1, h = r_jc >>> CERT_LSB (a bound of
// |r_jc| / 2^CERT_LSB from above), the margin m = CERT_K 2^(u - CERT_LSB
// + A_EXT), u = E_max - 126 + 8 q_P = 46 - ((172 - E_max) mod 8), and S =
// 8 q_P + A_FRAC + s (s the run's A shift: A's fraction is A_FRAC + s,
// A_FRAC counting the refinement's A_EXT bits), which must lie in
// [CERT_LSB, S_MAX]. CERT_K = CERT_KA + ceil(CERT_KG 2^s / 2^CERT_KG_SH)
// >= 36 delta 2^-A_EXT, delta the LSBs of A's error (its own rounding,
// and G's, which counts 2^s times more LSBs at a finer A).
// o_fail is the verdict: set when a row's sum is 1 or more, or S is
// out of range.
//
// Timing: i_col_done is matvec_mac's o_done cycle of column c (its sums
// are on i_r_flat from the next cycle until the next column's replace
// them, at least 10 cycles on). Lane j is read in cycle j + 1 after it
// (stage A: the bound's operand), added to row j's sum in cycle j + 2
// (stage B: six sums, one adder), and in the sixth column row j's sum is
// compared in cycle j + 3 (stage C), whose edge writes o_fail; o_done
// pulses in the cycle after row 5's, 9 cycles after the sixth column's
// i_col_done.
`default_nettype none

module core_cert_check #(
    parameter integer RW       = 104,  // width of the sums r_jc (signed)
    parameter integer A_FRAC   = 45,   // fraction bits of A at s = 0 (S = 8 q_P + A_FRAC + s)
    parameter integer A_EXT    = 4,    // the margin's unit: 2^A_EXT of CERT_LSB's
    parameter integer CERT_LSB = 40,   // granularity of the bounds e_jc
    parameter integer S_MAX    = 100,  // the largest S accepted (2^S and r fit RW bits)
    parameter integer CERT_KA  = 2,    // the margin's factor: A's own rounding, ceil(36 x 1/2 / 2^A_EXT)
    parameter integer CERT_KG  = 216,  // ... G's, 36 N, times 2^(s - CERT_KG_SH), rounded up
    parameter integer CERT_KG_SH = 4   // A_INT - G_INT + 1
) (
    input  wire               i_clk,       // clock
    input  wire               i_reset,     // synchronous, active high
    input  wire               i_clear,     // CERT starts: column count and verdict cleared
    input  wire               i_col_done,  // a column's sums are on i_r_flat from the next cycle
    input  wire [6*RW-1:0]    i_r_flat,    // r_jc at [j*RW +: RW]
    input  wire signed [9:0]  i_q_p,       // q_P (stable from before the first column)
    input  wire [2:0]         i_e_max_lo,  // E_max's low 3 bits (E_max of P's entries; likewise)
    input  wire               i_u_inc,     // P_fx holds the Newton step's P': the margin at u + 1 (likewise)
    input  wire [2:0]         i_shift,     // s, the run's A shift (likewise)
    output wire [6:0]         o_s,         // S, registered (valid when S is in range)
    output reg  [(RW+7)/8-1:0] o_s_hi,     // one-hot of S >> 3, registered: the base 2^S's byte ...
    output reg  [7:0]         o_s_lo,      // ... and one-hot of S & 7, its bit (matvec_mac's base)
    output reg                o_fail,      // the verdict: not certified
    output reg                o_done       // one-cycle pulse: the sixth column's verdict is in o_fail
);

    // ==================================================================
    // Parameter check (elaboration stops at a missing module): the bounds
    // and their sum fit the stages' widths
    // ==================================================================
    localparam integer HW = RW - CERT_LSB;          // width of h (signed)
    localparam integer AW = HW + 3;                 // six bounds and the margin
    // u - CERT_LSB + A_EXT = U_TOP - rem: max|P_fx| < 2^46 (q_P's choice),
    // so u <= 46 (one more for the Newton step's P': i_u_inc)
    localparam integer U_TOP = 46 - CERT_LSB + A_EXT;
    localparam integer MSW   = $clog2(U_TOP + 2);   // m_sh's width
    localparam integer K_TOP = CERT_KA + ((CERT_KG << 7) + (1 << CERT_KG_SH) - 1) / (1 << CERT_KG_SH);
    generate
        if (HW < 8 || S_MAX >= RW - 1 || K_TOP >= 4096 || U_TOP < 7 || U_TOP + 13 > AW
            || S_MAX - CERT_LSB >= AW || AW > 128 || AW + CERT_LSB > 128) begin : g_bad
            core_cert_check_needs_consistent_widths u_bad ();
        end
    endgenerate

    // ==================================================================
    // S and the margin, registered from q_P and E_max (stable long before
    // the first column's sums)
    // ==================================================================
    wire signed [12:0] q8     = {i_q_p, 3'b000};
    wire signed [12:0] s_full = q8 + $signed(A_FRAC[12:0]) + $signed({10'd0, i_shift});
    reg                s_ok_q;      // CERT_LSB <= S <= S_MAX
    reg  [AW-1:0]      margin_q;    // CERT_K 2^(u - CERT_LSB + A_EXT)
    // CERT_K at s: constants, one per s
    reg  [11:0]        cert_k;
    integer ks;
    /* verilator lint_off UNUSEDSIGNAL */
    integer kv;                     // the factor at s = ks (below 4096: the check above)
    /* verilator lint_on UNUSEDSIGNAL */
    always @(*) begin
        cert_k = 12'd0;
        for (ks = 0; ks < 8; ks = ks + 1) begin
            kv = CERT_KA + ((CERT_KG << ks) + (1 << CERT_KG_SH) - 1) / (1 << CERT_KG_SH);
            if (i_shift == ks[2:0]) cert_k = kv[11:0];
        end
    end
    wire [2:0]         rem   = 3'd4 - i_e_max_lo;    // (172 - E_max) mod 8
    // u - CERT_LSB + A_EXT, U_TOP - 7 .. U_TOP + 1, in as few bits as hold
    // it (4 at U_TOP = 10: the shifted margin's top bits are then constant
    // zeros, and synthesis drops their flip-flops)
    wire [MSW-1:0]     m_sh  = U_TOP[MSW-1:0] - {{(MSW-3){1'b0}}, rem}
                             + {{(MSW-1){1'b0}}, i_u_inc};
    reg  [6:0]         s_q;         // S (when in range)
    assign o_s = s_q;
    always @(posedge i_clk) begin
        s_q      <= s_full[6:0];
        o_s_hi   <= {{((RW+7)/8-1){1'b0}}, 1'b1} << s_full[6:3];
        o_s_lo   <= 8'd1 << s_full[2:0];
        s_ok_q   <= (s_full >= $signed(CERT_LSB[12:0])) && (s_full <= $signed(S_MAX[12:0]));
        margin_q <= {{(AW-12){1'b0}}, cert_k} << m_sh;
    end

    // ==================================================================
    // Stage A: lane j's operand h ^ sign(h) (the bound without its + 1)
    // ==================================================================
    reg  [2:0] lane;                // the lane read this cycle
    reg        rd;                  // reading lanes 0..5
    reg  [2:0] col;                 // columns whose sums came
    wire [RW-1:0] r_w [0:5];
    genvar gi;
    generate
        for (gi = 0; gi < 6; gi = gi + 1) begin : g_rw
            assign r_w[gi] = i_r_flat[gi*RW +: RW];
        end
    endgenerate
    wire [RW-1:0] r_sel = r_w[lane];
    wire [HW-1:0] h     = r_sel[RW-1:CERT_LSB];
    /* verilator lint_off UNUSEDSIGNAL */
    wire [CERT_LSB-1:0] r_low = r_sel[CERT_LSB-1:0];   // below the bounds' granularity
    /* verilator lint_on UNUSEDSIGNAL */

    reg  [HW-1:0] x_a;              // h ^ sign(h): h >= 0 gives h, h < 0 gives -h - 1
    reg  [2:0]    lane_a;           // its lane (row)
    reg           v_a;

    // ==================================================================
    // Stage B: row j's sum, m + sum_c (x_jc + 1), one row a cycle
    // ==================================================================
    // (six plain registers and a word multiplexer: an array here would be
    // inferred as LUT RAM, whose read-after-write emulation closes a loop
    // through the adder)
    reg  [6*AW-1:0] row_acc;        // the rows' sums so far, row j at [j*AW +: AW]
    reg  [AW-1:0] acc;              // the sum stage B formed last
    reg           v_b;              // acc holds a row's whole sum (the sixth column)
    reg           done_b;           // ... row 5's
    wire          first_col = (col == 3'd0);
    wire          last_col  = (col == 3'd5);
    wire [AW-1:0] row_w [0:7];
    generate
        for (gi = 0; gi < 8; gi = gi + 1) begin : g_row
            if (gi < 6) begin : g_v
                assign row_w[gi] = row_acc[gi*AW +: AW];
            end else begin : g_z
                assign row_w[gi] = {AW{1'b0}};
            end
        end
    endgenerate
    wire [AW-1:0] row_sum   = (first_col ? margin_q : row_w[lane_a]) + {3'b000, x_a}
                            + {{(AW-1){1'b0}}, 1'b1};

    // ==================================================================
    // Stage C: acc >= 2^(S - CERT_LSB): a bit at or above S - CERT_LSB
    // ==================================================================
    wire [AW-1:0] at_or_above;
    generate
        for (gi = 0; gi < AW; gi = gi + 1) begin : g_mask
            localparam integer BIT_I = gi + CERT_LSB; // the bit's weight, as an exponent like S
            localparam [6:0]   BIT_S = BIT_I[6:0];
            assign at_or_above[gi] = acc[gi] && (BIT_S >= s_q);
        end
    endgenerate
    wire over = |at_or_above;

    integer rj;
    always @(posedge i_clk) begin
        if (i_reset) begin
            rd     <= 1'b0;
            v_a    <= 1'b0;
            v_b    <= 1'b0;
            o_done <= 1'b0;
            o_fail <= 1'b0;
            col    <= 3'd0;
        end else begin
            o_done <= 1'b0;
            // stage A
            v_a     <= rd;
            lane_a  <= lane;
            x_a     <= h ^ {HW{h[HW-1]}};
            if (i_col_done) begin
                rd   <= 1'b1;
                lane <= 3'd0;
            end else if (rd) begin
                lane <= lane + 3'd1;
                if (lane == 3'd5) rd <= 1'b0;
            end
            // stage B
            v_b    <= v_a && last_col;
            done_b <= v_a && last_col && (lane_a == 3'd5);
            if (v_a) begin
                for (rj = 0; rj < 6; rj = rj + 1)
                    if (lane_a == rj[2:0]) row_acc[rj*AW +: AW] <= row_sum;
                acc <= row_sum;
            end
            if (v_a && lane_a == 3'd5)
                col <= col + 3'd1;
            // stage C
            if (v_b) begin
                if (over || !s_ok_q) o_fail <= 1'b1;
                o_done <= done_b;
            end
            if (i_clear) begin
                o_fail <= 1'b0;
                col    <= 3'd0;
            end
        end
    end

endmodule

`default_nettype wire
