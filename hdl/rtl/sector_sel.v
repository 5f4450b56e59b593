// sector_sel: quadrant centred on 0, 90, 180, 270 deg electrical from signs
// and |x| >= |y| (model: online::sector::sector):
// 0: x > 0 and |x| >= |y|; 1: y > 0 and |y| > |x|; 2: x <= 0 and |x| >= |y|; 3: otherwise.
`default_nettype none
module sector_sel #(
  parameter integer InW = 23
) (
  input  wire signed [InW-1:0] x_i,
  input  wire signed [InW-1:0] y_i,
  output reg         [1:0]   s_o
);
  // |v| = (v ^ s) + s, s its sign: one incrementer, no negation and multiplexer.
  wire [InW:0] ax = ({x_i[InW-1], x_i} ^ {(InW + 1){x_i[InW-1]}}) + {{InW{1'b0}}, x_i[InW-1]};
  wire [InW:0] ay = ({y_i[InW-1], y_i} ^ {(InW + 1){y_i[InW-1]}}) + {{InW{1'b0}}, y_i[InW-1]};
  // x > 0 as the sign and a zero test (a compare with 0 is a subtractor in Yosys).
  wire xpos = !x_i[InW-1] && x_i != '0, ypos = !y_i[InW-1] && y_i != '0;
  always @(*) begin
    if (ax >= ay) s_o = xpos ? 2'd0 : 2'd2;
    else s_o = ypos ? 2'd1 : 2'd3;
  end
endmodule
`default_nettype wire
