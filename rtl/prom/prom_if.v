// SPDX-License-Identifier: MIT
// M25P16 configuration PROM interface: the register protocol of the dVRK host's PROM functions
// (mechatronics-software FpgaIO/Spartan6IO: PromGetId, PromGetStatus, PromReadData,
// PromSectorErase, PromProgramPage, as pgm1394 uses them) and the SPI master (docs/prom.md).
//
// Registers (main space, board registers):
//   0x0008 write  command {opcode[7:0], address/data[23:0]}, run when idle (else dropped, error)
//   0x0008 read   status  [26:24] errors (sticky until the next accepted start) | [7] CSn |
//                          [6] SCLK | [4] MOSI | [3] block write streaming | [2:0] state
//                          (0 = idle): the host waits for [3:0] = 0
//   0x0009 read   result  RDSR: {24'd0, status register}; RDID: {8'd0, id[23:0]}; RES: {24'd0,
//                          signature}; READ/FAST_READ: quadlets stored so far (64 at the end);
//                          block write: quadlets sent (command included)
// PROM space 0x2000 + k:
//   write k = 0..64  block write: quadlet 0 (a page-program command) selects the chip and starts
//                    shifting; quadlets 1..64 (data, in order) follow while the first ones shift.
//                    The transaction ends when every written quadlet has been sent.
//   read  k          the k-th quadlet (k mod 64) received by the last READ/FAST_READ
// Errors: [24] a command or block start while busy; [25] a block quadlet out of order or beyond
// 64 (dropped); [26] an unknown opcode (nothing sent).
// Read data comes one edge after the address: status and result as they are then, the buffer's
// quadlet as it was at the address edge (the RAM's registered output).
//
// SPI mode 0, SCLK = sysclk / 2 (24.576 MHz; the M25P16 allows 75 MHz, and 33 MHz for READ on
// the 75 MHz part), most significant bit first. Per bit: SCLK rises (the PROM samples MOSI, this
// side samples MISO), then falls (MOSI changes). CSn falls one cycle before the first rising
// SCLK, rises one cycle after the last falling SCLK, and stays high DeselectCycles cycles (the
// PROM's minimum deselect time is 100 ns) before the next transaction.
`default_nettype none

module prom_if #(
  parameter integer DeselectCycles = 5  // CSn high between transactions (5 = 102 ns)
) (
  input  wire        clk_i,
  input  wire        rst_i,
  // register bus (board_core): write, and read with data one edge after the address
  input  wire        we_i,
  input  wire [15:0] waddr_i,
  input  wire [31:0] wdata_i,
  input  wire [15:0] raddr_i,
  output wire [31:0] rdata_o,
  output wire        hit_o,      // raddr_i is one of ours (combinational)
  output wire        idle_o,     // no transaction (the pins and the state hold until a write)
  // SPI pins (registered; MISO is sampled directly: the PROM drives it on SCLK's falling edge)
  output wire        sclk_o,
  output wire        mosi_o,
  output wire        cs_n_o,
  input  wire        miso_i
);

  localparam [2:0] SIdle = 3'd0, SSelect = 3'd1, SRise = 3'd2, SFall = 3'd3, SLoad = 3'd4,
                   SEnd = 3'd5, SGap = 3'd6;

  localparam [3:0] GapLen = DeselectCycles[3:0];

  // ---- address decode ----
  wire       blk_we       = we_i && (waddr_i[15:12] == 4'd2);
  wire [6:0] blk_k        = waddr_i[6:0];
  wire       blk_in_range = (waddr_i[11:7] == 5'd0) && (blk_k <= 7'd64);

  // ---- state ----
  reg [2:0]  state_q;
  reg        cs_n_q;
  reg        sclk_q;
  reg [31:0] sh_q;         // transmit shift register, MOSI = [31] (zeros shift in)
  reg [5:0]  tx_left_q;    // bits left to send in this chunk
  reg [4:0]  rx_bits_q;    // bits to receive - 1 (short reads), 31 (READ: per quadlet)
  reg [4:0]  rx_bit_q;     // bits received in this quadlet
  reg        rx_on_q;      // something to receive after the bits sent
  reg        rx_quads_q;
  reg [31:0] in_q;         // receive shift register
  reg [6:0]  rx_idx_q;     // quadlets stored by READ
  reg        stream_q;     // block write in progress
  reg [6:0]  written_q;    // block quadlets received
  reg [6:0]  sent_q;       // block quadlets loaded into the shift register
  reg [3:0]  gap_q;
  reg [2:0]  err_q;
  reg        rd_buf_q, rd_status_q, rd_result_q;  // what the last address selected

  wire [31:0] tx_rdata, rx_rdata;

  wire busy = (state_q != SIdle);
  // The buffers' write enables (the RAMs are their own modules).
  wire blk_store = blk_we && blk_in_range
                   && ((!busy && blk_k == 7'd0) || (stream_q && blk_k == written_q && blk_k != 7'd0));
  wire rx_we     = (state_q == SFall) && (tx_left_q == 6'd0) && (rx_bit_q == rx_bits_q) && rx_quads_q;

  // One clocked process; every register has one non-blocking assignment, its next value (reset
  // included) computed in blocking temporaries first. Idle with no register write, the next state
  // is the current state: the process then only takes the read selects (simulation speed,
  // docs/rtl.md "Simulation-speed structure").
  always @(posedge clk_i) begin : p_prom
    reg [5:0]  op_tx_bits;   // opcode: bits to send (0 = unknown) ...
    reg [4:0]  op_rx_bits;   // ... bits to receive - 1 ...
    reg        op_rx, op_rx_quads;  // ... something to receive, READ into the buffer
    reg        main_board_w, cmd_we, cmd_start, blk_start, blk_next;
    reg [2:0]  state_d;
    reg        cs_n_d, sclk_d;
    reg [31:0] sh_d, in_d;
    reg [5:0]  tx_left_d;
    reg [4:0]  rx_bits_d, rx_bit_d;
    reg        rx_on_d, rx_quads_d, stream_d;
    reg [6:0]  rx_idx_d, written_d, sent_d;
    reg [3:0]  gap_d;
    reg [2:0]  err_d;
    reg        main_board_r;

    // ---- the read selects, at every edge ----
    main_board_r = (raddr_i[15:12] == 4'd0) && (raddr_i[7:4] == 4'd0);
    rd_buf_q    <= !rst_i && (raddr_i[15:12] == 4'd2);
    rd_status_q <= !rst_i && main_board_r && (raddr_i[3:0] == 4'd8);
    rd_result_q <= !rst_i && main_board_r && (raddr_i[3:0] == 4'd9);

    if (rst_i || we_i || busy) begin
      // ---- opcodes ----
      op_tx_bits  = 6'd0;
      op_rx_bits  = 5'd0;
      op_rx       = 1'b0;
      op_rx_quads = 1'b0;
      case (wdata_i[31:24])
        8'h06, 8'h04, 8'hC7, 8'hB9: op_tx_bits = 6'd8;              // WREN WRDI BE DP
        8'h05: begin op_tx_bits = 6'd8;  op_rx = 1'b1; op_rx_bits = 5'd7;  end   // RDSR
        8'h9F: begin op_tx_bits = 6'd8;  op_rx = 1'b1; op_rx_bits = 5'd23; end   // RDID (3 bytes)
        8'h01: op_tx_bits = 6'd16;                                               // WRSR, data [23:16]
        8'hD8: op_tx_bits = 6'd32;                                               // SE
        8'hAB: begin op_tx_bits = 6'd32; op_rx = 1'b1; op_rx_bits = 5'd7;  end   // RES, 3 dummies
        8'h03: begin op_tx_bits = 6'd32; op_rx = 1'b1; op_rx_bits = 5'd31; op_rx_quads = 1'b1; end
        8'h0B: begin op_tx_bits = 6'd40; op_rx = 1'b1; op_rx_bits = 5'd31; op_rx_quads = 1'b1; end
        default: ;
      endcase
      main_board_w = (waddr_i[15:12] == 4'd0) && (waddr_i[7:4] == 4'd0);
      cmd_we       = we_i && main_board_w && (waddr_i[3:0] == 4'd8);
      cmd_start    = cmd_we && !busy && (op_tx_bits != 6'd0);
      blk_start    = blk_we && !busy && (blk_k == 7'd0) && blk_in_range;
      blk_next     = blk_we && stream_q && blk_in_range && (blk_k == written_q) && (blk_k != 7'd0);

      state_d    = state_q;
      cs_n_d     = cs_n_q;
      sclk_d     = sclk_q;
      sh_d       = sh_q;
      tx_left_d  = tx_left_q;
      rx_bits_d  = rx_bits_q;
      rx_bit_d   = rx_bit_q;
      rx_on_d    = rx_on_q;
      rx_quads_d = rx_quads_q;
      in_d       = in_q;
      rx_idx_d   = rx_idx_q;
      stream_d   = stream_q;
      written_d  = written_q;
      sent_d     = sent_q;
      gap_d      = gap_q;
      err_d      = err_q;

      // ---- the register side ----
      if (cmd_we) begin
        if (busy) err_d[0] = 1'b1;
        else if (op_tx_bits == 6'd0 && wdata_i[31:24] != 8'h00) err_d[2] = 1'b1;
      end
      if (blk_we && !blk_store) err_d[busy && blk_k == 7'd0 ? 0 : 1] = 1'b1;
      if (blk_next) written_d = written_q + 7'd1;

      // ---- the SPI side ----
      case (state_q)
        SIdle: begin
          if (cmd_start) begin
            sh_d       = wdata_i;
            tx_left_d  = op_tx_bits;
            rx_bits_d  = op_rx_bits;
            rx_on_d    = op_rx;
            rx_quads_d = op_rx_quads;
            state_d    = SSelect;
          end else if (blk_start) begin
            sh_d       = wdata_i;
            tx_left_d  = 6'd32;
            rx_on_d    = 1'b0;
            rx_quads_d = 1'b0;
            stream_d   = 1'b1;
            written_d  = 7'd1;
            sent_d     = 7'd1;
            state_d    = SSelect;
          end
          if (cmd_start || blk_start) begin
            in_d     = 32'd0;
            rx_bit_d = 5'd0;
            rx_idx_d = 7'd0;
            err_d    = 3'd0;
          end
        end
        SSelect: begin
          cs_n_d  = 1'b0;
          state_d = SRise;
        end
        SRise: begin
          sclk_d = 1'b1;
          if (tx_left_q == 6'd0) in_d = {in_q[30:0], miso_i};
          state_d = SFall;
        end
        SFall: begin
          sclk_d  = 1'b0;
          state_d = SRise;
          if (tx_left_q != 6'd0) begin
            sh_d      = {sh_q[30:0], 1'b0};
            tx_left_d = tx_left_q - 6'd1;
            if (tx_left_q == 6'd1) begin
              if (stream_q) state_d = (sent_q != written_q) ? SLoad : SEnd;
              else if (!rx_on_q) state_d = SEnd;
            end
          end else begin
            rx_bit_d = rx_bit_q + 5'd1;
            if (rx_bit_q == rx_bits_q) begin  // the last bit (of a quadlet, for READ)
              rx_bit_d = 5'd0;
              if (rx_quads_q) begin
                rx_idx_d = rx_idx_q + 7'd1;   // the quadlet goes to the buffer (rx_we)
                if (rx_idx_q == 7'd63) state_d = SEnd;
              end else begin
                state_d = SEnd;
              end
            end
          end
        end
        SLoad: begin
          sh_d      = tx_rdata;
          tx_left_d = 6'd32;
          sent_d    = sent_q + 7'd1;
          state_d   = SRise;
        end
        SEnd: begin
          cs_n_d = 1'b1;
          sh_d   = 32'd0;  // MOSI low between transactions
          // The result register is the receive register: the count once the transaction is over.
          if (stream_q) in_d = {25'd0, sent_q};
          else if (rx_quads_q) in_d = {25'd0, rx_idx_q};
          stream_d = 1'b0;
          gap_d    = GapLen;
          state_d  = SGap;
        end
        default: begin  // SGap
          gap_d = gap_q - 4'd1;
          if (gap_q <= 4'd1) state_d = SIdle;
        end
      endcase

      if (rst_i) begin
        state_d    = SIdle;
        cs_n_d     = 1'b1;
        sclk_d     = 1'b0;
        sh_d       = 32'd0;
        tx_left_d  = 6'd0;
        rx_bits_d  = 5'd0;
        rx_bit_d   = 5'd0;
        rx_on_d    = 1'b0;
        rx_quads_d = 1'b0;
        in_d       = 32'd0;
        rx_idx_d   = 7'd0;
        stream_d   = 1'b0;
        written_d  = 7'd0;
        sent_d     = 7'd0;
        gap_d      = 4'd0;
        err_d      = 3'd0;
      end

      state_q    <= state_d;
      cs_n_q     <= cs_n_d;
      sclk_q     <= sclk_d;
      sh_q       <= sh_d;
      tx_left_q  <= tx_left_d;
      rx_bits_q  <= rx_bits_d;
      rx_bit_q   <= rx_bit_d;
      rx_on_q    <= rx_on_d;
      rx_quads_q <= rx_quads_d;
      in_q       <= in_d;
      rx_idx_q   <= rx_idx_d;
      stream_q   <= stream_d;
      written_q  <= written_d;
      sent_q     <= sent_d;
      gap_q      <= gap_d;
      err_q      <= err_d;
    end
  end

  // ---- buffers: block-write quadlets (to send), READ quadlets (to the bus) ----
  prom_ram #(.AddrBits(7)) u_tx_ram (
    .clk_i   (clk_i),
    .we_i    (blk_store),
    .waddr_i (blk_k),
    .wdata_i (wdata_i),
    .raddr_i (sent_q),
    .rdata_o (tx_rdata)
  );

  prom_ram #(.AddrBits(6)) u_rx_ram (
    .clk_i   (clk_i),
    .we_i    (rx_we),
    .waddr_i (rx_idx_q[5:0]),
    .wdata_i (in_q),
    .raddr_i (raddr_i[5:0]),
    .rdata_o (rx_rdata)
  );

  // Read data one edge after the address: the buffer's registered output, or the state now.
  wire [31:0] status = {5'd0, err_q, 16'd0, cs_n_q, sclk_q, 1'b0, sh_q[31], stream_q, state_q};

  assign rdata_o = rd_buf_q ? rx_rdata : rd_status_q ? status : rd_result_q ? in_q : 32'd0;
  assign hit_o   = ((raddr_i[15:12] == 4'd0) && (raddr_i[7:4] == 4'd0)
                    && (raddr_i[3:0] == 4'd8 || raddr_i[3:0] == 4'd9))
                   || (raddr_i[15:12] == 4'd2);
  assign idle_o  = !busy;
  assign sclk_o  = sclk_q;
  assign mosi_o  = sh_q[31];
  assign cs_n_o  = cs_n_q;

  // Main-space address bits [11:8] are not decoded (as Rev 7); buffer reads use k mod 64.
  wire unused = &{1'b0, raddr_i[11:8]};

endmodule

`default_nettype wire
