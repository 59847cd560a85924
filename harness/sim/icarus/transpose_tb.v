// transpose_tb.v: self-checking Icarus Verilog testbench of transpose.v.
//
// Purpose: fills M (ROWS x COLS words of W bits) with seeded random words
// and checks o_word = M^T[row][col] = M[col][row] for every index pair,
// with the indices walked both row-major and in random order. Run across
// parameter sets by harness/sim/tests/module_benches.rs. Prints
// "PASS <checks>" or "FAIL ..." and finishes.
`timescale 1ns / 1ps
`default_nettype none

module transpose_tb;
    parameter integer ROWS = 6;    // rows of M
    parameter integer COLS = 6;    // columns of M
    parameter integer W    = 32;   // word width
    parameter integer SEED = 1;    // $random seed

    reg  [ROWS*COLS*W-1:0] m;
    reg  [7:0]             row, col;
    wire [W-1:0]           word;

    transpose #(.ROWS(ROWS), .COLS(COLS), .W(W), .IW(8)) dut (
        .i_m_flat(m), .i_row(row), .i_col(col), .o_word(word));

    integer seed, k, r, c, t, errors, checks;
    reg [W-1:0] want;

    // o_word for M^T[rr][cc] against the bench's own read of M
    task check(input integer rr, input integer cc);
        begin
            row = rr; col = cc; #1;
            want = m[(COLS*cc + rr)*W +: W];
            checks = checks + 1;
            if (word !== want) begin
                errors = errors + 1;
                if (errors < 8)
                    $display("FAIL M^T[%0d][%0d] = %h, want %h", rr, cc, word, want);
            end
        end
    endtask

    initial begin
        seed   = SEED;
        errors = 0;
        checks = 0;
        for (t = 0; t < 4; t = t + 1) begin
            for (k = 0; k < ROWS * COLS; k = k + 1)
                m[k*W +: W] = {$random(seed), $random(seed), $random(seed)};
            // every pair, row-major over M^T
            for (r = 0; r < COLS; r = r + 1)
                for (c = 0; c < ROWS; c = c + 1)
                    check(r, c);
            // random order
            for (k = 0; k < 4 * ROWS * COLS; k = k + 1)
                check({$random(seed)} % COLS, {$random(seed)} % ROWS);
        end
        if (errors == 0)
            $display("PASS %0d", checks);
        else
            $display("FAIL %0d of %0d", errors, checks);
        $finish;
    end
endmodule

`default_nettype wire
