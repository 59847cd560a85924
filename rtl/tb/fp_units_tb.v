// fp_units_tb.v: Verilator test top for the binary32 units.
//
// Purpose: drives one operand stream into every floating-point unit at once,
// so the harness can check a vector per cycle per unit against SoftFloat and
// exact integer arithmetic. The conversions are instantiated at several
// parameter sets (fix2fp: X0..X3, fp2fix: F0..F3); their fixed-point operand
// is the low bits of i_fix. The divider is instantiated four times: radix 2
// at its default BITS_PER_STAGE = 2 (div) and at 3 (div3), and radix 4
// (OPT_RADIX4) at 4 (div4, the engine's reciprocal) and at 6 (div6). The
// fused multiply-add takes the addend c, negates it with sub and its
// product with negp, at latency 5 (fma) and 6 (fma6, OPT_NORM_REG).
//   X0 fix2fp  W=32 F=16    F0 fp2fix W=32 F=16
//   X1 fix2fp  W=64 F=40    F1 fp2fix W=64 F=40
//   X2 fix2fp  W=20 F=0     F2 fp2fix W=16 F=0
//   X3 fix2fp  W=32 F=150   F3 fp2fix W=32 F=40
`default_nettype none

module fp_units_tb (
    input  wire        clk,          // clock
    input  wire        rst,          // synchronous reset
    input  wire        in_valid,     // operands valid
    input  wire [31:0] a,            // binary32 operand a
    input  wire [31:0] b,            // binary32 operand b
    input  wire        sub,          // adder: 1 = a - b; fused multiply-add: negate c
    input  wire [31:0] c,            // fused multiply-add: addend
    input  wire        negp,         // fused multiply-add: negate a * b
    input  wire [63:0] fix,          // fixed-point operand (low bits used)
    output wire        add_valid,
    output wire [31:0] add_result,
    output wire [3:0]  add_flags,
    output wire        mul_valid,
    output wire [31:0] mul_result,
    output wire [3:0]  mul_flags,
    output wire        div_valid,
    output wire [31:0] div_result,
    output wire [3:0]  div_flags,
    output wire        div3_valid,
    output wire [31:0] div3_result,
    output wire [3:0]  div3_flags,
    output wire        div4_valid,
    output wire [31:0] div4_result,
    output wire [3:0]  div4_flags,
    output wire        div6_valid,
    output wire [31:0] div6_result,
    output wire [3:0]  div6_flags,
    output wire        fma_valid,
    output wire [31:0] fma_result,
    output wire [3:0]  fma_flags,
    output wire        fma6_valid,
    output wire [31:0] fma6_result,
    output wire [3:0]  fma6_flags,
    output wire        x0_valid,
    output wire [31:0] x0_result,
    output wire [3:0]  x0_flags,
    output wire        x1_valid,
    output wire [31:0] x1_result,
    output wire [3:0]  x1_flags,
    output wire        x2_valid,
    output wire [31:0] x2_result,
    output wire [3:0]  x2_flags,
    output wire        x3_valid,
    output wire [31:0] x3_result,
    output wire [3:0]  x3_flags,
    output wire        f0_valid,
    output wire [31:0] f0_result,
    output wire [3:0]  f0_flags,
    output wire        f1_valid,
    output wire [63:0] f1_result,
    output wire [3:0]  f1_flags,
    output wire        f2_valid,
    output wire [15:0] f2_result,
    output wire [3:0]  f2_flags,
    output wire        f3_valid,
    output wire [31:0] f3_result,
    output wire [3:0]  f3_flags
);

    // ------------------------------------------------------------------
    // Arithmetic units
    // ------------------------------------------------------------------
    fp32_add u_add (.i_clk(clk), .i_reset(rst), .i_valid(in_valid), .i_a(a), .i_b(b),
                    .i_sub(sub), .o_valid(add_valid), .o_result(add_result), .o_flags(add_flags));
    fp32_mul u_mul (.i_clk(clk), .i_reset(rst), .i_valid(in_valid), .i_a(a), .i_b(b),
                    .o_valid(mul_valid), .o_result(mul_result), .o_flags(mul_flags));
    fp32_div u_div (.i_clk(clk), .i_reset(rst), .i_valid(in_valid), .i_a(a), .i_b(b),
                    .o_valid(div_valid), .o_result(div_result), .o_flags(div_flags));
    fp32_div #(.BITS_PER_STAGE(3)) u_div3 (.i_clk(clk), .i_reset(rst), .i_valid(in_valid),
                    .i_a(a), .i_b(b), .o_valid(div3_valid), .o_result(div3_result),
                    .o_flags(div3_flags));
    fp32_div #(.BITS_PER_STAGE(4), .OPT_RADIX4(1)) u_div4 (.i_clk(clk), .i_reset(rst),
                    .i_valid(in_valid), .i_a(a), .i_b(b), .o_valid(div4_valid),
                    .o_result(div4_result), .o_flags(div4_flags));
    fp32_div #(.BITS_PER_STAGE(6), .OPT_RADIX4(1)) u_div6 (.i_clk(clk), .i_reset(rst),
                    .i_valid(in_valid), .i_a(a), .i_b(b), .o_valid(div6_valid),
                    .o_result(div6_result), .o_flags(div6_flags));
    fp32_fma u_fma (.i_clk(clk), .i_reset(rst), .i_valid(in_valid), .i_a(a), .i_b(b),
                    .i_c(c), .i_neg_p(negp), .i_neg_c(sub), .o_valid(fma_valid),
                    .o_result(fma_result), .o_flags(fma_flags));
    fp32_fma #(.OPT_NORM_REG(1)) u_fma6 (.i_clk(clk), .i_reset(rst), .i_valid(in_valid),
                    .i_a(a), .i_b(b), .i_c(c), .i_neg_p(negp), .i_neg_c(sub),
                    .o_valid(fma6_valid), .o_result(fma6_result), .o_flags(fma6_flags));

    // ------------------------------------------------------------------
    // Fixed -> float at four parameter sets (the converters' tags are the
    // core's bookkeeping, checked by the core's regressions: unused here)
    // ------------------------------------------------------------------
    /* verilator lint_off PINCONNECTEMPTY */
    fix2fp #(.WIDTH(32), .FRAC(16)) u_x0 (.i_clk(clk), .i_reset(rst), .i_valid(in_valid),
        .i_fix(fix[31:0]), .i_tag(1'b0), .o_tag(), .o_valid(x0_valid), .o_result(x0_result), .o_flags(x0_flags));
    fix2fp #(.WIDTH(64), .FRAC(40)) u_x1 (.i_clk(clk), .i_reset(rst), .i_valid(in_valid),
        .i_fix(fix[63:0]), .i_tag(1'b0), .o_tag(), .o_valid(x1_valid), .o_result(x1_result), .o_flags(x1_flags));
    fix2fp #(.WIDTH(20), .FRAC(0)) u_x2 (.i_clk(clk), .i_reset(rst), .i_valid(in_valid),
        .i_fix(fix[19:0]), .i_tag(1'b0), .o_tag(), .o_valid(x2_valid), .o_result(x2_result), .o_flags(x2_flags));
    fix2fp #(.WIDTH(32), .FRAC(150)) u_x3 (.i_clk(clk), .i_reset(rst), .i_valid(in_valid),
        .i_fix(fix[31:0]), .i_tag(1'b0), .o_tag(), .o_valid(x3_valid), .o_result(x3_result), .o_flags(x3_flags));

    // ------------------------------------------------------------------
    // Float -> fixed at four parameter sets
    // ------------------------------------------------------------------
    fp2fix #(.WIDTH(32), .FRAC(16)) u_f0 (.i_clk(clk), .i_reset(rst), .i_valid(in_valid),
        .i_a(a), .i_tag(1'b0), .o_tag(), .o_valid(f0_valid), .o_fix(f0_result), .o_flags(f0_flags));
    fp2fix #(.WIDTH(64), .FRAC(40)) u_f1 (.i_clk(clk), .i_reset(rst), .i_valid(in_valid),
        .i_a(a), .i_tag(1'b0), .o_tag(), .o_valid(f1_valid), .o_fix(f1_result), .o_flags(f1_flags));
    fp2fix #(.WIDTH(16), .FRAC(0)) u_f2 (.i_clk(clk), .i_reset(rst), .i_valid(in_valid),
        .i_a(a), .i_tag(1'b0), .o_tag(), .o_valid(f2_valid), .o_fix(f2_result), .o_flags(f2_flags));
    fp2fix #(.WIDTH(32), .FRAC(40)) u_f3 (.i_clk(clk), .i_reset(rst), .i_valid(in_valid),
        .i_a(a), .i_tag(1'b0), .o_tag(), .o_valid(f3_valid), .o_fix(f3_result), .o_flags(f3_flags));
    /* verilator lint_on PINCONNECTEMPTY */

endmodule

`default_nettype wire
