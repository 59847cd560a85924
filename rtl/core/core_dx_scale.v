// core_dx_scale.v: the correction's scaling (the core's DXS datapath).
//
// Purpose: dx = sat48(round_half_up(acc 2^-sh)) for one accumulator acc
// (RW-bit two's complement) per cycle, sh given as i_shift = sh + 48
// (docs/numerics.md, step 7). o_sat marks a saturated dx.
//
// Pipeline: LATENCY = 2 (an input sampled at edge k gives o_valid after
// edge k + 2), one input per cycle.
//   A  a window of DW = RW + 50 bits, T = acc << 49, t = T >>> (sh + 48)
//      keeps one fraction bit (floor(acc 2^(1 - sh))); only t's low 50 bits
//      are kept, with a flag that the rest is its sign (t in [-2^49,
//      2^49)). sh + 48 is clamped to DW - 1 (T's sign alone: the result is
//      0 there, |acc| < 2^(RW - 1)); below 0 the result saturates unless acc
//      = 0 (|acc 2^-sh| >= 2^49).
//   B  dx = (t + 1) >>> 1, saturated to 48 bits.
`default_nettype none

module core_dx_scale #(
    parameter integer RW    = 104,  // accumulator width (two's complement, <= 200)
    parameter integer TAG_W = 3     // width of the tag that travels with each input
) (
    input  wire              i_clk,     // clock
    input  wire              i_reset,   // synchronous, active high; clears the valids
    input  wire              i_valid,   // an accumulator is presented
    input  wire [TAG_W-1:0]  i_tag,     // its tag (the channel j)
    input  wire [RW-1:0]     i_acc,     // acc_j
    input  wire signed [11:0] i_shift,  // sh + 48
    output reg               o_valid,   // o_dx holds a result
    output reg  [TAG_W-1:0]  o_tag,     // i_tag of this result
    output reg  [47:0]       o_dx,      // dx_j
    output reg               o_sat,     // dx_j saturated
    output wire [47:0]       o_dx_abs   // |o_dx|
);

    // ==================================================================
    // Declarations
    // ==================================================================
    localparam integer DW = RW + 50; // shifter window
    reg              a_valid;
    reg  [TAG_W-1:0] a_tag;
    reg  [49:0]      a_t;
    reg              a_hi, a_big, a_neg;

    // ==================================================================
    // A: the shift
    // ==================================================================
    wire [DW-1:0]        big_t   = {{(DW-RW-49){i_acc[RW-1]}}, i_acc, 49'd0};
    localparam integer   UMAX    = DW - 1;
    wire [7:0]           u_clamp = (i_shift > $signed(UMAX[11:0])) ? UMAX[7:0] : i_shift[7:0];
    wire signed [DW-1:0] shr     = $signed(big_t) >>> u_clamp;   // own signed context
    wire                 hi_sign = (&shr[DW-1:49]) || !(|shr[DW-1:49]);
    wire                 neg_u   = (i_shift < 12'sd0);

    always @(posedge i_clk) begin
        if (i_valid) begin
            a_tag <= i_tag;
            a_neg <= i_acc[RW-1];
            a_big <= neg_u && (|i_acc);
            a_t   <= neg_u ? 50'd0 : shr[49:0];
            a_hi  <= neg_u || hi_sign;
        end
    end

    // ==================================================================
    // B: round half up, saturate
    // ==================================================================
    /* verilator lint_off UNUSEDSIGNAL */
    wire [50:0] w   = {a_t[49], a_t} + 51'd1;   // bit 0 is shifted out
    /* verilator lint_on UNUSEDSIGNAL */
    wire [49:0] p   = w[50:1];
    wire        fit = a_hi && ((&p[49:47]) || !(|p[49:47]));
    wire [47:0] sat = a_neg ? {1'b1, 47'd0} : {1'b0, {47{1'b1}}};

    always @(posedge i_clk) begin
        if (a_valid) begin
            o_tag <= a_tag;
            o_dx  <= (a_big || !fit) ? sat : p[47:0];
            o_sat <= a_big || !fit;
        end
    end
    assign o_dx_abs = o_dx[47] ? (~o_dx + 48'd1) : o_dx;

    // ==================================================================
    // Valid pipeline (the only reset state)
    // ==================================================================
    always @(posedge i_clk) begin
        if (i_reset) begin
            a_valid <= 1'b0;
            o_valid <= 1'b0;
        end else begin
            a_valid <= i_valid;
            o_valid <= a_valid;
        end
    end

endmodule

`default_nettype wire
