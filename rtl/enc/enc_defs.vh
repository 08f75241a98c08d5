// SPDX-License-Identifier: MIT
// Shared definitions of the encoder bank and its channels (included inside a module body).
//
// RUN is not a counter in each channel: the bank keeps one shared time base (`now`, 27 bits, one
// step per sysclk edge) and each channel keeps the time of its last event edge (`run_start`; all
// ones after reset, the edge before time 0) and a sticky saturation flag (`run_sat`, set by the
// bank's sweep every 2^26 edges, before the 27-bit difference could wrap). The RUN register of
// docs/rtl.md section 5 is then, at an edge whose time is `now`:
//   j = now - run_start - 1 = now + ~run_start (27 bits)
//   overflow = run_sat | j[26]; count = overflow ? Max26 : j[25:0]

// Every module that needs one of these includes them all and uses only some.
/* verilator lint_off UNUSEDPARAM */

localparam [25:0] Max26 = 26'h3FFFFFF;

// Register offsets within a channel (address [3:0]; docs/rtl.md section 6).
localparam [3:0] OffLoad        = 4'd4;
localparam [3:0] OffData        = 4'd5;
localparam [3:0] OffPeriod      = 4'd6;
localparam [3:0] OffQtr1        = 4'd7;
localparam [3:0] OffQtr5        = 4'd9;
localparam [3:0] OffRun         = 4'd10;
localparam [3:0] OffIndexLatch  = 4'd11;
localparam [3:0] OffIndexStatus = 4'd12;

// The RUN register view: {overflow, direction, 4'b0000, count}.
function [31:0] enc_run_view;
  input [26:0] now;
  input [26:0] run_start;
  input        run_sat;
  input        dir;
  reg   [26:0] j;
  reg          ovf;
  begin
    j            = now + ~run_start;
    ovf          = run_sat | j[26];
    enc_run_view = {ovf, dir, 4'b0000, ovf ? Max26 : j[25:0]};
  end
endfunction

/* verilator lint_on UNUSEDPARAM */
