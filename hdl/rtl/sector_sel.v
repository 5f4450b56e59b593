// sector_sel: quadrant centred on 0, 90, 180, 270 deg electrical from signs
// and |x| >= |y| (model: online::sector::sector):
// 0: x > 0 and |x| >= |y|; 1: y > 0 and |y| > |x|; 2: x <= 0 and |x| >= |y|; 3: otherwise.
`default_nettype none
module sector_sel #(
  parameter integer W = 23
) (
  input  wire signed [W-1:0] x_i,
  input  wire signed [W-1:0] y_i,
  output reg         [1:0]   s_o
);
  wire [W:0] ax = x_i[W-1] ? -{x_i[W-1], x_i} : {x_i[W-1], x_i};
  wire [W:0] ay = y_i[W-1] ? -{y_i[W-1], y_i} : {y_i[W-1], y_i};
  always @(*) begin
    if (ax >= ay) s_o = (x_i > 0) ? 2'd0 : 2'd2;
    else s_o = (y_i > 0) ? 2'd1 : 2'd3;
  end
endmodule
`default_nettype wire
