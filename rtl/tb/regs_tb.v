// regs_tb.v: Verilator test top for ivisnav_regs with a fake datapath.
//
// Purpose: drives ivisnav_regs (the AXI4-Lite register file, FSM and
// interrupt of the core) from the Rust AXI4-Lite master of
// harness/sim/src/axil/, with a fake datapath in place of the real one so
// that the tests can check the whole register round trip, and with checkers
// for what the register block promises the datapath.
//
// Fake datapath (reset by o_core_reset):
//   * sees o_core_start at edge S, then waits fake_delay edges, then (once
//     fake_hold is low) pulses i_core_done for one cycle: without hold,
//     i_core_done is sampled at edge S + fake_delay + 2, so ivisnav_regs
//     reports CYCLES = fake_delay + 3 (its START edge is S - 1);
//   * while it runs and fake_free is high, and in its done cycle, it says
//     it has read its inputs (ivisnav_regs' i_inputs_free), so the next
//     image may be written during the run;
//   * it reads its inputs through the register file's read port at row
//     tb_row and term k = tb_term (the bench's inputs; their read is also
//     brought out, tb_h, tb_w, tb_y, tb_w_diag, for the tests to compare
//     with their shadow of the register file at any address);
//   * in the done cycle it presents results that are a fixed function of
//     the words it read at the START edge (snapped then): with h = H's row
//     k, w = W[tb_row][k] and y = y[k] (0 where the row or k is N or more)
//         x[j]   = h[j] ^ y                             (j = 0..5)
//         P[m]   = w + m                                (m = 0..20, mod 2^32)
//         flags  = y[4:0]                               ({CERT, ILL_COND, OVERFLOW, SINGULAR, UNCERT})
//         passes = y[15:8] ^ 8'h03
//     and, in every other cycle, garbage (x[j] = 32'hBAD0_0000 + j,
//     P[k] = 32'hBAD1_0000 + k, flags = 5'b11111, passes = 8'hEE), so a
//     register block that latched at the wrong time would be caught.
//
// Checkers (sticky in tb_errors, cleared only by ARESETN):
//   [0] the words read at (tb_row, tb_term) changed while the fake
//       datapath was running and had not yet said it had read them (the
//       address held)
//   [1] W read asymmetric: W[k][i] differs from the W[i][k] of the cycle
//       before, with no input write or reset between
//   [2] o_core_start while the fake datapath was running
//   [3] o_core_start high for two cycles in a row
//
// Observation: start_count and done_count count o_core_start and
// i_core_done pulses since ARESETN; run_latency is, for the last run, the
// number of edges from S to the edge that sampled i_core_done, so that
// ivisnav_regs' CYCLES must equal run_latency + 1.
`default_nettype none

module regs_tb #(
    parameter integer N = 6   // beacons of the instance under test (6..16)
) (
    input  wire        S_AXI_ACLK,     // clock
    input  wire        S_AXI_ARESETN,  // synchronous reset, active low
    input  wire [11:0] S_AXI_AWADDR,   // write address
    input  wire [2:0]  S_AXI_AWPROT,   // write protection (ignored)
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
    input  wire [2:0]  S_AXI_ARPROT,   // read protection (ignored)
    input  wire        S_AXI_ARVALID,  // read address valid
    output wire        S_AXI_ARREADY,  // read address ready
    output wire [31:0] S_AXI_RDATA,    // read data
    output wire [1:0]  S_AXI_RRESP,    // read response
    output wire        S_AXI_RVALID,   // read data valid
    input  wire        S_AXI_RREADY,   // read data ready
    input  wire [15:0] fake_delay,     // edges the fake datapath waits before finishing
    input  wire        fake_hold,      // 1: the fake datapath does not finish yet
    input  wire        fake_free,      // 1: the running fake datapath has read its inputs
    output wire        irq,            // ivisnav_regs' o_irq
    output wire        core_reset,     // ivisnav_regs' o_core_reset
    output wire [1:0]  regs_state,     // ivisnav_regs' o_state (FSM state)
    output wire        core_busy,      // the fake datapath is running
    output reg  [15:0] start_count,    // o_core_start pulses since ARESETN
    output reg  [15:0] done_count,     // i_core_done pulses since ARESETN
    output reg  [31:0] run_latency,    // edges from start seen to done sampled, last run
    input  wire [7:0]  tb_row,         // the fake datapath's read: row i ...
    input  wire [7:0]  tb_term,        // ... and term k
    output wire [6*32-1:0] tb_h,       // its words: H[k][j] at [j*32 +: 32]
    output wire [31:0] tb_w,           // W[i][k]
    output wire [31:0] tb_y,           // y[k]
    output wire        tb_w_diag,      // no stored W word above the diagonal is nonzero
    output reg  [3:0]  tb_errors       // sticky checker flags (see header)
);

    // ==================================================================
    // Device under test
    // ==================================================================
    wire              core_start;
    wire              core_done;
    wire              core_free;
    wire [6*32-1:0]   x_flat;
    wire [21*32-1:0]  p_flat;
    wire [4:0]        flags;
    wire [7:0]        passes;

    ivisnav_regs #(
        .N(N)
    ) u_regs (
        .S_AXI_ACLK   (S_AXI_ACLK),
        .S_AXI_ARESETN(S_AXI_ARESETN),
        .S_AXI_AWADDR (S_AXI_AWADDR),
        .S_AXI_AWPROT (S_AXI_AWPROT),
        .S_AXI_AWVALID(S_AXI_AWVALID),
        .S_AXI_AWREADY(S_AXI_AWREADY),
        .S_AXI_WDATA  (S_AXI_WDATA),
        .S_AXI_WSTRB  (S_AXI_WSTRB),
        .S_AXI_WVALID (S_AXI_WVALID),
        .S_AXI_WREADY (S_AXI_WREADY),
        .S_AXI_BRESP  (S_AXI_BRESP),
        .S_AXI_BVALID (S_AXI_BVALID),
        .S_AXI_BREADY (S_AXI_BREADY),
        .S_AXI_ARADDR (S_AXI_ARADDR),
        .S_AXI_ARPROT (S_AXI_ARPROT),
        .S_AXI_ARVALID(S_AXI_ARVALID),
        .S_AXI_ARREADY(S_AXI_ARREADY),
        .S_AXI_RDATA  (S_AXI_RDATA),
        .S_AXI_RRESP  (S_AXI_RRESP),
        .S_AXI_RVALID (S_AXI_RVALID),
        .S_AXI_RREADY (S_AXI_RREADY),
        .i_in_row     (tb_row),
        .i_in_term    (tb_term),
        .o_in_h       (tb_h),
        .o_in_w       (tb_w),
        .o_in_y       (tb_y),
        .o_in_w_diag  (tb_w_diag),
        .o_core_start (core_start),
        .o_core_reset (core_reset),
        .i_core_done  (core_done),
        .i_inputs_free(core_free),
        .i_x_flat     (x_flat),
        .i_p_flat     (p_flat),
        .i_flags      (flags),
        .i_passes     (passes),
        .o_irq        (irq),
        .o_state      (regs_state)
    );

    // ==================================================================
    // Fake datapath
    // ==================================================================
    reg        fk_busy;                   // running
    reg [15:0] fk_cnt;                    // edges left to wait
    reg        fk_done;                   // the done pulse
    reg        fk_freed;                  // fake_free seen during this run

    always @(posedge S_AXI_ACLK)
        if (core_reset) begin
            fk_busy  <= 1'b0;
            fk_cnt   <= 16'd0;
            fk_done  <= 1'b0;
            fk_freed <= 1'b0;
        end else begin
            fk_done <= 1'b0;
            if (core_start) begin
                fk_busy  <= 1'b1;
                fk_cnt   <= fake_delay;
                fk_freed <= 1'b0;
            end else if (fk_busy) begin
                if (fake_free) fk_freed <= 1'b1;
                if (fk_cnt != 16'd0)
                    fk_cnt <= fk_cnt - 16'd1;
                else if (!fake_hold) begin
                    fk_busy <= 1'b0;
                    fk_done <= 1'b1;
                end
            end
        end

    assign core_busy = fk_busy;
    assign core_done = fk_done;
    // once said, it holds until done (ivisnav_regs' contract)
    assign core_free = (fk_busy && (fake_free || fk_freed)) || fk_done;

    // the words of the START edge (snap, below)
    localparam integer NIN = 8 * 32;      // bits of {h, w, y}
    reg  [NIN-1:0]    snap;
    wire [NIN-1:0]    inputs = {tb_h, tb_w, tb_y};
    wire [6*32-1:0]   h_s = snap[64 +: 6*32];
    wire [31:0]       w_s = snap[32 +: 32];
    wire [31:0]       y_s = snap[0 +: 32];

    genvar gj, gk;
    generate
        for (gj = 0; gj < 6; gj = gj + 1) begin : g_x
            assign x_flat[gj*32 +: 32] = fk_done ? (h_s[gj*32 +: 32] ^ y_s)
                                                 : (32'hBAD0_0000 + gj);
        end
        for (gk = 0; gk < 21; gk = gk + 1) begin : g_p
            assign p_flat[gk*32 +: 32] = fk_done ? (w_s + gk)
                                                 : (32'hBAD1_0000 + gk);
        end
    endgenerate

    assign flags  = fk_done ? y_s[4:0] : 5'b11111;
    assign passes = fk_done ? (y_s[15:8] ^ 8'h03) : 8'hEE;

    // ==================================================================
    // Observation counters
    // ==================================================================
    reg [31:0] lat_cnt;                   // edges since the edge S that saw the start

    always @(posedge S_AXI_ACLK)
        if (!S_AXI_ARESETN) begin
            start_count <= 16'd0;
            done_count  <= 16'd0;
            lat_cnt     <= 32'd0;
            run_latency <= 32'd0;
        end else begin
            if (core_start)
                start_count <= start_count + 16'd1;
            if (core_done)
                done_count <= done_count + 16'd1;
            if (core_start)
                lat_cnt <= 32'd0;
            else
                lat_cnt <= lat_cnt + 32'd1;
            if (core_done)
                run_latency <= lat_cnt + 32'd1;
        end

    // ==================================================================
    // Checkers
    // ==================================================================
    reg            start_q;               // core_start one cycle ago
    reg  [7:0]     row_q, term_q;         // the read address one cycle ago
    reg  [31:0]    w_q;                   // ... and its W word
    reg            wr_q;                  // an input stored, or a clear, at the last edge
    reg  [7:0]     snap_row, snap_term;   // the address of the snap

    always @(posedge S_AXI_ACLK)
        if (core_start) begin
            snap      <= inputs;
            snap_row  <= tb_row;
            snap_term <= tb_term;
        end

    always @(posedge S_AXI_ACLK) begin
        row_q  <= tb_row;
        term_q <= tb_term;
        w_q    <= tb_w;
        // (the register file's clear, and its bank's store: a write is stored
        // at the edge after the one that performs it; a cross-module
        // reference into the block's internals, which Verilator and Icarus
        // both accept: its ports do not show when the bank changes)
        wr_q   <= u_regs.clr || u_regs.u_inputs.st_we;
    end

    always @(posedge S_AXI_ACLK)
        if (!S_AXI_ARESETN) begin
            tb_errors <= 4'd0;
            start_q   <= 1'b0;
        end else begin
            start_q <= core_start;
            if (fk_busy && !core_free && !core_reset && tb_row == snap_row
                && tb_term == snap_term && inputs != snap)
                tb_errors[0] <= 1'b1;
            if (!wr_q && tb_row == term_q && tb_term == row_q && tb_w != w_q)
                tb_errors[1] <= 1'b1;
            if (core_start && fk_busy)
                tb_errors[2] <= 1'b1;
            if (core_start && start_q)
                tb_errors[3] <= 1'b1;
        end

endmodule

`default_nettype wire
