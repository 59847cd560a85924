// core_p_collect.v: P taken from the engine as INV writes it, then P in
// block fixed point (the core's P collection and PC).
//
// Purpose: P's 21 entries (upper triangle, row-major) are the INV
// program's pinned outputs: each is written exactly once, into engine
// register REG_P + k, and nothing else writes there during INV
// (harness/model/src/engine/fpe/). They are collected from the engine's three
// write ports as they are produced, with their largest biased exponent
// E_max. At INV's end (i_inv_done) PC converts them, LANES per cycle, to
// P_fx = round(P 2^(8 q_P)) with q_P = floor((172 - E_max) / 8), so that
// 2^38 <= max |P_fx| < 2^46 (docs/numerics.md, step 5).
//
// Pipeline: step m (entries LANES m .. LANES m + LANES - 1) is issued in
// cycle m after i_inv_done and written back (o_wb, o_wb_step) fp2fix's
// LATENCY cycles later; o_ready rises once the first K steps are back.
`default_nettype none

module core_p_collect #(
    parameter integer LANES  = 3,      // fp2fix lanes (entries converted per cycle)
    parameter [5:0]   REG_P  = 6'd3,   // engine register of P's entry 0
    parameter integer X_FRAC = 35      // fraction bits of the 48-bit P_fx words
) (
    input  wire               i_clk,       // clock
    input  wire               i_reset,     // synchronous, active high
    input  wire               i_start,     // a run starts: E_max and the count restart
    input  wire               i_e_busy,    // INV is running
    input  wire               i_wm_en,     // engine write port m
    input  wire [5:0]         i_wm_addr,
    input  wire [31:0]        i_wm_data,
    input  wire               i_wn_en,     // engine write port n
    input  wire [5:0]         i_wn_addr,
    input  wire [31:0]        i_wn_data,
    input  wire               i_wo_en,     // engine write port o
    input  wire [5:0]         i_wo_addr,
    input  wire [31:0]        i_wo_data,
    input  wire               i_inv_done,  // INV's last cycle, P regular (not a breakdown)
    input  wire               i_zero,      // clear P (a run with no answer: SINGULAR or a breakdown)
    output reg  [21*32-1:0]   o_p_flat,    // P (binary32), entry k at [k*32 +: 32]
    output wire               o_nonfinite, // E_max = 255: P cannot be scaled
    output reg  signed [9:0]  o_q_p,       // q_P (valid from the cycle after i_inv_done)
    output wire [2:0]         o_e_max_lo,  // E_max's low 3 bits (likewise; CERT's margin)
    output wire [7:0]         o_e_max,     // E_max itself (likewise; the rank proof's seed)
    output wire               o_wb,        // a step of P_fx is written back
    output wire [2:0]         o_wb_step,   // which step
    output wire [LANES*48-1:0] o_wb_flat,  // its entries, lane l at [l*48 +: 48]
    output wire               o_ready,     // the first K steps are back (MV may start)
    // simulation check only: MV (or the Newton step's first residual,
    // which reads a word of that column) reads column i_mv_term of P_fx
    input  wire               i_mv_read,
    input  wire [2:0]         i_mv_term
);

    // ==================================================================
    // Declarations. MV's term l reads column l of P, which is row l of
    // the upper triangle and the rows above it (words up to need(l) - 1),
    // in the l-th cycle after its start; one step is written per cycle, so
    // MV may start once K = max_l (step of word need(l) - 1) - l + 1 steps
    // are written (3 for three lanes)
    // ==================================================================
    localparam integer STEPS = (21 + LANES - 1) / LANES;
    function integer need(input integer l);   // 6 + 5 + ... + (6 - l)
        need = (l + 1) * 6 - (l * (l + 1)) / 2;
    endfunction
    function integer last_step(input integer l);
        last_step = (need(l) - 1) / LANES;     // the step writing word need(l) - 1
    endfunction
    // (elaboration only: left out of line and branch coverage)
    /* verilator coverage_off */
    function integer k_of(input integer lanes);
        integer l, v;
        begin
            k_of = 1;
            for (l = 0; l < 6; l = l + 1) begin
                v = (need(l) - 1) / lanes - l + 1;
                if (v > k_of) k_of = v;
            end
        end
    endfunction
    /* verilator coverage_on */
    localparam integer K = k_of(LANES);

    // ==================================================================
    // Collection: the three ports' writes into REG_P .. REG_P + 20
    // ==================================================================
    // An address is one of P's when its bit in IN_P is set: a lookup of
    // six address bits (one LUT6), not a subtract and a compare in
    // series. (These and the E_max update below are on the path from the
    // engine's write ports, which start in shift-register LUTs.) P's
    // entries fit the engine's 64 registers: REG_P + 21 <= 64.
    localparam [63:0] IN_P = ((64'd1 << 21) - 64'd1) << REG_P;
    wire       m_p  = i_e_busy && i_wm_en && IN_P[i_wm_addr];
    wire       n_p  = i_e_busy && i_wn_en && IN_P[i_wn_addr];
    wire       o_p  = i_e_busy && i_wo_en && IN_P[i_wo_addr];
    wire [7:0] m_e  = i_wm_data[30:23];
    wire [7:0] n_e  = i_wn_data[30:23];
    wire [7:0] o_e  = i_wo_data[30:23];
    reg  [7:0] emax;
    assign o_nonfinite = (emax == 8'hFF);
    assign o_e_max_lo  = emax[2:0];
    assign o_e_max     = emax;

    // E_max <= max(E_max, this edge's exponents): each port's exponent
    // compared with E_max and with the other ports' at once, then one
    // select (ties go to the first port; equal values either way)
    wire m_ge_n = (m_e >= n_e), m_ge_o = (m_e >= o_e), n_ge_o = (n_e >= o_e);
    wire take_m = m_p && (m_e > emax) && (!n_p || m_ge_n) && (!o_p || m_ge_o);
    wire take_n = n_p && (n_e > emax) && (!m_p || !m_ge_n) && (!o_p || n_ge_o);
    wire take_o = o_p && (o_e > emax) && (!m_p || !m_ge_o) && (!n_p || !n_ge_o);
    wire signed [9:0] q_p_next = $signed(10'd172 - {2'b00, emax}) >>> 3;

    integer k;
    always @(posedge i_clk) begin
        if (i_reset) begin
            o_p_flat <= {21*32{1'b0}};
        end else begin
            // (the outer test repeats the inner ones: a simulator skips
            // the 63 address compares on the cycles with no write of P)
            if (m_p || n_p || o_p)
                for (k = 0; k < 21; k = k + 1) begin
                    if (m_p && i_wm_addr == REG_P + k[5:0]) o_p_flat[k*32 +: 32] <= i_wm_data;
                    if (n_p && i_wn_addr == REG_P + k[5:0]) o_p_flat[k*32 +: 32] <= i_wn_data;
                    if (o_p && i_wo_addr == REG_P + k[5:0]) o_p_flat[k*32 +: 32] <= i_wo_data;
                end
            if (i_zero)
                o_p_flat <= {21*32{1'b0}};
        end
    end

    // ==================================================================
    // PC: step 0 in INV's last cycle, with q_P straight from E_max; later
    // steps with the registered q_P. Entry k at scale 2^(8 q_P - X_FRAC),
    // so that fp2fix at the x format gives round(P 2^(8 q_P)); an adjusted
    // exponent <= 0 is a zero (its product with 2^X_FRAC is below 2^-91,
    // which rounds to 0)
    // ==================================================================
    reg        run;                // steps 1.. being issued
    reg  [2:0] m_next;             // the next step
    reg  [2:0] cnt;                // steps written back
    wire       go0   = i_inv_done && !o_nonfinite;
    wire       issue = go0 || run;
    wire [2:0] mi    = go0 ? 3'd0 : m_next;
    wire signed [9:0] q_use = go0 ? q_p_next : o_q_p;
    assign o_ready = (cnt >= K[2:0]);

    // (o_p_flat as words: a word multiplexer, not a shifter over the bus)
    wire [31:0] p_w [0:20];
    genvar gi, gm;
    generate
        for (gi = 0; gi < 21; gi = gi + 1) begin : g_pw
            assign p_w[gi] = o_p_flat[gi*32 +: 32];
        end
    endgenerate
    wire [31:0] lane_in [0:LANES-1];
    generate
        for (gi = 0; gi < LANES; gi = gi + 1) begin : g_in
            wire [31:0] words [0:7];   // entries gi, gi + LANES, ... (< 21)
            for (gm = 0; gm < 8; gm = gm + 1) begin : g_m
                if (LANES * gm + gi < 21) begin : g_v
                    assign words[gm] = p_w[LANES*gm + gi];
                end else begin : g_z
                    assign words[gm] = 32'd0;
                end
            end
            wire [31:0] pw = words[mi];
            wire signed [12:0] eadj = $signed({5'd0, pw[30:23]}) + $signed({q_use, 3'b000})
                                    - $signed(X_FRAC[12:0]);
            assign lane_in[gi] = ((pw[30:23] == 8'd0) || (eadj <= 13'sd0))
                               ? {pw[31], 31'd0} : {pw[31], eadj[7:0], pw[22:0]};
        end
    endgenerate

    reg         cv_v;
    reg  [2:0]  cv_tag;
    reg  [31:0] cv_in [0:LANES-1];
    /* verilator lint_off UNUSEDSIGNAL */
    wire [LANES-1:0] cv_ov;        // the lanes run in step: lane 0's valid and tag stand for all
    /* verilator lint_on UNUSEDSIGNAL */
    /* verilator lint_off UNUSEDSIGNAL */
    wire [3:0]  cv_flags [0:LANES-1];   // never raised: P_fx < 2^46 by the choice of q_P
    /* verilator lint_on UNUSEDSIGNAL */
    /* verilator lint_off PINCONNECTEMPTY */
    generate
        for (gi = 0; gi < LANES; gi = gi + 1) begin : g_cv
            if (gi == 0) begin : g_tag
                fp2fix #(.WIDTH(48), .FRAC(X_FRAC), .TAG_W(3)) u_cvt (.i_clk(i_clk),
                    .i_reset(i_reset), .i_valid(cv_v), .i_a(cv_in[gi]), .i_tag(cv_tag),
                    .o_valid(cv_ov[gi]), .o_tag(o_wb_step), .o_fix(o_wb_flat[gi*48 +: 48]),
                    .o_flags(cv_flags[gi]));
            end else begin : g_notag
                fp2fix #(.WIDTH(48), .FRAC(X_FRAC), .TAG_W(1)) u_cvt (.i_clk(i_clk),
                    .i_reset(i_reset), .i_valid(cv_v), .i_a(cv_in[gi]), .i_tag(1'b0),
                    .o_valid(cv_ov[gi]), .o_tag(), .o_fix(o_wb_flat[gi*48 +: 48]),
                    .o_flags(cv_flags[gi]));
            end
        end
    endgenerate
    /* verilator lint_on PINCONNECTEMPTY */
    assign o_wb = cv_ov[0];

    integer l;
    always @(posedge i_clk) begin
        if (i_reset) begin
            cv_v <= 1'b0;
            run  <= 1'b0;
        end else begin
            cv_v <= 1'b0;
            if (take_m)
                emax <= m_e;
            else if (take_n)
                emax <= n_e;
            else if (take_o)
                emax <= o_e;
            if (go0)
                o_q_p <= q_p_next;
            if (issue) begin
                cv_v   <= 1'b1;
                for (l = 0; l < LANES; l = l + 1)
                    cv_in[l] <= lane_in[l];
                cv_tag <= mi;
                m_next <= mi + 3'd1;
                run    <= (mi != STEPS[2:0] - 3'd1);
            end
            if (cv_ov[0])
                cnt <= cnt + 3'd1;
            if (i_start) begin
                emax <= 8'd0;
                cnt  <= 3'd0;
            end
        end
    end

`ifndef SYNTHESIS
    // ==================================================================
    // Simulation check: MV's term l reads column l of P_fx after PC wrote it
    // (the Newton step's first residual, term l of which reads word l,
    // one of those, is checked as MV: stricter than it needs)
    // ==================================================================
    always @(posedge i_clk) begin
        if (!i_reset && i_mv_read && i_mv_term < 3'd6
            && last_step({29'd0, i_mv_term}) >= {29'd0, cnt}) begin
            $display("core_p_collect: MV term %0d reads P_fx before PC wrote it", i_mv_term);
            $stop;
        end
    end
`endif

endmodule

`default_nettype wire
