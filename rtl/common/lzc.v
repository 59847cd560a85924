// lzc.v: leading-zero counter.
//
// Purpose: combinational count of the leading zeros of i_data, used by the
// normalizers of the floating-point units. An all-zero input gives WIDTH.
//
// Parameters:
//   WIDTH : width of the input vector
//   CW    : width of the count (derived; wide enough to hold WIDTH)
`default_nettype none

module lzc #(
    parameter integer WIDTH = 32,                // input width in bits
    parameter integer CW    = $clog2(WIDTH + 1)  // count width (do not override)
) (
    input  wire [WIDTH-1:0] i_data,   // vector to scan, MSB first
    output reg  [CW-1:0]    o_count   // number of leading zeros (WIDTH if zero)
);

    // ------------------------------------------------------------------
    // Priority scan from the MSB. The loop unrolls into a priority
    // encoder; synthesis builds a log-depth tree from it.
    // ------------------------------------------------------------------
    integer   k;
    reg       found;
    // cnt is a 32-bit scratch so the loop arithmetic stays integer-wide;
    // only its low CW bits are meaningful.
    /* verilator lint_off UNUSEDSIGNAL */
    reg [31:0] cnt;
    /* verilator lint_on UNUSEDSIGNAL */

    always @(*) begin
        found = 1'b0;
        cnt   = WIDTH;
        for (k = WIDTH - 1; k >= 0; k = k - 1) begin
            if (!found && i_data[k]) begin
                found = 1'b1;
                cnt   = WIDTH - 1 - k;
            end
        end
        o_count = cnt[CW-1:0];
    end

endmodule

`default_nettype wire
