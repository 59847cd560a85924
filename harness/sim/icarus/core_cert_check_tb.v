// core_cert_check_tb.v: self-checking Icarus Verilog testbench of
// core_cert_check.v (the inverse's certificate, CERT).
//
// Purpose: checks o_fail, o_done and o_s against the bench's own reading
// of the documented test (docs/numerics.md, "The certificate (CERT)"),
// in exact 256-bit arithmetic: S = 8 q_P + A_FRAC + s (s the A shift);
// not certified unless CERT_LSB <= S <= S_MAX; per row j, m + sum_c
// e_jc < 2^(S - CERT_LSB) with h = r_jc >>> CERT_LSB, e = h + 1 (h >= 0)
// or -h (h < 0), summed per row j (lane j over the six columns), m = K
// 2^(46 + A_EXT - CERT_LSB - rem + i_u_inc), rem = (172 -
// E_max) mod 8 (i_u_inc: P_fx holds the Newton step's P', u one more),
// K = CERT_KA + ceil(CERT_KG 2^s / 2^CERT_KG_SH). Each trial draws s, q_P
// (S in range, and on both sides of it), E_max's low bits, i_u_inc and
// six columns of six lanes; in most trials the last column's lanes are
// chosen so that each row's sum lands exactly on 2^(S - CERT_LSB) - 1
// (certified) or on 2^(S - CERT_LSB) (not), the rest are random magnitudes of either
// sign with random low bits. The columns come as the core presents them:
// i_col_done, then the sums held on i_r_flat for 10 cycles. o_done must
// pulse 9 cycles after the sixth column's i_col_done, and only then; a
// reset while a failing column is read leaves no verdict behind. Run
// across parameter sets by harness/sim/tests/module_benches.rs. Prints
// "PASS <checks>" or "FAIL ..." and finishes.
`timescale 1ns / 1ps
`default_nettype none

module core_cert_check_tb;
    parameter integer RW       = 104;   // width of the sums
    parameter integer A_FRAC   = 45;    // S = 8 q_P + A_FRAC
    parameter integer A_EXT    = 4;     // the margin's unit, 2^A_EXT of CERT_LSB's
    parameter integer CERT_LSB = 40;    // the bounds' granularity
    parameter integer S_MAX    = 100;   // the largest S accepted
    parameter integer CERT_KA  = 2;     // the margin's factor: A's part
    parameter integer CERT_KG  = 216;   // ... G's, times 2^(s - CERT_KG_SH) rounded up
    parameter integer CERT_KG_SH = 4;
    parameter integer SEED     = 1;     // $random seed
    parameter integer TRIALS   = 400;   // certificates

    localparam integer HW = RW - CERT_LSB;

    reg                clk = 1'b0;
    reg                reset = 1'b1;
    reg                clear = 1'b0;
    reg                col_done = 1'b0;
    reg  [6*RW-1:0]    r_flat = {6*RW{1'b0}};
    reg  signed [9:0]  q_p = 10'sd0;
    reg  [2:0]         e_lo = 3'd0;
    reg  [2:0]         a_sh = 3'd0;
    reg                u_inc = 1'b0;
    wire [6:0]         o_s;
    wire [(RW+7)/8-1:0] o_s_hi;
    wire [7:0]         o_s_lo;
    wire               o_fail, o_done;

    core_cert_check #(.RW(RW), .A_FRAC(A_FRAC), .A_EXT(A_EXT), .CERT_LSB(CERT_LSB), .S_MAX(S_MAX),
        .CERT_KA(CERT_KA), .CERT_KG(CERT_KG), .CERT_KG_SH(CERT_KG_SH)) dut (.i_clk(clk),
        .i_reset(reset), .i_clear(clear), .i_shift(a_sh),
        .i_col_done(col_done), .i_r_flat(r_flat), .i_q_p(q_p), .i_e_max_lo(e_lo),
        .i_u_inc(u_inc), .o_s(o_s), .o_s_hi(o_s_hi), .o_s_lo(o_s_lo), .o_fail(o_fail), .o_done(o_done));

    always #5 clk = ~clk;

    integer seed, t, c, j, b, s, st, rem, errors, checks, fails, passes, edges, dones;
    integer out_lo, out_hi, kind, fail_col, kf, shifts, sh, incs;   // (fail_col: the failing row)
    reg signed [255:0] lim, m, e, h, r, low, rnd;
    reg signed [255:0] rsum [0:5];     // the rows' sums
    reg want_fail;

    // the bound e of one lane's r (the bench's reading of the module's)
    task bound_of;
        input signed [255:0] rv;
        output signed [255:0] ev;
        reg signed [255:0] hv;
        begin
            hv = rv >>> CERT_LSB;
            ev = (hv >= 0) ? hv + 1 : -hv;
        end
    endtask

    // an r whose bound is ev (>= 1), of sign neg, with random low bits
    task r_of;
        input signed [255:0] ev;
        input                neg;
        output signed [255:0] rv;
        begin
            low = {$random(seed)} ;
            low = (low << 32) | {$random(seed)};
            low = low & ((256'sd1 <<< CERT_LSB) - 1);
            if (neg)
                rv = ((-ev) <<< CERT_LSB) + low;     // h = -e
            else
                rv = ((ev - 1) <<< CERT_LSB) + low;  // h = e - 1
        end
    endtask

    // o_done only when expected
    always @(posedge clk)
        if (!reset && o_done) dones = dones + 1;

    initial begin
        seed = SEED;
        errors = 0; checks = 0; fails = 0; passes = 0; edges = 0; dones = 0;
        out_lo = 0; out_hi = 0; shifts = 0; incs = 0;
        repeat (3) @(posedge clk);
        #1 reset = 1'b0;
        for (t = 0; t < TRIALS; t = t + 1) begin
            // q_P: S mostly in range, sometimes just outside either end
            kind = {$random(seed)} % 8;
            if (kind == 0)
                s = CERT_LSB - 1 - ({$random(seed)} % 16);
            else if (kind == 1)
                s = S_MAX + 1 + ({$random(seed)} % 16);
            else
                s = CERT_LSB + ({$random(seed)} % (S_MAX - CERT_LSB + 1));
            // the A shift, then S = 8 q_P + A_FRAC + s: the nearest q_P,
            // and S from it
            // (sh, an integer: the arithmetic below is signed)
            sh = {$random(seed)} % 8;
            a_sh = sh[2:0];
            shifts = shifts | (1 << sh);
            q_p = (s - A_FRAC - sh) / 8;
            s = 8 * q_p + A_FRAC + sh;
            // kind 2: one row on 2^(S - CERT_LSB) exactly; 3: random
            // sums; else every row just below it
            kind = {$random(seed)} % 6;
            fail_col = {$random(seed)} % 6;
            e_lo = $random(seed);
            u_inc = $random(seed);
            incs = incs + u_inc;
            rem = (4 - e_lo) & 7;
            st = s - CERT_LSB;
            lim = 256'sd1 <<< (st < 0 ? 0 : st);
            kf = CERT_KA + ((CERT_KG << sh) + (1 << CERT_KG_SH) - 1) / (1 << CERT_KG_SH);
            m = kf * (256'sd1 <<< (46 + A_EXT - CERT_LSB - rem + u_inc));
            want_fail = (s < CERT_LSB) || (s > S_MAX);
            if (want_fail) out_lo = out_lo + (s < CERT_LSB);
            if (want_fail) out_hi = out_hi + (s > S_MAX);
            // a START: clear, then the columns
            @(negedge clk) clear = 1'b1;
            @(negedge clk) clear = 1'b0;
            repeat (2) @(negedge clk);
            for (j = 0; j < 6; j = j + 1) rsum[j] = m;
            for (c = 0; c < 6; c = c + 1) begin
                for (j = 0; j < 6; j = j + 1) begin
                    // random magnitudes up to about lim / 8 (or tiny)
                    rnd = {$random(seed)};
                    rnd = (rnd << 32) | {$random(seed)};
                    rnd = (rnd << 32) | {$random(seed)};
                    e = 1 + (rnd % ((lim >>> 3) + 1));
                    if (({$random(seed)} % 4) == 0) e = 1 + ({$random(seed)} % 4);
                    // the last column: each row's sum on the boundary, just
                    // below it except in the failing row of a failing
                    // trial (kind 2), and random in kind 3
                    if (c == 5 && kind != 3 && !want_fail) begin
                        e = lim - rsum[j] - ((kind == 2 && j == fail_col) ? 0 : 1);
                        if (e < 1) e = 1;
                    end
                    // keep r within RW bits: |h| < 2^(HW - 2)
                    if (e >= (256'sd1 <<< (HW - 2))) e = (256'sd1 <<< (HW - 2)) - 1;
                    r_of(e, {$random(seed)} % 2, r);
                    bound_of(r, h);
                    if (h != e) begin
                        errors = errors + 1;
                        $display("FAIL the bench's own bound: %0d for %0d", h, e);
                    end
                    rsum[j] = rsum[j] + e;
                    r_flat[j*RW +: RW] = r[RW-1:0];
                end
                col_done = 1'b1;
                @(negedge clk) col_done = 1'b0;
                // the sums stay 10 cycles, as the next column's product takes
                repeat (9) @(negedge clk);
            end
            for (j = 0; j < 6; j = j + 1) begin
                if (rsum[j] >= lim) want_fail = 1'b1;
                edges = edges + (rsum[j] == lim || rsum[j] == lim - 1);
            end
            // o_done 9 cycles after the sixth column's col_done: 10 negedges
            // have passed since (the loop's), so it came one cycle ago
            checks = checks + 1;
            if (o_fail !== want_fail) begin
                errors = errors + 1;
                if (errors < 8)
                    $display("FAIL trial %0d: S %0d rem %0d: o_fail %b, want %b", t, s, rem,
                             o_fail, want_fail);
            end
            if (dones != t + 1) begin
                errors = errors + 1;
                if (errors < 8)
                    $display("FAIL trial %0d: %0d done pulses, want %0d", t, dones, t + 1);
            end
            if (!want_fail && (o_s !== s[6:0] || o_s_hi !== ({{((RW+7)/8-1){1'b0}}, 1'b1} << (s / 8))
                               || o_s_lo !== (8'd1 << (s % 8)))) begin
                errors = errors + 1;
                $display("FAIL trial %0d: o_s %0d (one-hots %b %b), want %0d", t, o_s, o_s_hi, o_s_lo, s);
            end
            fails = fails + want_fail;
            passes = passes + !want_fail;
        end
        // a reset while a failing column is being read: no verdict after it
        // (o_fail stays 0, no o_done)
        q_p = (CERT_LSB + 8 - A_FRAC) / 8 + 1;
        @(negedge clk) clear = 1'b1;
        @(negedge clk) clear = 1'b0;
        for (j = 0; j < 6; j = j + 1)
            r_flat[j*RW +: RW] = {2'b01, {(RW-2){1'b0}}};   // far above 1
        col_done = 1'b1;
        @(negedge clk) col_done = 1'b0;
        repeat (3) @(negedge clk);
        reset = 1'b1;
        @(negedge clk) reset = 1'b0;
        t = dones;
        repeat (12) @(negedge clk);
        checks = checks + 1;
        if (o_fail !== 1'b0 || dones != t) begin
            errors = errors + 1;
            $display("FAIL after a reset mid-column: o_fail %b, %0d done pulses", o_fail, dones - t);
        end
        if (fails == 0 || passes == 0 || edges < TRIALS || out_lo == 0 || out_hi == 0
            || shifts != 255 || incs == 0 || incs == TRIALS) begin
            errors = errors + 1;
            $display("FAIL the stimulus: %0d certified, %0d not, %0d rows on the boundary, S out of range %0d below / %0d above, shifts %b, u + 1 in %0d",
                     passes, fails, edges, out_lo, out_hi, shifts, incs);
        end
        if (errors == 0)
            $display("PASS %0d (%0d certified, %0d not, %0d rows on the boundary)", checks,
                     passes, fails, edges);
        $finish;
    end

endmodule

`default_nettype wire
