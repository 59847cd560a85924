// core_a_loader.v: A's conversions to binary32 and their loads into the
// engine, overlapped with P2 and INV (the core's A loads).
//
// Purpose: A[i][j], j <= i, is converted QA_OFF + PERIOD i + j cycles
// after P2 captured A's row 0 (i_row0), and so written into the engine's
// register REG_A + tri_k(i, j) on edge PERIOD i + j of INV, which starts with
// the first write (o_e_start): the cadence the INV program was scheduled
// for (harness/model/src/engine/fpe/, `load_edge`). P2 captures a row every N
// cycles; QA_OFF = 5 (N - 6) makes every row's first conversion come
// after its capture (5 (N - 6) >= (N - 6) i for i <= 5).
`default_nettype none

module core_a_loader #(
    parameter integer N      = 6,      // rows of H (P2 takes N cycles a row)
    parameter integer NC     = 7,      // words per row of [A | b] (o_word_idx = NC i + j)
    parameter integer A_FRAC = 41,     // fraction bits of A's words
    parameter [5:0]   REG_A  = 6'd39,  // engine register of A's first entry (FPE_REG_A)
    parameter [8:0]   PROG   = 9'd0,   // the INV program's start address
    parameter [7:0]   PERIOD = 8'd6    // load cadence, fpe::LOAD_ROW_PERIOD
) (
    input  wire        i_clk,        // clock
    input  wire        i_reset,      // synchronous, active high
    input  wire        i_start,      // a run starts: the walk restarts at A[0][0]
    input  wire        i_row0,       // P2 captures A's row 0 this cycle
    output wire [5:0]  o_word_idx,   // the word of [A | b] to convert next
    input  wire [47:0] i_word,       // that word
    output reg         o_e_start,    // start the engine (the first write)
    output reg  [8:0]  o_e_prog,     // at this program address
    output reg         o_e_wr,       // engine write
    output reg  [5:0]  o_e_wa,       // its register
    output reg  [31:0] o_e_wd,       // its value (binary32)
    output reg         o_walk_done,  // one-cycle pulse: the last word (A[5][5]) was read the cycle before
    // simulation check only: P2's state and the rows it has captured
    input  wire        i_in_p2,      // the sequencer is in P2
    input  wire [7:0]  i_rows        // rows of [A | b] captured so far
);

    // ==================================================================
    // Declarations: (i, j) walks the lower triangle; t counts the cycles
    // since row 0's capture; cnt the words written into the engine
    // ==================================================================
    localparam integer QA_OFF_I = 5 * (N - 6);
    localparam [7:0]   QA_OFF   = QA_OFF_I[7:0];
    reg  [2:0] qi, qj;
    reg        run, armed;
    reg  [7:0] t;
    reg  [4:0] cnt;
    wire [5:0] qi6 = {3'd0, qi};
    wire [5:0] qj6 = {3'd0, qj};
    wire [5:0] tri_k = qj6 * 6'd6 - ((qj6 * (qj6 - 6'd1)) >> 1) + (qi6 - qj6); // < 21
    wire [7:0] rel = PERIOD * {5'd0, qi} + {5'd0, qj};                       // 6 i + j
    wire       go  = run && armed && (t == QA_OFF + rel);
    localparam [5:0] NC6 = NC[5:0];
    assign o_word_idx = qi6 * NC6 + qj6;

    // ==================================================================
    // Conversion (the engine register travels as the tag)
    // ==================================================================
    reg         cv_v;
    reg  [47:0] cv_in;
    reg  [5:0]  cv_tag;
    wire        cv_ov;
    wire [5:0]  cv_otag;
    wire [31:0] cv_out;
    /* verilator lint_off PINCONNECTEMPTY */
    fix2fp #(.WIDTH(48), .FRAC(A_FRAC), .TAG_W(6)) u_cvt (.i_clk(i_clk), .i_reset(i_reset),
        .i_valid(cv_v), .i_fix(cv_in), .i_tag(cv_tag), .o_valid(cv_ov), .o_tag(cv_otag),
        .o_result(cv_out), .o_flags());
    /* verilator lint_on PINCONNECTEMPTY */

    // ==================================================================
    // The walk and the engine writes
    // ==================================================================
    always @(posedge i_clk) begin
        if (i_reset) begin
            run       <= 1'b0;
            armed     <= 1'b0;
            cv_v      <= 1'b0;
            o_e_start <= 1'b0;
            o_e_wr    <= 1'b0;
            o_walk_done <= 1'b0;
        end else begin
            cv_v      <= 1'b0;
            o_e_start <= 1'b0;
            o_e_wr    <= 1'b0;
            o_walk_done <= go && (qi == 3'd5) && (qj == 3'd5);
            if (i_row0) begin
                armed <= 1'b1;
                t     <= 8'd0;
            end else if (armed) begin
                t     <= t + 8'd1;
            end
            if (go) begin
                cv_v   <= 1'b1;
                cv_in  <= i_word;
                cv_tag <= REG_A + tri_k;
                if (qj == qi) begin
                    qj <= 3'd0;
                    qi <= qi + 3'd1;
                    if (qi == 3'd5) begin
                        run   <= 1'b0;
                        armed <= 1'b0;
                    end
                end else begin
                    qj <= qj + 3'd1;
                end
            end
            if (cv_ov) begin
                o_e_wr <= 1'b1;
                o_e_wa <= cv_otag;
                o_e_wd <= cv_out;
                cnt    <= cnt + 5'd1;
                if (cnt == 5'd0) begin
                    o_e_start <= 1'b1;
                    o_e_prog  <= PROG;
                end
            end
            if (i_start) begin
                qi    <= 3'd0;
                qj    <= 3'd0;
                cnt   <= 5'd0;
                run   <= 1'b1;
                armed <= 1'b0;
            end
        end
    end

`ifndef SYNTHESIS
    // ==================================================================
    // Simulation check: a row of A is converted only after P2 captured it
    // (holds by construction of go)
    // ==================================================================
    always @(posedge i_clk) begin
        if (!i_reset && go && i_in_p2 && {5'd0, qi} >= i_rows) begin
            $display("core_a_loader: row %0d of A converted before P2 captured it", qi);
            $stop;
        end
    end
`endif

endmodule

`default_nettype wire
