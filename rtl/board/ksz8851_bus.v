// SPDX-License-Identifier: MIT
// One access to the KSZ8851-16MLL asynchronous 16-bit bus: a register read/write (command cycle
// then data cycle) or a bare data cycle (QMU FIFO access while RXQCR.SDA is set).
//
// Timing, in sysclk cycles (49.152 MHz, 20.345 ns):
//   cycle 0            SETUP  CSn low, CMD and (for a write) SD driven, strobes high
//   cycles 1..Strobe   LOW    RDn or WRn low (3 cycles = 61 ns; the chip needs >= 40 ns low and
//                             drives read data <= 32 ns after RDn falls); read data is sampled
//                             at the edge that ends the last LOW cycle
//   cycle Strobe+1     HOLD   strobes high, CMD and SD still held (>= 20 ns hold)
// so a data cycle takes 5 sysclk and a register access 10 (as the reference: 5 sysclk/word).
//
// Command word on SD (16-bit bus mode, from the chip's step-by-step guide):
//   [15:12] byte enables BE3..BE0: 4'b0011 for a 16-bit register at addr%4 == 0,
//           4'b1100 at addr%4 == 2   [11:8] 0   [7:0] register address
// Data is little-endian on SD: the first FIFO byte is SD[7:0].
`default_nettype none

module ksz8851_bus #(
  parameter integer StrobeCycles = 3  // RDn/WRn low time in sysclk cycles (>= 2 for 40 ns)
) (
  input  wire        clk_i,
  input  wire        rst_i,
  // ---- access request: start_i is accepted when busy_o is low ----
  input  wire        start_i,
  input  wire [1:0]  kind_i,   // 0 register read, 1 register write, 2 data read, 3 data write
  input  wire [7:0]  addr_i,   // register address (even); unused for data cycles
  input  wire [15:0] wdata_i,
  output wire        busy_o,
  output wire        done_o,   // one-cycle strobe: the access has ended, rdata_o is valid
  output wire [15:0] rdata_o,
  // ---- chip pins ----
  output wire        cs_n_o,
  output wire        rd_n_o,
  output wire        wr_n_o,
  output wire        cmd_o,
  output wire [15:0] sd_o,
  output wire        sd_oe_o,
  input  wire [15:0] sd_i
);

  localparam [1:0] KindRegRead  = 2'd0;
  localparam [1:0] KindRegWrite = 2'd1;
  localparam [1:0] KindDataRead = 2'd2;

  localparam [1:0] StIdle  = 2'd0;
  localparam [1:0] StSetup = 2'd1;
  localparam [1:0] StLow   = 2'd2;
  localparam [1:0] StHold  = 2'd3;

  localparam integer LastLowI = StrobeCycles - 1;
  localparam [2:0]   LastLow  = LastLowI[2:0];

  reg [1:0]  state_q, state_d;
  reg        cmd_phase_q, cmd_phase_d;  // 1: the command cycle of a register access
  reg [1:0]  kind_q, kind_d;
  reg [7:0]  addr_q, addr_d;
  reg [15:0] wdata_q, wdata_d;
  reg [2:0]  cnt_q, cnt_d;
  reg [15:0] rdata_q, rdata_d;
  reg        done_q, done_d;
  // registered pins
  reg        cs_n_q, cs_n_d;
  reg        rd_n_q, rd_n_d;
  reg        wr_n_q, wr_n_d;
  reg        cmd_q, cmd_d;
  reg [15:0] sd_q, sd_d;
  reg        sd_oe_q, sd_oe_d;

  wire       is_read = (kind_q == KindRegRead) || (kind_q == KindDataRead);

  always @* begin
    state_d     = state_q;
    cmd_phase_d = cmd_phase_q;
    kind_d      = kind_q;
    addr_d      = addr_q;
    wdata_d     = wdata_q;
    cnt_d       = cnt_q;
    rdata_d     = rdata_q;
    done_d      = 1'b0;

    case (state_q)
      StIdle: begin
        if (start_i) begin
          kind_d      = kind_i;
          addr_d      = addr_i;
          wdata_d     = wdata_i;
          cmd_phase_d = (kind_i == KindRegRead) || (kind_i == KindRegWrite);
          state_d     = StSetup;
        end
      end
      StSetup: begin
        cnt_d   = 3'd0;
        state_d = StLow;
      end
      StLow: begin
        cnt_d = cnt_q + 3'd1;
        if (cnt_q == LastLow) begin
          if (!cmd_phase_q && is_read) rdata_d = sd_i;
          state_d = StHold;
        end
      end
      StHold: begin
        if (cmd_phase_q) begin
          cmd_phase_d = 1'b0;
          state_d     = StSetup;
        end else begin
          done_d  = 1'b1;
          state_d = StIdle;
        end
      end
      default: state_d = StIdle;
    endcase

    // Pins for the next cycle, from the next state (registered: glitch-free, packable in IOBs).
    cs_n_d  = (state_d == StIdle);
    cmd_d   = cmd_phase_d;
    sd_d    = cmd_phase_d ? {byte_en_d(addr_d[1]), 4'h0, addr_d} : wdata_d;
    sd_oe_d = (state_d != StIdle) && (cmd_phase_d || !read_kind(kind_d));
    rd_n_d  = !((state_d == StLow) && !cmd_phase_d && read_kind(kind_d));
    wr_n_d  = !((state_d == StLow) && (cmd_phase_d || !read_kind(kind_d)));
    if (state_d == StIdle) begin
      cmd_d = 1'b0;
      sd_d  = 16'h0000;
    end
  end

  // Byte enables of a 16-bit register from address bit 1 (addr%4 == 2 selects the upper half).
  function [3:0] byte_en_d;
    input a1;
    begin
      byte_en_d = a1 ? 4'b1100 : 4'b0011;
    end
  endfunction

  function read_kind;
    input [1:0] k;
    begin
      read_kind = (k == KindRegRead) || (k == KindDataRead);
    end
  endfunction

  always @(posedge clk_i) begin
    if (rst_i) begin
      state_q     <= StIdle;
      cmd_phase_q <= 1'b0;
      done_q      <= 1'b0;
      cs_n_q      <= 1'b1;
      rd_n_q      <= 1'b1;
      wr_n_q      <= 1'b1;
      cmd_q       <= 1'b0;
      sd_oe_q     <= 1'b0;
    end else begin
      state_q     <= state_d;
      cmd_phase_q <= cmd_phase_d;
      done_q      <= done_d;
      cs_n_q      <= cs_n_d;
      rd_n_q      <= rd_n_d;
      wr_n_q      <= wr_n_d;
      cmd_q       <= cmd_d;
      sd_oe_q     <= sd_oe_d;
    end
    kind_q  <= kind_d;
    addr_q  <= addr_d;
    wdata_q <= wdata_d;
    cnt_q   <= cnt_d;
    rdata_q <= rdata_d;
    sd_q    <= sd_d;
  end

  assign busy_o  = (state_q != StIdle);
  assign done_o  = done_q;
  assign rdata_o = rdata_q;
  assign cs_n_o  = cs_n_q;
  assign rd_n_o  = rd_n_q;
  assign wr_n_o  = wr_n_q;
  assign cmd_o   = cmd_q;
  assign sd_o    = sd_q;
  assign sd_oe_o = sd_oe_q;

endmodule

`default_nettype wire
