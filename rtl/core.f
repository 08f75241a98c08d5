// File list of the portable board core (board_core); paths relative to this file.
-F enc_bank.f
-F net.f
-F prom.f
board/board_regs.v
board/board_core.v
