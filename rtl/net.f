// File list of the network core (net_core); paths relative to this file.
+incdir+net
net/byte_ram.v
net/eth_rx.v
net/net_classify.v
net/net_engine.v
net/eth_tx.v
net/net_core.v
net/net_regs.v
