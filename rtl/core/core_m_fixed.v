// core_m_fixed.v: M = L^-1, the engine's own factor, in block fixed point
// (MC), read from the engine's registers after INV: the second
// factorization's first step (docs/design-log.md, "The second
// factorization in hardware: the plan"; core_model::two_level::m_fixed).
//
// Purpose: INV leaves M's 15 words (strictly lower, row-major, m_10 at
// register REG_M; rows 1 to 4 and m_54 negated: fpe::m_negated) in the
// engine's registers. On i_go (INV's end) this reads them through the
// engine's read port twice, one word a cycle:
//   pass 1  E_max over the 15 words and 1.0 (the unit diagonal), so q_M =
//           floor((172 - E_max) / 8) as P_fx's rule (core_p_collect);
//   pass 2  the 21 words of M^T's upper triangle, row-major (word k =
//           tri(j, i) holds M[i][j], i >= j; the diagonal is 1.0), each
//           with its sign restored, to fp2fix at the x format on the value
//           2^(8 q_M - X_FRAC) times the word: M_fx = round(M 2^(8 q_M)),
//           the diagonal exactly 2^(8 q_M).
// Each result comes out on o_wb with its word index; o_done pulses with
// the last one. o_nonfinite: an entry of M is not finite (E_max = 255),
// the words are not usable.
//
// Timing: pass 1 reads in cycles 1..15 after i_go, pass 2 in 16..36, and
// fp2fix returns each word LATENCY cycles after its read.
`default_nettype none

module core_m_fixed #(
    parameter [5:0]   REG_M  = 6'd24,  // engine register of m_10 (15 words: m_ij at REG_M + i(i-1)/2 + j)
    parameter integer X_FRAC = 35      // fraction bits of the 48-bit M_fx words
) (
    input  wire              i_clk,       // clock
    input  wire              i_reset,     // synchronous, active high
    input  wire              i_go,        // start: INV has ended (M in its registers)
    output wire              o_busy,      // reading (the engine's read port is this module's)
    output wire [5:0]        o_rd_addr,   // the engine's read port: address ...
    input  wire [31:0]       i_rd_data,   // ... and the word (combinational)
    output wire              o_wb,        // a word of M_fx comes out
    output wire [4:0]        o_wb_idx,    // ... its index k in M^T's upper triangle
    output wire [47:0]       o_wb_word,   // ... and its value
    output reg  signed [9:0] o_q_m,       // q_M (from pass 2 on)
    output wire              o_nonfinite, // E_max = 255 (from pass 2 on)
    output wire              o_done       // the last word comes out
);

    // ==================================================================
    // Declarations: the word tables (elaboration only)
    // ==================================================================
    // word k of the upper triangle, row-major, is (j, i), i >= j
    function integer row_of(input integer k);
        integer r, f;
        begin
            row_of = 0;
            f = 0;
            for (r = 0; r < 6; r = r + 1) begin
                if (k >= f && k < f + 6 - r) row_of = r;
                f = f + 6 - r;
            end
        end
    endfunction
    function integer col_of(input integer k);
        integer r;
        begin
            r = row_of(k);
            col_of = r + (k - (r * 6 - (r * (r - 1)) / 2));
        end
    endfunction
    // (elaboration only: left out of line and branch coverage)
    /* verilator coverage_off */
    // pass 2's register of word k (m_ij at base + i(i-1)/2 + j; 0 on the
    // diagonal, which is not read)
    function [6*21-1:0] addr_table(input [5:0] base);
        integer k, i, j;
        /* verilator lint_off UNUSEDSIGNAL */
        integer r;                        // the register number: below 64, bits 5..0 kept
        /* verilator lint_on UNUSEDSIGNAL */
        begin
            addr_table = {6*21{1'b0}};
            for (k = 0; k < 21; k = k + 1) begin
                j = row_of(k);
                i = col_of(k);
                r = {26'd0, base} + (i * (i - 1)) / 2 + j;
                if (i != j) addr_table[6*k +: 6] = r[5:0];
            end
        end
    endfunction
    // the diagonal's words (n = 21), and the words INV keeps negated
    // (fpe::m_negated: rows 1 to 4 of M, and m_54)
    function [20:0] diag_table(input integer n);
        integer k;
        begin
            diag_table = 21'd0;
            for (k = 0; k < n; k = k + 1)
                if (row_of(k) == col_of(k)) diag_table[k] = 1'b1;
        end
    endfunction
    function [20:0] neg_table(input integer n);
        integer k, i, j;
        begin
            neg_table = 21'd0;
            for (k = 0; k < n; k = k + 1) begin
                j = row_of(k);
                i = col_of(k);
                if (i != j && (i < 5 || j == 4)) neg_table[k] = 1'b1;
            end
        end
    endfunction
    /* verilator coverage_on */
    localparam [6*21-1:0] ADDR = addr_table(REG_M);
    localparam [20:0]     DIAG = diag_table(21);
    localparam [20:0]     NEG  = neg_table(21);

    reg        p1, p2;            // pass 1 / pass 2 reading
    reg  [4:0] k;                 // the word read this cycle
    reg  [7:0] emax;

    // ==================================================================
    // The reads: pass 1 walks REG_M .. REG_M + 14, pass 2 the table
    // ==================================================================
    wire [5:0] addr2 = ADDR[6*k +: 6];
    assign o_rd_addr   = p1 ? (REG_M + {1'b0, k}) : addr2;
    assign o_busy      = p1 || p2;
    assign o_nonfinite = (emax == 8'hFF);

    wire [7:0] e_rd = i_rd_data[30:23];
    wire [7:0] e_new = (e_rd > emax) ? e_rd : emax;   // E_max with this read

    // pass 2's operand: 1.0 on the diagonal, else the word with its sign
    // restored, at scale 2^(8 q_M - X_FRAC) (an exponent <= 0 is a zero)
    wire [31:0] w2   = DIAG[k] ? 32'h3F80_0000 : (i_rd_data ^ {NEG[k], 31'd0});
    wire signed [12:0] eadj = $signed({5'd0, w2[30:23]}) + $signed({o_q_m, 3'b000})
                            - $signed(X_FRAC[12:0]);
    wire [31:0] cv_in = ((w2[30:23] == 8'd0) || (eadj <= 13'sd0))
                      ? {w2[31], 31'd0} : {w2[31], eadj[7:0], w2[22:0]};

    always @(posedge i_clk) begin
        if (i_reset) begin
            p1 <= 1'b0;
            p2 <= 1'b0;
        end else if (i_go) begin
            p1   <= 1'b1;
            p2   <= 1'b0;
            k    <= 5'd0;
            emax <= 8'd127;       // the unit diagonal
        end else if (p1) begin
            emax <= e_new;
            if (k == 5'd14) begin
                p1 <= 1'b0;
                p2 <= 1'b1;
                k  <= 5'd0;
            end else begin
                k <= k + 5'd1;
            end
        end else if (p2) begin
            if (k == 5'd20) p2 <= 1'b0;
            k <= k + 5'd1;
        end
        // q_M from E_max, once pass 1 has seen every word (the cycle
        // pass 2 starts reads with it)
        if (p1 && k == 5'd14)
            o_q_m <= $signed(10'd172 - {2'b00, e_new}) >>> 3;
    end

    // ==================================================================
    // The conversion: one fp2fix lane, the word index as its tag
    // ==================================================================
    wire [4:0] tag_out;
    /* verilator lint_off UNUSEDSIGNAL */
    wire [3:0] cv_flags;          // never raised: |M_fx| < 2^46 by the choice of q_M
    /* verilator lint_on UNUSEDSIGNAL */
    fp2fix #(.WIDTH(48), .FRAC(X_FRAC), .TAG_W(5)) u_cvt (.i_clk(i_clk), .i_reset(i_reset),
        .i_valid(p2), .i_a(cv_in), .i_tag(k), .o_valid(o_wb), .o_tag(tag_out),
        .o_fix(o_wb_word), .o_flags(cv_flags));
    assign o_wb_idx = tag_out;
    assign o_done   = o_wb && (tag_out == 5'd20);

endmodule

`default_nettype wire
