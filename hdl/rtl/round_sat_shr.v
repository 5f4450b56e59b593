// round_sat_shr: round half up (add 2^(Shift-1), arithmetic shift right by Shift),
// then saturate to OutW bits (model: fxp::arith::round_sat_shr). Round first,
// then saturate: signed (OutSigned = 1) to [-2^(OutW-1), 2^(OutW-1) - 1], or
// unsigned (OutSigned = 0) to [0, 2^OutW - 1], a negative value to 0. Shift = 0
// is the saturation alone; OutW at least the rounded value's width (InW -
// Shift + 1; InW for Shift = 0) saturates nothing: the plain round_shr.
//
// The rounding adds the bit below the cut to the bits above it:
// (x + 2^(s-1)) >> s = (x >> s) + x[s-1], so the adder is InW - Shift + 1
// bits, not InW + 1. The saturation tests the bits
// above the output for copies of the sign, no compare with a constant (which
// Yosys builds as a subtractor).
`default_nettype none
module round_sat_shr #(
  parameter integer InW = 48,
  parameter integer Shift = 22,
  parameter integer OutW = 23,
  parameter integer OutSigned = 1
) (
  input  wire signed [InW-1:0] x_i,
  output reg         [OutW-1:0] y_o
);
  localparam integer RW = (Shift == 0) ? InW : InW - Shift + 1;  // the rounded value's bits
  wire signed [RW-1:0] r;
  generate
    if (Shift == 0) begin : g_none
      assign r = x_i;
    end else begin : g_round
      assign r = {x_i[InW-1], x_i[InW-1:Shift]} + {{(RW - 1){1'b0}}, x_i[Shift-1]};
    end
  endgenerate
  wire neg = r[RW-1];
  generate
    if (OutSigned != 0 && RW <= OutW) begin : g_s_fits
      wire [OutW+RW-1:0] se = {{OutW{neg}}, r};
      always @(*) y_o = se[OutW-1:0];
    end else if (OutSigned != 0) begin : g_s_sat
      // Out of range iff a bit from OutW - 1 up differs from the sign.
      wire hi_any = |r[RW-2:OutW-1];
      wire hi_all = &r[RW-2:OutW-1];
      always @(*) begin
        if (!neg && hi_any) y_o = {1'b0, {(OutW - 1){1'b1}}};
        else if (neg && !hi_all) y_o = {1'b1, {(OutW - 1){1'b0}}};
        else y_o = r[OutW-1:0];
      end
    end else if (RW - 1 <= OutW) begin : g_u_fits
      wire [OutW+RW-2:0] ze = {{OutW{1'b0}}, r[RW-2:0]};
      always @(*) y_o = neg ? {OutW{1'b0}} : ze[OutW-1:0];
    end else begin : g_u_sat
      wire hi_any = |r[RW-2:OutW];
      always @(*) y_o = neg ? {OutW{1'b0}} : hi_any ? {OutW{1'b1}} : r[OutW-1:0];
    end
  endgenerate
endmodule
`default_nettype wire
