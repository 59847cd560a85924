// matvec_mac.v: the matrix-vector MAC stage, r = base - M v, exact.
//
// Purpose: the matrix-vector products of the refinement (docs/numerics.md,
// "Operation order", step 5) on the shared systolic array (mac_array): one
// pass of TERMS terms, term l broadcasting v_l and giving lane j the word
// M[j][l]. The core runs it twice per refinement pass: the residual
// r_j = (b_j << X_FRAC) - sum_l A_jl x_l, and the correction
// sum_l P_jl r_l (i_neg, base 0). The sums are exact (ACCW is sized by the
// caller's bound); the result is registered here and held until the next
// pass. i_load instead sets r = i_load_flat in one cycle (v = 0: the first
// pass of the refinement, x = 0). The load value has a port of its own, so
// that the caller can form the subtract's base from registered controls
// (the sums' edge is many cycles after i_start) while a load takes its
// value in the cycle it is asked for.
//
// Array port: o_arr_* drive the array's inputs while this stage owns it
// (the caller multiplexes them with its other users; o_arr_valid is high
// only for this stage's terms). i_arr_valid / i_arr_acc are the array's
// outputs.
//
// Result: o_r = base - M v, or M v - base when i_neg is high in the cycle
// the sums arrive (the caller holds it for the pass).
//
// Timing: i_start in cycle 0 presents term 0 on the array port in cycle 0
// (the array's operand registers take it at the edge ending cycle 0) and
// term TERMS-1 in cycle TERMS-1; the words are read in those cycles. The
// array's sums arrive LAT = 4 edges after the last term's (mac_pe), so
// o_done is high TERMS + 3 cycles after i_start. With OPT_ARR_REG the port
// is registered here as well (one cycle more: TERMS + 4). o_done is high in
// the cycle whose closing edge loads r (combinational, so the caller can
// move on at that edge); with i_load, o_done is high in the i_load cycle
// itself.
`default_nettype none

module matvec_mac #(
    parameter integer ROWS  = 6,    // rows of M, results r_j
    parameter integer TERMS = 6,    // columns of M, length of v (>= 2)
    parameter integer LANES = 7,    // array elements (>= ROWS); lanes ROWS.. get zero
    parameter integer MW    = 48,   // matrix word width (signed)
    parameter integer VW    = 48,   // vector word width (signed)
    parameter integer ACCW  = 100,  // array accumulator and result width (signed)
    parameter integer OPT_ARR_REG = 0   // 1: register the array port (one cycle more)
) (
    input  wire                  i_clk,        // clock
    input  wire                  i_reset,      // synchronous, active high
    input  wire                  i_start,      // one-cycle pulse: r = base - M v
    input  wire                  i_load,       // one-cycle pulse: r = i_load_flat
    input  wire                  i_neg,        // at the result: r = M v - base instead
    input  wire [ROWS*TERMS*MW-1:0] i_m_flat,  // M[j][l] at [(TERMS*j+l)*MW +: MW]
    input  wire [TERMS*VW-1:0]   i_v_flat,     // v[l] at [l*VW +: VW]
    input  wire [ROWS*ACCW-1:0]  i_base_flat,  // base[j] at [j*ACCW +: ACCW], read at the sums' edge
    input  wire [ROWS*ACCW-1:0]  i_load_flat,  // r[j] on i_load, at [j*ACCW +: ACCW]
    output wire                  o_arr_valid,  // array: a term is presented
    output wire                  o_arr_first,  // array: first term
    output wire                  o_arr_last,   // array: last term
    output wire [VW-1:0]         o_arr_a,      // array: broadcast operand v_l
    output wire [LANES*MW-1:0]   o_arr_b,      // array: lane j gets M[j][l]
    input  wire                  i_arr_valid,  // array: the sums are ready
    input  wire [LANES*ACCW-1:0] i_arr_acc,    // array: sums
    output wire                  o_busy,       // a pass is in progress
    output wire                  o_done,       // r is loaded at this cycle's edge
    output reg  [ROWS*ACCW-1:0]  o_r_flat      // r[j] at [j*ACCW +: ACCW]
);

    // ==================================================================
    // Declarations
    // ==================================================================
    localparam integer KB = $clog2(TERMS);     // term counter bits

    reg  [KB-1:0] k;          // next term
    reg           issuing;    // terms 1..TERMS-1 still to issue
    reg           waiting;    // sums not yet back

    // word views (multiplexers over one index, not shifters)
    wire [MW-1:0] m_w [0:ROWS*TERMS-1];
    wire [VW-1:0] v_w [0:TERMS-1];
    genvar gi;
    generate
        for (gi = 0; gi < ROWS * TERMS; gi = gi + 1) begin : g_mw
            assign m_w[gi] = i_m_flat[gi*MW +: MW];
        end
        for (gi = 0; gi < TERMS; gi = gi + 1) begin : g_vw
            assign v_w[gi] = i_v_flat[gi*VW +: VW];
        end
    endgenerate

    // the term issued this cycle: 0 on i_start, else k
    wire [KB-1:0] kt = i_start ? {KB{1'b0}} : k;

    // lane j's operand: M[j][kt] (a TERMS-to-1 word multiplexer per lane)
    wire [MW-1:0] lane_b [0:LANES-1];
    generate
        for (gi = 0; gi < LANES; gi = gi + 1) begin : g_lane
            if (gi < ROWS) begin : g_v
                wire [MW-1:0] row [0:(1<<KB)-1];
                genvar gl;
                for (gl = 0; gl < (1 << KB); gl = gl + 1) begin : g_l
                    if (gl < TERMS) begin : g_t
                        assign row[gl] = m_w[gi*TERMS + gl];
                    end else begin : g_z
                        assign row[gl] = {MW{1'b0}};
                    end
                end
                assign lane_b[gi] = row[kt];
            end else begin : g_z
                assign lane_b[gi] = {MW{1'b0}};
            end
        end
    endgenerate

    wire last_term = (kt == TERMS[KB-1:0] - 1'b1);
    wire issue     = i_start || issuing;

    // ==================================================================
    // Term issue
    // ==================================================================
    integer j;
    always @(posedge i_clk) begin
        if (i_reset) begin
            issuing <= 1'b0;
            k       <= {KB{1'b0}};
        end else if (issue) begin
            k       <= kt + 1'b1;
            issuing <= !last_term;
        end
    end

    // ==================================================================
    // Array port: the term of this cycle, registered with OPT_ARR_REG
    // ==================================================================
    wire [LANES*MW-1:0] term_b;
    generate
        for (gi = 0; gi < LANES; gi = gi + 1) begin : g_tb
            assign term_b[gi*MW +: MW] = lane_b[gi];
        end
        if (OPT_ARR_REG != 0) begin : g_reg
            reg              q_valid, q_first, q_last;
            reg [VW-1:0]     q_a;
            reg [LANES*MW-1:0] q_b;
            always @(posedge i_clk) begin
                if (i_reset)
                    q_valid <= 1'b0;
                else
                    q_valid <= issue;
                q_first <= (kt == {KB{1'b0}});
                q_last  <= last_term;
                q_a     <= v_w[kt];
                q_b     <= term_b;
            end
            assign o_arr_valid = q_valid;
            assign o_arr_first = q_first;
            assign o_arr_last  = q_last;
            assign o_arr_a     = q_a;
            assign o_arr_b     = q_b;
        end else begin : g_comb
            assign o_arr_valid = issue;
            assign o_arr_first = (kt == {KB{1'b0}});
            assign o_arr_last  = last_term;
            assign o_arr_a     = v_w[kt];
            assign o_arr_b     = term_b;
        end
    endgenerate

    // ==================================================================
    // Result: r = base - sums (or i_load_flat on i_load)
    // ==================================================================
    assign o_done = (waiting && i_arr_valid) || i_load;
    assign o_busy = issuing || waiting || i_start;

    always @(posedge i_clk) begin
        if (i_reset)
            waiting <= 1'b0;
        else if (i_start)
            waiting <= 1'b1;
        else if (i_arr_valid)
            waiting <= 1'b0;
    end

    always @(posedge i_clk) begin
        for (j = 0; j < ROWS; j = j + 1) begin
            if (i_load)
                o_r_flat[j*ACCW +: ACCW] <= i_load_flat[j*ACCW +: ACCW];
            else if (waiting && i_arr_valid)
                o_r_flat[j*ACCW +: ACCW] <= i_neg
                    ? i_arr_acc[j*ACCW +: ACCW] - i_base_flat[j*ACCW +: ACCW]
                    : i_base_flat[j*ACCW +: ACCW] - i_arr_acc[j*ACCW +: ACCW];
        end
    end

    // lanes ROWS.. of the sums belong to no result
    generate
        if (LANES > ROWS) begin : g_unused
            /* verilator lint_off UNUSEDSIGNAL */
            wire unused_acc = ^i_arr_acc[LANES*ACCW-1:ROWS*ACCW];
            /* verilator lint_on UNUSEDSIGNAL */
        end
    endgenerate

`ifndef SYNTHESIS
    // ==================================================================
    // Contract checks (simulation): one pass at a time
    // ==================================================================
    always @(posedge i_clk) begin
        if (!i_reset && ((i_start && (issuing || waiting)) || (i_start && i_load))) begin
            $display("matvec_mac: i_start during a pass, or with i_load");
            $stop;
        end
    end
`endif

endmodule

`default_nettype wire
