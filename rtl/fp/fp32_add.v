// fp32_add.v: pipelined IEEE-754 binary32 adder/subtractor.
//
// Purpose: o_result = i_a + (i_sub ? -i_b : i_b), rounded to nearest, ties to
// even, with the project's flush-to-zero (FTZ) rules:
//   * input FTZ:  an operand with a zero exponent field (zero or subnormal) is
//                 read as a zero of the same sign;
//   * output FTZ: a result whose magnitude, rounded to 24 bits with an
//                 unbounded exponent, is below 2^-126 is returned as a zero of
//                 the result's sign, and raises UF.
// NaN results are the canonical quiet NaN 32'h7FC0_0000.
//
// Flags (o_flags): [3] NV invalid (sNaN operand, inf - inf)
//                  [2] DZ divide by zero (always 0 here)
//                  [1] OF overflow (finite operands, result rounded to inf)
//                  [0] UF underflow (nonzero result flushed to zero)
//
// Pipeline: LATENCY = 4. A vector sampled at clock edge k (i_valid high
// before it) can be sampled at the outputs, with o_valid, at edge k+4
// (o_valid is high after edge k+3). One vector per cycle.
//   S1 unpack, classify, order by magnitude, exponent difference
//   S2 align the smaller significand (with sticky), add or subtract
//   S3 leading-zero count and normalize
//   S4 round to nearest even, exponent range checks, pack
`default_nettype none

module fp32_add (
    input  wire        i_clk,     // clock
    input  wire        i_reset,   // synchronous, active-high; clears the valids
    input  wire        i_valid,   // operands valid this cycle
    input  wire [31:0] i_a,       // operand a
    input  wire [31:0] i_b,       // operand b
    input  wire        i_sub,     // 1: a - b, 0: a + b
    output wire        o_valid,   // result valid
    output wire [31:0] o_result,  // rounded result
    output wire [3:0]  o_flags    // {NV, DZ, OF, UF}
);

    `include "fp32_defs.vh"

    localparam integer LATENCY = 4;            // cycles from i_valid to o_valid

    // ==================================================================
    // S1: unpack, classify, order by magnitude
    // ==================================================================
    wire        a_sign = i_a[31];
    wire        b_sign = i_b[31] ^ i_sub;
    wire [7:0]  a_exp  = i_a[30:23];
    wire [7:0]  b_exp  = i_b[30:23];
    wire        a_zero = fp32_is_zero(i_a);
    wire        b_zero = fp32_is_zero(i_b);
    wire        a_inf  = fp32_is_inf(i_a);
    wire        b_inf  = fp32_is_inf(i_b);
    wire        a_nan  = fp32_is_nan(i_a);
    wire        b_nan  = fp32_is_nan(i_b);
    wire        a_snan = fp32_is_snan(i_a);
    wire        b_snan = fp32_is_snan(i_b);
    // magnitudes with FTZ applied: subnormals compare as zero
    wire [30:0] a_mag  = a_zero ? 31'd0 : i_a[30:0];
    wire [30:0] b_mag  = b_zero ? 31'd0 : i_b[30:0];
    wire        swap   = (b_mag > a_mag);

    wire [7:0]  big_exp   = swap ? b_exp : a_exp;
    wire [7:0]  small_exp = swap ? a_exp : b_exp;
    wire [23:0] a_sig     = a_zero ? 24'd0 : {1'b1, i_a[22:0]};
    wire [23:0] b_sig     = b_zero ? 24'd0 : {1'b1, i_b[22:0]};
    wire        eff_sub   = a_sign ^ b_sign;
    wire        inv_inf   = a_inf && b_inf && eff_sub;

    reg         s1_sign, s1_eff_sub, s1_nan, s1_inf, s1_inf_sign, s1_nv;
    reg  [7:0]  s1_exp;
    reg  [7:0]  s1_diff;
    reg  [23:0] s1_big_sig, s1_small_sig;

    always @(posedge i_clk) begin
        s1_sign      <= swap ? b_sign : a_sign;
        s1_eff_sub   <= eff_sub;
        s1_exp       <= big_exp;
        s1_diff      <= big_exp - small_exp;
        s1_big_sig   <= swap ? b_sig : a_sig;
        s1_small_sig <= swap ? a_sig : b_sig;
        s1_nan       <= a_nan || b_nan || inv_inf;
        s1_nv        <= a_snan || b_snan || inv_inf;
        s1_inf       <= a_inf || b_inf;
        s1_inf_sign  <= a_inf ? a_sign : b_sign;
    end

    // ==================================================================
    // S2: align (sticky collects every bit shifted past the round bit),
    //     then add or subtract. Layout of the 28-bit sum:
    //     [27] carry, [26:3] significand, [2] guard, [1] round, [0] sticky
    // ==================================================================
    wire [4:0]  shamt   = (s1_diff > 8'd27) ? 5'd27 : s1_diff[4:0];
    wire [52:0] wide    = {s1_small_sig, 29'd0} >> shamt;
    wire [26:0] aligned = {wide[52:27], |wide[26:0]};
    wire [27:0] big_ext = {1'b0, s1_big_sig, 3'b000};
    wire [27:0] sum     = s1_eff_sub ? (big_ext - {1'b0, aligned})
                                     : (big_ext + {1'b0, aligned});

    reg         s2_sign, s2_eff_sub, s2_nan, s2_inf, s2_inf_sign, s2_nv;
    reg  [7:0]  s2_exp;
    reg  [27:0] s2_sum;

    always @(posedge i_clk) begin
        s2_sign     <= s1_sign;
        s2_eff_sub  <= s1_eff_sub;
        s2_exp      <= s1_exp;
        s2_sum      <= sum;
        s2_nan      <= s1_nan;
        s2_nv       <= s1_nv;
        s2_inf      <= s1_inf;
        s2_inf_sign <= s1_inf_sign;
    end

    // ==================================================================
    // S3: normalize. A carry shifts right by one (keeping sticky); otherwise
    //     shift left by the leading-zero count. Left shifts of more than one
    //     only happen when the exponents differed by at most one, in which
    //     case the sum is exact and the low bits are zero.
    // ==================================================================
    wire [4:0]  lz;
    lzc #(.WIDTH(27)) u_lzc (.i_data(s2_sum[26:0]), .o_count(lz));

    wire [26:0] norm_l  = s2_sum[26:0] << lz;
    wire        is_zero = (s2_sum == 28'd0);
    wire [23:0] n_sig   = s2_sum[27] ? s2_sum[27:4] : norm_l[26:3];
    wire        n_guard = s2_sum[27] ? s2_sum[3]    : norm_l[2];
    wire        n_stk   = s2_sum[27] ? (|s2_sum[2:0]) : (|norm_l[1:0]);
    wire [9:0]  n_exp   = s2_sum[27] ? ({2'b00, s2_exp} + 10'd1)
                                     : ({2'b00, s2_exp} - {5'd0, lz});

    reg         s3_sign, s3_nan, s3_inf, s3_nv, s3_zero;
    reg  [23:0] s3_sig;
    reg         s3_guard, s3_stk;
    reg  [9:0]  s3_exp;

    always @(posedge i_clk) begin
        // an exact zero is +0 unless both operands were zeros of one sign
        s3_sign  <= s2_inf ? s2_inf_sign : (is_zero ? (s2_sign & ~s2_eff_sub) : s2_sign);
        s3_nan   <= s2_nan;
        s3_nv    <= s2_nv;
        s3_inf   <= s2_inf;
        s3_zero  <= is_zero;
        s3_sig   <= n_sig;
        s3_guard <= n_guard;
        s3_stk   <= n_stk;
        s3_exp   <= n_exp;
    end

    // ==================================================================
    // S4: round to nearest even, range checks, pack
    // ==================================================================
    wire        rnd_up = s3_guard & (s3_stk | s3_sig[0]);
    wire [24:0] r_sig  = {1'b0, s3_sig} + {24'd0, rnd_up};
    wire [9:0]  r_exp  = r_sig[24] ? (s3_exp + 10'd1) : s3_exp;
    wire [22:0] r_frac = r_sig[24] ? r_sig[23:1] : r_sig[22:0];
    // r_exp is two's complement: bit 9 set means negative
    wire        r_tiny = r_exp[9] || (r_exp == 10'd0);
    wire        r_huge = !r_exp[9] && (r_exp >= 10'd255);

    reg  [31:0] s4_result;
    reg  [3:0]  s4_flags;

    always @(posedge i_clk) begin
        if (s3_nan) begin
            s4_result <= FP32_QNAN;
            s4_flags  <= {s3_nv, 3'b000};
        end else if (s3_inf) begin
            s4_result <= {s3_sign, 8'hFF, 23'd0};
            s4_flags  <= FLAGS_NONE;
        end else if (s3_zero) begin
            s4_result <= {s3_sign, 31'd0};
            s4_flags  <= FLAGS_NONE;
        end else if (r_huge) begin
            s4_result <= {s3_sign, 8'hFF, 23'd0};
            s4_flags  <= FLAGS_OF;
        end else if (r_tiny) begin
            s4_result <= {s3_sign, 31'd0};
            s4_flags  <= FLAGS_UF;
        end else begin
            s4_result <= {s3_sign, r_exp[7:0], r_frac};
            s4_flags  <= FLAGS_NONE;
        end
    end

    // ==================================================================
    // Valid pipeline (the only reset state)
    // ==================================================================
    reg [LATENCY-1:0] vpipe;
    always @(posedge i_clk) begin
        if (i_reset)
            vpipe <= {LATENCY{1'b0}};
        else
            vpipe <= {vpipe[LATENCY-2:0], i_valid};
    end

    assign o_valid  = vpipe[LATENCY-1];
    assign o_result = s4_result;
    assign o_flags  = s4_flags;

endmodule

`default_nettype wire
