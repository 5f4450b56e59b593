// top_props: the top's stream handshake, for yosys `sat` (scripts/formal).
// in_valid_i, out_ready_i and the data are free on every clock (any
// pattern of gaps and back-pressure). With n_in the samples taken
// (in_valid_i && in_ready_o) and n_out the outputs read
// (out_valid_o && out_ready_i), on every clock from reset:
//   * n_out ≤ n_in: no output without its sample (nothing duplicated);
//   * n_in − n_out ≤ InFlight: a sample taken is never dropped (a dropped
//     one would let the next be taken with nothing read);
//   * an output held (out_valid_o && !out_ready_i) stays valid until it is
//     read (that its word stays too is the output register's enable,
//     checked by the co-simulation's back-pressure; with the data in the
//     cone the problem grows past what the solver finishes).
// The datapath blocks that cannot change the handshake (solver, sums,
// noise meter, extremes, factor registers, sequencer, coverage, step gate)
// are cut (`cutpoint`: their outputs free), so the properties hold whatever
// they compute.
`default_nettype none
module top_props (
  input wire clk_i,
  input wire rst_ni,
  input wire in_valid_i,
  input wire out_ready_i,
  input wire [15:0] in_x_i,
  input wire [15:0] in_y_i
);
  `include "amrcomp_cfg.vh"
  localparam integer InFlight = (CordicStages > 1) ? CordicStages + 1 : 1;
  wire in_ready, out_valid;
  wire [StatusW-1:0] st;
  wire [AngleW-1:0] th;
  wire [CompW-1:0] xa, ya;
  amrcomp_top dut (
    .clk_i, .rst_ni, .in_valid_i, .in_ready_o(in_ready), .in_x_i(in_x_i[AdcBits-1:0]), .in_y_i(in_y_i[AdcBits-1:0]),
    .out_valid_o(out_valid), .out_ready_i, .out_status_o(st), .out_theta_o(th), .out_xca_o(xa), .out_yca_o(ya),
    .offset1_o(), .offset2_o(), .g1_o(), .g2_o(), .t_o(), .t1_o(), .mean_r_o()
  );
  reg [7:0] n_in_q, n_out_q;
  reg held_q;
  always @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      {n_in_q, n_out_q, held_q} <= 0;
    end else begin
      n_in_q <= n_in_q + (in_valid_i && in_ready);
      n_out_q <= n_out_q + (out_valid && out_ready_i);
      held_q <= out_valid && !out_ready_i;
    end
  end
  always @(*) begin
    if (rst_ni) begin
      assert (n_out_q <= n_in_q);
      assert (n_in_q - n_out_q <= InFlight);
      if (held_q) assert (out_valid);
    end
  end
endmodule
`default_nettype wire
