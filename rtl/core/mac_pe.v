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

`ifdef FORMAL
    // ==================================================================
    // Formal properties
    // ==================================================================
    // Proved for every reachable state at small widths (`ivisnav formal
    // --source rtl/core/mac_pe.v --param AW=4 --param BW=4 --param
    // ACCW=11`; harness/cli/tests/formal.rs runs three such sets), for any
    // stream of terms, gaps and resets:
    //   * o_valid is high exactly LAT edges after each valid last term,
    //     and at no other time;
    //   * o_acc then holds the sum of that sum's terms modulo 2^ACCW (the
    //     exact sum whenever the caller's bound fits it in ACCW bits), for
    //     every sum that began with i_first since the last reset. A term
    //     without i_first continues the sum before it.
    // The reference multiplies at ACCW bits, the width of the sum, rather
    // than at AW + BW bits as the datapath does, and carries each term to
    // the accumulator's stage in shift registers of its own. The stage
    // lemmas below tie those to the pipeline; they make the whole set
    // 1-inductive, which pdr finds at once (without them it has to learn
    // an invariant through the multiplier, and takes more than 10 minutes).
    localparam integer LAT = 4;           // edges from a term to its sum
    localparam integer NS  = LAT - 1;     // stages in front of the accumulator

    reg f_past_valid;                     // not the first cycle
    initial f_past_valid = 1'b0;
    always @(posedge i_clk)
        f_past_valid <= 1'b1;

    always @(*)
        if (!f_past_valid)
            assume(i_reset);

    // the exact product, modulo 2^ACCW
    wire signed [ACCW-1:0] f_a    = {{(ACCW-AW){i_a[AW-1]}}, i_a};
    wire signed [ACCW-1:0] f_b    = {{(ACCW-BW){i_b[BW-1]}}, i_b};
    wire signed [ACCW-1:0] f_prod = f_a * f_b;

    // each term on its way to the accumulator: bit / word s is s + 1
    // edges after the term was sampled
    reg [NS-1:0]      f_v, f_first, f_last;
    reg [NS*ACCW-1:0] f_p;
    always @(posedge i_clk) begin
        if (i_reset)
            f_v <= {NS{1'b0}};
        else
            f_v <= {f_v[NS-2:0], i_valid};
        f_first <= {f_first[NS-2:0], i_first};
        f_last  <= {f_last[NS-2:0], i_last};
        f_p     <= {f_p[(NS-1)*ACCW-1:0], f_prod};
    end
    wire signed [ACCW-1:0] f_p_in = f_p[NS*ACCW-1 -: ACCW];  // entering the sum

    // the reference sum, as the terms reach the accumulator's stage
    reg signed [ACCW-1:0] f_acc;          // the sum so far
    reg                   f_open;         // it began with i_first
    reg [1:0]             f_terms;        // its terms so far (saturating at 3)
    reg                   f_due;          // a last term was added at the edge before
    reg                   f_long;         // ... to a sum of three terms or more
    always @(posedge i_clk) begin
        if (i_reset) begin
            f_open  <= 1'b0;
            f_terms <= 2'd0;
        end else if (f_v[NS-1]) begin
            f_acc   <= (f_first[NS-1] ? {ACCW{1'b0}} : f_acc) + f_p_in;
            f_open  <= f_open | f_first[NS-1];
            f_terms <= f_first[NS-1] ? 2'd1
                     : (f_terms == 2'd3 ? 2'd3 : f_terms + 2'd1);
        end
        f_due  <= !i_reset && f_v[NS-1] && f_last[NS-1];
        f_long <= !f_first[NS-1] && f_terms >= 2'd2;
    end

    // the properties
    always @(*)
        if (f_past_valid) begin
            assert(o_valid == f_due);
            if (f_open)
                assert(o_acc == f_acc);
        end

    // stage lemmas: the pipeline carries the reference's terms
    wire signed [ACCW-1:0] f_s0_a = {{(ACCW-AW){s0_a[AW-1]}}, s0_a};
    wire signed [ACCW-1:0] f_s0_b = {{(ACCW-BW){s0_b[BW-1]}}, s0_b};
    wire signed [ACCW-1:0] f_s1_p = {{(ACCW-AW-BW){s1_p[AW+BW-1]}}, s1_p};
    always @(*)
        if (f_past_valid) begin
            assert({s2_v, s1_v, s0_v} == f_v);
            assert({s2_first, s1_first, s0_first} == f_first);
            assert({s2_last, s1_last, s0_last} == f_last);
            assert(f_p[ACCW-1:0] == f_s0_a * f_s0_b);
            if (s1_v)
                assert(f_s1_p == f_p[2*ACCW-1 -: ACCW]);
            if (s2_v)
                assert(p_ext == f_p_in);
        end

    // a finished sum of three terms or more, and one after a reset that
    // cut a sum short, are reachable
    reg f_cut;                            // a reset came with terms in flight
    always @(posedge i_clk)
        if (i_reset)
            f_cut <= f_past_valid && (s0_v || s1_v || s2_v);
    always @(*)
        if (f_past_valid) begin
            cover(o_valid && f_open && f_long);
            cover(o_valid && f_open && f_cut);
        end
`endif

endmodule

`default_nettype wire
