// coverage: unwrapped sector position of the open window (model:
// control::sector::Coverage). A move to a neighbouring sector steps the
// position by +-1; a jump across two sectors breaks the window. The window
// covers a full electrical cycle when not broken and max - min >= 5.
// restart_i clears the span (the last sector is kept) before visit_i applies.
//
// The model keeps pos, min and max; only span = max - min and whether it
// reached 5 leave it, so this twin keeps span and lo = pos - min, both in
// 0..5, and stops following the position once span is 5 (span never falls
// within a window, so the window stays covered unless broken). A step up
// from pos == max (lo == span) widens the span, as does a step down from
// pos == min (lo == 0, which then stays 0); any other step moves lo alone.
// Same output as the model's for every sequence: three bits each instead
// of three window-sample counters and their compares.
`default_nettype none
module coverage (
  input  wire       clk_i,
  input  wire       rst_ni,
  input  wire       en_i,       // a sample is consumed this cycle
  input  wire       restart_i,  // the window closes before this sample
  input  wire       visit_i,    // the sample is usable
  input  wire [1:0] s_i,
  output wire       full_cycle_o
);
  localparam [2:0] FullSpan = 3'd5;
  reg        last_vld_q;
  reg  [1:0] last_q;
  reg  [2:0] span_q, lo_q;
  reg        broken_q;
  assign full_cycle_o = !broken_q && (span_q == FullSpan);

  wire [2:0] span_r = restart_i ? 3'd0 : span_q;
  wire [2:0] lo_r = restart_i ? 3'd0 : lo_q;
  wire       broken_r = restart_i ? 1'b0 : broken_q;
  wire [1:0] step = s_i - last_q;
  wire       moved = visit_i && last_vld_q;
  wire       inc = moved && (step == 2'd1) && (span_r != FullSpan);
  wire       dec = moved && (step == 2'd3) && (span_r != FullSpan);
  wire       widen = (inc && lo_r == span_r) || (dec && lo_r == 3'd0);
  wire [2:0] span_d = widen ? span_r + 3'd1 : span_r;
  wire [2:0] lo_d = inc ? lo_r + 3'd1 : (dec && lo_r != 3'd0) ? lo_r - 3'd1 : lo_r;
  wire       broken_d = broken_r || (moved && step == 2'd2);

  always @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      last_vld_q <= 1'b0;
      last_q <= 2'd0;
      span_q <= 3'd0;
      lo_q <= 3'd0;
      broken_q <= 1'b0;
    end else if (en_i) begin
      last_vld_q <= last_vld_q || visit_i;
      last_q <= visit_i ? s_i : last_q;
      span_q <= span_d;
      lo_q <= lo_d;
      broken_q <= broken_d;
    end
  end
endmodule
`default_nettype wire
