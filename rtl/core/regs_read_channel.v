// regs_read_channel.v: the AXI4-Lite read address and read data channels
// of the register file.
//
// Purpose: AR has a one-entry holding register, and ARREADY is "holding
// register empty", so it depends on no input. A read is performed
// (o_rd_go) in the cycle in which an address is available (held, or on
// the bus this cycle) and the R channel is empty or being emptied; the
// parent's read multiplexer answers o_rd_word in that cycle (i_rd_data,
// i_rd_resp), and both are latched into RDATA and RRESP at the edge. So no
// read is dropped, RDATA/RRESP stay put under backpressure, and the channel
// sustains one read per cycle. ARADDR[1:0] and ARPROT are the parent's to
// ignore.
`default_nettype none

module regs_read_channel (
    input  wire        i_clk,          // S_AXI_ACLK
    input  wire        i_aresetn,      // S_AXI_ARESETN: synchronous, active low
    // ------------------------------------------------------------------
    // AXI4-Lite read channels
    // ------------------------------------------------------------------
    input  wire [9:0]  i_arword,       // S_AXI_ARADDR[11:2]
    input  wire        i_arvalid,      // S_AXI_ARVALID
    output wire        o_arready,      // S_AXI_ARREADY
    output reg  [31:0] o_rdata,        // S_AXI_RDATA
    output reg  [1:0]  o_rresp,        // S_AXI_RRESP
    output reg         o_rvalid,       // S_AXI_RVALID
    input  wire        i_rready,       // S_AXI_RREADY
    // ------------------------------------------------------------------
    // The read performed
    // ------------------------------------------------------------------
    output wire        o_rd_go,        // a read is performed at this edge
    output wire [9:0]  o_rd_word,      // its word address
    input  wire [31:0] i_rd_data,      // its data (from o_rd_word, this cycle)
    input  wire [1:0]  i_rd_resp,      // its response
    output wire        o_ar_full       // an accepted address waits for R
);

    // ==================================================================
    // Declarations
    // ==================================================================
    reg         ar_full;                  // an accepted address waits for R
    reg  [9:0]  ar_word_q;                // held address, [11:2]

    wire        ar_avail = ar_full || i_arvalid;

    // ==================================================================
    // AXI-Lite signalling: the AR holding register
    // ==================================================================
    assign o_arready = !ar_full;
    assign o_rd_word = ar_full ? ar_word_q : i_arword;
    assign o_rd_go   = ar_avail && (!o_rvalid || i_rready);
    assign o_ar_full = ar_full;

    always @(posedge i_clk)
        if (!i_aresetn)
            ar_full <= 1'b0;
        else
            ar_full <= ar_avail && !o_rd_go;

    always @(posedge i_clk)
        if (!ar_full)
            ar_word_q <= i_arword;

    // ==================================================================
    // AXI-Lite signalling: the read data
    // ==================================================================
    always @(posedge i_clk)
        if (!i_aresetn)
            o_rvalid <= 1'b0;
        else if (o_rd_go)
            o_rvalid <= 1'b1;
        else if (i_rready)
            o_rvalid <= 1'b0;

    always @(posedge i_clk)
        if (!i_aresetn) begin
            o_rdata <= 32'd0;
            o_rresp <= 2'b00;             // OKAY
        end else if (o_rd_go) begin
            o_rdata <= i_rd_data;
            o_rresp <= i_rd_resp;
        end
endmodule

`default_nettype wire
