// cordic: vectoring-mode CORDIC, theta of (x, y) (model: fxp::cordic).
// 1. x < 0: rotate by 180 deg (x, y <- -x, -y; z <- half a turn); 2. scale by
// 2^G; 3. N iterations: m = sign of y; x += +-(y >>> i), y -= +-(x >>> i),
// z += +-atan_i; 4. theta = round_shr(z, G) wrapped to AW bits. Unrolled and
// combinational (one clock); the atan table is a parameter, from the generated header.
`default_nettype none
module cordic #(
  parameter integer IW = 23,  // input, signed
  parameter integer XW = 33,  // x/y registers: IW + 3 + G
  parameter integer ZW = 28,  // z register: AW + G + 1
  parameter integer AW = 20,  // theta output
  parameter integer G = 7,
  parameter integer N = 20,
  // atan(2^-i) for i = 0..N-1, ZW bits each, entry i at bits [i*ZW +: ZW]
  // (generated: amrcomp_cfg.vh's cordic_atan, packed by the top).
  parameter [N*ZW-1:0] ATAN = {(N * ZW){1'b0}}
) (
  input  wire signed [IW-1:0] x_i,
  input  wire signed [IW-1:0] y_i,
  output wire        [AW-1:0] theta_o
);
  wire neg = x_i[IW-1];
  wire signed [XW-1:0] x_ext = {{(XW - IW){x_i[IW-1]}}, x_i};
  wire signed [XW-1:0] y_ext = {{(XW - IW){y_i[IW-1]}}, y_i};
  wire signed [XW-1:0] x0 = (neg ? -x_ext : x_ext) <<< G;
  wire signed [XW-1:0] y0 = (neg ? -y_ext : y_ext) <<< G;
  wire signed [ZW-1:0] z0 = neg ? ({{(ZW - 1){1'b0}}, 1'b1} <<< (AW + G - 1)) : {ZW{1'b0}};

  wire signed [XW-1:0] xs [0:N] /*verilator split_var*/;
  wire signed [XW-1:0] ys [0:N] /*verilator split_var*/;
  wire signed [ZW-1:0] zs [0:N] /*verilator split_var*/;
  assign xs[0] = x0;
  assign ys[0] = y0;
  assign zs[0] = z0;
  genvar i;
  generate
    for (i = 0; i < N; i = i + 1) begin : g_iter
      localparam [ZW-1:0] A = ATAN[i*ZW +: ZW];
      wire m = ys[i][XW-1];
      wire signed [XW-1:0] dx = ys[i] >>> i;
      wire signed [XW-1:0] dy = xs[i] >>> i;
      assign xs[i+1] = m ? xs[i] - dx : xs[i] + dx;
      assign ys[i+1] = m ? ys[i] + dy : ys[i] - dy;
      assign zs[i+1] = m ? zs[i] - $signed(A) : zs[i] + $signed(A);
    end
  endgenerate

  localparam signed [ZW:0] HALF = (G == 0) ? {(ZW + 1){1'b0}} : ({{ZW{1'b0}}, 1'b1} <<< (G - 1));
  wire signed [ZW:0] zr = ({zs[N][ZW-1], zs[N]} + HALF) >>> G;
  assign theta_o = zr[AW-1:0];
endmodule
`default_nettype wire
