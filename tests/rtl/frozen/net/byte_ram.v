// SPDX-License-Identifier: MIT
// Simple dual-port byte RAM (one write port, one registered read port): a frame buffer.
// Synthesizes to block RAM (2048 x 8 = one RAMB16 on the Spartan-6).
`default_nettype none

module byte_ram #(
  parameter integer AddrBits = 11  // 2^AddrBits bytes
) (
  input  wire                clk_i,
  input  wire                we_i,
  input  wire [AddrBits-1:0] waddr_i,
  input  wire [7:0]          wdata_i,
  input  wire [AddrBits-1:0] raddr_i,
  output wire [7:0]          rdata_o   // mem[raddr_i] one edge after the address
);

  reg [7:0] mem [0:(1<<AddrBits)-1];
  reg [7:0] rdata_q;

  always @(posedge clk_i) begin
    if (we_i) begin
      mem[waddr_i] <= wdata_i;
    end
    rdata_q <= mem[raddr_i];
  end

  assign rdata_o = rdata_q;

endmodule

`default_nettype wire
