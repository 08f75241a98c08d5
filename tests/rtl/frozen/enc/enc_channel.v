// SPDX-License-Identifier: MIT
// One encoder channel: input filters, edge decode, x4 count, index latch and edge timing.
//
// The register views of the channel (docs/rtl.md, section 6) are combinational outputs of
// registers; enc_bank muxes and snapshots them.
`default_nettype none

module enc_channel #(
  parameter integer DebounceLen      = 9,  // A/B debounce length (sysclk samples)
  parameter integer IndexDebounceLen = 9   // index debounce length (sysclk samples)
) (
  input  wire        clk_i,
  input  wire        rst_i,
  // encoder lines (asynchronous)
  input  wire        enc_a_i,
  input  wire        enc_b_i,
  input  wire        enc_i_i,
  // register writes
  input  wire        load_i,         // ENC_LOAD write strobe
  input  wire [23:0] load_value_i,
  input  wire        ctrl_we_i,      // INDEX_STATUS write strobe
  input  wire        ctrl_arm_i,     // its data bit 8: arm homing
  input  wire        ctrl_clear_i,   // its data bit 0: clear index count, errors, homed
  // register views
  output wire [31:0] enc_load_o,
  output wire [31:0] enc_data_o,
  output wire [31:0] period_o,
  output wire [31:0] qtr1_o,
  output wire [31:0] qtr5_o,
  output wire [31:0] run_o,
  output wire [31:0] index_latch_o,
  output wire [31:0] index_status_o
);

  localparam integer MaxLen    = (DebounceLen > IndexDebounceLen) ? DebounceLen : IndexDebounceLen;
  localparam integer ArmCycles = MaxLen + 4;
  localparam integer ArmBits   = $clog2(ArmCycles + 1);
  localparam [ArmBits-1:0] ArmDone = ArmCycles[ArmBits-1:0];

  // ---- filtered lines ----
  wire a_f, b_f, i_f;

  enc_input_filter #(.Len(DebounceLen)) u_filter_a (
    .clk_i(clk_i), .rst_i(rst_i), .raw_i(enc_a_i), .filt_o(a_f));
  enc_input_filter #(.Len(DebounceLen)) u_filter_b (
    .clk_i(clk_i), .rst_i(rst_i), .raw_i(enc_b_i), .filt_o(b_f));
  enc_input_filter #(.Len(IndexDebounceLen)) u_filter_i (
    .clk_i(clk_i), .rst_i(rst_i), .raw_i(enc_i_i), .filt_o(i_f));

  // ---- previous sample and arming ----
  reg               a_p_q, b_p_q, i_p_q;
  reg [ArmBits-1:0] arm_q, arm_d;

  wire armed = (arm_q == ArmDone);

  always @* begin
    arm_d = arm_q;
    if (!armed) begin
      arm_d = arm_q + {{(ArmBits-1){1'b0}}, 1'b1};
    end
  end

  always @(posedge clk_i) begin
    if (rst_i) begin
      a_p_q <= 1'b0;
      b_p_q <= 1'b0;
      i_p_q <= 1'b0;
      arm_q <= {ArmBits{1'b0}};
    end else begin
      a_p_q <= a_f;
      b_p_q <= b_f;
      i_p_q <= i_f;
      arm_q <= arm_d;
    end
  end

  // ---- edge decode (combinational) ----
  wire       ch_a     = a_f ^ a_p_q;
  wire       ch_b     = b_f ^ b_p_q;
  wire       event_w  = armed & (ch_a | ch_b);
  wire       legal    = armed & (ch_a ^ ch_b);
  wire       illegal  = armed & ch_a & ch_b;
  wire       dir_now  = a_f ^ b_p_q;
  wire [3:0] mask     = {4{armed}} & {ch_a & a_f, ch_b & b_f, ch_a & ~a_f, ch_b & ~b_f};
  wire       idx_rise = armed & i_f & ~i_p_q;
  wire       clear    = ctrl_we_i & ctrl_clear_i;

  // ---- count ----
  wire [23:0] count, preload;
  wire        ovf, dir, err_flag, home_load;
  wire [15:0] err_cnt;

  enc_quadrature u_quadrature (
    .clk_i        (clk_i),
    .rst_i        (rst_i),
    .legal_i      (legal),
    .illegal_i    (illegal),
    .dir_now_i    (dir_now),
    .load_i       (load_i),
    .load_value_i (load_value_i),
    .home_load_i  (home_load),
    .clear_i      (clear),
    .count_o      (count),
    .ovf_o        (ovf),
    .dir_o        (dir),
    .preload_o    (preload),
    .err_flag_o   (err_flag),
    .err_cnt_o    (err_cnt)
  );

  // ---- index ----
  wire [23:0] latch_count;
  wire        latch_ovf, latch_dir, idx_valid, home_armed, homed;
  wire [3:0]  idx_cnt;

  enc_index u_index (
    .clk_i         (clk_i),
    .rst_i         (rst_i),
    .idx_rise_i    (idx_rise),
    .count_i       (count),
    .ovf_i         (ovf),
    .dir_i         (dir),
    .ctrl_we_i     (ctrl_we_i),
    .arm_i         (ctrl_arm_i),
    .clear_i       (clear),
    .home_load_o   (home_load),
    .latch_count_o (latch_count),
    .latch_ovf_o   (latch_ovf),
    .latch_dir_o   (latch_dir),
    .idx_cnt_o     (idx_cnt),
    .idx_valid_o   (idx_valid),
    .home_armed_o  (home_armed),
    .homed_o       (homed)
  );

  // ---- edge timing ----
  enc_period u_period (
    .clk_i     (clk_i),
    .rst_i     (rst_i),
    .event_i   (event_w),
    .illegal_i (illegal),
    .ev_dir_i  (legal ? dir_now : dir),
    .mask_i    (mask),
    .dir_i     (dir),
    .period_o  (period_o),
    .qtr1_o    (qtr1_o),
    .qtr5_o    (qtr5_o),
    .run_o     (run_o)
  );

  // ---- register views ----
  assign enc_load_o     = {8'd0, preload};
  assign enc_data_o     = {7'd0, ovf, count};
  assign index_latch_o  = {idx_cnt, 2'b00, latch_dir, latch_ovf, latch_count};
  assign index_status_o = {err_cnt, err_flag, 5'd0, homed, home_armed, i_f, b_f, a_f,
                           idx_valid, idx_cnt};

endmodule

`default_nettype wire
