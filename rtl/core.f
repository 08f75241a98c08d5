// File list of the portable board core (board_core); paths relative to this file.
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
