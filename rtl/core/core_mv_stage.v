// core_mv_stage.v: the refinement passes' two matrix-vector products on
// the shared MAC array, with their operands.
//
// Purpose: RES: r = (b << X_FRAC) - A x_new, with A and b from [A | b]'s
// words and x_new from the iterate (pass 0, x = 0: i_load gives r = b <<
// X_FRAC in one cycle). MV (i_corr): acc = P_fx r_blk, with P_fx kept in G's
// first 21 words (P is symmetric: entry (j, l) is word tri(min, max) of
// the upper triangle), r_blk the residual in block fixed point and base 0,
// the sign flipped. CERT (i_cert): column c = i_cert_col of 2^S I - A P_fx,
// with P_fx's column c as the vector (word tri(min(l, c), max(l, c)) for
// term l) and A's words on the lanes, as RES has them, and the base 2^S on
// lane c (S from the one-hots i_cert_s_hi, i_cert_s_lo). The rank proof's
// passes after a failed certificate (i_null): RES with b = 0, and its seed
// pass's load (i_seed) r = e_c (1 on lane i_seed_col). The Newton step's
// passes (i_newt): RES with b = 0 and P_fx's column i_newt_col as the
// vector (P~'s column c, word tri(min(l, c), max(l, c)) for term l). All run on
// matvec_mac, whose sums stay on o_r_flat until the next product replaces
// them.
//
// Timing: the subtract's base and sign (base_sub, corr_q) come from
// controls registered a cycle before the sums' edge (i_corr, CERT, the b
// gate), so that the sequencer's state decode does not lie in front of the
// 104-bit subtract. That is exact because every product's sums arrive at
// least one cycle after its state was entered and before it is left: MV's
// and CERT's products run inside their states (10 cycles each), and RES's
// product, started in DXS (or, the Newton step's column 0, in RES), ends
// in RES, with i_corr and i_cert low in DXS, UPD and RES alike (i_null is a register of the sequencer's,
// constant over a pass). A load (i_load, RES of pass 0) takes its value,
// base_load, from the controls of its own cycle.
`default_nettype none

module core_mv_stage #(
    parameter integer NC     = 7,    // array columns (words per row of [A | b])
    parameter integer RW     = 104,  // width of the sums
    parameter integer WA     = 52,   // width of A's and b's words (P_fx's 48 are sign-extended)
    parameter integer X_FRAC = 35    // fraction bits of x (b's shift)
) (
    input  wire               i_clk,         // clock
    input  wire               i_reset,       // synchronous, active high
    input  wire               i_corr,        // MV (P_fx r_blk) rather than RES
    input  wire               i_cert,        // CERT (2^S e_c - A P_fx's column c) rather than RES
    input  wire [2:0]         i_cert_col,    // CERT's column c
    input  wire [(RW+7)/8-1:0] i_cert_s_hi,  // CERT's S (< RW - 1): one-hot of S >> 3 ...
    input  wire [7:0]         i_cert_s_lo,   // ... and of S & 7
    input  wire               i_start,       // start the product's terms
    input  wire               i_load,        // RES of pass 0: r = b << X_FRAC now
    input  wire               i_null,        // the rank proof's passes: b = 0 (RES: r = -A x_new)
    input  wire               i_seed,        // ... its seed pass's load: r = e_c instead
    input  wire [2:0]         i_seed_col,    // ... c
    input  wire               i_newt,        // the Newton step: RES's vector is P_fx's column ...
    input  wire [2:0]         i_newt_col,    // ... c (with i_null: b = 0)
    input  wire [21*48-1:0]   i_pfx_flat,    // P_fx, upper triangle row-major
    input  wire [6*NC*WA-1:0] i_ab_flat,     // [A | b][j][l] at word NC j + l
    input  wire [6*48-1:0]    i_r_blk_flat,  // r_blk_j at [j*48 +: 48]
    input  wire [6*48-1:0]    i_x_new_flat,  // x_new_j at [j*48 +: 48]
    output wire               o_arr_valid,   // the stage's term for the array
    output wire               o_arr_first,
    output wire               o_arr_last,
    output wire [47:0]        o_arr_a,
    output wire [NC*WA-1:0]   o_arr_b,
    input  wire               i_arr_valid,   // the array's sums
    input  wire [NC*RW-1:0]   i_arr_acc,
    output wire               o_busy,        // a product is in progress
    output wire               o_done,        // its sums are on o_r_flat
    output wire [6*RW-1:0]    o_r_flat       // r_j (RES) or acc_j (MV) at [j*RW +: RW]
);

    // ==================================================================
    // Parameter check (elaboration stops at a missing module): b << X_FRAC
    // has a sign bit above it in RW bits
    // ==================================================================
    generate
        if (X_FRAC < 1 || WA < 48 || RW < WA + X_FRAC + 1) begin : g_bad_width
            core_mv_stage_needs_RW_gt_48_plus_X_FRAC u_bad ();
        end
    endgenerate

    // ==================================================================
    // Operands
    // ==================================================================
    wire [6*6*WA-1:0] m_flat;     // M[j][l]: A (RES, CERT) or P_fx (MV)
    wire [6*48-1:0]   v_flat;     // v_l: x_new (RES), P_fx's column (CERT, the Newton step's RES) or r_blk (MV)
    wire [6*RW-1:0]   base_sub;   // the subtract's: b_j << X_FRAC (RES), 0 (MV, the rank proof's RES), 2^S on lane c (CERT)
    wire [6*RW-1:0]   base_load;  // a load's: b_j << X_FRAC (pass 0), e_c (the rank proof's seed)
    reg               corr_q;     // i_corr, i_cert and the b gate a cycle before
    reg               cert_q;
    reg               gate_q;

    always @(posedge i_clk) begin
        corr_q  <= i_corr;
        cert_q  <= i_cert;
        gate_q  <= i_corr || i_cert || i_null;
    end
    // CERT's and the Newton step's vector: P_fx's column c (a word
    // multiplexer per term)
    wire [2:0]        pc_sel = i_cert ? i_cert_col : i_newt_col;
    wire [6*48-1:0]   p_col [0:7];
    // 2^S from the one-hots of its byte and bit (one AND a bit: S's
    // decode is registered in core_cert_check)
    wire [RW-1:0]     one_s;
    genvar sr, sc;
    generate
        for (sr = 0; sr < RW; sr = sr + 1) begin : g_one
            assign one_s[sr] = i_cert_s_hi[sr / 8] && i_cert_s_lo[sr % 8];
        end
        for (sc = 0; sc < 8; sc = sc + 1) begin : g_pcol
            if (sc < 6) begin : g_v
                for (sr = 0; sr < 6; sr = sr + 1) begin : g_w
                    localparam integer TC = (sr <= sc) ? (sr * 6 - (sr * (sr - 1)) / 2 + (sc - sr))
                                                       : (sc * 6 - (sc * (sc - 1)) / 2 + (sr - sc));
                    assign p_col[sc][sr*48 +: 48] = i_pfx_flat[TC*48 +: 48];
                end
            end else begin : g_z
                assign p_col[sc] = {6*48{1'b0}};
            end
        end
        for (sr = 0; sr < 6; sr = sr + 1) begin : g_row
            wire [WA-1:0] b_j = i_ab_flat[(sr*NC + 6)*WA +: WA];
            for (sc = 0; sc < 6; sc = sc + 1) begin : g_m
                localparam integer TI = (sr <= sc) ? (sr * 6 - (sr * (sr - 1)) / 2 + (sc - sr))
                                                   : (sc * 6 - (sc * (sc - 1)) / 2 + (sr - sc));
                wire [47:0] p_w = i_pfx_flat[TI*48 +: 48];
                assign m_flat[(6*sr+sc)*WA +: WA] = i_corr ? {{(WA-48){p_w[47]}}, p_w}
                                                           : i_ab_flat[(sr*NC + sc)*WA +: WA];
            end
            assign v_flat[sr*48 +: 48]    = i_corr ? i_r_blk_flat[sr*48 +: 48]
                                          : (i_cert || i_newt) ? p_col[pc_sel][sr*48 +: 48]
                                                   : i_x_new_flat[sr*48 +: 48];
            // (b_j's words placed by a concatenation: a simulator copies
            // two words instead of shifting four)
            localparam [2:0] LANE = sr;
            wire [WA-1:0] b_q = gate_q ? {WA{1'b0}} : b_j;
            assign base_sub[sr*RW +: RW] = (cert_q && i_cert_col == LANE) ? one_s
                : {{(RW-WA-X_FRAC){b_q[WA-1]}}, b_q, {X_FRAC{1'b0}}};
            // (the seed's 1 on lane c is bit 0, where b << X_FRAC has a
            // zero: one OR, not a word multiplexer; b is 0 then)
            wire [WA-1:0] b_l = i_null ? {WA{1'b0}} : b_j;
            wire        seed_1 = i_seed && (i_seed_col == LANE);
            assign base_load[sr*RW +: RW] = {{(RW-WA-X_FRAC){b_l[WA-1]}}, b_l, {X_FRAC-1{1'b0}}, seed_1};
        end
    endgenerate

    // ==================================================================
    // The products
    // ==================================================================
    matvec_mac #(.ROWS(6), .TERMS(6), .LANES(NC), .MW(WA), .VW(48), .ACCW(RW)) u_matvec (
        .i_clk(i_clk), .i_reset(i_reset), .i_start(i_start), .i_load(i_load), .i_neg(corr_q),
        .i_m_flat(m_flat), .i_v_flat(v_flat), .i_base_flat(base_sub), .i_load_flat(base_load),
        .o_arr_valid(o_arr_valid), .o_arr_first(o_arr_first), .o_arr_last(o_arr_last),
        .o_arr_a(o_arr_a), .o_arr_b(o_arr_b), .i_arr_valid(i_arr_valid), .i_arr_acc(i_arr_acc),
        .o_busy(o_busy), .o_done(o_done), .o_r_flat(o_r_flat));

endmodule

`default_nettype wire
