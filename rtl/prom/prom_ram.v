// SPDX-License-Identifier: MIT
// Quadlet buffer of the PROM interface: 2^AddrBits x 32 simple dual-port RAM, one write port and
// one read port with one cycle of read latency (one Spartan-6 block RAM).
`default_nettype none

module prom_ram #(
  parameter integer AddrBits = 7
) (
  input  wire                clk_i,
  input  wire                we_i,
  input  wire [AddrBits-1:0] waddr_i,
  input  wire [31:0]         wdata_i,
  input  wire [AddrBits-1:0] raddr_i,
  output wire [31:0]         rdata_o
);

  reg [31:0] mem [0:(1 << AddrBits) - 1];
  reg [31:0] rdata_q;

  // Zero after configuration (block RAM initial contents), so a read before any write is defined.
  integer k;
  initial begin
    for (k = 0; k < (1 << AddrBits); k = k + 1) mem[k] = 32'd0;
    rdata_q = 32'd0;
  end

  // A RAM has no reset and no next-state logic (as ksz8851_tx_ram).
  always @(posedge clk_i) begin
    if (we_i) mem[waddr_i] <= wdata_i;
    rdata_q <= mem[raddr_i];
  end

  assign rdata_o = rdata_q;

endmodule

`default_nettype wire
