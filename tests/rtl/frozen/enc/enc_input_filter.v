// SPDX-License-Identifier: MIT
// Encoder input conditioning: two-flop synchronizer and an N-sample debounce filter.
//
// The output changes only when Len consecutive synchronized samples agree; a pulse shorter than
// Len cycles never reaches it. A lasting change of raw_i reaches filt_o Len+2 edges after it is
// first sampled (docs/rtl.md, section 1).
`default_nettype none

module enc_input_filter #(
  parameter integer Len = 9  // debounce length in sysclk samples (at least 2)
) (
  input  wire clk_i,
  input  wire rst_i,
  input  wire raw_i,   // asynchronous encoder line
  output wire filt_o   // synchronized, debounced level
);

  reg          s1_q, s2_q;
  reg [Len-1:0] hist_q, hist_d;
  reg          filt_q, filt_d;

  always @* begin
    hist_d = {hist_q[Len-2:0], s2_q};
    filt_d = filt_q;
    if (&hist_q) begin
      filt_d = 1'b1;
    end else if (~|hist_q) begin
      filt_d = 1'b0;
    end
  end

  always @(posedge clk_i) begin
    if (rst_i) begin
      s1_q   <= 1'b0;
      s2_q   <= 1'b0;
      hist_q <= {Len{1'b0}};
      filt_q <= 1'b0;
    end else begin
      s1_q   <= raw_i;
      s2_q   <= s1_q;
      hist_q <= hist_d;
      filt_q <= filt_d;
    end
  end

  assign filt_o = filt_q;

endmodule

`default_nettype wire
