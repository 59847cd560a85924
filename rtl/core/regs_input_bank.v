// regs_input_bank.v: the register file's stored input words (H, W's upper
// triangle, y), one byte-strobed 32-bit register per read slot.
//
// Purpose: NWORDS registers, word k at read slot BASE + k. A register is
// written at an edge with i_we high and i_slot its own slot, one byte lane
// per strobe bit; i_clr (ARESETN low or SOFT_RESET) clears them all. The
// words leave flat, word k at [k*32 +: 32], for the parent to wire to the
// datapath and to its read multiplexer.
`default_nettype none

module regs_input_bank #(
    parameter integer NWORDS    = 99,  // words stored
    parameter integer BASE      = 9,   // read slot of word 0
    parameter integer SLOT_BITS = 8    // width of a slot number
) (
    input  wire                   i_clk,    // clock
    input  wire                   i_clr,    // synchronous clear, active high
    input  wire                   i_we,     // a write to a stored input is performed
    input  wire [SLOT_BITS-1:0]   i_slot,   // its read slot
    input  wire [3:0]             i_strb,   // its byte lanes
    input  wire [31:0]            i_data,   // its data
    output wire [NWORDS*32-1:0]   o_words   // word k at [k*32 +: 32]
);

    // ==================================================================
    // Register logic
    // ==================================================================
    genvar gi, gb;
    generate
        for (gi = 0; gi < NWORDS; gi = gi + 1) begin : g_in
            localparam integer SLOT = BASE + gi;             // read slot
            reg  [31:0] r;
            wire        we = i_we && (i_slot == SLOT[SLOT_BITS-1:0]);
            for (gb = 0; gb < 4; gb = gb + 1) begin : g_lane
                always @(posedge i_clk)
                    if (i_clr)
                        r[gb*8 +: 8] <= 8'd0;
                    else if (we && i_strb[gb])
                        r[gb*8 +: 8] <= i_data[gb*8 +: 8];
            end
            assign o_words[gi*32 +: 32] = r;
        end
    endgenerate
endmodule

`default_nettype wire
