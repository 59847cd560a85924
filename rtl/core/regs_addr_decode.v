// regs_addr_decode.v: the register file's address decoder, word address ->
// {region, read slot}, for the write and the read channel.
//
// Purpose: maps a word address (byte address [11:2]) to the region of the
// register map it falls in (K_* in ivisnav_regs_slots.vh: hole, CSR, H,
// W upper, W mirror, y, x, P) and the read slot of its word. The map is
// docs/registers.md; its addresses come from ivisnav_regmap.vh, generated
// from harness/model/src/device/regs.rs.
//
// The decoder is a table over the 1024 word addresses, evaluated at
// elaboration: the hardware is a 10-input lookup per output bit (a few LUT
// levels) instead of the compares, subtracts and W's triangle arithmetic
// on the address (32 levels in front of the read multiplexer, once the
// design's longest path). One table serves both lookups.
`default_nettype none

module regs_addr_decode #(
    parameter integer N         = 6,   // beacons: rows of H, order of W, length of y (6..16)
    parameter integer NMAX      = 16,  // W row stride in the address map
    parameter integer SLOT_BITS = 7    // width of a slot number (>= $clog2 of the slot count)
) (
    input  wire [9:0]           i_wr_word,  // write address [11:2]
    output wire [2:0]           o_wr_kind,  // its region (K_*)
    output wire [SLOT_BITS-1:0] o_wr_slot,  // its read slot
    input  wire [9:0]           i_rd_word,  // read address [11:2]
    output wire [2:0]           o_rd_kind,  // its region (K_*)
    output wire [SLOT_BITS-1:0] o_rd_slot   // its read slot
);

    // ==================================================================
    // Declarations: the register map and the slot layout
    // ==================================================================
    `include "ivisnav_regmap.vh"
    `include "ivisnav_regs_slots.vh"

    generate
        if ((1 << SLOT_BITS) < NSLOT) begin : g_bad_bits
            regs_addr_decode_parameter_SLOT_BITS_too_small u_bad ();
        end
    endgenerate

    // ==================================================================
    // The decoder (elaboration only, so out of line and branch coverage)
    // ==================================================================
    /* verilator coverage_off */
    function [3+SLOT_BITS-1:0] decode;
        input [9:0] word;                 // byte address [11:2]
        integer ba;                       // the byte address, word aligned
        integer off;                      // word offset into the block
        integer wi, wj;                   // W row and column
        // only the low SLOT_BITS bits of the slot number are returned
        /* verilator lint_off UNUSEDSIGNAL */
        integer slot;
        /* verilator lint_on UNUSEDSIGNAL */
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
            decode = {kind, slot[SLOT_BITS-1:0]};
        end
    endfunction

    localparam integer DEC_W = 3 + SLOT_BITS;            // {kind, slot}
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
    assign o_wr_kind = wr_dec[DEC_W-1:SLOT_BITS];
    assign o_wr_slot = wr_dec[SLOT_BITS-1:0];
    assign o_rd_kind = rd_dec[DEC_W-1:SLOT_BITS];
    assign o_rd_slot = rd_dec[SLOT_BITS-1:0];
endmodule

`default_nettype wire
