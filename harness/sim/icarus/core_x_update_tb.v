// core_x_update_tb.v: self-checking Icarus Verilog testbench of
// core_x_update.v (the iterate x, its correction dx and the step guard).
//
// Purpose: drives runs of refinement passes the way the sequencer does
// (i_clear, then per pass i_dxs_begin, dx_0..dx_5 on consecutive cycles,
// the guard read, i_apply unless the step is refused) and checks, against
// the bench's own reading of the documented arithmetic (docs/numerics.md,
// step 5 of the operation order; harness/model/src/model/core_model/,
// `step_refused`):
// - x_new_j = sat48(x_j + dx_j) and its saturation bit, both from the dx
//   register and, in the cycle dx_j is written, from i_dx (the bypass the
//   next pass's residual reads);
// - o_refused = !first && max|dx| > max|dx_prev| && max|dx| > (max|x| >>
//   22) + 2, with max|x| over x before the step and max|dx_prev| the
//   largest |dx| of the step last applied (0 after i_clear);
// - x after i_apply and after i_clear;
// - o_converged in the cycle after i_apply: false after a slow step
//   (`step_slow`: !first && 2 max|dx| > max|dx_prev| && max|dx| above the
//   floor); otherwise, with Lm, Lp, Lx the bit lengths of max|dx|,
//   max|dx_prev| and max|x| (x before the step) and LF = max(Lx - 24, 2),
//   Lm + 21 <= Lx or Lm <= 1 or 2 Lm + 2 <= Lp + LF
//   (`core_model::converged`).
// The corrections are drawn to sit on the guard's edges: the largest |dx|
// at the noise floor (floor - 1 .. floor + 2, and at random up to 2^27
// above it), at half the step before (-1 .. +2), at the step before
// (-1 .. +2), at half the step before where the convergence test's first
// clause holds (the slow edge under the test), at the floor after a step
// of about 1.5 floors (the slow verdict's floor edge), at random sizes, and
// pushing x past the format's bounds. Run across seeds by
// harness/sim/tests/module_benches.rs. Prints "PASS <checks> ..." or
// "FAIL ..." and finishes; it fails as well when its runs together missed
// one side of an edge of the guard: max|dx| at the floor (kept) and one
// above it (refused), each with max|dx| > max|dx_prev|; max|dx| equal to
// max|dx_prev| (kept) and one above it (refused), each above the floor;
// 2 max|dx| equal to max|dx_prev| (converged) and one above it (slow:
// not converged), each above the floor and with the test's clauses true;
// max|dx| at the floor (converged) and one above it (slow), each with
// max|dx_prev| / 2 < max|dx| <= max|dx_prev| and the test's clauses true;
// or a saturation; or a verdict of the convergence test either way on
// each of its three clauses' edges (Lm + 21 = Lx kept and Lx + 1 not,
// each with the other clauses false and the step not slow; likewise
// 2 Lm + 2 = Lp + LF and one more).
`timescale 1ns / 1ps
`default_nettype none

module core_x_update_tb;
    parameter integer SEED = 1;     // $random seed
    parameter integer RUNS = 1500;  // runs of up to 6 passes

    localparam [47:0] POS_SAT = {1'b0, {47{1'b1}}};
    localparam [47:0] NEG_SAT = {1'b1, 47'd0};

    // ==================================================================
    // Declarations: the device and the bench's own state of it
    // ==================================================================
    reg             clk = 1'b0;
    reg             clear = 1'b0;
    reg             dxs_begin = 1'b0;
    reg             dx_valid = 1'b0;
    reg  [2:0]      dx_tag = 3'd0;
    reg  [47:0]     dx_in = 48'd0;
    reg  [47:0]     dx_abs_in = 48'd0;
    reg             apply = 1'b0;
    reg             first_pass = 1'b0;
    wire [6*48-1:0] x_flat;
    wire [6*48-1:0] x_new_flat;
    wire [5:0]      x_new_sat;
    wire            refused;
    wire            converged;

    core_x_update dut (
        .i_clk(clk), .i_clear(clear), .i_dxs_begin(dxs_begin),
        .i_dx_valid(dx_valid), .i_dx_tag(dx_tag), .i_dx(dx_in),
        .i_dx_abs(dx_abs_in), .i_apply(apply), .i_first_pass(first_pass),
        .o_x_flat(x_flat), .o_x_new_flat(x_new_flat),
        .o_x_new_sat(x_new_sat), .o_refused(refused), .o_converged(converged)
    );

    always #5 clk = ~clk;

    reg  [47:0] mx  [0:5];   // x
    reg  [47:0] mdx [0:5];   // dx of this step
    reg  [47:0] m_prev;      // largest |dx| of the step last applied
    reg  [47:0] m_this;      // largest |dx| of this step
    reg  [47:0] m_xmax;      // largest |x| before this step
    integer seed, errors, checks, refusals, sats, run, pass, j, mode, big, len;
    // the guard's edges hit, each side: at the floor, one above it;
    // max|dx| equal to max|dx_prev|, one above it (refused); twice max|dx|
    // equal to max|dx_prev|, one above it (slow), under a true test
    integer e_floor_kept, e_floor_ref, e_grow_kept, e_grow_ref, e_half_kept, e_half_ref;
    // the slow verdict's floor edge under a true test: at the floor
    // (converged), one above it (slow)
    integer e_sfloor_conv, e_sfloor_slow;
    // the convergence test's edges: clause 1 (Lm + 21 vs Lx) on and just
    // off, clause 3 (2 Lm + 2 vs Lp + LF) on and just off, others false
    integer e_c1_on, e_c1_off, e_c3_on, e_c3_off;
    integer lm, lp, lx, lf;
    reg         want_conv;
    reg  [63:0] rnd;
    reg  [47:0] mag, target, flr, v;
    reg         want_ref, want_slow, test_true;

    // ==================================================================
    // The documented arithmetic
    // ==================================================================
    function integer bitlen(input [47:0] a);     // floor(log2 a) + 1, 0 for 0
        integer b;
        begin
            bitlen = 0;
            for (b = 0; b < 48; b = b + 1)
                if (a[b]) bitlen = b + 1;
        end
    endfunction

    function [47:0] abs48(input [47:0] a);       // |a| (2^47 for -2^47)
        abs48 = a[47] ? (~a + 48'd1) : a;
    endfunction

    function [48:0] sum49(input [47:0] a, input [47:0] b);
        sum49 = {a[47], a} + {b[47], b};
    endfunction

    function sat_of(input [47:0] a, input [47:0] b);
        reg [48:0] s;
        begin
            s = sum49(a, b);
            sat_of = (s[48] != s[47]);
        end
    endfunction

    function [47:0] satsum(input [47:0] a, input [47:0] b);
        reg [48:0] s;
        begin
            s = sum49(a, b);
            satsum = (s[48] == s[47]) ? s[47:0] : (s[48] ? NEG_SAT : POS_SAT);
        end
    endfunction

    // ==================================================================
    // Stimulus helpers
    // ==================================================================
    // a random magnitude below 2^len (len 0..47)
    task rand_mag;
        input integer l;
        output [47:0] m;
        begin
            rnd = {$random(seed), $random(seed)};
            m = (l <= 0) ? 48'd0 : (rnd[47:0] & ((48'd1 << l) - 48'd1));
        end
    endtask

    // a signed dx of magnitude m (m <= 2^47; 2^47 only as -2^47)
    task signed_of;
        input [47:0] m;
        output [47:0] d;
        begin
            rnd[0] = $random(seed);
            if (m == 48'h8000_0000_0000 || rnd[0])
                d = ~m + 48'd1;
            else
                d = m;
        end
    endtask

    task fail;
        input [8*40-1:0] what;
        begin
            errors = errors + 1;
            if (errors <= 10)
                $display("FAIL run %0d pass %0d: %0s", run, pass, what);
        end
    endtask

    // ==================================================================
    // One pass: DXS writes dx_0..dx_5, the guard, UPD
    // ==================================================================
    task one_pass;
        input integer first;
        output integer applied;
        integer k;
        begin
            // the largest |dx| of the step, chosen on the guard's edges
            m_xmax = 48'd0;
            for (k = 0; k < 6; k = k + 1)
                if (abs48(mx[k]) > m_xmax) m_xmax = abs48(mx[k]);
            flr = (m_xmax >> 22) + 48'd2;
            rnd = {$random(seed), $random(seed)};
            case (first ? ((mode == 2 || mode == 6 || mode == 7) ? 2 : 3) : mode)
                0: begin  // at the noise floor
                    case (rnd[2:0])
                        3'd0: target = flr - 48'd1;
                        3'd1: target = flr;
                        3'd2: target = flr + 48'd1;
                        3'd3: target = flr + 48'd2;
                        default: target = flr + {21'd0, rnd[39:13]};
                    endcase
                end
                1: begin  // at half the step before
                    target = (m_prev >> 1) + {46'd0, rnd[1:0]} - 48'd1;
                end
                5: begin  // at the step before
                    target = m_prev + {46'd0, rnd[1:0]} - 48'd1;
                end
                7: begin  // the slow verdict's floor edge
                    if (pass == 1)   // about 1.5 floors
                        target = flr + (flr >> 1);
                    else             // the floor, or one above it
                        target = flr + {47'd0, rnd[0]};
                end
                6: begin  // the slow edge under the test's first clause
                    if (pass == 1)   // about 1.25 2^-21 max|x|
                        target = (m_xmax >> 21) + (m_xmax >> 23);
                    else             // then half of it, -1 .. +2
                        target = (m_prev >> 1) + {46'd0, rnd[1:0]} - 48'd1;
                end
                4: begin  // on the convergence test's edges
                    lx = bitlen(m_xmax);
                    lp = bitlen(m_prev);
                    lf = (lx > 26) ? lx - 24 : 2;
                    if (rnd[3])   // clause 1: Lm = Lx - 21 or Lx - 20
                        len = lx - 21 + rnd[4];
                    else          // clause 3: 2 Lm + 2 = Lp + LF, or one more
                        len = (lp + lf - 2 + rnd[4] + 1) / 2;
                    if (len < 1) len = 1;
                    if (len > 47) len = 47;
                    // a magnitude of exactly that bit length
                    rand_mag(len - 1, target);
                    target = target | (48'd1 << (len - 1));
                end
                2: begin  // past the format's bounds from a large x
                    rand_mag(46 + (rnd[4:0] % 2), target);
                end
                default: begin  // any size
                    len = rnd[5:0] % 48;
                    rand_mag(len, target);
                end
            endcase
            if (target[47] && target != 48'h8000_0000_0000)
                target = 48'h8000_0000_0000;
            big = $unsigned($random(seed)) % 6;
            m_this = 48'd0;
            m_xmax = 48'd0;
            // DXS
            @(negedge clk);
            dxs_begin  = 1'b1;
            first_pass = (first != 0);
            @(negedge clk);
            dxs_begin = 1'b0;
            for (k = 0; k < 6; k = k + 1) begin
                if (k == big)
                    mag = target;
                else begin
                    rand_mag(($unsigned($random(seed)) % 48), mag);
                    if (mag > target)
                        mag = target >> ($unsigned($random(seed)) % 4);
                end
                signed_of(mag, v);
                dx_valid  = 1'b1;
                dx_tag    = k[2:0];
                dx_in     = v;
                dx_abs_in = abs48(v);
                #1;
                // the bypass: x_new_k from i_dx in the cycle it is written
                checks = checks + 1;
                if (x_new_flat[k*48 +: 48] !== satsum(mx[k], v) ||
                    x_new_sat[k] !== sat_of(mx[k], v))
                    fail("x + dx from i_dx (the bypass)");
                mdx[k] = v;
                if (abs48(v) > m_this) m_this = abs48(v);
                if (abs48(mx[k]) > m_xmax) m_xmax = abs48(mx[k]);
                @(negedge clk);
            end
            dx_valid = 1'b0;
            #1;
            // UPD: the guard and x + dx from the dx registers
            want_ref = !first && (m_this > m_prev) &&
                       (m_this > (m_xmax >> 22) + 48'd2);
            want_slow = !first && ({m_this, 1'b0} > {1'b0, m_prev}) &&
                        (m_this > (m_xmax >> 22) + 48'd2);
            checks = checks + 1;
            if (refused !== want_ref) fail("the guard");
            if (!first && m_this > m_prev) begin
                if (m_this == (m_xmax >> 22) + 48'd2) e_floor_kept = e_floor_kept + 1;
                if (m_this == (m_xmax >> 22) + 48'd3) e_floor_ref = e_floor_ref + 1;
            end
            if (!first && m_this > (m_xmax >> 22) + 48'd2) begin
                if (m_this == m_prev) e_grow_kept = e_grow_kept + 1;
                if (m_this == m_prev + 48'd1) e_grow_ref = e_grow_ref + 1;
            end
            // the convergence test's verdict on this step (valid the
            // cycle after i_apply)
            lm = bitlen(m_this);
            lp = bitlen(m_prev);
            lx = bitlen(m_xmax);
            lf = (lx > 26) ? lx - 24 : 2;
            test_true = (lm + 21 <= lx) || (lm <= 1) || (2 * lm + 2 <= lp + lf);
            want_conv = !want_slow && test_true;
            if (test_true && !first && {m_this, 1'b0} > {1'b0, m_prev} && m_this <= m_prev) begin
                if (m_this == (m_xmax >> 22) + 48'd2) e_sfloor_conv = e_sfloor_conv + 1;
                if (m_this == (m_xmax >> 22) + 48'd3) e_sfloor_slow = e_sfloor_slow + 1;
            end
            if (test_true && !first && m_this > (m_xmax >> 22) + 48'd2) begin
                if ({m_this, 1'b0} == {1'b0, m_prev}) e_half_kept = e_half_kept + 1;
                if ({m_this, 1'b0} == {1'b0, m_prev} + 49'd1) e_half_ref = e_half_ref + 1;
            end
            if (!want_slow && lm > 1 && !(2 * lm + 2 <= lp + lf)) begin
                if (lm + 21 == lx) e_c1_on = e_c1_on + 1;
                if (lm + 21 == lx + 1) e_c1_off = e_c1_off + 1;
            end
            if (!want_slow && lm > 1 && !(lm + 21 <= lx)) begin
                if (2 * lm + 2 == lp + lf) e_c3_on = e_c3_on + 1;
                if (2 * lm + 2 == lp + lf + 1 || 2 * lm + 2 == lp + lf + 2) e_c3_off = e_c3_off + 1;
            end
            for (k = 0; k < 6; k = k + 1) begin
                checks = checks + 1;
                if (x_new_flat[k*48 +: 48] !== satsum(mx[k], mdx[k]) ||
                    x_new_sat[k] !== sat_of(mx[k], mdx[k]))
                    fail("x + dx");
                if (x_flat[k*48 +: 48] !== mx[k]) fail("x");
                if (sat_of(mx[k], mdx[k])) sats = sats + 1;
            end
            if (want_ref) begin
                refusals = refusals + 1;
                applied = 0;
            end else begin
                apply = 1'b1;
                @(negedge clk);
                apply = 1'b0;
                for (k = 0; k < 6; k = k + 1)
                    mx[k] = satsum(mx[k], mdx[k]);
                m_prev = m_this;
                #1;
                for (k = 0; k < 6; k = k + 1) begin
                    checks = checks + 1;
                    if (x_flat[k*48 +: 48] !== mx[k]) fail("x after the step");
                end
                checks = checks + 1;
                if (converged !== want_conv) fail("the convergence test");
                applied = 1;
            end
        end
    endtask

    // ==================================================================
    // The runs
    // ==================================================================
    integer applied, passes_in_run;
    initial begin
        seed = SEED;
        errors = 0; checks = 0; refusals = 0; sats = 0; pass = 0;
        e_floor_kept = 0; e_floor_ref = 0; e_grow_kept = 0; e_grow_ref = 0;
        e_half_kept = 0; e_half_ref = 0; e_sfloor_conv = 0; e_sfloor_slow = 0;
        e_c1_on = 0; e_c1_off = 0; e_c3_on = 0; e_c3_off = 0;
        for (run = 0; run < RUNS; run = run + 1) begin
            // a run starts: x = 0, no step before
            @(negedge clk);
            clear = 1'b1;
            @(negedge clk);
            clear = 1'b0;
            for (j = 0; j < 6; j = j + 1) mx[j] = 48'd0;
            m_prev = 48'd0;
            m_xmax = 48'd0;
            #1;
            for (j = 0; j < 6; j = j + 1) begin
                checks = checks + 1;
                if (x_flat[j*48 +: 48] !== 48'd0) fail("x after i_clear");
            end
            // (mode 4, the convergence test's edges, twice as often: its
            // off-edge of clause 1 needs a step that halved as well)
            mode = $unsigned($random(seed)) % 9;
            if (mode == 8) mode = 4;
            passes_in_run = (mode == 6 || mode == 7) ? 3 + $unsigned($random(seed)) % 2
                                        : 1 + $unsigned($random(seed)) % 6;
            applied = 1;
            for (pass = 0; pass < passes_in_run && applied; pass = pass + 1)
                one_pass(pass == 0, applied);
        end
        if (errors == 0 && (e_floor_kept == 0 || e_floor_ref == 0 || e_grow_kept == 0 ||
                            e_grow_ref == 0 || e_half_kept == 0 || e_half_ref == 0 ||
                            e_sfloor_conv == 0 || e_sfloor_slow == 0 || sats == 0)) begin
            $display("FAIL the guard's edges not reached: floor %0d kept / %0d refused, growth %0d kept / %0d refused, halving %0d converged / %0d slow, floor %0d converged / %0d slow, %0d saturations",
                     e_floor_kept, e_floor_ref, e_grow_kept, e_grow_ref, e_half_kept, e_half_ref,
                     e_sfloor_conv, e_sfloor_slow, sats);
            errors = 1;
        end
        if (errors == 0 && (e_c1_on == 0 || e_c1_off == 0 || e_c3_on == 0 || e_c3_off == 0)) begin
            $display("FAIL the convergence test's edges not reached: Lm + 21 = Lx %0d, = Lx + 1 %0d; 2 Lm + 2 = Lp + LF %0d, above %0d",
                     e_c1_on, e_c1_off, e_c3_on, e_c3_off);
            errors = 1;
        end
        if (errors == 0)
            $display("PASS %0d checks (%0d refusals; edges hit: floor %0d kept / %0d refused, growth %0d kept / %0d refused, halving %0d converged / %0d slow, floor %0d converged / %0d slow; %0d saturations; convergence edges %0d/%0d, %0d/%0d)",
                     checks, refusals, e_floor_kept, e_floor_ref, e_grow_kept, e_grow_ref, e_half_kept, e_half_ref,
                     e_sfloor_conv, e_sfloor_slow, sats,
                     e_c1_on, e_c1_off, e_c3_on, e_c3_off);
        else
            $display("FAIL %0d errors", errors);
        $finish;
    end

endmodule

`default_nettype wire
