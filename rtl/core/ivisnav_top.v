// ivisnav_top.v: the iVisNav rate-estimation core with its AXI4-Lite slave.
//
// Purpose: the IP a Zynq design instantiates. The ARM side (the driver,
// harness/model/src/device/driver.rs) writes H, W and y through AXI4-Lite, starts a
// run, waits for DONE (polling STATUS or the level interrupt o_irq) and reads
// x, P, the flags and the cycle count. Register map: docs/registers.md.
//   ivisnav_regs  AXI4-Lite slave, register file, IDLE/SEND_DATA/COMPUTE/DONE FSM
//   ivisnav_core  the datapath (docs/architecture.md)
//
// Debug outputs (leave unconnected in a system; used by the waveform and
// coverage tools of the harness): o_state is the datapath sequencer state
// (ivisnav_core S_*: 0 IDLE, 1 P1, 2 P2, 3 INV, 4 RES, 5 BLK, 6 MV, 7 DXS,
// 8 UPD, 9 OUT); o_regs_state is the register block's FSM
// state (ivisnav_regs ST_*: 0 IDLE, 1 SEND_DATA, 2 COMPUTE, 3 DONE, the
// value STATUS[1:0] reads).
`default_nettype none

module ivisnav_top #(
    parameter integer N     = 6,   // beacons (rows of H), 6..16
    parameter integer ITERS = 3,   // solve passes always made (1..ITERS_MAX)
    parameter integer ITERS_MAX = 20, // the pass limit (ITERS..255; CONFIG1)
    parameter integer X_INT = 12   // integer bits of the internal x format
) (
    input  wire        S_AXI_ACLK,     // clock
    input  wire        S_AXI_ARESETN,  // synchronous reset, active low
    input  wire [11:0] S_AXI_AWADDR,   // write address
    input  wire [2:0]  S_AXI_AWPROT,   // ignored
    input  wire        S_AXI_AWVALID,  // write address valid
    output wire        S_AXI_AWREADY,  // write address ready
    input  wire [31:0] S_AXI_WDATA,    // write data
    input  wire [3:0]  S_AXI_WSTRB,    // write byte lanes
    input  wire        S_AXI_WVALID,   // write data valid
    output wire        S_AXI_WREADY,   // write data ready
    output wire [1:0]  S_AXI_BRESP,    // write response
    output wire        S_AXI_BVALID,   // write response valid
    input  wire        S_AXI_BREADY,   // write response ready
    input  wire [11:0] S_AXI_ARADDR,   // read address
    input  wire [2:0]  S_AXI_ARPROT,   // ignored
    input  wire        S_AXI_ARVALID,  // read address valid
    output wire        S_AXI_ARREADY,  // read address ready
    output wire [31:0] S_AXI_RDATA,    // read data
    output wire [1:0]  S_AXI_RRESP,    // read response
    output wire        S_AXI_RVALID,   // read data valid
    input  wire        S_AXI_RREADY,   // read data ready
    output wire        o_irq,          // level interrupt: DONE and IRQ_EN
    output wire [3:0]  o_state,        // datapath sequencer state (debug, coverage)
    output wire [1:0]  o_regs_state    // register-block FSM state (debug, coverage)
);

    // ==================================================================
    // Formats and the nominal latency (docs/architecture.md)
    // ==================================================================
    localparam integer G_FRAC = 47 - $clog2(N + 1);
    localparam integer A_FRAC = 47 - $clog2(N * N + 1);
    localparam integer X_FRAC = 47 - X_INT;

    // INV's length in slots (FPE_INV_LEN), generated with the ROM
    `include "fpe_layout.vh"

    // the refinement's A format (A_EXT, CONFIG1's RES_FRAC), generated
    // from core_model
    `include "core_cert.vh"

    // The CYCLES count of a clean run that converges in ITERS passes (every
    // cond(A') below 1e4 measured) with a full W: the datapath's START-pulse-to-DONE-pulse
    // latency (core_model::latency) plus the cycle from the accepted START
    // write to the START pulse. A diagonal W takes N^2 - N cycles less.
    // (the engine starts with A's first load, 35 cycles before its last,
    // which comes 10 cycles after P2: fpe::load_edge)
    localparam integer LAT = 1 + (N * N) + (6 * N + 4) + 10 - 35 + (FPE_INV_LEN + 3)
                           + (6 + 10 + 8 + 1) + (ITERS - 1) * (3 + 1 + 10 + 8 + 1) + 3
                           + 1;

    // ==================================================================
    // Register block and datapath
    // ==================================================================
    wire [7:0]        in_row, in_term;   // the datapath's read of the inputs
    wire [6*32-1:0]   in_h;
    wire [31:0]       in_w, in_y;
    wire              in_w_diag;
    wire              core_start, core_reset, core_done, core_free;
    wire [6*32-1:0]   x_flat;
    wire [21*32-1:0]  p_flat;
    wire [4:0]        flags;
    wire [7:0]        passes;

    ivisnav_regs #(
        .N(N), .ITERS(ITERS), .ITERS_MAX(ITERS_MAX), .IN_FRAC(31), .X_FRAC(X_FRAC), .G_FRAC(G_FRAC),
        .A_FRAC(A_FRAC), .A_EXT(A_EXT), .LAT_NOMINAL(LAT)
    ) u_regs (
        .S_AXI_ACLK(S_AXI_ACLK), .S_AXI_ARESETN(S_AXI_ARESETN),
        .S_AXI_AWADDR(S_AXI_AWADDR), .S_AXI_AWPROT(S_AXI_AWPROT),
        .S_AXI_AWVALID(S_AXI_AWVALID), .S_AXI_AWREADY(S_AXI_AWREADY),
        .S_AXI_WDATA(S_AXI_WDATA), .S_AXI_WSTRB(S_AXI_WSTRB),
        .S_AXI_WVALID(S_AXI_WVALID), .S_AXI_WREADY(S_AXI_WREADY),
        .S_AXI_BRESP(S_AXI_BRESP), .S_AXI_BVALID(S_AXI_BVALID),
        .S_AXI_BREADY(S_AXI_BREADY),
        .S_AXI_ARADDR(S_AXI_ARADDR), .S_AXI_ARPROT(S_AXI_ARPROT),
        .S_AXI_ARVALID(S_AXI_ARVALID), .S_AXI_ARREADY(S_AXI_ARREADY),
        .S_AXI_RDATA(S_AXI_RDATA), .S_AXI_RRESP(S_AXI_RRESP),
        .S_AXI_RVALID(S_AXI_RVALID), .S_AXI_RREADY(S_AXI_RREADY),
        .i_in_row(in_row), .i_in_term(in_term), .o_in_h(in_h), .o_in_w(in_w), .o_in_y(in_y),
        .o_in_w_diag(in_w_diag),
        .o_core_start(core_start), .o_core_reset(core_reset),
        .i_core_done(core_done), .i_inputs_free(core_free), .i_x_flat(x_flat), .i_p_flat(p_flat),
        .i_flags(flags), .i_passes(passes), .o_irq(o_irq),
        .o_state(o_regs_state));

    /* verilator lint_off PINCONNECTEMPTY */
    ivisnav_core #(.N(N), .ITERS(ITERS), .ITERS_MAX(ITERS_MAX), .X_INT(X_INT)) u_core (
        .i_clk(S_AXI_ACLK), .i_reset(core_reset), .i_start(core_start),
        .o_in_row(in_row), .o_in_term(in_term), .i_in_h(in_h), .i_in_w(in_w), .i_in_y(in_y),
        .i_in_w_diag(in_w_diag),
        .o_busy(), .o_done(core_done), .o_inputs_free(core_free), .o_x_flat(x_flat), .o_p_flat(p_flat),
        .o_flags(flags), .o_passes(passes), .o_state(o_state));
    /* verilator lint_on PINCONNECTEMPTY */

endmodule

`default_nettype wire
