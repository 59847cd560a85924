// fp2fix.v: pipelined IEEE-754 binary32 to signed fixed-point conversion.
//
// Purpose: o_fix = round(i_a * 2^FRAC), nearest even, as WIDTH-bit two's
// complement, saturating to [-2^(WIDTH-1), 2^(WIDTH-1)-1].
//   * zero-exponent inputs (zero, subnormal) convert to 0 (input FTZ);
//   * a value that rounds outside the range saturates and raises OF;
//   * +-inf saturates to the matching bound and raises OF;
//   * NaN converts to 0 and raises NV.
//
// Flags (o_flags): [3] NV, [2] DZ 0, [1] OF (saturated), [0] UF 0
//
// Pipeline: LATENCY = 3, one vector per cycle.
//   S1 unpack, classify, shift distance
//   S2 shift (left: exact; right: with guard and sticky)
//   S3 round to nearest even, saturate, apply the sign
`default_nettype none

module fp2fix #(
    parameter integer WIDTH = 32,  // output width, two's complement (2..128)
    parameter integer FRAC  = 16,  // output fraction bits (0..WIDTH+126)
    parameter integer TAG_W = 1    // width of the tag that travels with each vector
) (
    input  wire             i_clk,     // clock
    input  wire             i_reset,   // synchronous, active-high; clears the valids
    input  wire             i_valid,   // input valid this cycle
    input  wire [31:0]      i_a,       // binary32 input
    input  wire [TAG_W-1:0] i_tag,     // tag, returned with the result
    output wire             o_valid,   // result valid
    output wire [TAG_W-1:0] o_tag,     // i_tag of this result
    output wire [WIDTH-1:0] o_fix,     // fixed-point result
    output wire [3:0]       o_flags    // {NV, DZ, OF, UF}
);

    // ==================================================================
    // Declarations
    // ==================================================================
    `include "fp32_defs.vh"
    localparam integer LATENCY = 3;                        // cycles i_valid -> o_valid
    localparam integer MW      = ((WIDTH > 25) ? WIDTH : 25) + 1; // magnitude width
    // value * 2^FRAC = sig24 * 2^(exp - 150 + FRAC); SH0 is that shift at exp = 0
    localparam integer SH0     = FRAC - 150;

    // ==================================================================
    // S1: unpack, classify, signed shift distance
    // ==================================================================
    wire [7:0]  a_exp  = i_a[30:23];
    wire        a_zero = fp32_is_zero(i_a);
    wire        a_inf  = fp32_is_inf(i_a);
    wire        a_nan  = fp32_is_nan(i_a);
    // 12-bit two's complement shift: exp in [1,254], FRAC bounded by WIDTH+126
    wire [11:0] sh     = {4'd0, a_exp} + SH0[11:0];
    // left shift that certainly overflows: leading one lands at bit >= WIDTH-1
    // (bit WIDTH-1 alone may still fit as -2^(WIDTH-1); S3 decides that case)
    localparam integer  LIM_I = (WIDTH > 24) ? (WIDTH - 24) : 0;
    localparam [11:0]   LIM   = LIM_I[11:0];
    wire        big    = !sh[11] && ((WIDTH < 24) || (sh > LIM));

    reg         s1_sign, s1_zero, s1_nan, s1_sat;
    reg  [11:0] s1_sh;
    reg  [23:0] s1_sig;

    always @(posedge i_clk) begin
        s1_sign <= i_a[31];
        s1_zero <= a_zero;
        s1_nan  <= a_nan;
        s1_sat  <= a_inf || (!a_nan && !a_zero && big);
        s1_sh   <= sh;
        s1_sig  <= {1'b1, i_a[22:0]};
    end

    // ==================================================================
    // S2: shift. Left shifts (sh >= 0) are exact; right shifts keep a guard
    //     bit and a sticky bit. A right shift of 26 or more leaves a value
    //     below 1/4, which rounds to zero.
    // ==================================================================
    wire [11:0] rsh     = 12'd0 - s1_sh;
    wire [MW-1:0] mag_l = {{(MW-24){1'b0}}, s1_sig} << s1_sh[6:0];
    wire [49:0] wide_r  = {s1_sig, 26'd0} >> rsh[4:0];
    wire        far     = (rsh > 12'd25);

    reg           s2_sign, s2_zero, s2_nan, s2_sat;
    reg  [MW-1:0] s2_mag;
    reg           s2_grd, s2_stk;

    always @(posedge i_clk) begin
        s2_sign <= s1_sign;
        s2_nan  <= s1_nan;
        s2_sat  <= s1_sat;
        if (!s1_sh[11]) begin
            s2_zero <= s1_zero;
            s2_mag  <= mag_l;
            s2_grd  <= 1'b0;
            s2_stk  <= 1'b0;
        end else begin
            s2_zero <= s1_zero || far;
            s2_mag  <= {{(MW-24){1'b0}}, wide_r[49:26]};
            s2_grd  <= wide_r[25];
            s2_stk  <= |wide_r[24:0];
        end
    end

    // ==================================================================
    // S3: round, saturate, apply the sign
    // ==================================================================
    localparam [MW-1:0] POS_MAX = {{(MW-WIDTH+1){1'b0}}, {(WIDTH-1){1'b1}}}; // 2^(W-1)-1
    localparam [MW-1:0] NEG_MAX = POS_MAX + 1'b1;                              // 2^(W-1)
    localparam [WIDTH-1:0] OUT_POS = {1'b0, {(WIDTH-1){1'b1}}};
    localparam [WIDTH-1:0] OUT_NEG = {1'b1, {(WIDTH-1){1'b0}}};

    wire          rnd_up = s2_grd & (s2_stk | s2_mag[0]);
    wire [MW-1:0] r_mag  = s2_mag + {{(MW-1){1'b0}}, rnd_up};
    wire          ovf    = s2_sign ? (r_mag > NEG_MAX) : (r_mag > POS_MAX);
    wire [WIDTH-1:0] r_lo = r_mag[WIDTH-1:0];

    reg [WIDTH-1:0] s3_fix;
    reg [3:0]       s3_flags;

    always @(posedge i_clk) begin
        if (s2_nan) begin
            s3_fix   <= {WIDTH{1'b0}};
            s3_flags <= FLAGS_NV;
        end else if (s2_sat || (!s2_zero && ovf)) begin
            s3_fix   <= s2_sign ? OUT_NEG : OUT_POS;
            s3_flags <= FLAGS_OF;
        end else if (s2_zero) begin
            s3_fix   <= {WIDTH{1'b0}};
            s3_flags <= FLAGS_NONE;
        end else begin
            s3_fix   <= s2_sign ? (~r_lo + 1'b1) : r_lo;
            s3_flags <= FLAGS_NONE;
        end
    end

    // ==================================================================
    // Tag pipeline: LATENCY stages beside the data (no reset), so a
    // caller's bookkeeping needs no copy of the latency
    // ==================================================================
    reg [LATENCY*TAG_W-1:0] tpipe;   // stage s at [s*TAG_W +: TAG_W]
    always @(posedge i_clk)
        tpipe <= {tpipe[(LATENCY-1)*TAG_W-1:0], i_tag};
    assign o_tag = tpipe[(LATENCY-1)*TAG_W +: TAG_W];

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

    assign o_valid = vpipe[LATENCY-1];
    assign o_fix   = s3_fix;
    assign o_flags = s3_flags;

endmodule

`default_nettype wire
