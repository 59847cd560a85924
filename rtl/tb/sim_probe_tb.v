// sim_probe_tb.v: Verilator test top for the bridge itself.
//
// Purpose: a counter that the bridge tests clock, read and trace, plus the
// two ways a simulation can fail: `$stop` when i_stop is high at a clock
// edge, and `$fatal` when i_fatal is high. The bridge must turn both into
// Rust errors instead of aborting the test process.
`default_nettype none

module sim_probe_tb (
    input  wire        clk,       // clock
    input  wire        rst,       // synchronous reset of the counter
    input  wire        i_stop,    // request $stop at the next edge
    input  wire        i_fatal,   // request $fatal at the next edge
    input  wire [63:0] i_wide,    // 64-bit input, echoed registered
    output reg  [31:0] o_count,   // cycles since reset
    output reg  [63:0] o_wide     // i_wide, one cycle later
);

    always @(posedge clk) begin
        if (rst)
            o_count <= 32'd0;
        else
            o_count <= o_count + 32'd1;
        o_wide <= i_wide;
    end

`ifndef SYNTHESIS
    always @(posedge clk) begin
        if (i_stop)
            $stop;
        if (i_fatal)
            $fatal(1, "sim_probe_tb: fatal requested");
    end
`endif

endmodule

`default_nettype wire
