// mac_pe.v: one processing element of the systolic multiply-accumulate array.
//
// Purpose: exact signed multiply-accumulate. A sum starts with i_first and
// ends with i_last; o_acc holds the exact sum (no rounding, no saturation;
// ACCW is sized by the caller's bound) and o_valid pulses for one cycle when
// the last term has been added.
//
// Pipeline: LATENCY = 4 (a sum whose last term is sampled at edge k can be
// sampled at edge k+4).
//   S0 operand registers (DSP A/B input registers)
//   S1 product (DSP M register)
//   S2 product register (DSP P register)
//   S3 accumulate (fabric adder, ACCW bits)
`default_nettype none

module mac_pe #(
    parameter integer AW   = 48,   // width of operand a (signed)
    parameter integer BW   = 48,   // width of operand b (signed)
    parameter integer ACCW = 100   // accumulator width (signed)
) (
    input  wire                   i_clk,    // clock
    input  wire                   i_reset,  // synchronous, active high; clears the valids
    input  wire                   i_valid,  // a term is presented
    input  wire                   i_first,  // first term of a sum
    input  wire                   i_last,   // last term of a sum
    input  wire signed [AW-1:0]   i_a,      // operand a
    input  wire signed [BW-1:0]   i_b,      // operand b
    output reg                    o_valid,  // o_acc holds a finished sum
    output reg  signed [ACCW-1:0] o_acc     // the sum
);

    // ==================================================================
    // S0: operand registers
    // ==================================================================
    reg                 s0_v, s0_first, s0_last;
    reg signed [AW-1:0] s0_a;
    reg signed [BW-1:0] s0_b;

    always @(posedge i_clk) begin
        s0_a     <= i_a;
        s0_b     <= i_b;
        s0_first <= i_first;
        s0_last  <= i_last;
    end

    // ==================================================================
    // S1, S2: product and product register
    // ==================================================================
    reg                        s1_v, s1_first, s1_last, s2_v, s2_first, s2_last;
    reg signed [AW+BW-1:0]     s1_p, s2_p;

    // The product registers load only behind a valid term (the DSP48E1's
    // CEM/CEP clock enables): no result changes, and an idle array costs a
    // simulator nothing.
    always @(posedge i_clk) begin
        if (s0_v)
            s1_p <= s0_a * s0_b;
        s1_first <= s0_first;
        s1_last  <= s0_last;
        if (s1_v)
            s2_p <= s1_p;
        s2_first <= s1_first;
        s2_last  <= s1_last;
    end

    // ==================================================================
    // S3: accumulate
    // ==================================================================
    wire signed [ACCW-1:0] p_ext = {{(ACCW-AW-BW){s2_p[AW+BW-1]}}, s2_p};

    always @(posedge i_clk) begin
        if (s2_v)
            o_acc <= s2_first ? p_ext : (o_acc + p_ext);
    end

    // ==================================================================
    // Valid pipeline (the only reset state)
    // ==================================================================
    always @(posedge i_clk) begin
        if (i_reset) begin
            s0_v    <= 1'b0;
            s1_v    <= 1'b0;
            s2_v    <= 1'b0;
            o_valid <= 1'b0;
        end else begin
            s0_v    <= i_valid;
            s1_v    <= s0_v;
            s2_v    <= s1_v;
            o_valid <= s2_v && s2_last;
        end
    end

endmodule

`default_nettype wire
