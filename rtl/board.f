// File list of the FPGA1394 Rev 2.1 board top (fpga1394_top); paths relative to this file.
// The portable core: the lines of core.f.
enc/enc_input_filter.v
enc/enc_quadrature.v
enc/enc_index.v
enc/enc_period.v
enc/enc_channel.v
enc/enc_bank.v
net/byte_ram.v
net/eth_rx.v
net/net_classify.v
net/net_engine.v
net/eth_tx.v
net/net_core.v
net/net_regs.v
board/board_regs.v
board/board_core.v
// The board top: KSZ8851 driver, reset, pins.
board/ksz8851_bus.v
board/ksz8851_tx_ram.v
board/ksz8851_if.v
board/fpga1394_reset.v
board/fpga1394_board.v
board/fpga1394_top.v
