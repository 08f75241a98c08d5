// SPDX-License-Identifier: MIT
// Test top: one encoder channel (rtl/enc/enc_channel.v) with the bank's time base, showing every
// register view as a port after each edge, so that the channel-level tests compare all eight
// views with the reference model at every cycle. Not firmware: the board has the bank.
//
// The two write strobes map onto the channel's register bus as channel 1; the bank's bus carries
// one write per cycle, so a cycle must not set both (ENC_LOAD would win).
`default_nettype none

module enc_channel_top #(
  parameter integer DebounceLen      = 9,
  parameter integer IndexDebounceLen = 9
) (
  input  wire        clk_i,
  input  wire        rst_i,
  input  wire        enc_a_i,
  input  wire        enc_b_i,
  input  wire        enc_i_i,
  input  wire        load_i,          // ENC_LOAD write strobe
  input  wire [23:0] load_value_i,
  input  wire        ctrl_we_i,       // INDEX_STATUS write strobe
  input  wire        ctrl_arm_i,      // its data bit 8
  input  wire        ctrl_clear_i,    // its data bit 0
  output wire [31:0] enc_load_o,
  output wire [31:0] enc_data_o,
  output wire [31:0] period_o,
  output wire [31:0] qtr1_o,
  output wire [31:0] qtr5_o,
  output wire [31:0] run_o,
  output wire [31:0] index_latch_o,
  output wire [31:0] index_status_o
);

`include "enc_defs.vh"

  localparam integer MaxLen = (DebounceLen > IndexDebounceLen) ? DebounceLen : IndexDebounceLen;

  wire [26:0] now, quiet_unused;
  wire        sweep, armed;

  enc_timebase #(.ArmCycles(MaxLen + 4)) u_time (
    .clk_i   (clk_i),
    .rst_i   (rst_i),
    .skip_i  (27'd0),
    .now_o   (now),
    .sweep_o (sweep),
    .armed_o (armed),
    .quiet_o (quiet_unused)
  );

  wire [26:0] run_start;
  wire        run_sat, dir;
  wire [31:0] rdata_unused, snap_unused;

  enc_channel #(
    .Chan             (1),
    .DebounceLen      (DebounceLen),
    .IndexDebounceLen (IndexDebounceLen)
  ) u_chan (
    .clk_i          (clk_i),
    .rst_i          (rst_i),
    .work_i         (1'b1),
    .armed_i        (armed),
    .now_i          (now),
    .sweep_i        (sweep),
    .snap_i         (1'b0),
    .enc_a_i        (enc_a_i),
    .enc_b_i        (enc_b_i),
    .enc_i_i        (enc_i_i),
    .reg_wen_i      (load_i | ctrl_we_i),
    .reg_waddr_i    (load_i ? {4'd1, OffLoad} : {4'd1, OffIndexStatus}),
    .reg_wdata_i    (load_i ? load_value_i : {15'd0, ctrl_arm_i, 7'd0, ctrl_clear_i}),
    .reg_raddr_i    (8'd0),
    .snap_chan_i    (4'd0),
    .snap_field_i   (3'd0),
    .rdata_o        (rdata_unused),
    .snap_rdata_o   (snap_unused),
    .enc_load_o     (enc_load_o),
    .enc_data_o     (enc_data_o),
    .period_o       (period_o),
    .qtr1_o         (qtr1_o),
    .qtr5_o         (qtr5_o),
    .run_start_o    (run_start),
    .run_sat_o      (run_sat),
    .dir_o          (dir),
    .index_latch_o  (index_latch_o),
    .index_status_o (index_status_o)
  );

  // RUN as read between this edge and the next: the time base shows the next edge's time.
  assign run_o = enc_run_view(now, run_start, run_sat, dir);

endmodule

`default_nettype wire
