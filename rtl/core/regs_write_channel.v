// regs_write_channel.v: the AXI4-Lite write address, write data and write
// response channels of the register file.
//
// Purpose: AW and W each have a one-entry holding register, and READY is
// "holding register empty", so no READY depends combinationally on any
// input. A write is performed (o_wr_go) in the cycle in which an address
// and a data word are both available (held, or on the bus this cycle) and
// the B channel is empty or being emptied. So AW and W are fully
// independent (AW first, W first, or together), a response is produced
// only when the previous one has been taken (none is dropped, BRESP stays
// put under backpressure), and the channel sustains one write per cycle.
// The response of the write performed, i_wr_resp, is latched into BRESP at
// that edge. AWADDR[1:0] and AWPROT are the parent's to ignore.
`default_nettype none

module regs_write_channel (
    input  wire        i_clk,          // S_AXI_ACLK
    input  wire        i_aresetn,      // S_AXI_ARESETN: synchronous, active low
    // ------------------------------------------------------------------
    // AXI4-Lite write channels
    // ------------------------------------------------------------------
    input  wire [9:0]  i_awword,       // S_AXI_AWADDR[11:2]
    input  wire        i_awvalid,      // S_AXI_AWVALID
    output wire        o_awready,      // S_AXI_AWREADY
    input  wire [31:0] i_wdata,        // S_AXI_WDATA
    input  wire [3:0]  i_wstrb,        // S_AXI_WSTRB
    input  wire        i_wvalid,       // S_AXI_WVALID
    output wire        o_wready,       // S_AXI_WREADY
    output reg  [1:0]  o_bresp,        // S_AXI_BRESP
    output reg         o_bvalid,       // S_AXI_BVALID
    input  wire        i_bready,       // S_AXI_BREADY
    // ------------------------------------------------------------------
    // The write performed
    // ------------------------------------------------------------------
    output wire        o_wr_go,        // a write is performed at this edge
    output wire [9:0]  o_wr_word,      // its word address
    output wire [31:0] o_wr_data,      // its data
    output wire [3:0]  o_wr_strb,      // its byte lanes
    input  wire [1:0]  i_wr_resp,      // its response (from o_wr_word, this cycle)
    output wire        o_aw_full,      // an accepted address waits for its data
    output wire        o_w_full        // an accepted data word waits for its address
);

    // ==================================================================
    // Declarations
    // ==================================================================
    reg         aw_full;                  // an accepted address waits for its data
    reg  [9:0]  aw_word_q;                // held address, [11:2]
    reg         w_full;                   // an accepted data word waits for its address
    reg  [31:0] w_data_q;                 // held data
    reg  [3:0]  w_strb_q;                 // held strobes

    wire        aw_avail = aw_full || i_awvalid;
    wire        w_avail  = w_full  || i_wvalid;

    // ==================================================================
    // AXI-Lite signalling: AW and W holding registers
    // ==================================================================
    assign o_awready = !aw_full;
    assign o_wready  = !w_full;
    assign o_wr_word = aw_full ? aw_word_q : i_awword;
    assign o_wr_data = w_full  ? w_data_q  : i_wdata;
    assign o_wr_strb = w_full  ? w_strb_q  : i_wstrb;
    assign o_wr_go   = aw_avail && w_avail && (!o_bvalid || i_bready);
    assign o_aw_full = aw_full;
    assign o_w_full  = w_full;

    always @(posedge i_clk)
        if (!i_aresetn)
            aw_full <= 1'b0;
        else
            aw_full <= aw_avail && !o_wr_go;

    always @(posedge i_clk)
        if (!aw_full)
            aw_word_q <= i_awword;

    always @(posedge i_clk)
        if (!i_aresetn)
            w_full <= 1'b0;
        else
            w_full <= w_avail && !o_wr_go;

    always @(posedge i_clk)
        if (!w_full) begin
            w_data_q <= i_wdata;
            w_strb_q <= i_wstrb;
        end

    // ==================================================================
    // AXI-Lite signalling: the write response
    // ==================================================================
    always @(posedge i_clk)
        if (!i_aresetn)
            o_bvalid <= 1'b0;
        else if (o_wr_go)
            o_bvalid <= 1'b1;
        else if (i_bready)
            o_bvalid <= 1'b0;

    always @(posedge i_clk)
        if (!i_aresetn)
            o_bresp <= 2'b00;             // OKAY
        else if (o_wr_go)
            o_bresp <= i_wr_resp;
endmodule

`default_nettype wire
