// fp32_div.v: pipelined IEEE-754 binary32 divider (correctly rounded).
//
// Purpose: o_result = i_a / i_b, rounded to nearest, ties to even, by a
// restoring digit recurrence that produces 26 quotient bits plus an exact
// sticky bit (the final remainder is nonzero). Flush-to-zero rules as in
// fp32_add.v: zero-exponent inputs read as signed zeros; results below 2^-126
// after rounding to 24 bits become signed zeros and raise UF. NaN results are
// the canonical quiet NaN 32'h7FC0_0000.
//
// Flags (o_flags): [3] NV (sNaN operand, 0/0, inf/inf)
//                  [2] DZ (finite nonzero / zero, result is a signed inf)
//                  [1] OF (finite operands, result rounded to inf)
//                  [0] UF (nonzero result flushed to zero)
//
// Pipeline: LATENCY = 2 + ceil(26 / BITS_PER_STAGE), one vector per cycle.
//   S0      unpack, classify, exponent difference
//   S1..SN  BITS_PER_STAGE restoring-division steps each (a compare-subtract
//           of 25 bits per step, chained within the stage)
//   SR      normalize, round to nearest even, range checks, pack
// With the default BITS_PER_STAGE = 2 the latency is 15 cycles.
`default_nettype none

module fp32_div #(
    parameter integer BITS_PER_STAGE = 2  // quotient bits per pipeline stage (1..4)
) (
    input  wire        i_clk,     // clock
    input  wire        i_reset,   // synchronous, active-high; clears the valids
    input  wire        i_valid,   // operands valid this cycle
    input  wire [31:0] i_a,       // dividend
    input  wire [31:0] i_b,       // divisor
    output wire        o_valid,   // result valid
    output wire [31:0] o_result,  // rounded quotient
    output wire [3:0]  o_flags    // {NV, DZ, OF, UF}
);

    // ==================================================================
    // Declarations
    // ==================================================================
    localparam integer QB      = 26;                               // quotient bits
    localparam integer NS      = (QB + BITS_PER_STAGE - 1) / BITS_PER_STAGE; // recurrence stages
    localparam integer LATENCY = NS + 2;                           // cycles i_valid -> o_valid
    localparam integer RW      = 25;                               // remainder width
    localparam integer SBW     = 16;                               // side-band bits per stage
    localparam [31:0]  QNAN    = 32'h7FC0_0000;                    // canonical quiet NaN

    // ==================================================================
    // S0: unpack and classify
    // ==================================================================
    wire [7:0] a_exp  = i_a[30:23];
    wire [7:0] b_exp  = i_b[30:23];
    wire       a_zero = (a_exp == 8'd0);
    wire       b_zero = (b_exp == 8'd0);
    wire       a_inf  = (a_exp == 8'hFF) && (i_a[22:0] == 23'd0);
    wire       b_inf  = (b_exp == 8'hFF) && (i_b[22:0] == 23'd0);
    wire       a_nan  = (a_exp == 8'hFF) && (i_a[22:0] != 23'd0);
    wire       b_nan  = (b_exp == 8'hFF) && (i_b[22:0] != 23'd0);
    wire       a_snan = a_nan && !i_a[22];
    wire       b_snan = b_nan && !i_b[22];
    wire       inv    = (a_zero && b_zero) || (a_inf && b_inf);
    wire       nan    = a_nan || b_nan || inv;
    wire       dz     = !nan && !a_inf && !a_zero && b_zero;
    wire       inf    = !nan && (a_inf || b_zero);
    wire       zero   = !nan && !inf && (a_zero || b_inf);

    // side band carried down the recurrence:
    // {sign, nan, nv, dz, inf, zero, exp[9:0]}
    reg  [SBW-1:0] s0_side;
    reg  [RW-1:0]  s0_rem;
    reg  [23:0]    s0_div;

    always @(posedge i_clk) begin
        s0_side <= {i_a[31] ^ i_b[31], nan, a_snan || b_snan || inv, dz, inf, zero,
                    {2'b00, a_exp} - {2'b00, b_exp} + 10'd127};
        s0_rem  <= {1'b0, 1'b1, i_a[22:0]};
        s0_div  <= {1'b1, i_b[22:0]};
    end

    // ==================================================================
    // S1..SN: restoring recurrence, BITS_PER_STAGE steps per stage.
    // Invariant: rem < 2 * div, so a step's difference fits in RW bits.
    // ==================================================================
    wire [RW*(NS+1)-1:0]  rem_w;
    wire [QB*(NS+1)-1:0]  quo_w;
    wire [24*(NS+1)-1:0]  div_w;
    wire [SBW*(NS+1)-1:0] side_w;

    assign rem_w[RW-1:0]   = s0_rem;
    assign quo_w[QB-1:0]   = {QB{1'b0}};
    assign div_w[23:0]     = s0_div;
    assign side_w[SBW-1:0] = s0_side;

    genvar s;
    generate
        for (s = 0; s < NS; s = s + 1) begin : g_stage
            localparam integer ITER = (QB - s * BITS_PER_STAGE < BITS_PER_STAGE)
                                      ? (QB - s * BITS_PER_STAGE) : BITS_PER_STAGE;
            wire [RW-1:0] rem_in = rem_w[s*RW +: RW];
            wire [QB-1:0] quo_in = quo_w[s*QB +: QB];
            wire [23:0]   div_in = div_w[s*24 +: 24];

            reg  [RW-1:0] rem_c;
            reg  [QB-1:0] quo_c;
            integer k;
            always @(*) begin
                rem_c = rem_in;
                quo_c = quo_in;
                for (k = 0; k < ITER; k = k + 1) begin
                    if (rem_c >= {1'b0, div_in}) begin
                        rem_c = rem_c - {1'b0, div_in};
                        quo_c = {quo_c[QB-2:0], 1'b1};
                    end else begin
                        quo_c = {quo_c[QB-2:0], 1'b0};
                    end
                    rem_c = {rem_c[RW-2:0], 1'b0};
                end
            end

            reg [RW-1:0]  rem_q;
            reg [QB-1:0]  quo_q;
            reg [23:0]    div_q;
            reg [SBW-1:0] side_q;
            always @(posedge i_clk) begin
                rem_q  <= rem_c;
                quo_q  <= quo_c;
                div_q  <= div_in;
                side_q <= side_w[s*SBW +: SBW];
            end

            assign rem_w[(s+1)*RW +: RW]    = rem_q;
            assign quo_w[(s+1)*QB +: QB]    = quo_q;
            assign div_w[(s+1)*24 +: 24]    = div_q;
            assign side_w[(s+1)*SBW +: SBW] = side_q;
        end
    endgenerate

    // ==================================================================
    // SR: normalize (quotient in (1/2, 2)), round to nearest even, pack
    // ==================================================================
    wire [RW-1:0]  f_rem  = rem_w[NS*RW +: RW];
    wire [QB-1:0]  f_quo  = quo_w[NS*QB +: QB];
    wire [SBW-1:0] f_side = side_w[NS*SBW +: SBW];
    /* verilator lint_off UNUSEDSIGNAL */
    wire [23:0]    f_div  = div_w[NS*24 +: 24];  // last divisor copy: not needed
    /* verilator lint_on UNUSEDSIGNAL */

    wire       f_sign = f_side[15];
    wire       f_nan  = f_side[14];
    wire       f_nv   = f_side[13];
    wire       f_dz   = f_side[12];
    wire       f_inf  = f_side[11];
    wire       f_zero = f_side[10];
    wire [9:0] f_exp  = f_side[9:0];

    wire        hi     = f_quo[25];
    wire [23:0] n_sig  = hi ? f_quo[25:2] : f_quo[24:1];
    wire        n_grd  = hi ? f_quo[1]    : f_quo[0];
    wire        n_stk  = (hi & f_quo[0]) | (f_rem != {RW{1'b0}});
    wire [9:0]  n_exp  = hi ? f_exp : (f_exp - 10'd1);
    wire        rnd_up = n_grd & (n_stk | n_sig[0]);
    wire [24:0] r_sig  = {1'b0, n_sig} + {24'd0, rnd_up};
    wire [9:0]  r_exp  = r_sig[24] ? (n_exp + 10'd1) : n_exp;
    wire [22:0] r_frac = r_sig[24] ? r_sig[23:1] : r_sig[22:0];
    wire        r_tiny = r_exp[9] || (r_exp == 10'd0);
    wire        r_huge = !r_exp[9] && (r_exp >= 10'd255);

    reg  [31:0] sr_result;
    reg  [3:0]  sr_flags;

    always @(posedge i_clk) begin
        if (f_nan) begin
            sr_result <= QNAN;
            sr_flags  <= {f_nv, 3'b000};
        end else if (f_inf) begin
            sr_result <= {f_sign, 8'hFF, 23'd0};
            sr_flags  <= {1'b0, f_dz, 2'b00};
        end else if (f_zero) begin
            sr_result <= {f_sign, 31'd0};
            sr_flags  <= 4'b0000;
        end else if (r_huge) begin
            sr_result <= {f_sign, 8'hFF, 23'd0};
            sr_flags  <= 4'b0010;
        end else if (r_tiny) begin
            sr_result <= {f_sign, 31'd0};
            sr_flags  <= 4'b0001;
        end else begin
            sr_result <= {f_sign, r_exp[7:0], r_frac};
            sr_flags  <= 4'b0000;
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
    assign o_result = sr_result;
    assign o_flags  = sr_flags;

endmodule

`default_nettype wire
