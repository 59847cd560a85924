// core_x_update.v: the iterate x, its correction dx, and the step guard
// of the refinement passes.
//
// Purpose: holds x and dx (48-bit, the x format). x_new = x + dx saturates
// to the format's bounds (o_x_new_sat per channel); it takes dx_j straight
// from DXS in the cycle dx_j is written, so the next pass's residual can
// read x_new while DXS still runs. While DXS writes dx, the largest |dx|
// and |x| are tracked; a step is refused (o_refused) when its largest
// correction grew against the step before's and is still above the noise
// floor (x_max >> 22) + 2 (harness/model/src/model/core_model/,
// `step_refused`), and it is slow (`step_slow`) when it did not halve it
// and is above the floor: a slow step is applied, but it cannot end the
// run. Pass 0 is neither. The convergence test (`converged`) reads the bit
// lengths of this step's, the step before's and x's maxima and whether
// the step was slow: they are registered on the edge that applies the
// step, so o_converged is valid from the cycle after UPD (the sequencer
// decides there, while the speculative x conversions are still in
// flight).
`default_nettype none

module core_x_update (
    input  wire           i_clk,         // clock
    input  wire           i_clear,       // a run starts: x = 0, no step before
    input  wire           i_dxs_begin,   // DXS begins: the maxima restart
    input  wire           i_dx_valid,    // dx_j is written this cycle
    input  wire [2:0]     i_dx_tag,      // j
    input  wire [47:0]    i_dx,          // dx_j
    input  wire [47:0]    i_dx_abs,      // |dx_j|
    input  wire           i_apply,       // the step is accepted: x = x_new
    input  wire           i_first_pass,  // this is pass 0
    output wire [6*48-1:0] o_x_flat,     // x_j at [j*48 +: 48]
    output wire [6*48-1:0] o_x_new_flat, // x_j + dx_j, saturated
    output wire [5:0]     o_x_new_sat,   // channel j saturated
    output wire [5:0]     o_len_m,       // the bit length of the last applied step's max |dx|
    output wire           o_refused,     // the guard refuses this step
    output wire           o_converged    // the step applied last passes the convergence test
);

    // ==================================================================
    // Declarations
    // ==================================================================
    reg  [47:0] x  [0:5];
    reg  [47:0] dx [0:5];
    reg  [47:0] this_max, prev_max, x_max;
    reg  [5:0]  len_m, len_p, len_x;    // bit lengths, registered at i_apply
    reg         slow_r;                 // the applied step was slow, registered at i_apply
    wire        above_floor;            // this_max above the noise floor
    wire        slow;                   // this step did not halve the last one's max
    wire [5:0]  lz_m, lz_x;             // leading zeros (48 for zero)

    // ==================================================================
    // x + dx, saturating
    // ==================================================================
    genvar gj;
    generate
        for (gj = 0; gj < 6; gj = gj + 1) begin : g_x
            wire [47:0] dxv = (i_dx_valid && i_dx_tag == gj) ? i_dx : dx[gj];
            wire [48:0] sum = {x[gj][47], x[gj]} + {dxv[47], dxv};
            assign o_x_new_sat[gj]           = (sum[48] != sum[47]);
            assign o_x_new_flat[gj*48 +: 48] = !o_x_new_sat[gj] ? sum[47:0]
                                             : sum[48] ? {1'b1, 47'd0} : {1'b0, {47{1'b1}}};
            assign o_x_flat[gj*48 +: 48]     = x[gj];
        end
    endgenerate

    // ==================================================================
    // The guard
    // ==================================================================
    assign above_floor = ({1'b0, this_max} > ({23'd0, x_max[47:22]} + 49'd2));
    assign o_refused   = !i_first_pass && (this_max > prev_max) && above_floor;
    assign slow        = !i_first_pass && ({this_max, 1'b0} > {1'b0, prev_max}) && above_floor;

    // ==================================================================
    // The convergence test, after a step that was not slow: Lm + 21 <= Lx,
    // or Lm <= 1, or 2 Lm + 2 <= Lp + LF with LF = max(Lx - 24, 2) (7-bit
    // sums: no wrap)
    // ==================================================================
    lzc #(.WIDTH(48)) u_lz_m (.i_data(this_max), .o_count(lz_m));
    lzc #(.WIDTH(48)) u_lz_x (.i_data(x_max),    .o_count(lz_x));
    assign o_len_m = len_m;
    wire [6:0] lm = {1'b0, len_m};
    wire [6:0] lp = {1'b0, len_p};
    wire [6:0] lx = {1'b0, len_x};
    wire [6:0] lf = (lx > 7'd26) ? (lx - 7'd24) : 7'd2;
    assign o_converged = !slow_r &&
                         ((lm + 7'd21 <= lx) || (lm <= 7'd1) ||
                          ({lm[5:0], 1'b0} + 7'd2 <= lp + lf));

    // ==================================================================
    // Register logic
    // ==================================================================
    wire [47:0] x_t   = x[i_dx_tag];
    wire [47:0] x_abs = x_t[47] ? (~x_t + 48'd1) : x_t;
    integer j;
    always @(posedge i_clk) begin
        if (i_dxs_begin) begin
            this_max <= 48'd0;
            x_max    <= 48'd0;
        end
        if (i_dx_valid) begin
            dx[i_dx_tag] <= i_dx;
            if (i_dx_abs > this_max) this_max <= i_dx_abs;
            if (x_abs > x_max) x_max <= x_abs;
        end
        if (i_apply) begin
            for (j = 0; j < 6; j = j + 1)
                x[j] <= o_x_new_flat[j*48 +: 48];
            prev_max <= this_max;
            len_m    <= 6'd48 - lz_m;
            len_p    <= len_m;          // the length of prev_max: this_max's at the last apply
            len_x    <= 6'd48 - lz_x;
            slow_r   <= slow;
        end
        if (i_clear) begin
            for (j = 0; j < 6; j = j + 1)
                x[j] <= 48'd0;
            prev_max <= 48'd0;
            len_m    <= 6'd0;
            slow_r   <= 1'b0;
        end
    end

endmodule

`default_nettype wire
