// SPDX-License-Identifier: MIT
// Network registers: IPADDR, ETHRES, and the drop/traffic counters at 0x4100 + k
// (docs/board.md section 7). Counters are 16 bits and saturate.
`default_nettype none

module net_regs (
  input  wire        clk_i,
  input  wire        rst_i,
  input  wire        eth_init_ok_i,
  input  wire        eth_link_i,
  // events from net_engine
  input  wire        stat_rx_i,
  input  wire [4:0]  stat_drop_i,
  input  wire        stat_tx_i,
  input  wire        stat_fw_i,
  input  wire        stat_fw_udp_i,
  input  wire        assign_ip_i,
  input  wire [31:0] new_ip_i,
  // register bus (writes to IPADDR, ETHRES; reads combinational)
  input  wire        we_i,
  input  wire [15:0] waddr_i,
  input  wire [31:0] wdata_i,
  input  wire [15:0] raddr_i,
  output reg  [31:0] rdata_o,
  output wire        hit_o,        // raddr_i is one of ours
  // state
  output wire [31:0] our_ip_o,
  output wire [7:0]  drops_o       // dropped frames mod 256
);

  localparam integer NumCounters = 22;

  reg [31:0] ip_q, ip_d;
  reg [15:0] cnt_q [0:NumCounters-1];
  reg [15:0] drops_q, drops_d;
  reg [7:0]  drops8_q, drops8_d;
  reg        err_mac_q, err_mac_d, err_ip_q, err_ip_d, err_udp_q, err_udp_d, err_dest_q, err_dest_d;
  reg        last_udp_q, last_udp_d;

  wire main_space = (waddr_i[15:12] == 4'd0) && (waddr_i[7:4] == 4'd0);
  wire dropped    = (stat_drop_i != 5'd0);

  always @* begin
    ip_d       = ip_q;
    drops_d    = drops_q;
    drops8_d   = drops8_q;
    err_mac_d  = err_mac_q;
    err_ip_d   = err_ip_q;
    err_udp_d  = err_udp_q;
    err_dest_d = err_dest_q;
    last_udp_d = last_udp_q;

    if (assign_ip_i) ip_d = new_ip_i;
    if (we_i && main_space && waddr_i[3:0] == 4'd11) ip_d = wdata_i;
    if (we_i && main_space && waddr_i[3:0] == 4'd12) begin
      err_mac_d  = 1'b0;
      err_ip_d   = 1'b0;
      err_udp_d  = 1'b0;
      err_dest_d = 1'b0;
    end
    if (dropped) begin
      if (drops_q != 16'hFFFF) drops_d = drops_q + 16'd1;
      drops8_d = drops8_q + 8'd1;
      case (stat_drop_i)
        5'd2, 5'd3, 5'd4:    err_mac_d  = 1'b1;
        5'd8, 5'd9, 5'd10:   err_ip_d   = 1'b1;
        5'd12, 5'd13, 5'd14: err_udp_d  = 1'b1;
        5'd18:               err_dest_d = 1'b1;  // destination bus (another node is no error)
        default: ;
      endcase
    end
    if (stat_fw_i) last_udp_d = stat_fw_udp_i;
  end

  integer k;
  always @(posedge clk_i) begin
    if (rst_i) begin
      ip_q       <= 32'hFFFFFFFF;
      drops_q    <= 16'd0;
      drops8_q   <= 8'd0;
      err_mac_q  <= 1'b0;
      err_ip_q   <= 1'b0;
      err_udp_q  <= 1'b0;
      err_dest_q <= 1'b0;
      last_udp_q <= 1'b0;
      for (k = 0; k < NumCounters; k = k + 1) cnt_q[k] <= 16'd0;
    end else begin
      ip_q       <= ip_d;
      drops_q    <= drops_d;
      drops8_q   <= drops8_d;
      err_mac_q  <= err_mac_d;
      err_ip_q   <= err_ip_d;
      err_udp_q  <= err_udp_d;
      err_dest_q <= err_dest_d;
      last_udp_q <= last_udp_d;
      for (k = 0; k < NumCounters; k = k + 1) begin
        if (((k == 0) && stat_rx_i) || ((k == 1) && stat_tx_i) ||
            ((k >= 2) && (stat_drop_i == k[4:0]))) begin
          if (cnt_q[k] != 16'hFFFF) cnt_q[k] <= cnt_q[k] + 16'd1;
        end
      end
    end
  end

  wire [31:0] ethres = {1'b1, 1'b0, eth_init_ok_i, err_mac_q, err_ip_q, err_udp_q, err_dest_q,
                        4'd0, last_udp_q, eth_link_i, 3'd0, drops_q};
  wire        rmain  = (raddr_i[15:12] == 4'd0) && (raddr_i[7:4] == 4'd0);
  wire        rcnt   = (raddr_i[15:8] == 8'h41) && (raddr_i[7:0] < 8'd22);

  always @* begin
    rdata_o = 32'd0;
    if (rmain && raddr_i[3:0] == 4'd11) rdata_o = ip_q;
    if (rmain && raddr_i[3:0] == 4'd12) rdata_o = ethres;
    if (rcnt) rdata_o = {16'd0, cnt_q[raddr_i[4:0]]};
  end

  assign hit_o    = (rmain && (raddr_i[3:0] == 4'd11 || raddr_i[3:0] == 4'd12)) || rcnt;
  assign our_ip_o = ip_q;
  assign drops_o  = drops8_q;

endmodule

`default_nettype wire
