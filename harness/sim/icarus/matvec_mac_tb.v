// matvec_mac_tb.v: self-checking Icarus Verilog testbench of matvec_mac.v
// on mac_array.
//
// Purpose: runs PASSES passes r = base - M v (every third with i_neg:
// r = M v - base) with seeded random
// full-range operands (and some at the extremes: all words the most
// negative value), back to back and with idle gaps, plus i_load passes
// (r = i_load_flat, driven as ~base, so that a load of base fails), and checks every r_j against wide signed arithmetic in the
// bench, and o_done's cycle: TERMS + 3 cycles after i_start, TERMS + 4
// with OPT_ARR_REG (i_load: the same cycle). Run across parameter sets by
// harness/sim/tests/module_benches.rs. Prints "PASS <passes>" or
// "FAIL ..." and finishes. Before the first pass it checks that the stage
// is idle out of reset.
`timescale 1ns / 1ps
`default_nettype none

module matvec_mac_tb;
    parameter integer ROWS   = 6;     // rows of M
    parameter integer TERMS  = 6;     // columns of M
    parameter integer LANES  = 7;     // array elements
    parameter integer MW     = 48;    // matrix word width
    parameter integer VW     = 48;    // vector word width
    parameter integer ACCW   = 100;   // accumulator width
    parameter integer PASSES = 200;   // residual passes
    parameter integer SEED   = 1;     // $random seed
    parameter integer OPT_ARR_REG = 0; // matvec_mac registers its array port
    localparam integer DONE_AT = TERMS + 3 + OPT_ARR_REG;  // i_start to o_done

    reg                      clk = 1'b0;
    reg                      rst = 1'b1;
    reg                      start = 1'b0, load = 1'b0, neg = 1'b0;
    reg  [ROWS*TERMS*MW-1:0] m;
    reg  [TERMS*VW-1:0]      v;
    reg  [ROWS*ACCW-1:0]     base;
    wire                     av, af, al, ov, busy, done;
    wire [VW-1:0]            aa;
    wire [LANES*MW-1:0]      ab;
    wire [LANES*ACCW-1:0]    acc;
    wire [ROWS*ACCW-1:0]     r;

    matvec_mac #(.ROWS(ROWS), .TERMS(TERMS), .LANES(LANES), .MW(MW), .VW(VW),
                 .ACCW(ACCW), .OPT_ARR_REG(OPT_ARR_REG)) dut (
        .i_clk(clk), .i_reset(rst), .i_start(start), .i_load(load), .i_neg(neg),
        .i_m_flat(m), .i_v_flat(v), .i_base_flat(base), .i_load_flat(~base),
        .o_arr_valid(av), .o_arr_first(af), .o_arr_last(al), .o_arr_a(aa), .o_arr_b(ab),
        .i_arr_valid(ov), .i_arr_acc(acc), .o_busy(busy), .o_done(done), .o_r_flat(r));

    mac_array #(.COLS(LANES), .AW(VW), .BW(MW), .ACCW(ACCW)) arr (
        .i_clk(clk), .i_reset(rst), .i_valid(av), .i_first(af), .i_last(al),
        .i_a(aa), .i_b(ab), .o_valid(ov), .o_acc(acc));

    always #5 clk = ~clk;

    function [MW-1:0] rnd_m(input integer mode);
        begin
            if (mode == 1) rnd_m = {1'b1, {(MW-1){1'b0}}};
            else rnd_m = {$random(seed), $random(seed), $random(seed), $random(seed)};
        end
    endfunction
    function [VW-1:0] rnd_v(input integer mode);
        begin
            if (mode == 1) rnd_v = {1'b1, {(VW-1){1'b0}}};
            else rnd_v = {$random(seed), $random(seed), $random(seed), $random(seed)};
        end
    endfunction

    integer seed, p, j, l, errors, cyc, mode, gap;
    reg signed [ACCW-1:0] want, prod, btmp;
    initial begin
        seed   = SEED;
        errors = 0;
        repeat (3) @(posedge clk);
        rst <= 1'b0;
        @(posedge clk);
        // out of reset the stage is idle: no term on the array port and no
        // o_done until the first i_start or i_load ("o_arr_valid is high
        // only for this stage's terms")
        for (cyc = 0; cyc < 2 * TERMS + 8; cyc = cyc + 1) begin
            #1;
            if (av || done) begin
                errors = errors + 1;
                if (errors < 8)
                    $display("FAIL cycle %0d after reset: o_arr_valid %b o_done %b with nothing started",
                             cyc, av, done);
            end
            @(posedge clk);
        end
        for (p = 0; p < PASSES; p = p + 1) begin
            mode = (p % 17 == 3) ? 1 : 0;
            for (j = 0; j < ROWS * TERMS; j = j + 1) m[j*MW +: MW] = rnd_m(mode);
            for (l = 0; l < TERMS; l = l + 1) v[l*VW +: VW] = rnd_v(mode);
            // bases within ACCW - 2 bits, so base - M v cannot wrap
            for (j = 0; j < ROWS; j = j + 1) begin
                btmp = {$random(seed), $random(seed), $random(seed), $random(seed)};
                base[j*ACCW +: ACCW] = btmp >>> 2;
            end
            neg = (p % 3 == 1);
            if (p % 5 == 4) begin
                // r = i_load_flat (~base) in the load cycle
                load <= 1'b1;
                #1;
                if (!done) begin
                    errors = errors + 1;
                    $display("FAIL pass %0d: no o_done in the i_load cycle", p);
                end
                @(posedge clk);
                load <= 1'b0;
                #1;
                for (j = 0; j < ROWS; j = j + 1)
                    if (r[j*ACCW +: ACCW] !== ~base[j*ACCW +: ACCW]) begin
                        errors = errors + 1;
                        if (errors < 8) $display("FAIL pass %0d load r[%0d]", p, j);
                    end
            end else begin
                start <= 1'b1;
                @(posedge clk);
                start <= 1'b0;
                // cyc + 1: cycles from the start cycle to the done cycle
                cyc = 0;
                #1;
                while (!done && cyc < 4 * TERMS + 20) begin
                    @(posedge clk);
                    #1;
                    cyc = cyc + 1;
                end
                if (cyc + 1 != DONE_AT) begin
                    errors = errors + 1;
                    $display("FAIL pass %0d: o_done %0d cycles after i_start, want %0d",
                             p, cyc + 1, DONE_AT);
                end
                @(posedge clk);
                #1;
                for (j = 0; j < ROWS; j = j + 1) begin
                    want = $signed(base[j*ACCW +: ACCW]);
                    for (l = 0; l < TERMS; l = l + 1) begin
                        prod = $signed({{(ACCW-MW){m[(TERMS*j+l)*MW+MW-1]}}, m[(TERMS*j+l)*MW +: MW]})
                             * $signed({{(ACCW-VW){v[l*VW+VW-1]}}, v[l*VW +: VW]});
                        want = want - prod;
                    end
                    if (neg) want = -want;
                    if ($signed(r[j*ACCW +: ACCW]) !== want) begin
                        errors = errors + 1;
                        if (errors < 8)
                            $display("FAIL pass %0d r[%0d] = %h, want %h", p, j,
                                     r[j*ACCW +: ACCW], want);
                    end
                end
            end
            // idle gaps of 0..3 cycles between passes
            gap = {$random(seed)} % 4;
            repeat (gap) @(posedge clk);
        end
        if (errors == 0)
            $display("PASS %0d", PASSES);
        else
            $display("FAIL %0d errors in %0d passes", errors, PASSES);
        $finish;
    end
endmodule

`default_nettype wire
