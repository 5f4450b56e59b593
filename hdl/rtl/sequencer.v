// sequencer: ticks, windows, gears, the pending outcome and the status word
// (model: control::sequencer::Sequencer). On a consumed sample at a tick
// boundary (pos == WindowLen): the window closes if covered or at its last
// tick; the outcome solved since the last hand-over takes effect: an update
// swaps the factors in (swap_o), and if it was solved in gear Seed it is an
// acquisition swap (restart_o: anchors emptied, the open window dropped); a
// re-acquisition keeps the factors and sets the gear to Seed; a rejection
// sets HOLD and its reason. solve_o hands the closing window to the solver
// unless the swap restarts, with the ticks the window spans (win_ticks_o).
// tick_o marks the sample at a tick boundary (the offsets' ramp steps
// unless hold_o: the last window was rejected).
// status_o is this sample's status before its own SATURATED/WEAK flags.
`default_nettype none
module sequencer #(
  parameter integer PosW = 10,           // position in the tick, 1..WindowLen
  parameter integer WindowLen = 512,
  parameter integer MaxWindowTicks = 32,
  parameter integer StatusW = 10,        // status width
  parameter [0:0]   Coarse = 1'b0,       // the configuration never sets CONVERGED
  // Status bit positions (the generated header's StatusBit*, from control::status).
  parameter integer BitConverged = 0, parameter integer BitUpdated = 1, parameter integer BitHold = 2,
  parameter integer BitNoCoverage = 3, parameter integer BitSingular = 4, parameter integer BitInitial = 7,
  parameter integer BitAcquiring = 8, parameter integer BitCoarse = 9
) (
  input  wire          clk_i,
  input  wire          rst_ni,
  input  wire          en_i,          // a sample is consumed
  input  wire          covered_i,     // the open window covers a full cycle (before this sample)
  input  wire          sol_done_i,    // the solver finished
  input  wire          sol_update_i,  // ... with new factors
  input  wire          sol_reject_i,  // ... with a rejection (else: re-acquisition, no update)
  input  wire          sol_nocov_i,   // reason of the rejection
  input  wire [1:0]    sol_next_i,    // gear from the swap on
  input  wire          sol_conv_i,    // CONVERGED from the swap on
  output wire          solve_o,       // the window closing now goes to the solver
  output wire          swap_o,        // new factors take effect with this sample
  output wire          restart_o,     // acquisition swap: anchors emptied, window dropped
  output wire          clear_o,       // the window's sums, extremes and noise sums restart
  output wire          tick_o,        // the sample starts a tick
  output wire          hold_o,        // HOLD after this sample's outcome (the ramps stop)
  output wire [8:0]    win_ticks_o,   // ticks of the window closing now
  output wire [1:0]    gear_o,        // the gear the handed-over window is solved in
  output wire [StatusW-1:0] status_o
);
  localparam [1:0] G_SEED = 2'd0, G_TRACK = 2'd2;  // and 1: refine

  reg [PosW-1:0] pos_q;
  reg [8:0]    ticks_q;
  reg [StatusW-1:0] state_q;
  reg [1:0]    gear_q;
  reg          pend_q, pend_upd_q, pend_rej_q, pend_nocov_q, pend_conv_q;
  reg [1:0]    pend_next_q;

  wire boundary = en_i && (pos_q == WindowLen[PosW-1:0]);
  wire [8:0] ticks_n = ticks_q + 9'd1;
  assign tick_o = boundary;
  assign win_ticks_o = ticks_n;
  wire close = boundary && (covered_i || ticks_n >= MaxWindowTicks[8:0]);  // the window closes before this sample
  wire applied = boundary && pend_q;
  wire accept = applied && !pend_rej_q;
  assign swap_o = accept && pend_upd_q;
  assign restart_o = swap_o && (gear_q == G_SEED);
  assign solve_o = close && !restart_o;
  assign clear_o = close || restart_o;
  wire [1:0] gear_d = accept ? pend_next_q : gear_q;
  assign gear_o = gear_d;

  reg [StatusW-1:0] state_d;
  always @(*) begin
    state_d = state_q;
    state_d[BitUpdated] = 1'b0;
    if (accept) begin
      state_d[BitHold] = 1'b0;
      state_d[BitNoCoverage] = 1'b0;
      state_d[BitSingular] = 1'b0;
      state_d[BitConverged] = pend_conv_q && !Coarse;
      if (pend_upd_q) begin
        state_d[BitInitial] = 1'b0;
        state_d[BitUpdated] = 1'b1;
      end
      state_d[BitAcquiring] = (pend_next_q != G_TRACK);
    end else if (applied) begin
      state_d[BitHold] = 1'b1;
      state_d[BitNoCoverage] = pend_nocov_q;
      state_d[BitSingular] = !pend_nocov_q;
    end
  end
  assign status_o = en_i ? state_d : state_q;
  assign hold_o = state_d[BitHold];

  localparam [StatusW-1:0] ResetState = ({{(StatusW - 1){1'b0}}, 1'b1} << BitInitial) | ({{(StatusW - 1){1'b0}}, 1'b1} << BitAcquiring)
                                  | ({{(StatusW - 1){1'b0}}, Coarse} << BitCoarse);

  always @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      pos_q <= {PosW{1'b0}};
      ticks_q <= 9'd0;
      state_q <= ResetState;
      gear_q <= G_SEED;
      pend_q <= 1'b0;
      pend_upd_q <= 1'b0;
      pend_rej_q <= 1'b0;
      pend_nocov_q <= 1'b0;
      pend_conv_q <= 1'b0;
      pend_next_q <= G_SEED;
    end else begin
      if (en_i) begin
        pos_q <= boundary ? {{(PosW - 1){1'b0}}, 1'b1} : pos_q + 1'b1;
        ticks_q <= clear_o ? 9'd0 : (boundary ? ticks_n : ticks_q);
        state_q <= state_d;
        gear_q <= gear_d;
        if (boundary) pend_q <= 1'b0;
      end
      if (sol_done_i) begin
        pend_q <= 1'b1;
        pend_upd_q <= sol_update_i;
        pend_rej_q <= sol_reject_i;
        pend_nocov_q <= sol_nocov_i;
        pend_next_q <= sol_next_i;
        pend_conv_q <= sol_conv_i;
      end
    end
  end
endmodule
`default_nettype wire
