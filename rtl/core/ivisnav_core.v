// ivisnav_core.v: the iVisNav weighted least-squares datapath.
//
// Purpose: from H (N x 6), W (N x N, symmetric) and y (N), all Q1.31,
// computes x = (H^T W H)^-1 H^T W y and P = (H^T W H)^-1 as binary32, with
// the arithmetic of docs/numerics.md ("The core"), bit for bit equal to
// harness/model/src/core_model.rs:
//   P1   G = W [H | y]              mac_array, exact, rounded half up to 48 b
//                                   (diagonal W: one term per row)
//   P2   [A | b] = H^T G            transpose (H^T by addressing) into
//                                   mac_array, exact, rounded half up to 48 b
//        A -> binary32              fix2fp, loaded into the engine row by
//                                   row at a fixed cadence, while INV runs
//   INV  P = A^-1 (LDL^T)           fpe, program INV (started with the first
//                                   load, during P2); pivot test ->
//                                   SINGULAR; P collected as it is written
//   PC   P -> block fixed point     fp2fix, byte-granular scale q_P (runs
//                                   behind pass 0's RES and BLK)
//   then ITERS passes of
//   RES  r = (b << XF) - A x        matvec_mac on mac_array, exact
//                                   (x = 0 on pass 0: r = b << XF)
//   BLK  r -> block fixed point     scale q_r; r rounded half up to 48 b
//                                   as MV reads it
//   MV   acc = P r                  matvec_mac on mac_array, exact
//   DXS  dx = acc 2^-sh             rounded half up; saturation -> OVERFLOW
//   UPD  guard, x += dx             refused step -> ILL_CONDITIONED (the
//                                   next pass's RES starts during DXS)
//   OUT  x -> binary32              fix2fp; x and P zero if SINGULAR
// o_done pulses with the results; they stay valid until the next start.
`default_nettype none

module ivisnav_core #(
    parameter integer N     = 6,   // beacons (rows of H), 6..16
    parameter integer ITERS = 3,   // solve passes (1 = plain binary32 solve)
    parameter integer X_INT = 12   // integer bits of the x format (sign excluded)
) (
    input  wire               i_clk,      // clock
    input  wire               i_reset,    // synchronous, active high
    input  wire               i_start,    // one-cycle pulse: start a run
    input  wire [N*6*32-1:0]  i_h_flat,   // H[i][j] at [(6*i+j)*32 +: 32]
    input  wire [N*N*32-1:0]  i_w_flat,   // W[i][j] at [(N*i+j)*32 +: 32], symmetric
    input  wire [N*32-1:0]    i_y_flat,   // y[i] at [i*32 +: 32]
    output reg                o_busy,     // a run is in progress
    output reg                o_done,     // one-cycle pulse: results valid
    output reg  [6*32-1:0]    o_x_flat,   // x[j] (binary32) at [j*32 +: 32]
    output reg  [21*32-1:0]   o_p_flat,   // P upper triangle, row-major
    output reg  [2:0]         o_flags,    // {ILL_COND, OVERFLOW, SINGULAR}
    output reg  [7:0]         o_passes,   // solve passes applied
    output wire [3:0]         o_state     // sequencer state (debug, coverage)
);

    // ==================================================================
    // Formats (docs/numerics.md): 48-bit G, A/b and x words
    // ==================================================================
    localparam integer G_INT  = $clog2(N + 1);          // |G| <= N
    localparam integer A_INT  = $clog2(N * N + 1);      // |A|, |b| <= N^2
    localparam integer G_FRAC = 47 - G_INT;
    localparam integer A_FRAC = 47 - A_INT;
    localparam integer X_FRAC = 47 - X_INT;
    localparam integer RW     = 100;                    // residual / accumulator width
    localparam integer G_SH   = 62 - G_FRAC;            // W*M products carry 62 fraction bits
    localparam integer A_SH   = 31 + G_FRAC - A_FRAC;   // H*G products carry 31+G_FRAC
    localparam integer NC     = 7;                      // array columns: [H | y]
    localparam integer CW     = 8;                      // counter width
    localparam integer  NM1_I = N - 1;
    localparam [CW-1:0] NM1   = NM1_I[CW-1:0];          // last row / term index
    localparam [CW-1:0] C5    = 8'd5;
    localparam [CW-1:0] C6    = 8'd6;

    // engine register layout (harness/model/src/fpe.rs, `layout`)
    localparam [5:0] REG_P  = 6'd3;
    localparam [5:0] REG_A  = 6'd36;

    // start address of the INV program in fpe_rom.v (its header; checked
    // by harness/model/tests/fpe_rom_regeneration.rs)
    localparam [8:0] FPE_INV_START = 9'd0;

    localparam [3:0] S_IDLE = 4'd0, S_P1 = 4'd1, S_P2 = 4'd2, S_INV = 4'd3,
                     S_RES = 4'd4, S_BLK = 4'd5, S_MV = 4'd6, S_DXS = 4'd7,
                     S_UPD = 4'd8, S_OUT = 4'd9;

    reg  [3:0]    state;
    reg  [CW-1:0] ci, ck;          // issue counters (row, term)
    reg  [CW-1:0] cr;              // result counter
    reg  [7:0]    pass;
    reg           running;         // issuing terms / conversions this phase

    // ------------------------------------------------------------------
    // Stored intermediate words
    // ------------------------------------------------------------------
    // G[i][c] at word i*7+c of g_w; [A | b][j][l] at word j*7+l of ab_w
    // (l = 6 is b). Each word has one source (its column of the
    // array) and a row enable, so the captures below are plain registers.
    // word views for variable-index reads (word multiplexers, not shifters)
    wire [47:0] g_w  [0:N*NC-1];
    wire [47:0] ab_w [0:6*NC-1];
    reg  [47:0] x   [0:5];
    reg  [47:0] dx  [0:5];
    wire [47:0] r_blk [0:5];       // the residual in block fixed point (BLK)
    wire [RW-1:0] r [0:5];         // the residual, held by matvec_mac

    // ------------------------------------------------------------------
    // Input accessors
    // ------------------------------------------------------------------
    // The flat input buses are split into word arrays once, so that every
    // variable-index read below is a word multiplexer (a bit-offset select
    // on the flat bus would synthesize into a barrel shifter per read).
    wire [31:0] h_w [0:N*6-1];
    wire [31:0] w_w [0:N*N-1];
    wire [31:0] y_w [0:N-1];
    genvar gi;
    generate
        for (gi = 0; gi < N * 6; gi = gi + 1) begin : g_hw
            assign h_w[gi] = i_h_flat[gi*32 +: 32];
        end
        for (gi = 0; gi < N * N; gi = gi + 1) begin : g_ww
            assign w_w[gi] = i_w_flat[gi*32 +: 32];
        end
        for (gi = 0; gi < N; gi = gi + 1) begin : g_yw
            assign y_w[gi] = i_y_flat[gi*32 +: 32];
        end
    endgenerate
    // W[ci][ck] and y[ck], P1's operands (word multiplexers; wires, not
    // functions: a function reading w_w in a continuous assignment would
    // not be re-evaluated when W changes under Icarus)
    wire [2*CW-1:0] w_idx = ci * N[CW-1:0] + {{CW{1'b0}}, ck};
    wire [31:0]     w_sel = w_w[{{(32-2*CW){1'b0}}, w_idx}];
    wire [31:0]     y_sel = y_w[{24'd0, ck}];
    // W is diagonal when every word above the diagonal (the triangle the
    // core reads) is zero: P1 then issues only the diagonal term of each
    // row, which gives the same exact sums in N instead of N^2 cycles
    wire [N*N-1:0] w_upper_nz;
    generate
        for (gi = 0; gi < N * N; gi = gi + 1) begin : g_wnz
            if ((gi % N) > (gi / N)) begin : g_up
                assign w_upper_nz[gi] = |w_w[gi];
            end else begin : g_lo
                assign w_upper_nz[gi] = 1'b0;
            end
        end
    endgenerate
    wire w_is_diag = ~|w_upper_nz;
    reg  w_diag;                   // latched at START

    function [47:0] sx32(input [31:0] v);
        sx32 = {{16{v[31]}}, v};
    endfunction
    // round half up and keep 48 bits: floor(v / 2^s + 1/2)
    // (only the low 48 bits of the shifted sum are kept: the caller's bound
    // guarantees the rounded value fits)
    function [47:0] rhu(input [RW-1:0] v, input integer s);
        /* verilator lint_off UNUSEDSIGNAL */
        reg [RW-1:0] t;
        /* verilator lint_on UNUSEDSIGNAL */
        begin
            t   = $signed(v + ({{(RW-1){1'b0}}, 1'b1} << (s - 1))) >>> s;
            rhu = t[47:0];
        end
    endfunction

    // ==================================================================
    // MAC array
    // ==================================================================
    // the sequencer's terms (P1, P2), presented to the array's operand
    // registers in the cycle they are read (below, after the selection
    // networks)
    wire           m_valid, m_first, m_last;
    wire [47:0]    m_a;
    wire [NC*48-1:0] m_b;
    wire           m_ovalid;
    wire [NC*RW-1:0] m_acc;

    // the array's users: the sequencer (P1, P2: m_*) and the residual
    // stage (RES: mv_*), never at once
    wire             mv_av, mv_af, mv_al;
    wire [47:0]      mv_a;
    wire [NC*48-1:0] mv_b;
    wire             arr_valid = m_valid || mv_av;
    wire             arr_first = mv_av ? mv_af : m_first;
    wire             arr_last  = mv_av ? mv_al : m_last;
    wire [47:0]      arr_a     = mv_av ? mv_a  : m_a;
    wire [NC*48-1:0] arr_b     = mv_av ? mv_b  : m_b;

    mac_array #(.COLS(NC), .AW(48), .BW(48), .ACCW(RW)) u_array (
        .i_clk(i_clk), .i_reset(i_reset), .i_valid(arr_valid), .i_first(arr_first),
        .i_last(arr_last), .i_a(arr_a), .i_b(arr_b), .o_valid(m_ovalid), .o_acc(m_acc));

    // ------------------------------------------------------------------
    // Row captures of P1 (G) and P2 ([A | b]), rounded half up
    // ------------------------------------------------------------------
    // G is dead after P2, so its first 21 words also hold P_fx, P in block
    // fixed point (PC writes them after INV, PC_LANES per cycle: step m
    // gives words PC_LANES m .. PC_LANES m + PC_LANES - 1): pfx[k] is g_w[k].
    // PC converts PC_LANES entries of P per cycle on as many fp2fix units
    // (core_model::latency: PC_STEPS + 4 cycles). Each lane costs about 175
    // FF; seven lanes (4 cycles less) measured 15329 FF, above the paper's
    // 14968, so three it is
    localparam integer PC_LANES = 3;
    localparam integer PC_STEPS = (21 + PC_LANES - 1) / PC_LANES;   // 7
    // Pass 0's MV starts before PC has written all of P_fx: its term l
    // reads column l of P, which is row l of the upper triangle and the
    // rows above it (words up to pc_need(l) - 1), in the l-th cycle after
    // its start. PC writes one step (PC_LANES words) per cycle, so MV may
    // start once PC_K steps are written, PC_K = max_l (step of word
    // pc_need(l) - 1) - l + 1 (3 for three lanes; a simulation check below)
    function integer pc_need(input integer l);   // 6 + 5 + ... + (6 - l)
        pc_need = (l + 1) * 6 - (l * (l + 1)) / 2;
    endfunction
    function integer pc_last_step(input integer l, input integer lanes);
        pc_last_step = (pc_need(l) - 1) / lanes;   // the step writing word pc_need(l) - 1
    endfunction
    // (elaboration only: left out of line and branch coverage)
    /* verilator coverage_off */
    function integer pc_k_of(input integer lanes);
        integer l, v;
        begin
            pc_k_of = 1;
            for (l = 0; l < 6; l = l + 1) begin
                v = pc_last_step(l, lanes) - l + 1;
                if (v > pc_k_of) pc_k_of = v;
            end
        end
    endfunction
    /* verilator coverage_on */
    localparam integer PC_K = pc_k_of(PC_LANES);
    // P2 issues right after P1's last term, so G's last rows come out of
    // the array while P2 runs: the first N sums of a run are G's rows
    // (g_phase), the next 6 [A | b]'s
    reg  g_phase;
    wire g_we  = g_phase && m_ovalid;
    wire ab_we = (state == S_P2) && m_ovalid && !g_phase;
    wire        pc_wb;                  // PC results this cycle (step pc_wb_step)
    wire [2:0]  pc_wb_step;
    wire [47:0] pc_wb_val [0:PC_LANES-1];
    genvar gr, gc;
    generate
        for (gc = 0; gc < NC; gc = gc + 1) begin : g_cap_col
            wire [47:0] g_val  = rhu(m_acc[gc*RW +: RW], G_SH);
            wire [47:0] ab_val = rhu(m_acc[gc*RW +: RW], A_SH);
            for (gr = 0; gr < N; gr = gr + 1) begin : g_cap_g
                localparam integer GW = gr * NC + gc;   // word index
                localparam integer GS = GW / PC_LANES;  // its PC step (GW < 21)
                reg [47:0] q;
                if (GW < 21) begin : g_pfx
                    always @(posedge i_clk)
                        if (g_we && cr == gr) q <= g_val;
                        else if (pc_wb && pc_wb_step == GS[2:0]) q <= pc_wb_val[GW % PC_LANES];
                end else begin : g_only
                    always @(posedge i_clk)
                        if (g_we && cr == gr) q <= g_val;
                end
                assign g_w[GW] = q;
            end
            for (gr = 0; gr < 6; gr = gr + 1) begin : g_cap_ab
                reg [47:0] q;
                always @(posedge i_clk)
                    if (ab_we && cr == gr) q <= ab_val;
                assign ab_w[gr*NC + gc] = q;
            end
        end
    endgenerate

    // ------------------------------------------------------------------
    // Operand selection networks. Each is a small multiplexer over one
    // index (row ck, or column ck) per column/row, instead of a full
    // multiplexer over a whole matrix per operand:
    //   hsel[c] = H[ck][c]   (P1 operand b_c)
    //   gsel[c] = G[ck][c]   (P2 operand b_c)
    // and the transpose stage for P2's broadcast operand a = H^T[ci][ck]
    // ------------------------------------------------------------------
    wire [31:0] hsel [0:5];
    wire [47:0] gsel [0:NC-1];
    wire [31:0] h_t;

    transpose #(.ROWS(N), .COLS(6), .W(32), .IW(CW)) u_transpose (
        .i_m_flat(i_h_flat), .i_row(ci), .i_col(ck), .o_word(h_t));
    genvar sc, sr;
    generate
        for (sc = 0; sc < 6; sc = sc + 1) begin : g_hsel
            wire [31:0] col [0:N-1];
            for (sr = 0; sr < N; sr = sr + 1) begin : g_r
                assign col[sr] = h_w[sr*6 + sc];
            end
            assign hsel[sc] = col[ck[$clog2(N)-1:0]];
        end
        for (sc = 0; sc < NC; sc = sc + 1) begin : g_gsel
            wire [47:0] col [0:N-1];
            for (sr = 0; sr < N; sr = sr + 1) begin : g_r
                assign col[sr] = g_w[sr*NC + sc];
            end
            assign gsel[sc] = col[ck[$clog2(N)-1:0]];
        end
    endgenerate

    // the sequencer's term of this cycle: P1 row ci, term ck (a = W[ci][ck],
    // b = [H | y][ck]); P2 row ci, term ck (a = H[ck][ci], b = G[ck])
    wire iss_p1 = (state == S_P1);
    wire iss_p2 = (state == S_P2) && running;
    assign m_valid = iss_p1 || iss_p2;
    assign m_first = (iss_p1 && w_diag) || (ck == 8'd0);
    assign m_last  = (iss_p1 && w_diag) || (ck == NM1);
    assign m_a     = iss_p1 ? sx32(w_sel) : sx32(h_t);
    generate
        for (sc = 0; sc < 6; sc = sc + 1) begin : g_mb
            assign m_b[sc*48 +: 48] = iss_p1 ? sx32(hsel[sc]) : gsel[sc];
        end
    endgenerate
    assign m_b[6*48 +: 48] = iss_p1 ? sx32(y_sel) : gsel[6];

    // ------------------------------------------------------------------
    // x + dx, saturating: UPD's update, and the x that the next pass's
    // residual reads while DXS still runs (its term l is issued in the
    // cycle dx_l is written, with dx_l taken from DXS's last stage: see
    // mv_start)
    // ------------------------------------------------------------------
    wire [47:0] x_new [0:5];
    wire [5:0]  x_new_sat;
    // DXS's last stage (declared here for x_new): with dxs_v2 it writes
    // dx[dxs_tag2] = dxs_r at this cycle's edge
    reg         dxs_v2;
    reg  [2:0]  dxs_tag2;
    reg  [47:0] dxs_r;
    generate
        for (gi = 0; gi < 6; gi = gi + 1) begin : g_xnew
            wire [47:0] dxv = (dxs_v2 && dxs_tag2 == gi) ? dxs_r : dx[gi];
            wire [48:0] sum = {x[gi][47], x[gi]} + {dxv[47], dxv};
            assign x_new_sat[gi] = (sum[48] != sum[47]);
            assign x_new[gi]     = !x_new_sat[gi] ? sum[47:0]
                                 : sum[48] ? {1'b1, 47'd0} : {1'b0, {47{1'b1}}};
        end
    endgenerate

    // ==================================================================
    // Residual stage: r = (b << X_FRAC) - A x on the array
    // ==================================================================
    wire [6*6*48-1:0] mv_m;        // A[j][l], l < 6 (b is column 6 of ab_w)
    wire [6*48-1:0]   mv_v;        // x
    wire [6*RW-1:0]   mv_base;     // b_j << X_FRAC, sign-extended
    wire [6*RW-1:0]   mv_r;
    wire              mv_start, mv_load, mv_done;
    /* verilator lint_off UNUSEDSIGNAL */
    wire              mv_busy;     // only the simulation checks read it
    /* verilator lint_on UNUSEDSIGNAL */
    // the correction pass (MV) uses the same stage on P_fx, r_blk and base
    // 0, with the sign flipped: acc = P_fx r_blk. P_fx lives in G's words
    // (above); r_blk is rounded from r on the way to the array, as MV
    // reads it (r holds the residual until MV's sums replace it)
    wire mv_corr = (state == S_MV);
    generate
        for (sr = 0; sr < 6; sr = sr + 1) begin : g_mv
            for (sc = 0; sc < 6; sc = sc + 1) begin : g_m
                localparam integer TI = (sr <= sc) ? (sr * 6 - (sr * (sr - 1)) / 2 + (sc - sr))
                                                   : (sc * 6 - (sc * (sc - 1)) / 2 + (sr - sc));
                assign mv_m[(6*sr+sc)*48 +: 48] = mv_corr ? g_w[TI] : ab_w[sr*NC + sc];
            end
            assign mv_v[sr*48 +: 48]    = mv_corr ? r_blk[sr] : x_new[sr];
            assign mv_base[sr*RW +: RW] = mv_corr ? {RW{1'b0}}
                : {{(RW-48){ab_w[sr*NC+6][47]}}, ab_w[sr*NC+6]} << X_FRAC;
            assign r[sr] = mv_r[sr*RW +: RW];
        end
    endgenerate

    matvec_mac #(.ROWS(6), .TERMS(6), .LANES(NC), .MW(48), .VW(48), .ACCW(RW)) u_matvec (
        .i_clk(i_clk), .i_reset(i_reset), .i_start(mv_start), .i_load(mv_load), .i_neg(mv_corr),
        .i_m_flat(mv_m), .i_v_flat(mv_v), .i_base_flat(mv_base),
        .o_arr_valid(mv_av), .o_arr_first(mv_af), .o_arr_last(mv_al),
        .o_arr_a(mv_a), .o_arr_b(mv_b), .i_arr_valid(m_ovalid), .i_arr_acc(m_acc),
        .o_busy(mv_busy), .o_done(mv_done), .o_r_flat(mv_r));

    // ==================================================================
    // Conversions
    // ==================================================================
    reg          ca_v;  reg [47:0]   ca_in;  reg [5:0] ca_tag [0:3];
    reg          cx_v;  reg [47:0]   cx_in;  reg [2:0] cx_tag [0:3];
    // The last pass converts x_new[l] (x + dx) in DXS cycle 2 + l, as dx_l
    // is written, before UPD's verdict: an applied step's OUT then
    // only waits for these results. A refused step takes OUT's full path,
    // whose results come later and overwrite them (SINGULAR never gets
    // here); the core's outputs are only sampled with o_done.
    reg          sx_run;            // speculative conversions being issued
    reg  [2:0]   sx_l;              // the next one
    wire         last_pass = (pass + 8'd1 == ITERS[7:0]);
    wire         sx_start = (state == S_DXS) && running && (ci == 8'd2) && last_pass;
    wire [2:0]   sx_idx   = sx_start ? 3'd0 : sx_l;
    reg          cd_v;  reg [2:0]    cd_tag [0:3];     // step m: entries PC_LANES m ...
    reg  [31:0]  cd_in  [0:PC_LANES-1];
    wire         ca_ov, cx_ov;
    /* verilator lint_off UNUSEDSIGNAL */
    wire [PC_LANES-1:0] cd_ov;      // the lanes run in step: lane 0's valid stands for all
    /* verilator lint_on UNUSEDSIGNAL */
    wire [31:0]  ca_out, cx_out;
    wire [47:0]  cd_out [0:PC_LANES-1];
    /* verilator lint_off UNUSEDSIGNAL */
    wire [3:0]   cd_flags [0:PC_LANES-1];   // never raised: P_fx < 2^46 by the choice of q_P
    /* verilator lint_on UNUSEDSIGNAL */
    wire         e_busy;     // INV is running (P is collected meanwhile)

    /* verilator lint_off PINCONNECTEMPTY */
    fix2fp #(.WIDTH(48), .FRAC(A_FRAC)) u_ca (.i_clk(i_clk), .i_reset(i_reset),
        .i_valid(ca_v), .i_fix(ca_in), .o_valid(ca_ov), .o_result(ca_out), .o_flags());
    fix2fp #(.WIDTH(48), .FRAC(X_FRAC)) u_cx (.i_clk(i_clk), .i_reset(i_reset),
        .i_valid(cx_v), .i_fix(cx_in), .o_valid(cx_ov), .o_result(cx_out), .o_flags());
    /* verilator lint_on PINCONNECTEMPTY */
    generate
        for (gi = 0; gi < PC_LANES; gi = gi + 1) begin : g_cd
            fp2fix #(.WIDTH(48), .FRAC(X_FRAC)) u_cd (.i_clk(i_clk), .i_reset(i_reset),
                .i_valid(cd_v), .i_a(cd_in[gi]), .o_valid(cd_ov[gi]), .o_fix(cd_out[gi]),
                .o_flags(cd_flags[gi]));
        end
    endgenerate

    // tags travel with the 3-cycle conversions
    integer t;
    always @(posedge i_clk) begin
        for (t = 3; t > 0; t = t - 1) begin
            ca_tag[t] <= ca_tag[t-1];
            cx_tag[t] <= cx_tag[t-1];
            cd_tag[t] <= cd_tag[t-1];
        end
    end

    // ==================================================================
    // Engine
    // ==================================================================
    reg          e_start;
    reg  [8:0]   e_prog;
    wire         e_done, e_sing;
    reg          e_wr;
    reg  [5:0]   e_wa;
    reg  [31:0]  e_wd;
    wire         e_wm_en, e_wn_en, e_wo_en;
    wire [5:0]   e_wm_addr, e_wn_addr, e_wo_addr;
    wire [31:0]  e_wm_data, e_wn_data, e_wo_data;
    /* verilator lint_off UNUSEDSIGNAL */
    wire [31:0]  e_rd;       // P is collected from the write ports instead
    /* verilator lint_on UNUSEDSIGNAL */

    fpe u_fpe (.i_clk(i_clk), .i_reset(i_reset), .i_start(e_start), .i_prog(e_prog),
        .o_busy(e_busy), .o_done(e_done), .o_singular(e_sing),
        .i_wr_en(e_wr), .i_wr_addr(e_wa), .i_wr_data(e_wd),
        .i_rd_addr(6'd0), .o_rd_data(e_rd),
        .o_wm_en(e_wm_en), .o_wm_addr(e_wm_addr), .o_wm_data(e_wm_data),
        .o_wn_en(e_wn_en), .o_wn_addr(e_wn_addr), .o_wn_data(e_wn_data),
        .o_wo_en(e_wo_en), .o_wo_addr(e_wo_addr), .o_wo_data(e_wo_data));

    // ==================================================================
    // P: collected during INV, then block fixed point (PC)
    // ==================================================================
    // P's 21 entries are the INV program's pinned outputs: each is written
    // exactly once, into REG_P + k, and nothing else writes there during
    // INV (harness/model/src/fpe.rs). So P is taken from the engine's
    // three write ports as it is produced, with its largest exponent (the
    // loads through the second bank's port go to A's registers, never P's).
    wire [5:0] wm_k6 = e_wm_addr - REG_P;
    wire [5:0] wn_k6 = e_wn_addr - REG_P;
    wire [5:0] wo_k6 = e_wo_addr - REG_P;
    wire       wm_p  = e_busy && e_wm_en && (e_wm_addr >= REG_P) && (wm_k6 < 6'd21);
    wire       wn_p  = e_busy && e_wn_en && (e_wn_addr >= REG_P) && (wn_k6 < 6'd21);
    wire       wo_p  = e_busy && e_wo_en && (e_wo_addr >= REG_P) && (wo_k6 < 6'd21);
    wire [7:0] wm_e  = wm_p ? e_wm_data[30:23] : 8'd0;
    wire [7:0] wn_e  = wn_p ? e_wn_data[30:23] : 8'd0;
    wire [7:0] wo_e  = wo_p ? e_wo_data[30:23] : 8'd0;
    // the largest of this edge's three exponents
    wire [7:0] wmn_e = (wm_e >= wn_e) ? wm_e : wn_e;
    wire [7:0] w_e   = (wmn_e >= wo_e) ? wmn_e : wo_e;
    reg  [7:0] p_emax;             // largest biased exponent of P
    // q_P = floor((172 - E_max) / 8): P_fx = P 2^(8 q_P), 2^38 <= max < 2^46
    wire signed [9:0] q_p_next = $signed(10'd172 - {2'b00, p_emax}) >>> 3;
    reg  signed [9:0] q_p;
    reg        pc_run;             // PC conversions being issued (steps 1..)
    reg  [2:0] pc_m;               // next step: entries PC_LANES pc_m ...
    // PC issues its step 0 in INV's last cycle (e_done: P and p_emax are
    // complete), with q_P straight from p_emax; later steps use q_p
    wire       pc_go0  = (state == S_INV) && e_done && !e_sing && (p_emax != 8'hFF);
    wire       pc_issue = pc_go0 || pc_run;
    wire [2:0] pc_mi   = pc_go0 ? 3'd0 : pc_m;
    wire signed [9:0] q_p_use = pc_go0 ? q_p_next : q_p;
    reg  [2:0] pc_cnt;             // steps written back
    wire       pc_ready = (pc_cnt >= PC_K[2:0]);  // MV may start (pass 0: PC_K steps in)
    assign pc_wb        = cd_ov[0];
    assign pc_wb_step   = cd_tag[3];
    generate
        for (gi = 0; gi < PC_LANES; gi = gi + 1) begin : g_pcwb
            assign pc_wb_val[gi] = cd_out[gi];
        end
    endgenerate
    // entry k of P at scale 2^(8 q_P - X_FRAC), so that fp2fix at the x
    // format gives round(P 2^(8 q_P)); an adjusted exponent <= 0 is a zero
    // (its product with 2^X_FRAC is below 2^-91, which rounds to 0)
    // (o_p_flat as words: a word multiplexer, not a shifter over the bus)
    wire [31:0] p_w [0:20];
    generate
        for (gi = 0; gi < 21; gi = gi + 1) begin : g_pw
            assign p_w[gi] = o_p_flat[gi*32 +: 32];
        end
    endgenerate
    wire [31:0] pc_in [0:PC_LANES-1];
    generate
        for (gi = 0; gi < PC_LANES; gi = gi + 1) begin : g_pcin
            wire [31:0] words [0:7];   // entries gi, gi + PC_LANES, ... (< 21)
            genvar gm;
            for (gm = 0; gm < 8; gm = gm + 1) begin : g_m
                if (PC_LANES * gm + gi < 21) begin : g_v
                    assign words[gm] = p_w[PC_LANES*gm + gi];
                end else begin : g_z
                    assign words[gm] = 32'd0;
                end
            end
            wire [31:0] pw = words[pc_mi];
            wire signed [12:0] eadj = $signed({5'd0, pw[30:23]}) + $signed({q_p_use, 3'b000})
                                    - $signed(X_FRAC[12:0]);
            assign pc_in[gi] = ((pw[30:23] == 8'd0) || (eadj <= 13'sd0))
                             ? {pw[31], 31'd0} : {pw[31], eadj[7:0], pw[22:0]};
        end
    endgenerate

    // ==================================================================
    // BLK: the residual as block fixed point
    // ==================================================================
    // L = bit length of the largest r_j (of ~r_j when negative), q_r =
    // max(0, ceil((L - 46) / 8)), r_blk = round_half_up(r, 8 q_r)
    reg  [2:0]    q_r;
    wire [6:0]    blk_lz;
    reg  [RW-1:0] blk_orv;         // OR of the sign-normalized residuals
    lzc #(.WIDTH(RW)) u_blk_lzc (.i_data(blk_orv), .o_count(blk_lz));
    wire [6:0]    blk_len  = RW[6:0] - blk_lz;
    wire [5:0]    blk_over = blk_len[5:0] - 6'd46;        // L - 46 (< 64) when L > 46
    wire [2:0]    q_r_next = (blk_len <= 7'd46) ? 3'd0 : blk_over[5:3] + {2'b00, |blk_over[2:0]};
    integer bj;
    always @(*) begin
        blk_orv = {RW{1'b0}};
        for (bj = 0; bj < 6; bj = bj + 1)
            blk_orv = blk_orv | (r[bj] ^ {RW{r[bj][RW-1]}});
    end
    // round_half_up(v, 8 q): (v >>> (8 q - 1) + 1) >>> 1 for q >= 1
    // (only bits 48..1 of the rounded sum are kept: |r_blk| <= 2^46)
    // (the arithmetic shift is a statement of its own: inside a sum with
    // an unsigned operand, >>> would shift in zeros)
    function [47:0] blk_round(input [RW-1:0] v, input [2:0] q);
        /* verilator lint_off UNUSEDSIGNAL */
        reg signed [RW:0] sv;
        reg        [RW:0] bt;
        /* verilator lint_on UNUSEDSIGNAL */
        begin
            if (q == 3'd0) begin
                blk_round = v[47:0];
            end else begin
                sv = $signed({v[RW-1], v}) >>> (8 * q - 1);
                bt = sv + {{RW{1'b0}}, 1'b1};
                blk_round = bt[48:1];
            end
        end
    endfunction
    generate
        for (gi = 0; gi < 6; gi = gi + 1) begin : g_rblk
            assign r_blk[gi] = blk_round(r[gi], q_r);
        end
    endgenerate

    // ==================================================================
    // DXS: dx_j = sat(round_half_up(acc_j 2^-sh)), sh = A_FRAC + 8 (q_P - q_r)
    // ==================================================================
    // Three stages per channel. A: a window of 150 bits, T = acc << 49,
    // t = T >>> (sh + 48) keeps one fraction bit (floor(acc 2^(1 - sh)));
    // only t's low 50 bits are kept, with a flag that the rest is its sign
    // (t in [-2^49, 2^49)). sh + 48 is clamped to 149 (the result is 0
    // there: |acc| < 2^95); below 0 the result is saturated unless acc = 0
    // (|acc 2^-sh| >= 2^49). B: dx = (t + 1) >>> 1, saturated to 48 bits.
    // C: dx written, the maxima of |dx| and |x| updated.
    localparam integer DW = 150;
    reg  signed [11:0] dxs_u;      // sh + 48
    reg  [49:0]        dxs_t;
    reg                dxs_hi, dxs_big, dxs_neg, dxs_v1, dxs_ovf;
    reg  [2:0]         dxs_tag;
    wire [RW-1:0]      dxs_acc = r[ci[2:0]];      // acc_j, held by matvec_mac
    wire [DW-1:0]      dxs_T   = {{(DW-RW-49){dxs_acc[RW-1]}}, dxs_acc, 49'd0};
    wire [7:0]         dxs_uc  = (dxs_u > 12'sd149) ? 8'd149 : dxs_u[7:0];
    wire signed [DW-1:0] dxs_shr = $signed(dxs_T) >>> dxs_uc;   // own signed context
    wire               dxs_hi_a = (&dxs_shr[DW-1:49]) || !(|dxs_shr[DW-1:49]);
    /* verilator lint_off UNUSEDSIGNAL */
    wire [50:0]        dxs_w   = {dxs_t[49], dxs_t} + 51'd1;   // bit 0 is shifted out
    /* verilator lint_on UNUSEDSIGNAL */
    wire [49:0]        dxs_p   = dxs_w[50:1];
    wire               dxs_fit = dxs_hi && ((&dxs_p[49:47]) || !(|dxs_p[49:47]));
    wire [47:0]        dxs_sat = dxs_neg ? {1'b1, 47'd0} : {1'b0, {47{1'b1}}};
    wire [47:0]        dxs_res = (dxs_big || !dxs_fit) ? dxs_sat : dxs_p[47:0];
    wire [47:0]        dxs_abs = dxs_r[47] ? (~dxs_r + 48'd1) : dxs_r;

    // ==================================================================
    // Refinement bookkeeping
    // ==================================================================
    reg  [47:0] this_max, prev_max, x_max;
    reg         flag_sing, flag_ovf, flag_ill;
    // a refused step: did not halve the largest correction, and is still
    // above the noise floor (x_max >> 22) + 2 (core_model::step_refused)
    wire        refused = (pass != 8'd0) &&
                          ({this_max, 1'b0} > {1'b0, prev_max}) &&
                          ({1'b0, this_max} > ({23'd0, x_max[47:22]} + 49'd2));

    // A's conversions and loads, overlapped with P2 and INV. A[i][j],
    // j <= i, is converted QA_OFF + 6 i + j cycles after P2 captured row 0,
    // and so written into the engine on edge 6 i + j of INV, which starts
    // with the first load: the cadence the INV program was scheduled for
    // (harness/model/src/fpe.rs, `load_edge`). P2 captures a row every N
    // cycles; QA_OFF = 5 (N - 6) makes every row's first conversion come
    // after its capture (5 (N - 6) >= (N - 6) i for i <= 5). (qa_i, qa_j)
    // walks the lower triangle, qa_t counts the cycles since row 0's
    // capture, qa_cnt the words written into the engine.
    localparam integer QA_OFF_I   = 5 * (N - 6);
    localparam [7:0]   QA_OFF     = QA_OFF_I[7:0];
    localparam [7:0]   QA_PERIOD = 8'd6;           // fpe.rs LOAD_ROW_PERIOD
    reg  [2:0] qa_i, qa_j;
    reg        qa_run, qa_arm;
    reg  [7:0] qa_t;
    reg  [4:0] qa_cnt;
    wire [5:0] qa_i6  = {3'd0, qa_i};
    wire [5:0] qa_j6  = {3'd0, qa_j};
    wire [5:0] qa_idx = qa_i6 * 6'd7 + qa_j6;                                   // word of ab_w
    wire [5:0] qa_tri = qa_j6 * 6'd6 - ((qa_j6 * (qa_j6 - 6'd1)) >> 1) + (qa_i6 - qa_j6); // < 21
    wire [7:0] qa_rel = QA_PERIOD * {5'd0, qa_i} + {5'd0, qa_j};                // 6 i + j
    wire       qa_go  = qa_run && qa_arm && (qa_t == QA_OFF + qa_rel);

    // ==================================================================
    // Sequencer
    // ==================================================================
    integer c;
    always @(posedge i_clk) begin
        if (i_reset) begin
            state   <= S_IDLE;
            o_busy  <= 1'b0;
            o_done  <= 1'b0;
            running <= 1'b0;
            ca_v    <= 1'b0;
            cx_v    <= 1'b0;
            cd_v    <= 1'b0;
            e_start <= 1'b0;
            e_wr    <= 1'b0;
            pc_run  <= 1'b0;
            sx_run  <= 1'b0;
            dxs_v1  <= 1'b0;
            dxs_v2  <= 1'b0;
            o_x_flat <= {6*32{1'b0}};
            o_p_flat <= {21*32{1'b0}};
            o_flags  <= 3'd0;
            o_passes <= 8'd0;
            qa_run   <= 1'b0;
            qa_arm   <= 1'b0;
            g_phase  <= 1'b0;
        end else begin
            o_done  <= 1'b0;
            ca_v    <= 1'b0;
            cx_v    <= 1'b0;
            cd_v    <= 1'b0;
            e_start <= 1'b0;
            e_wr    <= 1'b0;
            dxs_v1  <= 1'b0;
            dxs_v2  <= 1'b0;

            // P collected as the engine writes it (INV)
            for (c = 0; c < 21; c = c + 1) begin
                if (wm_p && wm_k6 == c[5:0]) o_p_flat[c*32 +: 32] <= e_wm_data;
                if (wn_p && wn_k6 == c[5:0]) o_p_flat[c*32 +: 32] <= e_wn_data;
                if (wo_p && wo_k6 == c[5:0]) o_p_flat[c*32 +: 32] <= e_wo_data;
            end
            if (e_busy && w_e > p_emax)
                p_emax <= w_e;

            // PC: P to block fixed point, PC_LANES entries per cycle
            // (behind pass 0's RES and BLK; MV waits for pc_ready)
            if (pc_issue) begin
                cd_v      <= 1'b1;
                for (c = 0; c < PC_LANES; c = c + 1)
                    cd_in[c] <= pc_in[c];
                cd_tag[0] <= pc_mi;
                pc_m      <= pc_mi + 3'd1;
                pc_run    <= (pc_mi != PC_STEPS[2:0] - 3'd1);
            end
            if (cd_ov[0])        // the words themselves: g_cap_g (pc_wb)
                pc_cnt <= pc_cnt + 3'd1;

            // G's rows, captured in P1 and (the last 5) in P2
            if (g_we) begin
                if (cr == NM1) begin
                    cr      <= 0;
                    g_phase <= 1'b0;
                end else begin
                    cr <= cr + 1;
                end
            end

            // the last pass's speculative x conversions, and every x
            // conversion's result (zero if SINGULAR)
            if (sx_start || sx_run) begin
                cx_v      <= 1'b1;
                cx_in     <= x_new[sx_idx];
                cx_tag[0] <= sx_idx;
                sx_l      <= sx_idx + 3'd1;
                sx_run    <= (sx_idx != 3'd5);
            end
            if (cx_ov)
                o_x_flat[cx_tag[3]*32 +: 32] <= flag_sing ? 32'd0 : cx_out;

            // A's conversions and their engine writes (P2 and INV); the
            // engine starts with the first write
            if (ab_we && cr == 8'd0) begin
                qa_arm <= 1'b1;
                qa_t   <= 8'd0;
            end else if (qa_arm) begin
                qa_t   <= qa_t + 8'd1;
            end
            if (qa_go) begin
                ca_v      <= 1'b1;
                ca_in     <= ab_w[qa_idx];
                ca_tag[0] <= REG_A + qa_tri;
                if (qa_j == qa_i) begin
                    qa_j <= 3'd0;
                    qa_i <= qa_i + 3'd1;
                    if (qa_i == 3'd5) begin
                        qa_run <= 1'b0;
                        qa_arm <= 1'b0;
                    end
                end else begin
                    qa_j <= qa_j + 3'd1;
                end
            end
            if (ca_ov) begin
                e_wr   <= 1'b1;
                e_wa   <= ca_tag[3];
                e_wd   <= ca_out;
                qa_cnt <= qa_cnt + 5'd1;
                if (qa_cnt == 5'd0) begin
                    e_start <= 1'b1;
                    e_prog  <= FPE_INV_START;
                end
            end

            case (state)
            // ----------------------------------------------------------
            S_IDLE: if (i_start) begin
                o_busy    <= 1'b1;
                state     <= S_P1;
                running   <= 1'b1;
                ci <= 0; ck <= 0; cr <= 0;
                w_diag    <= w_is_diag;
                g_phase   <= 1'b1;
                qa_i      <= 3'd0;
                qa_j      <= 3'd0;
                qa_cnt    <= 5'd0;
                qa_run    <= 1'b1;
                qa_arm    <= 1'b0;
                p_emax    <= 8'd0;
                pc_cnt    <= 3'd0;
                pass      <= 8'd0;
                flag_sing <= 1'b0;
                flag_ovf  <= 1'b0;
                flag_ill  <= 1'b0;
                prev_max  <= 48'd0;
                for (c = 0; c < 6; c = c + 1)
                    x[c] <= 48'd0;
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
            // the loads of the last rows go on meanwhile (qa_go)
            S_INV: if (e_done) begin
                // a non-finite P entry (E_max = 255) cannot be scaled: SINGULAR
                if (e_sing || p_emax == 8'hFF) begin
                    flag_sing <= 1'b1;
                    state     <= S_OUT;
                    running   <= 1'b1;
                    ci <= 0; cr <= 0;
                end else begin
                    state   <= S_RES;
                    running <= 1'b1;
                    ci <= 0; ck <= 0; cr <= 0;
                    q_p     <= q_p_next;  // PC's step 0 is issued now (pc_go0)
                end
            end
            // ----------------------------------------------------------
            // RES: r_j = (b_j << XF) - sum_l A[j][l] x_l; pass 0 has x = 0
            S_RES: begin
                // pass 0: mv_load (r = b << XF) this cycle; later passes:
                // the residual started in DXS; wait for its sums
                running <= 1'b0;
                if (mv_done)
                    state <= S_BLK;
            end
            // ----------------------------------------------------------
            // BLK: q_r (OR of the residuals, leading zeros); MV rounds r
            // to r_blk at q_r as it reads it
            S_BLK: begin
                q_r     <= q_r_next;
                state   <= S_MV;
                running <= 1'b1;
            end
            // ----------------------------------------------------------
            // MV: acc = P_fx r_blk on the array (mv_start once PC is PC_K
            // steps in: the rest of P_fx is written while MV reads it)
            S_MV: begin
                if (pc_ready) running <= 1'b0;
                // DXS's shift: sh + 48 = A_FRAC + 8 (q_P - q_r) + 48
                dxs_u <= $signed(A_FRAC[11:0] + 12'd48)
                       + $signed({{2{q_p[9]}}, q_p} <<< 3)
                       - $signed({6'd0, q_r, 3'b000});
                if (mv_done) begin
                    state    <= S_DXS;
                    running  <= 1'b1;
                    ci <= 0; cr <= 0;
                    this_max <= 48'd0;
                    x_max    <= 48'd0;
                end
            end
            // ----------------------------------------------------------
            // DXS: dx_j, one per cycle through a two-stage shifter;
            // running maxima of |dx| and |x|
            S_DXS: begin
                if (running) begin
                    dxs_v1  <= 1'b1;
                    dxs_tag <= ci[2:0];
                    dxs_neg <= dxs_acc[RW-1];
                    dxs_big <= (dxs_u < 12'sd0) && (|dxs_acc);
                    dxs_t   <= (dxs_u < 12'sd0) ? 50'd0 : dxs_shr[49:0];
                    dxs_hi  <= (dxs_u < 12'sd0) || dxs_hi_a;
                    ci <= ci + 1;
                    if (ci == C5) running <= 1'b0;
                end
                if (dxs_v1) begin
                    dxs_v2   <= 1'b1;
                    dxs_tag2 <= dxs_tag;
                    dxs_r    <= dxs_res;
                    dxs_ovf  <= dxs_big || !dxs_fit;
                end
                if (dxs_v2) begin
                    dx[dxs_tag2] <= dxs_r;
                    if (dxs_ovf) flag_ovf <= 1'b1;
                    if (dxs_abs > this_max) this_max <= dxs_abs;
                    begin : xabs
                        reg [47:0] xa;
                        xa = x[dxs_tag2][47] ? (~x[dxs_tag2] + 48'd1) : x[dxs_tag2];
                        if (xa > x_max) x_max <= xa;
                    end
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
            // residual is already on the array (started in DXS with x_new);
            // a refused step abandons it (its sums land in OUT, unread)
            S_UPD: begin
                running <= 1'b1;
                ci <= 0; ck <= 0; cr <= 0;
                if (refused) begin
                    flag_ill <= 1'b1;
                    state    <= S_OUT;
                end else begin
                    for (c = 0; c < 6; c = c + 1) begin
                        x[c] <= x_new[c];
                        if (x_new_sat[c]) flag_ovf <= 1'b1;
                    end
                    prev_max <= this_max;
                    pass     <= pass + 8'd1;
                    if (last_pass) begin
                        running <= 1'b0;       // x is being converted (sx_run)
                        ci      <= C6;
                        state   <= S_OUT;
                    end else begin
                        state   <= S_RES;
                    end
                end
            end
            // ----------------------------------------------------------
            // OUT: x to binary32. After an applied last pass the conversions
            // are already in flight (sx_run): wait for them (3 cycles).
            // Otherwise (SINGULAR, a refused step) 6 conversions of x, also
            // when SINGULAR (10 cycles). P was collected during INV; zeros
            // if SINGULAR
            S_OUT: begin
                if (running) begin
                    cx_v      <= 1'b1;
                    cx_in     <= x[ci[2:0]];
                    cx_tag[0] <= ci[2:0];
                    if (ci == C5) running <= 1'b0;
                    ci <= ci + 1;
                end
                if (flag_sing)
                    o_p_flat <= {21*32{1'b0}};
                // DONE with the edge that writes the last x (every path
                // into OUT has its six conversions in flight or to issue)
                if (!running && ci >= C6 && cx_ov && cx_tag[3] == 3'd5) begin
                    o_flags  <= {flag_ill, flag_ovf, flag_sing};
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

    assign o_state = state;

`ifndef SYNTHESIS
    // MV's term index, for the check below
    reg  [2:0] mv_term_q;
    wire [2:0] mv_term = mv_start ? 3'd0 : mv_term_q;
    always @(posedge i_clk)
        if (mv_av && mv_term != 3'd7) mv_term_q <= mv_term + 3'd1;

    // ==================================================================
    // Simulation checks of the overlaps: a row of A is converted only
    // after P2 captured it (the load cadence, harness/model/src/fpe.rs
    // `load_edge`, holds by construction of qa_go)
    // ==================================================================
    always @(posedge i_clk) begin
        if (!i_reset && qa_go && state == S_P2 && {5'd0, qa_i} >= cr) begin
            $display("ivisnav_core: row %0d of A converted before P2 captured it", qa_i);
            $stop;
        end
        // P2's term i reads G's row i: it must have been captured
        if (!i_reset && state == S_P2 && running && g_phase && ck >= cr) begin
            $display("ivisnav_core: P2 reads row %0d of G before its capture", ck);
            $stop;
        end
        // MV's term l reads column l of P_fx: PC has written it
        if (!i_reset && state == S_MV && mv_av && mv_term < 3'd6
            && pc_last_step({29'd0, mv_term}, PC_LANES) >= {29'd0, pc_cnt}) begin
            $display("ivisnav_core: MV term %0d reads P_fx before PC wrote it", mv_term);
            $stop;
        end
        // an abandoned speculative residual (a refused step) has left the
        // array before the next run needs it
        if (!i_reset && state == S_IDLE && i_start && mv_busy) begin
            $display("ivisnav_core: start while the residual stage is busy");
            $stop;
        end
    end
`endif

    // matrix-vector stage control: RES loads r = b (pass 0); DXS starts
    // the next pass's residual in its 3rd cycle (term l reads x_new[l] in
    // DXS cycle 2 + l, the cycle whose closing edge writes dx_l: x_new
    // takes it from DXS's last stage),
    // unless this is the last pass; MV starts the correction once PC has
    // written the columns of P_fx it reads first (pc_ready)
    assign mv_load  = (state == S_RES) && (pass == 8'd0);
    assign mv_start = ((state == S_DXS) && running && (ci == 8'd2) && !last_pass)
                   || ((state == S_MV) && running && pc_ready);

endmodule

`default_nettype wire
