// offset_sub: xc = x * 2^OF - o, exact (model: fxp::compensate::offset_sub).
`default_nettype none
module offset_sub #(
  parameter integer XW = 16,  // ADC code width
  parameter integer OW = 24,  // offset width, LSB*2^-OF
  parameter integer OF = 8,
  parameter integer YW = 25   // XW + OF + 1
) (
  input  wire signed [XW-1:0] x_i,
  input  wire signed [OW-1:0] o_i,
  output wire signed [YW-1:0] xc_o
);
  wire signed [YW-1:0] x_ext = {{(YW - XW){x_i[XW-1]}}, x_i};
  wire signed [YW-1:0] o_ext = {{(YW - OW){o_i[OW-1]}}, o_i};
  assign xc_o = (x_ext <<< OF) - o_ext;
endmodule
`default_nettype wire
