// lzc_tb.v: self-checking Icarus Verilog testbench of lzc.v.
//
// Purpose: checks o_count against the bench's own scan from the MSB for
// zero, for every one-hot input (the count of each position), for each
// one-hot input with random bits below it, for all ones, and for seeded
// random words thinned so that long runs of leading zeros occur. Run
// across widths by harness/sim/tests/module_benches.rs. Prints
// "PASS <checks>" or "FAIL ..." and finishes.
`timescale 1ns / 1ps
`default_nettype none

module lzc_tb;
    parameter integer WIDTH = 32;   // input width
    parameter integer SEED  = 1;    // $random seed

    localparam integer CW = $clog2(WIDTH + 1);

    reg  [WIDTH-1:0] data;
    wire [CW-1:0]    count;

    lzc #(.WIDTH(WIDTH)) dut (.i_data(data), .o_count(count));

    integer seed, k, b, t, errors, checks, want;
    reg [WIDTH-1:0] rnd;

    // leading zeros of data, scanned from the MSB
    function integer scan(input [WIDTH-1:0] d);
        integer i;
        reg     found;
        begin
            scan  = WIDTH;
            found = 1'b0;
            for (i = WIDTH - 1; i >= 0; i = i - 1)
                if (!found && d[i]) begin
                    scan  = WIDTH - 1 - i;
                    found = 1'b1;
                end
        end
    endfunction

    task check;
        begin
            #1;
            want   = scan(data);
            checks = checks + 1;
            if (count !== want[CW-1:0]) begin
                errors = errors + 1;
                if (errors < 8)
                    $display("FAIL lzc(%b) = %0d, want %0d", data, count, want);
            end
        end
    endtask

    // a random word of WIDTH bits
    task random_word;
        begin
            for (b = 0; b < WIDTH; b = b + 32)
                rnd = (rnd << 32) | {$random(seed)};
        end
    endtask

    initial begin
        seed   = SEED;
        errors = 0;
        checks = 0;
        rnd    = {WIDTH{1'b0}};
        data = {WIDTH{1'b0}};
        check;
        data = {WIDTH{1'b1}};
        check;
        for (k = 0; k < WIDTH; k = k + 1) begin
            data = {{(WIDTH-1){1'b0}}, 1'b1} << k;
            check;
            random_word;
            // the one at k, random bits below it
            data = ({{(WIDTH-1){1'b0}}, 1'b1} << k) | (rnd & ~({WIDTH{1'b1}} << k));
            check;
        end
        for (t = 0; t < 2000; t = t + 1) begin
            random_word;
            // shift right by a random amount: every count is visited
            data = rnd >> ({$random(seed)} % (WIDTH + 1));
            check;
        end
        if (errors == 0)
            $display("PASS %0d", checks);
        else
            $display("FAIL %0d of %0d", errors, checks);
        $finish;
    end
endmodule

`default_nettype wire
