// core_row_store.v: the rows of G (P1) and [A | b] (P2) as the MAC array
// finishes them, rounded half up to 48-bit words; [A | b] rounded again,
// finer, at the run's A shift and A_EXT more bits, to 48 + A_EXT-bit words
// (NORM); G's first 21 words double as P_fx once G is dead.
//
// Purpose: sums of a run come out of the array a row at a time, one word
// per column: G[i][c] = rhu(sum, G_SH) for the first N rows (i_g_we), then
// [A | b][j][c] = rhu(sum, A_SH) for the next 6 (i_ab_we), row i_row,
// each with the sum's next D = SH_MAX + 1 + A_EXT bits below it (d). From
// i_norm on (after the engine's loads have read the A-format words), NORM
// rewrites [A | b] a word a cycle (6 NC + 1 cycles: each word is read,
// registered, then rounded and written) as rhu(sum, A_SH - s - A_EXT), s =
// min(SH_MAX, max(0, 46 - L)) with L the largest bit length of the A-format
// words (docs/numerics.md, "Operation order", step 2), a word of WA = 48 +
// A_EXT bits: from the word {R, d} alone, since {R, d} - 2^(D-1) is
// floor(sum / 2^(A_SH - D)) and rounding half up that floor at a coarser
// position rounds the sum itself. After P2, PC writes P
// in block fixed point (P_fx) into G's words 0..20, LANES words a step
// (step m: words LANES m .. LANES m + LANES - 1). Every word has one
// source and a row enable: plain registers.
`default_nettype none

module core_row_store #(
    parameter integer N     = 6,    // rows of G
    parameter integer NC    = 7,    // words per row (array columns: [H | y])
    parameter integer RW    = 100,  // width of the array's sums
    parameter integer G_SH  = 18,   // rounding shift of G's sums
    parameter integer A_SH  = 34,   // rounding shift of A's and b's sums (A format)
    parameter integer SH_MAX = 6,   // the largest A shift s (o_shift's range, 1..7)
    parameter integer A_EXT = 4,    // fraction bits of the refined words beyond A_FRAC + s
    parameter integer LANES = 3     // P_fx words written per PC step
) (
    input  wire                  i_clk,      // clock
    input  wire [NC*RW-1:0]      i_acc,      // the array's sums, column c at [c*RW +: RW]
    input  wire                  i_g_we,     // the sums are G's row i_row
    input  wire                  i_ab_we,    // the sums are [A | b]'s row i_row
    input  wire [7:0]            i_row,      // the row
    input  wire                  i_pfx_we,   // a PC step is written back
    input  wire [2:0]            i_pfx_step, // which step
    input  wire [LANES*48-1:0]   i_pfx,      // its words, lane l at [l*48 +: 48]
    input  wire                  i_reset,    // synchronous, active high (NORM's walk)
    input  wire                  i_norm,     // NORM starts: s is taken, words 0..6 NC - 1 follow
    output wire [5:0]            o_norm_idx, // the word NORM reads (while o_norm_busy) ...
    input  wire [48+SH_MAX+A_EXT:0] i_norm_word,// ... that word of o_ab_wide, selected outside
    output wire [N*NC*48-1:0]    o_g_flat,   // G[i][c] (P_fx[k] for k < 21) at word NC i + c
    output wire [6*NC*(48+A_EXT)-1:0] o_ab_flat, // [A | b][j][l] at word NC j + l (l = 6 is b), after NORM
    output wire [6*NC*(49+SH_MAX+A_EXT)-1:0] o_ab_wide, // the stored words {R, d} (R the A format until NORM)
    output wire [2:0]            o_shift,    // s (valid from NORM's first row to the next run's)
    output wire                  o_norm_busy // NORM is rewriting [A | b]
);

    // ==================================================================
    // Parameter check (elaboration stops at a missing module)
    // ==================================================================
    localparam integer D   = SH_MAX + 1 + A_EXT; // bits kept below A's LSB
    localparam integer ABW = 48 + D;         // [A | b]'s stored word {R, d}
    localparam integer WA  = 48 + A_EXT;     // a refined word (after NORM)
    localparam integer DN  = D - A_EXT;      // NORM's shift at s = 0 (D - A_EXT - s at s)
    generate
        if (SH_MAX < 1 || SH_MAX > 7 || A_EXT < 0 || A_SH < D + 1 || A_SH + 48 > RW) begin : g_bad
            core_row_store_needs_consistent_widths u_bad ();
        end
    endgenerate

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

    // One process over every word: the hardware is the same registers,
    // each with one source and a row enable (word NC i + c of G loads
    // rhu(column c, G_SH) when i_g_we and i_row = i, or its P_fx lane when
    // i_pfx_we and i_pfx_step is its PC step; [A | b]'s likewise with
    // A_SH), and each column's rounding is one adder shared by its rows.
    // Written so, a simulator forms the roundings only in the cycles that
    // store them (docs/architecture.md, "Simulation speed").
    reg [N*NC*48-1:0] g_q;    // G[i][c] (P_fx[k] for k < 21) at word NC i + c
    reg [6*NC*ABW-1:0] ab_q;  // [A | b][j][l] = {R, d} at word NC j + l
    integer r, c;

    // ==================================================================
    // NORM's walk and the shift: s from the A-format words R (bits 46 down
    // to 46 - SH_MAX of R ^ sign: the highest one set is L - 1)
    // ==================================================================
    localparam integer NW = 6 * NC;    // words of [A | b]
    reg        n_rd;          // NORM reads word nw (stage A)
    reg        nb;            // NORM writes word nw - 1, read the cycle before (stage B)
    reg  [5:0] nw;            // the word NORM reads
    reg  [ABW-1:0] n_word_q;  // the word it read the cycle before
    wire [NC*ABW-1:0] col_bus;   // the column buses (below)
    reg  [2:0] s_q;           // s
    reg  [2:0] s_new;         // s of the words now stored
    reg  [SH_MAX:0] lead;     // OR over the captured words of (R ^ sign)[46 -: SH_MAX + 1]
    reg  [SH_MAX:0] row_lead; // ... over the words of the row P2 captures now
    reg  [SH_MAX+1:0] rw;     // a word's bits 47 (sign) down to 46 - SH_MAX
    integer k;
    always @(*) begin
        row_lead = {(SH_MAX+1){1'b0}};
        for (k = 0; k < NC; k = k + 1) begin
            rw       = col_bus[k*ABW + D + 46 - SH_MAX +: SH_MAX + 2];
            row_lead = row_lead | (rw[SH_MAX:0] ^ {(SH_MAX+1){rw[SH_MAX+1]}});
        end
        s_new = SH_MAX[2:0];
        for (k = 0; k <= SH_MAX; k = k + 1)
            // bit 46 - SH_MAX + k set: L = 47 - SH_MAX + k, s = max(0, SH_MAX - 1 - k)
            if (lead[k]) s_new = (k >= SH_MAX - 1) ? 3'd0 : (SH_MAX[2:0] - 3'd1 - k[2:0]);
    end
    localparam integer NW_LAST_I = NW - 1;
    localparam [5:0]   NW_LAST   = NW_LAST_I[5:0];
    always @(posedge i_clk) begin
        // (row 0 restarts the OR: every run captures rows 0..5 before NORM)
        if (i_ab_we) lead <= ((i_row == 8'd0) ? {(SH_MAX+1){1'b0}} : lead) | row_lead;
        if (n_rd) n_word_q <= i_norm_word;
        if (i_reset) begin
            n_rd <= 1'b0;
            nb   <= 1'b0;
            nw   <= 6'd0;
        end else begin
            nb <= n_rd;
            if (i_norm) begin
                n_rd <= 1'b1;
                nw   <= 6'd0;
                s_q  <= s_new;
            end else if (n_rd) begin
                // (nw ends at NW: stage B writes word nw - 1)
                if (nw == NW_LAST) n_rd <= 1'b0;
                nw <= nw + 6'd1;
            end
        end
    end
    assign o_shift     = s_q;
    assign o_norm_busy = n_rd || nb;

    // ==================================================================
    // A word's sources: P2's capture {rhu(sum, A_SH), d} (d the sum's next
    // D bits, its top bit flipped: {R, d} = floor(sum / 2^(A_SH - D)) +
    // 2^(D-1)), or NORM's {rhu({R, d} - 2^(D-1), D - s), 0} of itself
    // (word nw). In hardware one source bus per column (the column's sum,
    // or NORM's one rounding unit: an adder and a shifter behind a word
    // multiplexer) and a word enable.
    // ==================================================================
    // k = DN - s in [1, DN]: rhu(t, k) = (t + 2^(k-1)) >>> k, t = {R, d} - 2^(D-1).
    // The addend and the shift are tables of s_q (constants per s: no
    // arithmetic on s_q in front of the adder and the shifter)
    reg  [ABW-1:0] n_add;
    integer ka, kb;               // (one loop variable per process)
    always @(*) begin
        n_add = {ABW{1'b0}};
        for (ka = 0; ka <= SH_MAX; ka = ka + 1)
            if ({29'd0, s_q} == ka)
                n_add = ({{(ABW-1){1'b0}}, 1'b1} << (DN - 1 - ka)) - ({{(ABW-1){1'b0}}, 1'b1} << (D - 1));
    end
    // word nw of [A | b] comes from outside (the multiplexer the engine's
    // loads read through, idle by then), registered (stage A)
    wire [ABW-1:0] n_word = n_word_q;
    wire [5:0]     nw_w   = nw - 6'd1;   // the word stage B writes
    assign o_norm_idx = nw;
    function [ABW-1:0] captured(input [RW-1:0] v);
        captured = {rhu(v, A_SH), ~v[A_SH-1], v[A_SH-2 -: D-1]};
    endfunction
    wire [ABW-1:0] n_sum = n_word + n_add;
    /* verilator lint_off UNUSEDSIGNAL */
    reg  [ABW-1:0] n_t;          // n_sum >>> (DN - s): its top DN bits are the sign
    /* verilator lint_on UNUSEDSIGNAL */
    always @(*) begin
        n_t = n_sum;
        for (kb = 0; kb <= SH_MAX; kb = kb + 1)
            if ({29'd0, s_q} == kb) n_t = $signed(n_sum) >>> (DN - kb);
    end
    wire [ABW-1:0] n_ren = {n_t[WA-1:0], {DN{1'b0}}};
    // the column buses (structural, so that every row shares them)
    genvar gb;
    generate
        for (gb = 0; gb < NC; gb = gb + 1) begin : g_bus
            assign col_bus[gb*ABW +: ABW] = nb ? n_ren : captured(i_acc[gb*RW +: RW]);
        end
    endgenerate

    always @(posedge i_clk) begin
        if (i_g_we || i_pfx_we)
            for (r = 0; r < N; r = r + 1)
                for (c = 0; c < NC; c = c + 1)
                    if (i_g_we && {24'd0, i_row} == r)
                        g_q[(r*NC + c)*48 +: 48] <= rhu(i_acc[c*RW +: RW], G_SH);
                    else if (i_pfx_we && r*NC + c < 21 && {29'd0, i_pfx_step} == (r*NC + c) / LANES)
                        g_q[(r*NC + c)*48 +: 48] <= i_pfx[((r*NC + c) % LANES)*48 +: 48];
        // one source per column, col_bus (NORM's rounding of word nw, or
        // the column's sum), loaded by the word NORM walks or by P2's row
        if (nb || i_ab_we)
            for (r = 0; r < 6; r = r + 1)
                for (c = 0; c < NC; c = c + 1)
                    if (nb ? ({26'd0, nw_w} == r*NC + c) : ({24'd0, i_row} == r))
                        ab_q[(r*NC + c)*ABW +: ABW] <= col_bus[c*ABW +: ABW];
    end

    assign o_g_flat  = g_q;
    assign o_ab_wide = ab_q;
    genvar gc;
    generate
        for (gc = 0; gc < 6 * NC; gc = gc + 1) begin : g_ab
            assign o_ab_flat[gc*WA +: WA] = ab_q[gc*ABW + DN +: WA];
        end
    endgenerate

`ifndef SYNTHESIS
    // ==================================================================
    // Simulation check: P2 captures no row while NORM rewrites them
    // ==================================================================
    always @(posedge i_clk) begin
        if (!i_reset && nb && i_ab_we) begin
            $display("core_row_store: a row of [A | b] captured during NORM");
            $stop;
        end
    end
`endif

endmodule

`default_nettype wire
