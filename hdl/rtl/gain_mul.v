// gain_mul: xca = sat(round_shr(xc * g, SH), CW) (model: fxp::compensate::gain_mul):
// the full product, one rounding (half up), then saturation.
`default_nettype none
module gain_mul #(
  parameter integer XCW = 25,  // signed input, LSB*2^-OF
  parameter integer GW = 22,   // unsigned gain, 2.GF
  parameter integer SH = 22,   // OF + GF - CF
  parameter integer CW = 23    // signed output, LSB*2^-CF
) (
  input  wire signed [XCW-1:0] xc_i,
  input  wire        [GW-1:0]  g_i,
  output wire signed [CW-1:0]  xca_o
);
  localparam integer PW = XCW + GW + 1;
  wire signed [PW-1:0] a = {{(GW + 1){xc_i[XCW-1]}}, xc_i};
  wire signed [PW-1:0] b = {{(XCW + 1){1'b0}}, g_i};
  wire signed [PW-1:0] prod = a * b;
  round_sat_shr #(.IW(PW), .SH(SH), .OW(CW)) u_round (.x_i(prod), .y_o(xca_o));
endmodule
`default_nettype wire
