// SPDX-License-Identifier: MIT
// FPGA1394 Rev 2.1 board logic: everything of the board top except the pads. Clock buffer, power-
// on reset, board-id synchronizer, KSZ8851 driver (ksz8851_if) and the portable core (board_core).
// The bidirectional SD bus is split here into sd_i / sd_o / sd_oe; fpga1394_top joins them at the
// pins. This is the module the Verilator tests drive (Verilator 5.006 cannot drive a top-level
// inout from C++: it ignores the outside value when the enable is low).
`default_nettype none

module fpga1394_board #(
  parameter integer InterfaceBoard = 0,        // 0: 8-channel board, 1: QLA (fpga1394_top)
  parameter integer EthResetCycles = 491520,   // KSZ8851 RSTn low: 10 ms of sysclk
  parameter integer EthWaitCycles  = 2097152,  // wait after the chip reset: 42.7 ms
  parameter integer PorCycles      = 16,       // FPGA power-on reset length
  parameter integer SimTiming      = 0         // 1: eth_short_timing_i is used (the Verilated model)
) (
  // ---- simulation only (SimTiming = 1): the KSZ8851's reset and wait shortened to 2000 and 3000
  // cycles, so that tests reach a set-up chip in thousands of cycles; ignored on the board ----
  input  wire        eth_short_timing_i,
  // ---- clock: clk1394 from the 1394 PHY, 49.152 MHz ----
  input  wire        clk1394_i,
  // ---- board id rotary switch (active low, pulled up) ----
  input  wire [3:0]  wenid_i,
  // ---- LED ----
  output wire        led_o,
  // ---- encoders on the IO2 header, channel k+1 on bit k ----
  input  wire [7:0]  enc_a_i,
  input  wire [7:0]  enc_b_i,
  input  wire [7:0]  enc_i_i,
  // ---- QLA home / positive / negative limit switches of axes 1-4 (QLA board only) ----
  input  wire [3:0]  sw_home_i,
  input  wire [3:0]  sw_pos_i,
  input  wire [3:0]  sw_neg_i,
  // ---- M25P16 configuration PROM ----
  output wire        prom_sclk_o,
  output wire        prom_mosi_o,
  input  wire        prom_miso_i,
  output wire        prom_cs_n_o,
  // ---- KSZ8851-16MLL ----
  output wire        eth_rst_n_o,
  output wire        eth_cs_n_o,
  output wire        eth_rd_n_o,
  output wire        eth_wr_n_o,
  output wire        eth_cmd_o,
  output wire        eth_8_n_o,
  input  wire        eth_irq_n_i,
  input  wire        eth_pme_i,
  input  wire [15:0] eth_sd_i,
  output wire [15:0] eth_sd_o,
  output wire        eth_sd_oe_o
);

  // Clock buffer: a plain wire. Both yosys (synth_xilinx clkbufmap) and ISE XST put a BUFG on a
  // clock net driven by a pin, so no vendor primitive is needed here (and Verilator stays happy).
  wire clk = clk1394_i;

  wire rst;
  fpga1394_reset #(
    .PorCycles (PorCycles)
  ) u_reset (
    .clk_i (clk),
    .rst_o (rst)
  );

  // Board id = ~wenid, synchronized (the switch can turn at any time).
  reg [3:0] wenid_meta_q, wenid_q;
  always @(posedge clk) begin
    wenid_meta_q <= wenid_i;
    wenid_q      <= wenid_meta_q;
  end
  wire [3:0] board_id = ~wenid_q;

  wire [7:0] rx_tdata;
  wire       rx_tvalid, rx_tready, rx_tlast, rx_tuser;
  wire [7:0] tx_tdata;
  wire       tx_tvalid, tx_tready, tx_tlast;
  wire       eth_init_ok /*verilator public_flat_rd*/;
  wire       eth_link /*verilator public_flat_rd*/;

  ksz8851_if #(
    .ResetCycles (EthResetCycles),
    .WaitCycles  (EthWaitCycles),
    .ShortTiming (SimTiming)
  ) u_eth (
    .clk_i       (clk),
    .rst_i       (rst),
    .short_timing_i (eth_short_timing_i),
    .board_id_i  (board_id),
    .m_rx_tdata  (rx_tdata),
    .m_rx_tvalid (rx_tvalid),
    .m_rx_tready (rx_tready),
    .m_rx_tlast  (rx_tlast),
    .m_rx_tuser  (rx_tuser),
    .s_tx_tdata  (tx_tdata),
    .s_tx_tvalid (tx_tvalid),
    .s_tx_tready (tx_tready),
    .s_tx_tlast  (tx_tlast),
    .init_ok_o   (eth_init_ok),
    .link_o      (eth_link),
    .eth_rst_n_o (eth_rst_n_o),
    .eth_cs_n_o  (eth_cs_n_o),
    .eth_rd_n_o  (eth_rd_n_o),
    .eth_wr_n_o  (eth_wr_n_o),
    .eth_cmd_o   (eth_cmd_o),
    .eth_sd_o    (eth_sd_o),
    .eth_sd_oe_o (eth_sd_oe_o),
    .eth_sd_i    (eth_sd_i),
    .eth_irq_n_i (eth_irq_n_i)
  );

  wire       pwr_enable;
  wire       relay_on;     // relay, amplifiers, watchdog: registers only; the pins are held off
  wire [3:0] amp_enable;
  wire       wdog_timeout;
  wire       settled;      // quiet-cycle skipping is for simulation only: one edge per clock here
  wire [26:0] quiet;

  // The variant decides the channel count and the hardware version the stock host sees:
  // "DQLA" (8 encoders) for petmoco's board, "QLA1" (4 encoders, Rev 7 QLA block) for a QLA.
  localparam integer NumEnc    = (InterfaceBoard == 1) ? 4 : 8;
  localparam [31:0]  HwVersion = (InterfaceBoard == 1) ? 32'h514C4131 : 32'h44514C41;

  board_core #(
    .NumEnc    (NumEnc),
    .HwVersion (HwVersion),
    // The PROM interface in both variants (flashing over Ethernet, docs/prom.md). The broadcast
    // read only on the QLA build: the stock host's -br takes only 4-axis Rev 7 boards, and the
    // 8-channel build has no room for it within its LUT budget (docs/board_top.md, "Not done").
    .HubRead   (InterfaceBoard == 1 ? 1 : 0),
    .PromIf    (1)
  ) u_core (
    .clk_i          (clk),
    .rst_i          (rst),
    .skip_i         (27'd0),
    .settled_o      (settled),
    .quiet_o        (quiet),
    .board_id_i     (board_id),
    .s_rx_tdata     (rx_tdata),
    .s_rx_tvalid    (rx_tvalid),
    .s_rx_tready    (rx_tready),
    .s_rx_tlast     (rx_tlast),
    .s_rx_tuser     (rx_tuser),
    .m_tx_tdata     (tx_tdata),
    .m_tx_tvalid    (tx_tvalid),
    .m_tx_tready    (tx_tready),
    .m_tx_tlast     (tx_tlast),
    .enc_a_i        (enc_a_i),
    .enc_b_i        (enc_b_i),
    .enc_i_i        (enc_i_i),
    .sw_i           ({sw_neg_i, sw_pos_i, sw_home_i}),
    .prom_sclk_o    (prom_sclk_o),
    .prom_mosi_o    (prom_mosi_o),
    .prom_cs_n_o    (prom_cs_n_o),
    .prom_miso_i    (prom_miso_i),
    .eth_init_ok_i  (eth_init_ok),
    .eth_link_i     (eth_link),
    .pwr_enable_o   (pwr_enable),
    .relay_on_o     (relay_on),
    .amp_enable_o   (amp_enable),
    .wdog_timeout_o (wdog_timeout)
  );

  assign led_o     = pwr_enable;
  assign eth_8_n_o = 1'b1;  // 16-bit bus mode

  // The PME pin and the outputs that drive nothing on this board (see above).
  wire unused = &{1'b0, eth_pme_i, relay_on, amp_enable, wdog_timeout, settled, quiet};

endmodule

`default_nettype wire
