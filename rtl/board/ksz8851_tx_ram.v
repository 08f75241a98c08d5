// SPDX-License-Identifier: MIT
// Transmit frame buffer of the KSZ8851 driver: 1024 x 16-bit simple dual-port RAM, one write
// port and one read port with one cycle of read latency (one Spartan-6 RAMB16).
`default_nettype none

module ksz8851_tx_ram (
  input  wire        clk_i,
  input  wire        we_i,
  input  wire [9:0]  waddr_i,
  input  wire [15:0] wdata_i,
  input  wire [9:0]  raddr_i,
  output wire [15:0] rdata_o
);

  reg [15:0] mem [0:1023];
  reg [15:0] rdata_q;

  // A RAM has no reset and no next-state logic: the one place where the register template of
  // docs/STYLE does not apply.
  always @(posedge clk_i) begin
    if (we_i) mem[waddr_i] <= wdata_i;
    rdata_q <= mem[raddr_i];
  end

  assign rdata_o = rdata_q;

endmodule

`default_nettype wire
