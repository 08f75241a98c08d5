// SPDX-License-Identifier: MIT
// The network core: frames in, replies out, and a register bus master for the board
// (docs/board.md sections 2-6). Receive buffer and reply buffer are one block RAM each.
`default_nettype none

module net_core #(
  parameter integer HubQuery = 1,  // 1: a quadlet write to 0x1800 (the broadcast query) takes the snapshot
  parameter integer RtWriteQuads = 9  // real-time write group: NumEnc DAC quadlets + control (9 or 5)
) (
  input  wire         clk_i,
  input  wire         rst_i,
  input  wire [3:0]   board_id_i,
  input  wire [31:0]  our_ip_i,
  input  wire [7:0]   drops_i,
  // frames in / out
  input  wire [7:0]   s_rx_tdata,
  input  wire         s_rx_tvalid,
  output wire         s_rx_tready,
  input  wire         s_rx_tlast,
  input  wire         s_rx_tuser,
  output wire [7:0]   m_tx_tdata,
  output wire         m_tx_tvalid,
  input  wire         m_tx_tready,
  output wire         m_tx_tlast,
  // register bus master
  output wire         bus_we_o,
  output wire [15:0]  bus_waddr_o,
  output wire [31:0]  bus_wdata_o,
  output wire         bus_re_o,       // a read is issued (its data is used at the next edge)
  output wire [15:0]  bus_raddr_o,
  output wire         bus_rt_o,
  input  wire [31:0]  bus_rdata_i,
  // events
  output wire         snap_o,
  output wire         refresh_o,
  output wire         stat_rx_o,
  output wire [4:0]   stat_drop_o,
  output wire         stat_tx_o,
  output wire         stat_fw_o,
  output wire         stat_fw_udp_o,
  output wire         assign_ip_o,
  output wire [31:0]  new_ip_o,
  output wire         idle_o          // no frame in flight, nothing being sent
);

`include "net_defs.vh"

  // The board's MAC address, one place for the decision and the replies.
  wire [47:0] our_mac = {MacPrefix, board_id_i};

  wire         rx_enable, rx_done, rx_mac_err;
  wire         rxb_we, rxb_re;
  wire [10:0]  rxb_waddr, rxb_raddr;
  wire [7:0]   rxb_wdata, rxb_rdata;
  wire [11:0]  rx_len;
  wire [511:0] hdr;
  wire [15:0]  ip_sum, l4_sum, udp_sum, rx_time;
  wire         rx_busy;

  eth_rx u_rx (
    .clk_i       (clk_i),
    .rst_i       (rst_i),
    .s_rx_tdata  (s_rx_tdata),
    .s_rx_tvalid (s_rx_tvalid),
    .s_rx_tready (s_rx_tready),
    .s_rx_tlast  (s_rx_tlast),
    .s_rx_tuser  (s_rx_tuser),
    .enable_i    (rx_enable),
    .buf_we_o    (rxb_we),
    .buf_waddr_o (rxb_waddr),
    .buf_wdata_o (rxb_wdata),
    .done_o      (rx_done),
    .len_o       (rx_len),
    .mac_err_o   (rx_mac_err),
    .hdr_o       (hdr),
    .ip_sum_o    (ip_sum),
    .l4_sum_o    (l4_sum),
    .udp_sum_o   (udp_sum),
    .rx_time_o   (rx_time),
    .busy_o      (rx_busy)
  );

  byte_ram #(.AddrBits(11)) u_rx_buf (
    .clk_i   (clk_i),
    .re_i    (rxb_re),
    .we_i    (rxb_we),
    .waddr_i (rxb_waddr),
    .wdata_i (rxb_wdata),
    .raddr_i (rxb_raddr),
    .rdata_o (rxb_rdata)
  );

  wire [2:0]  action;
  wire [4:0]  drop;
  wire        assign_ip, via_udp;
  wire [31:0] new_ip;
  wire [10:0] fw_base;
  wire        is_fw;

  net_classify u_classify (
    .valid_i     (rx_done),
    .hdr_i       (hdr),
    .len_i       (rx_len),
    .mac_err_i   (rx_mac_err),
    .ip_sum_i    (ip_sum),
    .l4_sum_i    (l4_sum),
    .udp_sum_i   (udp_sum),
    .our_ip_i    (our_ip_i),
    .board_id_i  (board_id_i),
    .our_mac_i   (our_mac),
    .action_o    (action),
    .drop_o      (drop),
    .assign_ip_o (assign_ip),
    .new_ip_o    (new_ip),
    .via_udp_o   (via_udp),
    .fw_base_o   (fw_base),
    .is_fw_o     (is_fw)
  );

  wire        txb_we, tx_start, tx_busy, engine_idle;
  wire [10:0] txb_waddr, txb_raddr, tx_len;
  wire [7:0]  txb_wdata, txb_rdata;

  net_engine #(.HubQuery(HubQuery), .RtWriteQuads(RtWriteQuads)) u_engine (
    .clk_i         (clk_i),
    .rst_i         (rst_i),
    .board_id_i    (board_id_i),
    .our_mac_i     (our_mac),
    .our_ip_i      (our_ip_i),
    .drops_i       (drops_i),
    .rx_enable_o   (rx_enable),
    .rx_done_i     (rx_done),
    .hdr_i         (hdr),
    .rx_time_i     (rx_time),
    .action_i      (action),
    .drop_i        (drop),
    .assign_ip_i   (assign_ip),
    .new_ip_i      (new_ip),
    .via_udp_i     (via_udp),
    .fw_base_i     (fw_base),
    .is_fw_i       (is_fw),
    .rxb_re_o      (rxb_re),
    .rxb_raddr_o   (rxb_raddr),
    .rxb_rdata_i   (rxb_rdata),
    .txb_we_o      (txb_we),
    .txb_waddr_o   (txb_waddr),
    .txb_wdata_o   (txb_wdata),
    .tx_start_o    (tx_start),
    .tx_len_o      (tx_len),
    .tx_busy_i     (tx_busy),
    .bus_we_o      (bus_we_o),
    .bus_waddr_o   (bus_waddr_o),
    .bus_wdata_o   (bus_wdata_o),
    .bus_re_o      (bus_re_o),
    .bus_raddr_o   (bus_raddr_o),
    .bus_rt_o      (bus_rt_o),
    .bus_rdata_i   (bus_rdata_i),
    .snap_o        (snap_o),
    .refresh_o     (refresh_o),
    .stat_rx_o     (stat_rx_o),
    .stat_drop_o   (stat_drop_o),
    .stat_tx_o     (stat_tx_o),
    .stat_fw_o     (stat_fw_o),
    .stat_fw_udp_o (stat_fw_udp_o),
    .assign_ip_o   (assign_ip_o),
    .new_ip_o      (new_ip_o),
    .idle_o        (engine_idle)
  );

  byte_ram #(.AddrBits(11)) u_tx_buf (
    .clk_i   (clk_i),
    .re_i    (tx_busy),
    .we_i    (txb_we),
    .waddr_i (txb_waddr),
    .wdata_i (txb_wdata),
    .raddr_i (txb_raddr),
    .rdata_o (txb_rdata)
  );

  eth_tx u_tx (
    .clk_i       (clk_i),
    .rst_i       (rst_i),
    .start_i     (tx_start),
    .len_i       (tx_len),
    .busy_o      (tx_busy),
    .buf_raddr_o (txb_raddr),
    .buf_rdata_i (txb_rdata),
    .m_tx_tdata  (m_tx_tdata),
    .m_tx_tvalid (m_tx_tvalid),
    .m_tx_tready (m_tx_tready),
    .m_tx_tlast  (m_tx_tlast)
  );

  // Idle: the engine has nothing to do and nothing is being sent (the receiver is idle too, since
  // a frame is taken only while the engine is idle and its end wakes the engine).
  assign idle_o = engine_idle & ~tx_busy & ~rx_busy;

endmodule

`default_nettype wire
