// extremes: the raw samples with the largest and smallest bridge-1 code and
// the largest and smallest bridge-2 code of the open window, the first on
// ties (model: online::extremes::Extremes). clear_i empties them before
// this sample (a window closed or restarted); visit_i takes it in.
`default_nettype none
module extremes #(
  parameter integer CodeW = 16
) (
  input  wire                 clk_i,
  input  wire                 rst_ni,
  input  wire                 en_i,
  input  wire                 clear_i,
  input  wire                 visit_i,
  input  wire signed [CodeW-1:0] x_i,
  input  wire signed [CodeW-1:0] y_i,
  // x_max, y_max, x_min, y_min: the points in order around the curve.
  output reg  signed [CodeW-1:0] x1_o, output reg signed [CodeW-1:0] y1_o,
  output reg  signed [CodeW-1:0] x2_o, output reg signed [CodeW-1:0] y2_o,
  output reg  signed [CodeW-1:0] x3_o, output reg signed [CodeW-1:0] y3_o,
  output reg  signed [CodeW-1:0] x4_o, output reg signed [CodeW-1:0] y4_o,
  output reg  [3:0]           vld_o
);
  wire [3:0] v = clear_i ? 4'b0000 : vld_o;
  wire up1 = visit_i && (!v[0] || x_i > x1_o);
  wire up2 = visit_i && (!v[1] || y_i > y2_o);
  wire up3 = visit_i && (!v[2] || x_i < x3_o);
  wire up4 = visit_i && (!v[3] || y_i < y4_o);

  always @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      x1_o <= {CodeW{1'b0}}; y1_o <= {CodeW{1'b0}}; x2_o <= {CodeW{1'b0}}; y2_o <= {CodeW{1'b0}};
      x3_o <= {CodeW{1'b0}}; y3_o <= {CodeW{1'b0}}; x4_o <= {CodeW{1'b0}}; y4_o <= {CodeW{1'b0}};
      vld_o <= 4'b0000;
    end else if (en_i) begin
      if (up1) begin x1_o <= x_i; y1_o <= y_i; end
      if (up2) begin x2_o <= x_i; y2_o <= y_i; end
      if (up3) begin x3_o <= x_i; y3_o <= y_i; end
      if (up4) begin x4_o <= x_i; y4_o <= y_i; end
      vld_o <= v | (visit_i ? 4'b1111 : 4'b0000);
    end
  end
endmodule
`default_nettype wire
