// SPDX-License-Identifier: MIT
// The portable board core: network core, board and network registers, the encoder bank, and
// the register fabric with the real-time block (docs/board.md). Board tops wrap it with pins and
// the Ethernet chip driver; simulators drive its byte streams directly.
//
// Real-time block (quadlets): 0 timestamp | 1 STATUS | 2 DIGIN | 3 temperature (0) |
//   4-11 ADC (0) | 12-19 ENC_DATA | 20-27 PERIOD | 28-35 QTR1 | 36-43 QTR5 | 44-51 RUN |
//   52-59 INDEX_LATCH | 60.. 0
`default_nettype none

module board_core #(
  parameter integer DebounceLen      = 9,  // encoder A/B debounce length
  parameter integer IndexDebounceLen = 9   // encoder index debounce length
) (
  input  wire        clk_i,
  input  wire        rst_i,
  input  wire [3:0]  board_id_i,
  // frames in / out (no FCS)
  input  wire [7:0]  s_rx_tdata,
  input  wire        s_rx_tvalid,
  output wire        s_rx_tready,
  input  wire        s_rx_tlast,
  input  wire        s_rx_tuser,
  output wire [7:0]  m_tx_tdata,
  output wire        m_tx_tvalid,
  input  wire        m_tx_tready,
  output wire        m_tx_tlast,
  // encoders
  input  wire [7:0]  enc_a_i,
  input  wire [7:0]  enc_b_i,
  input  wire [7:0]  enc_i_i,
  // chip driver status
  input  wire        eth_init_ok_i,
  input  wire        eth_link_i,
  // board state
  output wire        pwr_enable_o,
  output wire        relay_on_o,
  output wire [3:0]  amp_enable_o,
  output wire        wdog_timeout_o
);

  // ---- network ----
  wire        bus_we, bus_rt, snap, refresh, stat_rx, stat_tx, stat_fw, stat_fw_udp, assign_ip;
  wire [15:0] bus_waddr, bus_raddr;
  wire [31:0] bus_wdata, bus_rdata, new_ip, our_ip;
  wire [4:0]  stat_drop;
  wire [7:0]  drops;

  net_core u_net (
    .clk_i         (clk_i),
    .rst_i         (rst_i),
    .board_id_i    (board_id_i),
    .our_ip_i      (our_ip),
    .drops_i       (drops),
    .s_rx_tdata    (s_rx_tdata),
    .s_rx_tvalid   (s_rx_tvalid),
    .s_rx_tready   (s_rx_tready),
    .s_rx_tlast    (s_rx_tlast),
    .s_rx_tuser    (s_rx_tuser),
    .m_tx_tdata    (m_tx_tdata),
    .m_tx_tvalid   (m_tx_tvalid),
    .m_tx_tready   (m_tx_tready),
    .m_tx_tlast    (m_tx_tlast),
    .bus_we_o      (bus_we),
    .bus_waddr_o   (bus_waddr),
    .bus_wdata_o   (bus_wdata),
    .bus_raddr_o   (bus_raddr),
    .bus_rt_o      (bus_rt),
    .bus_rdata_i   (bus_rdata),
    .snap_o        (snap),
    .refresh_o     (refresh),
    .stat_rx_o     (stat_rx),
    .stat_drop_o   (stat_drop),
    .stat_tx_o     (stat_tx),
    .stat_fw_o     (stat_fw),
    .stat_fw_udp_o (stat_fw_udp),
    .assign_ip_o   (assign_ip),
    .new_ip_o      (new_ip)
  );

  // ---- address decode (main space: [15:12] = 0, [11:8] not decoded) ----
  wire w_main  = (bus_waddr[15:12] == 4'd0);
  wire w_board = w_main && (bus_waddr[7:4] == 4'd0);
  wire r_main  = (bus_raddr[15:12] == 4'd0);
  wire r_board = r_main && (bus_raddr[7:4] == 4'd0);
  wire r_chan  = r_main && (bus_raddr[7:4] != 4'd0);

  // ---- registers ----
  wire [31:0] board_rdata, net_rdata, status, digin;
  wire        net_hit;

  board_regs u_board_regs (
    .clk_i          (clk_i),
    .rst_i          (rst_i),
    .board_id_i     (board_id_i),
    .enc_a_i        (enc_a_i),
    .enc_b_i        (enc_b_i),
    .enc_i_i        (enc_i_i),
    .we_i           (bus_we && w_board),
    .waddr_i        (bus_waddr[3:0]),
    .wdata_i        (bus_wdata),
    .refresh_i      (refresh),
    .raddr_i        (bus_raddr[3:0]),
    .rdata_o        (board_rdata),
    .status_o       (status),
    .digin_o        (digin),
    .pwr_enable_o   (pwr_enable_o),
    .relay_on_o     (relay_on_o),
    .amp_enable_o   (amp_enable_o),
    .wdog_timeout_o (wdog_timeout_o)
  );

  net_regs u_net_regs (
    .clk_i         (clk_i),
    .rst_i         (rst_i),
    .eth_init_ok_i (eth_init_ok_i),
    .eth_link_i    (eth_link_i),
    .stat_rx_i     (stat_rx),
    .stat_drop_i   (stat_drop),
    .stat_tx_i     (stat_tx),
    .stat_fw_i     (stat_fw),
    .stat_fw_udp_i (stat_fw_udp),
    .assign_ip_i   (assign_ip),
    .new_ip_i      (new_ip),
    .we_i          (bus_we),
    .waddr_i       (bus_waddr),
    .wdata_i       (bus_wdata),
    .raddr_i       (bus_raddr),
    .rdata_o       (net_rdata),
    .hit_o         (net_hit),
    .our_ip_o      (our_ip),
    .drops_o       (drops)
  );

  // ---- encoders ----
  wire [31:0] enc_rdata, enc_snap_rdata;
  wire [5:0]  rt_enc_idx = bus_raddr[5:0] - 6'd12;  // used for quadlets 12..59 only

  enc_bank #(
    .NumEnc           (8),
    .DebounceLen      (DebounceLen),
    .IndexDebounceLen (IndexDebounceLen)
  ) u_enc (
    .clk_i        (clk_i),
    .rst_i        (rst_i),
    .enc_a_i      (enc_a_i),
    .enc_b_i      (enc_b_i),
    .enc_i_i      (enc_i_i),
    .reg_wen_i    (bus_we && w_main && (bus_waddr[7:4] != 4'd0)),
    .reg_waddr_i  (bus_waddr[7:0]),
    .reg_wdata_i  (bus_wdata),
    .reg_raddr_i  (bus_raddr[7:0]),
    .reg_rdata_o  (enc_rdata),
    .snap_i       (snap),
    .snap_raddr_i (rt_enc_idx),
    .snap_rdata_o (enc_snap_rdata)
  );

  // ---- real-time sample: timestamp and board words, taken with the encoder snapshot ----
  reg [31:0] ts_cnt_q, ts_cnt_d;
  reg [31:0] ts_snap_q, ts_snap_d;
  reg [31:0] status_snap_q, status_snap_d;
  reg [31:0] digin_snap_q, digin_snap_d;

  always @* begin
    ts_cnt_d      = (ts_cnt_q == 32'hFFFFFFFF) ? ts_cnt_q : ts_cnt_q + 32'd1;
    ts_snap_d     = ts_snap_q;
    status_snap_d = status_snap_q;
    digin_snap_d  = digin_snap_q;
    if (snap) begin
      ts_snap_d     = ts_cnt_q;
      ts_cnt_d      = 32'd0;
      status_snap_d = status;
      digin_snap_d  = digin;
    end
  end

  // ---- read fabric: data one edge after the address ----
  reg [31:0] other_q, other_d;   // registered data of everything but the encoder bank
  reg        use_enc_q, use_enc_d, use_snap_q, use_snap_d;

  always @* begin
    other_d    = 32'd0;
    use_enc_d  = 1'b0;
    use_snap_d = 1'b0;
    if (bus_rt) begin
      if (bus_raddr == 16'd0)      other_d = ts_snap_q;
      else if (bus_raddr == 16'd1) other_d = status_snap_q;
      else if (bus_raddr == 16'd2) other_d = digin_snap_q;
      else if (bus_raddr >= 16'd12 && bus_raddr < 16'd60) use_snap_d = 1'b1;
    end else if (r_chan) begin
      use_enc_d = 1'b1;
    end else if (net_hit) begin
      other_d = net_rdata;
    end else if (r_board) begin
      other_d = board_rdata;
    end
  end

  always @(posedge clk_i) begin
    if (rst_i) begin
      ts_cnt_q      <= 32'd0;
      ts_snap_q     <= 32'd0;
      status_snap_q <= 32'd0;
      digin_snap_q  <= 32'd0;
      other_q       <= 32'd0;
      use_enc_q     <= 1'b0;
      use_snap_q    <= 1'b0;
    end else begin
      ts_cnt_q      <= ts_cnt_d;
      ts_snap_q     <= ts_snap_d;
      status_snap_q <= status_snap_d;
      digin_snap_q  <= digin_snap_d;
      other_q       <= other_d;
      use_enc_q     <= use_enc_d;
      use_snap_q    <= use_snap_d;
    end
  end

  assign bus_rdata = use_enc_q ? enc_rdata : use_snap_q ? enc_snap_rdata : other_q;

endmodule

`default_nettype wire
