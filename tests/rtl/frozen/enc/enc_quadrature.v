// SPDX-License-Identifier: MIT
// x4 quadrature position: 24-bit count with sticky overflow, preload, illegal-transition errors.
//
// The count moves in the direction of the current edge (dir_now_i), not the previous one, so the
// first edge after a reversal counts the right way. Priority: preload write, homing preload at an
// index edge, then the edge itself (docs/rtl.md, section 3).
`default_nettype none

module enc_quadrature (
  input  wire        clk_i,
  input  wire        rst_i,
  // decoded events of this cycle (from enc_channel)
  input  wire        legal_i,       // exactly one of A, B changed
  input  wire        illegal_i,     // both changed
  input  wire        dir_now_i,     // direction of this edge, 1 = A leads B = up
  // preload
  input  wire        load_i,        // ENC_LOAD write strobe
  input  wire [23:0] load_value_i,
  input  wire        home_load_i,   // homing: load the preload register now
  // INDEX_STATUS clear
  input  wire        clear_i,
  // state
  output wire [23:0] count_o,
  output wire        ovf_o,
  output wire        dir_o,
  output wire [23:0] preload_o,
  output wire        err_flag_o,
  output wire [15:0] err_cnt_o
);

  localparam [23:0] MidRange = 24'h800000;

  reg [23:0] count_q, count_d;
  reg        ovf_q, ovf_d;
  reg        dir_q, dir_d;
  reg [23:0] preload_q, preload_d;
  reg        err_flag_q, err_flag_d;
  reg [15:0] err_cnt_q, err_cnt_d;

  always @* begin
    count_d    = count_q;
    ovf_d      = ovf_q;
    dir_d      = dir_q;
    preload_d  = preload_q;
    err_flag_d = err_flag_q;
    err_cnt_d  = err_cnt_q;

    if (legal_i) begin
      dir_d = dir_now_i;
    end

    if (load_i) begin
      count_d   = load_value_i;
      ovf_d     = 1'b0;
      preload_d = load_value_i;
    end else if (home_load_i) begin
      count_d = preload_q;
      ovf_d   = 1'b0;
    end else if (legal_i) begin
      if (dir_now_i) begin
        count_d = count_q + 24'd1;
        if (count_q == 24'hFFFFFF) begin
          ovf_d = 1'b1;
        end
      end else begin
        count_d = count_q - 24'd1;
        if (count_q == 24'h000000) begin
          ovf_d = 1'b1;
        end
      end
    end

    if (clear_i) begin
      err_flag_d = 1'b0;
      err_cnt_d  = 16'd0;
    end else if (illegal_i) begin
      err_flag_d = 1'b1;
      if (err_cnt_q != 16'hFFFF) begin
        err_cnt_d = err_cnt_q + 16'd1;
      end
    end
  end

  always @(posedge clk_i) begin
    if (rst_i) begin
      count_q    <= MidRange;
      ovf_q      <= 1'b0;
      dir_q      <= 1'b0;
      preload_q  <= MidRange;
      err_flag_q <= 1'b0;
      err_cnt_q  <= 16'd0;
    end else begin
      count_q    <= count_d;
      ovf_q      <= ovf_d;
      dir_q      <= dir_d;
      preload_q  <= preload_d;
      err_flag_q <= err_flag_d;
      err_cnt_q  <= err_cnt_d;
    end
  end

  assign count_o    = count_q;
  assign ovf_o      = ovf_q;
  assign dir_o      = dir_q;
  assign preload_o  = preload_q;
  assign err_flag_o = err_flag_q;
  assign err_cnt_o  = err_cnt_q;

endmodule

`default_nettype wire
