// sector_sel: quadrant centred on 0, 90, 180, 270 deg electrical from signs
// and |x| >= |y| (model: control::sector::sector):
// 0: x > 0 and |x| >= |y|; 1: y > 0 and |y| > |x|; 2: x <= 0 and |x| >= |y|; 3: otherwise.
`default_nettype none
module sector_sel #(
  parameter integer InW = 23
) (
  input  wire signed [InW-1:0] x_i,
  input  wire signed [InW-1:0] y_i,
  output reg         [1:0]   s_o
);
  // |v| = (v ^ s) + s, s its sign. |x| as that, one incrementer; |y|'s +sy
  // goes into the compare: |x| >= (y ^ sy) + sy is the carry out of
  // |x| + ~(y ^ sy) + 1 - sy, one adder with !sy as its carry-in. (Both
  // +s cannot go into one adder's carry-in: sx = 1, sy = 0 needs two.)
  wire sx = x_i[InW-1], sy = y_i[InW-1];
  wire [InW:0] ax = ({sx, x_i} ^ {(InW + 1){sx}}) + {{InW{1'b0}}, sx};
  wire [InW:0] by = {sy, y_i} ^ {(InW + 1){sy}};
  wire [InW+1:0] cmp = {1'b0, ax} + {1'b0, ~by} + {{(InW + 1){1'b0}}, !sy};
  wire x_ge = cmp[InW+1];
  // x > 0 as the sign and a zero test (a compare with 0 is a subtractor in Yosys).
  wire xpos = !sx && x_i != '0, ypos = !sy && y_i != '0;
  always @(*) begin
    if (x_ge) s_o = xpos ? 2'd0 : 2'd2;
    else s_o = ypos ? 2'd1 : 2'd3;
  end
endmodule
`default_nettype wire
