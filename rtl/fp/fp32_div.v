// fp32_div.v: pipelined IEEE-754 binary32 divider (correctly rounded).
//
// Purpose: o_result = i_a / i_b, rounded to nearest, ties to even, by a
// restoring digit recurrence that produces 26 quotient bits plus an exact
// sticky bit (the final remainder is nonzero). Flush-to-zero rules as in
// fp32_add.v: zero-exponent inputs read as signed zeros; results below 2^-126
// after rounding to 24 bits become signed zeros and raise UF. NaN results are
// the canonical quiet NaN 32'h7FC0_0000.
//
// Flags (o_flags): [3] NV (sNaN operand, 0/0, inf/inf)
//                  [2] DZ (finite nonzero / zero, result is a signed inf)
//                  [1] OF (finite operands, result rounded to inf)
//                  [0] UF (nonzero result flushed to zero)
//
// Pipeline: LATENCY = 2 + ceil(26 / BITS_PER_STAGE), one vector per cycle.
// Each stage's registers load only behind a valid vector (clock enables).
//   S0      unpack, classify, exponent difference (and 3 x divisor, radix 4)
//   S1..SN  BITS_PER_STAGE quotient bits each, chained within the stage:
//           radix 2 (OPT_RADIX4 = 0): one compare-subtract of 25 bits per bit;
//           radix 4 (OPT_RADIX4 = 1): per 2 bits, three 26-bit compares of
//           2R against d, 2d and 3d side by side and a 4-way select, so a
//           digit is one carry chain deep, as a radix-2 bit is. Radix 4
//           gives the same quotient bits and remainders as radix 2 (digit
//           D = floor(2R / d) is the pair of bits two radix-2 steps
//           produce); the FORMAL section proves it for every input.
//   SR      normalize, round to nearest even, range checks, pack
// With the default BITS_PER_STAGE = 2 the latency is 15 cycles; the engine's
// reciprocal (fpe.v) runs radix 4 at 4 bits per stage, latency 9 (Yosys's
// logic-depth proxy: 20 levels, against 22 for radix 2 at 3 bits and 31 for
// radix 4 at 6; docs/architecture.md, "Binary32 units").
`default_nettype none

module fp32_div #(
    parameter integer BITS_PER_STAGE = 2, // quotient bits per pipeline stage (even with OPT_RADIX4)
    parameter integer OPT_RADIX4     = 0  // 1: two quotient bits per step (radix-4 digits)
) (
    input  wire        i_clk,     // clock
    input  wire        i_reset,   // synchronous, active-high; clears the valids
    input  wire        i_valid,   // operands valid this cycle
    input  wire [31:0] i_a,       // dividend
    input  wire [31:0] i_b,       // divisor
    output wire        o_valid,   // result valid
    output wire [31:0] o_result,  // rounded quotient
    output wire [3:0]  o_flags    // {NV, DZ, OF, UF}
);

    // ==================================================================
    // Declarations
    // ==================================================================
    `include "fp32_defs.vh"
    localparam integer QB      = 26;                               // quotient bits
    localparam integer NS      = (QB + BITS_PER_STAGE - 1) / BITS_PER_STAGE; // recurrence stages
    localparam integer LATENCY = NS + 2;                           // cycles i_valid -> o_valid
    localparam integer RW      = 25;                               // remainder width
    localparam integer SBW     = 16;                               // side-band bits per stage
    reg [LATENCY-1:0] vpipe;   // vpipe[k]: stage k (S0 = 0) holds a valid vector

    // ==================================================================
    // S0: unpack and classify
    // ==================================================================
    wire [7:0] a_exp  = i_a[30:23];
    wire [7:0] b_exp  = i_b[30:23];
    wire       a_zero = fp32_is_zero(i_a);
    wire       b_zero = fp32_is_zero(i_b);
    wire       a_inf  = fp32_is_inf(i_a);
    wire       b_inf  = fp32_is_inf(i_b);
    wire       a_nan  = fp32_is_nan(i_a);
    wire       b_nan  = fp32_is_nan(i_b);
    wire       a_snan = fp32_is_snan(i_a);
    wire       b_snan = fp32_is_snan(i_b);
    wire       inv    = (a_zero && b_zero) || (a_inf && b_inf);
    wire       nan    = a_nan || b_nan || inv;
    wire       dz     = !nan && !a_inf && !a_zero && b_zero;
    wire       inf    = !nan && (a_inf || b_zero);
    wire       zero   = !nan && !inf && (a_zero || b_inf);

    // side band carried down the recurrence:
    // {sign, nan, nv, dz, inf, zero, exp[9:0]}
    reg  [SBW-1:0] s0_side;
    reg  [RW-1:0]  s0_rem;
    reg  [23:0]    s0_div;
    wire [25:0]    s0_tri;   // 3 x divisor (radix 4 only; a constant 0 otherwise)

    always @(posedge i_clk) if (i_valid) begin
        s0_side <= {i_a[31] ^ i_b[31], nan, a_snan || b_snan || inv, dz, inf, zero,
                    {2'b00, a_exp} - {2'b00, b_exp} + 10'd127};
        s0_rem  <= {1'b0, 1'b1, i_a[22:0]};
        s0_div  <= {1'b1, i_b[22:0]};
    end

    generate
        if (OPT_RADIX4 != 0) begin : g_tri
            reg [25:0] tri_q;
            always @(posedge i_clk)
                if (i_valid)
                    tri_q <= {1'b0, 1'b1, i_b[22:0], 1'b0} + {2'b00, 1'b1, i_b[22:0]};
            assign s0_tri = tri_q;
        end else begin : g_no_tri
            assign s0_tri = 26'd0;
        end
    endgenerate

    // ==================================================================
    // S1..SN: restoring recurrence, BITS_PER_STAGE bits per stage.
    // Invariant before each step: rem < 2 * div, div in [2^23, 2^24). S0
    // establishes it and each step keeps it (the FORMAL section proves
    // both), so a radix-2 difference fits in RW bits, and for radix 4
    // T = 2 rem < 4 div fits in 26 bits and its digit floor(T / div) is 0..3.
    // ==================================================================

    // One radix-2 step: {rem', quotient bit}. The radix-2 stages and the
    // FORMAL section use it; a radix-4 unit (the engine's reciprocal, where
    // `ivisnav coverage` measures) does not, so it is out of that count.
    /* verilator coverage_off */
    function [RW:0] r2_step;
        input [RW-1:0] rem;  // partial remainder, < 2 dv
        input [23:0]   dv;   // divisor significand
        begin
            if (rem >= {1'b0, dv})
                r2_step = {rem - {1'b0, dv}, 1'b1};
            else
                r2_step = {rem, 1'b0};
            r2_step[RW:1] = {r2_step[RW-1:1], 1'b0};
        end
    endfunction
    /* verilator coverage_on */

    // One radix-4 digit, the same as two radix-2 steps: T - k dv is formed
    // for k = 1, 2, 3 side by side, D is the largest k that leaves no
    // borrow, and rem' = 2 (T - D dv). {rem', D}.
    function [RW+1:0] r4_step;
        input [RW-1:0] rem;  // partial remainder, < 2 dv
        input [23:0]   dv;   // divisor significand
        input [25:0]   dv3;  // 3 dv
        reg   [25:0]   t;
        // bit 26 is the borrow; a kept difference is below dv < 2^24, so
        // its bits 25:24 are zero and go unread
        /* verilator lint_off UNUSEDSIGNAL */
        reg   [26:0]   d1, d2, d3;
        /* verilator lint_on UNUSEDSIGNAL */
        begin
            t  = {rem, 1'b0};
            d1 = {1'b0, t} - {3'b000, dv};
            d2 = {1'b0, t} - {2'b00, dv, 1'b0};
            d3 = {1'b0, t} - {1'b0, dv3};
            if (!d3[26])      r4_step = {d3[23:0], 1'b0, 2'd3};
            else if (!d2[26]) r4_step = {d2[23:0], 1'b0, 2'd2};
            else if (!d1[26]) r4_step = {d1[23:0], 1'b0, 2'd1};
            else              r4_step = {t[23:0], 1'b0, 2'd0};
        end
    endfunction

    wire [RW*(NS+1)-1:0]  rem_w;
    wire [QB*(NS+1)-1:0]  quo_w;
    wire [24*(NS+1)-1:0]  div_w;
    // 3 x divisor per stage: read only by radix-4 stages (all zero at radix 2)
    /* verilator lint_off UNUSEDSIGNAL */
    wire [26*(NS+1)-1:0]  tri_w;
    /* verilator lint_on UNUSEDSIGNAL */
    wire [SBW*(NS+1)-1:0] side_w;

    assign rem_w[RW-1:0]   = s0_rem;
    assign quo_w[QB-1:0]   = {QB{1'b0}};
    assign div_w[23:0]     = s0_div;
    assign tri_w[25:0]     = s0_tri;
    assign side_w[SBW-1:0] = s0_side;

    genvar s;
    generate
        if (OPT_RADIX4 != 0 && BITS_PER_STAGE % 2 != 0) begin : g_bad_param
            // a radix-4 stage consumes whole 2-bit digits: stop elaboration
            BITS_PER_STAGE_must_be_even_with_OPT_RADIX4 u_stop ();
        end
        for (s = 0; s < NS; s = s + 1) begin : g_stage
            localparam integer ITER = (QB - s * BITS_PER_STAGE < BITS_PER_STAGE)
                                      ? (QB - s * BITS_PER_STAGE) : BITS_PER_STAGE;
            wire [RW-1:0] rem_in = rem_w[s*RW +: RW];
            wire [QB-1:0] quo_in = quo_w[s*QB +: QB];
            wire [23:0]   div_in = div_w[s*24 +: 24];

            reg  [RW-1:0] rem_q;
            reg  [QB-1:0] quo_q;
            reg  [23:0]   div_q;
            reg  [SBW-1:0] side_q;

            // The stage's digits are formed in the process that registers
            // them (blocking temporaries, read only in it): the same logic
            // in front of the same registers, and a simulator forms it
            // only in the cycles that load them.
            /* verilator lint_off BLKSEQ */
            if (OPT_RADIX4 != 0) begin : g_r4
                wire    [25:0]   tri_in = tri_w[s*26 +: 26];
                reg     [RW+1:0] st;
                reg     [RW-1:0] rem_c;
                reg     [QB-1:0] quo_c;
                integer          k;
                always @(posedge i_clk) if (vpipe[s]) begin
                    rem_c = rem_in;
                    quo_c = quo_in;
                    for (k = 0; k < ITER / 2; k = k + 1) begin
                        st    = r4_step(rem_c, div_in, tri_in);
                        rem_c = st[RW+1:2];
                        quo_c = {quo_c[QB-3:0], st[1:0]};
                    end
                    rem_q <= rem_c;
                    quo_q <= quo_c;
                end

                reg [25:0] tri_q;
                always @(posedge i_clk) if (vpipe[s]) tri_q <= tri_in;
                assign tri_w[(s+1)*26 +: 26] = tri_q;
            end else begin : g_r2
                reg     [RW:0]   st;
                reg     [RW-1:0] rem_c;
                reg     [QB-1:0] quo_c;
                integer          k;
                always @(posedge i_clk) if (vpipe[s]) begin
                    rem_c = rem_in;
                    quo_c = quo_in;
                    for (k = 0; k < ITER; k = k + 1) begin
                        st    = r2_step(rem_c, div_in);
                        rem_c = st[RW:1];
                        quo_c = {quo_c[QB-2:0], st[0]};
                    end
                    rem_q <= rem_c;
                    quo_q <= quo_c;
                end
                assign tri_w[(s+1)*26 +: 26] = 26'd0;  // no 3 x divisor at radix 2
            end
            /* verilator lint_on BLKSEQ */

            always @(posedge i_clk) if (vpipe[s]) begin
                div_q  <= div_in;
                side_q <= side_w[s*SBW +: SBW];
            end

            assign rem_w[(s+1)*RW +: RW]    = rem_q;
            assign quo_w[(s+1)*QB +: QB]    = quo_q;
            assign div_w[(s+1)*24 +: 24]    = div_q;
            assign side_w[(s+1)*SBW +: SBW] = side_q;
        end
    endgenerate

    // ==================================================================
    // SR: normalize (quotient in (1/2, 2)), round to nearest even, pack
    // ==================================================================
    wire [RW-1:0]  f_rem  = rem_w[NS*RW +: RW];
    wire [QB-1:0]  f_quo  = quo_w[NS*QB +: QB];
    wire [SBW-1:0] f_side = side_w[NS*SBW +: SBW];
    /* verilator lint_off UNUSEDSIGNAL */
    wire [23:0]    f_div  = div_w[NS*24 +: 24];  // last divisor copy: not needed
    /* verilator lint_on UNUSEDSIGNAL */

    wire       f_sign = f_side[15];
    wire       f_nan  = f_side[14];
    wire       f_nv   = f_side[13];
    wire       f_dz   = f_side[12];
    wire       f_inf  = f_side[11];
    wire       f_zero = f_side[10];
    wire [9:0] f_exp  = f_side[9:0];

    wire        hi     = f_quo[25];
    wire [23:0] n_sig  = hi ? f_quo[25:2] : f_quo[24:1];
    wire        n_grd  = hi ? f_quo[1]    : f_quo[0];
    wire        n_stk  = (hi & f_quo[0]) | (f_rem != {RW{1'b0}});
    wire [9:0]  n_exp  = hi ? f_exp : (f_exp - 10'd1);
    wire        rnd_up = n_grd & (n_stk | n_sig[0]);
    // the rounding's carry out, r_cy = (n_sig + rnd_up)[24], without the
    // increment's carry chain; the exponent's range tests for both values
    // of r_cy are formed beside it, so that only a select follows r_cy on
    // the result multiplexer's path (as fp32_mul does)
    wire        r_cy   = rnd_up & (&n_sig);
    wire [23:0] r_sig  = n_sig + {23'd0, rnd_up};       // mod 2^24: 0 when r_cy
    wire [9:0]  n_exp1 = n_exp + 10'd1;
    wire [7:0]  r_exp  = r_cy ? n_exp1[7:0] : n_exp[7:0];   // packed when in range
    wire [22:0] r_frac = r_cy ? r_sig[23:1] : r_sig[22:0];
    wire        tiny0  = n_exp[9] || (n_exp == 10'd0);
    wire        tiny1  = n_exp1[9] || (n_exp1 == 10'd0);
    wire        huge0  = !n_exp[9] && (n_exp >= 10'd255);
    wire        huge1  = !n_exp1[9] && (n_exp1 >= 10'd255);
    wire        r_tiny = r_cy ? tiny1 : tiny0;
    wire        r_huge = r_cy ? huge1 : huge0;

    reg  [31:0] sr_result;
    reg  [3:0]  sr_flags;

    always @(posedge i_clk) if (vpipe[NS]) begin
        if (f_nan) begin
            sr_result <= FP32_QNAN;
            sr_flags  <= {f_nv, 3'b000};
        end else if (f_inf) begin
            sr_result <= {f_sign, 8'hFF, 23'd0};
            sr_flags  <= {1'b0, f_dz, 2'b00};
        end else if (f_zero) begin
            sr_result <= {f_sign, 31'd0};
            sr_flags  <= FLAGS_NONE;
        end else if (r_huge) begin
            sr_result <= {f_sign, 8'hFF, 23'd0};
            sr_flags  <= FLAGS_OF;
        end else if (r_tiny) begin
            sr_result <= {f_sign, 31'd0};
            sr_flags  <= FLAGS_UF;
        end else begin
            sr_result <= {f_sign, r_exp, r_frac};
            sr_flags  <= FLAGS_NONE;
        end
    end

`ifdef FORMAL
    // ==================================================================
    // Formal properties: radix 4 is radix 2, two steps at a time
    // ==================================================================
    // The recurrence applies one step function per bit (radix 2) or per
    // digit (radix 4) to the registered stage inputs, and the registers
    // between stages only copy. So it suffices to prove, for every
    // remainder and divisor (the operand ports serve as free values; this
    // section reads them only as such):
    //  (1) S0 establishes the invariant rem < 2 div, div[23] = 1, and its
    //      3 div fits in 26 bits;
    //  (2) a radix-2 step keeps the invariant;
    //  (3) under the invariant, one radix-4 digit equals two radix-2
    //      steps: the same remainder and the same two quotient bits.
    // By induction over the bits, every configuration then carries the
    // radix-2 quotient bits and remainder into SR, which is the same code
    // for all of them.
    wire [RW-1:0] fv_rem = i_a[RW-1:0];             // any remainder
    wire [23:0]   fv_dv  = {1'b1, i_b[22:0]};       // any divisor significand
    wire [25:0]   fv_dv3 = {1'b0, fv_dv, 1'b0} + {2'b00, fv_dv};
    wire          fv_ok  = ({1'b0, fv_rem} < {1'b0, fv_dv, 1'b0});
    wire [RW:0]   fv_s1  = r2_step(fv_rem, fv_dv);
    wire [RW:0]   fv_s2  = r2_step(fv_s1[RW:1], fv_dv);
    wire [RW+1:0] fv_r4  = r4_step(fv_rem, fv_dv, fv_dv3);

    always @(*) begin
        // (1)
        assert ({1'b0, 1'b1, i_a[22:0]} < {1'b1, i_b[22:0], 1'b0});
        assert ({1'b0, fv_dv, 1'b0} + {2'b00, fv_dv} < 27'd1 << 26);
        if (fv_ok) begin
            // (2)
            assert ({1'b0, fv_s1[RW:1]} < {1'b0, fv_dv, 1'b0});
            // (3)
            assert (fv_r4[RW+1:2] == fv_s2[RW:1]);
            assert (fv_r4[1:0] == {fv_s1[0], fv_s2[0]});
        end
    end
`endif

    // ==================================================================
    // Valid pipeline (the only reset state)
    // ==================================================================
    always @(posedge i_clk) begin
        if (i_reset)
            vpipe <= {LATENCY{1'b0}};
        else
            vpipe <= {vpipe[LATENCY-2:0], i_valid};
    end

    assign o_valid  = vpipe[LATENCY-1];
    assign o_result = sr_result;
    assign o_flags  = sr_flags;

endmodule

`default_nettype wire
