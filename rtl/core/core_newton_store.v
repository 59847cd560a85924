// core_newton_store.v: the Newton step's P' = 2 P~ - P~ A P~, written as
// DXS forms it, held until the step is done, then read out three words a
// step for PC's write port.
//
// Purpose: column c of the step is a pass with b = 0 whose residual's
// vector is v = P~'s column c (read from P_fx), so that its DXS gives dx_j
// = -(P~ A v)_j in P_fx's units; this module forms w_j = 2 v_j + dx_j as
// each dx_j is written and stores it, for the rows j >= c, as word
// tri(c, j) of the upper triangle (P_fx's order). v_j = P_fx[j][c] is
// that same word tri(c, j) of P_fx, which the step does not change (NCP
// writes P' over P_fx only after the sixth column). It is read a cycle
// ahead, at i_v_tag (the j that DXS writes in the next cycle), and
// registered, so that the word multiplexer does not lie in front of w's
// adder and the range test. The step is usable unless a dx
// saturated (i_dx_sat) or some stored |w_j| reached beyond 2^(u + 1),
// u = E_max - 126 + 8 q_P (max|P_fx| < 2^u; the certificate's margin then
// holds for P' at u + 1): w outside [-2^(u + 1), 2^(u + 1)). The verdict
// is kept in the sequencer's register (null_bad, its rank-test flag,
// unused until the certificate's verdict); this module only forms each
// cycle's part of it (o_bad).
// (harness/model/src/model/core_model/newton.rs, `newton_inverse`.)
//
// Storage: 21 words of 48 bits in distributed RAM (one write port, three
// read ports: step m reads words 3m, 3m + 1, 3m + 2), no reset: every word
// is written by the six columns before it is read.
`default_nettype none

module core_newton_store (
    input  wire              i_clk,        // clock
    input  wire              i_test,       // a Newton column's b = 0 pass (its DXS writes)
    input  wire [2:0]        i_col,        // the column c
    input  wire              i_dx_valid,   // DXS writes dx_j this cycle
    input  wire [2:0]        i_dx_tag,     // j
    input  wire [47:0]       i_dx,         // dx_j
    input  wire              i_dx_sat,     // ... saturated
    input  wire [21*48-1:0]  i_pfx_flat,   // P_fx, upper triangle row-major (v_j: word tri(c, j))
    input  wire [2:0]        i_v_tag,      // the j of the dx written in the next cycle (v_j's read)
    input  wire [2:0]        i_e_max_lo,   // E_max's low 3 bits: u = 46 - ((4 - E_max) mod 8)
    output wire              o_bad,        // this cycle's dx makes the step unusable
    input  wire [2:0]        i_step,       // the read step m (0..6)
    output wire [3*48-1:0]   o_step_flat   // words 3m + l at [l*48 +: 48]
);

    // ==================================================================
    // Declarations
    // ==================================================================
    reg  [47:0] mem [0:31];                // words 0..20 used
    genvar gi;
    wire [47:0] pfx_w [0:31];              // P_fx's words (0 beyond 20)
    generate
        for (gi = 0; gi < 32; gi = gi + 1) begin : g_pw
            if (gi < 21) begin : g_w
                assign pfx_w[gi] = i_pfx_flat[gi*48 +: 48];
            end else begin : g_z
                assign pfx_w[gi] = 48'd0;
            end
        end
    endgenerate
    wire        keep = (i_dx_tag >= i_col);  // rows j >= c: word tri(c, j)

    // ==================================================================
    // The word's address: tri(c, j) = 6 c - c (c - 1) / 2 + (j - c)
    // ==================================================================
    // (a continuous assignment: an always block would not run at time 0
    // under Icarus while i_col keeps its first value)
    wire [4:0] row_base = (i_col == 3'd0) ? 5'd0  : (i_col == 3'd1) ? 5'd6  :
                          (i_col == 3'd2) ? 5'd11 : (i_col == 3'd3) ? 5'd15 :
                          (i_col == 3'd4) ? 5'd18 : 5'd20;   // tri(c, c)
    wire [4:0] addr   = row_base + {2'b00, i_dx_tag} - {2'b00, i_col};
    wire [4:0] v_addr = row_base + {2'b00, i_v_tag} - {2'b00, i_col};
    // v_j = P_fx[j][c] (rows j >= c; the others are neither stored nor
    // tested), read at v_addr a cycle ahead; w = 2 v + dx, 50 bits (no
    // wrap: |2 v| < 2^48, |dx| < 2^47)
    reg  [47:0] v_j;
    always @(posedge i_clk)
        v_j <= pfx_w[v_addr];
    wire [49:0] w = {v_j[47], v_j, 1'b0} + {{2{i_dx[47]}}, i_dx};

    // ==================================================================
    // The range test: w in [-2^(u + 1), 2^(u + 1)), u + 1 = 47 - rem, rem
    // = (4 - E_max) mod 8: bits 49 .. u + 1 all equal
    // ==================================================================
    wire [2:0] rem = 3'd4 - i_e_max_lo;
    wire [7:0] fits;                       // fits[k]: bits 49 .. 47 - k equal
    generate
        for (gi = 0; gi < 8; gi = gi + 1) begin : g_fit
            assign fits[gi] = (&w[49:47-gi]) || !(|w[49:47-gi]);
        end
    endgenerate
    wire       in_range = fits[rem];
    assign o_bad = i_test && i_dx_valid && (i_dx_sat || (keep && !in_range));

    // ==================================================================
    // Register logic: the write port, and the three read ports
    // ==================================================================
    always @(posedge i_clk)
        if (i_test && i_dx_valid && keep)
            mem[addr] <= w[47:0];

    wire [4:0] base = {i_step, 1'b0} + {2'b00, i_step};   // 3 m
    assign o_step_flat = {mem[base + 5'd2], mem[base + 5'd1], mem[base]};

endmodule

`default_nettype wire
