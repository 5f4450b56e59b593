// extremes: the raw samples with the largest and smallest bridge-1 code and
// the largest and smallest bridge-2 code of the open window, the first on
// ties (model: control::extremes::Extremes). clear_i empties them before
// this sample (a window closed or restarted); visit_i takes it in.
`default_nettype none
module extremes #(
  parameter integer CodeW = 16
) (
  input  wire                    clk_i,
  input  wire                    rst_ni,
  input  wire                    en_i,
  input  wire                    clear_i,
  input  wire                    visit_i,
  input  wire signed [CodeW-1:0] x_i,
  input  wire signed [CodeW-1:0] y_i,
  // x_max, y_max, x_min, y_min: the points in order around the curve.
  output wire signed [CodeW-1:0] x1_o, output wire signed [CodeW-1:0] y1_o,
  output wire signed [CodeW-1:0] x2_o, output wire signed [CodeW-1:0] y2_o,
  output wire signed [CodeW-1:0] x3_o, output wire signed [CodeW-1:0] y3_o,
  output wire signed [CodeW-1:0] x4_o, output wire signed [CodeW-1:0] y4_o,
  output wire        [3:0]       vld_o
);
  // Extreme e (0..3), at [e*CodeW +: CodeW]: the key is x for even e and
  // y for odd e; e < 2 keeps the largest, e >= 2 the smallest; a tie keeps
  // the first.
  reg  [4*CodeW-1:0] ex_q, ey_q, ex_d, ey_d;
  reg  [3:0]         vld_q;
  wire [3:0]         vld_b = clear_i ? 4'b0000 : vld_q;
  wire [3:0]         vld_d = vld_b | (visit_i ? 4'b1111 : 4'b0000);
  integer e;
  reg signed [CodeW-1:0] key, held;
  always @(*) begin
    ex_d = ex_q;
    ey_d = ey_q;
    for (e = 0; e < 4; e = e + 1) begin
      key = (e % 2 == 0) ? x_i : y_i;
      held = (e % 2 == 0) ? ex_q[e*CodeW +: CodeW] : ey_q[e*CodeW +: CodeW];
      if (visit_i && (!vld_b[e] || ((e < 2) ? (key > held) : (key < held)))) begin
        ex_d[e*CodeW +: CodeW] = x_i;
        ey_d[e*CodeW +: CodeW] = y_i;
      end
    end
  end
  always @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      ex_q <= {(4 * CodeW){1'b0}};
      ey_q <= {(4 * CodeW){1'b0}};
      vld_q <= 4'b0000;
    end else if (en_i) begin
      {ex_q, ey_q, vld_q} <= {ex_d, ey_d, vld_d};
    end
  end
  assign {x4_o, x3_o, x2_o, x1_o} = ex_q;
  assign {y4_o, y3_o, y2_o, y1_o} = ey_q;
  assign vld_o = vld_q;
endmodule
`default_nettype wire
