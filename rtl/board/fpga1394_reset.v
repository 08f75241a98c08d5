// SPDX-License-Identifier: MIT
// Power-on reset of the board top: the FPGA1394 has no reset button, so reset is held for
// PorCycles sysclk cycles after configuration (the counter's initial value comes from the
// bitstream), then released synchronously.
`default_nettype none

module fpga1394_reset #(
  parameter integer PorCycles = 16  // sysclk cycles of reset after configuration (2..255)
) (
  input  wire clk_i,
  output wire rst_o
);

  localparam integer PorLastI = PorCycles - 1;
  localparam [7:0]   PorLast  = PorLastI[7:0];

  // No reset input exists for this counter: its initial value is its reset.
  reg [7:0] count_q = 8'd0;
  reg [7:0] count_d;
  reg       rst_q   = 1'b1;
  reg       rst_d;

  always @* begin
    count_d = count_q;
    rst_d   = 1'b0;
    if (count_q != PorLast) begin
      count_d = count_q + 8'd1;
      rst_d   = 1'b1;
    end
  end

  always @(posedge clk_i) begin
    count_q <= count_d;
    rst_q   <= rst_d;
  end

  assign rst_o = rst_q;

endmodule

`default_nettype wire
