// fpe_mc_tb.v: Verilator test top for core_m_fixed (MC) on the engine.
//
// Purpose: the engine (fpe, running the ROM's INV) and core_m_fixed reading
// its M = L^-1 after INV through the engine's read port, as the core will,
// so that harness/sim/tests/fpe.rs can check M_fx and q_M against
// core_model::two_level::m_fixed bit for bit. The engine's ports are
// passed through (its read port is core_m_fixed's while o_mc_busy); M_fx
// is gathered word by word from core_m_fixed's results.
`default_nettype none

module fpe_mc_tb (
    input  wire              i_clk,         // clock
    input  wire              i_reset,       // synchronous, active high
    input  wire              i_start,       // the engine: start the program at i_prog
    input  wire [8:0]        i_prog,
    output wire              o_busy,
    output wire              o_done,
    output wire              o_singular,
    output wire              o_nonpos,
    input  wire              i_wr_en,       // the engine's external register write
    input  wire [5:0]        i_wr_addr,
    input  wire [31:0]       i_wr_data,
    input  wire [5:0]        i_rd_addr,     // the engine's read port (while MC is idle)
    output wire [31:0]       o_rd_data,
    input  wire              i_mc_go,       // MC: read M now (after INV)
    output wire              o_mc_busy,
    output reg               o_mc_done,     // the last word is in o_mfx_flat (sticky until i_mc_go)
    output reg  [21*48-1:0]  o_mfx_flat,    // M_fx, M^T's upper triangle row-major, word k at [k*48 +: 48]
    output wire signed [9:0] o_q_m,
    output wire              o_m_nonfinite
);

    // ==================================================================
    // The engine, its read port shared with MC
    // ==================================================================
    `include "fpe_layout.vh"
    wire [5:0]  mc_addr;
    /* verilator lint_off PINCONNECTEMPTY */
    fpe u_fpe (.i_clk(i_clk), .i_reset(i_reset), .i_start(i_start), .i_prog(i_prog),
        .o_busy(o_busy), .o_done(o_done), .o_singular(o_singular), .o_nonpos(o_nonpos),
        .i_wr_en(i_wr_en), .i_wr_addr(i_wr_addr), .i_wr_data(i_wr_data),
        .i_rd_addr(o_mc_busy ? mc_addr : i_rd_addr), .o_rd_data(o_rd_data),
        .o_wm_en(), .o_wm_addr(), .o_wm_data(), .o_wn_en(), .o_wn_addr(), .o_wn_data(),
        .o_wo_en(), .o_wo_addr(), .o_wo_data());
    /* verilator lint_on PINCONNECTEMPTY */

    // ==================================================================
    // MC, and M_fx gathered from its results
    // ==================================================================
    wire        wb, done;
    wire [4:0]  wb_idx;
    wire [47:0] wb_word;
    core_m_fixed #(.REG_M(FPE_REG_M), .X_FRAC(35)) u_mc (.i_clk(i_clk), .i_reset(i_reset),
        .i_go(i_mc_go), .o_busy(o_mc_busy), .o_rd_addr(mc_addr), .i_rd_data(o_rd_data),
        .o_wb(wb), .o_wb_idx(wb_idx), .o_wb_word(wb_word), .o_q_m(o_q_m),
        .o_nonfinite(o_m_nonfinite), .o_done(done));

    integer k;
    always @(posedge i_clk) begin
        if (i_reset || i_mc_go)
            o_mc_done <= 1'b0;
        else if (done)
            o_mc_done <= 1'b1;
        if (wb)
            for (k = 0; k < 21; k = k + 1)
                if (wb_idx == k[4:0]) o_mfx_flat[k*48 +: 48] <= wb_word;
    end

endmodule

`default_nettype wire
