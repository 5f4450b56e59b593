// round_sat_shr: round half up (add 2^(Shift-1), arithmetic shift right by Shift),
// then saturate to OutW bits (model: fxp::arith::round_sat_shr). Round first,
// then saturate.
`default_nettype none
module round_sat_shr #(
  parameter integer InW = 48,
  parameter integer Shift = 22,
  parameter integer OutW = 23
) (
  input  wire signed [InW-1:0] x_i,
  output reg  signed [OutW-1:0] y_o
);
  localparam integer SumW = InW + 1;
  localparam signed [SumW-1:0] Half = (Shift == 0) ? {SumW{1'b0}} : ({{(SumW - 1){1'b0}}, 1'b1} <<< (Shift - 1));
  localparam signed [SumW-1:0] MaxV = {{(SumW - OutW + 1){1'b0}}, {(OutW - 1){1'b1}}};
  localparam signed [SumW-1:0] MinV = ~MaxV;
  wire signed [SumW-1:0] x_ext = {x_i[InW-1], x_i};
  wire signed [SumW-1:0] r = (x_ext + Half) >>> Shift;
  always @(*) begin
    if (r > MaxV) y_o = MaxV[OutW-1:0];
    else if (r < MinV) y_o = MinV[OutW-1:0];
    else y_o = r[OutW-1:0];
  end
endmodule
`default_nettype wire
