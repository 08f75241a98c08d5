// SPDX-License-Identifier: MIT
// What to do with a received frame (docs/board.md sections 2-4): a combinational decision over
// the header register, the frame length and the checksums taken by eth_rx.
//
// action_o: 0 drop, 1 ARP reply, 2 ICMP echo reply, 3 quadlet read, 4 quadlet write,
//           5 block read, 6 block write, 7 extra-data-only reply (a refused read)
// drop_o:   the drop counter to bump (docs/board.md section 7: 2..21), 0 for none
`default_nettype none

module net_classify (
  input  wire [511:0] hdr_i,        // frame bytes 0..63, byte k at [511-8k -: 8]
  input  wire [11:0]  len_i,        // frame length in bytes (saturating)
  input  wire         mac_err_i,
  input  wire [15:0]  ip_sum_i,     // folded sum of the IPv4 header
  input  wire [15:0]  l4_sum_i,     // folded sum of the IPv4 payload
  input  wire [31:0]  our_ip_i,     // IPADDR register: first octet in [7:0]
  input  wire [3:0]   board_id_i,
  output reg  [2:0]   action_o,
  output reg  [4:0]   drop_o,
  output reg          assign_ip_o,  // adopt new_ip_o as our IP (unassigned rules)
  output reg  [31:0]  new_ip_o,     // in IPADDR format
  output reg          via_udp_o,    // the request came by UDP (else raw Ethernet)
  output reg  [10:0]  fw_base_o,    // byte offset of FwCtrl in the frame (42 UDP, 14 raw)
  output wire         is_fw_o       // a 1394 request reached section 4 (accepted or not)
);

  localparam [2:0] ActDrop = 3'd0, ActArp = 3'd1, ActIcmp = 3'd2, ActQRead = 3'd3,
                   ActQWrite = 3'd4, ActBRead = 3'd5, ActBWrite = 3'd6, ActExtraOnly = 3'd7;

  localparam [4:0] DropMacError = 5'd2, DropShort = 5'd3, DropLong = 5'd4, DropNotOurMac = 5'd5,
                   DropEtherType = 5'd6, DropArp = 5'd7, DropIpHeader = 5'd8,
                   DropIpChecksum = 5'd9, DropIpProtocol = 5'd10, DropIcmp = 5'd11,
                   DropUdpHeader = 5'd12, DropUdpChecksum = 5'd13, DropUdpPort = 5'd14,
                   DropFwShort = 5'd15, DropFwTcode = 5'd16, DropFwLength = 5'd17,
                   DropFwDestBus = 5'd18, DropFwNotOurNode = 5'd19, DropFwBusGen = 5'd20,
                   DropFwTooLong = 5'd21;

  // ---- header fields ----
  function [7:0] hbyte;
    input [511:0] h;
    input integer k;
    begin
      hbyte = h[511 - 8*k -: 8];
    end
  endfunction

  wire [47:0] dst_mac  = hdr_i[511 -: 48];
  wire [15:0] etype    = hdr_i[511 - 96 -: 16];
  // ARP
  wire [15:0] arp_htype = hdr_i[511 - 8*14 -: 16];
  wire [15:0] arp_ptype = hdr_i[511 - 8*16 -: 16];
  wire [7:0]  arp_hlen  = hbyte(hdr_i, 18);
  wire [7:0]  arp_plen  = hbyte(hdr_i, 19);
  wire [15:0] arp_oper  = hdr_i[511 - 8*20 -: 16];
  wire [31:0] arp_tpa   = hdr_i[511 - 8*38 -: 32];
  // IPv4
  wire [7:0]  ip_vihl   = hbyte(hdr_i, 14);
  wire [15:0] ip_total  = hdr_i[511 - 8*16 -: 16];
  wire [13:0] ip_frag   = hdr_i[511 - 8*20 - 2 -: 14];  // MF and fragment offset
  wire [7:0]  ip_proto  = hbyte(hdr_i, 23);
  wire [31:0] ip_src    = hdr_i[511 - 8*26 -: 32];
  wire [31:0] ip_dst    = hdr_i[511 - 8*30 -: 32];
  // UDP / ICMP
  wire [15:0] udp_dport = hdr_i[511 - 8*36 -: 16];
  wire [15:0] udp_len   = hdr_i[511 - 8*38 -: 16];
  wire [15:0] udp_cksum = hdr_i[511 - 8*40 -: 16];
  wire [7:0]  icmp_type = hbyte(hdr_i, 34);
  wire [7:0]  icmp_code = hbyte(hdr_i, 35);

  // IPADDR holds the first octet in [7:0]; frame fields are big-endian.
  function [31:0] swap32;
    input [31:0] v;
    begin
      swap32 = {v[7:0], v[15:8], v[23:16], v[31:24]};
    end
  endfunction

  wire [31:0] our_ip_be  = swap32(our_ip_i);
  wire        unassigned = (our_ip_i == 32'hFFFFFFFF);
  wire [47:0] our_mac    = {44'hFA610E13940, board_id_i};
  wire        mac_ok     = (dst_mac == our_mac) || (dst_mac == 48'hFFFFFFFFFFFF);

  // UDP checksum with the pseudo-header (source, destination, protocol 17, UDP length).
  wire [19:0] pseudo = {4'd0, l4_sum_i} + {4'd0, ip_src[31:16]} + {4'd0, ip_src[15:0]} +
                       {4'd0, ip_dst[31:16]} + {4'd0, ip_dst[15:0]} + 20'd17 + {4'd0, udp_len};
  wire [16:0] pseudo_1 = {1'b0, pseudo[15:0]} + {13'd0, pseudo[19:16]};
  wire [15:0] udp_sum  = pseudo_1[15:0] + {15'd0, pseudo_1[16]};

  // ---- the 1394 request, at either payload offset ----
  wire        raw        = (etype[15:10] == 6'd0);
  wire [10:0] base       = raw ? 11'd14 : 11'd42;
  // Q0 at base+2, Q3 at base+14: destination id (Q0[31:16]), tcode (Q0[7:4]), block length (Q3[31:16]).
  wire [15:0]  dest      = raw ? hdr_i[511 - 8*16 -: 16] : hdr_i[511 - 8*44 -: 16];
  wire [3:0]   tcode     = raw ? hdr_i[511 - 8*19 -: 4] : hdr_i[511 - 8*47 -: 4];
  wire [15:0]  blen      = raw ? hdr_i[511 - 8*28 -: 16] : hdr_i[511 - 8*56 -: 16];
  wire [7:0]   fw_gen    = raw ? hbyte(hdr_i, 15) : hbyte(hdr_i, 43);
  wire [5:0]   node      = dest[5:0];
  wire         bcast     = (node == 6'h3F);

  reg        is_fw;     // a 1394 request that passed the Ethernet/IP/UDP checks
  reg [15:0] fw_len_o;  // bytes of 1394 packet after FwCtrl

  assign is_fw_o = is_fw;

  always @* begin
    is_fw       = 1'b0;
    action_o    = ActDrop;
    drop_o      = 5'd0;
    assign_ip_o = 1'b0;
    new_ip_o    = our_ip_i;
    via_udp_o   = 1'b0;
    fw_base_o   = base;
    fw_len_o    = 16'd0;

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
      fw_len_o = (len_i < 12'd16) ? 16'd0 : {4'd0, len_i - 12'd16};
      is_fw    = 1'b1;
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
          ip_total > {4'd0, len_i} - 16'd14 || ip_frag != 14'd0) begin
        drop_o = DropIpHeader;
      end else if (ip_sum_i != 16'hFFFF) begin
        drop_o = DropIpChecksum;
      end else begin
        if (unassigned && ip_dst[7:0] != 8'hFF) begin
          assign_ip_o = 1'b1;
          new_ip_o    = swap32(ip_dst);
        end
        if (ip_proto == 8'd1) begin
          if (ip_total < 16'd28 || l4_sum_i != 16'hFFFF || icmp_type != 8'd8 || icmp_code != 8'd0) begin
            drop_o = DropIcmp;
          end else begin
            action_o = ActIcmp;
          end
        end else if (ip_proto == 8'd17) begin
          if (udp_len < 16'd8 || udp_len != ip_total - 16'd20) begin
            drop_o = DropUdpHeader;
          end else if (udp_cksum != 16'd0 && udp_sum != 16'hFFFF) begin
            drop_o = DropUdpChecksum;
          end else if (udp_dport != 16'd1394) begin
            drop_o = DropUdpPort;
          end else begin
            via_udp_o = 1'b1;
            fw_len_o  = (udp_len < 16'd10) ? 16'd0 : udp_len - 16'd10;
            is_fw     = 1'b1;
          end
        end else begin
          drop_o = DropIpProtocol;
        end
      end
    end else begin
      drop_o = DropEtherType;
    end

    // The 1394 request.
    if (is_fw) begin
      if (fw_len_o < 16'd16) begin
        drop_o = DropFwShort;
      end else if (tcode != 4'd0 && tcode != 4'd1 && tcode != 4'd4 && tcode != 4'd5) begin
        drop_o = DropFwTcode;
      end else if ((tcode == 4'd0 && fw_len_o < 16'd20) ||
                   (tcode == 4'd5 && (fw_len_o < 16'd20 || blen == 16'd0 || blen[1:0] != 2'd0)) ||
                   (tcode == 4'd1 && (fw_len_o < 16'd20 || blen == 16'd0 || blen[1:0] != 2'd0 ||
                                      {1'b0, blen} > {1'b0, fw_len_o} - 17'd20))) begin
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

endmodule

`default_nettype wire
