// core_rank_seed_tb.v: self-checking Icarus Verilog testbench of
// core_rank_seed.v (the rank proof's seed coordinate and A[c][c]'s bit
// length).
//
// Purpose: draws P's 21 exponents (E_max placed on one to four entries at
// random, the others below it, or all equal) and A's six diagonal words
// (positive, negative, zero, 1, the largest positive and powers of two),
// pulses i_take and checks, against the bench's own reading of the
// documented rule (docs/numerics.md, "The rank proof", step 1;
// harness/model/src/model/core_model/rank.rs, `seed_row`, `diag_len`):
// - o_c, in the cycle after i_take, is the row of the first entry k (0..20
//   in row-major upper-triangle order: row 0 holds k = 0..5, row 1 k =
//   6..10, ...) whose exponent field equals E_max;
// - o_len, a cycle later, is the bit length of A[c][c] when it is
//   positive, 0 when it is zero or negative;
// - both hold while i_take stays low, also when P, E_max and the diagonal
//   change after it (they are taken once, not followed).
// Run across seeds by harness/sim/tests/module_benches.rs. Prints
// "PASS <checks> ..." or "FAIL ..." and finishes; it fails as well when
// its draws missed every seed row, or a zero or negative diagonal.
`timescale 1ns / 1ps
`default_nettype none

module core_rank_seed_tb;
    parameter integer SEED  = 1;     // $random seed
    parameter integer CASES = 3000;  // draws
    parameter integer WA    = 52;    // width of A's words

    // ==================================================================
    // Declarations: the device and the bench's state
    // ==================================================================
    reg              clk = 1'b0;
    reg              take = 1'b0;
    reg  [21*32-1:0] p_flat = {21*32{1'b0}};
    reg  [7:0]       e_max = 8'd0;
    reg  [6*WA-1:0]  diag_flat = {6*WA{1'b0}};
    wire [2:0]       c;
    wire [5:0]       len;

    core_rank_seed #(.WA(WA)) dut (.i_clk(clk), .i_take(take), .i_p_flat(p_flat), .i_e_max(e_max),
        .i_diag_flat(diag_flat), .o_c(c), .o_len(len));

    always #5 clk = !clk;

    integer seed_v, n, k, i, checks, fails, hits, want_c, want_len, first;
    integer rows_seen [0:5];
    integer saw_zero, saw_neg;
    reg [WA-1:0] w;
    reg [7:0]  e;

    // the row of upper-triangle entry k
    function integer row_of(input integer kk);
        integer r, f;
        begin
            row_of = 0;
            f = 0;
            for (r = 0; r < 6; r = r + 1) begin
                if (kk >= f && kk < f + 6 - r) row_of = r;
                f = f + 6 - r;
            end
        end
    endfunction

    // the bit length of a positive word, 0 otherwise
    function integer len_of(input [WA-1:0] v);
        integer b;
        begin
            len_of = 0;
            if (!v[WA-1])
                for (b = 0; b < WA - 1; b = b + 1)
                    if (v[b]) len_of = b + 1;
        end
    endfunction

    task check(input integer got, input integer want, input [8*8-1:0] what);
        begin
            checks = checks + 1;
            if (got != want) begin
                fails = fails + 1;
                if (fails <= 5)
                    $display("FAIL case %0d: %0s %0d, expected %0d", n, what, got, want);
            end
        end
    endtask

    // ==================================================================
    // Draws and checks
    // ==================================================================
    initial begin
        seed_v = SEED;
        checks = 0; fails = 0; saw_zero = 0; saw_neg = 0;
        for (i = 0; i < 6; i = i + 1) rows_seen[i] = 0;
        @(negedge clk);
        for (n = 0; n < CASES; n = n + 1) begin
            // E_max, and the entries: below it, or it on 1..4 of them
            e_max = 8'd1 + ($unsigned($random(seed_v)) % 253);
            for (k = 0; k < 21; k = k + 1) begin
                e = (e_max > 1) ? ($unsigned($random(seed_v)) % (e_max - 1)) : 8'd0;
                if (n % 17 == 0) e = e_max;             // all equal: row 0
                p_flat[k*32 +: 32] = {$random(seed_v)} & 32'h807F_FFFF;
                p_flat[k*32 + 23 +: 8] = e;
            end
            hits = 1 + ($unsigned($random(seed_v)) % 4);
            for (i = 0; i < hits; i = i + 1)
                p_flat[($unsigned($random(seed_v)) % 21)*32 + 23 +: 8] = e_max;
            // the diagonal
            for (i = 0; i < 6; i = i + 1) begin
                case ($unsigned($random(seed_v)) % 8)
                    0: w = {WA{1'b0}};
                    1: w = {1'b1, {(WA-1){1'b0}}} | {$random(seed_v), $random(seed_v)};
                    2: w = {{(WA-1){1'b0}}, 1'b1};
                    3: w = {1'b0, {(WA-1){1'b1}}};
                    4: w = {{(WA-1){1'b0}}, 1'b1} << ($unsigned($random(seed_v)) % (WA - 1));
                    default: w = {1'b0, {(WA-33){1'b0}}, $random(seed_v)} >> ($unsigned($random(seed_v)) % 32)
                               | ({$random(seed_v), $random(seed_v)} & {1'b0, {(WA-1){1'b1}}}) >> ($unsigned($random(seed_v)) % (WA - 1));
                endcase
                diag_flat[i*WA +: WA] = w;
            end
            // the bench's reading
            want_c = -1;
            for (k = 20; k >= 0; k = k - 1)
                if (p_flat[k*32 + 23 +: 8] == e_max) want_c = row_of(k);
            first = want_c;
            want_len = len_of(diag_flat[first*WA +: WA]);
            rows_seen[first] = rows_seen[first] + 1;
            if (diag_flat[first*WA +: WA] == {WA{1'b0}}) saw_zero = saw_zero + 1;
            if (diag_flat[first*WA + WA - 1]) saw_neg = saw_neg + 1;
            // the device: take, then c, then the length; both hold
            take = 1'b1;
            @(negedge clk);
            take = 1'b0;
            check(c, want_c, "c");
            @(negedge clk);
            check(len, want_len, "len");
            // new inputs after the take: c and the length must not follow
            for (k = 0; k < 21; k = k + 1) p_flat[k*32 +: 32] = $random(seed_v);
            e_max     = p_flat[20*32 + 23 +: 8];   // (another entry matches now)
            diag_flat = ~diag_flat;
            @(negedge clk);
            check(c, want_c, "c held");
            check(len, want_len, "len held");
            @(negedge clk);
            check(c, want_c, "c held");
            check(len, want_len, "len held");
        end
        for (i = 0; i < 6; i = i + 1)
            if (rows_seen[i] == 0) begin
                fails = fails + 1;
                $display("FAIL no draw had seed row %0d", i);
            end
        if (saw_zero == 0 || saw_neg == 0) begin
            fails = fails + 1;
            $display("FAIL no zero (%0d) or negative (%0d) seed diagonal", saw_zero, saw_neg);
        end
        if (fails == 0)
            $display("PASS %0d checks, seed rows %0d %0d %0d %0d %0d %0d", checks,
                rows_seen[0], rows_seen[1], rows_seen[2], rows_seen[3], rows_seen[4], rows_seen[5]);
        else
            $display("FAIL %0d of %0d checks", fails, checks);
        $finish;
    end
endmodule

`default_nettype wire
