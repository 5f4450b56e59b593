// offset_sub: xc = x * 2^OffsetFrac - o, exact (model: fxp::compensate::offset_sub).
`default_nettype none
module offset_sub #(
  parameter integer InW = 16,  // ADC code width
  parameter integer OffsetW = 24,  // offset width, LSB*2^-OffsetFrac
  parameter integer OffsetFrac = 8,
  parameter integer OutW = 25   // InW + OffsetFrac + 1
) (
  input  wire signed [InW-1:0] x_i,
  input  wire signed [OffsetW-1:0] o_i,
  output wire signed [OutW-1:0] xc_o
);
  wire signed [OutW-1:0] x_ext = {{(OutW - InW){x_i[InW-1]}}, x_i};
  wire signed [OutW-1:0] o_ext = {{(OutW - OffsetW){o_i[OffsetW-1]}}, o_i};
  assign xc_o = (x_ext <<< OffsetFrac) - o_ext;
endmodule
`default_nettype wire
