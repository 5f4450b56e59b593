// round_sat_shr: round half up (add 2^(SH-1), arithmetic shift right by SH),
// then saturate to OW bits (model: fxp::arith::round_sat_shr). Round first,
// then saturate.
`default_nettype none
module round_sat_shr #(
  parameter integer IW = 48,
  parameter integer SH = 22,
  parameter integer OW = 23
) (
  input  wire signed [IW-1:0] x_i,
  output reg  signed [OW-1:0] y_o
);
  localparam integer RW = IW + 1;
  localparam signed [RW-1:0] HALF = (SH == 0) ? {RW{1'b0}} : ({{(RW - 1){1'b0}}, 1'b1} <<< (SH - 1));
  localparam signed [RW-1:0] MAXV = {{(RW - OW + 1){1'b0}}, {(OW - 1){1'b1}}};
  localparam signed [RW-1:0] MINV = ~MAXV;
  wire signed [RW-1:0] x_ext = {x_i[IW-1], x_i};
  wire signed [RW-1:0] r = (x_ext + HALF) >>> SH;
  always @(*) begin
    if (r > MAXV) y_o = MAXV[OW-1:0];
    else if (r < MINV) y_o = MINV[OW-1:0];
    else y_o = r[OW-1:0];
  end
endmodule
`default_nettype wire
