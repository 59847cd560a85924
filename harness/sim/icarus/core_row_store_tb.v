// core_row_store_tb.v: self-checking Icarus Verilog testbench of
// core_row_store.v ([A | b]'s rounding, the A shift and NORM).
//
// Purpose: checks the stored words against the bench's own reading of the
// documented arithmetic (docs/numerics.md, "Operation order", step 2), in
// exact 256-bit arithmetic. Each trial draws a target size for [A | b]
// (the bit length of its largest word, which sets s), then 6 rows of
// NC = 7 sums, some of them placed on a rounding tie at every position
// A_SH - s can take, and captures them as P2 does (i_ab_we, rows 0..5, one
// a cycle apart at random); it checks every word rhu(sum, A_SH) (the A
// format, before NORM: the top 48 bits of o_ab_wide's word, which the
// engine's loads read), pulses i_norm, serves i_norm_word from o_ab_wide
// as the core's word multiplexer does, and checks, once NORM is done
// (o_norm_busy falls 6 NC + 1 cycles later), o_shift = min(SH_MAX, max(0, 46
// - L)), L the largest bit length of the A-format words (of !v for v < 0),
// and every word of o_ab_flat rhu(sum, A_SH - s - A_EXT), 48 + A_EXT bits. G's rows (i_g_we, rhu(sum, G_SH)) are
// captured and checked too, with P2's rows between them. The bench fails
// when its trials miss a value of s. Run across parameter sets by
// harness/sim/tests/module_benches.rs. Prints "PASS <checks>" or
// "FAIL ..." and finishes.
`timescale 1ns / 1ps
`default_nettype none

module core_row_store_tb;
    parameter integer N      = 6;     // rows of G
    parameter integer RW     = 100;   // width of the sums
    parameter integer G_SH   = 18;    // G's rounding shift
    parameter integer A_SH   = 34;    // A's rounding shift (A format)
    parameter integer SH_MAX = 6;     // the largest A shift
    parameter integer A_EXT  = 4;     // the refined words' fraction bits beyond A_FRAC + s
    parameter integer SEED   = 1;     // $random seed
    parameter integer TRIALS = 300;   // runs

    localparam integer NC  = 7;
    localparam integer ABW = 49 + SH_MAX + A_EXT;
    localparam integer WA  = 48 + A_EXT;

    reg                 clk = 1'b0;
    reg                 reset = 1'b1;
    reg  [NC*RW-1:0]    acc = {NC*RW{1'b0}};
    reg                 g_we = 1'b0, ab_we = 1'b0, norm = 1'b0;
    reg  [7:0]          row = 8'd0;
    wire [N*NC*48-1:0]  g_flat;
    wire [6*NC*WA-1:0]  ab_flat;
    wire [6*NC*ABW-1:0] ab_wide;
    wire [5:0]          norm_idx;
    wire [2:0]          shift;
    wire                norm_busy;
    wire [ABW-1:0]      norm_word = ab_wide[norm_idx*ABW +: ABW];

    core_row_store #(.N(N), .NC(NC), .RW(RW), .G_SH(G_SH), .A_SH(A_SH), .SH_MAX(SH_MAX),
        .A_EXT(A_EXT), .LANES(3)) dut (.i_clk(clk), .i_acc(acc), .i_g_we(g_we), .i_ab_we(ab_we), .i_row(row),
        .i_pfx_we(1'b0), .i_pfx_step(3'd0), .i_pfx({3*48{1'b0}}), .i_reset(reset),
        .i_norm(norm), .o_norm_idx(norm_idx), .i_norm_word(norm_word), .o_g_flat(g_flat),
        .o_ab_flat(ab_flat), .o_ab_wide(ab_wide), .o_shift(shift), .o_norm_busy(norm_busy));

    always #5 clk = ~clk;

    integer seed, t, r, c, k, errors, checks, target, len, lmax, s_want, cyc, gap;
    integer shifts;
    reg signed [255:0] sums [0:6*NC-1];
    reg signed [255:0] gsum [0:N*NC-1];
    reg signed [255:0] want;

    // round half up: floor(v / 2^s + 1/2)
    function signed [255:0] rhu(input signed [255:0] x, input integer sh);
        rhu = (x + (256'sd1 <<< (sh - 1))) >>> sh;
    endfunction

    // bit length of a two's complement value (of !v for v < 0)
    function integer blen(input signed [255:0] x);
        integer b;
        reg signed [255:0] m;
        begin
            m = (x < 0) ? ~x : x;
            blen = 0;
            for (b = 0; b < 256; b = b + 1)
                if (m[b]) blen = b + 1;
        end
    endfunction

    // a random sum whose A-format word has bit length at most len
    function signed [255:0] draw(input integer ln);
        reg signed [255:0] x;
        begin
            x = {$random(seed)};
            x = (x << 32) | {$random(seed)};
            x = (x << 32) | {$random(seed)};
            x = (x << 32) | {$random(seed)};
            // magnitude below 2^(ln + A_SH - 1) (its word below 2^(ln-1))
            x = x & ((256'sd1 <<< (ln + A_SH - 1)) - 1);
            if ($random(seed) & 1) x = -x;
            draw = x;
        end
    endfunction

    initial begin
        seed = SEED;
        errors = 0; checks = 0; shifts = 0;
        repeat (3) @(posedge clk);
        #1 reset = 1'b0;
        for (t = 0; t < TRIALS; t = t + 1) begin
            // the largest word's bit length: around 46 - s for every s,
            // and the A format's full range now and then
            target = 46 - SH_MAX - 2 + ({$random(seed)} % (SH_MAX + 4));
            if (target > 47) target = 47;
            for (k = 0; k < 6 * NC; k = k + 1) begin
                sums[k] = draw(target - ({$random(seed)} % 3));
                // a tie at a position NORM may round at (A_SH - s' -
                // A_EXT, s' in 0..SH_MAX), or at P2's A_SH:
                // floor(sum / 2^p) 2^p + 2^(p-1)
                if (({$random(seed)} % 3) == 0) begin
                    gap = A_SH - A_EXT - ({$random(seed)} % (SH_MAX + 1));
                    if (({$random(seed)} % 4) == 0) gap = A_SH;
                    sums[k] = ((sums[k] >>> gap) <<< gap) + (256'sd1 <<< (gap - 1));
                end
            end
            // one word of bit length target exactly (its top bit set)
            k = {$random(seed)} % (6 * NC);
            sums[k] = (256'sd1 <<< (target - 1 + A_SH)) | (sums[k] & ((256'sd1 <<< (A_SH + 8)) - 1));
            for (k = 0; k < N * NC; k = k + 1)
                gsum[k] = draw(40 + G_SH - A_SH);
            // P1's rows of G, then P2's rows of [A | b], one a cycle or
            // with gaps
            for (r = 0; r < N; r = r + 1) begin
                @(negedge clk);
                for (c = 0; c < NC; c = c + 1) acc[c*RW +: RW] = gsum[r*NC + c][RW-1:0];
                row = r; g_we = 1'b1;
                @(negedge clk) g_we = 1'b0;
            end
            for (r = 0; r < 6; r = r + 1) begin
                gap = {$random(seed)} % 3;
                repeat (gap) @(negedge clk);
                for (c = 0; c < NC; c = c + 1) acc[c*RW +: RW] = sums[r*NC + c][RW-1:0];
                row = r; ab_we = 1'b1;
                @(negedge clk) ab_we = 1'b0;
                acc = {NC*RW{1'b1}};   // the array's sums move on
            end
            // the A format, before NORM; G
            lmax = 0;
            for (k = 0; k < 6 * NC; k = k + 1) begin
                want = rhu(sums[k], A_SH);
                len = blen(want);
                if (len > lmax) lmax = len;
                checks = checks + 1;
                if (ab_wide[k*ABW + ABW - 48 +: 48] !== want[47:0]) begin
                    errors = errors + 1;
                    if (errors < 8) $display("FAIL trial %0d word %0d before NORM: %h, want %h", t, k,
                                             ab_wide[k*ABW + ABW - 48 +: 48], want[47:0]);
                end
            end
            for (k = 0; k < N * NC; k = k + 1) begin
                want = rhu(gsum[k], G_SH);
                checks = checks + 1;
                if (g_flat[k*48 +: 48] !== want[47:0]) begin
                    errors = errors + 1;
                    if (errors < 8) $display("FAIL trial %0d G word %0d: %h, want %h", t, k,
                                             g_flat[k*48 +: 48], want[47:0]);
                end
            end
            s_want = 46 - lmax;
            if (s_want < 0) s_want = 0;
            if (s_want > SH_MAX) s_want = SH_MAX;
            shifts = shifts | (1 << s_want);
            // NORM: one word a cycle, 6 NC + 1 cycles
            @(negedge clk) norm = 1'b1;
            @(negedge clk) norm = 1'b0;
            cyc = 0;
            while (norm_busy && cyc < 1000) begin
                @(negedge clk);
                cyc = cyc + 1;
            end
            checks = checks + 1;
            if (cyc != 6 * NC + 1 || shift !== s_want[2:0]) begin
                errors = errors + 1;
                if (errors < 8) $display("FAIL trial %0d: NORM %0d cycles (want %0d), s %0d (want %0d)",
                                         t, cyc, 6 * NC + 1, shift, s_want);
            end
            for (k = 0; k < 6 * NC; k = k + 1) begin
                want = rhu(sums[k], A_SH - s_want - A_EXT);
                checks = checks + 1;
                if (want >= (256'sd1 <<< (WA - 1)) || want < -(256'sd1 <<< (WA - 1))) begin
                    errors = errors + 1;
                    $display("FAIL the bench: trial %0d word %0d does not fit at s %0d", t, k, s_want);
                end
                if (ab_flat[k*WA +: WA] !== want[WA-1:0]) begin
                    errors = errors + 1;
                    if (errors < 8) $display("FAIL trial %0d word %0d at s %0d: %h, want %h", t, k,
                                             s_want, ab_flat[k*WA +: WA], want[WA-1:0]);
                end
            end
        end
        if (shifts != (1 << (SH_MAX + 1)) - 1) begin
            errors = errors + 1;
            $display("FAIL the stimulus: shifts %b", shifts);
        end
        if (errors == 0)
            $display("PASS %0d (shifts %b)", checks, shifts);
        $finish;
    end

endmodule

`default_nettype wire
