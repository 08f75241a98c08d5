// SPDX-License-Identifier: MIT
// Edge-timing velocity in the dVRK Rev 7 formats: PERIOD, QTR1, QTR5 and RUN (docs/rtl.md, section 5).
//
// A running counter times sysclk cycles since the last A/B event; every event pushes it, with its
// flags, into a five-entry queue of quarter cycles. Field formats (bit 31 down):
//
//   PERIOD  ovf | dir(q1) | dir changed in q1..q5 | error in q1..q4 | partial | 0 | sum q1..q4 [25:0]
//   QTR1    ovf | dir | mask {a_up,b_up,a_dn,b_dn} [29:26] | q1 [25:0]
//   QTR5    ovf | dir | mask [29:26]                       | q5 [25:0]
//   RUN     run ovf | current dir | 0000                    | cycles since the last event [25:0]
`default_nettype none

module enc_period (
  input  wire        clk_i,
  input  wire        rst_i,
  input  wire        event_i,    // any change of the filtered A/B state
  input  wire        illegal_i,  // both lines changed
  input  wire        ev_dir_i,   // direction recorded with this event
  input  wire [3:0]  mask_i,     // {a_up, b_up, a_dn, b_dn}
  input  wire        dir_i,      // current direction (for RUN)
  output wire [31:0] period_o,
  output wire [31:0] qtr1_o,
  output wire [31:0] qtr5_o,
  output wire [31:0] run_o
);

  localparam [25:0] Max26 = 26'h3FFFFFF;
  localparam integer Depth = 5;
  localparam integer FlagBits = 7;  // {ovf, dir, err, mask[3:0]}
  localparam [FlagBits-1:0] FlagsReset = 7'b100_0000;

  reg [25:0]                 run_q, run_d;
  reg                        run_ovf_q, run_ovf_d;
  reg [Depth*26-1:0]         val_q, val_d;        // entry k (1..5) at [(k-1)*26 +: 26]
  reg [Depth*FlagBits-1:0]   flags_q, flags_d;    // entry k at [(k-1)*7 +: 7]
  reg [2:0]                  ev_cnt_q, ev_cnt_d;

  always @* begin
    run_d     = run_q;
    run_ovf_d = run_ovf_q;
    val_d     = val_q;
    flags_d   = flags_q;
    ev_cnt_d  = ev_cnt_q;

    if (event_i) begin
      run_d     = 26'd0;
      run_ovf_d = 1'b0;
      val_d     = {val_q[(Depth-1)*26-1:0], run_q};
      flags_d   = {flags_q[(Depth-1)*FlagBits-1:0], run_ovf_q, ev_dir_i, illegal_i, mask_i};
      if (ev_cnt_q != 3'd5) begin
        ev_cnt_d = ev_cnt_q + 3'd1;
      end
    end else if (run_q == Max26) begin
      run_ovf_d = 1'b1;
    end else begin
      run_d = run_q + 26'd1;
    end
  end

  always @(posedge clk_i) begin
    if (rst_i) begin
      run_q     <= 26'd0;
      run_ovf_q <= 1'b0;
      val_q     <= {Depth{Max26}};
      flags_q   <= {Depth{FlagsReset}};
      ev_cnt_q  <= 3'd0;
    end else begin
      run_q     <= run_d;
      run_ovf_q <= run_ovf_d;
      val_q     <= val_d;
      flags_q   <= flags_d;
      ev_cnt_q  <= ev_cnt_d;
    end
  end

  // Views of the queue entries.
  wire [25:0] v1 = val_q[0*26 +: 26];
  wire [25:0] v2 = val_q[1*26 +: 26];
  wire [25:0] v3 = val_q[2*26 +: 26];
  wire [25:0] v4 = val_q[3*26 +: 26];
  wire [25:0] v5 = val_q[4*26 +: 26];
  // Flags of entry k: {ovf, dir, err, mask[3:0]}.
  wire [FlagBits-1:0] f1 = flags_q[0*FlagBits +: FlagBits];
  wire [1:0] f5_ovf_dir = flags_q[4*FlagBits+5 +: 2];  // {ovf, dir}
  wire [3:0] f5_mask    = flags_q[4*FlagBits +: 4];
  wire [3:0] ovf_1to4 = {flags_q[3*FlagBits+6], flags_q[2*FlagBits+6], flags_q[1*FlagBits+6], f1[6]};
  wire [4:0] dir_1to5 = {flags_q[4*FlagBits+5], flags_q[3*FlagBits+5], flags_q[2*FlagBits+5],
                         flags_q[1*FlagBits+5], f1[5]};
  wire [3:0] err_1to4 = {flags_q[3*FlagBits+4], flags_q[2*FlagBits+4], flags_q[1*FlagBits+4], f1[4]};

  wire [27:0] sum = {2'b00, v1} + {2'b00, v2} + {2'b00, v3} + {2'b00, v4};
  wire        sum_big = (sum > {2'b00, Max26});
  wire        p_ovf = sum_big | (|ovf_1to4);
  // A reversal at the edge that starts the cycle (q5's) also spoils it: check all five.
  wire        p_dir_chg = ~((&dir_1to5) | ~(|dir_1to5));
  wire        p_err = |err_1to4;
  wire        p_partial = (ev_cnt_q != 3'd5);
  wire [25:0] p_val = sum_big ? Max26 : sum[25:0];

  assign period_o = {p_ovf, f1[5], p_dir_chg, p_err, p_partial, 1'b0, p_val};
  assign qtr1_o   = {f1[6], f1[5], f1[3:0], v1};
  assign qtr5_o   = {f5_ovf_dir, f5_mask, v5};
  assign run_o    = {run_ovf_q, dir_i, 4'b0000, run_q};

endmodule

`default_nettype wire
