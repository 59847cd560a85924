// core_sequencer.v: the datapath's sequencer: its state, its row, term
// and result counters, the pass count and the run flags.
//
// Purpose: steps the core through IDLE, P1, P2, INV (a pivot or q_j not
// positive, or P not finite: a breakdown, UNCERT without CERT, straight
// to OUT with x and P zero), when INV's pivot or
// variance tests failed the Newton step on P (six columns, each a pass
// with b = 0 whose residual's vector is P_fx's column, then NCP, which
// writes P' over P_fx when it is usable) and CERT (and, when the certificate fails, the rank proof's two
// passes: SINGULAR, or UNCERT and the passes below), then
// passes of RES, BLK, MV, DXS, UPD
// (at least ITERS; from pass ITERS - 1 on, until one passes the
// convergence test, at most ITERS_MAX), and OUT (ivisnav_core.v's
// header; the state codes
// are generated into core_states.vh), from the stages' handshakes. Every
// datapath stage is a module of its own; this one only decides when each
// runs: the counters it drives (o_row, o_term, o_result) index their work.
`default_nettype none

module core_sequencer #(
    parameter integer N      = 6,    // beacons (rows of H)
    parameter integer ITERS  = 3,    // solve passes always made (>= 1)
    parameter integer ITERS_MAX = 20, // the pass limit (>= ITERS, <= 255)
    parameter integer A_FRAC = 45,   // fraction bits of the refinement's A at A shift 0 (DXS's shift: A_FRAC + s)
    parameter integer RANK_T = 33,   // the rank proof's tolerance (core_cert.vh)
    parameter integer NEWTON_PASSES = 7, // passes a run with the Newton step gives back (core_cert.vh)
    parameter [39:0]  RANK_EMIN = {5'd10, 5'd9, 5'd8, 5'd7, 5'd6, 5'd5, 5'd5, 5'd4}, // E_MIN(s) at [5 s +: 5], s = 0..7 (core_cert.vh's RANK_E_MIN for this N)
    parameter integer CW     = 8     // counter width
) (
    input  wire              i_clk,          // clock
    input  wire              i_reset,        // synchronous, active high
    input  wire              i_start,        // one-cycle pulse: start a run
    input  wire              i_arr_valid,    // the MAC array has a row of sums
    input  wire              i_w_is_diag,    // W is diagonal now
    input  wire              i_e_done,       // the engine's INV finished
    input  wire              i_e_sing,       // ... with a failed pivot or variance test
    input  wire              i_e_nonpos,     // ... with a pivot or q_j not above +0
    input  wire              i_cert_done,    // the certificate's verdict is in (CERT)
    input  wire              i_cert_fail,    // ... not certified
    input  wire              i_p_nonfinite,  // P has a non-finite entry
    input  wire              i_pc_ready,     // P_fx's first steps are written
    input  wire signed [9:0] i_q_p,          // q_P
    input  wire [2:0]        i_a_shift,      // s, the run's A shift (A's fraction is A_FRAC + s)
    input  wire              i_mv_done,      // RES's or MV's sums are in
    input  wire              i_mv_busy,      // the matrix-vector stage runs (checks only)
    input  wire [2:0]        i_q_r_next,     // the residual's block exponent
    input  wire              i_dx_valid,     // DXS writes a dx this cycle
    input  wire              i_dx_sat,       // ... saturated
    input  wire              i_refused,      // the step guard refuses this step
    input  wire              i_converged,    // the step applied last converged (valid after UPD)
    input  wire [5:0]        i_x_new_sat,    // x + dx saturated, per channel
    input  wire              i_x_last,       // x_5's binary32 result is written
    input  wire [2:0]        i_dx_tag,       // the channel of DXS's result (i_dx_valid)
    input  wire              i_dx_neg,       // ... its sign
    input  wire [2:0]        i_seed_col,     // the rank proof's c (from the cycle after CERT's verdict)
    input  wire [5:0]        i_diag_len,     // ... the bit length of A[c][c] (a cycle later)
    input  wire [5:0]        i_len_m,        // the bit length of the last applied step's max |dx|
    output wire [3:0]        o_state,        // S_* (core_states.vh)
    output wire [CW-1:0]     o_row,          // issue counter: row
    output wire [CW-1:0]     o_term,         // issue counter: term
    output wire [CW-1:0]     o_result,       // result counter
    output wire [7:0]        o_pass,         // passes applied so far
    output wire              o_running,      // issuing terms / conversions this phase
    output wire              o_w_diag,       // this run's W is diagonal (latched at START)
    output wire              o_g_we,         // the array's sums are G's row o_result
    output wire              o_ab_we,        // ... [A | b]'s row o_result
    output wire              o_spec_out,     // this pass may be the last: convert x + dx in DXS
    output wire [2:0]        o_q_r,          // the residual's block exponent (BLK)
    output wire signed [11:0] o_dx_shift,    // DXS's sh + 48
    output wire              o_zero,         // x and P zero this run: SINGULAR, or a breakdown (UNCERT without CERT)
    output wire              o_mv_load,      // RES of pass 0: r = b << X_FRAC
    output wire              o_mv_start,     // start RES's or MV's terms
    output wire              o_null,         // the rank proof's passes: b = 0
    output wire              o_seed,         // ... the seed's load: r = e_c
    output wire              o_rank_test,    // ... the test pass (its step is not applied)
    output wire              o_x_clear,      // x = 0 after the rank proof (UNCERT) or a Newton column
    output wire              o_newt,         // the Newton step's passes (column o_term[2:0])
    output wire [2:0]        o_newt_rcol,    // ... the column whose residual is on the array
    output wire              o_newt_ok,      // the Newton step is usable (from its passes to CERT's verdict)
    input  wire              i_newt_bad,     // this cycle's dx makes the Newton step unusable
    output reg               o_busy,         // a run is in progress
    output reg               o_done,         // one-cycle pulse: results valid
    output reg  [4:0]        o_flags,        // {CERT, ILL_COND, OVERFLOW, SINGULAR, UNCERT}
    output reg  [7:0]        o_passes        // passes of the last run
);

    // ==================================================================
    // Parameter checks (elaboration stops at a missing module): the pass
    // counter and PASSES are 8 bits
    // ==================================================================
    generate
        if (ITERS < 1 || ITERS_MAX < ITERS || ITERS_MAX > 255) begin : g_bad_iters
            core_sequencer_needs_1_le_ITERS_le_ITERS_MAX_le_255 u_bad ();
        end
    endgenerate

    // ==================================================================
    // Declarations (the names ivisnav_core.v's header uses)
    // ==================================================================
    `include "core_states.vh"
    localparam integer  NM1_I = N - 1;
    localparam [CW-1:0] NM1   = NM1_I[CW-1:0];          // last row / term index
    localparam [CW-1:0] C5    = 8'd5;
    localparam [CW-1:0] C6    = 8'd6;
    reg  [3:0]    state;
    reg  [CW-1:0] ci, ck;          // issue counters (row, term)
    reg  [CW-1:0] cr;              // result counter
    reg  [7:0]    pass;
    reg           running;         // issuing terms / conversions this phase
    reg           w_diag;          // W is diagonal this run
    reg           g_phase;         // the first N sums of a run are G's rows
    reg  [2:0]    q_r;
    reg  signed [11:0] dxs_u;      // sh + 48
    reg           flag_zero;       // x and P zero: SINGULAR (with CERT) or a breakdown (UNCERT without CERT)
    reg           flag_ovf, flag_ill, flag_cert, flag_uncert;
    reg           null_q;          // b = 0 passes: the rank proof's (the seed, then the test: null_t) and the Newton step's
    reg           null_t;          // ... a test pass: the rank proof's second, or a Newton column's (a register of its own, off the guard's path)
    reg           null_bad;        // the test pass's lane c saturated negative; from the Newton step to CERT's verdict: the step is unusable
    reg           newt;            // the Newton step's passes (its column: ck)
    reg           newt_go;         // ... column 0's residual not started yet (it waits for PC)
    reg  [2:0]    newt_rc;         // ... the column of the residual on the array
    reg           x_clear;         // x = 0 (the rank proof's end, UNCERT)
    reg           conv_check;      // RES's first cycle: stop if the step converged
    reg           lim_check;       // OUT's first cycle: the pass limit, flag unless converged
    assign o_state    = state;
    assign o_row      = ci;
    assign o_term     = ck;
    assign o_result   = cr;
    assign o_pass     = pass;
    assign o_running  = running;
    assign o_w_diag   = w_diag;
    assign o_q_r      = q_r;
    assign o_dx_shift = dxs_u;
    assign o_zero     = flag_zero;

    // P2 issues right after P1's last term, so G's last rows come out of
    // the array while P2 runs: the first N sums of a run are G's rows
    // (g_phase), the next 6 [A | b]'s
    assign o_g_we      = g_phase && i_arr_valid;
    assign o_ab_we     = (state == S_P2) && i_arr_valid && !g_phase;
    // from pass ITERS - 1 on a pass may end the run (its x + dx is
    // converted speculatively in DXS); the pass limit's last pass ends it
    // (final_pass, below)
    assign o_spec_out = !null_q && (pass + 8'd1 >= ITERS[7:0]);
    wire g_we       = o_g_we;
    wire ab_we      = o_ab_we;
    wire may_stop   = o_spec_out;
    // after the Newton step (every run with CERT) its passes count against
    // the limit too: max(ITERS, ITERS_MAX - NEWTON_PASSES), and after
    // UNCERT two fewer, the rank proof's two passes (only UNCERT with CERT
    // meets this limit: a breakdown, UNCERT without CERT, makes no pass;
    // with ITERS <= ITERS_MAX - NEWTON_PASSES - 2 no UNCERT run is longer
    // than a certified one at its limit)
    localparam integer NMAX_I  = (ITERS_MAX - NEWTON_PASSES > ITERS) ? ITERS_MAX - NEWTON_PASSES : ITERS;
    localparam integer NUMAX_I = (ITERS_MAX - NEWTON_PASSES - 2 > ITERS) ? ITERS_MAX - NEWTON_PASSES - 2 : ITERS;
    localparam [7:0]   NMAX    = NMAX_I[7:0];
    localparam [7:0]   NUMAX   = NUMAX_I[7:0];
    wire final_pass = flag_uncert ? (pass + 8'd1 == NUMAX)
                    : flag_cert   ? (pass + 8'd1 == NMAX) : (pass + 8'd1 == ITERS_MAX[7:0]);

    // ==================================================================
    // The rank proof (docs/numerics.md, "The rank proof"; core_model::
    // rank_deficient): with E = L(A_cc) - 1 - RANK_T and Lz the bit length
    // of the seed's max |z| (the seed pass's len_m), the test pass's DXS
    // scales its sums at sh + 48 = K = E + 2 Lz - 4 - 8 q_r, and the run is
    // proved rank deficient when lane c did not saturate negative, 6 + 8
    // q_r <= E + Lz and E >= E_MIN(s) (7 delta <= 2^(E - 1))
    // ==================================================================
    wire null_seed = null_q && !null_t;
    wire null_test = null_q && null_t;
    // E_MIN(s): the smallest E with 7 delta <= 2^(E - 1), generated from
    // core_model::rank_e_min into core_cert.vh (RANK_E_MIN) and passed in
    // for this N (RANK_EMIN)
    localparam [4:0] EM0 = RANK_EMIN[0*5 +: 5], EM1 = RANK_EMIN[1*5 +: 5];
    localparam [4:0] EM2 = RANK_EMIN[2*5 +: 5], EM3 = RANK_EMIN[3*5 +: 5];
    localparam [4:0] EM4 = RANK_EMIN[4*5 +: 5], EM5 = RANK_EMIN[5*5 +: 5];
    localparam [4:0] EM6 = RANK_EMIN[6*5 +: 5], EM7 = RANK_EMIN[7*5 +: 5];
    reg signed [11:0] emin_s;
    always @(*) begin
        case (i_a_shift)
        3'd0: emin_s = {7'd0, EM0};
        3'd1: emin_s = {7'd0, EM1};
        3'd2: emin_s = {7'd0, EM2};
        3'd3: emin_s = {7'd0, EM3};
        3'd4: emin_s = {7'd0, EM4};
        3'd5: emin_s = {7'd0, EM5};
        3'd6: emin_s = {7'd0, EM6};
        default: emin_s = {7'd0, EM7};
        endcase
    end
    localparam integer RT1_I = RANK_T + 1;
    localparam [11:0]  RT1   = RT1_I[11:0];
    wire signed [11:0] rank_e  = $signed({6'd0, i_diag_len}) - $signed(RT1);
    wire signed [11:0] rank_lz = $signed({6'd0, i_len_m});
    wire signed [11:0] rank_k  = rank_e + (rank_lz <<< 1) - 12'sd4 - $signed({6'd0, q_r, 3'b000});
    wire rank_proved = !null_bad
                    && ($signed({6'd0, q_r, 3'b000}) + 12'sd6 <= rank_e + rank_lz)
                    && (rank_e >= emin_s);
    assign o_null      = null_q;
    assign o_seed      = null_seed && (state == S_RES);
    assign o_rank_test = null_test;
    assign o_x_clear   = x_clear;
    assign o_newt      = newt;
    assign o_newt_rcol = newt_rc;
    assign o_newt_ok   = !null_bad;

    // ==================================================================
    // Register logic
    // ==================================================================
    always @(posedge i_clk) begin
        if (i_reset) begin
            state   <= S_IDLE;
            o_busy  <= 1'b0;
            o_done  <= 1'b0;
            running <= 1'b0;
            o_flags  <= 5'd0;
            o_passes <= 8'd0;
            null_q   <= 1'b0;
            newt     <= 1'b0;
            newt_go  <= 1'b0;
            x_clear  <= 1'b0;
            g_phase  <= 1'b0;
            conv_check <= 1'b0;
            lim_check  <= 1'b0;
        end else begin
            o_done  <= 1'b0;
            x_clear <= 1'b0;

            // G's rows, captured in P1 and (the last 5) in P2
            if (g_we) begin
                if (cr == NM1) begin
                    cr      <= 0;
                    g_phase <= 1'b0;
                end else begin
                    cr <= cr + 1;
                end
            end

            case (state)
            // ----------------------------------------------------------
            S_IDLE: if (i_start) begin
                o_busy    <= 1'b1;
                state     <= S_P1;
                running   <= 1'b1;
                ci <= 0; ck <= 0; cr <= 0;
                w_diag    <= i_w_is_diag;
                g_phase   <= 1'b1;
                pass      <= 8'd0;
                flag_zero <= 1'b0;
                flag_ovf  <= 1'b0;
                flag_ill  <= 1'b0;
                flag_cert <= 1'b0;
                flag_uncert <= 1'b0;
                null_q    <= 1'b0;
                newt      <= 1'b0;
                conv_check <= 1'b0;
                lim_check  <= 1'b0;
            end
            // ----------------------------------------------------------
            // P1: row i of G, term k: a = W[i][k], b_c = [H | y][k][c]
            // (diagonal W: the single term k = i per row)
            // (P1 issues every cycle until it hands over to P2; running,
            // set by START, stays set for P2)
            S_P1: begin
                // (the term itself: the m_* wires, above)
                if (w_diag || ck == NM1) begin
                    ck <= w_diag ? ci + 1 : 8'd0;
                    ci <= ci + 1;
                    // the last term: P2 issues from the next cycle (its
                    // term i reads G's row i, captured 4 cycles after
                    // its last term: N >= 6 makes that in time)
                    if (ci == NM1) begin
                        ci <= 0; ck <= 0;
                        state <= S_P2;
                    end
                end else begin
                    ck <= ck + 1;
                end
            end
            // ----------------------------------------------------------
            // P2: row j of [A | b], term i: a = H[i][j], b_c = G[i][c]
            S_P2: begin
                if (running) begin
                    // (the term itself: the m_* wires, above)
                    if (ck == NM1) begin
                        ck <= 0;
                        ci <= ci + 1;
                        if (ci == C5) running <= 1'b0;
                    end else begin
                        ck <= ck + 1;
                    end
                end
                if (ab_we) begin
                    cr <= cr + 1;          // rows captured (the loads read them)
                    if (cr == C5)
                        state <= S_INV;
                end
            end
            // ----------------------------------------------------------
            // INV: the engine has run since the first load (during P2);
            // the loads of the last rows go on meanwhile (u_aload)
            S_INV: if (i_e_done) begin
                // a pivot or q_j not positive, or a non-finite P entry
                // (E_max = 255, which cannot be scaled): binary32 broke
                // down, which proves nothing of A's rank: UNCERT without
                // CERT, x and P zero
                if (i_e_nonpos || i_p_nonfinite) begin
                    flag_zero   <= 1'b1;
                    flag_uncert <= 1'b1;
                    state       <= S_OUT;
                    running     <= 1'b1;
                    ci <= 0; cr <= 0;
                end else if (i_e_sing) begin
                    // a failed pivot or variance test: the Newton step,
                    // column 0's b = 0 pass (u_pcol takes q_P and issues
                    // PC's step 0 now; the residual, whose vector is P_fx's
                    // column 0, waits for it), then CERT
                    flag_cert <= 1'b1;
                    state     <= S_RES;
                    running   <= 1'b1;
                    ci <= 0; ck <= 0; cr <= 0;
                    newt      <= 1'b1;
                    newt_go   <= 1'b1;
                    newt_rc   <= 3'd0;
                    null_q    <= 1'b1;
                    null_t    <= 1'b1;
                    null_bad  <= 1'b0;
                end else begin
                    state   <= S_RES;
                    running <= 1'b1;
                    ci <= 0; ck <= 0; cr <= 0;
                    // (u_pcol takes q_P and issues PC's step 0 now)
                end
            end
            // ----------------------------------------------------------
            // NCP: the Newton step's P' over P_fx, step ci (words 3 ci ..
            // 3 ci + 2) a cycle, when it is usable (u_newt's reads, PC's
            // write port); then CERT, whose first column starts at once
            S_NCP: begin
                if (ci == C6) begin
                    state   <= S_CERT;
                    running <= 1'b1;
                    ci      <= 0;
                end else begin
                    ci <= ci + 1;
                end
            end
            // ----------------------------------------------------------
            // CERT: column ci of 2^S I - A P_fx on the array (u_mv; column
            // 0 once PC has written the columns of P_fx it reads first, as
            // MV), each started in the cycle after the last one's sums
            // came; u_cert reads each column's sums in the next 6 cycles
            // and gives its verdict after the sixth: pass 0, or (failed)
            // the rank proof's seed pass
            S_CERT: begin
                if (running && (ci != 0 || i_pc_ready)) running <= 1'b0;
                if (i_mv_done && ci != C5) begin
                    ci      <= ci + 1;
                    running <= 1'b1;
                end
                if (i_cert_done) begin
                    // passed: pass 0; failed: the rank proof's seed pass
                    // (u_rank takes c now), then its test pass
                    running <= 1'b1;
                    ci <= 0; ck <= 0; cr <= 0;
                    state   <= S_RES;
                    if (i_cert_fail) begin
                        null_q   <= 1'b1;
                        null_t   <= 1'b0;
                        null_bad <= 1'b0;
                    end
                end
            end
            // ----------------------------------------------------------
            // RES: r_j = (b_j << XF) - sum_l A[j][l] x_l; pass 0 has x = 0
            // In its first cycle after a pass that may stop the run, a
            // converged step ends it: OUT waits for the x conversions
            // started in DXS, and the residual is abandoned (its sums land
            // in OUT, unread; they come 3 cycles in, never in this cycle)
            S_RES: begin
                // pass 0: mv_load (r = b << XF) this cycle; later passes:
                // the residual started in DXS; wait for its sums. The
                // Newton step's column 0: its residual starts here once PC
                // has written P_fx's first steps (newt_go)
                running    <= 1'b0;
                conv_check <= 1'b0;
                if (i_pc_ready) newt_go <= 1'b0;
                if (conv_check && i_converged) begin
                    ci    <= C6;
                    state <= S_OUT;
                end else if (i_mv_done) begin
                    state <= S_BLK;
                end
            end
            // ----------------------------------------------------------
            // BLK: q_r (OR of the residuals, leading zeros); MV rounds r
            // to r_blk at q_r as it reads it
            S_BLK: begin
                q_r     <= i_q_r_next;
                // the Newton step: this column's residual is in, so the
                // vector's column moves on to the next one, whose residual
                // starts in this column's DXS (its term 0 is read then)
                if (newt) newt_rc <= ck[2:0] + 3'd1;
                state   <= S_MV;
                running <= 1'b1;
            end
            // ----------------------------------------------------------
            // MV: acc = P_fx r_blk on the array (mv_start once PC is PC_K
            // steps in: the rest of P_fx is written while MV reads it)
            S_MV: begin
                if (i_pc_ready) running <= 1'b0;
                // DXS's shift: sh + 48 = A_FRAC + s + 8 (q_P - q_r) + 48;
                // the rank proof's seed 48 (sh = 0), its test K
                if (null_seed)
                    dxs_u <= 12'sd48;
                else if (null_test && !newt)
                    dxs_u <= rank_k;
                else
                    dxs_u <= $signed(A_FRAC[11:0] + 12'd48)
                           + $signed({9'd0, i_a_shift})
                           + $signed({{2{i_q_p[9]}}, i_q_p} <<< 3)
                           - $signed({6'd0, q_r, 3'b000});
                if (i_mv_done) begin       // (u_xupd restarts its maxima)
                    state    <= S_DXS;
                    running  <= 1'b1;
                    ci <= 0; cr <= 0;
                end
            end
            // ----------------------------------------------------------
            // DXS: dx_j, one per cycle through u_dxs's two stages;
            // running maxima of |dx| and |x|
            S_DXS: begin
                if (running) begin       // acc_ci into u_dxs (dxs_issue)
                    ci <= ci + 1;
                    if (ci == C5) running <= 1'b0;
                end
                if (i_dx_valid) begin        // (u_xupd writes dx and its maxima)
                    // (the rank proof's passes raise no OVERFLOW: their
                    // test reads lane c's saturation)
                    if (i_dx_sat && !null_q) flag_ovf <= 1'b1;
                    if (null_test && !newt && i_dx_tag == i_seed_col && i_dx_sat && i_dx_neg)
                        null_bad <= 1'b1;
                    // (the Newton step's verdict: u_newt's test of this dx)
                    if (i_newt_bad)
                        null_bad <= 1'b1;
                    if (cr == C5) begin
                        cr <= 0;
                        state <= S_UPD;
                    end else begin
                        cr <= cr + 1;
                    end
                end
            end
            // ----------------------------------------------------------
            // UPD: the guard, then x = x + dx (saturating). The next pass's
            // residual is already on the array (started in DXS with x_new,
            // unless this is the final pass); a i_refused step abandons it
            // (its sums land in OUT, unread). The convergence verdict on
            // the step applied here comes in the next cycle (RES's first,
            // or OUT's first after the final pass)
            S_UPD: begin
                running <= 1'b1;
                ci <= 0; cr <= 0;
                if (!newt) ck <= 0;            // (the Newton step's column)
                // (the rank proof's seed pass takes the applied branch: pass
                // 0 is never refused; null_t, a register, tells the test
                // pass, so that the guard's verdict meets one select more
                // in front of pass, not a compare)
                if (null_test && newt) begin
                    // a Newton column's b = 0 pass: its P' words are
                    // written (u_newt), its step is not applied (x stays
                    // 0); the next column's pass, whose residual started
                    // in DXS, or after the last NCP
                    pass    <= 8'd0;
                    x_clear <= 1'b1;
                    if (ck == C5) begin
                        newt    <= 1'b0;
                        null_q  <= 1'b0;
                        null_t  <= 1'b0;
                        state   <= S_NCP;
                        running <= 1'b0;
                    end else begin
                        ck    <= ck + 1;
                        state <= S_RES;
                    end
                end else if (null_test) begin
                    // the step is not applied (u_xupd); the verdict
                    null_q <= 1'b0;
                    pass   <= 8'd0;
                    if (rank_proved) begin
                        flag_zero <= 1'b1;
                        state     <= S_OUT;
                    end else begin
                        flag_uncert <= 1'b1;
                        x_clear     <= 1'b1;
                        state       <= S_RES;
                    end
                end else if (i_refused) begin
                    flag_ill <= 1'b1;
                    state    <= S_OUT;
                end else begin
                    // (u_xupd takes x = x_new; the seed pass: x = z, and the
                    // test pass's residual is already on the array)
                    if (|i_x_new_sat) flag_ovf <= 1'b1;
                    pass     <= pass + 8'd1;
                    if (null_seed) null_t <= 1'b1;
                    if (final_pass && !null_q) begin
                        running   <= 1'b0;     // x is being converted (u_xout)
                        ci        <= C6;
                        state     <= S_OUT;
                        lim_check <= 1'b1;
                    end else begin
                        state      <= S_RES;
                        conv_check <= may_stop;
                    end
                end
            end
            // ----------------------------------------------------------
            // OUT: x to binary32. After an applied last pass the conversions
            // are already in flight (u_xout): wait for them (3 cycles after
            // UPD: 3 in OUT after the final pass, 2 after a converged step,
            // whose verdict took RES's first cycle).
            // Otherwise (no answer, a i_refused step) 6 conversions of x, also
            // with no answer (10 cycles). P was collected during INV; zeros
            // with no answer (SINGULAR, or UNCERT without CERT)
            S_OUT: begin
                // the pass limit reached without convergence: ILL_COND,
                // x the last iterate
                lim_check <= 1'b0;
                if (lim_check && !i_converged) flag_ill <= 1'b1;
                if (running) begin       // x_ci into u_xout
                    if (ci == C5) running <= 1'b0;
                    ci <= ci + 1;
                end
                // DONE with the edge that writes the last x (every path
                // into OUT has its six conversions in flight or to issue)
                if (!running && ci >= C6 && i_x_last) begin
                    o_flags  <= {flag_cert, flag_ill, flag_ovf, flag_zero && flag_cert, flag_uncert};
                    o_passes <= pass;
                    o_done   <= 1'b1;
                    o_busy   <= 1'b0;
                    state    <= S_IDLE;
                end
            end
            default: state <= S_IDLE;
            endcase
        end
    end


`ifndef SYNTHESIS
    // ==================================================================
    // Simulation checks of the overlaps (A's loads and P_fx: u_aload and
    // u_pcol check their own)
    // ==================================================================
    always @(posedge i_clk) begin
        // P2's term i reads G's row i: it must have been captured
        if (!i_reset && state == S_P2 && running && g_phase && ck >= cr) begin
            $display("core_sequencer: P2 reads row %0d of G before its capture", ck);
            $stop;
        end
        // an abandoned speculative residual (a refused step) has left the
        // array before the next run needs it
        if (!i_reset && state == S_IDLE && i_start && i_mv_busy) begin
            $display("core_sequencer: start while the residual stage is busy");
            $stop;
        end
    end
`endif

    // matrix-vector stage control: RES loads r = b (pass 0, not in the
    // Newton step); DXS starts the next pass's residual in its 3rd cycle
    // (term l reads x_new[l] in DXS cycle 2 + l, the cycle whose closing
    // edge writes dx_l: x_new takes it from DXS's last stage), unless this
    // is the final pass, and in the Newton step the next column's (its
    // vector is P_fx's column newt_rc, which does not wait for dx); the
    // Newton step's column 0 starts its residual in RES once PC has
    // written P_fx's first steps (newt_go, pc_ready); MV starts the
    // correction once PC has written the columns of P_fx it reads first
    // (pc_ready), and so does CERT its first column
    assign o_mv_load  = (state == S_RES) && (pass == 8'd0) && !newt;
    assign o_mv_start = ((state == S_DXS) && running && (ci == 8'd2)
                         && (null_q ? (null_seed || (newt && ck != C5)) : !final_pass))
                   || ((state == S_RES) && newt_go && i_pc_ready)
                   || ((state == S_MV) && running && i_pc_ready)
                   || ((state == S_CERT) && running && (ci != 8'd0 || i_pc_ready));

endmodule

`default_nettype wire
