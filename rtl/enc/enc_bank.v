// SPDX-License-Identifier: MIT
// Bank of NumEnc encoder channels: the shared time base and arming, register write decode, the
// dVRK per-channel read mux, and the one-clock snapshot of every channel's real-time fields
// (docs/rtl.md, "Encoder bank").
//
// Register address [7:0]: [7:4] channel 1..NumEnc, [3:0] offset
//   4 ENC_LOAD  5 ENC_DATA  6 PERIOD  7 QTR1  9 QTR5  10 RUN  11 INDEX_LATCH  12 INDEX_STATUS
// Snapshot address: field * NumEnc + (channel - 1), fields in real-time block order
//   0 ENC_DATA  1 PERIOD  2 QTR1  3 QTR5  4 RUN  5 INDEX_LATCH
//
// Quiet cycles (docs/rtl.md, "Skipping quiet cycles"): when no line has changed for the filters'
// length plus three edges, every channel is settled and its next state is its current state
// unless it is written; settled_o says so. Then, if the lines are those of the last edge, one
// evaluation may stand for 1 + skip_i identical edges (every input unchanged, no write, no
// snapshot), skip_i up to quiet_o. With QuietSkip = 0 (the default, the board) skip_i is ignored
// and quiet_o is 0: no skipping logic is built.
`default_nettype none

module enc_bank #(
  parameter integer NumEnc           = 8,  // number of encoder channels (1..15)
  parameter integer DebounceLen      = 9,  // A/B debounce length (sysclk samples)
  parameter integer IndexDebounceLen = 9,  // index debounce length (sysclk samples)
  parameter integer QuietSkip        = 0,  // 1: skip_i is used (simulation); 0: it is ignored and no skipping logic is built
  // Derived, not to be overridden: width of the snapshot address (Verilog-2001 has no
  // localparam in the port header).
  parameter integer SnapAddrBits     = $clog2(6 * NumEnc)
) (
  input  wire                    clk_i,
  input  wire                    rst_i,
  // further identical edges this evaluation stands for: 0, or up to quiet_o while settled_o
  // (tied to 0 on the board)
  input  wire [26:0]             skip_i,
  output wire                    settled_o,
  output wire [26:0]             quiet_o,
  // encoder lines (asynchronous), bit k = channel k+1
  input  wire [NumEnc-1:0]       enc_a_i,
  input  wire [NumEnc-1:0]       enc_b_i,
  input  wire [NumEnc-1:0]       enc_i_i,
  // register write
  input  wire                    reg_wen_i,
  input  wire [7:0]              reg_waddr_i,
  input  wire [31:0]             reg_wdata_i,
  // register read (one cycle latency)
  input  wire [7:0]              reg_raddr_i,
  output wire [31:0]             reg_rdata_o,
  // snapshot for the real-time block (one cycle read latency)
  input  wire                    snap_i,
  input  wire [SnapAddrBits-1:0] snap_raddr_i,
  output wire [31:0]             snap_rdata_o
);

`include "enc_defs.vh"

  localparam integer NumFields = 6;
  localparam integer SnapWords = NumFields * NumEnc;
  localparam integer MaxLen    = (DebounceLen > IndexDebounceLen) ? DebounceLen : IndexDebounceLen;
  // Edges of stable lines after which every filter, and the previous-sample register, is settled.
  localparam integer SettleEdges = MaxLen + 3;
  localparam integer StableBits  = $clog2(SettleEdges + 1);
  localparam [StableBits-1:0] StableDone = SettleEdges[StableBits-1:0];
  // Event detection starts ArmCycles edges after reset (the filters are filling).
  localparam integer ArmCycles = MaxLen + 4;

  localparam [3:0] NumEncAddr = NumEnc[3:0];
  localparam [SnapAddrBits:0] SnapWordsAddr = SnapWords[SnapAddrBits:0];


  // ---- time base ----
  wire [26:0] now, time_quiet;
  wire        sweep, armed;

  enc_timebase #(.ArmCycles(ArmCycles), .QuietSkip(QuietSkip)) u_time (
    .clk_i   (clk_i),
    .rst_i   (rst_i),
    .skip_i  (skip_i),
    .now_o   (now),
    .sweep_o (sweep),
    .armed_o (armed),
    .quiet_o (time_quiet)
  );

  // ---- line activity ----
  reg [3*NumEnc-1:0]   lines_q;   // the lines sampled at the last edge
  reg [StableBits-1:0] stable_q;  // edges since a line last changed, saturating at StableDone

  wire [3*NumEnc-1:0] lines   = {enc_i_i, enc_b_i, enc_a_i};
  wire                changed = (lines != lines_q);

  always @(posedge clk_i) begin : p_lines
    reg [StableBits-1:0] stable_d;
    stable_d = stable_q;
    if (changed) begin
      stable_d = {StableBits{1'b0}};
    end else if (stable_q != StableDone) begin
      stable_d = stable_q + {{(StableBits-1){1'b0}}, 1'b1};
    end
    lines_q  <= rst_i ? {(3*NumEnc){1'b0}} : lines;
    stable_q <= rst_i ? {StableBits{1'b0}} : stable_d;
  end

  wire [3:0] wchan    = reg_waddr_i[7:4];
  wire [3:0] woff     = reg_waddr_i[3:0];
  wire       wchan_ok = (wchan != 4'd0) && (wchan <= NumEncAddr);
  wire       wen      = reg_wen_i & wchan_ok & ((woff == OffLoad) | (woff == OffIndexStatus));

  assign settled_o = (stable_q == StableDone) & armed;
  assign quiet_o   = time_quiet;

  // Work for the channels: anything but a settled bank with unchanged lines and no write.
  wire work = changed | ~settled_o | wen | sweep;

  // ---- read addresses ----
  wire [3:0] rchan    = reg_raddr_i[7:4];
  wire       rchan_ok = (rchan != 4'd0) && (rchan <= NumEncAddr);

  // Snapshot address -> field and channel (field = address / NumEnc, by comparisons).
  localparam integer Base1I = 1 * NumEnc;
  localparam integer Base2I = 2 * NumEnc;
  localparam integer Base3I = 3 * NumEnc;
  localparam integer Base4I = 4 * NumEnc;
  localparam integer Base5I = 5 * NumEnc;
  localparam [SnapAddrBits:0] Base1 = Base1I[SnapAddrBits:0];
  localparam [SnapAddrBits:0] Base2 = Base2I[SnapAddrBits:0];
  localparam [SnapAddrBits:0] Base3 = Base3I[SnapAddrBits:0];
  localparam [SnapAddrBits:0] Base4 = Base4I[SnapAddrBits:0];
  localparam [SnapAddrBits:0] Base5 = Base5I[SnapAddrBits:0];

  wire [SnapAddrBits:0] saddr = {1'b0, snap_raddr_i};
  reg  [2:0]            snap_field;
  reg  [3:0]            snap_base;   // low bits of field * NumEnc
  always @* begin
    if (saddr >= Base5) begin
      snap_field = 3'd5;
      snap_base  = Base5[3:0];
    end else if (saddr >= Base4) begin
      snap_field = 3'd4;
      snap_base  = Base4[3:0];
    end else if (saddr >= Base3) begin
      snap_field = 3'd3;
      snap_base  = Base3[3:0];
    end else if (saddr >= Base2) begin
      snap_field = 3'd2;
      snap_base  = Base2[3:0];
    end else if (saddr >= Base1) begin
      snap_field = 3'd1;
      snap_base  = Base1[3:0];
    end else begin
      snap_field = 3'd0;
      snap_base  = 4'd0;
    end
  end
  // channel - 1: the difference is below NumEnc, so its low four bits suffice
  wire [3:0] snap_index = snap_raddr_i[3:0] - snap_base;
  // Channel 1..NumEnc of the snapshot address, 0 past the end.
  reg [3:0] snap_chan;
  always @* begin
    snap_chan = 4'd0;
    if (saddr < SnapWordsAddr) snap_chan = snap_index + 4'd1;
  end

  // The channels of the reads taken at the last edge (0: none, the data reads 0).
  reg [3:0] rsel_q, ssel_q;
  always @(posedge clk_i) begin
    rsel_q <= (rst_i || !rchan_ok) ? 4'd0 : rchan;
    ssel_q <= rst_i ? 4'd0 : snap_chan;
  end

  // ---- channels; each holds the words read at the last edge at which it was addressed ----
  wire [31:0] rword [0:NumEnc-1];
  wire [31:0] sword [0:NumEnc-1];

  genvar k;
  generate
    for (k = 0; k < NumEnc; k = k + 1) begin : g_chan
      enc_channel #(
        .Chan             (k + 1),
        .DebounceLen      (DebounceLen),
        .IndexDebounceLen (IndexDebounceLen)
      ) u_chan (
        .clk_i          (clk_i),
        .rst_i          (rst_i),
        .work_i         (work),
        .armed_i        (armed),
        .now_i          (now),
        .sweep_i        (sweep),
        .snap_i         (snap_i),
        .enc_a_i        (enc_a_i[k]),
        .enc_b_i        (enc_b_i[k]),
        .enc_i_i        (enc_i_i[k]),
        .reg_wen_i      (reg_wen_i),
        .reg_waddr_i    (reg_waddr_i),
        .reg_wdata_i    (reg_wdata_i[23:0]),
        .reg_raddr_i    (reg_raddr_i),
        .snap_chan_i    (snap_chan),
        .snap_field_i   (snap_field),
        .rdata_o        (rword[k]),
        .snap_rdata_o   (sword[k]),
        .enc_load_o     (),
        .enc_data_o     (),
        .period_o       (),
        .qtr1_o         (),
        .qtr5_o         (),
        .run_start_o    (),
        .run_sat_o      (),
        .dir_o          (),
        .index_latch_o  (),
        .index_status_o ()
      );
    end
  endgenerate

  // The words of the channels addressed at the last edge: a mux over 16 entries whose entries
  // 0 and above NumEnc are 0.
  wire [31:0] rword16 [0:15];
  wire [31:0] sword16 [0:15];
  genvar e;
  generate
    for (e = 0; e < 16; e = e + 1) begin : g_word
      if (e >= 1 && e <= NumEnc) begin : g_chan_word
        assign rword16[e] = rword[e - 1];
        assign sword16[e] = sword[e - 1];
      end else begin : g_zero_word
        assign rword16[e] = 32'd0;
        assign sword16[e] = 32'd0;
      end
    end
  endgenerate
  assign reg_rdata_o  = rword16[rsel_q];
  assign snap_rdata_o = sword16[ssel_q];

endmodule

`default_nettype wire
