// The frozen board core (board_core) of tests/rtl/frozen; paths relative to this file.
-F enc_bank.f
net/byte_ram.v
net/eth_rx.v
net/net_classify.v
net/net_engine.v
net/eth_tx.v
net/net_core.v
net/net_regs.v
board/board_regs.v
board/board_core.v
