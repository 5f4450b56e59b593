// sequencer: ticks, windows, the pending outcome and the status word
// (model: online::sequencer::Sequencer). On a consumed sample at a tick
// boundary (pos == WindowLen): the window closes if covered or at its last
// tick; the outcome solved since the last close takes effect (swap_o, or a
// rejection setting HOLD and its reason). status_o is this sample's status
// before its own SATURATED/WEAK flags.
`default_nettype none
module sequencer #(
  parameter integer CW = 17,           // counter width
  parameter integer WINDOW = 1024,
  parameter integer MAXTICKS = 16,
  parameter integer CONVWIN = 48
) (
  input  wire       clk_i,
  input  wire       rst_ni,
  input  wire       en_i,          // a sample is consumed
  input  wire       covered_i,     // the open window covers a full cycle (before this sample)
  input  wire       sol_done_i,    // the solver finished
  input  wire       sol_ok_i,
  input  wire       sol_nocov_i,
  input  wire       sol_within_i,
  output wire       close_o,       // the window closes before this sample
  output wire       swap_o,        // new factors take effect with this sample
  output wire       first_o,       // INITIAL after this boundary (solver's first update)
  output wire [7:0] status_o
);
  localparam [7:0] CONVERGED = 8'h01, UPDATED = 8'h02, HOLD = 8'h04, NO_COVERAGE = 8'h08,
                   SINGULAR = 8'h10, INITIAL = 8'h80;
  reg [CW-1:0] pos_q;
  reg [8:0]    ticks_q;
  reg [7:0]    state_q, settled_q;
  reg          pend_q, pend_ok_q, pend_nocov_q, pend_within_q;

  wire boundary = en_i && (pos_q == WINDOW[CW-1:0]);
  wire [8:0] ticks_n = ticks_q + 9'd1;
  assign close_o = boundary && (covered_i || ticks_n >= MAXTICKS[8:0]);
  assign swap_o = boundary && pend_q && pend_ok_q;
  wire reject = boundary && pend_q && !pend_ok_q;

  reg [7:0] state_d, settled_d;
  always @(*) begin
    state_d = state_q & ~UPDATED;
    settled_d = settled_q;
    if (swap_o) begin
      state_d = state_d & ~(HOLD | NO_COVERAGE | SINGULAR | INITIAL | CONVERGED);
      settled_d = pend_within_q ? ((settled_q + 8'd1 > CONVWIN[7:0]) ? CONVWIN[7:0] : settled_q + 8'd1) : 8'd0;
      if (settled_d >= CONVWIN[7:0]) state_d = state_d | CONVERGED;
      state_d = state_d | UPDATED;
    end else if (reject) begin
      state_d = (state_d & ~(NO_COVERAGE | SINGULAR)) | HOLD | (pend_nocov_q ? NO_COVERAGE : SINGULAR);
    end
  end
  assign status_o = en_i ? state_d : state_q;
  assign first_o = (state_d & INITIAL) != 8'd0;

  always @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      pos_q <= {CW{1'b0}};
      ticks_q <= 9'd0;
      state_q <= INITIAL;
      settled_q <= 8'd0;
      pend_q <= 1'b0;
      pend_ok_q <= 1'b0;
      pend_nocov_q <= 1'b0;
      pend_within_q <= 1'b0;
    end else begin
      if (en_i) begin
        pos_q <= boundary ? {{(CW - 1){1'b0}}, 1'b1} : pos_q + 1'b1;
        ticks_q <= close_o ? 9'd0 : (boundary ? ticks_n : ticks_q);
        state_q <= state_d;
        settled_q <= settled_d;
        if (boundary) pend_q <= 1'b0;
      end
      if (sol_done_i) begin
        pend_q <= 1'b1;
        pend_ok_q <= sol_ok_i;
        pend_nocov_q <= sol_nocov_i;
        pend_within_q <= sol_within_i;
      end
    end
  end
endmodule
`default_nettype wire
