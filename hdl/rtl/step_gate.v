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
  // |dx| + |dy| = (dx ^ sx) + (dy ^ sy) + sx + sy, s the signs: one adder
  // takes sy as its carry-in (bit 0 of {a, 1} + {b, c} carries c), and sx
  // moves to the compare: l1 = l1c + sx >= MinStep iff l1c >= MinStep, or
  // sx and l1c = MinStep - 1 (no incrementers for the absolute values).
  wire [InW:0] xdx = dx ^ {(InW + 1){dx[InW]}};
  wire [InW:0] xdy = dy ^ {(InW + 1){dy[InW]}};
  wire [InW+2:0] l1_cin = {1'b0, xdx, 1'b1} + {1'b0, xdy, dy[InW]};
  wire [InW+1:0] l1c = l1_cin[InW+2:1];
  localparam [InW+1:0] StepM1 = {1'b0, MinStep} - 1'b1;  // unused when MinStep is 0
  wire far = (l1c >= {1'b0, MinStep}) || (dx[InW] && l1c == StepM1);
  assign pass_o = usable_i && (forget_i || !vld_q || far);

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
