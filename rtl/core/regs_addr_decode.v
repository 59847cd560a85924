// regs_addr_decode.v: the register file's address decoder, word address ->
// {region, place}, for the write and the read channel.
//
// Purpose: maps a word address (byte address [11:2]) to the region of the
// register map it falls in (K_* in ivisnav_regs_slots.vh: hole, CSR, H,
// W upper, W mirror, y, x, P) and the place of its word: for an input
// word, its memory and address in the input bank (regs_input_bank; a W
// mirror address names the stored word), for any other readable word its
// index in the register file's read multiplexer (0 the hole, then the
// CSRs, x and P), both derived from the word's read slot
// (ivisnav_regs_slots.vh). The map is
// docs/registers.md; its addresses come from ivisnav_regmap.vh, generated
// from harness/model/src/device/regs.rs.
//
// The decoder is a table over the 1024 word addresses, evaluated at
// elaboration: the hardware is a 10-input lookup per output bit (a few LUT
// levels) instead of the compares, subtracts and W's triangle arithmetic
// on the address (32 levels in front of the read multiplexer, once the
// design's longest path), and the read needs no second lookup behind it.
// One table serves both lookups.
`default_nettype none

module regs_addr_decode #(
    parameter integer N         = 6,   // beacons: rows of H, order of W, length of y (6..16)
    parameter integer NMAX      = 16   // W row stride in the address map
) (
    input  wire [9:0]           i_wr_word,  // write address [11:2]
    output wire [2:0]           o_wr_kind,  // its region (K_*)
    output wire [3:0]           o_wr_mem,   // its input memory (0..5 H's columns, 6 W, 7 y; 8 none)
    output wire [7:0]           o_wr_addr,  // its address there
    input  wire [9:0]           i_rd_word,  // read address [11:2]
    output wire [2:0]           o_rd_kind,  // its region (K_*)
    output wire [3:0]           o_rd_mem,   // its input memory (as o_wr_mem)
    output wire [7:0]           o_rd_addr,  // its address there
    output wire [5:0]           o_rd_res    // its index among the other words (0 hole, CSRs, x, P)
);

    // ==================================================================
    // Declarations: the register map and the slot layout
    // ==================================================================
    `include "ivisnav_regmap.vh"
    `include "ivisnav_regs_slots.vh"

    generate
        if (NW_UP > 256 || NRES > 64) begin : g_bad_widths
            regs_addr_decode_fields_too_narrow u_bad ();
        end
    endgenerate

    // ==================================================================
    // The decoder (elaboration only, so out of line and branch coverage)
    // ==================================================================
    /* verilator coverage_off */
    // a slot's place in the input bank: {memory, address}, memory 0..5
    // H's columns (H[k][c] at address k of column c), 6 W's upper triangle
    // (row-major), 7 y, 8 none (regs_input_bank)
    function [11:0] place(input integer sl);
        // only the low bits of the memory and the address are returned
        /* verilator lint_off UNUSEDSIGNAL */
        integer m, a;
        /* verilator lint_on UNUSEDSIGNAL */
        begin
            m = {28'd0, MEM_NONE};
            a = 0;
            if (sl >= SLOT_H && sl < SLOT_W) begin
                m = (sl - SLOT_H) % H_COLS;
                a = (sl - SLOT_H) / H_COLS;
            end else if (sl >= SLOT_W && sl < SLOT_Y) begin
                m = {28'd0, MEM_W};
                a = sl - SLOT_W;
            end else if (sl >= SLOT_Y && sl < SLOT_X) begin
                m = {28'd0, MEM_Y};
                a = sl - SLOT_Y;
            end
            place = {m[3:0], a[7:0]};
        end
    endfunction
    // a slot's index among the words the bank does not hold: slots 0 ..
    // SLOT_H - 1 (the hole and the CSRs), then SLOT_X .. NSLOT - 1 (x, P)
    // from SLOT_H on; 0 (the hole) for an input slot
    function [5:0] res(input integer sl);
        // only the low 6 bits are returned
        /* verilator lint_off UNUSEDSIGNAL */
        integer ix;
        /* verilator lint_on UNUSEDSIGNAL */
        begin
            ix = 0;
            if (sl < SLOT_H)
                ix = sl;
            else if (sl >= SLOT_X && sl < NSLOT)
                ix = sl - SLOT_X + RES_X;
            res = ix[5:0];
        end
    endfunction
    localparam integer DEC_W = 3 + 4 + 8 + 6;           // {kind, mem, addr, res}
    function [DEC_W-1:0] decode;
        input [9:0] word;                 // byte address [11:2]
        integer ba;                       // the byte address, word aligned
        integer off;                      // word offset into the block
        integer wi, wj;                   // W row and column
        integer slot;                     // the word's read slot
        reg [2:0] kind;
        begin
            ba   = {20'd0, word, 2'b00};
            kind = K_HOLE;
            slot = 0;
            if (ba < ADDR_PASSES + 4) begin
                kind = K_CSR;
                slot = SLOT_CSR + ba / 4;
            end else if (ba >= ADDR_H_BASE && ba < ADDR_H_BASE + 4 * H_COLS * N) begin
                kind = K_H;
                slot = SLOT_H + (ba - ADDR_H_BASE) / 4;
            end else if (ba >= ADDR_W_BASE && ba < ADDR_W_BASE + 4 * NMAX * NMAX) begin
                off = (ba - ADDR_W_BASE) / 4;
                wi  = off / NMAX;
                wj  = off % NMAX;
                if (wi < N && wj < N) begin
                    if (wj >= wi) begin
                        kind = K_WU;
                        slot = w_slot(wi, wj);
                    end else begin
                        kind = K_WL;
                        slot = w_slot(wj, wi);
                    end
                end
            end else if (ba >= ADDR_Y_BASE && ba < ADDR_Y_BASE + 4 * N) begin
                kind = K_Y;
                slot = SLOT_Y + (ba - ADDR_Y_BASE) / 4;
            end else if (ba >= ADDR_X_BASE && ba < ADDR_X_BASE + 4 * NX) begin
                kind = K_X;
                slot = SLOT_X + (ba - ADDR_X_BASE) / 4;
            end else if (ba >= ADDR_P_BASE && ba < ADDR_P_BASE + 4 * NP) begin
                kind = K_P;
                slot = SLOT_P + (ba - ADDR_P_BASE) / 4;
            end
            decode = {kind, place(slot), res(slot)};
        end
    endfunction

    function [1024*DEC_W-1:0] decode_table(input integer unused);
        integer wa;                       // word address
        begin
            // every entry is written (a constant function needs an input)
            for (wa = 0; wa < 1024 + unused; wa = wa + 1)
                decode_table[wa*DEC_W +: DEC_W] = decode(wa[9:0]);
        end
    endfunction
    /* verilator coverage_on */

    // ==================================================================
    // The table and its two lookups
    // ==================================================================
    localparam [1024*DEC_W-1:0] DEC_TABLE = decode_table(0);
    wire [DEC_W-1:0] dec_w [0:1023];                     // DEC_TABLE as words
    genvar gd;
    generate
        for (gd = 0; gd < 1024; gd = gd + 1) begin : g_dec
            assign dec_w[gd] = DEC_TABLE[gd*DEC_W +: DEC_W];
        end
    endgenerate

    wire [DEC_W-1:0] wr_dec = dec_w[i_wr_word];
    wire [DEC_W-1:0] rd_dec = dec_w[i_rd_word];
    assign o_wr_kind = wr_dec[20:18];
    assign o_wr_mem  = wr_dec[17:14];
    assign o_wr_addr = wr_dec[13:6];
    assign o_rd_kind = rd_dec[20:18];
    assign o_rd_mem  = rd_dec[17:14];
    assign o_rd_addr = rd_dec[13:6];
    assign o_rd_res  = rd_dec[5:0];

    // (a write needs no index among the other words)
    // Verilator lint_off UNUSEDSIGNAL
    wire unused = &{1'b0, wr_dec[5:0]};
    // Verilator lint_on UNUSEDSIGNAL
endmodule

`default_nettype wire
