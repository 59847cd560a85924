// mac_pe.v: one processing element of the systolic multiply-accumulate array.
//
// Purpose: exact signed multiply-accumulate. A sum starts with i_first and
// ends with i_last; o_acc holds the exact sum (no rounding, no saturation;
// ACCW is sized by the caller's bound) and o_valid pulses for one cycle when
// the last term has been added.
//
// The product a * b is formed as NA x NB partial products of operand
// pieces, each one DSP48E1 multiply with registered inputs and output, so
// no carry chain follows a multiplier in the same cycle (the 100 MHz logic
// budget, docs/architecture.md "Timing estimate"). With EA = A_PIECE (or
// AW, if narrower), piece i of a is bits [EA*i +: EA], unsigned, except the
// top piece, which is signed; likewise for b with EB and B_PIECE. Each
// piece, with its sign bit, fits the DSP's signed 25 x 18 ports.
//
// Pipeline: LATENCY = 4 (a sum whose last term is sampled at edge k can be
// sampled at edge k+4).
//   S0 operand registers (DSP A/B input registers)
//   S1 partial products a_i * b_j (DSP M registers)
//   S2 row sums r_i = sum_j a_i * b_j * 2^(B_PIECE*j) = a_i * b (fabric)
//   S3 accumulate: acc + sum_i r_i * 2^(EA*i) (fabric, ACCW bits)
`default_nettype none

module mac_pe #(
    parameter integer AW      = 48,   // width of operand a (signed)
    parameter integer BW      = 48,   // width of operand b (signed)
    parameter integer ACCW    = 100,  // accumulator width (signed, >= AW + BW)
    parameter integer A_PIECE = 24,   // piece width of a (DSP port A: 25 signed bits)
    parameter integer B_PIECE = 17    // piece width of b (DSP port B: 18 signed bits)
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
    // Declarations
    // ==================================================================
    localparam integer EA  = (AW < A_PIECE) ? AW : A_PIECE;  // a's piece width
    localparam integer EB  = (BW < B_PIECE) ? BW : B_PIECE;  // b's piece width
    localparam integer NA  = (AW + EA - 1) / EA;  // pieces of a
    localparam integer NB  = (BW + EB - 1) / EB;  // pieces of b
    localparam integer PAW = EA + 1;        // a piece, as a signed word
    localparam integer PBW = EB + 1;        // b piece, as a signed word
    localparam integer PPW = PAW + PBW;     // a partial product (exact)
    // a row sum a_i * b: exact at PAW + BW bits, modulo 2^ACCW if narrower
    localparam integer RW  = (PAW + BW < ACCW) ? PAW + BW : ACCW;
    localparam integer LO  = ACCW / 2;      // the accumulate's lower part (carry select)
    // a term's sign extension, one bit wider than the sum it joins (or the
    // term, if wider): a simulator then shifts 3 or 4 words, not WX's 6
    localparam integer RX  = ((RW > PPW) ? RW : PPW) + 1;     // row_sum's terms
    localparam integer AX  = ((ACCW > RW) ? ACCW : RW) + 1;   // accumulate's terms

    // ==================================================================
    // S0: operand registers
    // ==================================================================
    reg                 s0_v, s0_first, s0_last;
    reg signed [AW-1:0] s0_a;
    reg signed [BW-1:0] s0_b;

    always @(posedge i_clk) begin
        s0_a     <= i_a;
        s0_b     <= i_b;
    end

    // the pieces, each a signed word: the low pieces zero-extended, the
    // top one (TA or TB bits, the rest of the operand) sign-extended
    localparam integer TA = AW - EA * (NA - 1);  // bits in a's top piece
    localparam integer TB = BW - EB * (NB - 1);  // bits in b's top piece
    wire [NA*PAW-1:0] a_pc;                 // piece i at [i*PAW +: PAW]
    wire [NB*PBW-1:0] b_pc;                 // piece j at [j*PBW +: PBW]

    genvar i, j;
    generate
        for (i = 0; i < NA; i = i + 1) begin : g_apc
            if (i == NA - 1) begin : g_top
                assign a_pc[i*PAW +: PAW] = {{(PAW-TA){s0_a[AW-1]}}, s0_a[AW-1 -: TA]};
            end else begin : g_low
                assign a_pc[i*PAW +: PAW] = {1'b0, s0_a[i*EA +: EA]};
            end
        end
        for (j = 0; j < NB; j = j + 1) begin : g_bpc
            if (j == NB - 1) begin : g_top
                assign b_pc[j*PBW +: PBW] = {{(PBW-TB){s0_b[BW-1]}}, s0_b[BW-1 -: TB]};
            end else begin : g_low
                assign b_pc[j*PBW +: PBW] = {1'b0, s0_b[j*EB +: EB]};
            end
        end
    endgenerate

    // ==================================================================
    // S1: partial products (one DSP48E1 each, its M register)
    // ==================================================================
    reg                 s1_v, s1_first, s1_last;
    reg [NA*NB*PPW-1:0] s1_pp;              // a_i * b_j at [(i*NB+j)*PPW +: PPW]

    // The product registers load only behind a valid term (the DSP48E1's
    // CEM clock enable): no result changes, and an idle array costs a
    // simulator nothing.
    generate
        for (i = 0; i < NA; i = i + 1) begin : g_ppa
            for (j = 0; j < NB; j = j + 1) begin : g_ppb
                wire signed [PAW-1:0] pa = a_pc[i*PAW +: PAW];
                wire signed [PBW-1:0] pb = b_pc[j*PBW +: PBW];
                always @(posedge i_clk)
                    if (s0_v)
                        s1_pp[(i*NB+j)*PPW +: PPW] <= pa * pb;
            end
        end
    endgenerate

    // ==================================================================
    // S2: row sums r_i = a_i * b
    // ==================================================================
    reg               s2_v, s2_first, s2_last;
    reg [NA*RW-1:0]   s2_row;               // r_i at [i*RW +: RW]

    // Each stage's sum of several terms is carry-save: 3:2 compressors
    // (one LUT level per term beyond the second) and then one carry chain.
    //
    // a_i * b_j * 2^(EB*j), summed over j: a_i * b, exact at PAW + BW
    // bits (|a_i| < 2^EA, |b| <= 2^(BW-1)), else modulo 2^RW = 2^ACCW
    // (x's bits above the sum's width, and the top carry, fall off the
    // modular sum)
    /* verilator lint_off UNUSEDSIGNAL */
    function automatic [RW-1:0] row_sum(input [NB*PPW-1:0] pps);
        integer k;
        reg signed [PPW-1:0] pp;
        reg [RX-1:0]         x;
        reg [RW-1:0]         t, cs_s, cs_c, maj;
        begin
            cs_s = {RW{1'b0}};
            cs_c = {RW{1'b0}};
            for (k = 0; k < NB; k = k + 1) begin
                pp   = pps[k*PPW +: PPW];
                x    = {{(RX-PPW){pp[PPW-1]}}, pp} << (EB * k);
                t    = x[RW-1:0];
                maj  = (cs_s & cs_c) | (cs_s & t) | (cs_c & t);
                cs_s = cs_s ^ cs_c ^ t;
                cs_c = {maj[RW-2:0], 1'b0};
            end
            row_sum = cs_s + cs_c;
        end
    endfunction
    /* verilator lint_on UNUSEDSIGNAL */

    generate
        for (i = 0; i < NA; i = i + 1) begin : g_row
            always @(posedge i_clk)
                if (s1_v)
                    s2_row[i*RW +: RW] <= row_sum(s1_pp[i*NB*PPW +: NB*PPW]);
        end
    endgenerate

    // ==================================================================
    // S3: accumulate
    // ==================================================================
    // base + sum_i r_i * 2^(EA*i), modulo 2^ACCW: base is the sum so far,
    // or 0 for a sum's first term
    // (as in row_sum, the bits above ACCW fall off)
    /* verilator lint_off UNUSEDSIGNAL */
    function automatic [ACCW-1:0] accumulate(input [ACCW-1:0] base,
                                             input [NA*RW-1:0] rows);
        integer k;
        reg signed [RW-1:0] r;
        reg [AX-1:0]        x;
        reg [ACCW-1:0]      t, cs_s, cs_c, maj;
        reg [LO:0]          lo;
        reg [ACCW-LO-1:0]   hi0, hi1;
        begin
            cs_s = base;
            cs_c = {ACCW{1'b0}};
            for (k = 0; k < NA; k = k + 1) begin
                r    = rows[k*RW +: RW];
                x    = {{(AX-RW){r[RW-1]}}, r} << (EA * k);
                t    = x[ACCW-1:0];
                maj  = (cs_s & cs_c) | (cs_s & t) | (cs_c & t);
                cs_s = cs_s ^ cs_c ^ t;
                cs_c = {maj[ACCW-2:0], 1'b0};
            end
            // carry select: the upper part is summed for a carry in of 0
            // and of 1, and the lower part's carry out picks one
            lo  = {1'b0, cs_s[LO-1:0]} + {1'b0, cs_c[LO-1:0]};
            hi0 = cs_s[ACCW-1:LO] + cs_c[ACCW-1:LO];
            hi1 = cs_s[ACCW-1:LO] + cs_c[ACCW-1:LO] + {{(ACCW-LO-1){1'b0}}, 1'b1};
            accumulate = {lo[LO] ? hi1 : hi0, lo[LO-1:0]};
        end
    endfunction
    /* verilator lint_on UNUSEDSIGNAL */

    always @(posedge i_clk) begin
        if (s2_v)
            o_acc <= accumulate(s2_first ? {ACCW{1'b0}} : o_acc, s2_row);
    end

    // ==================================================================
    // Control pipeline (the only reset state)
    // ==================================================================
    // The first and last flags are reset with the valids, although no
    // result depends on it: a reset keeps them out of shift-register LUTs
    // (SRL16E, whose clock-to-output is 1.5 ns), since s2_first gates
    // every bit of the accumulate.
    always @(posedge i_clk) begin
        if (i_reset) begin
            {s0_v, s0_first, s0_last} <= 3'b000;
            {s1_v, s1_first, s1_last} <= 3'b000;
            {s2_v, s2_first, s2_last} <= 3'b000;
            o_valid                   <= 1'b0;
        end else begin
            {s0_v, s0_first, s0_last} <= {i_valid, i_first, i_last};
            {s1_v, s1_first, s1_last} <= {s0_v, s0_first, s0_last};
            {s2_v, s2_first, s2_last} <= {s1_v, s1_first, s1_last};
            o_valid                   <= s2_v && s2_last;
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
    localparam integer WX  = PAW + BW + PBW + ACCW;  // wide enough for any sum below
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
    // the partial products' sum, modulo 2^ACCW
    function automatic [ACCW-1:0] f_pp_sum(input [NA*NB*PPW-1:0] pps);
        integer ka, kb;
        reg signed [PPW-1:0] pp;
        reg signed [WX-1:0]  x, acc;
        begin
            acc = {WX{1'b0}};
            for (ka = 0; ka < NA; ka = ka + 1)
                for (kb = 0; kb < NB; kb = kb + 1) begin
                    pp  = pps[(ka*NB+kb)*PPW +: PPW];
                    x   = {{(WX-PPW){pp[PPW-1]}}, pp};
                    acc = acc + (x <<< (EA * ka + EB * kb));
                end
            f_pp_sum = acc[ACCW-1:0];
        end
    endfunction
    wire signed [ACCW-1:0] f_s1_p = f_pp_sum(s1_pp);
    // the term entering the sum, from the row sums
    wire signed [ACCW-1:0] p_ext  = accumulate({ACCW{1'b0}}, s2_row);
    always @(*)
        if (f_past_valid) begin
            assert({s2_v, s1_v, s0_v} == f_v);
            // (the flags are reset and the reference's are not: they
            // agree where they count, behind a valid)
            if (s0_v)
                assert({s0_first, s0_last} == {f_first[0], f_last[0]});
            if (s1_v)
                assert({s1_first, s1_last} == {f_first[1], f_last[1]});
            if (s2_v)
                assert({s2_first, s2_last} == {f_first[2], f_last[2]});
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
