// core_dx_scale_tb.v: self-checking Icarus Verilog testbench of
// core_dx_scale.v (the correction's scaling, DXS).
//
// Purpose: checks o_dx, o_sat, o_tag and o_dx_abs against the bench's own
// reading of the documented arithmetic (docs/numerics.md, step 5 of the
// operation order, and the module's header): with sh = i_shift - 48,
// dx = sat48(floor(acc / 2^sh + 1/2)) for sh >= -48 (exact 256-bit
// arithmetic here, not the module's shifter window), and for sh < -48
// (i_shift < 0) a saturated dx unless acc = 0 (the module's contract:
// |acc 2^-sh| >= 2^49 there). o_dx_abs is |o_dx|. Inputs: seeded
// random accumulators of every bit length up to RW (so that both small and
// saturating results occur), rounding ties made on purpose, shifts from
// below 0 to beyond the clamp at RW + 49, and random gaps in i_valid. Run
// across parameter sets by harness/sim/tests/module_benches.rs. Prints
// "PASS <checks>" or "FAIL ..." and finishes.
`timescale 1ns / 1ps
`default_nettype none

module core_dx_scale_tb;
    parameter integer RW    = 100;    // accumulator width
    parameter integer SEED  = 1;      // $random seed
    parameter integer COUNT = 10000;  // inputs

    localparam [47:0] POS_SAT = {1'b0, {47{1'b1}}};
    localparam [47:0] NEG_SAT = {1'b1, 47'd0};

    reg               clk = 1'b0;
    reg               reset = 1'b1;
    reg               valid = 1'b0;
    reg  [2:0]        tag = 3'd0;
    reg  [RW-1:0]     acc = {RW{1'b0}};
    reg  signed [11:0] shift = 12'sd48;
    wire              o_valid;
    wire [2:0]        o_tag;
    wire [47:0]       o_dx;
    wire              o_sat;
    wire [47:0]       o_dx_abs;

    core_dx_scale #(.RW(RW), .TAG_W(3)) dut (
        .i_clk(clk), .i_reset(reset), .i_valid(valid), .i_tag(tag),
        .i_acc(acc), .i_shift(shift), .o_valid(o_valid), .o_tag(o_tag),
        .o_dx(o_dx), .o_sat(o_sat), .o_dx_abs(o_dx_abs)
    );

    always #5 clk = ~clk;

    integer seed, k, b, len, sh, errors, checks, sats, ties, head, tail;
    reg [255:0] rnd;
    reg signed [255:0] v, r;
    // the expected results in input order (a FIFO of 8: latency 2)
    reg [47:0] want_dx  [0:7];
    reg        want_sat [0:7];
    reg [2:0]  want_tag [0:7];

    // the expected dx and saturation of (acc, shift)
    task expect_of;
        input [RW-1:0] a;
        input integer s_u;
        output [47:0] dx;
        output        sat;
        begin
            v  = $signed({{(256 - RW){a[RW-1]}}, a});
            sh = s_u - 48;
            if (s_u < 0) begin
                sat = (v != 0);
                dx  = !sat ? 48'd0 : (v < 0 ? NEG_SAT : POS_SAT);
            end else begin
                if (sh <= 0)
                    r = v <<< (-sh);
                else
                    r = (v + (256'sd1 <<< (sh - 1))) >>> sh;
                sat = (r > $signed({208'd0, POS_SAT})) || (r < -$signed({208'd0, 48'h8000_0000_0000}));
                dx  = sat ? (r < 0 ? NEG_SAT : POS_SAT) : r[47:0];
            end
        end
    endtask

    reg [47:0] e_dx;
    reg        e_sat;
    reg [47:0] abs_want;

    // the results, as they come out
    always @(posedge clk) begin
        if (!reset && o_valid) begin
            checks = checks + 1;
            abs_want = o_dx[47] ? (~o_dx + 48'd1) : o_dx;
            if (o_dx !== want_dx[tail] || o_sat !== want_sat[tail]
                || o_tag !== want_tag[tail] || o_dx_abs !== abs_want) begin
                errors = errors + 1;
                if (errors < 8)
                    $display("FAIL result %0d: dx %h sat %b tag %0d abs %h, want dx %h sat %b tag %0d abs %h",
                             checks, o_dx, o_sat, o_tag, o_dx_abs, want_dx[tail],
                             want_sat[tail], want_tag[tail], abs_want);
            end
            tail = (tail + 1) % 8;
        end
    end

    initial begin
        seed = SEED;
        errors = 0; checks = 0; sats = 0; ties = 0; head = 0; tail = 0;
        repeat (3) @(posedge clk);
        #1 reset = 1'b0;
        for (k = 0; k < COUNT; k = k + 1) begin
            @(negedge clk);
            valid = ($random(seed) & 7) != 0;
            if (valid) begin
                for (b = 0; b < 256; b = b + 32)
                    rnd = (rnd << 32) | {$random(seed)};
                // a bit length from 1 to RW, sign-extended
                len = 1 + ({$random(seed)} % RW);
                acc = rnd[RW-1:0];
                for (b = 0; b < RW; b = b + 1)
                    if (b >= len)
                        acc[b] = acc[len-1];
                case ({$random(seed)} % 16)
                    0:       shift = -12'sd1 - ({$random(seed)} % 8);        // sh < -48
                    1:       shift = {$random(seed)} % 48;                   // -48 <= sh < 0
                    2:       shift = 12'sd150 + ({$random(seed)} % 100);     // beyond the clamp
                    3:       shift = 12'sd48 + len - 48 + ({$random(seed)} % 4); // near saturation
                    default: shift = 12'sd48 + ({$random(seed)} % 102);      // 0 <= sh <= 101
                endcase
                if (shift < -12'sd100)
                    shift = -12'sd100;
                // a rounding tie: acc = m 2^sh + 2^(sh-1) with a 32-bit m,
                // for 1 <= sh <= RW - 34 (so that it fits RW bits)
                if (({$random(seed)} % 8) == 0) begin
                    sh = 1 + ({$random(seed)} % (RW - 34));
                    shift = sh + 48;
                    v = $signed({{(256 - 32){rnd[31]}}, rnd[31:0]});
                    v = (v <<< sh) + (256'sd1 <<< (sh - 1));
                    acc = v[RW-1:0];
                    ties = ties + 1;
                end
                tag = tag + 3'd1;
                expect_of(acc, shift, e_dx, e_sat);
                want_dx[head]  = e_dx;
                want_sat[head] = e_sat;
                want_tag[head] = tag;
                sats = sats + e_sat;
                head = (head + 1) % 8;
            end
        end
        @(negedge clk) valid = 1'b0;
        repeat (4) @(posedge clk);
        #1;
        if (head != tail) begin
            errors = errors + 1;
            $display("FAIL %0d results outstanding", (head - tail + 8) % 8);
        end
        if (sats == 0 || ties == 0) begin
            errors = errors + 1;
            $display("FAIL the stimulus reached %0d saturations and %0d ties", sats, ties);
        end
        if (errors == 0)
            $display("PASS %0d (%0d saturated, %0d ties)", checks, sats, ties);
        $finish;
    end

endmodule

`default_nettype wire
