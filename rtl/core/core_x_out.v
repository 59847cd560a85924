// core_x_out.v: x to binary32, the core's x outputs.
//
// Purpose: converts the six channels of x (the x format, X_FRAC fraction
// bits) on one fix2fp and writes o_x_flat as the results come back (+0.0
// while i_zero: a run with no answer, SINGULAR or a breakdown). Two sources: the speculative conversions
// of x_new of every pass that may end the run (from pass ITERS - 1 on;
// i_spec_start: channels 0..5 on six consecutive cycles, as DXS writes
// dx; a later pass's overwrite an earlier's), and the six conversions of x that OUT issues
// (i_issue, channel i_idx) after a refused step or with no answer; OUT's come
// later and overwrite the speculative ones. o_last marks the result of
// channel 5.
`default_nettype none

module core_x_out #(
    parameter integer X_FRAC = 35   // fraction bits of the 48-bit x words
) (
    input  wire             i_clk,         // clock
    input  wire             i_reset,       // synchronous, active high
    input  wire             i_spec_start,  // start the speculative conversions of x_new
    input  wire [6*48-1:0]  i_x_new_flat,  // x_new_j at [j*48 +: 48]
    input  wire             i_issue,       // convert x_j, j = i_idx, this cycle
    input  wire [2:0]       i_idx,         // j
    input  wire [6*48-1:0]  i_x_flat,      // x_j at [j*48 +: 48]
    input  wire             i_zero,        // write +0.0 instead (no answer: SINGULAR or a breakdown)
    output reg  [6*32-1:0]  o_x_flat,      // x_j (binary32) at [j*32 +: 32]
    output wire             o_last         // channel 5's result is written this cycle
);

    // ==================================================================
    // Declarations: the channel j travels with each conversion as its tag
    // ==================================================================
    reg         spec_run;        // speculative conversions being issued
    reg  [2:0]  spec_l;          // the next one
    wire [2:0]  spec_idx = i_spec_start ? 3'd0 : spec_l;
    reg         cv_v;
    reg  [47:0] cv_in;
    reg  [2:0]  cv_tag;
    wire        cv_ov;
    wire [2:0]  cv_otag;
    wire [31:0] cv_out;
    /* verilator lint_off PINCONNECTEMPTY */
    fix2fp #(.WIDTH(48), .FRAC(X_FRAC), .TAG_W(3)) u_cvt (.i_clk(i_clk), .i_reset(i_reset),
        .i_valid(cv_v), .i_fix(cv_in), .i_tag(cv_tag), .o_valid(cv_ov), .o_tag(cv_otag),
        .o_result(cv_out), .o_flags());
    /* verilator lint_on PINCONNECTEMPTY */
    assign o_last = cv_ov && (cv_otag == 3'd5);
    // word views (a word multiplexer per read, not a shifter over the bus)
    wire [47:0] x_new_w [0:5];
    wire [47:0] x_w     [0:5];
    genvar gj;
    generate
        for (gj = 0; gj < 6; gj = gj + 1) begin : g_w
            assign x_new_w[gj] = i_x_new_flat[gj*48 +: 48];
            assign x_w[gj]     = i_x_flat[gj*48 +: 48];
        end
    endgenerate

    // ==================================================================
    // Register logic
    // ==================================================================
    always @(posedge i_clk) begin
        if (i_reset) begin
            cv_v     <= 1'b0;
            spec_run <= 1'b0;
            o_x_flat <= {6*32{1'b0}};
        end else begin
            cv_v <= 1'b0;
            if (i_spec_start || spec_run) begin
                cv_v     <= 1'b1;
                cv_in    <= x_new_w[spec_idx];
                cv_tag   <= spec_idx;
                spec_l   <= spec_idx + 3'd1;
                spec_run <= (spec_idx != 3'd5);
            end
            if (i_issue) begin
                cv_v   <= 1'b1;
                cv_in  <= x_w[i_idx];
                cv_tag <= i_idx;
            end
            if (cv_ov)
                o_x_flat[cv_otag*32 +: 32] <= i_zero ? 32'd0 : cv_out;
        end
    end

endmodule

`default_nettype wire
