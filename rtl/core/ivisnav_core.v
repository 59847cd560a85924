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
//   CA   A -> binary32              fix2fp, loaded into the engine
//   INV  P = A^-1 (LDL^T)           fpe, program INV; pivot test -> SINGULAR
//   then ITERS passes of
//   RES  r = (b << XF) - A x        matvec_mac on mac_array, exact
//                                   (x = 0 on pass 0: r = b << XF)
//   CR   r -> binary32              fix2fp
//   SOL  dx = P r                   fpe, program SOLVE
//   DX   dx -> fixed (48 b)         fp2fix, saturation -> OVERFLOW
//   UPD  guard, x += dx             refused step -> ILL_CONDITIONED
//   OUT  x -> binary32, P read out  fix2fp; zeros if SINGULAR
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
    localparam integer R_FRAC = A_FRAC + X_FRAC;
    localparam integer RW     = 100;                    // residual / accumulator width
    localparam integer G_SH   = 62 - G_FRAC;            // W*M products carry 62 fraction bits
    localparam integer A_SH   = 31 + G_FRAC - A_FRAC;   // H*G products carry 31+G_FRAC
    localparam integer NC     = 7;                      // array columns: [H | y]
    localparam integer CW     = 8;                      // counter width
    localparam integer  NM1_I = N - 1;
    localparam [CW-1:0] NM1   = NM1_I[CW-1:0];          // last row / term index
    localparam [CW-1:0] C5    = 8'd5;
    localparam [CW-1:0] C6    = 8'd6;
    localparam [CW-1:0] C21   = 8'd21;

    // engine register layout (harness/model/src/fpe.rs, `layout`)
    localparam [5:0] REG_P  = 6'd3;
    localparam [5:0] REG_DX = 6'd24;
    localparam [5:0] REG_R  = 6'd30;
    localparam [5:0] REG_A  = 6'd36;

    // only the FPE_* constants are used here: the ROM function's copy is
    // dead code in this module, kept out of the coverage counts
    /* verilator lint_off UNUSEDPARAM */
    /* verilator coverage_off */
`include "fpe_rom.vh"
    /* verilator coverage_on */
    /* verilator lint_on UNUSEDPARAM */

    localparam [3:0] S_IDLE = 4'd0, S_P1 = 4'd1, S_P2 = 4'd2, S_CA = 4'd3,
                     S_INV = 4'd4, S_RES = 4'd5, S_CR = 4'd6, S_SOL = 4'd7,
                     S_DX = 4'd8, S_UPD = 4'd9, S_ADD = 4'd10, S_OUT = 4'd11;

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
    function [31:0] w_at(input [CW-1:0] i, input [CW-1:0] j);
        reg [2*CW-1:0] idx;
        begin
            idx  = i * N[CW-1:0] + {{CW{1'b0}}, j};
            w_at = w_w[{{(32-2*CW){1'b0}}, idx}];
        end
    endfunction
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

    function [31:0] y_at(input [CW-1:0] i);
        y_at = y_w[{24'd0, i} + 32'd0];
    endfunction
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
    reg            m_valid, m_first, m_last;
    reg  [47:0]    m_a;
    reg  [NC*48-1:0] m_b;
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
    wire g_we  = (state == S_P1) && m_ovalid;
    wire ab_we = (state == S_P2) && m_ovalid;
    genvar gr, gc;
    generate
        for (gc = 0; gc < NC; gc = gc + 1) begin : g_cap_col
            wire [47:0] g_val  = rhu(m_acc[gc*RW +: RW], G_SH);
            wire [47:0] ab_val = rhu(m_acc[gc*RW +: RW], A_SH);
            for (gr = 0; gr < N; gr = gr + 1) begin : g_cap_g
                reg [47:0] q;
                always @(posedge i_clk)
                    if (g_we && cr == gr) q <= g_val;
                assign g_w[gr*NC + gc] = q;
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

    // ==================================================================
    // Residual stage: r = (b << X_FRAC) - A x on the array
    // ==================================================================
    wire [6*6*48-1:0] mv_m;        // A[j][l], l < 6 (b is column 6 of ab_w)
    wire [6*48-1:0]   mv_v;        // x
    wire [6*RW-1:0]   mv_base;     // b_j << X_FRAC, sign-extended
    wire [6*RW-1:0]   mv_r;
    wire              mv_start, mv_load, mv_done;
    /* verilator lint_off UNUSEDSIGNAL */
    wire              mv_busy;     // the sequencer waits for mv_done instead
    /* verilator lint_on UNUSEDSIGNAL */
    generate
        for (sr = 0; sr < 6; sr = sr + 1) begin : g_mv
            for (sc = 0; sc < 6; sc = sc + 1) begin : g_m
                assign mv_m[(6*sr+sc)*48 +: 48] = ab_w[sr*NC + sc];
            end
            assign mv_v[sr*48 +: 48]    = x[sr];
            assign mv_base[sr*RW +: RW] = {{(RW-48){ab_w[sr*NC+6][47]}}, ab_w[sr*NC+6]} << X_FRAC;
            assign r[sr] = mv_r[sr*RW +: RW];
        end
    endgenerate

    matvec_mac #(.ROWS(6), .TERMS(6), .LANES(NC), .MW(48), .VW(48), .ACCW(RW)) u_matvec (
        .i_clk(i_clk), .i_reset(i_reset), .i_start(mv_start), .i_load(mv_load),
        .i_m_flat(mv_m), .i_v_flat(mv_v), .i_base_flat(mv_base),
        .o_arr_valid(mv_av), .o_arr_first(mv_af), .o_arr_last(mv_al),
        .o_arr_a(mv_a), .o_arr_b(mv_b), .i_arr_valid(m_ovalid), .i_arr_acc(m_acc),
        .o_busy(mv_busy), .o_done(mv_done), .o_r_flat(mv_r));

    // ==================================================================
    // Conversions
    // ==================================================================
    reg          ca_v;  reg [47:0]   ca_in;  reg [5:0] ca_tag [0:3];
    reg          cr_v;  reg [RW-1:0] cr_in;  reg [5:0] cr_tag [0:3];
    reg          cx_v;  reg [47:0]   cx_in;  reg [2:0] cx_tag [0:3];
    reg          cd_v;  reg [31:0]   cd_in;  reg [2:0] cd_tag [0:3];
    wire         ca_ov, cr_ov, cx_ov, cd_ov;
    wire [31:0]  ca_out, cr_out, cx_out;
    wire [47:0]  cd_out;
    /* verilator lint_off UNUSEDSIGNAL */
    wire [3:0]   cd_flags;   // only OF and NV matter here
    wire         e_busy;     // the sequencer waits for e_done instead
    /* verilator lint_on UNUSEDSIGNAL */

    /* verilator lint_off PINCONNECTEMPTY */
    fix2fp #(.WIDTH(48), .FRAC(A_FRAC)) u_ca (.i_clk(i_clk), .i_reset(i_reset),
        .i_valid(ca_v), .i_fix(ca_in), .o_valid(ca_ov), .o_result(ca_out), .o_flags());
    fix2fp #(.WIDTH(RW), .FRAC(R_FRAC)) u_cr (.i_clk(i_clk), .i_reset(i_reset),
        .i_valid(cr_v), .i_fix(cr_in), .o_valid(cr_ov), .o_result(cr_out), .o_flags());
    fix2fp #(.WIDTH(48), .FRAC(X_FRAC)) u_cx (.i_clk(i_clk), .i_reset(i_reset),
        .i_valid(cx_v), .i_fix(cx_in), .o_valid(cx_ov), .o_result(cx_out), .o_flags());
    /* verilator lint_on PINCONNECTEMPTY */
    fp2fix #(.WIDTH(48), .FRAC(X_FRAC)) u_cd (.i_clk(i_clk), .i_reset(i_reset),
        .i_valid(cd_v), .i_a(cd_in), .o_valid(cd_ov), .o_fix(cd_out), .o_flags(cd_flags));

    // tags travel with the 3-cycle conversions
    integer t;
    always @(posedge i_clk) begin
        for (t = 3; t > 0; t = t - 1) begin
            ca_tag[t] <= ca_tag[t-1];
            cr_tag[t] <= cr_tag[t-1];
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
    reg  [5:0]   e_ra;
    wire [31:0]  e_rd;

    fpe u_fpe (.i_clk(i_clk), .i_reset(i_reset), .i_start(e_start), .i_prog(e_prog),
        .o_busy(e_busy), .o_done(e_done), .o_singular(e_sing),
        .i_wr_en(e_wr), .i_wr_addr(e_wa), .i_wr_data(e_wd),
        .i_rd_addr(e_ra), .o_rd_data(e_rd));

    // ==================================================================
    // Refinement bookkeeping
    // ==================================================================
    reg  [47:0] this_max, prev_max, x_max;
    reg         flag_sing, flag_ovf, flag_ill;
    wire [47:0] cd_abs = cd_out[47] ? (~cd_out + 48'd1) : cd_out;
    // a refused step: did not halve the largest correction, and is still
    // above the noise floor (x_max >> 22) + 2 (core_model::step_refused)
    wire        refused = (pass != 8'd0) &&
                          ({this_max, 1'b0} > {1'b0, prev_max}) &&
                          ({1'b0, this_max} > ({23'd0, x_max[47:22]} + 49'd2));

    // CA, overlapped with P2: A[i][j], j <= i, is converted row by row as
    // soon as P2 has captured row i (its i + 1 conversions fit in the N
    // cycles P2 spends on the next row); (qa_i, qa_j) walks the lower
    // triangle, qa_cnt counts the words written into the engine
    reg  [2:0] qa_i, qa_j;
    reg        qa_run;
    reg  [4:0] qa_cnt;
    wire [5:0] qa_i6  = {3'd0, qa_i};
    wire [5:0] qa_j6  = {3'd0, qa_j};
    wire [5:0] qa_idx = qa_i6 * 6'd7 + qa_j6;                                   // word of ab_w
    wire [5:0] qa_tri = qa_j6 * 6'd6 - ((qa_j6 * (qa_j6 - 6'd1)) >> 1) + (qa_i6 - qa_j6); // < 21
    wire       qa_go  = qa_run && ((state == S_CA) || (state == S_P2 && {5'd0, qa_i} < cr));

    // saturating x + dx
    reg  [48:0] xs [0:5];
    integer j;
    always @(*) begin
        for (j = 0; j < 6; j = j + 1)
            xs[j] = {x[j][47], x[j]} + {dx[j][47], dx[j]};
    end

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
            m_valid <= 1'b0;
            ca_v    <= 1'b0;
            cr_v    <= 1'b0;
            cx_v    <= 1'b0;
            cd_v    <= 1'b0;
            e_start <= 1'b0;
            e_wr    <= 1'b0;
            o_x_flat <= {6*32{1'b0}};
            o_p_flat <= {21*32{1'b0}};
            o_flags  <= 3'd0;
            o_passes <= 8'd0;
            qa_run   <= 1'b0;
        end else begin
            o_done  <= 1'b0;
            m_valid <= 1'b0;
            ca_v    <= 1'b0;
            cr_v    <= 1'b0;
            cx_v    <= 1'b0;
            cd_v    <= 1'b0;
            e_start <= 1'b0;
            e_wr    <= 1'b0;

            // CA conversions and their engine writes (P2 and CA states)
            if (qa_go) begin
                ca_v      <= 1'b1;
                ca_in     <= ab_w[qa_idx];
                ca_tag[0] <= REG_A + qa_tri;
                if (qa_j == qa_i) begin
                    qa_j <= 3'd0;
                    qa_i <= qa_i + 3'd1;
                    if (qa_i == 3'd5) qa_run <= 1'b0;
                end else begin
                    qa_j <= qa_j + 3'd1;
                end
            end
            if (ca_ov) begin
                e_wr   <= 1'b1;
                e_wa   <= ca_tag[3];
                e_wd   <= ca_out;
                qa_cnt <= qa_cnt + 5'd1;
            end

            case (state)
            // ----------------------------------------------------------
            S_IDLE: if (i_start) begin
                o_busy    <= 1'b1;
                state     <= S_P1;
                running   <= 1'b1;
                ci <= 0; ck <= 0; cr <= 0;
                w_diag    <= w_is_diag;
                qa_i      <= 3'd0;
                qa_j      <= 3'd0;
                qa_cnt    <= 5'd0;
                qa_run    <= 1'b1;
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
            S_P1: begin
                if (running) begin
                    m_valid <= 1'b1;
                    m_first <= w_diag || (ck == 8'd0);
                    m_last  <= w_diag || (ck == NM1);
                    m_a     <= sx32(w_at(ci, ck));
                    for (c = 0; c < 6; c = c + 1)
                        m_b[c*48 +: 48] <= sx32(hsel[c]);
                    m_b[6*48 +: 48] <= sx32(y_at(ck));
                    if (w_diag || ck == NM1) begin
                        ck <= w_diag ? ci + 1 : 8'd0;
                        ci <= ci + 1;
                        if (ci == NM1) running <= 1'b0;
                    end else begin
                        ck <= ck + 1;
                    end
                end
                if (m_ovalid) begin
                    if (cr == NM1) begin
                        cr <= 0; ci <= 0; ck <= 0;
                        running <= 1'b1;
                        state <= S_P2;
                    end else begin
                        cr <= cr + 1;
                    end
                end
            end
            // ----------------------------------------------------------
            // P2: row j of [A | b], term i: a = H[i][j], b_c = G[i][c]
            S_P2: begin
                if (running) begin
                    m_valid <= 1'b1;
                    m_first <= (ck == 8'd0);
                    m_last  <= (ck == NM1);
                    m_a     <= sx32(h_t);
                    for (c = 0; c < NC; c = c + 1)
                        m_b[c*48 +: 48] <= gsel[c];
                    if (ck == NM1) begin
                        ck <= 0;
                        ci <= ci + 1;
                        if (ci == C5) running <= 1'b0;
                    end else begin
                        ck <= ck + 1;
                    end
                end
                if (m_ovalid) begin
                    cr <= cr + 1;          // rows captured (CA reads them)
                    if (cr == C5)
                        state <= S_CA;
                end
            end
            // ----------------------------------------------------------
            // CA: the conversions left after P2 (the last rows; see qa_go);
            // INV starts with the 21st write (it can only come in CA: the
            // last row is converted after P2 captured it)
            S_CA: if (ca_ov && qa_cnt == 5'd20) begin
                state   <= S_INV;
                e_start <= 1'b1;
                e_prog  <= FPE_INV_START[8:0];
            end
            // ----------------------------------------------------------
            S_INV: if (e_done) begin
                if (e_sing) begin
                    flag_sing <= 1'b1;
                    state     <= S_OUT;
                    running   <= 1'b1;
                    ci <= 0; cr <= 0;
                end else begin
                    state   <= S_RES;
                    running <= 1'b1;
                    ci <= 0; ck <= 0; cr <= 0;
                end
            end
            // ----------------------------------------------------------
            // RES: r_j = (b_j << XF) - sum_l A[j][l] x_l; pass 0 has x = 0
            S_RES: begin
                // pass 0: mv_load (r = b << XF) this cycle; later passes:
                // mv_start in the first cycle (running), then wait
                running <= 1'b0;
                if (mv_done) begin
                    state   <= S_CR;
                    running <= 1'b1;
                    ci <= 0; cr <= 0;
                end
            end
            // ----------------------------------------------------------
            // CR: r to binary32 into engine registers R..R+5
            S_CR: begin
                if (running) begin
                    cr_v      <= 1'b1;
                    cr_in     <= r[ci[2:0]];
                    cr_tag[0] <= REG_R + ci[5:0];
                    ci <= ci + 1;
                    if (ci == C5) running <= 1'b0;
                end
                if (cr_ov) begin
                    e_wr <= 1'b1;
                    e_wa <= cr_tag[3];
                    e_wd <= cr_out;
                    if (cr == C5) begin
                        cr <= 0;
                        ci <= 0;
                        state   <= S_SOL;
                        e_start <= 1'b1;
                        e_prog  <= FPE_SOLVE_START[8:0];
                    end else begin
                        cr <= cr + 1;
                    end
                end
            end
            // ----------------------------------------------------------
            // While the first SOLVE runs, P (final since INV, read-only
            // in SOLVE) is copied out through the external read port, one
            // word per cycle (SOLVE lasts longer than 21 cycles).
            S_SOL: begin
                if (pass == 8'd0 && ci < C21) begin
                    o_p_flat[ci*32 +: 32] <= e_rd;
                    ci <= ci + 1;
                end
                if (e_done) begin
                state    <= S_DX;
                running  <= 1'b1;
                ci <= 0; cr <= 0;
                this_max <= 48'd0;
                x_max    <= 48'd0;
                end
            end
            // ----------------------------------------------------------
            // DX: dx_j to fixed; running maxima of |dx| and |x|
            S_DX: begin
                if (running) begin
                    cd_v      <= 1'b1;
                    cd_in     <= e_rd;
                    cd_tag[0] <= ci[2:0];
                    ci <= ci + 1;
                    if (ci == C5) running <= 1'b0;
                end
                if (cd_ov) begin
                    dx[cd_tag[3]] <= cd_out;
                    if (cd_flags[1] || cd_flags[3]) flag_ovf <= 1'b1;
                    if (cd_abs > this_max) this_max <= cd_abs;
                    begin : xabs
                        reg [47:0] xa;
                        xa = x[cd_tag[3]][47] ? (~x[cd_tag[3]] + 48'd1) : x[cd_tag[3]];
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
            S_UPD: begin
                if (refused) begin
                    flag_ill <= 1'b1;
                    state    <= S_OUT;
                    running  <= 1'b1;
                    ci <= 0; cr <= 0;
                end else begin
                    state <= S_ADD;
                end
            end
            S_ADD: begin
                for (c = 0; c < 6; c = c + 1) begin
                    if (xs[c][48] != xs[c][47]) begin
                        flag_ovf <= 1'b1;
                        x[c] <= xs[c][48] ? {1'b1, 47'd0} : {1'b0, {47{1'b1}}};
                    end else begin
                        x[c] <= xs[c][47:0];
                    end
                end
                prev_max <= this_max;
                pass     <= pass + 8'd1;
                running  <= 1'b1;
                ci <= 0; ck <= 0; cr <= 0;
                state    <= (pass + 8'd1 == ITERS[7:0]) ? S_OUT : S_RES;
            end
            // ----------------------------------------------------------
            // OUT: x to binary32 (6 conversions, also when SINGULAR, so that
            // OUT takes 11 cycles for every outcome); P was copied out during
            // the first SOL; zeros if SINGULAR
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
                if (cx_ov)
                    o_x_flat[cx_tag[3]*32 +: 32] <= flag_sing ? 32'd0 : cx_out;
                if (!running && !cx_ov && ci >= C6) begin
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

    // residual stage control (S_RES): load on pass 0, start on later passes
    assign mv_load  = (state == S_RES) && (pass == 8'd0);
    assign mv_start = (state == S_RES) && (pass != 8'd0) && running;

    // engine read address: P during SOL (pass 0), dx during DX
    always @(*) begin
        if (state == S_SOL)
            e_ra = REG_P + ci[5:0];
        else
            e_ra = REG_DX + ci[5:0];
    end

endmodule

`default_nettype wire
