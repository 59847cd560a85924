// ivisnav_core_flat.v: test top of the datapath alone, with H, W and y on
// wide ports.
//
// Purpose: ivisnav_core reads its inputs through a read port (row i, term
// k: H's row k, W[i][k], y[k], combinational), which the register file's
// input bank serves in the full core (regs_input_bank). This top serves it
// from three wide input ports instead, so that a harness can load a whole
// register image at once (harness/sim/src/datapath.rs, the Icarus bench):
// the same words the bank returns for the same image, W read from its upper
// triangle (W[min(i, k)][max(i, k)]), 0 for a row or term of N or more.
`default_nettype none

module ivisnav_core_flat #(
    parameter integer N     = 6,   // beacons (rows of H), 6..16
    parameter integer ITERS = 3,   // solve passes always made (1..ITERS_MAX)
    parameter integer ITERS_MAX = 20, // the pass limit (ITERS..255)
    parameter integer X_INT = 12   // integer bits of the x format (sign excluded)
) (
    input  wire               i_clk,      // clock
    input  wire               i_reset,    // synchronous, active high
    input  wire               i_start,    // one-cycle pulse: start a run
    input  wire [N*6*32-1:0]  i_h_flat,   // H[i][j] at [(6*i+j)*32 +: 32]
    input  wire [N*N*32-1:0]  i_w_flat,   // W[i][j] at [(N*i+j)*32 +: 32] (upper triangle read)
    input  wire [N*32-1:0]    i_y_flat,   // y[i] at [i*32 +: 32]
    output wire               o_busy,     // a run is in progress
    output wire               o_done,     // one-cycle pulse: results valid
    output wire               o_inputs_free, // H, W, y read for this run: from P2's end to o_done
    output wire [6*32-1:0]    o_x_flat,   // x[j] (binary32) at [j*32 +: 32]
    output wire [21*32-1:0]   o_p_flat,   // P upper triangle, row-major
    output wire [4:0]         o_flags,    // {CERT, ILL_COND, OVERFLOW, SINGULAR, UNCERT}
    output wire [7:0]         o_passes,   // solve passes applied
    output wire [3:0]         o_state     // sequencer state (debug, coverage)
);

    // ==================================================================
    // Declarations: word views of the wide ports
    // ==================================================================
    wire [31:0] h_w [0:N*6-1];
    wire [31:0] w_w [0:N*N-1];
    wire [31:0] y_w [0:N-1];
    wire [N*N-1:0] w_upper_nz;
    genvar gi;
    generate
        for (gi = 0; gi < N * 6; gi = gi + 1) begin : g_hw
            assign h_w[gi] = i_h_flat[gi*32 +: 32];
        end
        for (gi = 0; gi < N * N; gi = gi + 1) begin : g_ww
            assign w_w[gi] = i_w_flat[gi*32 +: 32];
            assign w_upper_nz[gi] = ((gi % N) > (gi / N)) && (|i_w_flat[gi*32 +: 32]);
        end
        for (gi = 0; gi < N; gi = gi + 1) begin : g_yw
            assign y_w[gi] = i_y_flat[gi*32 +: 32];
        end
    endgenerate

    // ==================================================================
    // The read port
    // ==================================================================
    wire [7:0]      in_row, in_term;
    wire [6*32-1:0] in_h;
    wire [31:0]     in_w, in_y;
    wire            k_in = {24'd0, in_term} < N;
    wire            i_in = {24'd0, in_row} < N;
    wire [7:0]      lo   = (in_row < in_term) ? in_row : in_term;
    wire [7:0]      hi   = (in_row < in_term) ? in_term : in_row;
    wire [15:0]     w_ix = lo * N[7:0] + {8'd0, hi};     // < N * N when both are below N
    localparam integer HB = $clog2(N * 6);
    localparam integer WB = $clog2(N * N);
    localparam integer YB = $clog2(N);
    generate
        for (gi = 0; gi < 6; gi = gi + 1) begin : g_h
            // (< 6 N when in_term < N: the bits above HB are then zero)
            /* verilator lint_off UNUSEDSIGNAL */
            wire [15:0] ix = in_term * 8'd6 + gi[15:0];
            /* verilator lint_on UNUSEDSIGNAL */
            assign in_h[gi*32 +: 32] = k_in ? h_w[ix[HB-1:0]] : 32'd0;
        end
    endgenerate
    assign in_w = (i_in && k_in) ? w_w[w_ix[WB-1:0]] : 32'd0;
    assign in_y = k_in ? y_w[in_term[YB-1:0]] : 32'd0;

    // (the index bits above the arrays' are zero whenever they are read)
    // Verilator lint_off UNUSEDSIGNAL
    wire unused = &{1'b0, w_ix};
    // Verilator lint_on UNUSEDSIGNAL

    // ==================================================================
    // The datapath
    // ==================================================================
    ivisnav_core #(.N(N), .ITERS(ITERS), .ITERS_MAX(ITERS_MAX), .X_INT(X_INT)) u_core (
        .i_clk(i_clk), .i_reset(i_reset), .i_start(i_start),
        .o_in_row(in_row), .o_in_term(in_term), .i_in_h(in_h), .i_in_w(in_w), .i_in_y(in_y),
        .i_in_w_diag(~|w_upper_nz),
        .o_busy(o_busy), .o_done(o_done), .o_inputs_free(o_inputs_free),
        .o_x_flat(o_x_flat), .o_p_flat(o_p_flat), .o_flags(o_flags), .o_passes(o_passes),
        .o_state(o_state));

endmodule

`default_nettype wire
