// mac_pe_tb.v: self-checking Icarus Verilog testbench of mac_pe.v.
//
// Purpose: feeds sums of 1..MAXT signed terms, back to back or with idle
// cycles inside and between them, with operands drawn from seeded random
// words and from the extremes (the most negative value, -1, 0, the most
// positive), and checks each finished sum against the bench's own exact
// arithmetic: o_valid exactly LATENCY = 4 edges after the edge that samples
// the last term, o_acc the exact sum, and no o_valid at any other edge. Run
// across parameter sets by harness/sim/tests/module_benches.rs. Prints
// "PASS <sums>" or "FAIL ..." and finishes.
`timescale 1ns / 1ps
`default_nettype none

module mac_pe_tb;
    parameter integer AW   = 48;    // width of operand a
    parameter integer BW   = 48;    // width of operand b
    parameter integer ACCW = 100;   // accumulator width (>= AW + BW + log2(MAXT))
    parameter integer MAXT = 8;     // most terms in one sum
    parameter integer SEED = 1;     // $random seed
    parameter integer A_PIECE = 24; // mac_pe's piece width of a
    parameter integer B_PIECE = 17; // mac_pe's piece width of b

    localparam integer LATENCY = 4; // mac_pe's documented latency
    localparam integer NSUMS   = 3000;

    reg                  clk = 1'b0;
    reg                  reset;
    reg                  valid, first, last;
    reg  signed [AW-1:0] a;
    reg  signed [BW-1:0] b;
    wire                 o_valid;
    wire signed [ACCW-1:0] o_acc;

    mac_pe #(.AW(AW), .BW(BW), .ACCW(ACCW), .A_PIECE(A_PIECE), .B_PIECE(B_PIECE)) dut (
        .i_clk(clk), .i_reset(reset), .i_valid(valid), .i_first(first),
        .i_last(last), .i_a(a), .i_b(b), .o_valid(o_valid), .o_acc(o_acc));

    always #5 clk = !clk;

    // expected sums, by the edge at which they must appear
    reg signed [ACCW-1:0] want [0:NSUMS*2*MAXT+LATENCY+16];
    reg                   due  [0:NSUMS*2*MAXT+LATENCY+16];
    integer edge_n, seed, s, t, nterms, errors, sums, k;
    reg signed [ACCW-1:0] acc;
    reg [63:0] r64;

    // a random operand of width w, or an extreme value one time in four
    function [127:0] operand(input integer w, input integer pick, input [127:0] rnd);
        begin
            case (pick)
                0: operand = {128{1'b0}} | ({128{1'b1}} << (w - 1));   // most negative
                1: operand = {128{1'b1}};                               // -1
                2: operand = {128{1'b0}};                               // 0
                3: operand = ~({128{1'b1}} << (w - 1));                 // most positive
                default: operand = rnd;
            endcase
        end
    endfunction

    // counts the edges; checks o_valid and o_acc after each
    always @(posedge clk) begin
        edge_n <= edge_n + 1;
    end
    always @(negedge clk) begin
        if (!reset) begin
            if (o_valid !== due[edge_n]) begin
                errors = errors + 1;
                if (errors < 8)
                    $display("FAIL edge %0d: o_valid %b, want %b", edge_n, o_valid, due[edge_n]);
            end else if (o_valid && o_acc !== want[edge_n]) begin
                errors = errors + 1;
                if (errors < 8)
                    $display("FAIL edge %0d: o_acc %0d, want %0d", edge_n, o_acc, want[edge_n]);
            end
        end
    end

    initial begin
        seed   = SEED;
        errors = 0;
        sums   = 0;
        edge_n = 0;
        for (k = 0; k <= NSUMS*2*MAXT+LATENCY+16; k = k + 1) begin
            due[k]  = 1'b0;
            want[k] = {ACCW{1'b0}};
        end
        reset = 1'b1;
        valid = 1'b0; first = 1'b0; last = 1'b0; a = 0; b = 0;
        repeat (3) @(posedge clk);
        #1 reset = 1'b0;
        for (s = 0; s < NSUMS; s = s + 1) begin
            nterms = 1 + {$random(seed)} % MAXT;
            acc    = {ACCW{1'b0}};
            for (t = 0; t < nterms; t = t + 1) begin
                // an idle cycle now and then, inside a sum or between two
                if ({$random(seed)} % 4 == 0) begin
                    valid = 1'b0;
                    a = $random(seed); b = $random(seed);   // ignored
                    @(posedge clk); #1;
                end
                r64 = {$random(seed), $random(seed)};
                a = operand(AW, {$random(seed)} % 16, {r64, r64 ^ 64'h9e3779b97f4a7c15});
                r64 = {$random(seed), $random(seed)};
                b = operand(BW, {$random(seed)} % 16, {r64 ^ 64'h5851f42d4c957f2d, r64});
                valid = 1'b1;
                first = (t == 0);
                last  = (t == nterms - 1);
                acc   = acc + $signed(a) * $signed(b);
                if (last) begin
                    // sampled at edge k = edge_n + 1, so o_valid and the sum
                    // are there after edge k + LATENCY - 1 (a consumer
                    // samples them at edge k + LATENCY)
                    due[edge_n + LATENCY]  = 1'b1;
                    want[edge_n + LATENCY] = acc;
                    sums = sums + 1;
                end
                @(posedge clk); #1;
            end
        end
        valid = 1'b0; first = 1'b0; last = 1'b0;
        repeat (LATENCY + 4) @(posedge clk);
        #1;
        if (errors == 0)
            $display("PASS %0d", sums);
        else
            $display("FAIL %0d errors in %0d sums", errors, sums);
        $finish;
    end
endmodule

`default_nettype wire
