// SPDX-License-Identifier: MIT
// Test top of the QLA build at its pins: fpga1394_top with InterfaceBoard = 1 (the top that
// synthesizes, its chip reset and wait shortened by its parameters) and, on every header pin, a
// drive from the test with its enable (what the QLA's line receivers put there); io1_o and io2_o
// are the pins as resolved. No pulls: Verilator 5.006 does not resolve a weak level on a net that a
// submodule's inout port drives (a pin nobody drives reads 0), so the test drives every input it
// reads. The KSZ8851 side is split for the bus-functional model as fpga1394_board's is: eth_sd_o is
// the SD bus at the pins, eth_sd_oe_o the top's output enable, eth_sd_i what the chip drives while
// it is read (RDn and CSn low). The pins are scalar nets (one per header pin).
`default_nettype none

module qla_top_pins (
  input  wire        clk1394_i,
  input  wire [3:0]  wenid_i,
  output wire        led_o,
  output wire        phy_reset_n_o,
  output wire        phy_lreq_o,
  output wire        prom_sclk_o,
  output wire        prom_mosi_o,
  input  wire        prom_miso_i,
  output wire        prom_cs_n_o,
  output wire        eth_rst_n_o,
  output wire        eth_cs_n_o,
  output wire        eth_rd_n_o,
  output wire        eth_wr_n_o,
  output wire        eth_cmd_o,
  output wire        eth_8_n_o,
  input  wire        eth_irq_n_i,
  input  wire [15:0] eth_sd_i,
  output wire [15:0] eth_sd_o,
  output wire        eth_sd_oe_o,
  input  wire [32:1] io1_drive_i,
  input  wire [32:1] io1_drive_en_i,
  output wire [32:1] io1_o,
  input  wire [38:1] io2_drive_i,
  input  wire [38:1] io2_drive_en_i,
  output wire [38:1] io2_o
);

  wire [15:0] sd;
  assign sd = (!eth_rd_n_o && !eth_cs_n_o) ? eth_sd_i : 16'bz;
  assign eth_sd_o    = sd;
  assign eth_sd_oe_o = u_top.sd_oe;

  // ---- IO1 ----
  wire io1_1, io1_2, io1_3, io1_4, io1_5, io1_6, io1_7, io1_8, io1_9, io1_10,
       io1_11, io1_12, io1_13, io1_14, io1_15, io1_16, io1_17, io1_18, io1_19, io1_20,
       io1_21, io1_22, io1_23, io1_24, io1_25, io1_26, io1_27, io1_28, io1_29, io1_30,
       io1_31, io1_32;
  assign io1_1 = io1_drive_en_i[1] ? io1_drive_i[1] : 1'bz;
  assign io1_2 = io1_drive_en_i[2] ? io1_drive_i[2] : 1'bz;
  assign io1_3 = io1_drive_en_i[3] ? io1_drive_i[3] : 1'bz;
  assign io1_4 = io1_drive_en_i[4] ? io1_drive_i[4] : 1'bz;
  assign io1_5 = io1_drive_en_i[5] ? io1_drive_i[5] : 1'bz;
  assign io1_6 = io1_drive_en_i[6] ? io1_drive_i[6] : 1'bz;
  assign io1_7 = io1_drive_en_i[7] ? io1_drive_i[7] : 1'bz;
  assign io1_8 = io1_drive_en_i[8] ? io1_drive_i[8] : 1'bz;
  assign io1_9 = io1_drive_en_i[9] ? io1_drive_i[9] : 1'bz;
  assign io1_10 = io1_drive_en_i[10] ? io1_drive_i[10] : 1'bz;
  assign io1_11 = io1_drive_en_i[11] ? io1_drive_i[11] : 1'bz;
  assign io1_12 = io1_drive_en_i[12] ? io1_drive_i[12] : 1'bz;
  assign io1_13 = io1_drive_en_i[13] ? io1_drive_i[13] : 1'bz;
  assign io1_14 = io1_drive_en_i[14] ? io1_drive_i[14] : 1'bz;
  assign io1_15 = io1_drive_en_i[15] ? io1_drive_i[15] : 1'bz;
  assign io1_16 = io1_drive_en_i[16] ? io1_drive_i[16] : 1'bz;
  assign io1_17 = io1_drive_en_i[17] ? io1_drive_i[17] : 1'bz;
  assign io1_18 = io1_drive_en_i[18] ? io1_drive_i[18] : 1'bz;
  assign io1_19 = io1_drive_en_i[19] ? io1_drive_i[19] : 1'bz;
  assign io1_20 = io1_drive_en_i[20] ? io1_drive_i[20] : 1'bz;
  assign io1_21 = io1_drive_en_i[21] ? io1_drive_i[21] : 1'bz;
  assign io1_22 = io1_drive_en_i[22] ? io1_drive_i[22] : 1'bz;
  assign io1_23 = io1_drive_en_i[23] ? io1_drive_i[23] : 1'bz;
  assign io1_24 = io1_drive_en_i[24] ? io1_drive_i[24] : 1'bz;
  assign io1_25 = io1_drive_en_i[25] ? io1_drive_i[25] : 1'bz;
  assign io1_26 = io1_drive_en_i[26] ? io1_drive_i[26] : 1'bz;
  assign io1_27 = io1_drive_en_i[27] ? io1_drive_i[27] : 1'bz;
  assign io1_28 = io1_drive_en_i[28] ? io1_drive_i[28] : 1'bz;
  assign io1_29 = io1_drive_en_i[29] ? io1_drive_i[29] : 1'bz;
  assign io1_30 = io1_drive_en_i[30] ? io1_drive_i[30] : 1'bz;
  assign io1_31 = io1_drive_en_i[31] ? io1_drive_i[31] : 1'bz;
  assign io1_32 = io1_drive_en_i[32] ? io1_drive_i[32] : 1'bz;
  assign io1_o = {io1_32, io1_31, io1_30, io1_29, io1_28, io1_27, io1_26, io1_25, io1_24, io1_23,
                  io1_22, io1_21, io1_20, io1_19, io1_18, io1_17, io1_16, io1_15, io1_14, io1_13,
                  io1_12, io1_11, io1_10, io1_9, io1_8, io1_7, io1_6, io1_5, io1_4, io1_3,
                  io1_2, io1_1};

  // ---- IO2 ----
  wire io2_1, io2_2, io2_3, io2_4, io2_5, io2_6, io2_7, io2_8, io2_9, io2_10,
       io2_11, io2_12, io2_13, io2_14, io2_15, io2_16, io2_17, io2_18, io2_19, io2_20,
       io2_21, io2_22, io2_23, io2_24, io2_25, io2_26, io2_27, io2_28, io2_29, io2_30,
       io2_31, io2_32, io2_33, io2_34, io2_35, io2_36, io2_37, io2_38;
  assign io2_1 = io2_drive_en_i[1] ? io2_drive_i[1] : 1'bz;
  assign io2_2 = io2_drive_en_i[2] ? io2_drive_i[2] : 1'bz;
  assign io2_3 = io2_drive_en_i[3] ? io2_drive_i[3] : 1'bz;
  assign io2_4 = io2_drive_en_i[4] ? io2_drive_i[4] : 1'bz;
  assign io2_5 = io2_drive_en_i[5] ? io2_drive_i[5] : 1'bz;
  assign io2_6 = io2_drive_en_i[6] ? io2_drive_i[6] : 1'bz;
  assign io2_7 = io2_drive_en_i[7] ? io2_drive_i[7] : 1'bz;
  assign io2_8 = io2_drive_en_i[8] ? io2_drive_i[8] : 1'bz;
  assign io2_9 = io2_drive_en_i[9] ? io2_drive_i[9] : 1'bz;
  assign io2_10 = io2_drive_en_i[10] ? io2_drive_i[10] : 1'bz;
  assign io2_11 = io2_drive_en_i[11] ? io2_drive_i[11] : 1'bz;
  assign io2_12 = io2_drive_en_i[12] ? io2_drive_i[12] : 1'bz;
  assign io2_13 = io2_drive_en_i[13] ? io2_drive_i[13] : 1'bz;
  assign io2_14 = io2_drive_en_i[14] ? io2_drive_i[14] : 1'bz;
  assign io2_15 = io2_drive_en_i[15] ? io2_drive_i[15] : 1'bz;
  assign io2_16 = io2_drive_en_i[16] ? io2_drive_i[16] : 1'bz;
  assign io2_17 = io2_drive_en_i[17] ? io2_drive_i[17] : 1'bz;
  assign io2_18 = io2_drive_en_i[18] ? io2_drive_i[18] : 1'bz;
  assign io2_19 = io2_drive_en_i[19] ? io2_drive_i[19] : 1'bz;
  assign io2_20 = io2_drive_en_i[20] ? io2_drive_i[20] : 1'bz;
  assign io2_21 = io2_drive_en_i[21] ? io2_drive_i[21] : 1'bz;
  assign io2_22 = io2_drive_en_i[22] ? io2_drive_i[22] : 1'bz;
  assign io2_23 = io2_drive_en_i[23] ? io2_drive_i[23] : 1'bz;
  assign io2_24 = io2_drive_en_i[24] ? io2_drive_i[24] : 1'bz;
  assign io2_25 = io2_drive_en_i[25] ? io2_drive_i[25] : 1'bz;
  assign io2_26 = io2_drive_en_i[26] ? io2_drive_i[26] : 1'bz;
  assign io2_27 = io2_drive_en_i[27] ? io2_drive_i[27] : 1'bz;
  assign io2_28 = io2_drive_en_i[28] ? io2_drive_i[28] : 1'bz;
  assign io2_29 = io2_drive_en_i[29] ? io2_drive_i[29] : 1'bz;
  assign io2_30 = io2_drive_en_i[30] ? io2_drive_i[30] : 1'bz;
  assign io2_31 = io2_drive_en_i[31] ? io2_drive_i[31] : 1'bz;
  assign io2_32 = io2_drive_en_i[32] ? io2_drive_i[32] : 1'bz;
  assign io2_33 = io2_drive_en_i[33] ? io2_drive_i[33] : 1'bz;
  assign io2_34 = io2_drive_en_i[34] ? io2_drive_i[34] : 1'bz;
  assign io2_35 = io2_drive_en_i[35] ? io2_drive_i[35] : 1'bz;
  assign io2_36 = io2_drive_en_i[36] ? io2_drive_i[36] : 1'bz;
  assign io2_37 = io2_drive_en_i[37] ? io2_drive_i[37] : 1'bz;
  assign io2_38 = io2_drive_en_i[38] ? io2_drive_i[38] : 1'bz;
  assign io2_o = {io2_38, io2_37, io2_36, io2_35, io2_34, io2_33, io2_32, io2_31, io2_30, io2_29,
                  io2_28, io2_27, io2_26, io2_25, io2_24, io2_23, io2_22, io2_21, io2_20, io2_19,
                  io2_18, io2_17, io2_16, io2_15, io2_14, io2_13, io2_12, io2_11, io2_10, io2_9,
                  io2_8, io2_7, io2_6, io2_5, io2_4, io2_3, io2_2, io2_1};

  fpga1394_top #(
    .InterfaceBoard (1),
    .EthResetCycles (2000),
    .EthWaitCycles  (3000)
  ) u_top (
    .clk1394_i     (clk1394_i),
    .clk25m_i      (1'b0),
    .wenid_i       (wenid_i),
    .led_o         (led_o),
    .phy_reset_n_o (phy_reset_n_o),
    .phy_lreq_o    (phy_lreq_o),
    .phy_data_i    (8'hFF),
    .phy_ctl_i     (2'b11),
    .prom_sclk_o   (prom_sclk_o),
    .prom_mosi_o   (prom_mosi_o),
    .prom_miso_i   (prom_miso_i),
    .prom_cs_n_o   (prom_cs_n_o),
    .eth_rst_n_o   (eth_rst_n_o),
    .eth_cs_n_o    (eth_cs_n_o),
    .eth_rd_n_o    (eth_rd_n_o),
    .eth_wr_n_o    (eth_wr_n_o),
    .eth_cmd_o     (eth_cmd_o),
    .eth_8_n_o     (eth_8_n_o),
    .eth_irq_n_i   (eth_irq_n_i),
    .eth_pme_i     (1'b0),
    .eth_sd_io     (sd),
    .io1_io        ({io1_32, io1_31, io1_30, io1_29, io1_28, io1_27, io1_26, io1_25, io1_24, io1_23,
                     io1_22, io1_21, io1_20, io1_19, io1_18, io1_17, io1_16, io1_15, io1_14, io1_13,
                     io1_12, io1_11, io1_10, io1_9, io1_8, io1_7, io1_6, io1_5, io1_4, io1_3,
                     io1_2, io1_1}),
    .io2_io        ({io2_38, io2_37, io2_36, io2_35, io2_34, io2_33, io2_32, io2_31, io2_30, io2_29,
                     io2_28, io2_27, io2_26, io2_25, io2_24, io2_23, io2_22, io2_21, io2_20, io2_19,
                     io2_18, io2_17, io2_16, io2_15, io2_14, io2_13, io2_12, io2_11, io2_10, io2_9,
                     io2_8, io2_7, io2_6, io2_5, io2_4, io2_3, io2_2, io2_1})
  );

endmodule

`default_nettype wire
