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
    // One process over every word: the hardware is the same byte-enabled
    // registers (word k's lane b loads when i_we, i_slot = BASE + k and
    // i_strb[b]), but a simulator evaluates one test per cycle instead of
    // one process per byte lane (4 NWORDS of them; docs/architecture.md,
    // "Simulation speed").
    reg [NWORDS*32-1:0] r_words;                         // word k at [k*32 +: 32]
    integer k, b;

    always @(posedge i_clk)
        if (i_clr)
            r_words <= {(NWORDS*32){1'b0}};
        else if (i_we)
            for (k = 0; k < NWORDS; k = k + 1)
                if ({{(32-SLOT_BITS){1'b0}}, i_slot} == BASE + k)
                    for (b = 0; b < 4; b = b + 1)
                        if (i_strb[b])
                            r_words[k*32 + b*8 +: 8] <= i_data[b*8 +: 8];

    assign o_words = r_words;
endmodule

`default_nettype wire
