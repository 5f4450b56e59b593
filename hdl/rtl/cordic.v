// cordic: vectoring-mode CORDIC, theta of (x, y) (model: fxp::cordic).
// 1. x < 0: rotate by 180 deg (x, y <- -x, -y; z <- half a turn); 2. scale by
// 2^Guard; 3. Iter iterations i = 0..Iter-1: m = sign of y; x += +-(y >>> i),
// y -= +-(x >>> i), z += +-atan_i; 4. theta = round_shr(z, Guard) wrapped to
// AngleW bits. The atan table is a parameter, from the generated header.
//
// Schedule (PipelineConfig::clocks_per_sample, cordic_per_clock):
// * Folded = 0: all Iter iterations combinational; done_o = start_i and
//   theta_o belongs to this clock's (x_i, y_i).
// * Folded = 1: start_i loads steps 1-2 into the x/y/z registers; each
//   later clock runs PerClock iterations (those past Iter are skipped)
//   until all are done. done_o is high in the clock of the last ones, and
//   theta_o (step 4 of that clock's result) is valid then only. start_i is
//   ignored while busy (the top never asserts it then).
// Both run the same iteration loop (cordic_chain below), so the arithmetic
// is one description whatever the schedule.
`default_nettype none
module cordic #(
  parameter integer InW = 23,      // input, signed
  parameter integer XyW = 33,      // x/y registers: InW + 3 + Guard
  parameter integer ZW = 28,       // z register: AngleW + Guard + 1
  parameter integer AngleW = 20,   // theta output
  parameter integer Guard = 7,
  parameter integer Iter = 20,
  parameter integer Folded = 0,
  parameter integer PerClock = Iter,
  // atan(2^-i) for i = 0..Iter-1, ZW bits each, entry i at bits [i*ZW +: ZW]
  // (generated: amrcomp_cfg.vh's cordic_atan, packed by the top).
  parameter [Iter*ZW-1:0] Atan = {(Iter * ZW){1'b0}}
) (
  input  wire              clk_i,
  input  wire              rst_ni,
  input  wire              start_i,
  input  wire [InW-1:0]    x_i,
  input  wire [InW-1:0]    y_i,
  output wire              done_o,
  output wire [AngleW-1:0] theta_o
);
  localparam integer IdxW = $clog2(Iter + PerClock + 1);

  // Steps 1-2.
  wire neg = x_i[InW-1];
  wire signed [XyW-1:0] x_ext = {{(XyW - InW){x_i[InW-1]}}, x_i};
  wire signed [XyW-1:0] y_ext = {{(XyW - InW){y_i[InW-1]}}, y_i};
  wire signed [XyW-1:0] x0 = (neg ? -x_ext : x_ext) <<< Guard;
  wire signed [XyW-1:0] y0 = (neg ? -y_ext : y_ext) <<< Guard;
  wire signed [ZW-1:0] z0 = neg ? ({{(ZW - 1){1'b0}}, 1'b1} <<< (AngleW + Guard - 1)) : {ZW{1'b0}};

  // Step 3: PerClock iterations from index idx (a constant 0 when not folded).
  reg signed [XyW-1:0] x_q, y_q;
  reg signed [ZW-1:0] z_q;
  reg [IdxW-1:0] idx_q;
  reg busy_q;
  wire signed [XyW-1:0] x_src = (Folded != 0) ? x_q : x0;
  wire signed [XyW-1:0] y_src = (Folded != 0) ? y_q : y0;
  wire signed [ZW-1:0] z_src = (Folded != 0) ? z_q : z0;
  wire [IdxW-1:0] idx = (Folded != 0) ? idx_q : {IdxW{1'b0}};
  reg signed [XyW-1:0] x_d, y_d;
  reg signed [ZW-1:0] z_d;
  reg signed [XyW-1:0] dx, dy;
  reg [IdxW-1:0] k;
  reg m;
  integer j;
  always @* begin : cordic_chain
    x_d = x_src;
    y_d = y_src;
    z_d = z_src;
    for (j = 0; j < PerClock; j = j + 1) begin
      k = idx + j[IdxW-1:0];
      m = y_d[XyW-1];
      dx = y_d >>> k;
      dy = x_d >>> k;
      if (k < Iter[IdxW-1:0]) begin
        x_d = m ? x_d - dx : x_d + dx;
        y_d = m ? y_d + dy : y_d - dy;
        z_d = m ? z_d - $signed(Atan[k*ZW +: ZW]) : z_d + $signed(Atan[k*ZW +: ZW]);
      end
    end
  end

  // Step 4.
  localparam signed [ZW:0] Half = (Guard == 0) ? {(ZW + 1){1'b0}} : ({{ZW{1'b0}}, 1'b1} <<< (Guard - 1));
  wire signed [ZW:0] zr = ({z_d[ZW-1], z_d} + Half) >>> Guard;
  assign theta_o = zr[AngleW-1:0];

  // Folded: the x/y/z registers, loaded by start_i and stepped while busy.
  // Not folded, they are never loaded (constant, removed by synthesis).
  wire last = idx_q + PerClock[IdxW-1:0] >= Iter[IdxW-1:0];
  assign done_o = (Folded != 0) ? busy_q && last : start_i;
  always @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      busy_q <= 1'b0;
      idx_q <= {IdxW{1'b0}};
      x_q <= {XyW{1'b0}};
      y_q <= {XyW{1'b0}};
      z_q <= {ZW{1'b0}};
    end else if (Folded != 0 && busy_q) begin
      busy_q <= !last;
      idx_q <= idx_q + PerClock[IdxW-1:0];
      x_q <= x_d;
      y_q <= y_d;
      z_q <= z_d;
    end else if (Folded != 0 && start_i) begin
      busy_q <= 1'b1;
      idx_q <= {IdxW{1'b0}};
      x_q <= x0;
      y_q <= y0;
      z_q <= z0;
    end
  end
endmodule
`default_nettype wire
