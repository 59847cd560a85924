// regs_input_bank.v: the register file's stored input words (H, W's upper
// triangle, y) in distributed RAM, with one (logical) read port for the bus
// and one for the datapath.
//
// Purpose: the words of read slots SLOT_H .. SLOT_X - 1 (ivisnav_regs_slots.vh),
// each at its place {memory, address} (regs_addr_decode, which derives
// the place from the address). A write performed at edge E (i_we high,
// i_mem and i_addr its place, one byte lane per strobe bit) is registered
// at E and stored at E + 1, so the reads
// show it from E + 1 on (the register file's B response leaves after E:
// a read issued after it, or a START, sees the word). i_clr (ARESETN low
// or SOFT_RESET) at an edge makes every word read 0 from that edge until
// it is written again, a write still in the stage included; a lane not
// strobed in the first write after a clear reads 0 too (the same words as
// byte-enabled registers cleared to 0). Reads are combinational:
//   * the bus: {i_rd_mem, i_rd_addr} -> o_rd_word (0 for memory 8, and
//     for a word not written since the clear);
//   * the datapath, for row i = i_row and term k = i_term: row k of H
//     (o_h, word j = H[k][j]), W[i][k] (o_w: the stored W[min][max], so W
//     reads symmetric) and y[k] (o_y); 0 where i or k is N or more;
//   * o_w_diag: every stored word of W above the diagonal is zero.
//
// Storage: four memories, each one word per address, written through one
// port and read through three (two for the datapath, one for the bus): H's
// columns two to a memory (H[k][c] at address k of column c's half, so
// that a row is one address across them), and W's upper triangle
// (row-major, the slot order) with y after it. The
// valid bits (a word written since the clear) and the byte lanes' nonzero
// bits of W above the diagonal are registers. Synthesis maps the memories
// to LUT RAM (RAM32M / RAM64M on 7-series, three read ports each beside
// the write port, so the third port is free): about 1900 registers fewer
// at N = 6 than one register per bit (docs/architecture.md, "Resources").
`default_nettype none

module regs_input_bank #(
    parameter integer N         = 6,   // beacons: rows of H, order of W, length of y (6..16)
    parameter integer CW        = 8    // width of the datapath's row and term numbers
) (
    input  wire                 i_clk,      // clock
    input  wire                 i_clr,      // synchronous clear, active high
    input  wire                 i_we,       // a write to a stored input is performed
    input  wire [3:0]           i_mem,      // its memory (0..5 H's column, 6 W, 7 y; 8 none) ...
    input  wire [7:0]           i_addr,     // ... and address (regs_addr_decode)
    input  wire [3:0]           i_strb,     // its byte lanes
    input  wire [31:0]          i_data,     // its data
    input  wire [3:0]           i_rd_mem,   // the bus's read: a memory ...
    input  wire [7:0]           i_rd_addr,  // ... and address
    output wire [31:0]          o_rd_word,  // ... its word (0 for memory 8)
    input  wire [CW-1:0]        i_row,      // the datapath's read: row i ...
    input  wire [CW-1:0]        i_term,     // ... and term k
    output wire [6*32-1:0]      o_h,        // H[k][j] at [j*32 +: 32]
    output wire [31:0]          o_w,        // W[i][k]
    output wire [31:0]          o_y,        // y[k]
    output wire                 o_w_diag    // no stored W word above the diagonal is nonzero
);

    // ==================================================================
    // Declarations: the slot layout and the memories' geometry
    // ==================================================================
    `include "ivisnav_regmap.vh"
    `include "ivisnav_regs_slots.vh"
    localparam integer AW = $clog2(N);                   // H and y address bits
    localparam integer TW = $clog2(NW_UP);               // W address bits (NW_UP > N)
    localparam integer D  = 1 << AW;                     // depth of H's columns and y
    localparam integer DT = 1 << TW;                     // depth of W
    generate
        if (CW <= AW || TW > 8) begin : g_bad
            regs_input_bank_needs_wider_numbers u_bad ();
        end
    endgenerate

    /* verilator coverage_off */
    // W[i][k]'s address for i, k < D: {in range, address of W[min][max]}
    function [TW:0] w_addr(input integer i, input integer k);
        integer lo, hi;
        // only the low TW bits of the address are returned
        /* verilator lint_off UNUSEDSIGNAL */
        integer t;
        /* verilator lint_on UNUSEDSIGNAL */
        begin
            lo = (i < k) ? i : k;
            hi = (i < k) ? k : i;
            t = w_slot(lo, hi) - SLOT_W;
            if (hi < N)
                w_addr = {1'b1, t[TW-1:0]};
            else
                w_addr = {(TW+1){1'b0}};
        end
    endfunction
    function [D*D*(TW+1)-1:0] w_addr_table(input integer unused);
        integer i, k;
        begin
            for (i = 0; i < D + unused; i = i + 1)
                for (k = 0; k < D; k = k + 1)
                    w_addr_table[(i*D + k)*(TW+1) +: TW+1] = w_addr(i, k);
        end
    endfunction
    // the byte lanes of the W words above the diagonal (o_w_diag's mask)
    function [4*DT-1:0] off_diag_lanes(input integer unused);
        integer i, k;
        begin
            off_diag_lanes = {(4*DT){1'b0}};
            for (i = 0; i < N + unused; i = i + 1)
                for (k = i + 1; k < N; k = k + 1)
                    off_diag_lanes[4*(w_slot(i, k) - SLOT_W) +: 4] = 4'hF;
        end
    endfunction
    /* verilator coverage_on */
    localparam [D*D*(TW+1)-1:0]  W_ADDR  = w_addr_table(0);
    localparam [4*DT-1:0]        OFF_LN  = off_diag_lanes(0);

    // the table as a word array, so that a lookup is a word multiplexer (a
    // bit-offset select of a flat constant would synthesize into a multiply
    // and a shifter)
    wire [TW:0]   w_addr_w [0:D*D-1];
    genvar gt;
    generate
        for (gt = 0; gt < D * D; gt = gt + 1) begin : g_waddr
            assign w_addr_w[gt] = W_ADDR[gt*(TW+1) +: TW+1];
        end
    endgenerate
    wire [3:0]    rd_mem  = i_rd_mem;
    wire [TW-1:0] rd_addr = i_rd_addr[TW-1:0];
    // (an address has TW bits at this N; the decoder's field is 8 wide:
    // the bits above are zero)
    // Verilator lint_off UNUSEDSIGNAL
    wire unused = &{1'b0, i_addr, i_rd_addr};
    // Verilator lint_on UNUSEDSIGNAL

    // ------------------------------------------------------------------
    // The write stage: a write is registered with its place, and stored
    // at the next edge (so the address decode and the valid bit's lookup
    // are in different cycles; a clear drops a write in the stage, and clears
    // at the edge that would store one)
    // ------------------------------------------------------------------
    reg          st_we;                  // a write to store at the next edge
    reg [3:0]    st_mem;                 // its memory
    reg [TW-1:0] st_addr;                // its address
    reg [3:0]    st_strb;                // its byte lanes
    reg [31:0]   st_data;                // its data
    always @(posedge i_clk) begin
        st_we   <= i_we && !i_clr && (i_mem != MEM_NONE);
        st_mem  <= i_mem;
        st_addr <= i_addr[TW-1:0];
        st_strb <= i_strb;
        st_data <= i_data;
    end
    wire [3:0]    wr_mem  = st_mem;
    wire [TW-1:0] wr_addr = st_addr;

    // the datapath's addresses: k (and i) in range when below D; then the
    // memories' valid bits say whether below N
    wire          k_in = (i_term >> AW) == {CW{1'b0}};
    wire          i_in = (i_row >> AW) == {CW{1'b0}};
    wire [AW-1:0] k_a  = i_term[AW-1:0];
    wire [AW-1:0] i_a  = i_row[AW-1:0];
    wire [TW:0]   w_ik = w_addr_w[{i_a, k_a}];

    // ==================================================================
    // Register logic: valid bits and W's nonzero lanes
    // ==================================================================
    // a write's lanes: the strobed ones, and every lane of a word not
    // written since the clear (its unstrobed lanes become 0)
    reg  [6*D-1:0]  h_v;                 // H[k][c] written: bit c D + k
    reg  [DT-1:0]   w_v;                 // W word t written
    reg  [D-1:0]    y_v;                 // y[k] written
    reg  [4*DT-1:0] w_nz;                // lane b of W word t nonzero: bit 4 t + b
    reg             wr_valid;            // the written word was valid
    always @(*)
        case (wr_mem)
            MEM_W:   wr_valid = w_v[wr_addr];
            MEM_Y:   wr_valid = y_v[wr_addr[AW-1:0]];
            default: wr_valid = h_v[wr_mem[2:0] * D + {{(32-AW){1'b0}}, wr_addr[AW-1:0]}];
        endcase
    wire [3:0]  lane_en   = st_strb | {4{!wr_valid}};
    wire [31:0] lane_data = st_data & {{8{st_strb[3]}}, {8{st_strb[2]}}, {8{st_strb[1]}}, {8{st_strb[0]}}};
    wire        we_w      = st_we && (wr_mem == MEM_W);
    wire        we_y      = st_we && (wr_mem == MEM_Y);

    // the bits a write sets, and W's lanes it rewrites: decoders of the
    // write's {memory, address} (a compare per bit, not a shifter)
    wire [6*D-1:0]  h_set;
    wire [DT-1:0]   w_set;
    wire [D-1:0]    y_set;
    wire [4*DT-1:0] nz_sel, nz_val;
    genvar gs;
    generate
        for (gs = 0; gs < 6 * D; gs = gs + 1) begin : g_hset
            localparam integer SM = gs / D;        // the column
            localparam integer SA = gs % D;        // the address
            assign h_set[gs] = st_we && (wr_mem == SM[3:0]) && (wr_addr[AW-1:0] == SA[AW-1:0]);
        end
        for (gs = 0; gs < DT; gs = gs + 1) begin : g_wset
            localparam integer SA = gs;
            assign w_set[gs] = we_w && (wr_addr == SA[TW-1:0]);
            assign nz_sel[4*gs +: 4] = w_set[gs] ? lane_en : 4'd0;
            assign nz_val[4*gs +: 4] = {|lane_data[31:24], |lane_data[23:16],
                                        |lane_data[15:8], |lane_data[7:0]};
        end
        for (gs = 0; gs < D; gs = gs + 1) begin : g_yset
            localparam integer SA = gs;
            assign y_set[gs] = we_y && (wr_addr[AW-1:0] == SA[AW-1:0]);
        end
    endgenerate

    always @(posedge i_clk)
        if (i_clr) begin
            h_v  <= {(6*D){1'b0}};
            w_v  <= {DT{1'b0}};
            y_v  <= {D{1'b0}};
            w_nz <= {(4*DT){1'b0}};
        end else begin
            h_v <= h_v | h_set;
            w_v <= w_v | w_set;
            y_v <= y_v | y_set;
            w_nz <= (w_nz & ~nz_sel) | (nz_val & nz_sel);
        end
    assign o_w_diag = ~|(w_nz & OFF_LN);

    // ==================================================================
    // The memories: one write port (byte lanes), three read ports each
    // ==================================================================
    // Four memories, each read at three addresses (a LUT RAM slice's
    // RAM32M or RAM64M has three read ports beside its write port, so a
    // third port costs nothing over two): H's columns 2p and 2p + 1 in
    // memory p (addresses k and D + k), W and y in memory 3 (W's word t at
    // t, y[k] at OFF_Y + k). The datapath reads two ports of each, the bus
    // the third.
    localparam integer OFF_Y = ((NW_UP + D - 1) / D) * D; // y's first address in memory 3
    localparam integer YW    = $clog2(OFF_Y + D);         // memory 3's address bits
    wire [31:0] h_rd [0:2];              // the bus's read of memory p (H's columns 2p, 2p + 1)
    genvar gc;
    generate
        for (gc = 0; gc < 3; gc = gc + 1) begin : g_hpair
            reg  [31:0] mem [0:2*D-1];   // H[k][2 gc] at k, H[k][2 gc + 1] at D + k
            wire        we = st_we && (wr_mem[3:1] == gc);
            integer     lb;
            always @(posedge i_clk)
                if (we)
                    for (lb = 0; lb < 4; lb = lb + 1)
                        if (lane_en[lb])
                            mem[{wr_mem[0], wr_addr[AW-1:0]}][lb*8 +: 8] <= lane_data[lb*8 +: 8];
            wire [D-1:0] v0 = h_v[(2*gc)*D +: D];     // the columns' valid bits
            wire [D-1:0] v1 = h_v[(2*gc+1)*D +: D];
            wire         rv = rd_mem[0] ? v1[rd_addr[AW-1:0]] : v0[rd_addr[AW-1:0]];
            assign o_h[(2*gc)*32 +: 32]   = (k_in && v0[k_a]) ? mem[{1'b0, k_a}] : 32'd0;
            assign o_h[(2*gc+1)*32 +: 32] = (k_in && v1[k_a]) ? mem[{1'b1, k_a}] : 32'd0;
            assign h_rd[gc] = rv ? mem[{rd_mem[0], rd_addr[AW-1:0]}] : 32'd0;
        end
    endgenerate

    reg  [31:0]   wy_mem [0:(1<<YW)-1];  // W's upper triangle, row-major, then y
    localparam [YW-1:0] OFF_YA = OFF_Y[YW-1:0];  // (a multiple of D: y's address is OFF_YA | k)
    wire [YW-1:0] wy_wa = we_y ? (OFF_YA | {{(YW-AW){1'b0}}, wr_addr[AW-1:0]})
                               : {{(YW-TW){1'b0}}, wr_addr};
    integer lw;
    always @(posedge i_clk)
        if (we_w || we_y)
            for (lw = 0; lw < 4; lw = lw + 1)
                if (lane_en[lw])
                    wy_mem[wy_wa][lw*8 +: 8] <= lane_data[lw*8 +: 8];
    wire [TW-1:0] w_a   = w_ik[TW-1:0];
    wire [YW-1:0] y_a   = OFF_YA | {{(YW-AW){1'b0}}, k_a};
    assign o_w = (i_in && k_in && w_ik[TW] && w_v[w_a]) ? wy_mem[{{(YW-TW){1'b0}}, w_a}] : 32'd0;
    assign o_y = (k_in && y_v[k_a]) ? wy_mem[y_a] : 32'd0;
    wire          rd_y  = rd_mem[0];     // (memory 7: y; 6: W)
    wire [YW-1:0] wy_ra = rd_y ? (OFF_YA | {{(YW-AW){1'b0}}, rd_addr[AW-1:0]})
                               : {{(YW-TW){1'b0}}, rd_addr};
    wire          wy_rv = rd_y ? y_v[rd_addr[AW-1:0]] : w_v[rd_addr];

    // the bus's read
    reg [31:0] rd_word;
    always @(*)
        case (rd_mem)
            4'd0, 4'd1: rd_word = h_rd[0];
            4'd2, 4'd3: rd_word = h_rd[1];
            4'd4, 4'd5: rd_word = h_rd[2];
            MEM_W, MEM_Y: rd_word = wy_rv ? wy_mem[wy_ra] : 32'd0;
            default:    rd_word = 32'd0;
        endcase
    assign o_rd_word = rd_word;

endmodule

`default_nettype wire
