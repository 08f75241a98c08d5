// SPDX-License-Identifier: MIT
// Frame transmitter: streams bytes 0..len-1 of the reply buffer out, honouring back-pressure.
// Two cycles per byte at most (the buffer has a registered read port), which is twice the
// 100 Mb/s line rate at 49.152 MHz.
`default_nettype none

module eth_tx (
  input  wire        clk_i,
  input  wire        rst_i,
  input  wire        start_i,     // send a frame of len_i bytes (ignored while busy)
  input  wire [10:0] len_i,       // at least 1
  output wire        busy_o,
  // reply buffer read port (data one edge after the address)
  output wire [10:0] buf_raddr_o,
  input  wire [7:0]  buf_rdata_i,
  // frames out
  output wire [7:0]  m_tx_tdata,
  output wire        m_tx_tvalid,
  input  wire        m_tx_tready,
  output wire        m_tx_tlast
);

  reg        busy_q;
  reg        have_q;   // the buffer output holds byte idx_q
  reg [10:0] idx_q;
  reg [10:0] last_q;

  // One process; nothing happens between frames.
  always @(posedge clk_i) begin : p_tx
    reg        busy_d, have_d;
    reg [10:0] idx_d, last_d;
    if (rst_i || start_i || busy_q) begin
      busy_d = busy_q;
      have_d = have_q;
      idx_d  = idx_q;
      last_d = last_q;
      if (!busy_q) begin
        if (start_i) begin
          busy_d = 1'b1;
          have_d = 1'b0;
          idx_d  = 11'd0;
          last_d = len_i - 11'd1;
        end
      end else if (!have_q) begin
        have_d = 1'b1;  // the address was presented this cycle; data valid next cycle
      end else if (m_tx_tready) begin
        have_d = 1'b0;
        if (idx_q == last_q) begin
          busy_d = 1'b0;
        end else begin
          idx_d = idx_q + 11'd1;
        end
      end
      busy_q <= rst_i ? 1'b0 : busy_d;
      have_q <= rst_i ? 1'b0 : have_d;
      idx_q  <= rst_i ? 11'd0 : idx_d;
      last_q <= rst_i ? 11'd0 : last_d;
    end
  end

  assign busy_o      = busy_q;
  assign buf_raddr_o = idx_q;
  assign m_tx_tdata  = buf_rdata_i;
  assign m_tx_tvalid = busy_q & have_q;
  assign m_tx_tlast  = busy_q & have_q & (idx_q == last_q);

endmodule

`default_nettype wire
