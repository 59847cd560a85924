// core_newton_store_tb.v: self-checking Icarus Verilog testbench of
// core_newton_store.v (the Newton step's P' words).
//
// Purpose: checks the stored words and the usability verdict against the
// bench's own reading of the documented step (docs/numerics.md, "The
// Newton step"): for column c and each dx_j written with i_test high, w_j
// = 2 v_j + dx_j (exact, 50 bits; v_j = P_fx[j][c], word tri(c, j) of
// the P_fx triangle on i_pfx_flat, which holds for the whole step, read
// at i_v_tag, the j of the next cycle's write, as DXS's order gives it;
// the bench changes that word in the write's own cycle, so a read in that
// cycle would show); for
// j >= c, word tri(c, j) = 6 c - c (c - 1) / 2 + (j - c) holds w_j's low
// 48 bits; o_bad is high in that cycle
// when dx_j saturated, or j >= c and w_j lies outside [-2^(u + 1), 2^(u +
// 1)) with u + 1 = 47 - ((4 - E_max) mod 8); with i_test low nothing is
// written and o_bad stays low. Each trial draws E_max's low bits and P_fx,
// and per column the six dx (most in range, some placed exactly on either
// bound or one past it, some saturated), writes them in a shuffled lane
// order as DXS does (one a cycle, tags in any order), with stray writes
// while i_test is low between columns, then reads the 21 words through
// the seven steps. Prints "PASS <checks>" or "FAIL ..." and finishes.
`timescale 1ns / 1ps
`default_nettype none

module core_newton_store_tb;
    parameter integer SEED   = 1;      // $random seed
    parameter integer TRIALS = 300;    // steps (six columns each)

    reg              clk = 1'b0;
    reg              test = 1'b0;
    reg  [2:0]       col = 3'd0;
    reg              dx_valid = 1'b0;
    reg  [2:0]       dx_tag = 3'd0;
    reg  [47:0]      dx = 48'd0;
    reg              dx_sat = 1'b0;
    reg  [21*48-1:0] pfx_flat = {21*48{1'b0}}; // P_fx (the trial's)
    reg  [2:0]       v_tag = 3'd0;            // the next cycle's dx_tag
    reg  [2:0]       e_lo = 3'd0;
    reg  [2:0]       step = 3'd0;
    wire             o_bad;
    wire [3*48-1:0]  o_step_flat;

    core_newton_store dut (.i_clk(clk), .i_test(test), .i_col(col), .i_dx_valid(dx_valid),
        .i_dx_tag(dx_tag), .i_dx(dx), .i_dx_sat(dx_sat), .i_pfx_flat(pfx_flat), .i_v_tag(v_tag),
        .i_e_max_lo(e_lo), .o_bad(o_bad), .i_step(step), .o_step_flat(o_step_flat));

    always #5 clk = ~clk;

    integer seed, t, c, j, k, l, u1, errors, checks, bads, edges_in, edges_out, sats;
    integer order [0:5];
    reg signed [49:0] w, lim, xv, dv;
    reg  [47:0] want [0:20];
    reg         want_bad;

    function integer tri_of(input integer cc, input integer jj);
        tri_of = 6 * cc - (cc * (cc - 1)) / 2 + (jj - cc);
    endfunction

    // a random 48-bit signed value below 2^bits in magnitude
    function signed [49:0] rnd_mag(input integer bits);
        reg signed [63:0] v;
        begin
            v = {$random(seed), $random(seed)};
            v = v >>> (64 - bits);
            rnd_mag = v[49:0];
        end
    endfunction

    initial begin
        seed = SEED;
        errors = 0; checks = 0; bads = 0; edges_in = 0; edges_out = 0; sats = 0;
        for (t = 0; t < TRIALS; t = t + 1) begin
            e_lo = $random(seed);
            u1 = 47 - ((4 - e_lo) & 7);
            lim = 50'sd1 <<< u1;
            // P_fx's words, up to 2^(u1 - 1)
            for (j = 0; j < 21; j = j + 1) begin
                xv = rnd_mag(u1 - 1);
                pfx_flat[j*48 +: 48] = xv[47:0];
            end
            for (c = 0; c < 6; c = c + 1) begin
                // a shuffled lane order
                for (j = 0; j < 6; j = j + 1) order[j] = j;
                for (j = 5; j > 0; j = j - 1) begin
                    k = {$random(seed)} % (j + 1);
                    l = order[j]; order[j] = order[k]; order[k] = l;
                end
                // a stray write while i_test is low
                @(negedge clk);
                test = 1'b0; col = c; dx_valid = 1'b1; dx_tag = order[0];
                v_tag = order[0];
                dx = 48'h7fff_ffff_ffff; dx_sat = 1'b1;
                #1 checks = checks + 1;
                if (o_bad !== 1'b0) begin
                    errors = errors + 1;
                    $display("FAIL o_bad with i_test low");
                end
                for (l = 0; l < 6; l = l + 1) begin
                    j = order[l];
                    // v_j = P_fx[j][c] (word tri(c, j) for j >= c; the
                    // rows above are neither stored nor range-tested)
                    xv = (j >= c) ? $signed(pfx_flat[tri_of(c, j)*48 +: 48]) : 50'sd0;
                    k = {$random(seed)} % 10;
                    // dx: w = 2 v + dx placed by kind (xv holds v_j)
                    if (k == 0)      dv = lim - 1 - 2 * xv;        // on the upper bound, in
                    else if (k == 1) dv = lim - 2 * xv;            // one past it
                    else if (k == 2) dv = -lim - 2 * xv;           // on the lower bound, in
                    else if (k == 3) dv = -lim - 1 - 2 * xv;       // one past it
                    else             dv = rnd_mag(u1 - 2);
                    // (dx fits 48 bits signed: |2 v| < 2^u1 and lim <= 2^47)
                    @(negedge clk);
                    test = 1'b1; col = c; dx_valid = 1'b1; dx_tag = j; dx = dv[47:0];
                    v_tag = (l < 5) ? order[l + 1] : 3'd0;
                    // v_j was read a cycle ahead: its word may change in
                    // the write's own cycle without changing w (a store
                    // that read it in this cycle would fail); the trial
                    // reads each word once
                    if (j >= c)
                        pfx_flat[tri_of(c, j)*48 +: 48] = ~pfx_flat[tri_of(c, j)*48 +: 48];
                    dx_sat = ({$random(seed)} % 16 == 0);
                    w = 2 * xv + $signed(dx);
                    want_bad = dx_sat || (j >= c && (w >= lim || w < -lim));
                    if (j >= c && (k == 0 || k == 2) && !dx_sat) edges_in = edges_in + 1;
                    if (j >= c && (k == 1 || k == 3) && !dx_sat) edges_out = edges_out + 1;
                    sats = sats + dx_sat;
                    if (j >= c) want[tri_of(c, j)] = w[47:0];
                    #1 checks = checks + 1;
                    if (o_bad !== want_bad) begin
                        errors = errors + 1;
                        $display("FAIL trial %0d c %0d j %0d: o_bad %b, want %b (w %0d, lim %0d, sat %b)",
                                 t, c, j, o_bad, want_bad, w, lim, dx_sat);
                    end
                    bads = bads + want_bad;
                end
                @(negedge clk);
                dx_valid = 1'b0; test = 1'b0;
            end
            // the 21 words, three a step
            for (k = 0; k < 7; k = k + 1) begin
                @(negedge clk) step = k;
                #1;
                for (l = 0; l < 3; l = l + 1) begin
                    checks = checks + 1;
                    if (o_step_flat[l*48 +: 48] !== want[3*k + l]) begin
                        errors = errors + 1;
                        $display("FAIL trial %0d word %0d: %h, want %h", t, 3*k + l,
                                 o_step_flat[l*48 +: 48], want[3*k + l]);
                    end
                end
            end
        end
        if (bads == 0 || edges_in < TRIALS || edges_out < TRIALS || sats == 0) begin
            errors = errors + 1;
            $display("FAIL the stimulus: %0d bad, %0d on a bound, %0d one past it, %0d saturated",
                     bads, edges_in, edges_out, sats);
        end
        if (errors == 0)
            $display("PASS %0d (%0d bad, %0d on a bound, %0d one past it)", checks, bads,
                     edges_in, edges_out);
        $finish;
    end

endmodule

`default_nettype wire
