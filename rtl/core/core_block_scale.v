// core_block_scale.v: the residual as block fixed point (the core's BLK).
//
// Purpose: for the six residuals r_j (RW-bit two's complement), the block
// exponent q_r = max(0, ceil((L - 46) / 8)), L the bit length of the
// largest r_j (of ~r_j when negative), and r_blk_j = round_half_up(r_j,
// 8 q) at a given q (docs/numerics.md, step 6). Combinational: the caller
// registers q_r and reads r_blk at its registered q.
`default_nettype none

module core_block_scale #(
    parameter integer RW = 100      // residual width (two's complement)
) (
    input  wire [6*RW-1:0] i_r_flat,    // r_j at [j*RW +: RW]
    input  wire [2:0]      i_q,         // the block exponent r_blk is rounded at
    output wire [2:0]      o_q_next,    // the block exponent of i_r_flat
    output wire [6*48-1:0] o_blk_flat   // r_blk_j at [j*48 +: 48]
);

    // ==================================================================
    // q_r: OR of the sign-normalized residuals, then a leading-zero count
    // ==================================================================
    wire [RW-1:0] r [0:5];
    reg  [RW-1:0] orv;
    wire [6:0]    lz;
    integer j;
    genvar gj;
    generate
        for (gj = 0; gj < 6; gj = gj + 1) begin : g_r
            assign r[gj] = i_r_flat[gj*RW +: RW];
        end
    endgenerate
    always @(*) begin
        orv = {RW{1'b0}};
        for (j = 0; j < 6; j = j + 1)
            orv = orv | (r[j] ^ {RW{r[j][RW-1]}});
    end
    lzc #(.WIDTH(RW)) u_lzc (.i_data(orv), .o_count(lz));
    // q_r as a table of the leading-zero count, built at elaboration: with
    // L = RW - lz, q = 0 when L <= 46, else ceil((L - 46) / 8). A function
    // of 7 bits is two LUT levels; the subtractions it replaces were carry
    // chains after the count, on the run's longest path into q_r
    function [3*128-1:0] q_table(input integer rw);
        integer z, l;
        /* verilator lint_off UNUSEDSIGNAL */
        integer q;                        // 0..7 for L <= 102, which every sum the core blocks is: bits 2..0 kept
        /* verilator lint_on UNUSEDSIGNAL */
        begin
            q_table = {(3*128){1'b0}};
            for (z = 0; z < 128; z = z + 1) begin
                l = rw - z;
                q = (l <= 46) ? 0 : (l - 46 + 7) / 8;
                q_table[3*z +: 3] = q[2:0];
            end
        end
    endfunction
    localparam [3*128-1:0] QTAB = q_table(RW);
    assign o_q_next = QTAB[3*lz +: 3];

    // ==================================================================
    // r_blk = round_half_up(v, 8 q): (v >>> (8 q - 1) + 1) >>> 1, q >= 1
    // ==================================================================
    // (only bits 48..1 of the rounded sum are kept: |r_blk| <= 2^46)
    // (the arithmetic shift is a statement of its own: inside a sum with
    // an unsigned operand, >>> would shift in zeros)
    function [47:0] blk_round(input [RW-1:0] v, input [2:0] q);
        /* verilator lint_off UNUSEDSIGNAL */
        reg signed [RW:0] sv;
        reg        [RW:0] bt;
        /* verilator lint_on UNUSEDSIGNAL */
        begin
            if (q == 3'd0) begin
                blk_round = v[47:0];
            end else begin
                sv = $signed({v[RW-1], v}) >>> (8 * q - 1);
                bt = sv + {{RW{1'b0}}, 1'b1};
                blk_round = bt[48:1];
            end
        end
    endfunction
    generate
        for (gj = 0; gj < 6; gj = gj + 1) begin : g_blk
            assign o_blk_flat[gj*48 +: 48] = blk_round(r[gj], i_q);
        end
    endgenerate

endmodule

`default_nettype wire
