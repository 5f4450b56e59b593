// cordic: vectoring-mode CORDIC, theta of (x, y) (model: fxp::cordic).
// 1. x < 0: rotate by 180 deg (x, y <- -x, -y; z <- half a turn); 2. scale by
// 2^Guard; 3. Iter iterations i = 0..Iter-1: m = sign of y; x += +-(y >>> i),
// y -= +-(x >>> i), z += +-atan_i; 4. theta = round_shr(z, Guard) wrapped to
// AngleW bits. The atan table is a parameter, from the generated header.
//
// Schedule (PipelineConfig::clocks_per_sample, cordic_per_clock):
// * Folded = 0, Stages = 1: all Iter iterations combinational; done_o =
//   start_i and theta_o belongs to this clock's (x_i, y_i).
// * Folded = 0, Stages = S > 1 (pipelined, one sample a clock): PerClock
//   iterations a stage, S - 1 registers between the stages, each with its
//   valid bit, all advancing together on en_i (the top's output register
//   free or being read) and holding otherwise; (x_i, y_i) enters with
//   start_i, and done_o/theta_o belong to the sample that entered S - 1
//   advancing edges before.
// * Folded = 1: start_i loads steps 1-2 into the x/y/z registers; each
//   later clock runs PerClock iterations (those past Iter are skipped)
//   until all are done. done_o is high in the clock of the last ones, and
//   theta_o (step 4 of that clock's result) is valid then only. start_i is
//   ignored while busy (the top never asserts it then).
// All run the same iteration loop (the function iterate below), so the
// arithmetic is one description whatever the schedule.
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
  parameter integer Stages = 1,
  // atan(2^-i) for i = 0..Iter-1, ZW bits each, entry i at bits [i*ZW +: ZW]
  // (generated: amrcomp_cfg.vh's cordic_atan, packed by the top).
  parameter [Iter*ZW-1:0] Atan = {(Iter * ZW){1'b0}}
) (
  input  wire              clk_i,
  input  wire              rst_ni,
  input  wire              start_i,
  input  wire              en_i,     // pipelined: the stages advance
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
  // -v as (v ^ s) + s: one incrementer, not a negation and a multiplexer.
  wire signed [XyW-1:0] x0 = ((x_ext ^ {XyW{neg}}) + {{(XyW - 1){1'b0}}, neg}) <<< Guard;
  wire signed [XyW-1:0] y0 = ((y_ext ^ {XyW{neg}}) + {{(XyW - 1){1'b0}}, neg}) <<< Guard;
  wire signed [ZW-1:0] z0 = neg ? ({{(ZW - 1){1'b0}}, 1'b1} <<< (AngleW + Guard - 1)) : {ZW{1'b0}};

  // Step 3: PerClock iterations from index idx (those past Iter skipped),
  // on {x, y, z}.
  localparam integer SW = 2 * XyW + ZW;
  localparam integer LastIdxI = (Stages - 1) * PerClock;  // pipelined: the last stage's first
  localparam [IdxW-1:0] LastIdx = LastIdxI[IdxW-1:0];
  // Each of x, y, z adds or subtracts on one adder with a carry-in (a - b =
  // a + ~b + 1; bit 0 of {a, 1} + {b ^ c, c} carries c), not an adder, a
  // subtractor and a multiplexer.
  // atan_k: the table's entries selected by a compare each (a ROM of the
  // index). A variable part select of the packed table, Atan[k*ZW +: ZW],
  // is built as a shifter over all Iter*ZW bits: 623 multiplexers, 417
  // LUT4 more in synth_ice40 for the folded default.
  function automatic [ZW-1:0] atan_of(input [IdxW-1:0] k);
    integer i;
    begin
      atan_of = {ZW{1'b0}};
      for (i = 0; i < Iter; i = i + 1) if (k == i[IdxW-1:0]) atan_of = Atan[i*ZW +: ZW];
    end
  endfunction
  function automatic [SW-1:0] iterate(input [SW-1:0] xyz, input [IdxW-1:0] idx);
    reg signed [XyW-1:0] x, y, dx, dy;
    reg signed [ZW-1:0] z;
    reg [XyW:0] x_cin, y_cin;
    reg [ZW:0] z_cin;
    reg [IdxW-1:0] k;
    reg m;
    integer j;
    begin
      {x, y, z} = xyz;
      for (j = 0; j < PerClock; j = j + 1) begin
        k = idx + j[IdxW-1:0];
        m = y[XyW-1];
        dx = y >>> k;
        dy = x >>> k;
        if (k < Iter[IdxW-1:0]) begin
          x_cin = {x, 1'b1} + {dx ^ {XyW{m}}, m};                    // m ? x - dx : x + dx
          y_cin = {y, 1'b1} + {dy ^ {XyW{!m}}, !m};                  // m ? y + dy : y - dy
          z_cin = {z, 1'b1} + {atan_of(k) ^ {ZW{m}}, m};       // m ? z - atan : z + atan
          x = x_cin[XyW:1];
          y = y_cin[XyW:1];
          z = z_cin[ZW:1];
        end
      end
      iterate = {x, y, z};
    end
  endfunction
  wire [SW-1:0] xyz0 = {x0, y0, z0};
  wire [SW-1:0] xyz_d;
  wire stage_done;
  generate
    if (Folded != 0) begin : g_fold
      // The iteration registers, loaded by start_i and stepped while busy.
      reg [SW-1:0] xyz_q;
      reg [IdxW-1:0] idx_q;
      reg busy_q;
      wire unused_en = en_i;
      assign xyz_d = iterate(xyz_q, idx_q);
      assign stage_done = busy_q && (idx_q + PerClock[IdxW-1:0] >= Iter[IdxW-1:0]);
      always @(posedge clk_i or negedge rst_ni) begin
        if (!rst_ni) begin
          busy_q <= 1'b0;
          idx_q <= {IdxW{1'b0}};
          xyz_q <= {SW{1'b0}};
        end else if (busy_q) begin
          busy_q <= !stage_done;
          idx_q <= idx_q + PerClock[IdxW-1:0];
          xyz_q <= xyz_d;
        end else if (start_i) begin
          busy_q <= 1'b1;
          idx_q <= {IdxW{1'b0}};
          xyz_q <= xyz0;
        end
      end
    end else if (Stages == 1) begin : g_comb
      wire unused_clk = clk_i, unused_rst = rst_ni, unused_en = en_i;
      assign xyz_d = iterate(xyz0, {IdxW{1'b0}});
      assign stage_done = start_i;
    end else begin : g_pipe
      // Stage s (0..Stages-1) runs iterations s*PerClock..; stage s < Stages - 1
      // has a register for stage s + 1: chain[(s+1)*SW +: SW] and vld[s+1]
      // (a generate loop: a procedural loop over an array of registers
      // cannot be unrolled by Verilator once iterate's table lookup is in it).
      wire [Stages*SW-1:0] chain;
      wire [Stages-1:0]    vld;
      assign chain[0 +: SW] = xyz0;
      assign vld[0] = start_i;
      genvar s;
      for (s = 0; s < Stages - 1; s = s + 1) begin : g_stage
        localparam integer FirstI = s * PerClock;
        localparam [IdxW-1:0] First = FirstI[IdxW-1:0];
        reg [SW-1:0] q;
        reg          v;
        always @(posedge clk_i or negedge rst_ni) begin
          if (!rst_ni) begin
            q <= {SW{1'b0}};
            v <= 1'b0;
          end else if (en_i) begin
            q <= iterate(chain[s*SW +: SW], First);
            v <= vld[s];
          end
        end
        assign chain[(s+1)*SW +: SW] = q;
        assign vld[s+1] = v;
      end
      assign xyz_d = iterate(chain[(Stages-1)*SW +: SW], LastIdx);
      assign stage_done = vld[Stages-1];
    end
  endgenerate
  wire signed [ZW-1:0] z_d = xyz_d[ZW-1:0];

  // Step 4.
  localparam signed [ZW:0] Half = (Guard == 0) ? {(ZW + 1){1'b0}} : ({{ZW{1'b0}}, 1'b1} <<< (Guard - 1));
  wire signed [ZW:0] zr = ({z_d[ZW-1], z_d} + Half) >>> Guard;
  assign theta_o = zr[AngleW-1:0];

  assign done_o = stage_done;
endmodule
`default_nettype wire
