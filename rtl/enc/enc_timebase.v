// SPDX-License-Identifier: MIT
// The encoder bank's shared time base: the time of each edge (for every channel's RUN, see
// enc_defs.vh), the RUN saturation sweep, and the arming delay after reset (docs/rtl.md,
// "Encoder bank").
//
// One evaluation may stand for 1 + skip_i identical edges (docs/rtl.md, "Skipping quiet cycles");
// the time shown is that of the last of them. quiet_o is the largest skip_i the next evaluation
// may use without skipping over a sweep edge. With QuietSkip = 0 (the default, the board) skip_i
// is ignored and quiet_o is 0: no skipping logic is built.
`default_nettype none

module enc_timebase #(
  parameter integer ArmCycles = 13,  // edges after reset before events are detected
  parameter integer QuietSkip = 0    // 1: skip_i is used (simulation); 0: it is ignored and no skipping logic is built
) (
  input  wire        clk_i,
  input  wire        rst_i,
  input  wire [26:0] skip_i,   // further edges this evaluation stands for (0: one edge)
  output wire [26:0] now_o,    // time of this edge (0 at the first edge after reset)
  output wire        sweep_o,  // RUN saturation sweep at this edge (every 2^26 edges)
  output wire        armed_o,  // ArmCycles edges have passed since reset
  output wire [26:0] quiet_o   // the largest skip_i allowed at the next evaluation
);

  localparam integer ArmBits = $clog2(ArmCycles + 1);
  localparam [ArmBits-1:0] ArmDone = ArmCycles[ArmBits-1:0];

  reg [26:0]        now_q;  // time of the next edge
  reg [ArmBits-1:0] arm_q;

  wire        armed = (arm_q == ArmDone);
  wire [26:0] skip  = (QuietSkip != 0) ? skip_i : 27'd0;

  always @(posedge clk_i) begin : p_time
    reg [ArmBits-1:0] arm_d;
    arm_d = arm_q;
    if (!armed) arm_d = arm_q + {{(ArmBits-1){1'b0}}, 1'b1};
    now_q <= rst_i ? 27'd0 : now_o + 27'd1;
    arm_q <= rst_i ? {ArmBits{1'b0}} : arm_d;
  end

  assign now_o   = now_q + skip;
  assign sweep_o = (now_o[25:0] == 26'd0);
  assign armed_o = armed;
  // Merged edges have the times now_q .. now_q + skip; none but the last may be a sweep edge.
  assign quiet_o = (QuietSkip == 0 || now_q[25:0] == 26'd0) ? 27'd0
                 : {1'b1, 26'd0} - {1'b0, now_q[25:0]};

endmodule

`default_nettype wire
