// ivisnav_core.v: the iVisNav weighted least-squares datapath.
//
// Purpose: from H (N x 6), W (N x N, symmetric) and y (N), all Q1.31 and
// read through a read port in P1 and P2 (row i, term k: H's row k, W[i][k]
// and y[k] in the same cycle; regs_input_bank in the full core),
// computes x = (H^T W H)^-1 H^T W y and P = (H^T W H)^-1 as binary32, with
// the arithmetic of docs/numerics.md ("The core"), bit for bit equal to
// harness/model/src/model/core_model/:
//   P1   G = W [H | y]              mac_array, exact, rounded half up to 48 b
//                                   (diagonal W: one term per row)
//   P2   [A | b] = H^T G            transpose (H^T by addressing) into
//                                   mac_array, exact, rounded half up to 48 b
//        A -> binary32              fix2fp, loaded into the engine row by
//                                   row at a fixed cadence, while INV runs
//   INV  P = A^-1 (LDL^T)           fpe, program INV (started with the first
//                                   load, during P2); a pivot or q_j not
//                                   positive, or P not finite -> UNCERT
//                                   without CERT (binary32 broke down: no
//                                   answer); P collected as it is written
//   PC   P -> block fixed point     fp2fix, byte-granular scale q_P (runs
//                                   behind pass 0's RES and BLK, or CERT)
//   CERT |I - A_img P~|_inf < 1     only when a pivot or variance test
//                                   failed: 2^S I - A P_fx column by column
//                                   (matvec_mac on mac_array, exact, A on
//                                   the lanes, P_fx's column the vector),
//                                   each row's bounded sum over the
//                                   columns (core_cert_check);
//                                   not certified -> the rank proof:
//                                   two passes below (a seed x = P_fx
//                                   e_c, then r = -A x and lane c of
//                                   P_fx r_blk: a Rayleigh quotient,
//                                   core_rank_seed and the sequencer);
//                                   proved -> SINGULAR, else UNCERT and
//                                   the passes below from x = 0
//   then passes (ITERS at least, then until one converges, ITERS_MAX at
//   most) of
//   RES  r = (b << XF) - A x        matvec_mac on mac_array, exact
//                                   (x = 0 on pass 0: r = b << XF)
//   BLK  r -> block fixed point     scale q_r; r rounded half up to 48 b
//                                   as MV reads it
//   MV   acc = P r                  matvec_mac on mac_array, exact
//   DXS  dx = acc 2^-sh             rounded half up; saturation -> OVERFLOW
//                                   (not in the rank proof's passes)
//   UPD  guard, x += dx             refused step -> ILL_CONDITIONED (the
//                                   next pass's RES starts during DXS);
//                                   from pass ITERS - 1 on, the convergence
//                                   test (the next cycle) may end the run;
//                                   the pass limit without it -> ILL_COND
//   OUT  x -> binary32              fix2fp; x and P zero if SINGULAR or
//                                   UNCERT without CERT
// o_done pulses with the results; they stay valid until the next start.
// This file is the wiring: core_sequencer steps through the states above,
// and each stage is a core_* module of its own (docs/architecture.md,
// "Datapath").
`default_nettype none

module ivisnav_core #(
    parameter integer N     = 6,   // beacons (rows of H), 6..16
    parameter integer ITERS = 3,   // solve passes always made (1..ITERS_MAX)
    parameter integer ITERS_MAX = 20, // the pass limit (ITERS..255)
    parameter integer X_INT = 12   // integer bits of the x format (sign excluded)
) (
    input  wire               i_clk,      // clock
    input  wire               i_reset,    // synchronous, active high
    input  wire               i_start,    // one-cycle pulse: start a run
    output wire [7:0]         o_in_row,   // the read of H, W and y: row i ...
    output wire [7:0]         o_in_term,  // ... and term k (the words come back in this cycle)
    input  wire [6*32-1:0]    i_in_h,     // H[k][j] at [j*32 +: 32]
    input  wire [31:0]        i_in_w,     // W[i][k] (W symmetric)
    input  wire [31:0]        i_in_y,     // y[k]
    input  wire               i_in_w_diag,// every word of W above the diagonal is zero
    output wire               o_busy,     // a run is in progress
    output wire               o_done,     // one-cycle pulse: results valid
    output wire               o_inputs_free, // H, W, y read for this run: from P2's end to o_done
    output wire [6*32-1:0]    o_x_flat,   // x[j] (binary32) at [j*32 +: 32]
    output wire [21*32-1:0]   o_p_flat,   // P upper triangle, row-major
    output wire [4:0]         o_flags,    // {CERT, ILL_COND, OVERFLOW, SINGULAR, UNCERT}
    output wire [7:0]         o_passes,   // solve passes applied
    output wire [3:0]         o_state     // sequencer state (debug, coverage)
);

    // the engine's register layout, INV's start address and its load
    // cadence: generated from harness/model/src/engine/fpe/ with the ROM
    `include "fpe_layout.vh"

    // the sequencer's state codes (S_IDLE .. S_OUT), generated from
    // core_model::SEQUENCER_STATES
    `include "core_states.vh"

    // the refinement's A format (A_EXT) and the sums' width (RES_W), the
    // certificate's margin, granularity and range (CERT_KA, CERT_LSB,
    // CERT_S_MAX), generated from core_model
    `include "core_cert.vh"

    // ==================================================================
    // Formats (docs/numerics.md): 48-bit G and x words; A and b 48-bit for
    // the engine, 48 + A_EXT bits for the refinement
    // ==================================================================
    localparam integer G_INT  = $clog2(N + 1);          // |G| <= N
    localparam integer A_INT  = $clog2(N * N + 1);      // |A|, |b| <= N^2
    localparam integer G_FRAC = 47 - G_INT;
    localparam integer A_FRAC = 47 - A_INT;
    localparam integer X_FRAC = 47 - X_INT;
    localparam integer WA     = 48 + A_EXT;             // the refinement's A and b words
    localparam integer RW     = RES_W;                  // residual / accumulator width
    localparam integer G_SH   = 62 - G_FRAC;            // W*M products carry 62 fraction bits
    localparam integer A_SH   = 31 + G_FRAC - A_FRAC;   // H*G products carry 31+G_FRAC
    localparam integer NC     = 7;                      // array columns: [H | y]
    localparam integer CW     = 8;                      // counter width

    // ==================================================================
    // Parameter check (elaboration stops at a missing module): N within
    // the rows of core_cert.vh's RANK_E_MIN table (and the register map's)
    // ==================================================================
    generate
        if (N < 6 || N > 16) begin : g_bad_n
            ivisnav_core_parameter_N_must_be_6_to_16 u_bad ();
        end
    endgenerate

    // the sequencer's state and counters (core_sequencer)
    wire [3:0]    state;
    wire [CW-1:0] ci, ck;          // issue counters (row, term)
    wire [CW-1:0] cr;              // result counter
    wire [7:0]    pass;
    wire          running;         // issuing terms / conversions this phase
    wire          g_we, ab_we;     // the array's sums are G's / [A | b]'s row cr
    wire          spec_out;
    wire          flag_zero;       // x and P zero this run: SINGULAR, or a breakdown (UNCERT without CERT)
    wire          rank_null;       // the rank proof's passes (b = 0)
    wire          rank_seed;       // ... its seed's load (r = e_c)
    wire          rank_test;       // ... its test pass
    wire          x_clear;         // x = 0 after the rank proof or a Newton column
    wire          newt;            // the Newton step's passes (column ck[2:0])
    wire [2:0]    newt_rcol;       // ... the column of the residual on the array
    wire          newt_ok;         // ... its P' is usable
    wire          newt_bad;        // ... this cycle's dx makes it unusable
    wire [3*48-1:0] newt_step_flat;// ... P' words 3 ci .. 3 ci + 2 (NCP)
    wire [2:0]    rank_c;          // ... its seed's coordinate
    wire [5:0]    rank_len;        // ... the bit length of A[c][c]
    wire [5:0]    len_m;           // the last applied step's max |dx|, bit length

    // ------------------------------------------------------------------
    // Words shared by the stages
    // ------------------------------------------------------------------
    wire [N*NC*48-1:0] g_flat;     // G[i][c] at word NC i + c; P_fx in words 0..20
    wire [6*NC*WA-1:0] ab_flat;    // [A | b][j][l] at word NC j + l (l = 6 is b), after NORM
    wire [6*48-1:0] x_flat;        // x (core_x_update)
    wire [6*48-1:0] x_new_flat;    // x + dx, saturated
    wire [5:0]      x_new_sat;
    wire [RW-1:0]   r [0:5];       // the residual, held by matvec_mac

    genvar gi;
    wire w_diag;                   // W is diagonal this run (latched at START)

    // ==================================================================
    // MAC array
    // ==================================================================
    // the sequencer's terms (P1, P2), presented to the array's operand
    // registers in the cycle they are read (below, after the selection
    // networks)
    wire           m_valid, m_first, m_last;
    wire [47:0]    m_a;
    wire [NC*48-1:0] m_b;          // (48-bit words: sign-extended to the array's WA)
    wire [NC*WA-1:0] m_b_w;
    wire           m_ovalid;
    wire [NC*RW-1:0] m_acc;

    // the array's users: the sequencer (P1, P2: m_*) and the residual
    // stage (RES: mv_*), never at once
    wire             mv_av, mv_af, mv_al;
    wire [47:0]      mv_a;
    wire [NC*WA-1:0] mv_b;
    wire             arr_valid = m_valid || mv_av;
    wire             arr_first = mv_av ? mv_af : m_first;
    wire             arr_last  = mv_av ? mv_al : m_last;
    wire [47:0]      arr_a     = mv_av ? mv_a  : m_a;
    wire [NC*WA-1:0] arr_b     = mv_av ? mv_b  : m_b_w;
    genvar gw;
    generate
        for (gw = 0; gw < NC; gw = gw + 1) begin : g_mbw
            assign m_b_w[gw*WA +: WA] = {{(WA-48){m_b[gw*48+47]}}, m_b[gw*48 +: 48]};
        end
    endgenerate

    // (the b port's 52 bits are three 17-bit pieces, as 48 are: the same
    // DSP48E1s per element)
    mac_array #(.COLS(NC), .AW(48), .BW(WA), .ACCW(RW)) u_array (
        .i_clk(i_clk), .i_reset(i_reset), .i_valid(arr_valid), .i_first(arr_first),
        .i_last(arr_last), .i_a(arr_a), .i_b(arr_b), .o_valid(m_ovalid), .o_acc(m_acc));

    // ------------------------------------------------------------------
    // Row captures of P1 (G) and P2 ([A | b]), rounded half up; G's first
    // 21 words also hold P_fx after INV (core_row_store.v)
    // ------------------------------------------------------------------
    // PC converts PC_LANES entries of P per cycle on as many fp2fix units
    // (core_model::latency: PC_STEPS + 4 cycles). Each lane costs about 175
    // FF; seven lanes (4 cycles less) measured 15329 FF, above the paper's
    // 14968, so three it is
    localparam integer PC_LANES = 3;
    // Pass 0's MV starts before PC has written all of P_fx: u_pcol's
    // o_ready tells when (core_p_collect.v)
    wire        pc_wb;                  // PC results this cycle (step pc_wb_step)
    wire [2:0]  pc_wb_step;
    wire [PC_LANES*48-1:0] pc_wb_flat;
    // NORM: once the engine's loads have read A's words (a_walk_done),
    // [A | b] is rounded again at the run's A shift a_shift (43 cycles, in
    // INV's shadow: RES and CERT read it after INV)
    // (the engine's loads and NORM read [A | b]'s stored words through one
    // word multiplexer, ab_x[ab_idx]: the loads until their last read, NORM
    // from the cycle after)
    localparam integer SH_MAX = 6;             // the largest A shift (core_model::A_SHIFT_MAX)
    localparam integer ABW    = 49 + SH_MAX + A_EXT; // a stored word {R, d}
    wire       a_walk_done;
    wire [2:0] a_shift;
    wire       norm_busy;
    wire [5:0] norm_idx;
    wire [6*NC*ABW-1:0] ab_wide;
    wire [ABW-1:0]      ab_x [0:6*NC-1];
    wire [5:0]          qa_idx;
    wire [5:0]          ab_idx = norm_busy ? norm_idx : qa_idx;
    wire [ABW-1:0]      ab_sel = ab_x[ab_idx];
    core_row_store #(.N(N), .NC(NC), .RW(RW), .G_SH(G_SH), .A_SH(A_SH), .SH_MAX(SH_MAX),
        .A_EXT(A_EXT), .LANES(PC_LANES)) u_rows (.i_clk(i_clk), .i_acc(m_acc), .i_g_we(g_we), .i_ab_we(ab_we),
        .i_row(cr), .i_pfx_we(pc_wb || ((state == S_NCP) && newt_ok)),
        .i_pfx_step((state == S_NCP) ? ci[2:0] : pc_wb_step),
        .i_pfx((state == S_NCP) ? newt_step_flat : pc_wb_flat),
        .i_reset(i_reset), .i_norm(a_walk_done), .o_norm_idx(norm_idx),
        .i_norm_word(ab_sel), .o_g_flat(g_flat), .o_ab_flat(ab_flat),
        .o_ab_wide(ab_wide), .o_shift(a_shift), .o_norm_busy(norm_busy));
    generate
        for (gi = 0; gi < 6 * NC; gi = gi + 1) begin : g_abw
            assign ab_x[gi] = ab_wide[gi*ABW +: ABW];
        end
    endgenerate

    // ------------------------------------------------------------------
    // The sequencer's terms: P1 row ci, term ck (a = W[ci][ck], b = [H |
    // y][ck]; a diagonal W: ck = ci only); P2 row ci, term ck (a =
    // H[ck][ci], b = G[ck])
    // ------------------------------------------------------------------
    core_p1p2_terms #(.N(N), .NC(NC), .CW(CW)) u_terms (.o_in_row(o_in_row),
        .o_in_term(o_in_term), .i_in_h(i_in_h), .i_in_w(i_in_w), .i_in_y(i_in_y), .i_g_flat(g_flat),
        .i_p1(state == S_P1), .i_p2((state == S_P2) && running), .i_w_diag(w_diag),
        .i_row(ci), .i_term(ck), .o_valid(m_valid), .o_first(m_first), .o_last(m_last),
        .o_a(m_a), .o_b(m_b));

    // DXS's result: with dxs_v2 it writes dx[dxs_tag2] = dxs_r at this
    // cycle's edge
    wire        dxs_v2;
    wire [2:0]  dxs_tag2;
    wire [47:0] dxs_r;

    // ==================================================================
    // RES (r = (b << X_FRAC) - A x_new) and MV (acc = P_fx r_blk) on the
    // array; r holds the residual until MV's sums replace it
    // ==================================================================
    wire              mv_start, mv_load, mv_done;
    wire [6*RW-1:0]   mv_r;
    wire [6*48-1:0]   r_blk_flat;
    /* verilator lint_off UNUSEDSIGNAL */
    wire              mv_busy;     // only the simulation checks read it
    /* verilator lint_on UNUSEDSIGNAL */
    wire [(RW+7)/8-1:0] cert_s_hi; // CERT's S = 8 q_P + A_FRAC + A_EXT + s as one-hots of
    wire [7:0]        cert_s_lo;   // S >> 3 and S & 7 (u_cert)
    /* verilator lint_off UNUSEDSIGNAL */
    wire [6:0]        cert_s;      // S itself (the module bench reads it)
    /* verilator lint_on UNUSEDSIGNAL */
    core_mv_stage #(.NC(NC), .RW(RW), .WA(WA), .X_FRAC(X_FRAC)) u_mv (.i_clk(i_clk),
        .i_reset(i_reset), .i_corr(state == S_MV), .i_cert(state == S_CERT),
        .i_cert_col(ci[2:0]), .i_cert_s_hi(cert_s_hi), .i_cert_s_lo(cert_s_lo), .i_start(mv_start), .i_load(mv_load),
        .i_null(rank_null), .i_seed(rank_seed), .i_seed_col(rank_c),
        .i_newt(newt), .i_newt_col(newt_rcol),
        .i_pfx_flat(g_flat[21*48-1:0]), .i_ab_flat(ab_flat), .i_r_blk_flat(r_blk_flat),
        .i_x_new_flat(x_new_flat), .o_arr_valid(mv_av), .o_arr_first(mv_af),
        .o_arr_last(mv_al), .o_arr_a(mv_a), .o_arr_b(mv_b), .i_arr_valid(m_ovalid),
        .i_arr_acc(m_acc), .o_busy(mv_busy), .o_done(mv_done), .o_r_flat(mv_r));
    generate
        for (gi = 0; gi < 6; gi = gi + 1) begin : g_r
            assign r[gi] = mv_r[gi*RW +: RW];
        end
    endgenerate

    // ==================================================================
    // x to binary32 (A's and P's conversions: u_aload, u_pcol). A pass
    // that may end the run (pass ITERS - 1 on) converts x_new[l] (x + dx)
    // in DXS cycle 2 + l, as dx_l is written, before UPD's verdict: when
    // the step is applied and ends the run, OUT only waits for these
    // results. When the run goes on, the next such pass overwrites them; a
    // refused step takes OUT's full path, whose results come later and
    // overwrite them (a run with no answer never gets here); the core's outputs are
    // only sampled with o_done.
    // ==================================================================
    wire x_last;                   // x_5's result is written this cycle
    core_x_out #(.X_FRAC(X_FRAC)) u_xout (.i_clk(i_clk), .i_reset(i_reset),
        .i_spec_start((state == S_DXS) && running && (ci == 8'd2) && spec_out),
        .i_x_new_flat(x_new_flat), .i_issue((state == S_OUT) && running), .i_idx(ci[2:0]),
        .i_x_flat(x_flat), .i_zero(flag_zero), .o_x_flat(o_x_flat), .o_last(x_last));

    // ==================================================================
    // Engine
    // ==================================================================
    wire         e_busy;     // INV is running (P is collected meanwhile)
    wire         e_start;    // A's loads (u_aload) start and feed the engine
    wire [8:0]   e_prog;
    wire         e_done, e_sing, e_nonpos;
    wire         e_wr;
    wire [5:0]   e_wa;
    wire [31:0]  e_wd;
    wire         e_wm_en, e_wn_en, e_wo_en;
    wire [5:0]   e_wm_addr, e_wn_addr, e_wo_addr;
    wire [31:0]  e_wm_data, e_wn_data, e_wo_data;
    /* verilator lint_off UNUSEDSIGNAL */
    wire [31:0]  e_rd;       // P is collected from the write ports instead
    /* verilator lint_on UNUSEDSIGNAL */

    fpe u_fpe (.i_clk(i_clk), .i_reset(i_reset), .i_start(e_start), .i_prog(e_prog),
        .o_busy(e_busy), .o_done(e_done), .o_singular(e_sing), .o_nonpos(e_nonpos),
        .i_wr_en(e_wr), .i_wr_addr(e_wa), .i_wr_data(e_wd),
        .i_rd_addr(6'd0), .o_rd_data(e_rd),
        .o_wm_en(e_wm_en), .o_wm_addr(e_wm_addr), .o_wm_data(e_wm_data),
        .o_wn_en(e_wn_en), .o_wn_addr(e_wn_addr), .o_wn_data(e_wn_data),
        .o_wo_en(e_wo_en), .o_wo_addr(e_wo_addr), .o_wo_data(e_wo_data));

    // ==================================================================
    // P: collected during INV, then block fixed point (PC)
    // ==================================================================
    // MV's term index, for u_pcol's simulation check (no logic in synthesis)
    reg  [2:0] mv_term_q;
    wire [2:0] mv_term = mv_start ? 3'd0 : mv_term_q;
    always @(posedge i_clk)
        if (mv_av && mv_term != 3'd7) mv_term_q <= mv_term + 3'd1;
    wire              p_nonfinite;   // E_max = 255: a breakdown (UNCERT without CERT)
    wire signed [9:0] q_p;
    wire [2:0]        e_max_lo;      // E_max's low bits (CERT's margin)
    wire [7:0]        e_max;         // E_max (the rank proof's seed)
    wire              pc_ready;      // MV may start (pass 0: the first steps of P_fx in)
    core_p_collect #(.LANES(PC_LANES), .REG_P(FPE_REG_P), .X_FRAC(X_FRAC)) u_pcol (
        .i_clk(i_clk), .i_reset(i_reset), .i_start((state == S_IDLE) && i_start),
        .i_e_busy(e_busy),
        .i_wm_en(e_wm_en), .i_wm_addr(e_wm_addr), .i_wm_data(e_wm_data),
        .i_wn_en(e_wn_en), .i_wn_addr(e_wn_addr), .i_wn_data(e_wn_data),
        .i_wo_en(e_wo_en), .i_wo_addr(e_wo_addr), .i_wo_data(e_wo_data),
        .i_inv_done((state == S_INV) && e_done && !e_nonpos), .i_zero((state == S_OUT) && flag_zero),
        .o_p_flat(o_p_flat), .o_nonfinite(p_nonfinite), .o_q_p(q_p), .o_e_max_lo(e_max_lo),
        .o_e_max(e_max), .o_wb(pc_wb),
        .o_wb_step(pc_wb_step), .o_wb_flat(pc_wb_flat), .o_ready(pc_ready),
        .i_mv_read((state == S_MV || state == S_CERT || (state == S_RES && newt)) && mv_av),
        .i_mv_term(mv_term));

    // ==================================================================
    // CERT: the inverse's certificate, from the columns of 2^S I - A P_fx
    // ==================================================================
    // the margin's factor CERT_K >= 36 delta 2^-A_EXT, delta = 1/2 + N
    // 2^(A_FRAC + s + A_EXT - G_FRAC - 1) LSB of A at the run's A shift s
    // (docs/numerics.md, "The certificate (CERT)"): CERT_KA + ceil(36 N 2^s
    // / 2^CERT_SH)
    localparam integer CERT_SH = A_INT - G_INT + 1;
    wire cert_done, cert_fail;
    core_cert_check #(.RW(RW), .A_FRAC(A_FRAC + A_EXT), .A_EXT(A_EXT), .CERT_LSB(CERT_LSB),
        .S_MAX(CERT_S_MAX), .CERT_KA(CERT_KA), .CERT_KG(36 * N), .CERT_KG_SH(CERT_SH)) u_cert (.i_clk(i_clk),
        .i_reset(i_reset),
        .i_clear((state == S_IDLE) && i_start), .i_col_done((state == S_CERT) && mv_done),
        .i_r_flat(mv_r), .i_q_p(q_p), .i_e_max_lo(e_max_lo), .i_u_inc(newt_ok), .i_shift(a_shift),
        .o_s(cert_s),
        .o_s_hi(cert_s_hi), .o_s_lo(cert_s_lo),
        .o_fail(cert_fail), .o_done(cert_done));

    // ==================================================================
    // The rank proof after a failed certificate: its seed's coordinate c
    // and A[c][c]'s bit length, taken at the certificate's verdict
    // ==================================================================
    wire [6*WA-1:0] a_diag;        // A[j][j] at the run's A shift
    generate
        for (gi = 0; gi < 6; gi = gi + 1) begin : g_adiag
            assign a_diag[gi*WA +: WA] = ab_flat[(gi*NC + gi)*WA +: WA];
        end
    endgenerate
    core_rank_seed #(.WA(WA)) u_rank (.i_clk(i_clk),
        .i_take((state == S_CERT) && cert_done), .i_p_flat(o_p_flat), .i_e_max(e_max),
        .i_diag_flat(a_diag), .o_c(rank_c), .o_len(rank_len));

    // ==================================================================
    // The Newton step (after a failed pivot or variance test, before
    // CERT): P' = 2 P~ - P~ A P~, column ck of it from each b = 0 pass's
    // DXS (w_j = 2 v_j + dx_j, v = P~'s column, the residual's vector),
    // written over P_fx in NCP when usable
    // ==================================================================
    // DXS's issue tag a cycle later: in the cycle before dx_j is written
    // it is j (DXS issues j = 0..5 in order, LATENCY = 2), the store's
    // early read of v_j
    reg  [2:0] dxs_tag1;
    always @(posedge i_clk)
        dxs_tag1 <= ci[2:0];
`ifndef SYNTHESIS
    // (simulation check: every dx DXS writes in the Newton step has the
    // tag dxs_tag1 had in the cycle before, the store's early read)
    reg  [2:0] dxs_tag1_d;
    always @(posedge i_clk) begin
        dxs_tag1_d <= dxs_tag1;
        if (!i_reset && newt && dxs_v2 && dxs_tag2 != dxs_tag1_d) begin
            $display("ivisnav_core: DXS wrote tag %0d, the store read v for %0d", dxs_tag2,
                     dxs_tag1_d);
            $stop;
        end
    end
`endif
    core_newton_store u_newt (.i_clk(i_clk), .i_test(newt && rank_test), .i_col(ck[2:0]),
        .i_dx_valid(dxs_v2), .i_dx_tag(dxs_tag2), .i_dx(dxs_r), .i_dx_sat(dxs_ovf),
        .i_pfx_flat(g_flat[21*48-1:0]), .i_v_tag(dxs_tag1), .i_e_max_lo(e_max_lo), .o_bad(newt_bad), .i_step(ci[2:0]),
        .o_step_flat(newt_step_flat));

    // ==================================================================
    // BLK: the residual as block fixed point (q_r, and r_blk at q_r)
    // ==================================================================
    wire [2:0]    q_r;
    wire [2:0]    q_r_next;
    core_block_scale #(.RW(RW)) u_blk (.i_r_flat(mv_r), .i_q(q_r), .o_q_next(q_r_next),
        .o_blk_flat(r_blk_flat));

    // ==================================================================
    // DXS: dx_j = sat(round_half_up(acc_j 2^-sh)), sh = A_FRAC + A_EXT + s + 8 (q_P - q_r)
    // ==================================================================
    // the sequencer issues acc_j (held by matvec_mac) in DXS cycle j; the
    // result (dxs_v2, dxs_tag2, dxs_r) comes LATENCY = 2 cycles later
    wire signed [11:0] dxs_u;      // sh + 48
    wire               dxs_issue = (state == S_DXS) && running;
    wire               dxs_ovf;
    wire [47:0]        dxs_abs;
    core_dx_scale #(.RW(RW), .TAG_W(3)) u_dxs (.i_clk(i_clk), .i_reset(i_reset),
        .i_valid(dxs_issue), .i_tag(ci[2:0]), .i_acc(r[ci[2:0]]), .i_shift(dxs_u),
        .o_valid(dxs_v2), .o_tag(dxs_tag2), .o_dx(dxs_r), .o_sat(dxs_ovf), .o_dx_abs(dxs_abs));

    // ==================================================================
    // x, dx and the step guard
    // ==================================================================
    wire refused, converged;
    core_x_update u_xupd (.i_clk(i_clk), .i_clear(((state == S_IDLE) && i_start) || x_clear),
        .i_dxs_begin((state == S_MV) && mv_done), .i_dx_valid(dxs_v2), .i_dx_tag(dxs_tag2),
        .i_dx(dxs_r), .i_dx_abs(dxs_abs), .i_apply((state == S_UPD) && !refused && !rank_test),
        .i_first_pass(pass == 8'd0), .o_x_flat(x_flat), .o_x_new_flat(x_new_flat),
        .o_x_new_sat(x_new_sat), .o_len_m(len_m), .o_refused(refused),
        .o_converged(converged));

    // ==================================================================
    // A's conversions and loads into the engine (P2 and INV); the engine
    // starts with the first write
    // ==================================================================
    core_a_loader #(.N(N), .NC(NC), .A_FRAC(A_FRAC), .REG_A(FPE_REG_A), .PROG(FPE_INV_START),
        .PERIOD(FPE_LOAD_ROW_PERIOD)) u_aload (.i_clk(i_clk), .i_reset(i_reset),
        .i_start((state == S_IDLE) && i_start), .i_row0(ab_we && cr == 8'd0),
        .o_word_idx(qa_idx), .i_word(ab_sel[ABW-1 -: 48]), .o_e_start(e_start), .o_e_prog(e_prog),
        .o_e_wr(e_wr), .o_e_wa(e_wa), .o_e_wd(e_wd), .o_walk_done(a_walk_done),
        .i_in_p2(state == S_P2), .i_rows(cr));

    // ==================================================================
    // Sequencer: the state, the counters and the run flags
    // ==================================================================
    core_sequencer #(.N(N), .ITERS(ITERS), .ITERS_MAX(ITERS_MAX), .A_FRAC(A_FRAC + A_EXT),
        .RANK_T(RANK_T), .RANK_EMIN(RANK_E_MIN[(N - 6) * 40 +: 40]),
        .NEWTON_PASSES(NEWTON_PASSES), .CW(CW)) u_seq (
        .i_clk(i_clk), .i_reset(i_reset), .i_start(i_start), .i_arr_valid(m_ovalid),
        .i_w_is_diag(i_in_w_diag), .i_e_done(e_done), .i_e_sing(e_sing), .i_e_nonpos(e_nonpos),
        .i_cert_done(cert_done), .i_cert_fail(cert_fail),
        .i_p_nonfinite(p_nonfinite), .i_pc_ready(pc_ready), .i_q_p(q_p), .i_a_shift(a_shift),
        .i_mv_done(mv_done),
        .i_mv_busy(mv_busy), .i_q_r_next(q_r_next), .i_dx_valid(dxs_v2), .i_dx_sat(dxs_ovf),
        .i_refused(refused), .i_converged(converged), .i_x_new_sat(x_new_sat), .i_x_last(x_last),
        .i_dx_tag(dxs_tag2), .i_dx_neg(dxs_r[47]), .i_seed_col(rank_c), .i_diag_len(rank_len),
        .i_len_m(len_m),
        .o_state(state), .o_row(ci), .o_term(ck), .o_result(cr), .o_pass(pass),
        .o_running(running), .o_w_diag(w_diag), .o_g_we(g_we), .o_ab_we(ab_we),
        .o_spec_out(spec_out), .o_q_r(q_r), .o_dx_shift(dxs_u), .o_zero(flag_zero),
        .o_mv_load(mv_load), .o_mv_start(mv_start), .o_null(rank_null), .o_seed(rank_seed),
        .o_rank_test(rank_test), .o_x_clear(x_clear), .o_newt(newt), .o_newt_rcol(newt_rcol),
        .o_newt_ok(newt_ok),
        .i_newt_bad(newt_bad), .o_busy(o_busy), .o_done(o_done),
        .o_flags(o_flags), .o_passes(o_passes));

    assign o_state = state;

    // ==================================================================
    // The inputs are read only by P1 and P2 (u_terms): from the cycle the
    // sequencer leaves P2 (A's last row captured, long after the last
    // term was read) to the done pulse, the next run's image may be
    // written. The done cycle is included (the sequencer is back in IDLE
    // there), so the level holds until the register block sees done
    // ==================================================================
    assign o_inputs_free = (o_busy && state != S_P1 && state != S_P2) || o_done;

`ifndef SYNTHESIS
    // ==================================================================
    // Simulation check: NORM has rewritten [A | b] before INV ends (RES,
    // CERT and pass 0's b read it from then on)
    // ==================================================================
    always @(posedge i_clk) begin
        if (!i_reset && norm_busy && state != S_P2 && state != S_INV) begin
            $display("ivisnav_core: NORM still rewriting [A | b] in state %0d", state);
            $stop;
        end
    end
`endif

endmodule

`default_nettype wire
