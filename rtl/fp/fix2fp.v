// fix2fp.v: pipelined signed fixed-point to IEEE-754 binary32 conversion.
//
// Purpose: o_result = round(i_fix * 2^-FRAC) to binary32, nearest even.
// i_fix is WIDTH-bit two's complement. Zero converts to +0. With the
// project's flush-to-zero rule a result below 2^-126 becomes +-0 and raises
// UF (possible only when FRAC > 126); a result beyond the binary32 range
// becomes +-inf and raises OF (possible only when WIDTH - 1 - FRAC > 127).
//
// Flags (o_flags): [3] NV 0, [2] DZ 0, [1] OF, [0] UF
//
// Pipeline: LATENCY = 3, one vector per cycle.
//   S1 sign and magnitude
//   S2 leading-zero count and normalizing shift
//   S3 round to nearest even, exponent, pack
`default_nettype none

module fix2fp #(
    parameter integer WIDTH = 32,  // input width, two's complement (2..128)
    parameter integer FRAC  = 16,  // input fraction bits (0..WIDTH+126)
    parameter integer TAG_W = 1    // width of the tag that travels with each vector
) (
    input  wire             i_clk,     // clock
    input  wire             i_reset,   // synchronous, active-high; clears the valids
    input  wire             i_valid,   // input valid this cycle
    input  wire [WIDTH-1:0] i_fix,     // fixed-point input
    input  wire [TAG_W-1:0] i_tag,     // tag, returned with the result
    output wire             o_valid,   // result valid
    output wire [TAG_W-1:0] o_tag,     // i_tag of this result
    output wire [31:0]      o_result,  // binary32 result
    output wire [3:0]       o_flags    // {NV, DZ, OF, UF}
);

    // ==================================================================
    // Declarations
    // ==================================================================
    `include "fp32_defs.vh"
    localparam integer LATENCY = 3;                 // cycles i_valid -> o_valid
    localparam integer CW      = $clog2(WIDTH + 1); // leading-zero count width
    // padded width so the significand plus guard and sticky always exist
    localparam integer PW      = (WIDTH > 26) ? WIDTH : 26;

    // ==================================================================
    // S1: sign and magnitude (|-2^(W-1)| = 2^(W-1) fits in WIDTH bits)
    // ==================================================================
    reg             s1_sign;
    reg [WIDTH-1:0] s1_mag;

    always @(posedge i_clk) begin
        s1_sign <= i_fix[WIDTH-1];
        s1_mag  <= i_fix[WIDTH-1] ? (~i_fix + 1'b1) : i_fix;
    end

    // ==================================================================
    // S2: normalize so the leading one sits at bit PW-1
    // ==================================================================
    wire [CW-1:0] lz;
    lzc #(.WIDTH(WIDTH)) u_lzc (.i_data(s1_mag), .o_count(lz));

    wire [PW-1:0] padded;
    generate
        if (PW > WIDTH) begin : g_pad
            assign padded = {s1_mag, {(PW-WIDTH){1'b0}}};
        end else begin : g_nopad
            assign padded = s1_mag;
        end
    endgenerate
    wire [PW-1:0] norm   = padded << lz;

    reg           s2_sign, s2_zero;
    reg [PW-1:0]  s2_norm;
    reg [CW-1:0]  s2_lz;

    always @(posedge i_clk) begin
        s2_sign <= s1_sign;
        s2_zero <= (s1_mag == {WIDTH{1'b0}});
        s2_norm <= norm;
        s2_lz   <= lz;
    end

    // ==================================================================
    // S3: round to nearest even and pack.
    // value = norm * 2^(WIDTH-1-lz-FRAC-(PW-1)) with the leading one at PW-1,
    // so the unbiased exponent is WIDTH-1-lz-FRAC.
    // ==================================================================
    wire [23:0] sig    = s2_norm[PW-1 -: 24];
    wire        grd    = s2_norm[PW-25];
    wire        stk    = |s2_norm[PW-26:0];
    wire        rnd_up = grd & (stk | sig[0]);
    wire [24:0] r_sig  = {1'b0, sig} + {24'd0, rnd_up};
    // biased exponent, 12-bit two's complement: room for FRAC up to ~1000
    wire [11:0] b_exp  = 12'd127 + WIDTH[11:0] - 12'd1 - FRAC[11:0] - {{(12-CW){1'b0}}, s2_lz};
    wire [11:0] r_exp  = r_sig[24] ? (b_exp + 12'd1) : b_exp;
    wire [22:0] r_frac = r_sig[24] ? r_sig[23:1] : r_sig[22:0];
    wire        r_tiny = r_exp[11] || (r_exp == 12'd0);
    wire        r_huge = !r_exp[11] && (r_exp >= 12'd255);

    reg  [31:0] s3_result;
    reg  [3:0]  s3_flags;

    always @(posedge i_clk) begin
        if (s2_zero) begin
            s3_result <= 32'd0;
            s3_flags  <= FLAGS_NONE;
        end else if (r_huge) begin
            s3_result <= {s2_sign, 8'hFF, 23'd0};
            s3_flags  <= FLAGS_OF;
        end else if (r_tiny) begin
            s3_result <= {s2_sign, 31'd0};
            s3_flags  <= FLAGS_UF;
        end else begin
            s3_result <= {s2_sign, r_exp[7:0], r_frac};
            s3_flags  <= FLAGS_NONE;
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

    assign o_valid  = vpipe[LATENCY-1];
    assign o_result = s3_result;
    assign o_flags  = s3_flags;

endmodule

`default_nettype wire
