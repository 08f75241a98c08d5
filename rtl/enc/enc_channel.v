// SPDX-License-Identifier: MIT
// One encoder channel: synchronizers and debounce filters, edge decode, x4 count, index latch and
// edge timing (docs/rtl.md, "Encoder channel"), and the channel's part of the real-time snapshot.
//
// Written for simulation speed without changing behaviour (docs/rtl.md, "Simulation speed"):
// - one clocked process; every register has exactly one non-blocking assignment, its next value
//   (reset included) computed in blocking temporaries first;
// - the process does nothing unless the bank says the state may change (work_i): the bank knows
//   when every line has been stable long enough for the filters to be settled, and the next state
//   of a settled channel with no write is its current state;
// - the register views are registers: PERIOD is computed when the queue moves, the quarter-cycle
//   queue is stored in QTR format, and RUN comes from the bank's shared time base (enc_defs.vh).
`default_nettype none

module enc_channel #(
  parameter integer Chan             = 1,  // channel number 1..15 (register address [7:4])
  parameter integer DebounceLen      = 9,  // A/B debounce length (sysclk samples, at least 2)
  parameter integer IndexDebounceLen = 9   // index debounce length (sysclk samples, at least 2)
) (
  input  wire        clk_i,
  input  wire        rst_i,
  // from the bank
  input  wire        work_i,          // some channel's state may change at this edge
  input  wire        armed_i,         // event detection enabled (the filters have filled)
  input  wire [26:0] now_i,           // shared time of this edge
  input  wire        sweep_i,         // RUN saturation sweep at this edge
  input  wire        snap_i,          // take the real-time snapshot at this edge
  // encoder lines (asynchronous)
  input  wire        enc_a_i,
  input  wire        enc_b_i,
  input  wire        enc_i_i,
  // register bus (every channel sees all of it and decodes its own address)
  input  wire        reg_wen_i,
  input  wire [7:0]  reg_waddr_i,
  input  wire [23:0] reg_wdata_i,     // ENC_LOAD value; INDEX_STATUS bit 8 arm, bit 0 clear
  input  wire [7:0]  reg_raddr_i,
  input  wire [3:0]  snap_chan_i,     // snapshot read address: channel 1..15 (0: none) ...
  input  wire [2:0]  snap_field_i,    // ... and field (0 ENC_DATA .. 5 INDEX_LATCH)
  // read data: the words read at the last edge at which this channel was addressed (the bank
  // selects the channel addressed at the last edge)
  output wire [31:0] rdata_o,
  output wire [31:0] snap_rdata_o,
  // register views, for a channel-level test top (RUN: from run_start_o, run_sat_o and dir_o,
  // enc_defs.vh); the bank reads through the chains above
  output wire [31:0] enc_load_o,
  output wire [31:0] enc_data_o,
  output wire [31:0] period_o,
  output wire [31:0] qtr1_o,
  output wire [31:0] qtr5_o,
  output wire [26:0] run_start_o,
  output wire        run_sat_o,
  output wire        dir_o,
  output wire [31:0] index_latch_o,
  output wire [31:0] index_status_o
);

`include "enc_defs.vh"

  localparam [3:0]  ChanAddr   = Chan[3:0];
  localparam [23:0] MidRange   = 24'h800000;
  localparam [31:0] QtrReset   = {1'b1, 1'b0, 4'b0000, Max26};  // 0x83FFFFFF
  localparam [31:0] PeriodReset = 32'h8BFFFFFF;                  // ovf, partial, Max26
  localparam [27:0] Sum3Reset   = 28'hBFFFFFD;                   // 3 * Max26
  localparam integer MaxLen = (DebounceLen > IndexDebounceLen) ? DebounceLen : IndexDebounceLen;
  // Edges of stable lines after which the filters and the previous-sample register are settled.
  localparam integer SettleEdges = MaxLen + 3;
  localparam integer StableBits  = $clog2(SettleEdges + 1);
  localparam [StableBits-1:0] StableDone = SettleEdges[StableBits-1:0];

  // ---- registers ----
  // lines as {index, B, A}
  reg [2:0]                  sync1_q, sync2_q;      // two-flop synchronizer
  reg [DebounceLen-1:0]      hist_a_q, hist_b_q;    // debounce histories
  reg [IndexDebounceLen-1:0] hist_i_q;
  reg [2:0]                  filt_q;                // filtered levels
  reg [2:0]                  prev_q;                // filtered levels of the previous edge
  reg [StableBits-1:0]       stable_q;              // edges since the lines last changed
  // count
  reg [23:0] count_q, preload_q;
  reg        ovf_q, dir_q, err_flag_q;
  reg [15:0] err_cnt_q;
  // index
  reg [23:0] latch_count_q;
  reg        latch_ovf_q, latch_dir_q, idx_valid_q, home_armed_q, homed_q;
  reg [3:0]  idx_cnt_q;
  // edge timing: the queue q1..q5 in QTR format, the error flags of q1..q4, PERIOD
  reg [31:0] qtr1_q, qtr2_q, qtr3_q, qtr4_q, qtr5_q;
  reg [3:0]  qerr_q;
  reg [2:0]  ev_cnt_q;
  reg [31:0] period_q;
  reg [27:0] sum3_q;    // q1 + q2 + q3: the next event's PERIOD sum is its quarter plus this
  reg [26:0] run_start_q;
  reg        run_sat_q;
  // read data of the last edge at which this channel was addressed
  reg [31:0] rd_q, snap_rd_q;
  // snapshot
  reg [31:0] snap_data_q, snap_period_q, snap_qtr1_q, snap_qtr5_q, snap_run_q, snap_latch_q;

  // ---- views (docs/rtl.md section 6), as functions of the registers so that simulation builds
  // them only where they are read ----
  function [31:0] data_view;
    input        ovf;
    input [23:0] count;
    data_view = {7'd0, ovf, count};
  endfunction

  function [31:0] latch_view;
    input [3:0]  idx_cnt;
    input        dir;
    input        ovf;
    input [23:0] count;
    latch_view = {idx_cnt, 2'b00, dir, ovf, count};
  endfunction

  function [31:0] status_view;
    input [15:0] err_cnt;
    input        err_flag, homed, home_armed;
    input [2:0]  filt;      // {index, B, A}
    input        idx_valid;
    input [3:0]  idx_cnt;
    status_view = {err_cnt, err_flag, 5'd0, homed, home_armed, filt, idx_valid, idx_cnt};
  endfunction

  // PERIOD of a queue, from the sum of q1..q4 (28 bits, saturated here), the overflow flags of
  // q1..q4, the directions of q1..q5 and the error flags of q1..q4.
  function [31:0] period_view;
    input [27:0] sum;
    input [3:0]  ovf;
    input [4:0]  dirs;
    input [3:0]  err;
    input [2:0]  ev_cnt;
    reg          big;
    begin
      big  = (sum > {2'b00, Max26});
      period_view = {big | (|ovf),                 // overflow
                     dirs[0],                      // direction of q1
                     ~((&dirs) | ~(|dirs)),        // direction changed in q1..q5
                     |err,                         // error in q1..q4
                     ev_cnt != 3'd5,               // partial
                     1'b0,
                     big ? Max26 : sum[25:0]};
    end
  endfunction

  always @(posedge clk_i) begin : p_chan
    reg [2:0]                  sync1_d, sync2_d, filt_d, prev_d;
    reg [DebounceLen-1:0]      hist_a_d, hist_b_d;
    reg [IndexDebounceLen-1:0] hist_i_d;
    reg [23:0]                 count_d, preload_d, latch_count_d;
    reg                        ovf_d, dir_d, err_flag_d, latch_ovf_d, latch_dir_d;
    reg                        idx_valid_d, home_armed_d, homed_d, run_sat_d;
    reg [15:0]                 err_cnt_d;
    reg [3:0]                  idx_cnt_d, qerr_d;
    reg [31:0]                 qtr1_d, qtr2_d, qtr3_d, qtr4_d, qtr5_d, period_d;
    reg [27:0]                 sum4, sum3_d;
    reg [2:0]                  ev_cnt_d;
    reg [26:0]                 run_start_d, run_j;
    reg                        ch_a, ch_b, event_w, legal, illegal, dir_now, idx_rise, clear;
    reg                        home_load, run_ovf;
    reg [3:0]                  mask;
    reg [31:0]                 run_view, rd_d, snap_rd_d;
    reg                        wsel, load, ctrl_we, moved;
    reg [StableBits-1:0]       stable_d;

    // ---- register read and snapshot read, of the state before this edge ----
    if (reg_raddr_i[7:4] == ChanAddr) begin
      case (reg_raddr_i[3:0])
        OffLoad:        rd_d = {8'd0, preload_q};
        OffData:        rd_d = data_view(ovf_q, count_q);
        OffPeriod:      rd_d = period_q;
        OffQtr1:        rd_d = qtr1_q;
        OffQtr5:        rd_d = qtr5_q;
        OffRun:         rd_d = enc_run_view(now_i, run_start_q, run_sat_q, dir_q);
        OffIndexLatch:  rd_d = latch_view(idx_cnt_q, latch_dir_q, latch_ovf_q, latch_count_q);
        OffIndexStatus: rd_d = status_view(err_cnt_q, err_flag_q, homed_q, home_armed_q, filt_q,
                                           idx_valid_q, idx_cnt_q);
        default:        rd_d = 32'd0;
      endcase
      rd_q <= rd_d;
    end
    if (snap_chan_i == ChanAddr) begin
      case (snap_field_i)
        3'd0:    snap_rd_d = snap_data_q;
        3'd1:    snap_rd_d = snap_period_q;
        3'd2:    snap_rd_d = snap_qtr1_q;
        3'd3:    snap_rd_d = snap_qtr5_q;
        3'd4:    snap_rd_d = snap_run_q;
        default: snap_rd_d = snap_latch_q;
      endcase
      snap_rd_q <= snap_rd_d;
    end

    // ---- snapshot: the views of this edge's state ----
    if (rst_i || snap_i) begin
      run_view = enc_run_view(now_i, run_start_q, run_sat_q, dir_q);
      snap_data_q   <= rst_i ? 32'd0 : data_view(ovf_q, count_q);
      snap_period_q <= rst_i ? 32'd0 : period_q;
      snap_qtr1_q   <= rst_i ? 32'd0 : qtr1_q;
      snap_qtr5_q   <= rst_i ? 32'd0 : qtr5_q;
      snap_run_q    <= rst_i ? 32'd0 : run_view;
      snap_latch_q  <= rst_i ? 32'd0 : latch_view(idx_cnt_q, latch_dir_q, latch_ovf_q,
                                                  latch_count_q);
    end

    // This channel's state can change only if its lines changed in the last SettleEdges edges, it
    // is written, it is not yet armed, or at a sweep; the bank's work_i is a faster first test.
    moved = 1'b0;
    wsel  = 1'b0;
    if (work_i) begin
      moved = ({enc_i_i, enc_b_i, enc_a_i} != sync1_q);
      wsel  = reg_wen_i & (reg_waddr_i[7:4] == ChanAddr);
    end
    if (rst_i || (work_i && (moved || stable_q != StableDone || wsel || !armed_i || sweep_i))) begin
      stable_d = stable_q;
      if (moved) begin
        stable_d = {StableBits{1'b0}};
      end else if (stable_q != StableDone) begin
        stable_d = stable_q + {{(StableBits-1){1'b0}}, 1'b1};
      end
      // ---- filters (docs/rtl.md section 1) ----
      sync1_d  = {enc_i_i, enc_b_i, enc_a_i};
      sync2_d  = sync1_q;
      hist_a_d = {hist_a_q[DebounceLen-2:0], sync2_q[0]};
      hist_b_d = {hist_b_q[DebounceLen-2:0], sync2_q[1]};
      hist_i_d = {hist_i_q[IndexDebounceLen-2:0], sync2_q[2]};
      filt_d   = filt_q;
      if (&hist_a_q) filt_d[0] = 1'b1; else if (~|hist_a_q) filt_d[0] = 1'b0;
      if (&hist_b_q) filt_d[1] = 1'b1; else if (~|hist_b_q) filt_d[1] = 1'b0;
      if (&hist_i_q) filt_d[2] = 1'b1; else if (~|hist_i_q) filt_d[2] = 1'b0;
      prev_d   = filt_q;

      // ---- edge decode (section 2) ----
      ch_a     = filt_q[0] ^ prev_q[0];
      ch_b     = filt_q[1] ^ prev_q[1];
      event_w  = armed_i & (ch_a | ch_b);
      legal    = armed_i & (ch_a ^ ch_b);
      illegal  = armed_i & ch_a & ch_b;
      dir_now  = filt_q[0] ^ prev_q[1];
      mask     = {4{armed_i}} & {ch_a & filt_q[0], ch_b & filt_q[1], ch_a & ~filt_q[0],
                                 ch_b & ~filt_q[1]};
      idx_rise = armed_i & filt_q[2] & ~prev_q[2];
      load     = wsel & (reg_waddr_i[3:0] == OffLoad);
      ctrl_we  = wsel & (reg_waddr_i[3:0] == OffIndexStatus);
      clear    = ctrl_we & reg_wdata_i[0];

      // ---- count (section 3) ----
      home_load  = idx_rise & home_armed_q;
      count_d    = count_q;
      ovf_d      = ovf_q;
      dir_d      = legal ? dir_now : dir_q;
      preload_d  = preload_q;
      err_flag_d = err_flag_q;
      err_cnt_d  = err_cnt_q;
      if (load) begin
        count_d   = reg_wdata_i;
        ovf_d     = 1'b0;
        preload_d = reg_wdata_i;
      end else if (home_load) begin
        count_d = preload_q;
        ovf_d   = 1'b0;
      end else if (legal) begin
        if (dir_now) begin
          count_d = count_q + 24'd1;
          if (count_q == 24'hFFFFFF) ovf_d = 1'b1;
        end else begin
          count_d = count_q - 24'd1;
          if (count_q == 24'h000000) ovf_d = 1'b1;
        end
      end
      if (clear) begin
        err_flag_d = 1'b0;
        err_cnt_d  = 16'd0;
      end else if (illegal) begin
        err_flag_d = 1'b1;
        if (err_cnt_q != 16'hFFFF) err_cnt_d = err_cnt_q + 16'd1;
      end

      // ---- index (section 4) ----
      latch_count_d = latch_count_q;
      latch_ovf_d   = latch_ovf_q;
      latch_dir_d   = latch_dir_q;
      idx_cnt_d     = idx_cnt_q;
      idx_valid_d   = idx_valid_q;
      home_armed_d  = home_armed_q;
      homed_d       = homed_q;
      if (idx_rise) begin
        latch_count_d = count_q;
        latch_ovf_d   = ovf_q;
        latch_dir_d   = dir_q;
        idx_cnt_d     = idx_cnt_q + 4'd1;
        idx_valid_d   = 1'b1;
        if (home_armed_q) begin
          home_armed_d = 1'b0;
          homed_d      = 1'b1;
        end
      end
      if (ctrl_we) home_armed_d = reg_wdata_i[8];
      if (clear) begin
        idx_cnt_d   = 4'd0;
        idx_valid_d = 1'b0;
        homed_d     = 1'b0;
      end

      // ---- edge timing (section 5) ----
      run_j       = now_i + ~run_start_q;  // edges since the last event, minus one
      run_ovf     = run_sat_q | run_j[26];
      qtr1_d      = qtr1_q;
      qtr2_d      = qtr2_q;
      qtr3_d      = qtr3_q;
      qtr4_d      = qtr4_q;
      qtr5_d      = qtr5_q;
      qerr_d      = qerr_q;
      ev_cnt_d    = ev_cnt_q;
      period_d    = period_q;
      sum3_d      = sum3_q;
      run_start_d = run_start_q;
      run_sat_d   = run_sat_q;
      if (event_w) begin
        qtr5_d      = qtr4_q;
        qtr4_d      = qtr3_q;
        qtr3_d      = qtr2_q;
        qtr2_d      = qtr1_q;
        qtr1_d      = {run_ovf, legal ? dir_now : dir_q, mask, run_ovf ? Max26 : run_j[25:0]};
        qerr_d      = {qerr_q[2:0], illegal};
        if (ev_cnt_q != 3'd5) ev_cnt_d = ev_cnt_q + 3'd1;
        sum4        = {2'b00, qtr1_d[25:0]} + sum3_q;           // q1..q4 after the shift
        sum3_d      = sum4 - {2'b00, qtr3_q[25:0]};            // q1..q3 after the shift
        period_d    = period_view(sum4, {qtr4_d[31], qtr3_d[31], qtr2_d[31], qtr1_d[31]},
                                  {qtr5_d[30], qtr4_d[30], qtr3_d[30], qtr2_d[30], qtr1_d[30]},
                                  qerr_d, ev_cnt_d);
        run_start_d = now_i;
        run_sat_d   = 1'b0;
      end else if (sweep_i) begin
        run_sat_d = run_ovf;
      end

      if (rst_i) begin
        stable_d      = {StableBits{1'b0}};
        sync1_d       = 3'd0;
        sync2_d       = 3'd0;
        hist_a_d      = {DebounceLen{1'b0}};
        hist_b_d      = {DebounceLen{1'b0}};
        hist_i_d      = {IndexDebounceLen{1'b0}};
        filt_d        = 3'd0;
        prev_d        = 3'd0;
        count_d       = MidRange;
        ovf_d         = 1'b0;
        dir_d         = 1'b0;
        preload_d     = MidRange;
        err_flag_d    = 1'b0;
        err_cnt_d     = 16'd0;
        latch_count_d = 24'd0;
        latch_ovf_d   = 1'b0;
        latch_dir_d   = 1'b0;
        idx_cnt_d     = 4'd0;
        idx_valid_d   = 1'b0;
        home_armed_d  = 1'b0;
        homed_d       = 1'b0;
        qtr1_d        = QtrReset;
        qtr2_d        = QtrReset;
        qtr3_d        = QtrReset;
        qtr4_d        = QtrReset;
        qtr5_d        = QtrReset;
        qerr_d        = 4'd0;
        ev_cnt_d      = 3'd0;
        period_d      = PeriodReset;
        sum3_d        = Sum3Reset;
        run_start_d   = {27{1'b1}};  // the edge before time 0 (the time base restarts at 0)
        run_sat_d     = 1'b0;
      end

      stable_q      <= stable_d;
      sync1_q       <= sync1_d;
      sync2_q       <= sync2_d;
      hist_a_q      <= hist_a_d;
      hist_b_q      <= hist_b_d;
      hist_i_q      <= hist_i_d;
      filt_q        <= filt_d;
      prev_q        <= prev_d;
      count_q       <= count_d;
      ovf_q         <= ovf_d;
      dir_q         <= dir_d;
      preload_q     <= preload_d;
      err_flag_q    <= err_flag_d;
      err_cnt_q     <= err_cnt_d;
      latch_count_q <= latch_count_d;
      latch_ovf_q   <= latch_ovf_d;
      latch_dir_q   <= latch_dir_d;
      idx_cnt_q     <= idx_cnt_d;
      idx_valid_q   <= idx_valid_d;
      home_armed_q  <= home_armed_d;
      homed_q       <= homed_d;
      qtr1_q        <= qtr1_d;
      qtr2_q        <= qtr2_d;
      qtr3_q        <= qtr3_d;
      qtr4_q        <= qtr4_d;
      qtr5_q        <= qtr5_d;
      qerr_q        <= qerr_d;
      ev_cnt_q      <= ev_cnt_d;
      period_q      <= period_d;
      sum3_q        <= sum3_d;
      run_start_q   <= run_start_d;
      run_sat_q     <= run_sat_d;
    end

  end

  assign rdata_o      = rd_q;
  assign snap_rdata_o = snap_rd_q;

  assign enc_load_o         = {8'd0, preload_q};
  assign enc_data_o         = data_view(ovf_q, count_q);
  assign period_o           = period_q;
  assign qtr1_o             = qtr1_q;
  assign qtr5_o             = qtr5_q;
  assign run_start_o        = run_start_q;
  assign run_sat_o          = run_sat_q;
  assign dir_o              = dir_q;
  assign index_latch_o      = latch_view(idx_cnt_q, latch_dir_q, latch_ovf_q, latch_count_q);
  assign index_status_o     = status_view(err_cnt_q, err_flag_q, homed_q, home_armed_q, filt_q,
                                          idx_valid_q, idx_cnt_q);

endmodule

`default_nettype wire
