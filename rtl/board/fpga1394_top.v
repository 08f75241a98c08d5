// SPDX-License-Identifier: MIT
// FPGA1394 Rev 2.1 (XC6SLX45-2FGG484C) board top: the pins of constraints/fpga1394_rev21.ucf,
// the tristate SD bus of the KSZ8851-16MLL, and fpga1394_board (all the logic).
`default_nettype none

module fpga1394_top #(
  parameter integer EthResetCycles = 491520,   // KSZ8851 RSTn low: 10 ms of sysclk
  parameter integer EthWaitCycles  = 2097152,  // wait after the chip reset: 42.7 ms
  parameter integer PorCycles      = 16        // FPGA power-on reset length
) (
  input  wire        clk1394_i,  // A10, 49.152 MHz from the 1394 PHY
  input  wire [3:0]  wenid_i,    // rotary switch M4/N4/N3/P5
  output wire        led_o,      // N22
  input  wire [7:0]  enc_a_i,    // IO2 header
  input  wire [7:0]  enc_b_i,
  input  wire [7:0]  enc_i_i,
  output wire        eth_rst_n_o,
  output wire        eth_cs_n_o,
  output wire        eth_rd_n_o,
  output wire        eth_wr_n_o,
  output wire        eth_cmd_o,
  output wire        eth_8_n_o,
  input  wire        eth_irq_n_i,
  input  wire        eth_pme_i,
  inout  wire [15:0] eth_sd_io
);

  wire [15:0] sd_o;
  wire        sd_oe;

  // The FPGA drives SD except while the chip does (synthesis makes this an IOBUF per bit).
  assign eth_sd_io = sd_oe ? sd_o : 16'bz;

  fpga1394_board #(
    .EthResetCycles (EthResetCycles),
    .EthWaitCycles  (EthWaitCycles),
    .PorCycles      (PorCycles)
  ) u_board (
    .clk1394_i   (clk1394_i),
    .wenid_i     (wenid_i),
    .led_o       (led_o),
    .enc_a_i     (enc_a_i),
    .enc_b_i     (enc_b_i),
    .enc_i_i     (enc_i_i),
    .eth_rst_n_o (eth_rst_n_o),
    .eth_cs_n_o  (eth_cs_n_o),
    .eth_rd_n_o  (eth_rd_n_o),
    .eth_wr_n_o  (eth_wr_n_o),
    .eth_cmd_o   (eth_cmd_o),
    .eth_8_n_o   (eth_8_n_o),
    .eth_irq_n_i (eth_irq_n_i),
    .eth_pme_i   (eth_pme_i),
    .eth_sd_i    (eth_sd_io),
    .eth_sd_o    (sd_o),
    .eth_sd_oe_o (sd_oe)
  );

endmodule

`default_nettype wire
