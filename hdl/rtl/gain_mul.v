// gain_mul: xca = sat(round_shr(xc * g, Shift), OutW) (model: fxp::compensate::gain_mul):
// the full product, one rounding (half up), then saturation.
`default_nettype none
module gain_mul #(
  parameter integer InW = 25,  // signed input, LSB*2^-OF
  parameter integer GainW = 22,   // unsigned gain, 2.GF
  parameter integer Shift = 22,   // OF + GF - CF
  parameter integer OutW = 23    // signed output, LSB*2^-CF
) (
  input  wire signed [InW-1:0] xc_i,
  input  wire        [GainW-1:0]  g_i,
  output wire signed [OutW-1:0]  xca_o
);
  localparam integer ProdW = InW + GainW + 1;
  wire signed [ProdW-1:0] a = {{(GainW + 1){xc_i[InW-1]}}, xc_i};
  wire signed [ProdW-1:0] b = {{(InW + 1){1'b0}}, g_i};
  wire signed [ProdW-1:0] prod = a * b;
  round_sat_shr #(.InW(ProdW), .Shift(Shift), .OutW(OutW)) u_round (.x_i(prod), .y_o(xca_o));
endmodule
`default_nettype wire
