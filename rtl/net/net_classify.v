// SPDX-License-Identifier: MIT
// What to do with a received frame (docs/board.md sections 2-4): a combinational decision over
// the header register, the frame length and the checksums taken by eth_rx, made in the cycle
// after the frame's last byte (valid_i). Header offsets, actions and drop codes: net_defs.vh.
//
// action_o: 0 drop, 1 ARP reply, 2 ICMP echo reply, 3 quadlet read, 4 quadlet write,
//           5 block read, 6 block write, 7 extra-data-only reply (a refused read)
// drop_o:   the drop counter to bump (docs/board.md section 7: 2..21), 0 for none
`default_nettype none

module net_classify (
  input  wire         valid_i,      // a frame was just taken (eth_rx done): decide it
  input  wire [511:0] hdr_i,        // frame bytes 0..63, byte k at [511-8k -: 8]
  input  wire [11:0]  len_i,        // frame length in bytes (saturating)
  input  wire         mac_err_i,
  input  wire [15:0]  ip_sum_i,     // folded sum of the IPv4 header
  input  wire [15:0]  l4_sum_i,     // folded sum of the IPv4 payload
  input  wire [15:0]  udp_sum_i,    // the same with the UDP pseudo-header (eth_rx)
  input  wire [31:0]  our_ip_i,     // IPADDR register: first octet in [7:0]
  input  wire [3:0]   board_id_i,
  input  wire [47:0]  our_mac_i,
  output reg  [2:0]   action_o,
  output reg  [4:0]   drop_o,
  output reg          assign_ip_o,  // adopt new_ip_o as our IP (unassigned rules)
  output reg  [31:0]  new_ip_o,     // in IPADDR format
  output reg          via_udp_o,    // the request came by UDP (else raw Ethernet)
  output reg  [10:0]  fw_base_o,    // byte offset of FwCtrl in the frame (42 UDP, 14 raw)
  output reg          is_fw_o       // a 1394 request reached section 4 (accepted or not)
);

`include "net_defs.vh"

  // IPADDR holds the first octet in [7:0]; frame fields are big-endian.
  function [31:0] swap32;
    input [31:0] v;
    begin
      swap32 = {v[7:0], v[15:8], v[23:16], v[31:24]};
    end
  endfunction

  // The decision is made only while valid_i: the header is decoded in that cycle alone
  // (docs/rtl.md, "Simulation speed"); otherwise every output holds its default.
  always @* begin : p_decide
    reg [47:0] dst_mac;
    reg [15:0] etype, arp_htype, arp_ptype, arp_oper, ip_total, ip_frag, udp_dport, udp_len;
    reg [15:0] udp_cksum, dest, blen, fw_len;
    reg [7:0]  arp_hlen, arp_plen, ip_vihl, ip_proto, icmp_type, icmp_code, fw_gen;
    reg [31:0] arp_tpa, ip_dst, our_ip_be;
    reg        unassigned, mac_ok, raw, bcast;
    reg [3:0]  tcode;
    reg [5:0]  node;
    reg [10:0] base;

    action_o    = ActDrop;
    drop_o      = DropNone;
    assign_ip_o = 1'b0;
    new_ip_o    = our_ip_i;
    via_udp_o   = 1'b0;
    fw_base_o   = FwBaseUdp;
    is_fw_o     = 1'b0;

    if (valid_i) begin
      // ---- header fields ----
      dst_mac   = `NET_HDR(hdr_i, EthDst, 48);
      etype     = `NET_HDR(hdr_i, EthType, 16);
      arp_htype = `NET_HDR(hdr_i, ArpHtype, 16);
      arp_ptype = `NET_HDR(hdr_i, ArpPtype, 16);
      arp_hlen  = `NET_HDR(hdr_i, ArpHlen, 8);
      arp_plen  = `NET_HDR(hdr_i, ArpPlen, 8);
      arp_oper  = `NET_HDR(hdr_i, ArpOper, 16);
      arp_tpa   = `NET_HDR(hdr_i, ArpTpa, 32);
      ip_vihl   = `NET_HDR(hdr_i, IpVihl, 8);
      ip_total  = `NET_HDR(hdr_i, IpTotal, 16);
      ip_frag   = `NET_HDR(hdr_i, IpFrag, 16) & 16'h3FFF;  // MF and fragment offset
      ip_proto  = `NET_HDR(hdr_i, IpProto, 8);
      ip_dst    = `NET_HDR(hdr_i, IpDst, 32);
      udp_dport = `NET_HDR(hdr_i, UdpDport, 16);
      udp_len   = `NET_HDR(hdr_i, UdpLen, 16);
      udp_cksum = `NET_HDR(hdr_i, UdpCksum, 16);
      icmp_type = `NET_HDR(hdr_i, IcmpType, 8);
      icmp_code = `NET_HDR(hdr_i, IcmpCode, 8);

      our_ip_be  = swap32(our_ip_i);
      unassigned = (our_ip_i == 32'hFFFFFFFF);
      mac_ok     = (dst_mac == our_mac_i) || (dst_mac == 48'hFFFFFFFFFFFF);

      // ---- the 1394 request, at either payload offset ----
      raw    = (etype[15:10] == 6'd0);
      base   = raw ? FwBaseRaw : FwBaseUdp;
      dest   = raw ? `NET_HDR(hdr_i, EthPayload + FwQ0, 16)
                   : `NET_HDR(hdr_i, UdpPayload + FwQ0, 16);
      tcode  = raw ? `NET_HDR(hdr_i, EthPayload + FwQ0 + 3, 4)
                   : `NET_HDR(hdr_i, UdpPayload + FwQ0 + 3, 4);
      blen   = raw ? `NET_HDR(hdr_i, EthPayload + FwQ3, 16)
                   : `NET_HDR(hdr_i, UdpPayload + FwQ3, 16);
      fw_gen = raw ? `NET_HDR(hdr_i, EthPayload + FwGen, 8)
                   : `NET_HDR(hdr_i, UdpPayload + FwGen, 8);
      node   = dest[5:0];
      bcast  = (node == 6'h3F);
      fw_len = 16'd0;  // bytes of 1394 packet after FwCtrl

      fw_base_o = base;

      if (mac_err_i) begin
        drop_o = DropMacError;
      end else if (len_i < 12'd14) begin
        drop_o = DropShort;
      end else if (len_i > 12'd1518) begin
        drop_o = DropLong;
      end else if (!mac_ok) begin
        drop_o = DropNotOurMac;
      end else if (raw) begin
        // raw 1394: the payload runs to the end of the frame
        fw_len  = (len_i < 12'd16) ? 16'd0 : {4'd0, len_i - 12'd16};
        is_fw_o = 1'b1;
      end else if (etype == 16'h0806) begin
        if (len_i >= 12'd42 && arp_htype == 16'd1 && arp_ptype == 16'h0800 && arp_hlen == 8'd6 &&
            arp_plen == 8'd4 && arp_oper == 16'd1 && (unassigned || arp_tpa == our_ip_be)) begin
          action_o = ActArp;
          if (unassigned) begin
            assign_ip_o = 1'b1;
            new_ip_o    = swap32(arp_tpa);
          end
        end else begin
          drop_o = DropArp;
        end
      end else if (etype == 16'h0800) begin
        if (len_i < 12'd34 || ip_vihl != 8'h45 || ip_total < 16'd20 ||
            ip_total > {4'd0, len_i} - 16'd14 || ip_frag != 16'd0) begin
          drop_o = DropIpHeader;
        end else if (ip_sum_i != 16'hFFFF) begin
          drop_o = DropIpChecksum;
        end else begin
          if (unassigned && ip_dst[7:0] != 8'hFF) begin
            assign_ip_o = 1'b1;
            new_ip_o    = swap32(ip_dst);
          end
          if (ip_proto == 8'd1) begin
            if (ip_total < 16'd28 || l4_sum_i != 16'hFFFF || icmp_type != 8'd8 ||
                icmp_code != 8'd0) begin
              drop_o = DropIcmp;
            end else begin
              action_o = ActIcmp;
            end
          end else if (ip_proto == 8'd17) begin
            if (udp_len < 16'd8 || udp_len != ip_total - 16'd20) begin
              drop_o = DropUdpHeader;
            end else if (udp_cksum != 16'd0 && udp_sum_i != 16'hFFFF) begin
              drop_o = DropUdpChecksum;
            end else if (udp_dport != 16'd1394) begin
              drop_o = DropUdpPort;
            end else begin
              via_udp_o = 1'b1;
              fw_len    = (udp_len < 16'd10) ? 16'd0 : udp_len - 16'd10;
              is_fw_o   = 1'b1;
            end
          end else begin
            drop_o = DropIpProtocol;
          end
        end
      end else begin
        drop_o = DropEtherType;
      end

      // The 1394 request.
      if (is_fw_o) begin
        if (fw_len < 16'd16) begin
          drop_o = DropFwShort;
        end else if (tcode != 4'd0 && tcode != 4'd1 && tcode != 4'd4 && tcode != 4'd5) begin
          drop_o = DropFwTcode;
        end else if ((tcode == 4'd0 && fw_len < 16'd20) ||
                     (tcode == 4'd5 && (fw_len < 16'd20 || blen == 16'd0 || blen[1:0] != 2'd0)) ||
                     (tcode == 4'd1 && (fw_len < 16'd20 || blen == 16'd0 || blen[1:0] != 2'd0 ||
                                        {1'b0, blen} > {1'b0, fw_len} - 17'd20))) begin
          drop_o = DropFwLength;
        end else if (dest[15:6] != 10'h3FF) begin
          drop_o = DropFwDestBus;
        end else if (node != {2'b00, board_id_i} && !bcast) begin
          drop_o = DropFwNotOurNode;
        end else if (fw_gen != 8'd0 && !bcast) begin
          drop_o = DropFwBusGen;
          if (tcode == 4'd4 || tcode == 4'd5) begin
            action_o = ActExtraOnly;
          end
        end else if (tcode == 4'd5 && blen > 16'd1440) begin
          drop_o   = DropFwTooLong;
          action_o = ActExtraOnly;
        end else begin
          case (tcode)
            4'd4:    action_o = ActQRead;
            4'd0:    action_o = ActQWrite;
            4'd5:    action_o = ActBRead;
            default: action_o = ActBWrite;
          endcase
        end
      end
    end
  end

endmodule

`default_nettype wire
