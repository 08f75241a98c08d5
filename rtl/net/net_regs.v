// SPDX-License-Identifier: MIT
// Network registers: IPADDR, ETHRES, and the drop/traffic counters at 0x4100 + k
// (docs/board.md section 7). Counters are 16 bits and saturate.
//
// The counters are plain registers (net_defs.vh: k = 0 frames received, 1 frames sent, k >= 2
// the frames dropped with code k), each with one assignment; nothing is evaluated between events
// (docs/rtl.md, "Simulation speed").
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
  output reg         hit_o,        // raddr_i is one of ours
  // state
  output wire [31:0] our_ip_o,
  output wire [7:0]  drops_o       // dropped frames mod 256
);

`include "net_defs.vh"

  reg [31:0] ip_q;
  reg [15:0] rx_q, tx_q;
  reg [15:0] mac_error_q, short_q, long_q, not_our_mac_q, ether_type_q, arp_q, ip_header_q;
  reg [15:0] ip_checksum_q, ip_protocol_q, icmp_q, udp_header_q, udp_checksum_q, udp_port_q;
  reg [15:0] fw_short_q, fw_tcode_q, fw_length_q, fw_dest_bus_q, fw_not_our_node_q, fw_bus_gen_q;
  reg [15:0] fw_too_long_q;
  reg [15:0] drops_q;
  reg [7:0]  drops8_q;
  reg        err_mac_q, err_ip_q, err_udp_q, err_dest_q;
  reg        last_udp_q;

  wire dropped = (stat_drop_i != DropNone);

  function [15:0] sat_inc;
    input [15:0] v;
    sat_inc = (v == 16'hFFFF) ? v : v + 16'd1;
  endfunction

  // A counter's next value when it counts (or at reset).
  function [15:0] bump;
    input [15:0] v;
    bump = rst_i ? 16'd0 : sat_inc(v);
  endfunction

  // The drop counter of a code (0 for codes that have none).
  function [15:0] drop_count;
    input [4:0] code;
    case (code)
      DropMacError:     drop_count = mac_error_q;
      DropShort:        drop_count = short_q;
      DropLong:         drop_count = long_q;
      DropNotOurMac:    drop_count = not_our_mac_q;
      DropEtherType:    drop_count = ether_type_q;
      DropArp:          drop_count = arp_q;
      DropIpHeader:     drop_count = ip_header_q;
      DropIpChecksum:   drop_count = ip_checksum_q;
      DropIpProtocol:   drop_count = ip_protocol_q;
      DropIcmp:         drop_count = icmp_q;
      DropUdpHeader:    drop_count = udp_header_q;
      DropUdpChecksum:  drop_count = udp_checksum_q;
      DropUdpPort:      drop_count = udp_port_q;
      DropFwShort:      drop_count = fw_short_q;
      DropFwTcode:      drop_count = fw_tcode_q;
      DropFwLength:     drop_count = fw_length_q;
      DropFwDestBus:    drop_count = fw_dest_bus_q;
      DropFwNotOurNode: drop_count = fw_not_our_node_q;
      DropFwBusGen:     drop_count = fw_bus_gen_q;
      DropFwTooLong:    drop_count = fw_too_long_q;
      default:          drop_count = 16'd0;
    endcase
  endfunction

  wire main_space = (waddr_i[15:12] == 4'd0) && (waddr_i[7:4] == 4'd0);
  wire ip_we      = we_i && main_space && waddr_i[3:0] == 4'd11;
  wire ethres_we  = we_i && main_space && waddr_i[3:0] == 4'd12;

  always @(posedge clk_i) begin : p_regs
    reg        err_mac_d, err_ip_d, err_udp_d, err_dest_d;

    if (rst_i || assign_ip_i || ip_we) begin
      ip_q <= rst_i ? 32'hFFFFFFFF : ip_we ? wdata_i : new_ip_i;
    end
    if (rst_i || stat_rx_i) rx_q <= bump(rx_q);
    if (rst_i || stat_tx_i) tx_q <= bump(tx_q);
    if (rst_i || stat_fw_i) last_udp_q <= rst_i ? 1'b0 : stat_fw_udp_i;

    if (rst_i || dropped || ethres_we) begin
      err_mac_d  = err_mac_q;
      err_ip_d   = err_ip_q;
      err_udp_d  = err_udp_q;
      err_dest_d = err_dest_q;
      if (ethres_we) begin
        err_mac_d  = 1'b0;
        err_ip_d   = 1'b0;
        err_udp_d  = 1'b0;
        err_dest_d = 1'b0;
      end
      if (dropped) begin
        case (stat_drop_i)
          DropMacError, DropShort, DropLong:            err_mac_d  = 1'b1;
          DropIpHeader, DropIpChecksum, DropIpProtocol: err_ip_d   = 1'b1;
          DropUdpHeader, DropUdpChecksum, DropUdpPort:  err_udp_d  = 1'b1;
          DropFwDestBus:                                err_dest_d = 1'b1;  // another node is no error
          default: ;
        endcase
      end
      if (rst_i) begin
        err_mac_d  = 1'b0;
        err_ip_d   = 1'b0;
        err_udp_d  = 1'b0;
        err_dest_d = 1'b0;
      end
      err_mac_q  <= err_mac_d;
      err_ip_q   <= err_ip_d;
      err_udp_q  <= err_udp_d;
      err_dest_q <= err_dest_d;
      if (rst_i || dropped) begin
        drops_q  <= bump(drops_q);
        drops8_q <= rst_i ? 8'd0 : drops8_q + 8'd1;
      end
      if (rst_i || stat_drop_i == DropMacError)     mac_error_q       <= bump(mac_error_q);
      if (rst_i || stat_drop_i == DropShort)        short_q           <= bump(short_q);
      if (rst_i || stat_drop_i == DropLong)         long_q            <= bump(long_q);
      if (rst_i || stat_drop_i == DropNotOurMac)    not_our_mac_q     <= bump(not_our_mac_q);
      if (rst_i || stat_drop_i == DropEtherType)    ether_type_q      <= bump(ether_type_q);
      if (rst_i || stat_drop_i == DropArp)          arp_q             <= bump(arp_q);
      if (rst_i || stat_drop_i == DropIpHeader)     ip_header_q       <= bump(ip_header_q);
      if (rst_i || stat_drop_i == DropIpChecksum)   ip_checksum_q     <= bump(ip_checksum_q);
      if (rst_i || stat_drop_i == DropIpProtocol)   ip_protocol_q     <= bump(ip_protocol_q);
      if (rst_i || stat_drop_i == DropIcmp)         icmp_q            <= bump(icmp_q);
      if (rst_i || stat_drop_i == DropUdpHeader)    udp_header_q      <= bump(udp_header_q);
      if (rst_i || stat_drop_i == DropUdpChecksum)  udp_checksum_q    <= bump(udp_checksum_q);
      if (rst_i || stat_drop_i == DropUdpPort)      udp_port_q        <= bump(udp_port_q);
      if (rst_i || stat_drop_i == DropFwShort)      fw_short_q        <= bump(fw_short_q);
      if (rst_i || stat_drop_i == DropFwTcode)      fw_tcode_q        <= bump(fw_tcode_q);
      if (rst_i || stat_drop_i == DropFwLength)     fw_length_q       <= bump(fw_length_q);
      if (rst_i || stat_drop_i == DropFwDestBus)    fw_dest_bus_q     <= bump(fw_dest_bus_q);
      if (rst_i || stat_drop_i == DropFwNotOurNode) fw_not_our_node_q <= bump(fw_not_our_node_q);
      if (rst_i || stat_drop_i == DropFwBusGen)     fw_bus_gen_q      <= bump(fw_bus_gen_q);
      if (rst_i || stat_drop_i == DropFwTooLong)    fw_too_long_q     <= bump(fw_too_long_q);
    end
  end

  // ---- reads (combinational; evaluated only for an address in this block's range) ----
  wire [31:0] ethres = {1'b1, 1'b0, eth_init_ok_i, err_mac_q, err_ip_q, err_udp_q, err_dest_q,
                        4'd0, last_udp_q, eth_link_i, 3'd0, drops_q};

  always @* begin
    rdata_o = 32'd0;
    hit_o   = 1'b0;
    if (raddr_i[15:12] == 4'd0 && raddr_i[7:4] == 4'd0) begin
      if (raddr_i[3:0] == 4'd11) begin
        rdata_o = ip_q;
        hit_o   = 1'b1;
      end else if (raddr_i[3:0] == 4'd12) begin
        rdata_o = ethres;
        hit_o   = 1'b1;
      end
    end else if (raddr_i[15:8] == 8'h41 && raddr_i[7:0] < NumCounters[7:0]) begin
      hit_o = 1'b1;
      case (raddr_i[4:0])
        5'd0:    rdata_o = {16'd0, rx_q};
        5'd1:    rdata_o = {16'd0, tx_q};
        default: rdata_o = {16'd0, drop_count(raddr_i[4:0])};
      endcase
    end
  end

  assign our_ip_o = ip_q;
  assign drops_o  = drops8_q;

endmodule

`default_nettype wire
