// SPDX-License-Identifier: MIT
// Test stand-in for board_core (same ports, docs/board.md section 1) used until the portable core
// lands: it takes a whole frame, drops it if tuser is set, and sends it back with the destination
// MAC = the frame's source MAC and the source MAC = ours (FA:61:0E:13:94:0N). Not firmware.
`default_nettype none

module board_core (
  input  wire       clk_i,
  input  wire       rst_i,
  input  wire [3:0] board_id_i,
  input  wire [7:0] s_rx_tdata,
  input  wire       s_rx_tvalid,
  output wire       s_rx_tready,
  input  wire       s_rx_tlast,
  input  wire       s_rx_tuser,
  output wire [7:0] m_tx_tdata,
  output wire       m_tx_tvalid,
  input  wire       m_tx_tready,
  output wire       m_tx_tlast,
  input  wire [7:0] enc_a_i,
  input  wire [7:0] enc_b_i,
  input  wire [7:0] enc_i_i,
  input  wire       eth_init_ok_i,
  input  wire       eth_link_i,
  output wire       pwr_enable_o,
  output wire       relay_on_o,
  output wire [3:0] amp_enable_o,
  output wire       wdog_timeout_o
);

  reg [7:0]  mem [0:2047];
  reg        sending_q, sending_d;
  reg [10:0] wptr_q, wptr_d;
  reg [10:0] len_q, len_d;
  reg [10:0] rptr_q, rptr_d;
  reg [7:0]  rdata_q;

  wire [10:0] rptr_next = (m_tx_tvalid && m_tx_tready) ? rptr_q + 11'd1 : rptr_q;

  always @* begin
    sending_d = sending_q;
    wptr_d    = wptr_q;
    len_d     = len_q;
    rptr_d    = rptr_q;
    if (!sending_q && s_rx_tvalid) begin
      wptr_d = wptr_q + 11'd1;
      if (s_rx_tlast) begin
        wptr_d = 11'd0;
        if (!s_rx_tuser && wptr_q >= 11'd13) begin
          len_d     = wptr_q + 11'd1;
          sending_d = 1'b1;
          rptr_d    = 11'd0;
        end
      end
    end
    if (sending_q && m_tx_tready) begin
      rptr_d = rptr_q + 11'd1;
      if (rptr_q == len_q - 11'd1) sending_d = 1'b0;
    end
  end

  always @(posedge clk_i) begin
    if (rst_i) begin
      sending_q <= 1'b0;
      wptr_q    <= 11'd0;
      rptr_q    <= 11'd0;
    end else begin
      sending_q <= sending_d;
      wptr_q    <= wptr_d;
      rptr_q    <= rptr_d;
    end
    len_q <= len_d;
    if (!sending_q && s_rx_tvalid) mem[wptr_q] <= s_rx_tdata;
    // Reads one ahead: the byte at rptr after this edge.
    rdata_q <= mem[sending_d && !sending_q ? 11'd0 : rptr_next];
  end

  reg [7:0] tx_byte;
  always @* begin
    tx_byte = rdata_q;
    if (rptr_q < 11'd6) begin
      tx_byte = 8'h00;  // replaced below by the source MAC of the frame (bytes 6..11)
    end else if (rptr_q < 11'd12) begin
      case (rptr_q)
        11'd6:   tx_byte = 8'hFA;
        11'd7:   tx_byte = 8'h61;
        11'd8:   tx_byte = 8'h0E;
        11'd9:   tx_byte = 8'h13;
        11'd10:  tx_byte = 8'h94;
        default: tx_byte = {4'h0, board_id_i};
      endcase
    end
  end

  // Destination MAC of the reply = source MAC of the frame, kept while the frame comes in.
  reg [47:0] src_mac_q;
  always @(posedge clk_i) begin
    if (!sending_q && s_rx_tvalid && wptr_q >= 11'd6 && wptr_q < 11'd12) begin
      src_mac_q <= {src_mac_q[39:0], s_rx_tdata};
    end
  end
  wire [7:0] dst_byte = src_mac_q[47 - rptr_q[2:0] * 8 -: 8];

  assign s_rx_tready    = !sending_q;
  assign m_tx_tvalid    = sending_q;
  assign m_tx_tdata     = (rptr_q < 11'd6) ? dst_byte : tx_byte;
  assign m_tx_tlast     = sending_q && (rptr_q == len_q - 11'd1);
  assign pwr_enable_o   = eth_init_ok_i & eth_link_i;
  assign relay_on_o     = 1'b0;
  assign amp_enable_o   = 4'd0;
  assign wdog_timeout_o = 1'b0;

  wire unused = &{1'b0, enc_a_i, enc_b_i, enc_i_i};

endmodule

`default_nettype wire
