// fp32_fma.v: pipelined IEEE-754 binary32 fused multiply-add.
//
// Purpose: o_result = (+-i_a * i_b) + (+-i_c), the exact value rounded once
// to nearest, ties to even, with the project's flush-to-zero rules (see
// fp32_add.v and docs/numerics.md): zero-exponent inputs read as signed
// zeros; a result below 2^-126 after rounding to 24 bits (unbounded
// exponent) becomes a signed zero and raises UF. NaN results are the
// canonical quiet NaN 32'h7FC0_0000. i_neg_p flips the product's sign and
// i_neg_c the addend's (exact, so a - b*c, b*c - a and -(b*c) - a are one
// operation each). The bit-true model is ivisnav_model::fp32::fma, checked
// against SoftFloat's f32_mulAdd.
//
// Flags (o_flags): [3] NV (sNaN operand, 0 * inf, inf - inf),
//                  [2] DZ (0), [1] OF (finite operands, result rounded to
//                  inf), [0] UF (nonzero result flushed to zero)
//
// Pipeline: LATENCY = 5 + OPT_NORM_REG, one vector per cycle. Each stage's
// registers load only behind a valid vector (clock enables; an idle unit
// holds its state, and o_result is meaningful only with o_valid).
//   S1 unpack, classify, special results, product exponent, addend
//      alignment distance; registers the multiplier inputs (DSP A/B regs)
//   S2 24x24 significand product (DSP P regs); in parallel the addend is
//      shifted into the 76-bit window, with a sticky bit
//   S3 add, or both subtractions and the non-negative one (one term's
//      sticky bit as a borrow)
//   S4 leading-zero count and normalizing shift (OPT_NORM_REG = 1: a
//      register between the two)
//   S5 round to nearest even, exponent range checks, pack
//
// The window: the 48-bit product P sits at bits [47:0] of a 76-bit field,
// and the addend's 24-bit significand C is placed with its top at bit 74
// and shifted right by r = 28 + e_p - e_c (e_p = e_a + e_b - 127). For
// r < 0 the addend is above the window: its last bit is at least 4 bits
// above P's top, so P only matters as a sticky bit and C is placed at
// [74:51] with the window exponent moved to match. For r > 51 the bits of
// C shifted below bit 0 are OR-ed into a sticky bit; then C < P / 2^23,
// so the result keeps at least 21 bits below its rounding point and the
// sticky bit only has to be below all of them. Massive cancellation needs
// |r - 28| <= 1, where no bit is shifted out.
// A zero product (after input flush) with a nonzero c takes the same path
// as a dominant addend without the sticky bit, so the sum is c exactly;
// the other special results are carried as a 4-bit code, not as words.
`default_nettype none

module fp32_fma #(
    parameter integer OPT_NORM_REG = 0  // 1: register between the leading-zero count and the shift
) (
    input  wire        i_clk,     // clock
    input  wire        i_reset,   // synchronous, active-high; clears the valids
    input  wire        i_valid,   // operands valid this cycle
    input  wire [31:0] i_a,       // multiplicand a
    input  wire [31:0] i_b,       // multiplicand b
    input  wire [31:0] i_c,       // addend c
    input  wire        i_neg_p,   // 1: the product is negated
    input  wire        i_neg_c,   // 1: the addend is negated
    output wire        o_valid,   // result valid
    output wire [31:0] o_result,  // rounded result
    output wire [3:0]  o_flags    // {NV, DZ, OF, UF}
);

    `include "fp32_defs.vh"

    localparam integer LATENCY = 5 + OPT_NORM_REG;  // cycles from i_valid to o_valid

    reg [LATENCY-1:0] vpipe;   // vpipe[k]: stage k + 1 holds a valid vector

    // ==================================================================
    // S1: unpack, classify, special results, exponents
    // ==================================================================
    wire [7:0]  a_exp  = i_a[30:23];
    wire [7:0]  b_exp  = i_b[30:23];
    wire [7:0]  c_exp  = i_c[30:23];
    wire        a_zero = fp32_is_zero(i_a);
    wire        b_zero = fp32_is_zero(i_b);
    wire        c_zero = fp32_is_zero(i_c);
    wire        a_inf  = fp32_is_inf(i_a);
    wire        b_inf  = fp32_is_inf(i_b);
    wire        c_inf  = fp32_is_inf(i_c);
    wire        a_nan  = fp32_is_nan(i_a);
    wire        b_nan  = fp32_is_nan(i_b);
    wire        c_nan  = fp32_is_nan(i_c);
    wire        any_snan = fp32_is_snan(i_a) || fp32_is_snan(i_b) || fp32_is_snan(i_c);
    wire        sp     = i_a[31] ^ i_b[31] ^ i_neg_p;   // product sign
    wire        sc     = i_c[31] ^ i_neg_c;             // addend sign
    wire        p_inf  = a_inf || b_inf;
    wire        inv_mul = (a_inf && b_zero) || (b_inf && a_zero);
    wire        inv_add = p_inf && c_inf && (sp != sc);
    wire        is_nan = a_nan || b_nan || c_nan || inv_mul;

    // a result that does not need the datapath, as a 4-bit code carried
    // down the pipeline: {kind, sign, NV}, kind 0 none, 1 NaN, 2 infinity,
    // 3 zero (a zero product and a zero c: the sum of two zeros). A zero
    // product with a nonzero c goes through the datapath, which returns c.
    localparam [1:0] K_NONE = 2'd0, K_NAN = 2'd1, K_INF = 2'd2, K_ZERO = 2'd3;
    wire        p_zero = a_zero || b_zero;
    reg  [3:0]  spec;
    always @(*) begin
        if (is_nan || inv_add)
            spec = {K_NAN, 1'b0, any_snan || inv_mul || inv_add};
        else if (p_inf)
            spec = {K_INF, sp, 1'b0};
        else if (c_inf)
            spec = {K_INF, sc, 1'b0};
        else if (p_zero && c_zero)
            spec = {K_ZERO, sp & sc, 1'b0};
        else
            spec = {K_NONE, 2'b00};
    end

    // alignment distance r = 28 + e_p - e_c, e_p = e_a + e_b - 127
    wire signed [10:0] r_dist = $signed({3'b000, a_exp}) + $signed({3'b000, b_exp})
                              - $signed({3'b000, c_exp}) - 11'sd99;
    // the addend above the window (the product then a sticky bit), or a zero
    // product (then nothing): C at the top of the window, unshifted
    wire               c_dom  = r_dist[10] && !c_zero && !p_zero;
    wire               c_top  = c_dom || p_zero;
    wire signed [10:0] e_win  = c_top ? ($signed({3'b000, c_exp}) - 11'sd28)
                                      : ($signed({3'b000, a_exp}) + $signed({3'b000, b_exp})
                                         - 11'sd127);
    // shift amount, clamped: 0 when the addend dominates, 76 shifts it all out
    wire [6:0]         r_amt  = (r_dist[10] || p_zero) ? 7'd0
                              : (r_dist > 11'sd76) ? 7'd76 : r_dist[6:0];

    reg         s1_sp, s1_sc, s1_c_dom, s1_p_zero;
    reg  [3:0]  s1_spec;
    reg  [10:0] s1_e_win;
    reg  [6:0]  s1_r_amt;
    reg  [23:0] s1_a_sig, s1_b_sig, s1_c_sig;

    always @(posedge i_clk) if (i_valid) begin
        s1_spec       <= spec;
        s1_p_zero     <= p_zero;
        s1_sp         <= sp;
        s1_sc         <= sc;
        s1_c_dom      <= c_dom;
        s1_e_win      <= e_win;
        s1_r_amt      <= r_amt;
        s1_a_sig      <= {1'b1, i_a[22:0]};
        s1_b_sig      <= {1'b1, i_b[22:0]};
        s1_c_sig      <= c_zero ? 24'd0 : {1'b1, i_c[22:0]};
    end

    // ==================================================================
    // S2: significand product (DSP48E1); addend into the window
    // ==================================================================
    // C at [74:51] shifted right by r; the r - 51 low bits of C (r > 51,
    // at most 25: all of them) fall below bit 0 and make the sticky bit
    wire [75:0]  c_al    = {1'b0, s1_c_sig, 51'd0} >> s1_r_amt;
    // r - 51 is in 1..25 there, so it is exact modulo 32: r[4:0] - 19
    wire [4:0]   c_lost  = (s1_r_amt > 7'd51) ? (s1_r_amt[4:0] - 5'd19) : 5'd0;
    wire [24:0]  c_lmask = ~(25'h1FF_FFFF << c_lost);
    wire         c_stk   = |({1'b0, s1_c_sig} & c_lmask);

    reg         s2_sp, s2_sc, s2_c_dom, s2_p_zero, s2_c_stk;
    reg  [3:0]  s2_spec;
    reg  [10:0] s2_e_win;
    reg  [47:0] s2_prod;
    reg  [75:0] s2_c_al;

    always @(posedge i_clk) if (vpipe[0]) begin
        s2_prod       <= s1_a_sig * s1_b_sig;
        s2_c_al       <= c_al;
        s2_c_stk      <= c_stk;
        s2_spec       <= s1_spec;
        s2_p_zero     <= s1_p_zero;
        s2_sp         <= s1_sp;
        s2_sc         <= s1_sc;
        s2_c_dom      <= s1_c_dom;
        s2_e_win      <= s1_e_win;
    end

    // ==================================================================
    // S3: add, or subtract in both orders and keep the non-negative one.
    //     A term reduced to a sticky bit lies strictly between 0 and one
    //     unit of bit 0, so subtracting it is subtracting 1 and keeping
    //     the sticky bit.
    // ==================================================================
    // widths: C < 2^75 and P < 2^48, so the sum fits 76 bits; C - P needs
    // a sign bit, and P - C is only kept when it is non-negative
    wire [75:0] p_al  = (s2_c_dom || s2_p_zero) ? 76'd0 : {28'd0, s2_prod};
    wire        p_stk = s2_c_dom;   // the product is nonzero then
    wire        eff_sub = s2_sp ^ s2_sc;
    wire [75:0] sum   = s2_c_al + p_al;
    wire [76:0] d_cp  = {1'b0, s2_c_al} - {1'b0, p_al} - {76'd0, p_stk};  // C - P
    wire [75:0] d_pc  = p_al - s2_c_al - {75'd0, s2_c_stk};               // P - C
    wire        cp_neg = d_cp[76];

    reg         s3_sign, s3_stk;
    reg  [3:0]  s3_spec;
    reg  [10:0] s3_e_win;
    reg  [75:0] s3_mag;

    always @(posedge i_clk) if (vpipe[1]) begin
        s3_mag        <= !eff_sub ? sum : cp_neg ? d_pc : d_cp[75:0];
        s3_sign       <= !eff_sub ? s2_sp : cp_neg ? s2_sp : s2_sc;
        s3_stk        <= s2_c_stk || p_stk;
        s3_spec       <= s2_spec;
        s3_e_win      <= s2_e_win;
    end

    // ==================================================================
    // S4: leading-zero count and normalizing shift
    // ==================================================================
    wire [6:0] lz_raw;
    lzc #(.WIDTH(76)) u_lzc (.i_data(s3_mag), .o_count(lz_raw));

    // the count and the magnitude the shift reads (registered when
    // OPT_NORM_REG, with everything else that S5 needs)
    wire [6:0]  n_lz;
    wire [75:0] n_mag;
    wire        n_sign, n_stk;
    wire [3:0]  n_spec;
    wire [10:0] n_e_win;

    generate
        if (OPT_NORM_REG != 0) begin : g_norm_reg
            reg         r_sign, r_stk;
            reg  [3:0]  r_spec;
            reg  [10:0] r_e_win;
            reg  [75:0] r_mag;
            reg  [6:0]  r_lz;
            always @(posedge i_clk) if (vpipe[2]) begin
                r_lz         <= lz_raw;
                r_mag        <= s3_mag;
                r_sign       <= s3_sign;
                r_stk        <= s3_stk;
                r_spec       <= s3_spec;
                r_e_win      <= s3_e_win;
            end
            assign n_lz = r_lz;
            assign n_mag = r_mag;
            assign n_sign = r_sign;
            assign n_stk = r_stk;
            assign n_spec = r_spec;
            assign n_e_win = r_e_win;
        end else begin : g_norm_direct
            assign n_lz = lz_raw;
            assign n_mag = s3_mag;
            assign n_sign = s3_sign;
            assign n_stk = s3_stk;
            assign n_spec = s3_spec;
            assign n_e_win = s3_e_win;
        end
    endgenerate

    // value = (mag / 2^46) 2^(e_win - 127); with its top bit at 75 - lz the
    // biased exponent of the result is e_win + 29 - lz
    wire [75:0] norm  = n_mag << n_lz;
    wire        zero4 = (n_mag == 76'd0);   // exact cancellation (no sticky then)

    reg         s4_sign, s4_zero;
    reg  [3:0]  s4_spec;
    reg  [23:0] s4_sig;
    reg         s4_guard, s4_stk;
    reg  [10:0] s4_exp;

    always @(posedge i_clk) if (vpipe[2 + OPT_NORM_REG]) begin
        s4_sig        <= norm[75:52];
        s4_guard      <= norm[51];
        s4_stk        <= (|norm[50:0]) || n_stk;
        s4_exp        <= n_e_win + 11'sd29 - $signed({4'b0000, n_lz});
        s4_zero       <= zero4;
        s4_sign       <= n_sign;
        s4_spec       <= n_spec;
    end

    // ==================================================================
    // S5: round to nearest even, range checks, pack
    // ==================================================================
    wire        rnd_up = s4_guard & (s4_stk | s4_sig[0]);
    wire [24:0] r_sig  = {1'b0, s4_sig} + {24'd0, rnd_up};
    wire [10:0] r_exp  = r_sig[24] ? (s4_exp + 11'd1) : s4_exp;
    wire [22:0] r_frac = r_sig[24] ? r_sig[23:1] : r_sig[22:0];
    // r_exp is two's complement: bit 10 set means negative
    wire        r_tiny = r_exp[10] || (r_exp == 11'd0);
    wire        r_huge = !r_exp[10] && (r_exp >= 11'd255);

    reg  [31:0] s5_result;
    reg  [3:0]  s5_flags;

    always @(posedge i_clk) if (vpipe[3 + OPT_NORM_REG]) begin
        if (s4_spec[3:2] == K_NAN) begin
            s5_result <= FP32_QNAN;
            s5_flags  <= {s4_spec[0], 3'b000};
        end else if (s4_spec[3:2] == K_INF) begin
            s5_result <= {s4_spec[1], 8'hFF, 23'd0};
            s5_flags  <= FLAGS_NONE;
        end else if (s4_spec[3:2] == K_ZERO) begin
            s5_result <= {s4_spec[1], 31'd0};
            s5_flags  <= FLAGS_NONE;
        end else if (s4_zero) begin
            s5_result <= 32'd0;          // exact cancellation: +0
            s5_flags  <= FLAGS_NONE;
        end else if (r_huge) begin
            s5_result <= {s4_sign, 8'hFF, 23'd0};
            s5_flags  <= FLAGS_OF;
        end else if (r_tiny) begin
            s5_result <= {s4_sign, 31'd0};
            s5_flags  <= FLAGS_UF;
        end else begin
            s5_result <= {s4_sign, r_exp[7:0], r_frac};
            s5_flags  <= FLAGS_NONE;
        end
    end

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
    assign o_result = s5_result;
    assign o_flags  = s5_flags;

endmodule

`default_nettype wire
