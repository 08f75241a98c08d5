// SPDX-License-Identifier: MIT
// Bank of NumEnc encoder channels: register write decode, the dVRK per-channel read mux, and a
// one-clock snapshot of every channel's real-time fields (docs/rtl.md, "Encoder bank").
//
// Register address [7:0]: [7:4] channel 1..NumEnc, [3:0] offset
//   4 ENC_LOAD  5 ENC_DATA  6 PERIOD  7 QTR1  9 QTR5  10 RUN  11 INDEX_LATCH  12 INDEX_STATUS
// Snapshot address: field * NumEnc + (channel - 1), fields in real-time block order
//   0 ENC_DATA  1 PERIOD  2 QTR1  3 QTR5  4 RUN  5 INDEX_LATCH
`default_nettype none

module enc_bank #(
  parameter integer NumEnc           = 8,  // number of encoder channels (1..15)
  parameter integer DebounceLen      = 9,  // A/B debounce length (sysclk samples)
  parameter integer IndexDebounceLen = 9,  // index debounce length (sysclk samples)
  // Derived, not to be overridden: width of the snapshot address (Verilog-2001 has no
  // localparam in the port header).
  parameter integer SnapAddrBits     = $clog2(6 * NumEnc)
) (
  input  wire                    clk_i,
  input  wire                    rst_i,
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

  localparam integer NumFields    = 6;
  localparam integer SnapWords    = NumFields * NumEnc;

  localparam [3:0] NumEncAddr   = NumEnc[3:0];
  localparam [SnapAddrBits:0] SnapWordsAddr = SnapWords[SnapAddrBits:0];

  localparam [3:0] OffLoad        = 4'd4;
  localparam [3:0] OffData        = 4'd5;
  localparam [3:0] OffPeriod      = 4'd6;
  localparam [3:0] OffQtr1        = 4'd7;
  localparam [3:0] OffQtr5        = 4'd9;
  localparam [3:0] OffRun         = 4'd10;
  localparam [3:0] OffIndexLatch  = 4'd11;
  localparam [3:0] OffIndexStatus = 4'd12;

  // ---- channels ----
  wire [NumEnc*32-1:0] enc_load, enc_data, period, qtr1, qtr5, run, index_latch, index_status;

  wire [3:0] wchan = reg_waddr_i[7:4];
  wire [3:0] woff  = reg_waddr_i[3:0];

  genvar k;
  generate
    for (k = 0; k < NumEnc; k = k + 1) begin : g_chan
      wire sel = reg_wen_i & (wchan == k + 1);
      enc_channel #(
        .DebounceLen      (DebounceLen),
        .IndexDebounceLen (IndexDebounceLen)
      ) u_chan (
        .clk_i          (clk_i),
        .rst_i          (rst_i),
        .enc_a_i        (enc_a_i[k]),
        .enc_b_i        (enc_b_i[k]),
        .enc_i_i        (enc_i_i[k]),
        .load_i         (sel & (woff == OffLoad)),
        .load_value_i   (reg_wdata_i[23:0]),
        .ctrl_we_i      (sel & (woff == OffIndexStatus)),
        .ctrl_arm_i     (reg_wdata_i[8]),
        .ctrl_clear_i   (reg_wdata_i[0]),
        .enc_load_o     (enc_load[k*32 +: 32]),
        .enc_data_o     (enc_data[k*32 +: 32]),
        .period_o       (period[k*32 +: 32]),
        .qtr1_o         (qtr1[k*32 +: 32]),
        .qtr5_o         (qtr5[k*32 +: 32]),
        .run_o          (run[k*32 +: 32]),
        .index_latch_o  (index_latch[k*32 +: 32]),
        .index_status_o (index_status[k*32 +: 32])
      );
    end
  endgenerate

  // ---- register read mux ----
  wire [3:0] rchan = reg_raddr_i[7:4];
  wire [3:0] roff  = reg_raddr_i[3:0];
  wire       rchan_ok = (rchan != 4'd0) && (rchan <= NumEncAddr);
  // Channel index 0..NumEnc-1; only used when rchan_ok.
  wire [3:0] ridx = rchan - 4'd1;

  reg [31:0] rdata_q, rdata_d;

  always @* begin
    rdata_d = 32'd0;
    if (rchan_ok) begin
      case (roff)
        OffLoad:        rdata_d = enc_load[ridx*32 +: 32];
        OffData:        rdata_d = enc_data[ridx*32 +: 32];
        OffPeriod:      rdata_d = period[ridx*32 +: 32];
        OffQtr1:        rdata_d = qtr1[ridx*32 +: 32];
        OffQtr5:        rdata_d = qtr5[ridx*32 +: 32];
        OffRun:         rdata_d = run[ridx*32 +: 32];
        OffIndexLatch:  rdata_d = index_latch[ridx*32 +: 32];
        OffIndexStatus: rdata_d = index_status[ridx*32 +: 32];
        default:        rdata_d = 32'd0;
      endcase
    end
  end

  // ---- snapshot ----
  // A clock-enabled register file: it loads only on snap_i (written as an enable rather than as
  // snap_d = snap_q, so that simulation copies the 1536 bits only when a snapshot is taken).
  wire [SnapWords*32-1:0] live = {index_latch, run, qtr5, qtr1, period, enc_data};

  reg [SnapWords*32-1:0] snap_q;
  reg [31:0]             snap_rdata_q, snap_rdata_d;

  always @* begin
    snap_rdata_d = 32'd0;
    if ({1'b0, snap_raddr_i} < SnapWordsAddr) begin
      snap_rdata_d = snap_q[snap_raddr_i*32 +: 32];
    end
  end

  always @(posedge clk_i) begin
    if (rst_i) begin
      snap_q <= {(SnapWords*32){1'b0}};
    end else if (snap_i) begin
      snap_q <= live;
    end
  end

  always @(posedge clk_i) begin
    if (rst_i) begin
      rdata_q      <= 32'd0;
      snap_rdata_q <= 32'd0;
    end else begin
      rdata_q      <= rdata_d;
      snap_rdata_q <= snap_rdata_d;
    end
  end

  assign reg_rdata_o  = rdata_q;
  assign snap_rdata_o = snap_rdata_q;

endmodule

`default_nettype wire
