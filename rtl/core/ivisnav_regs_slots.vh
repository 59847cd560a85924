// ivisnav_regs_slots.vh: the read-slot layout of the register file, shared
// by ivisnav_regs, regs_addr_decode and their benches.
//
// Every distinct readable word has a slot number, in the order hole (slot
// 0, reads 0 with DECERR), CSRs, H, W upper triangle, y, x, P. A lower-
// triangle W address reads the slot of its mirror, so each distinct word
// has one place (regs_addr_decode: in the input bank, or in the read
// multiplexer). Needs N (the includer's parameter) and
// H_COLS, NX, NP (ivisnav_regmap.vh, included first).
    // (each includer reads some of these: unused ones are not a finding)
    /* verilator lint_off UNUSEDPARAM */
    localparam integer NCSR      = 8;                     // CSR words, 0x000..0x01C
    localparam integer NW_UP     = N * (N + 1) / 2;       // stored W words
    localparam integer SLOT_CSR  = 1;                     // first CSR slot
    localparam integer SLOT_H    = SLOT_CSR + NCSR;       // first H slot
    localparam integer SLOT_W    = SLOT_H + H_COLS * N;   // first W slot
    localparam integer SLOT_Y    = SLOT_W + NW_UP;        // first y slot
    localparam integer SLOT_X    = SLOT_Y + N;            // first x slot
    localparam integer SLOT_P    = SLOT_X + NX;           // first P slot
    localparam integer NSLOT     = SLOT_P + NP;           // slots, hole included
    // a word's place (regs_addr_decode): in the input bank, memory 0..5
    // (H's column c) or ...
    localparam [3:0]   MEM_W     = 4'd6;                  // ... W's upper triangle
    localparam [3:0]   MEM_Y     = 4'd7;                  // ... y
    localparam [3:0]   MEM_NONE  = 4'd8;                  // not an input word
    // ... or, for the other readable words, an index in the register
    // file's read multiplexer: the hole and the CSRs at their slot, then
    localparam integer RES_X     = SLOT_H;                // x
    localparam integer RES_P     = RES_X + NX;            // P
    localparam integer NRES      = RES_P + NP;            // indices used
    /* verilator lint_on UNUSEDPARAM */

    // region codes of the address decoder
    /* verilator lint_off UNUSEDPARAM */
    localparam [2:0]   K_HOLE = 3'd0;                // no register: DECERR
    localparam [2:0]   K_CSR  = 3'd1;                // 0x000..0x01C
    localparam [2:0]   K_H    = 3'd2;                // H[i][j], i < N
    localparam [2:0]   K_WU   = 3'd3;                // W[i][j], j >= i (stored)
    localparam [2:0]   K_WL   = 3'd4;                // W[i][j], j < i (mirror)
    localparam [2:0]   K_Y    = 3'd5;                // y[i], i < N
    localparam [2:0]   K_X    = 3'd6;                // x[j], j < 6
    localparam [2:0]   K_P    = 3'd7;                // P[k], k < 21
    /* verilator lint_on UNUSEDPARAM */

    // w_slot runs only at elaboration (constants), so it is left out of
    // line and branch coverage
    /* verilator coverage_off */
    // slot of W[i][j], i <= j: row-major upper triangle after SLOT_W
    function integer w_slot;
        input integer i, j;                // row, column, i <= j
        integer r, base;
        begin
            base = 0;
            for (r = 0; r < N; r = r + 1)
                if (i == r)
                    base = r * N - r * (r - 1) / 2;   // slots before row r
            w_slot = SLOT_W + base + (j - i);
        end
    endfunction
    /* verilator coverage_on */
