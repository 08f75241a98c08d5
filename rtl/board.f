// File list of the FPGA1394 Rev 2.1 board top (fpga1394_top); paths relative to this file.
-F core.f
// The board top: KSZ8851 driver, reset, pins.
board/ksz8851_bus.v
board/ksz8851_tx_ram.v
board/ksz8851_if.v
board/fpga1394_reset.v
board/fpga1394_board.v
board/fpga1394_top.v
