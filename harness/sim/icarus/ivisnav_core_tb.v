// ivisnav_core_tb.v: self-checking Icarus Verilog testbench (second simulator).
//
// Purpose: runs register images exported by the harness
// (harness/sim/tests/icarus_smoke.rs) through the datapath
// (ivisnav_core_flat: ivisnav_core with its inputs on wide ports) and
// compares x, P, the flags and the pass count with the bit-true model's, bit for bit.
// Vector file (hex, one 32-bit word per line), per case: 6N words of H,
// N*N words of W (full symmetric), N words of y, then the expected 6 x,
// 21 P, flags, passes. Prints "PASS <cases>" or "FAIL ..." and finishes.
`timescale 1ns / 1ps
`default_nettype none

module ivisnav_core_tb;
    parameter integer N     = 6;
    parameter integer CASES = 4;
    localparam integer PER  = 6*N + N*N + N + 6 + 21 + 2;

    reg                 clk = 1'b0;
    reg                 rst = 1'b1;
    reg                 start = 1'b0;
    reg  [N*6*32-1:0]   h;
    reg  [N*N*32-1:0]   w;
    reg  [N*32-1:0]     y;
    wire                busy, done;
    wire [6*32-1:0]     x;
    wire [21*32-1:0]    p;
    wire [4:0]          flags;          // {CERT, ILL_COND, OVERFLOW, SINGULAR, UNCERT}
    wire [7:0]          passes;
    wire [3:0]          state;
    reg  [31:0]         vec [0:CASES*PER-1];

    ivisnav_core_flat #(.N(N)) dut (
        .i_clk(clk), .i_reset(rst), .i_start(start), .i_h_flat(h), .i_w_flat(w),
        .i_y_flat(y), .o_busy(busy), .o_done(done), .o_x_flat(x), .o_p_flat(p),
        .o_flags(flags), .o_passes(passes), .o_state(state));

    always #5 clk = ~clk;

    integer c, k, base, errors, cycles;
    initial begin
        $readmemh("vectors.hex", vec);
        errors = 0;
        repeat (3) @(posedge clk);
        rst <= 1'b0;
        for (c = 0; c < CASES; c = c + 1) begin
            base = c * PER;
            for (k = 0; k < 6*N; k = k + 1) h[k*32 +: 32] = vec[base + k];
            for (k = 0; k < N*N; k = k + 1) w[k*32 +: 32] = vec[base + 6*N + k];
            for (k = 0; k < N; k = k + 1)   y[k*32 +: 32] = vec[base + 6*N + N*N + k];
            @(posedge clk);
            start <= 1'b1;
            @(posedge clk);
            start <= 1'b0;
            cycles = 0;
            while (!done && cycles < 5000) begin
                @(posedge clk);
                cycles = cycles + 1;
            end
            #1;
            base = base + 6*N + N*N + N;
            for (k = 0; k < 6; k = k + 1)
                if (x[k*32 +: 32] !== vec[base + k]) begin
                    $display("FAIL case %0d x[%0d] rtl %h model %h", c, k, x[k*32 +: 32], vec[base + k]);
                    errors = errors + 1;
                end
            for (k = 0; k < 21; k = k + 1)
                if (p[k*32 +: 32] !== vec[base + 6 + k]) begin
                    $display("FAIL case %0d P[%0d] rtl %h model %h", c, k, p[k*32 +: 32], vec[base + 6 + k]);
                    errors = errors + 1;
                end
            if ({27'd0, flags} !== vec[base + 27] || {24'd0, passes} !== vec[base + 28]) begin
                $display("FAIL case %0d flags %h passes %0d, model %h %0d", c, flags, passes,
                         vec[base + 27], vec[base + 28]);
                errors = errors + 1;
            end
        end
        if (errors == 0)
            $display("PASS %0d", CASES);
        else
            $display("FAIL %0d mismatches", errors);
        $finish;
    end
endmodule

`default_nettype wire
