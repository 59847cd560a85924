// ivisnav_regs.v: AXI4-Lite register file, control FSM and interrupt of the
// iVisNav rate-estimation core.
//
// Purpose: the processor side of the core. An AXI4-Lite slave (32-bit data,
// 12-bit byte address) holds the inputs the datapath reads -- H (N x 6),
// W (N x N, symmetric: the upper triangle is stored, the lower mirrors it)
// and y (N) -- starts a run, and latches what the datapath reports when the
// run ends: x (6 binary32), P (21 binary32, upper triangle), the run flags,
// the pass count, and the run's cycle count, measured here. The register
// map, the field semantics and every error rule are in docs/registers.md;
// the addresses and fields come from ivisnav_regmap.vh, generated from
// harness/model/src/device/regs.rs.
//
// Parts (rtl/core/):
//   regs_write_channel  AW, W and B: holding registers, the write performed
//   regs_read_channel   AR and R: holding register, the read performed
//   regs_addr_decode    word address -> {region, place}, one table
//   regs_input_bank     the stored H, W (upper triangle) and y words (LUT RAM)
//   this file           write rules and responses, the control FSM, the
//                       results, the read multiplexer, formal properties
// No READY depends combinationally on any input; AW and W are fully
// independent; each channel sustains one transaction per cycle; no
// response is dropped and none changes under backpressure. AxPROT and
// address bits [1:0] are ignored. Responses are OKAY, SLVERR or DECERR,
// never EXOKAY.
//
// Control FSM: IDLE -> SEND_DATA -> COMPUTE -> DONE, see docs/registers.md.
//
// Timing (rising edges of S_AXI_ACLK):
//   * a START write is accepted at the edge E0 at which the CTRL write is
//     performed (the edge after which BVALID rises); o_core_start is high
//     for the one cycle after E0;
//   * i_core_done sampled high at edge Ed (state COMPUTE) latches i_x_flat,
//     i_p_flat, i_flags and i_passes at Ed, and CYCLES = Ed - E0
//     (saturating at 2^32 - 1);
//   * SOFT_RESET performed at edge Es clears this block at Es and raises
//     o_core_reset for the cycle after Es (the datapath resets at Es + 1);
//     a stale i_core_done at Es + 1 is ignored, the state being IDLE.
//
// Formal properties: the section under `ifdef FORMAL at the end (the AXI
// handshake rules, the request/response bookkeeping, the FSM, no input
// stored while the datapath reads them, and the results' stability),
// proved by `ivisnav formal`.
//
// Parameters: N is checked (6..16) and NMAX must be 16 (the W row stride of
// the address map); a bad value stops elaboration at a missing module whose
// name says why.
`default_nettype none

module ivisnav_regs #(
    parameter integer N           = 6,   // beacons: rows of H, order of W, length of y (6..16)
    parameter integer NMAX        = 16,  // W row stride in the address map (fixed at 16)
    parameter integer ITERS       = 3,   // solve passes of the datapath (CONFIG0 readback)
    parameter integer ITERS_MAX   = 20,  // the datapath's pass limit (CONFIG1 readback)
    parameter integer IN_FRAC     = 31,  // fraction bits of the H, W, y inputs (CONFIG0 readback)
    parameter integer X_FRAC      = 35,  // fraction bits of the internal x format (CONFIG0 readback)
    parameter integer G_FRAC      = 44,  // fraction bits of G = W [H | y] (CONFIG1 readback)
    parameter integer A_FRAC      = 41,  // fraction bits of A = H^T G_H (CONFIG1 readback)
    parameter integer A_EXT       = 4,   // the refinement's A: fraction bits beyond A_FRAC + s (CONFIG1's RES_FRAC)
    parameter integer LAT_NOMINAL = 0    // nominal START -> DONE cycles (CONFIG2 readback only)
) (
    // ------------------------------------------------------------------
    // AXI4-Lite slave
    // ------------------------------------------------------------------
    input  wire                S_AXI_ACLK,     // clock
    input  wire                S_AXI_ARESETN,  // synchronous reset, active low
    input  wire [11:0]         S_AXI_AWADDR,   // write address (byte)
    input  wire [2:0]          S_AXI_AWPROT,   // ignored
    input  wire                S_AXI_AWVALID,  // write address valid
    output wire                S_AXI_AWREADY,  // write address ready
    input  wire [31:0]         S_AXI_WDATA,    // write data
    input  wire [3:0]          S_AXI_WSTRB,    // write byte lanes
    input  wire                S_AXI_WVALID,   // write data valid
    output wire                S_AXI_WREADY,   // write data ready
    output wire [1:0]          S_AXI_BRESP,    // write response
    output wire                S_AXI_BVALID,   // write response valid
    input  wire                S_AXI_BREADY,   // write response ready
    input  wire [11:0]         S_AXI_ARADDR,   // read address (byte)
    input  wire [2:0]          S_AXI_ARPROT,   // ignored
    input  wire                S_AXI_ARVALID,  // read address valid
    output wire                S_AXI_ARREADY,  // read address ready
    output wire [31:0]         S_AXI_RDATA,    // read data
    output wire [1:0]          S_AXI_RRESP,    // read response
    output wire                S_AXI_RVALID,   // read data valid
    input  wire                S_AXI_RREADY,   // read data ready
    // ------------------------------------------------------------------
    // To and from the datapath
    // ------------------------------------------------------------------
    input  wire [7:0]          i_in_row,       // the datapath reads the inputs: row i ...
    input  wire [7:0]          i_in_term,      // ... and term k (combinational read)
    output wire [6*32-1:0]     o_in_h,         // H[k][j] at [j*32 +: 32] (0 for k >= N)
    output wire [31:0]         o_in_w,         // W[i][k], symmetric (0 for i or k >= N)
    output wire [31:0]         o_in_y,         // y[k] (0 for k >= N)
    output wire                o_in_w_diag,    // every stored W word above the diagonal is zero
    output reg                 o_core_start,   // one-cycle pulse: START accepted
    output wire                o_core_reset,   // datapath reset: ARESETN low, or the cycle after SOFT_RESET
    input  wire                i_core_done,    // one-cycle pulse: run finished, results valid
    input  wire                i_inputs_free,  // the datapath has read H, W, y for this run (level, until done)
    input  wire [6*32-1:0]     i_x_flat,       // x[j] binary32 at [j*32 +: 32]
    input  wire [21*32-1:0]    i_p_flat,       // P upper triangle, row-major, k = 0..20
    input  wire [4:0]          i_flags,        // {CERT, ILL_COND, OVERFLOW, SINGULAR, UNCERT}
    input  wire [7:0]          i_passes,       // solve passes completed
    output wire                o_irq,          // level interrupt: DONE && IRQ_EN
    output wire [1:0]          o_state         // FSM state (debug, coverage): ST_* below
);

    // ==================================================================
    // Register map (byte addresses, fields, state codes): generated from
    // harness/model/src/device/regs.rs, the one source both sides use
    // ==================================================================
    `include "ivisnav_regmap.vh"

    // AXI response codes
    localparam [1:0]   RESP_OKAY     = 2'b00;        // success
    localparam [1:0]   RESP_SLVERR   = 2'b10;        // read-only, mirror or busy
    localparam [1:0]   RESP_DECERR   = 2'b11;        // no register at this address

    // ==================================================================
    // Parameter checks (elaboration stops at a missing module)
    // ==================================================================
    generate
        if (N < 6 || N > 16) begin : g_bad_n
            ivisnav_regs_parameter_N_must_be_6_to_16 u_bad ();
        end
        if (NMAX != W_ROW_STRIDE) begin : g_bad_nmax
            ivisnav_regs_parameter_NMAX_must_be_16 u_bad ();
        end
    endgenerate

    // ==================================================================
    // Read slots (ivisnav_regs_slots.vh) and the address decoder
    // ==================================================================
    `include "ivisnav_regs_slots.vh"

    wire [9:0]           wr_word;         // address of the write performed
    wire [9:0]           rd_word;         // address of the read performed
    wire [2:0]           wr_kind, rd_kind;
    wire [3:0]           wr_mem, rd_mem;  // the input bank's memory of the word (8: none)
    wire [7:0]           wr_addr_m, rd_addr_m; // ... and its address there
    wire [5:0]           rd_res;          // a read's index among the other words
    regs_addr_decode #(.N(N), .NMAX(NMAX)) u_decode (
        .i_wr_word(wr_word), .o_wr_kind(wr_kind), .o_wr_mem(wr_mem), .o_wr_addr(wr_addr_m),
        .i_rd_word(rd_word), .o_rd_kind(rd_kind), .o_rd_mem(rd_mem), .o_rd_addr(rd_addr_m),
        .o_rd_res(rd_res));

    // ==================================================================
    // AXI-Lite signalling: write channels (regs_write_channel)
    // ==================================================================
    wire        wr_go;                    // the write is performed at this edge
    wire [31:0] wr_data;
    wire [3:0]  wr_strb;
    reg  [1:0]  wr_resp;
    wire        aw_full, w_full;          // holding registers (formal bookkeeping)
    regs_write_channel u_wr (
        .i_clk(S_AXI_ACLK), .i_aresetn(S_AXI_ARESETN),
        .i_awword(S_AXI_AWADDR[11:2]), .i_awvalid(S_AXI_AWVALID), .o_awready(S_AXI_AWREADY),
        .i_wdata(S_AXI_WDATA), .i_wstrb(S_AXI_WSTRB), .i_wvalid(S_AXI_WVALID),
        .o_wready(S_AXI_WREADY),
        .o_bresp(S_AXI_BRESP), .o_bvalid(S_AXI_BVALID), .i_bready(S_AXI_BREADY),
        .o_wr_go(wr_go), .o_wr_word(wr_word), .o_wr_data(wr_data), .o_wr_strb(wr_strb),
        .i_wr_resp(wr_resp), .o_aw_full(aw_full), .o_w_full(w_full));

    // ==================================================================
    // Write decode and response
    // ==================================================================
    wire [11:0] wr_addr  = {wr_word, 2'b00};

    reg  [1:0]  state;                    // FSM state (ST_*)
    wire        busy     = (state == ST_COMPUTE);
    // the inputs are locked from START until the datapath says it has read
    // them (i_inputs_free, from the cycle it leaves P2 until done); then
    // the next run's image may be written while this one computes
    wire        in_free  = busy && i_inputs_free;
    wire        in_lock  = busy && !i_inputs_free;

    // a write aimed at a stored input (H, W upper triangle, y)
    wire        wr_input = (wr_kind == K_H) || (wr_kind == K_WU) || (wr_kind == K_Y);
    // ... and performed: the inputs change only here
    wire        wr_store = wr_go && wr_input && !in_lock;
    // CTRL acts only on bits whose byte lane is strobed (all in lane 0)
    wire        ctrl_wr  = wr_go && ({20'd0, wr_addr} == ADDR_CTRL) && wr_strb[0];
    wire        soft_go  = ctrl_wr && wr_data[CTRL_SOFT_RESET_BIT];
    wire        start_rq = ctrl_wr && wr_data[CTRL_START_BIT] && !soft_go;
    wire        start_go = start_rq && !busy;
    wire        clear_go = ctrl_wr && wr_data[CTRL_CLEAR_BIT] && !soft_go;
    wire        done_go  = i_core_done && busy && !soft_go;
    // registers that ARESETN and SOFT_RESET both clear
    wire        clr      = !S_AXI_ARESETN || soft_go;

    always @(*) begin
        case (wr_kind)
            K_HOLE:           wr_resp = RESP_DECERR;
            K_CSR:            wr_resp = ({20'd0, wr_addr} == ADDR_CTRL) ? RESP_OKAY : RESP_SLVERR;
            K_H, K_WU, K_Y:   wr_resp = in_lock ? RESP_SLVERR : RESP_OKAY;
            default:          wr_resp = RESP_SLVERR;   // W mirror, x, P
        endcase
    end

    // ==================================================================
    // Input words: H, W (upper triangle), y (regs_input_bank)
    // ==================================================================
    // The input words (H, then W's upper triangle, then y: the slots
    // SLOT_H .. SLOT_X - 1) live in the bank at the place the decoder gives
    // (a W mirror address names the stored word). A word is written when
    // wr_store (region H, W upper or y). The bank has a read port for the
    // bus (in_rd, the word of the read's place) and one for the datapath
    // (row i, term k: H's row k, W[i][k] and y[k]); these are its logical
    // ports: each of its memories has three physical read ports.
    wire [31:0] in_rd;
    regs_input_bank #(.N(N), .CW(8)) u_inputs (
        .i_clk(S_AXI_ACLK), .i_clr(clr), .i_we(wr_store), .i_mem(wr_mem), .i_addr(wr_addr_m),
        .i_strb(wr_strb), .i_data(wr_data), .i_rd_mem(rd_mem), .i_rd_addr(rd_addr_m),
        .o_rd_word(in_rd),
        .i_row(i_in_row), .i_term(i_in_term), .o_h(o_in_h), .o_w(o_in_w), .o_y(o_in_y),
        .o_w_diag(o_in_w_diag));
    wire        rd_input = (rd_kind == K_H) || (rd_kind == K_WU) || (rd_kind == K_WL)
                           || (rd_kind == K_Y);

    // ==================================================================
    // Control: FSM, start pulse, run flags, sticky errors, IRQ_EN
    // ==================================================================
    always @(posedge S_AXI_ACLK)
        if (clr)
            state <= ST_IDLE;
        else if (busy) begin
            if (i_core_done)
                state <= ST_DONE;
        end else if (start_go)
            state <= ST_COMPUTE;
        else if (wr_store)
            state <= ST_SEND_DATA;
        else if (clear_go && state == ST_DONE)
            state <= ST_IDLE;

    always @(posedge S_AXI_ACLK)
        if (clr)
            o_core_start <= 1'b0;
        else
            o_core_start <= start_go;

    // o_core_reset: ARESETN directly, SOFT_RESET one cycle later
    reg soft_q;
    always @(posedge S_AXI_ACLK)
        if (!S_AXI_ARESETN)
            soft_q <= 1'b0;
        else
            soft_q <= soft_go;
    assign o_core_reset = !S_AXI_ARESETN || soft_q;

    // IRQ_EN survives SOFT_RESET (every strobed CTRL write sets it)
    reg irq_en;
    always @(posedge S_AXI_ACLK)
        if (!S_AXI_ARESETN)
            irq_en <= 1'b0;
        else if (ctrl_wr)
            irq_en <= wr_data[CTRL_IRQ_EN_BIT];

    assign o_irq = (state == ST_DONE) && irq_en;
    assign o_state = state;

    // sticky errors: set wins over a CLEAR in the same write
    reg err_wbusy, err_sbusy;
    always @(posedge S_AXI_ACLK)
        if (clr)
            err_wbusy <= 1'b0;
        else if (wr_go && wr_input && in_lock)
            err_wbusy <= 1'b1;
        else if (clear_go)
            err_wbusy <= 1'b0;

    always @(posedge S_AXI_ACLK)
        if (clr)
            err_sbusy <= 1'b0;
        else if (start_rq && busy)
            err_sbusy <= 1'b1;
        else if (clear_go)
            err_sbusy <= 1'b0;

    // ==================================================================
    // Results: latched at i_core_done; CYCLES counted here
    // ==================================================================
    reg [4:0]        flags_q;             // {CERT, ILL_COND, OVERFLOW, SINGULAR, UNCERT}
    reg [7:0]        passes_q;
    reg [31:0]       cyc_cnt;             // edges since the START edge, +1
    reg [31:0]       cycles_q;
    reg [NX*32-1:0]  x_q;
    reg [NP*32-1:0]  p_q;

    always @(posedge S_AXI_ACLK)
        if (clr)
            flags_q <= 5'd0;
        else if (start_go)
            flags_q <= 5'd0;
        else if (done_go)
            flags_q <= i_flags;

    always @(posedge S_AXI_ACLK)
        if (clr)
            cyc_cnt <= 32'd0;
        else if (start_go)
            cyc_cnt <= 32'd1;
        else if (busy && cyc_cnt != 32'hFFFF_FFFF)
            cyc_cnt <= cyc_cnt + 32'd1;

    always @(posedge S_AXI_ACLK)
        if (clr) begin
            passes_q <= 8'd0;
            cycles_q <= 32'd0;
            x_q      <= {(NX*32){1'b0}};
            p_q      <= {(NP*32){1'b0}};
        end else if (done_go) begin
            passes_q <= i_passes;
            cycles_q <= cyc_cnt;
            x_q      <= i_x_flat;
            p_q      <= i_p_flat;
        end

    // ==================================================================
    // AXI-Lite signalling: read channels (regs_read_channel)
    // ==================================================================
    wire        rd_go;                    // the read is performed at this edge
    wire [31:0] rd_data;
    wire        ar_full;                  // holding register (formal bookkeeping)
    regs_read_channel u_rd (
        .i_clk(S_AXI_ACLK), .i_aresetn(S_AXI_ARESETN),
        .i_arword(S_AXI_ARADDR[11:2]), .i_arvalid(S_AXI_ARVALID), .o_arready(S_AXI_ARREADY),
        .o_rdata(S_AXI_RDATA), .o_rresp(S_AXI_RRESP), .o_rvalid(S_AXI_RVALID),
        .i_rready(S_AXI_RREADY),
        .o_rd_go(rd_go), .o_rd_word(rd_word), .i_rd_data(rd_data),
        .i_rd_resp((rd_kind == K_HOLE) ? RESP_DECERR : RESP_OKAY), .o_ar_full(ar_full));

    // ------------------------------------------------------------------
    // read multiplexer: the input bank's word (in_rd, above) for an input
    // address, else one input per other word at the decoder's index; the
    // hole and the padding read 0
    // ------------------------------------------------------------------
    reg  [31:0] ctrl_word, status_word;
    always @(*) begin
        ctrl_word                  = 32'd0;
        ctrl_word[CTRL_IRQ_EN_BIT] = irq_en;

        status_word                            = 32'd0;
        status_word[STATUS_STATE_LSB +: 2]     = state;
        status_word[STATUS_INPUTS_FREE_BIT]    = in_free;
        status_word[STATUS_UNCERT_BIT]         = flags_q[0];
        status_word[STATUS_SINGULAR_BIT]       = flags_q[1];
        status_word[STATUS_OVERFLOW_BIT]       = flags_q[2];
        status_word[STATUS_ILL_COND_BIT]       = flags_q[3];
        status_word[STATUS_CERT_BIT]           = flags_q[4];
        status_word[STATUS_ERR_WRITE_BUSY_BIT] = err_wbusy;
        status_word[STATUS_ERR_START_BUSY_BIT] = err_sbusy;
    end

    // the other words: the hole, the CSRs, x and P, at their index from
    // the decoder (slot 0 .. SLOT_H - 1, then SLOT_X .. NSLOT - 1 from
    // SLOT_H on), so that the multiplexer has one input per word and none
    // for the input slots, which the bank reads
    localparam integer NRES_P = 64;                       // rd_res's range
    wire [31:0] res_words [0:NRES_P-1];

    assign res_words[0] = 32'd0;
    assign res_words[SLOT_CSR + ADDR_ID / 4]      = ID_VALUE;
    assign res_words[SLOT_CSR + ADDR_CONFIG0 / 4] =
        {X_FRAC[7:0], IN_FRAC[7:0], ITERS[7:0], N[7:0]};
    assign res_words[SLOT_CSR + ADDR_CONFIG1 / 4] =
        {ITERS_MAX[7:0], A_FRAC[7:0] + A_EXT[7:0] + X_FRAC[7:0], A_FRAC[7:0], G_FRAC[7:0]};
    assign res_words[SLOT_CSR + ADDR_CONFIG2 / 4] = LAT_NOMINAL[31:0];
    assign res_words[SLOT_CSR + ADDR_CTRL / 4]    = ctrl_word;
    assign res_words[SLOT_CSR + ADDR_STATUS / 4]  = status_word;
    assign res_words[SLOT_CSR + ADDR_CYCLES / 4]  = cycles_q;
    assign res_words[SLOT_CSR + ADDR_PASSES / 4]  = {24'd0, passes_q};
    genvar gi;
    generate
        for (gi = 0; gi < NX; gi = gi + 1) begin : g_rd_x
            assign res_words[RES_X + gi] = x_q[gi*32 +: 32];
        end
        for (gi = 0; gi < NP; gi = gi + 1) begin : g_rd_p
            assign res_words[RES_P + gi] = p_q[gi*32 +: 32];
        end
        for (gi = NRES; gi < NRES_P; gi = gi + 1) begin : g_pad
            assign res_words[gi] = 32'd0;
        end
    endgenerate

    assign rd_data = rd_input ? in_rd : res_words[rd_res];

    // ==================================================================
    // Unused inputs: the protection types and the byte offset of the
    // addresses (the map is word aligned; [1:0] is ignored); and the
    // channels' bookkeeping, which only the formal section reads.
    // ==================================================================
    // Verilator lint_off UNUSEDSIGNAL
    wire unused = &{1'b0, S_AXI_AWPROT, S_AXI_ARPROT,
                    S_AXI_AWADDR[1:0], S_AXI_ARADDR[1:0],
                    aw_full, w_full, ar_full, rd_go};
    // Verilator lint_on UNUSEDSIGNAL

`ifdef FORMAL
    // ==================================================================
    // Formal properties
    // ==================================================================
    // Proved for every reachable state (ABC's pdr on the AIGER model that
    // Yosys writes: `ivisnav formal`, harness/cli/src/formal.rs); the test
    // harness/cli/tests/formal.rs also reaches the cover points and shows
    // that broken copies (a lost write response, an input written while
    // busy) are caught. Listed in docs/registers.md. The
    // environment is any AXI4-Lite master that obeys the handshake rules
    // (AMBA AXI and ACE spec, IHI 0022, A3.1.2 reset and A3.2.1 handshake)
    // and any datapath (i_core_done, i_x_flat, ... are unconstrained, but
    // for i_inputs_free, which holds until done once raised, as documented).
    reg f_past_valid;                     // not the first cycle
    initial f_past_valid = 1'b0;
    always @(posedge S_AXI_ACLK)
        f_past_valid <= 1'b1;

    // ------------------------------------------------------------------
    // Environment: reset first; the master's rules
    // ------------------------------------------------------------------
    always @(*)
        if (!f_past_valid)
            assume(!S_AXI_ARESETN);

    // A3.1.2: VALID is low while ARESETN is, and in the cycle after it
    always @(posedge S_AXI_ACLK)
        if (!f_past_valid || !$past(S_AXI_ARESETN)) begin
            assume(!S_AXI_AWVALID);
            assume(!S_AXI_WVALID);
            assume(!S_AXI_ARVALID);
        end

    // A3.2.1: once VALID is high, it and its payload stay until READY
    always @(posedge S_AXI_ACLK)
        if (f_past_valid && $past(S_AXI_ARESETN) && S_AXI_ARESETN) begin
            if ($past(S_AXI_AWVALID && !S_AXI_AWREADY)) begin
                assume(S_AXI_AWVALID);
                assume(S_AXI_AWADDR == $past(S_AXI_AWADDR));
                assume(S_AXI_AWPROT == $past(S_AXI_AWPROT));
            end
            if ($past(S_AXI_WVALID && !S_AXI_WREADY)) begin
                assume(S_AXI_WVALID);
                assume(S_AXI_WDATA == $past(S_AXI_WDATA));
                assume(S_AXI_WSTRB == $past(S_AXI_WSTRB));
            end
            if ($past(S_AXI_ARVALID && !S_AXI_ARREADY)) begin
                assume(S_AXI_ARVALID);
                assume(S_AXI_ARADDR == $past(S_AXI_ARADDR));
                assume(S_AXI_ARPROT == $past(S_AXI_ARPROT));
            end
        end

    // The datapath's contract (docs/registers.md, "Datapath interface"):
    // once it says it has read its inputs, it holds that until done
    always @(posedge S_AXI_ACLK)
        if (f_past_valid && $past(S_AXI_ARESETN) && S_AXI_ARESETN
            && $past(busy && i_inputs_free && !i_core_done) && busy)
            assume(i_inputs_free);

    // the input bank's write stage: the write it stores at this cycle's
    // edge (regs_input_bank: st_we = the last edge's write, unless cleared)
    reg f_st;
    always @(posedge S_AXI_ACLK)
        f_st <= wr_store && !clr;

    // ------------------------------------------------------------------
    // Slave: responses
    // ------------------------------------------------------------------
    // A3.1.2: no response in the cycle after reset
    always @(posedge S_AXI_ACLK)
        if (f_past_valid && !$past(S_AXI_ARESETN)) begin
            assert(!S_AXI_BVALID);
            assert(!S_AXI_RVALID);
        end

    // A3.2.1: a response stays, unchanged, until it is taken
    always @(posedge S_AXI_ACLK)
        if (f_past_valid && $past(S_AXI_ARESETN) && S_AXI_ARESETN) begin
            if ($past(S_AXI_BVALID && !S_AXI_BREADY)) begin
                assert(S_AXI_BVALID);
                assert(S_AXI_BRESP == $past(S_AXI_BRESP));
            end
            if ($past(S_AXI_RVALID && !S_AXI_RREADY)) begin
                assert(S_AXI_RVALID);
                assert(S_AXI_RDATA == $past(S_AXI_RDATA));
                assert(S_AXI_RRESP == $past(S_AXI_RRESP));
            end
        end

    // AXI4-Lite has no exclusive access: never EXOKAY
    always @(*)
        if (f_past_valid) begin
            if (S_AXI_BVALID)
                assert(S_AXI_BRESP != 2'b01);
            if (S_AXI_RVALID)
                assert(S_AXI_RRESP != 2'b01);
        end

    // ------------------------------------------------------------------
    // Slave: one response per request, none lost, none invented
    // ------------------------------------------------------------------
    // Requests accepted whose response has not been taken yet, per channel.
    // Each is the holding register plus the response register, so no
    // response comes without its request (B needs both AW and W), none is
    // dropped, and at most two of each are outstanding.
    reg [1:0] f_aw_out, f_w_out, f_ar_out;
    always @(posedge S_AXI_ACLK)
        if (!S_AXI_ARESETN) begin
            f_aw_out <= 2'd0;
            f_w_out  <= 2'd0;
            f_ar_out <= 2'd0;
        end else begin
            f_aw_out <= f_aw_out + {1'b0, S_AXI_AWVALID && S_AXI_AWREADY}
                                 - {1'b0, S_AXI_BVALID && S_AXI_BREADY};
            f_w_out  <= f_w_out  + {1'b0, S_AXI_WVALID && S_AXI_WREADY}
                                 - {1'b0, S_AXI_BVALID && S_AXI_BREADY};
            f_ar_out <= f_ar_out + {1'b0, S_AXI_ARVALID && S_AXI_ARREADY}
                                 - {1'b0, S_AXI_RVALID && S_AXI_RREADY};
        end

    always @(*)
        if (f_past_valid && S_AXI_ARESETN) begin
            assert(f_aw_out == {1'b0, aw_full} + {1'b0, S_AXI_BVALID});
            assert(f_w_out  == {1'b0, w_full}  + {1'b0, S_AXI_BVALID});
            assert(f_ar_out == {1'b0, ar_full} + {1'b0, S_AXI_RVALID});
        end

    // No stall: an address and a data word present (held or on the bus)
    // with the B channel free give a response on the next edge; likewise R.
    always @(posedge S_AXI_ACLK)
        if (f_past_valid && $past(S_AXI_ARESETN) && S_AXI_ARESETN) begin
            if ($past((S_AXI_AWVALID || !S_AXI_AWREADY)
                      && (S_AXI_WVALID || !S_AXI_WREADY)
                      && (!S_AXI_BVALID || S_AXI_BREADY)))
                assert(S_AXI_BVALID);
            if ($past((S_AXI_ARVALID || !S_AXI_ARREADY)
                      && (!S_AXI_RVALID || S_AXI_RREADY)))
                assert(S_AXI_RVALID);
        end

    // The CSRs read back what they hold: ID, and the configuration
    reg       f_rd_id;                    // the read in R was of ID
    always @(posedge S_AXI_ACLK)
        if (rd_go)
            f_rd_id <= ({20'd0, rd_word, 2'b00} == ADDR_ID);
    always @(*)
        if (f_past_valid && S_AXI_ARESETN && S_AXI_RVALID && f_rd_id) begin
            assert(S_AXI_RDATA == ID_VALUE);
            assert(S_AXI_RRESP == RESP_OKAY);
        end

    // ------------------------------------------------------------------
    // Control: the FSM and what it protects
    // ------------------------------------------------------------------
    always @(posedge S_AXI_ACLK)
        if (f_past_valid && $past(S_AXI_ARESETN) && S_AXI_ARESETN) begin
            // COMPUTE only through an accepted START, DONE only from COMPUTE
            if (state == ST_COMPUTE && $past(state) != ST_COMPUTE)
                assert($past(start_go));
            if (state == ST_DONE && $past(state) != ST_DONE)
                assert($past(state) == ST_COMPUTE && $past(i_core_done));
            // the results change only when a run ends (or on a reset)
            if (!$past(done_go) && !$past(soft_go)) begin
                assert(x_q == $past(x_q));
                assert(p_q == $past(p_q));
                assert(cycles_q == $past(cycles_q));
            end
        end

    always @(*)
        if (f_past_valid && S_AXI_ARESETN) begin
            // INPUTS_FREE only in COMPUTE; an input write in COMPUTE is
            // accepted only once the inputs are free, and the bank stores
            // it (f_st, its write stage: the edge after) while they still
            // are. The input bank changes only through that store and clr
            // (regs_input_bank: memories written through one port, and
            // valid bits), so this is what keeps the datapath's inputs
            // still while it runs; the bank's reads themselves are its
            // Icarus bench's (harness/sim/icarus/regs_input_bank_tb.v). (A
            // property on the read port at a free address held too, but
            // took the N = 6 proof from 5 s to 76 s of pdr.)
            if (status_word[STATUS_INPUTS_FREE_BIT])
                assert(state == ST_COMPUTE);
            if (wr_store)
                assert(!in_lock);
            if (f_st)
                assert(!in_lock);
            // the start pulse comes with COMPUTE
            if (o_core_start)
                assert(state == ST_COMPUTE);
            // the interrupt is DONE, masked
            assert(o_irq == (state == ST_DONE && irq_en));
        end

    // ------------------------------------------------------------------
    // Cover: the interesting states are reachable
    // ------------------------------------------------------------------
    always @(posedge S_AXI_ACLK)
        if (f_past_valid && $past(S_AXI_ARESETN) && S_AXI_ARESETN) begin
            // back-to-back writes: one response taken per cycle
            cover($past(S_AXI_BVALID && S_AXI_BREADY) && S_AXI_BVALID && S_AXI_BREADY);
            // back-to-back reads
            cover($past(S_AXI_RVALID && S_AXI_RREADY) && S_AXI_RVALID && S_AXI_RREADY);
            // both holding registers full under write backpressure
            cover(aw_full && w_full && S_AXI_BVALID && !S_AXI_BREADY);
            // a run ends with the interrupt raised
            cover(o_irq);
        end
`endif
endmodule

`default_nettype wire
