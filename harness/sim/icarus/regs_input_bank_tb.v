// regs_input_bank_tb.v: self-checking Icarus Verilog testbench of
// regs_input_bank.v.
//
// Purpose: drives seeded random writes (random input slots, data and byte
// strobes, with writes aimed at other slots and clears among them) and
// keeps its own copy of the words as byte-enabled registers cleared to 0,
// a write stored at the edge after the one that performs it (the
// behaviour regs_input_bank documents). After every edge it checks
// both read ports against that copy: the bus's o_rd_word for a random slot
// (every slot, input or not, in a sweep every 64 cycles), and the
// datapath's o_h, o_w, o_y for a random row and term (rows and terms of N
// or more among them; every pair in the sweep), and o_w_diag. W is read
// through its upper triangle, so W[i][k] and W[k][i] are the same word.
// Run across parameter sets by harness/sim/tests/module_benches.rs. Prints
// "PASS <checks>" or "FAIL ..." and finishes.
`timescale 1ns / 1ps
`default_nettype none

module regs_input_bank_tb;
    parameter integer N    = 6;      // beacons
    parameter integer SEED = 1;      // $random seed
    parameter integer OPS  = 4000;   // cycles

    `include "ivisnav_regmap.vh"
    `include "ivisnav_regs_slots.vh"
    localparam integer SLOT_BITS = $clog2(NSLOT);
    localparam integer NS        = 1 << SLOT_BITS;

    reg                  clk, clr, we;
    reg  [SLOT_BITS-1:0] slot, rd_slot;
    reg  [3:0]           strb;
    reg  [31:0]          data;
    reg  [7:0]           row, term;
    wire [31:0]          rd_word, w, y;
    wire [6*32-1:0]      h;
    wire                 w_diag;

    // a slot's place {memory, address} as regs_addr_decode gives it (H[k][c]
    // at address k of memory c, W's upper triangle row-major in memory 6,
    // y in memory 7; 8 for any other slot)
    function [11:0] place(input integer sl);
        integer m, a;
        begin
            m = MEM_NONE;
            a = 0;
            if (sl >= SLOT_H && sl < SLOT_W) begin
                m = (sl - SLOT_H) % 6;
                a = (sl - SLOT_H) / 6;
            end else if (sl >= SLOT_W && sl < SLOT_Y) begin
                m = MEM_W;
                a = sl - SLOT_W;
            end else if (sl >= SLOT_Y && sl < SLOT_X) begin
                m = MEM_Y;
                a = sl - SLOT_Y;
            end
            place = {m[3:0], a[7:0]};
        end
    endfunction
    wire [11:0] wr_pl = place(slot);
    wire [11:0] rd_pl = place(rd_slot);

    regs_input_bank #(.N(N), .CW(8)) dut (
        .i_clk(clk), .i_clr(clr), .i_we(we), .i_mem(wr_pl[11:8]), .i_addr(wr_pl[7:0]),
        .i_strb(strb), .i_data(data), .i_rd_mem(rd_pl[11:8]), .i_rd_addr(rd_pl[7:0]),
        .o_rd_word(rd_word), .i_row(row), .i_term(term),
        .o_h(h), .o_w(w), .o_y(y), .o_w_diag(w_diag));

    // ==================================================================
    // The bench's copy: one word per slot (0 outside the input slots)
    // ==================================================================
    reg [31:0] ref_w [0:NS-1];
    reg                 p_we;             // the write in flight (stored at the next edge)
    reg [SLOT_BITS-1:0] p_slot;
    reg [3:0]           p_strb;
    reg [31:0]          p_data;
    integer seed, k, b, i, j, t, errors, checks;

    function is_input(input integer s);
        is_input = (s >= SLOT_H) && (s < SLOT_X);
    endfunction

    task expect32(input [31:0] got, input [31:0] want, input [8*24-1:0] what,
                  input integer a0, input integer a1);
        begin
            checks = checks + 1;
            if (got !== want) begin
                errors = errors + 1;
                if (errors < 8)
                    $display("FAIL %0s (%0d, %0d) = %h, want %h", what, a0, a1, got, want);
            end
        end
    endtask

    // the copy's diagonal-W bit, formed again after each change of the copy
    reg diag_ref;
    task update_diag;
        integer lo, hi;
        begin
            diag_ref = 1'b1;
            for (lo = 0; lo < N; lo = lo + 1)
                for (hi = lo + 1; hi < N; hi = hi + 1)
                    if (ref_w[w_slot(lo, hi)] != 32'd0)
                        diag_ref = 1'b0;
        end
    endtask

    // every output for the current rd_slot, row and term
    task check_now;
        reg [31:0] want;
        integer    lo, hi, jj;
        begin
            #1;
            want = is_input(rd_slot) ? ref_w[rd_slot] : 32'd0;
            expect32(rd_word, want, "bus read of slot", rd_slot, 0);
            for (jj = 0; jj < 6; jj = jj + 1)
                expect32(h[jj*32 +: 32], (term < N) ? ref_w[SLOT_H + 6 * term + jj] : 32'd0,
                         "H row, word", term, jj);
            lo = (row < term) ? row : term;
            hi = (row < term) ? term : row;
            expect32(w, (hi < N) ? ref_w[w_slot(lo, hi)] : 32'd0, "W", row, term);
            expect32(y, (term < N) ? ref_w[SLOT_Y + term] : 32'd0, "y", term, 0);
            expect32({31'd0, w_diag}, {31'd0, diag_ref}, "w_diag", 0, 0);
        end
    endtask

    // a row or term: mostly below N, sometimes N .. N + 1, sometimes large
    function [7:0] pick(input [31:0] r);
        pick = (r % 16 == 0) ? 8'd255 - (r % 3) : ((r % 8 == 1) ? N + (r % 2) : r % N);
    endfunction

    always #5 clk = ~clk;

    initial begin
        seed   = SEED;
        errors = 0;
        checks = 0;
        clk    = 1'b0;
        for (k = 0; k < NS; k = k + 1)
            ref_w[k] = 32'd0;
        // the clear first (the memories' contents are unknown before it)
        clr = 1'b1; we = 1'b0; slot = 0; strb = 4'd0; data = 32'd0;
        rd_slot = 0; row = 8'd0; term = 8'd0; p_we = 1'b0;
        update_diag;
        @(posedge clk); #1;
        clr = 1'b0;
        for (t = 0; t < OPS; t = t + 1) begin
            // this cycle's operation
            // (a clear and a write at one edge now and then: the clear
            // wins, and drops the write)
            k    = {$random(seed)} % 100;
            clr  = (k < 3);
            we   = (k >= 2 && k < 70);
            // an input slot mostly; any slot (CSR, x, P, padding) at times
            if ({$random(seed)} % 8 == 0)
                slot = {$random(seed)} % NS;
            else
                slot = SLOT_H + {$random(seed)} % (SLOT_X - SLOT_H);
            strb = ({$random(seed)} % 3 == 0) ? 4'hF : $random(seed);
            // zero words often, so that o_w_diag toggles
            data = ({$random(seed)} % 4 == 0) ? 32'd0 : $random(seed);
            rd_slot = {$random(seed)} % NS;
            row     = pick({$random(seed)});
            term    = pick({$random(seed)});
            @(posedge clk);
            #1;
            // the copy: the edge's clear, or the write of the edge before
            // (a write is stored at the edge after the one that performs
            // it); the clear drops a write in flight
            if (clr) begin
                for (k = 0; k < NS; k = k + 1)
                    ref_w[k] = 32'd0;
                p_we = 1'b0;
            end else begin
                if (p_we)
                    for (b = 0; b < 4; b = b + 1)
                        if (p_strb[b])
                            ref_w[p_slot][b*8 +: 8] = p_data[b*8 +: 8];
                p_we   = we && is_input(slot);
                p_slot = slot;
                p_strb = strb;
                p_data = data;
            end
            update_diag;
            clr = 1'b0;
            we  = 1'b0;
            check_now;
            if (t % 64 == 63) begin
                // an idle edge first, which stores the write in flight:
                // the sweep's checks take many cycles, with no write
                @(posedge clk);
                #1;
                if (p_we)
                    for (b = 0; b < 4; b = b + 1)
                        if (p_strb[b])
                            ref_w[p_slot][b*8 +: 8] = p_data[b*8 +: 8];
                p_we = 1'b0;
                update_diag;
                for (k = 0; k < NS; k = k + 1) begin
                    rd_slot = k;
                    check_now;
                end
                for (i = 0; i < N + 2; i = i + 1)
                    for (j = 0; j < N + 2; j = j + 1) begin
                        row  = i;
                        term = j;
                        check_now;
                    end
                // back in step: the next inputs change away from an edge
                @(negedge clk);
            end
        end
        if (errors == 0)
            $display("PASS %0d", checks);
        else
            $display("FAIL %0d of %0d", errors, checks);
        $finish;
    end
endmodule

`default_nettype wire
