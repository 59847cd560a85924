// fp32_mul.v: pipelined IEEE-754 binary32 multiplier.
//
// Purpose: o_result = i_a * i_b, rounded to nearest, ties to even, with the
// project's flush-to-zero rules (see fp32_add.v and docs/numerics.md):
// zero-exponent inputs read as signed zeros; a result below 2^-126 after
// rounding to 24 bits (unbounded exponent) becomes a signed zero and raises
// UF. NaN results are the canonical quiet NaN 32'h7FC0_0000.
//
// Flags (o_flags): [3] NV (sNaN operand, 0 * inf), [2] DZ (0),
//                  [1] OF (finite operands, result rounded to inf),
//                  [0] UF (nonzero result flushed to zero)
//
// Pipeline: LATENCY = 3, one vector per cycle. Each stage's registers load
// only behind a valid vector (clock enables; the DSP's CE pins).
//   S1 unpack and classify; registers the multiplier inputs (DSP A/B regs)
//   S2 24x24 significand product; registers the product (DSP P regs)
//   S3 normalize, round to nearest even, range checks, pack
`default_nettype none

module fp32_mul (
    input  wire        i_clk,     // clock
    input  wire        i_reset,   // synchronous, active-high; clears the valids
    input  wire        i_valid,   // operands valid this cycle
    input  wire [31:0] i_a,       // operand a
    input  wire [31:0] i_b,       // operand b
    output wire        o_valid,   // result valid
    output wire [31:0] o_result,  // rounded result
    output wire [3:0]  o_flags    // {NV, DZ, OF, UF}
);

    `include "fp32_defs.vh"

    localparam integer LATENCY = 3;            // cycles from i_valid to o_valid

    reg [LATENCY-1:0] vpipe;   // vpipe[k]: stage k + 1 holds a valid vector

    // ==================================================================
    // S1: unpack, classify, exponent sum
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
    wire       inv    = (a_inf && b_zero) || (b_inf && a_zero);

    reg        s1_sign, s1_nan, s1_nv, s1_inf, s1_zero;
    reg [9:0]  s1_exp;
    reg [23:0] s1_a_sig, s1_b_sig;

    always @(posedge i_clk) if (i_valid) begin
        s1_sign  <= i_a[31] ^ i_b[31];
        s1_nan   <= a_nan || b_nan || inv;
        s1_nv    <= a_snan || b_snan || inv;
        s1_inf   <= a_inf || b_inf;
        s1_zero  <= a_zero || b_zero;
        // biased exponent of the product of the two significands in [1,4)
        s1_exp   <= {2'b00, a_exp} + {2'b00, b_exp} - 10'd127;
        s1_a_sig <= {1'b1, i_a[22:0]};
        s1_b_sig <= {1'b1, i_b[22:0]};
    end

    // ==================================================================
    // S2: significand product (maps onto DSP48E1 slices)
    // ==================================================================
    reg        s2_sign, s2_nan, s2_nv, s2_inf, s2_zero;
    reg [9:0]  s2_exp;
    reg [47:0] s2_prod;

    always @(posedge i_clk) if (vpipe[0]) begin
        s2_prod <= s1_a_sig * s1_b_sig;
        s2_sign <= s1_sign;
        s2_nan  <= s1_nan;
        s2_nv   <= s1_nv;
        s2_inf  <= s1_inf;
        s2_zero <= s1_zero;
        s2_exp  <= s1_exp;
    end

    // ==================================================================
    // S3: normalize (product in [1,4)), round to nearest even, pack
    // ==================================================================
    wire        hi     = s2_prod[47];
    wire [23:0] n_sig  = hi ? s2_prod[47:24] : s2_prod[46:23];
    wire        n_grd  = hi ? s2_prod[23]    : s2_prod[22];
    wire        n_stk  = hi ? (|s2_prod[22:0]) : (|s2_prod[21:0]);
    wire [9:0]  n_exp  = hi ? (s2_exp + 10'd1) : s2_exp;
    wire [9:0]  n_exp1 = hi ? (s2_exp + 10'd2) : (s2_exp + 10'd1);  // n_exp + 1
    wire        rnd_up = n_grd & (n_stk | n_sig[0]);
    wire [24:0] r_sig  = {1'b0, n_sig} + {24'd0, rnd_up};
    wire        r_cy   = r_sig[24];         // rounding carried into a new bit
    wire [7:0]  r_exp  = r_cy ? n_exp1[7:0] : n_exp[7:0];  // packed when in range
    wire [22:0] r_frac = r_cy ? r_sig[23:1] : r_sig[22:0];
    // the range checks of both exponents, picked by the carry: one LUT
    // after the rounding's carry chain, not a compare (the full top's
    // timing estimate had this path at 5.02 ns)
    wire        tiny0  = n_exp[9] || (n_exp == 10'd0);
    wire        tiny1  = n_exp1[9] || (n_exp1 == 10'd0);
    wire        huge0  = !n_exp[9] && (n_exp >= 10'd255);
    wire        huge1  = !n_exp1[9] && (n_exp1 >= 10'd255);
    wire        r_tiny = r_cy ? tiny1 : tiny0;
    wire        r_huge = r_cy ? huge1 : huge0;

    reg  [31:0] s3_result;
    reg  [3:0]  s3_flags;

    always @(posedge i_clk) if (vpipe[1]) begin
        if (s2_nan) begin
            s3_result <= FP32_QNAN;
            s3_flags  <= {s2_nv, 3'b000};
        end else if (s2_inf) begin
            s3_result <= {s2_sign, 8'hFF, 23'd0};
            s3_flags  <= FLAGS_NONE;
        end else if (s2_zero) begin
            s3_result <= {s2_sign, 31'd0};
            s3_flags  <= FLAGS_NONE;
        end else if (r_huge) begin
            s3_result <= {s2_sign, 8'hFF, 23'd0};
            s3_flags  <= FLAGS_OF;
        end else if (r_tiny) begin
            s3_result <= {s2_sign, 31'd0};
            s3_flags  <= FLAGS_UF;
        end else begin
            s3_result <= {s2_sign, r_exp, r_frac};
            s3_flags  <= FLAGS_NONE;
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
    assign o_result = s3_result;
    assign o_flags  = s3_flags;

endmodule

`default_nettype wire
