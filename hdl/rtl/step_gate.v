// step_gate: a usable sample feeds the estimator only once it lies at least
// MinStep (|dx| + |dy|, compensated units) from the last one that did
// (model: the step gate of fxp::FxCalibrator::step). forget_i (an
// acquisition swap) forgets that point before this sample.
`default_nettype none
module step_gate #(
  parameter integer InW = 23,                 // compensated signal width
  parameter [InW:0]   MinStep = 0
) (
  input  wire                clk_i,
  input  wire                rst_ni,
  input  wire                en_i,      // a sample is consumed
  input  wire                forget_i,
  input  wire                usable_i,
  input  wire signed [InW-1:0] x_i,
  input  wire signed [InW-1:0] y_i,
  output wire                pass_o     // usable and far enough
);
  reg signed [InW-1:0] lx_q, ly_q;
  reg                vld_q;
  wire signed [InW:0] dx = $signed({x_i[InW-1], x_i}) - $signed({lx_q[InW-1], lx_q});
  wire signed [InW:0] dy = $signed({y_i[InW-1], y_i}) - $signed({ly_q[InW-1], ly_q});
  // |d| = (d ^ s) + s, s its sign: one incrementer, no negation and multiplexer.
  wire [InW:0] adx = (dx ^ {(InW + 1){dx[InW]}}) + {{InW{1'b0}}, dx[InW]};
  wire [InW:0] ady = (dy ^ {(InW + 1){dy[InW]}}) + {{InW{1'b0}}, dy[InW]};
  wire [InW+1:0] l1 = {1'b0, adx} + {1'b0, ady};
  assign pass_o = usable_i && (forget_i || !vld_q || l1 >= {1'b0, MinStep});

  // The last point that fed the estimator: replaced by one that passes,
  // forgotten at forget_i.
  wire signed [InW-1:0] lx_d = pass_o ? x_i : lx_q;
  wire signed [InW-1:0] ly_d = pass_o ? y_i : ly_q;
  wire                  vld_d = pass_o || (vld_q && !forget_i);

  always @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      lx_q <= {InW{1'b0}};
      ly_q <= {InW{1'b0}};
      vld_q <= 1'b0;
    end else if (en_i) begin
      {lx_q, ly_q, vld_q} <= {lx_d, ly_d, vld_d};
    end
  end
endmodule
`default_nettype wire
