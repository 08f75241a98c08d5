-- SPDX-License-Identifier: MIT
-- Wireshark dissector for the dVRK FPGA1394 1394-over-UDP protocol (UDP port 1394), as petmoco
-- speaks it. Wire format: docs/protocol.md. Use: wireshark -X lua_script:petmoco_dvrk.lua, or copy
-- it to ~/.local/lib/wireshark/plugins/. Requests go to port 1394: 2-byte FwCtrl + 1394 packet.
-- Replies come from port 1394: 1394 packet + 8 bytes of extra data (8 bytes alone = extra only).

local dvrk = Proto("dvrk", "dVRK FPGA1394 1394-over-UDP")
local PORT = 1394

local tcode_names = {
  [0] = "QWRITE", [1] = "BWRITE", [4] = "QREAD", [5] = "BREAD",
  [6] = "QRESPONSE", [7] = "BRESPONSE",
}

local f = dvrk.fields
f.request = ProtoField.bool("dvrk.request", "Request")
f.reply = ProtoField.bool("dvrk.reply", "Reply")
f.malformed = ProtoField.string("dvrk.malformed", "Malformed")
f.fw_flags = ProtoField.uint8("dvrk.fwctrl.flags", "FwCtrl flags", base.HEX)
f.fw_noforward = ProtoField.bool("dvrk.fwctrl.noforward", "No forward")
f.fw_gen = ProtoField.uint8("dvrk.fwctrl.gen", "Host bus generation", base.DEC)
f.dest_id = ProtoField.uint16("dvrk.dest_id", "Destination id", base.HEX)
f.dest_bus = ProtoField.uint16("dvrk.dest_bus", "Destination bus", base.HEX)
f.node = ProtoField.uint8("dvrk.node", "Node", base.DEC)
f.tl = ProtoField.uint8("dvrk.tl", "Transaction label", base.DEC)
f.rt = ProtoField.uint8("dvrk.rt", "Retry code", base.DEC)
f.tcode = ProtoField.uint8("dvrk.tcode", "tcode", base.DEC, tcode_names)
f.pri = ProtoField.uint8("dvrk.pri", "Priority", base.DEC)
f.src_id = ProtoField.uint16("dvrk.src_id", "Source id", base.HEX)
f.src_node = ProtoField.uint8("dvrk.src_node", "Source node", base.DEC)
f.rcode = ProtoField.uint8("dvrk.rcode", "Response code", base.DEC)
f.addr = ProtoField.uint64("dvrk.addr", "Address", base.HEX)
f.qdata = ProtoField.uint32("dvrk.qdata", "Quadlet data", base.HEX)
f.length = ProtoField.uint16("dvrk.length", "Data length", base.DEC)
f.ext_tcode = ProtoField.uint16("dvrk.ext_tcode", "Extended tcode", base.HEX)
f.hcrc = ProtoField.uint32("dvrk.hcrc", "Header CRC", base.HEX)
f.data = ProtoField.bytes("dvrk.data", "Block data")
f.quadlet = ProtoField.uint32("dvrk.data.quadlet", "Quadlet", base.HEX)
f.dcrc = ProtoField.uint32("dvrk.dcrc", "Data CRC", base.HEX)
f.extra = ProtoField.bytes("dvrk.extra", "Extra data")
f.extra_flags = ProtoField.uint8("dvrk.extra.flags", "Flags", base.HEX)
f.extra_gen = ProtoField.uint8("dvrk.extra.gen", "FPGA bus generation", base.DEC)
f.extra_state_invalid = ProtoField.uint8("dvrk.extra.state_invalid", "numStateInvalid", base.DEC)
f.extra_packet_error = ProtoField.uint8("dvrk.extra.packet_error", "numPacketError", base.DEC)
f.extra_recv = ProtoField.uint16("dvrk.extra.recv_ticks", "Receive time (49.152 MHz ticks)", base.DEC)
f.extra_total = ProtoField.uint16("dvrk.extra.total_ticks", "Total time (49.152 MHz ticks)", base.DEC)

local ef_malformed = ProtoExpert.new("dvrk.expert.malformed", "Malformed dVRK datagram",
                                     expert.group.MALFORMED, expert.severity.ERROR)
dvrk.experts = { ef_malformed }

local band, rshift = bit32.band, bit32.rshift

local function malformed(tree, tvb, pinfo, reason)
  tree:add(f.malformed, tvb(), reason)
  tree:add_proto_expert_info(ef_malformed, reason)
  pinfo.cols.info:append(" [malformed: " .. reason .. "]")
end

local function add_extra(tree, tvb, off)
  local t = tree:add(f.extra, tvb(off, 8))
  t:add(f.extra_flags, tvb(off, 1))
  t:add(f.extra_gen, tvb(off + 1, 1))
  t:add(f.extra_state_invalid, tvb(off + 2, 1))
  t:add(f.extra_packet_error, tvb(off + 3, 1))
  t:add(f.extra_recv, tvb(off + 4, 2))
  t:add(f.extra_total, tvb(off + 6, 2))
end

local function add_block(tree, tvb, off, len)
  local t = tree:add(f.data, tvb(off, len))
  for i = 0, len / 4 - 1 do
    t:add(f.quadlet, tvb(off + 4 * i, 4))
  end
  tree:add(f.dcrc, tvb(off + len, 4))
end

local function valid_block_length(len)
  return len >= 4 and len <= 2024 and len % 4 == 0
end

local function dissect_request(tvb, pinfo, tree)
  local size = tvb:len()
  tree:add(f.request, true):set_generated()
  if size < 18 then return malformed(tree, tvb, pinfo, "too short") end
  tree:add(f.fw_flags, tvb(0, 1))
  tree:add(f.fw_noforward, tvb(0, 1), band(tvb(0, 1):uint(), 1) ~= 0)
  tree:add(f.fw_gen, tvb(1, 1))
  local q0 = tvb(2, 4):uint()
  local q1 = tvb(6, 4):uint()
  local tcode = band(rshift(q0, 4), 0xF)
  tree:add(f.dest_bus, tvb(2, 2), rshift(q0, 22))
  tree:add(f.node, tvb(2, 2), band(rshift(q0, 16), 0x3F))
  tree:add(f.tl, tvb(4, 2), band(rshift(q0, 10), 0x3F))
  tree:add(f.rt, tvb(5, 1), band(rshift(q0, 8), 0x3))
  tree:add(f.tcode, tvb(5, 1), tcode)
  tree:add(f.pri, tvb(5, 1), band(q0, 0xF))
  tree:add(f.src_id, tvb(6, 2))
  tree:add(f.addr, tvb(8, 6), UInt64(tvb(10, 4):uint(), band(q1, 0xFFFF)))
  local name = tcode_names[tcode] or ("tcode " .. tcode)
  pinfo.cols.info:set(string.format("%s node=%d tl=%d addr=0x%x", name,
    band(rshift(q0, 16), 0x3F), band(rshift(q0, 10), 0x3F), tvb(10, 4):uint()))
  if tcode == 4 then
    if size ~= 18 then return malformed(tree, tvb, pinfo, "bad datagram length") end
    tree:add(f.hcrc, tvb(14, 4))
  elseif tcode == 0 then
    if size < 22 then return malformed(tree, tvb, pinfo, "too short") end
    if size ~= 22 then return malformed(tree, tvb, pinfo, "bad datagram length") end
    tree:add(f.qdata, tvb(14, 4))
    tree:add(f.hcrc, tvb(18, 4))
  elseif tcode == 5 or tcode == 1 then
    if size < 22 then return malformed(tree, tvb, pinfo, "too short") end
    local len = tvb(14, 2):uint()
    tree:add(f.length, tvb(14, 2))
    tree:add(f.ext_tcode, tvb(16, 2))
    tree:add(f.hcrc, tvb(18, 4))
    if not valid_block_length(len) then
      return malformed(tree, tvb, pinfo, "bad block length field")
    end
    if tcode == 5 then
      if size ~= 22 then return malformed(tree, tvb, pinfo, "bad datagram length") end
    else
      if size < 26 + len then return malformed(tree, tvb, pinfo, "too short") end
      if size ~= 26 + len then return malformed(tree, tvb, pinfo, "bad datagram length") end
      add_block(tree, tvb, 22, len)
    end
    pinfo.cols.info:append(string.format(" len=%d", len))
  else
    return malformed(tree, tvb, pinfo, "bad tcode")
  end
  if rshift(q0, 22) ~= 0x3FF then malformed(tree, tvb, pinfo, "bad destination bus") end
end

local function dissect_reply(tvb, pinfo, tree)
  local size = tvb:len()
  tree:add(f.reply, true):set_generated()
  if size < 8 then return malformed(tree, tvb, pinfo, "too short") end
  if size == 8 then
    pinfo.cols.info:set("EXTRA ONLY (board dropped the request)")
    return add_extra(tree, tvb, 0)
  end
  if size < 28 then return malformed(tree, tvb, pinfo, "too short") end
  local q0 = tvb(0, 4):uint()
  local q1 = tvb(4, 4):uint()
  local tcode = band(rshift(q0, 4), 0xF)
  tree:add(f.dest_id, tvb(0, 2))
  tree:add(f.tl, tvb(2, 2), band(rshift(q0, 10), 0x3F))
  tree:add(f.tcode, tvb(3, 1), tcode)
  tree:add(f.src_node, tvb(4, 2), band(rshift(q1, 16), 0x3F))
  tree:add(f.rcode, tvb(6, 1), band(rshift(q1, 12), 0xF))
  local name = tcode_names[tcode] or ("tcode " .. tcode)
  pinfo.cols.info:set(string.format("%s node=%d tl=%d", name, band(rshift(q1, 16), 0x3F),
    band(rshift(q0, 10), 0x3F)))
  if tcode == 6 then
    if size ~= 28 then return malformed(tree, tvb, pinfo, "bad datagram length") end
    tree:add(f.qdata, tvb(12, 4))
    tree:add(f.hcrc, tvb(16, 4))
    pinfo.cols.info:append(string.format(" data=0x%08x", tvb(12, 4):uint()))
    add_extra(tree, tvb, 20)
  elseif tcode == 7 then
    local len = tvb(12, 2):uint()
    tree:add(f.length, tvb(12, 2))
    tree:add(f.hcrc, tvb(16, 4))
    if not valid_block_length(len) then
      return malformed(tree, tvb, pinfo, "bad block length field")
    end
    if size < 32 + len then return malformed(tree, tvb, pinfo, "too short") end
    if size ~= 32 + len then return malformed(tree, tvb, pinfo, "bad datagram length") end
    add_block(tree, tvb, 20, len)
    add_extra(tree, tvb, 24 + len)
    pinfo.cols.info:append(string.format(" len=%d", len))
  else
    return malformed(tree, tvb, pinfo, "bad tcode")
  end
end

function dvrk.dissector(tvb, pinfo, tree)
  pinfo.cols.protocol = "DVRK"
  local subtree = tree:add(dvrk, tvb(), "dVRK 1394-over-UDP")
  if pinfo.dst_port == PORT then
    dissect_request(tvb, pinfo, subtree)
  else
    dissect_reply(tvb, pinfo, subtree)
  end
  return tvb:len()
end

DissectorTable.get("udp.port"):add(PORT, dvrk)
