// SPDX-License-Identifier: MIT
// KSZ8851-16MLL driver: reset, chip-id check and set-up, IRQ-driven receive into a byte stream,
// and transmit of a byte stream, over the chip's asynchronous 16-bit bus (ksz8851_bus).
//
// Set-up after reset (RSTn low ResetCycles, then WaitCycles; with ShortTiming = 1, which only
// simulations use, ShortResetCycles and ShortWaitCycles while short_timing_i is 1, so that a test
// reaches a set-up chip in thousands of cycles; retried from the reset while CIDER
// does not read 0x887x or MARL does not read back):
//   CIDER (0xC0) == 0x887x ; MARL/MARM/MARH (0x10/0x12/0x14) = 0x940N/0x0E13/0xFA61
//   (MAC FA:61:0E:13:94:0N, N = board id) ; TXFDPR (0x84) = 0x4000 (auto-increment) ;
//   TXCR (0x70) = 0x01EE (IP/UDP/TCP/ICMP checksum generation, flow control, padding, CRC) ;
//   RXFDPR (0x86) = 0x4000 ; RXFCTR (0x9C) = 1 frame ; RXQCR (0x82) = 0x0030 (frame-count
//   threshold, auto-dequeue) ; RXCR1 (0x74) = 0x7CE0 (checksum checks, MAC filter, broadcast,
//   multicast, unicast, flow control) ; RXCR2 (0x76) = 0x001C ; MAHTR1 (0xA2) = 0x0008 (hash bit
//   of FB:61:0E:13:19:FF) ; ISR (0x92) = 0xFFFF ; IER (0x90) = 0xA000 (link change, receive) ;
//   TXCR |= TXE ; RXCR1 |= RXE ; link from P1MBSR (0xE6) [2].
//
// Receive (IRQn low): read ISR and write it back (clears it); on LCI re-read the link; on RXI read
// the frame count RXFCTR[15:8] and for each frame read RXFHSR (status) and RXFHBCR[11:0] (byte
// count, with the 4-byte FCS). A frame that is not valid (RXFHSR[15] clear) or whose byte count
// is outside 5..2000 is released unread (RXQCR.RRXEF). Otherwise: RXFDPR = 0x4000, RXQCR.SDA = 1,
// data reads: one dummy word, the status word, the byte-count word, then ceil4(count)/2 data
// words; RXQCR.SDA = 0 (the chip dequeues the frame). The first count-4 bytes go out on m_rx_*,
// low byte of each word first; tuser on tlast = RXFHSR reported a MAC error (CRC, runt, too
// long, MII error).
//
// Transmit: a frame from s_tx_* (up to 2040 bytes; longer ones are dropped) is buffered whole,
// then: poll TXMIR[12:0] until it holds ceil4(len)+4 bytes; RXQCR.SDA = 1; data writes: control
// word {10'd0, frame id[5:0]}, byte count, ceil4(len)/2 data words; RXQCR.SDA = 0; TXQCR = METFE;
// poll TXQCR until METFE clears. A buffered frame is sent between received frames.
`default_nettype none

module ksz8851_if #(
  parameter integer ResetCycles  = 491520,   // RSTn low time: 10 ms of sysclk (>= 10 ms)
  parameter integer WaitCycles   = 2097152,  // wait after reset before the first access: 42.7 ms
  parameter integer StrobeCycles = 3,        // RDn/WRn low time (ksz8851_bus)
  parameter integer ShortTiming  = 0,        // 1: short_timing_i is used (simulation); 0: ignored
  parameter integer ShortResetCycles = 2000, // the reset and wait with short_timing_i
  parameter integer ShortWaitCycles  = 3000
) (
  input  wire        clk_i,
  input  wire        rst_i,
  input  wire        short_timing_i,  // 1: the short reset and wait (with ShortTiming = 1)
  input  wire [3:0]  board_id_i,
  // ---- received frames (to the core) ----
  output wire [7:0]  m_rx_tdata,
  output wire        m_rx_tvalid,
  input  wire        m_rx_tready,
  output wire        m_rx_tlast,
  output wire        m_rx_tuser,
  // ---- frames to send (from the core) ----
  input  wire [7:0]  s_tx_tdata,
  input  wire        s_tx_tvalid,
  output wire        s_tx_tready,
  input  wire        s_tx_tlast,
  // ---- status ----
  output wire        init_ok_o,
  output wire        link_o,
  // ---- chip pins ----
  output wire        eth_rst_n_o,
  output wire        eth_cs_n_o,
  output wire        eth_rd_n_o,
  output wire        eth_wr_n_o,
  output wire        eth_cmd_o,
  output wire [15:0] eth_sd_o,
  output wire        eth_sd_oe_o,
  input  wire [15:0] eth_sd_i,
  input  wire        eth_irq_n_i
);

  // ---- bus access kinds (ksz8851_bus) ----
  localparam [1:0] RegRd  = 2'd0;
  localparam [1:0] RegWr  = 2'd1;
  localparam [1:0] DataRd = 2'd2;
  localparam [1:0] DataWr = 2'd3;

  // ---- registers ----
  localparam [7:0] AddrMarl   = 8'h10;
  localparam [7:0] AddrTxmir  = 8'h78;
  localparam [7:0] AddrRxfhsr = 8'h7C;
  localparam [7:0] AddrRxfhbc = 8'h7E;
  localparam [7:0] AddrTxqcr  = 8'h80;
  localparam [7:0] AddrRxqcr  = 8'h82;
  localparam [7:0] AddrRxfdpr = 8'h86;
  localparam [7:0] AddrIsr    = 8'h92;
  localparam [7:0] AddrRxfctr = 8'h9C;
  localparam [7:0] AddrCider  = 8'hC0;
  localparam [7:0] AddrP1mbsr = 8'hE6;

  localparam [15:0] RxqcrBase = 16'h0030;  // RXFCTE | ADRFE
  localparam [15:0] RxqcrSda  = 16'h0008;
  localparam [15:0] RxqcrRrxef = 16'h0001;
  localparam [15:0] IsrLci    = 16'h8000;
  localparam [15:0] IsrRxi    = 16'h2000;
  // RXFHSR bits: [15] frame valid; MAC errors [4] MII, [2] too long, [1] runt, [0] CRC
  localparam [15:0] RxfhsrMacErr = 16'h0017;

  // ---- states ----
  localparam [4:0] StReset   = 5'd0;
  localparam [4:0] StWait    = 5'd1;
  localparam [4:0] StInit    = 5'd2;
  localparam [4:0] StIdle    = 5'd3;
  localparam [4:0] StIsrRd   = 5'd4;
  localparam [4:0] StIsrClr  = 5'd5;
  localparam [4:0] StLinkRd  = 5'd6;
  localparam [4:0] StRxCnt   = 5'd7;
  localparam [4:0] StRxNext  = 5'd8;
  localparam [4:0] StRxHsr   = 5'd9;
  localparam [4:0] StRxHbc   = 5'd10;
  localparam [4:0] StRxRel   = 5'd11;
  localparam [4:0] StRxRelW  = 5'd12;
  localparam [4:0] StRxPtr   = 5'd13;
  localparam [4:0] StRxSda   = 5'd14;
  localparam [4:0] StRxHdr   = 5'd15;
  localparam [4:0] StRxWord  = 5'd16;
  localparam [4:0] StRxLo    = 5'd17;
  localparam [4:0] StRxHi    = 5'd18;
  localparam [4:0] StRxEnd   = 5'd19;
  localparam [4:0] StTxMir   = 5'd20;
  localparam [4:0] StTxSda   = 5'd21;
  localparam [4:0] StTxCtrl  = 5'd22;
  localparam [4:0] StTxLen   = 5'd23;
  localparam [4:0] StTxData  = 5'd25;
  localparam [4:0] StTxNoSda = 5'd26;
  localparam [4:0] StTxEnq   = 5'd27;
  localparam [4:0] StTxPoll  = 5'd28;

  localparam integer ResetLastI = ResetCycles - 1;
  localparam integer WaitLastI  = WaitCycles - 1;
  localparam [21:0]  ResetLast  = ResetLastI[21:0];
  localparam [21:0]  WaitLast   = WaitLastI[21:0];
  localparam integer ShortResetLastI = ShortResetCycles - 1;
  localparam integer ShortWaitLastI  = ShortWaitCycles - 1;
  localparam [21:0]  ShortResetLast  = ShortResetLastI[21:0];
  localparam [21:0]  ShortWaitLast   = ShortWaitLastI[21:0];
  // On the board (ShortTiming = 0) this is the constant 0: no logic is built for the short timing.
  wire short_timing = (ShortTiming != 0) && short_timing_i;
  localparam [11:0] TxMaxBytes = 12'd2040;

  reg [4:0]  state_q, state_d;
  reg [21:0] count_q, count_d;
  reg        issued_q, issued_d;      // the bus access of this state has been started
  reg [4:0]  step_q, step_d;          // set-up step
  reg        init_ok_q, init_ok_d;
  reg        link_q, link_d;
  reg        rst_n_q, rst_n_d;
  reg [15:0] isr_q, isr_d;
  reg [7:0]  frames_q, frames_d;      // frames left to take from the RX queue
  reg [15:0] rx_status_q, rx_status_d;
  reg [11:0] rx_len_q, rx_len_d;      // byte count with the FCS
  reg [10:0] widx_q, widx_d;          // word index in the RX frame data or in the TX buffer
  reg [1:0]  hdr_q, hdr_d;            // RX pre-data words read (dummy, status, count)
  reg [15:0] word_q, word_d;          // RX data word being handed out
  reg [15:0] nxt_word_q, nxt_word_d;  // the next RX word, read ahead while word_q goes out
  reg        nxt_valid_q, nxt_valid_d;
  reg        tx_ret_q, tx_ret_d;      // a transmit started between RX frames returns to them
  reg [5:0]  fid_q, fid_d;            // TX frame id
  // transmit buffer fill
  reg        tx_full_q, tx_full_d;    // a whole frame is buffered and waits to be sent
  reg [11:0] tx_cnt_q, tx_cnt_d;      // bytes of the frame being buffered
  reg [7:0]  tx_lo_q, tx_lo_d;        // even byte waiting for its odd partner
  reg [11:0] tx_len_q, tx_len_d;      // length of the buffered frame
  // synchronized IRQn
  reg [1:0]  irq_sync_q;

  // ---- bus access of the current state ----
  reg        bus_start;
  reg [1:0]  bus_kind;
  reg [7:0]  bus_addr;
  reg [15:0] bus_wdata;
  wire       bus_busy;
  wire       bus_done;
  wire [15:0] bus_rdata;

  // ---- RX stream output ----
  reg        rx_valid;
  reg [7:0]  rx_data;
  reg        rx_last;

  // ---- TX RAM ----
  reg        ram_we;
  reg [9:0]  ram_waddr;
  reg [15:0] ram_wdata;
  wire [15:0] ram_rdata;

  wire       irq = !irq_sync_q[1];
  wire [11:0] rx_plen  = rx_len_q - 12'd4;                    // bytes passed on
  wire [10:0] rx_words = {(rx_len_q[11:2] + {9'd0, |rx_len_q[1:0]}), 1'b0};  // ceil4(len)/2
  wire [11:0] b_lo     = {widx_q, 1'b0};
  wire [11:0] b_hi     = {widx_q, 1'b1};
  wire [11:0] tx_len4  = {tx_len_q[11:2] + {9'd0, |tx_len_q[1:0]}, 2'b00};
  wire [10:0] tx_words = tx_len4[11:1];

  // Set-up table: kind, address, data of step s.
  reg [1:0]  init_kind;
  reg [7:0]  init_addr;
  reg [15:0] init_data;
  wire [15:0] marl = {8'h94, 4'h0, board_id_i};

  always @* begin
    init_kind = RegWr;
    init_addr = 8'h00;
    init_data = 16'h0000;
    case (step_q)
      5'd0:  begin init_kind = RegRd; init_addr = AddrCider; end
      5'd1:  begin init_addr = AddrMarl;  init_data = marl;      end
      5'd2:  begin init_addr = 8'h12;     init_data = 16'h0E13;  end  // MARM
      5'd3:  begin init_addr = 8'h14;     init_data = 16'hFA61;  end  // MARH
      5'd4:  begin init_addr = 8'h84;     init_data = 16'h4000;  end  // TXFDPR
      5'd5:  begin init_addr = 8'h70;     init_data = 16'h01EE;  end  // TXCR
      5'd6:  begin init_addr = AddrRxfdpr; init_data = 16'h4000; end
      5'd7:  begin init_addr = AddrRxfctr; init_data = 16'h0001; end
      5'd8:  begin init_addr = AddrRxqcr; init_data = RxqcrBase; end
      5'd9:  begin init_addr = 8'h74;     init_data = 16'h7CE0;  end  // RXCR1
      5'd10: begin init_addr = 8'h76;     init_data = 16'h001C;  end  // RXCR2
      5'd11: begin init_addr = 8'hA2;     init_data = 16'h0008;  end  // MAHTR1
      5'd12: begin init_addr = AddrIsr;   init_data = 16'hFFFF;  end
      5'd13: begin init_addr = 8'h90;     init_data = 16'hA000;  end  // IER
      5'd14: begin init_addr = 8'h70;     init_data = 16'h01EF;  end  // TXCR | TXE
      5'd15: begin init_addr = 8'h74;     init_data = 16'h7CE1;  end  // RXCR1 | RXE
      5'd16: begin init_kind = RegRd; init_addr = AddrMarl;   end  // read back
      5'd17: begin init_kind = RegRd; init_addr = AddrP1mbsr; end  // link
      default: begin init_kind = RegRd; init_addr = AddrCider; end
    endcase
  end

  always @* begin
    state_d     = state_q;
    count_d     = count_q;
    issued_d    = issued_q;
    step_d      = step_q;
    init_ok_d   = init_ok_q;
    link_d      = link_q;
    rst_n_d     = rst_n_q;
    isr_d       = isr_q;
    frames_d    = frames_q;
    rx_status_d = rx_status_q;
    rx_len_d    = rx_len_q;
    widx_d      = widx_q;
    hdr_d       = hdr_q;
    word_d      = word_q;
    nxt_word_d  = nxt_word_q;
    nxt_valid_d = nxt_valid_q;
    tx_ret_d    = tx_ret_q;
    fid_d       = fid_q;
    tx_full_d   = tx_full_q;
    tx_cnt_d    = tx_cnt_q;
    tx_lo_d     = tx_lo_q;
    tx_len_d    = tx_len_q;

    bus_start = 1'b0;
    bus_kind  = RegRd;
    bus_addr  = 8'h00;
    bus_wdata = 16'h0000;
    rx_valid  = 1'b0;
    rx_data   = 8'h00;
    rx_last   = 1'b0;
    ram_we    = 1'b0;
    ram_waddr = tx_cnt_q[10:1];
    ram_wdata = {s_tx_tdata, tx_lo_q};

    // ---- transmit buffer fill (independent of the bus) ----
    if (s_tx_tvalid && !tx_full_q) begin
      if (tx_cnt_q < TxMaxBytes) begin
        if (tx_cnt_q[0]) begin
          ram_we = 1'b1;
        end else begin
          tx_lo_d = s_tx_tdata;
          if (s_tx_tlast) begin
            ram_we    = 1'b1;
            ram_wdata = {8'h00, s_tx_tdata};
          end
        end
      end
      if (tx_cnt_q != 12'hFFF) tx_cnt_d = tx_cnt_q + 12'd1;
      if (s_tx_tlast) begin
        tx_cnt_d = 12'd0;
        if (tx_cnt_q < TxMaxBytes) begin
          tx_full_d = 1'b1;
          tx_len_d  = tx_cnt_q + 12'd1;
        end
      end
    end

    // ---- main sequence ----
    case (state_q)
      StReset: begin
        rst_n_d   = 1'b0;
        init_ok_d = 1'b0;
        link_d    = 1'b0;
        count_d   = count_q + 22'd1;
        if (count_q >= (short_timing ? ShortResetLast : ResetLast)) begin
          rst_n_d = 1'b1;
          count_d = 22'd0;
          state_d = StWait;
        end
      end
      StWait: begin
        count_d = count_q + 22'd1;
        if (count_q >= (short_timing ? ShortWaitLast : WaitLast)) begin
          count_d = 22'd0;
          step_d  = 5'd0;
          state_d = StInit;
        end
      end
      StInit: begin
        bus_kind  = init_kind;
        bus_addr  = init_addr;
        bus_wdata = init_data;
        if (bus_done) begin
          step_d = step_q + 5'd1;
          if (step_q == 5'd0 && bus_rdata[15:4] != 12'h887) begin
            state_d = StReset;  // not the chip (or not answering): reset it and try again
          end else if (step_q == 5'd16 && bus_rdata != marl) begin
            state_d = StReset;
          end else if (step_q == 5'd17) begin
            link_d    = bus_rdata[2];
            init_ok_d = 1'b1;
            state_d   = StIdle;
          end
        end
      end
      StIdle: begin
        if (tx_full_q) begin
          tx_ret_d = 1'b0;
          state_d  = StTxMir;
        end else if (irq) begin
          state_d = StIsrRd;
        end
      end
      StIsrRd: begin
        bus_addr = AddrIsr;
        if (bus_done) begin
          isr_d   = bus_rdata;
          state_d = StIsrClr;
        end
      end
      StIsrClr: begin
        bus_kind  = RegWr;
        bus_addr  = AddrIsr;
        bus_wdata = isr_q;
        if (bus_done) begin
          state_d = (isr_q & IsrLci) != 16'h0000 ? StLinkRd :
                    (isr_q & IsrRxi) != 16'h0000 ? StRxCnt : StIdle;
        end
      end
      StLinkRd: begin
        bus_addr = AddrP1mbsr;
        if (bus_done) begin
          link_d  = bus_rdata[2];
          state_d = (isr_q & IsrRxi) != 16'h0000 ? StRxCnt : StIdle;
        end
      end
      StRxCnt: begin
        bus_addr = AddrRxfctr;
        if (bus_done) begin
          frames_d = bus_rdata[15:8];
          state_d  = StRxNext;
        end
      end
      StRxNext: begin
        if (tx_full_q) begin
          tx_ret_d = 1'b1;
          state_d  = StTxMir;
        end else if (frames_q == 8'd0) begin
          state_d = StIdle;
        end else begin
          state_d = StRxHsr;
        end
      end
      StRxHsr: begin
        bus_addr = AddrRxfhsr;
        if (bus_done) begin
          rx_status_d = bus_rdata;
          state_d     = StRxHbc;
        end
      end
      StRxHbc: begin
        bus_addr = AddrRxfhbc;
        if (bus_done) begin
          rx_len_d = bus_rdata[11:0];
          if (!rx_status_q[15] || bus_rdata[11:0] < 12'd5 || bus_rdata[11:0] > 12'd2000) begin
            state_d = StRxRel;
          end else begin
            state_d = StRxPtr;
          end
        end
      end
      StRxRel: begin
        bus_kind  = RegWr;
        bus_addr  = AddrRxqcr;
        bus_wdata = RxqcrBase | RxqcrRrxef;
        if (bus_done) state_d = StRxRelW;
      end
      StRxRelW: begin  // the chip clears RRXEF when the frame is gone
        bus_addr = AddrRxqcr;
        if (bus_done && !bus_rdata[0]) begin
          frames_d = frames_q - 8'd1;
          state_d  = StRxNext;
        end
      end
      StRxPtr: begin
        bus_kind  = RegWr;
        bus_addr  = AddrRxfdpr;
        bus_wdata = 16'h4000;
        if (bus_done) state_d = StRxSda;
      end
      StRxSda: begin
        bus_kind  = RegWr;
        bus_addr  = AddrRxqcr;
        bus_wdata = RxqcrBase | RxqcrSda;
        if (bus_done) begin
          hdr_d       = 2'd0;
          widx_d      = 11'd0;
          nxt_valid_d = 1'b0;
          state_d     = StRxHdr;
        end
      end
      StRxHdr: begin  // dummy word, status word, byte-count word
        bus_kind = DataRd;
        if (bus_done) begin
          hdr_d = hdr_q + 2'd1;
          if (hdr_q == 2'd2) state_d = StRxWord;
        end
      end
      StRxWord: begin  // the word read ahead, or the read of this state
        bus_kind = DataRd;
        if (nxt_valid_q) begin
          word_d      = nxt_word_q;
          nxt_valid_d = 1'b0;
          state_d     = StRxLo;
        end else if (bus_done) begin
          word_d  = bus_rdata;
          state_d = StRxLo;
        end
      end
      StRxLo: begin
        if (b_lo < rx_plen) begin
          rx_valid = 1'b1;
          rx_data  = word_q[7:0];
          rx_last  = (b_lo == rx_plen - 12'd1);
          if (m_rx_tready) state_d = StRxHi;
        end else begin
          state_d = StRxHi;
        end
      end
      StRxHi: begin
        if (b_hi < rx_plen) begin
          rx_valid = 1'b1;
          rx_data  = word_q[15:8];
          rx_last  = (b_hi == rx_plen - 12'd1);
        end
        if (!rx_valid || m_rx_tready) begin
          widx_d  = widx_q + 11'd1;
          state_d = (widx_q + 11'd1 == rx_words) ? StRxEnd : StRxWord;
        end
      end
      StRxEnd: begin
        bus_kind  = RegWr;
        bus_addr  = AddrRxqcr;
        bus_wdata = RxqcrBase;
        if (bus_done) begin
          frames_d = frames_q - 8'd1;
          state_d  = StRxNext;
        end
      end
      StTxMir: begin
        bus_addr = AddrTxmir;
        if (bus_done && {1'b0, bus_rdata[12:0]} >= {2'b00, tx_len4} + 14'd4) state_d = StTxSda;
      end
      StTxSda: begin
        bus_kind  = RegWr;
        bus_addr  = AddrRxqcr;
        bus_wdata = RxqcrBase | RxqcrSda;
        if (bus_done) state_d = StTxCtrl;
      end
      StTxCtrl: begin
        bus_kind  = DataWr;
        bus_wdata = {10'd0, fid_q};
        if (bus_done) state_d = StTxLen;
      end
      StTxLen: begin
        bus_kind  = DataWr;
        bus_wdata = {4'h0, tx_len_q};
        if (bus_done) begin
          widx_d  = 11'd0;
          state_d = StTxData;
        end
      end
      StTxData: begin  // the RAM reads word widx_d, so ram_rdata holds word widx_q here
        bus_kind  = DataWr;
        bus_wdata = ram_rdata;
        if (bus_done) begin
          widx_d  = widx_q + 11'd1;
          if (widx_q + 11'd1 == tx_words) state_d = StTxNoSda;
        end
      end
      StTxNoSda: begin
        bus_kind  = RegWr;
        bus_addr  = AddrRxqcr;
        bus_wdata = RxqcrBase;
        if (bus_done) state_d = StTxEnq;
      end
      StTxEnq: begin
        bus_kind  = RegWr;
        bus_addr  = AddrTxqcr;
        bus_wdata = 16'h0001;  // METFE: enqueue the frame
        if (bus_done) state_d = StTxPoll;
      end
      StTxPoll: begin
        bus_addr = AddrTxqcr;
        if (bus_done && !bus_rdata[0]) begin
          fid_d     = fid_q + 6'd1;
          tx_full_d = 1'b0;
          state_d   = tx_ret_q ? StRxNext : StIdle;
        end
      end
      default: state_d = StReset;
    endcase

    // Start this state's bus access once; a state that repeats its access (polling) starts it
    // again after each done.
    if (state_q == StRxLo || state_q == StRxHi) begin
      // Read the next word ahead while this one's bytes go out (kept if it ends before).
      bus_kind = DataRd;
      if (!issued_q && !bus_busy && !nxt_valid_q && widx_q + 11'd1 != rx_words) begin
        bus_start = 1'b1;
        issued_d  = 1'b1;
      end else if (bus_done) begin
        issued_d    = 1'b0;
        nxt_word_d  = bus_rdata;
        nxt_valid_d = 1'b1;
      end
    end else if (state_q != StReset && state_q != StWait && state_q != StIdle &&
                 state_q != StRxNext && !(state_q == StRxWord && nxt_valid_q)) begin
      if (!issued_q && !bus_busy) begin
        bus_start = 1'b1;
        issued_d  = 1'b1;
      end else if (bus_done) begin
        issued_d = 1'b0;
      end
    end
    if (state_d == StReset && state_q != StReset) begin
      count_d = 22'd0;
      rst_n_d = 1'b0;
    end
  end

  always @(posedge clk_i) begin
    if (rst_i) begin
      state_q    <= StReset;
      nxt_valid_q <= 1'b0;
      count_q    <= 22'd0;
      issued_q   <= 1'b0;
      step_q     <= 5'd0;
      init_ok_q  <= 1'b0;
      link_q     <= 1'b0;
      rst_n_q    <= 1'b0;
      frames_q   <= 8'd0;
      tx_ret_q   <= 1'b0;
      fid_q      <= 6'd0;
      tx_full_q  <= 1'b0;
      tx_cnt_q   <= 12'd0;
      irq_sync_q <= 2'b11;
    end else begin
      state_q    <= state_d;
      nxt_valid_q <= nxt_valid_d;
      count_q    <= count_d;
      issued_q   <= issued_d;
      step_q     <= step_d;
      init_ok_q  <= init_ok_d;
      link_q     <= link_d;
      rst_n_q    <= rst_n_d;
      frames_q   <= frames_d;
      tx_ret_q   <= tx_ret_d;
      fid_q      <= fid_d;
      tx_full_q  <= tx_full_d;
      tx_cnt_q   <= tx_cnt_d;
      irq_sync_q <= {irq_sync_q[0], eth_irq_n_i};
    end
    isr_q       <= isr_d;
    rx_status_q <= rx_status_d;
    rx_len_q    <= rx_len_d;
    widx_q      <= widx_d;
    hdr_q       <= hdr_d;
    word_q      <= word_d;
    nxt_word_q  <= nxt_word_d;
    tx_lo_q     <= tx_lo_d;
    tx_len_q    <= tx_len_d;
  end

  ksz8851_bus #(
    .StrobeCycles (StrobeCycles)
  ) u_bus (
    .clk_i   (clk_i),
    .rst_i   (rst_i),
    .start_i (bus_start),
    .kind_i  (bus_kind),
    .addr_i  (bus_addr),
    .wdata_i (bus_wdata),
    .busy_o  (bus_busy),
    .done_o  (bus_done),
    .rdata_o (bus_rdata),
    .cs_n_o  (eth_cs_n_o),
    .rd_n_o  (eth_rd_n_o),
    .wr_n_o  (eth_wr_n_o),
    .cmd_o   (eth_cmd_o),
    .sd_o    (eth_sd_o),
    .sd_oe_o (eth_sd_oe_o),
    .sd_i    (eth_sd_i)
  );

  ksz8851_tx_ram u_tx_ram (
    .clk_i   (clk_i),
    .we_i    (ram_we),
    .waddr_i (ram_waddr),
    .wdata_i (ram_wdata),
    .raddr_i (widx_d[9:0]),
    .rdata_o (ram_rdata)
  );

  assign m_rx_tdata  = rx_data;
  assign m_rx_tvalid = rx_valid;
  assign m_rx_tlast  = rx_last;
  assign m_rx_tuser  = rx_last && ((rx_status_q & RxfhsrMacErr) != 16'h0000);
  assign s_tx_tready = !tx_full_q;
  assign init_ok_o   = init_ok_q;
  assign link_o      = link_q;
  assign eth_rst_n_o = rst_n_q;

endmodule

`default_nettype wire
