// SPDX-License-Identifier: MIT
// Index latch: on each filtered index rising edge, latch count, overflow and direction, count the
// index pulses, and optionally home (preload the count at the first index after arming).
//
// Synchronous to sysclk (the stock firmware clocks the latch on the index line itself); the
// latched values are the register values of the edge's cycle (docs/rtl.md, section 4).
`default_nettype none

module enc_index (
  input  wire        clk_i,
  input  wire        rst_i,
  input  wire        idx_rise_i,    // filtered index rising edge (armed)
  input  wire [23:0] count_i,       // current count, overflow and direction registers
  input  wire        ovf_i,
  input  wire        dir_i,
  // INDEX_STATUS write
  input  wire        ctrl_we_i,     // INDEX_STATUS written this cycle
  input  wire        arm_i,         // its bit 8: arm homing (1) or disarm (0)
  input  wire        clear_i,       // its bit 0 (already gated by ctrl_we_i): clear
  // homing request to enc_quadrature (combinational, this cycle)
  output wire        home_load_o,
  // state
  output wire [23:0] latch_count_o,
  output wire        latch_ovf_o,
  output wire        latch_dir_o,
  output wire [3:0]  idx_cnt_o,
  output wire        idx_valid_o,
  output wire        home_armed_o,
  output wire        homed_o
);

  reg [23:0] latch_count_q, latch_count_d;
  reg        latch_ovf_q, latch_ovf_d;
  reg        latch_dir_q, latch_dir_d;
  reg [3:0]  idx_cnt_q, idx_cnt_d;
  reg        idx_valid_q, idx_valid_d;
  reg        home_armed_q, home_armed_d;
  reg        homed_q, homed_d;

  always @* begin
    latch_count_d = latch_count_q;
    latch_ovf_d   = latch_ovf_q;
    latch_dir_d   = latch_dir_q;
    idx_cnt_d     = idx_cnt_q;
    idx_valid_d   = idx_valid_q;
    home_armed_d  = home_armed_q;
    homed_d       = homed_q;

    if (idx_rise_i) begin
      latch_count_d = count_i;
      latch_ovf_d   = ovf_i;
      latch_dir_d   = dir_i;
      idx_cnt_d     = idx_cnt_q + 4'd1;
      idx_valid_d   = 1'b1;
      if (home_armed_q) begin
        home_armed_d = 1'b0;
        homed_d      = 1'b1;
      end
    end

    if (ctrl_we_i) begin
      home_armed_d = arm_i;
    end
    if (clear_i) begin
      idx_cnt_d   = 4'd0;
      idx_valid_d = 1'b0;
      homed_d     = 1'b0;
    end
  end

  always @(posedge clk_i) begin
    if (rst_i) begin
      latch_count_q <= 24'd0;
      latch_ovf_q   <= 1'b0;
      latch_dir_q   <= 1'b0;
      idx_cnt_q     <= 4'd0;
      idx_valid_q   <= 1'b0;
      home_armed_q  <= 1'b0;
      homed_q       <= 1'b0;
    end else begin
      latch_count_q <= latch_count_d;
      latch_ovf_q   <= latch_ovf_d;
      latch_dir_q   <= latch_dir_d;
      idx_cnt_q     <= idx_cnt_d;
      idx_valid_q   <= idx_valid_d;
      home_armed_q  <= home_armed_d;
      homed_q       <= homed_d;
    end
  end

  assign home_load_o   = idx_rise_i & home_armed_q;
  assign latch_count_o = latch_count_q;
  assign latch_ovf_o   = latch_ovf_q;
  assign latch_dir_o   = latch_dir_q;
  assign idx_cnt_o     = idx_cnt_q;
  assign idx_valid_o   = idx_valid_q;
  assign home_armed_o  = home_armed_q;
  assign homed_o       = homed_q;

endmodule

`default_nettype wire
