// factor_regs: the state in force (model: fxp::FxState), swapped atomically
// (every register at once) when swap_i is high with a consumed sample: the
// nine factor registers, the four drift-loop accumulators, the deviation
// level of the estimate they came from, the count of tracking updates and
// the running mean of the levels, the offsets' drift detectors. At a tick
// without HOLD (tick_i, after the swap if any) the offsets move by their
// ramps v1, v2
// (model: fxp::FxCalibrator::step): {o, frac} + v saturated to OffsetW + RampFrac
// bits, frac the offsets' RampFrac fraction bits (0 after a swap). act_* are
// the offsets and gains that sample uses; the other outputs are the registers before it
// (the solver reads them as the state in force once it has started).
`default_nettype none
module factor_regs #(
  parameter integer OffsetW = 24, parameter integer GainW = 22, parameter integer TW = 22, parameter integer RW = 34,
  parameter integer DriftOW = 41, parameter integer DriftAW = 52, parameter integer RampFrac = 16,
  parameter integer DetectW = 11,
  parameter [GainW-1:0] InitG = 22'd1048576, parameter [TW-1:0] InitT = 22'd1048576,
  parameter [RW-1:0] InitR = 34'd0
) (
  input  wire                  clk_i,
  input  wire                  rst_ni,
  input  wire                  swap_i,
  input  wire                  tick_i,
  input  wire signed [OffsetW-1:0] new_o1_i, input wire signed [OffsetW-1:0] new_o2_i,
  input  wire        [GainW-1:0]  new_g1_i, input wire        [GainW-1:0]  new_g2_i,
  input  wire        [TW-1:0]  new_t_i,  input wire        [TW-1:0]  new_t1_i,
  input  wire        [RW-1:0]  new_a1_i, input wire        [RW-1:0]  new_a2_i, input wire [RW-1:0] new_r_i,
  input  wire signed [DriftOW-1:0] new_v1_i, input wire signed [DriftOW-1:0] new_v2_i,
  input  wire signed [DriftAW-1:0] new_v3_i, input wire signed [DriftAW-1:0] new_v4_i,
  input  wire        [4:0]     new_lvl_i, input wire [7:0] new_trk_i, input wire [7:0] new_mlv_i,
  input  wire        [DetectW-1:0] new_det1_i, input wire [DetectW-1:0] new_det2_i,
  output wire signed [OffsetW-1:0] act_o1_o, output wire signed [OffsetW-1:0] act_o2_o,
  output wire        [GainW-1:0]  act_g1_o, output wire        [GainW-1:0]  act_g2_o,
  // The registers themselves (the state before this sample's swap).
  output wire signed [OffsetW-1:0] o1_o, output wire signed [OffsetW-1:0] o2_o,
  output wire        [GainW-1:0]   g1_o, output wire        [GainW-1:0]   g2_o,
  output wire        [TW-1:0]      t_o,  output wire        [TW-1:0]      t1_o,
  output wire        [RW-1:0]      a1_o, output wire        [RW-1:0]      a2_o, output wire [RW-1:0] r_o,
  output wire signed [DriftOW-1:0] v1_o, output wire signed [DriftOW-1:0] v2_o,
  output wire signed [DriftAW-1:0] v3_o, output wire signed [DriftAW-1:0] v4_o,
  output wire        [4:0]         lvl_o, output wire [7:0] trk_o, output wire [7:0] mlv_o,
  output wire        [DetectW-1:0] det1_o, output wire [DetectW-1:0] det2_o
);
  reg signed [OffsetW-1:0] o1_q, o2_q;
  reg        [GainW-1:0]   g1_q, g2_q;
  reg        [TW-1:0]      t_q, t1_q;
  reg        [RW-1:0]      a1_q, a2_q, r_q;
  reg signed [DriftOW-1:0] v1_q, v2_q;
  reg signed [DriftAW-1:0] v3_q, v4_q;
  reg        [4:0]         lvl_q;
  reg        [7:0]         trk_q, mlv_q;
  reg        [DetectW-1:0] det1_q, det2_q;
  reg        [RampFrac-1:0] f1_q, f2_q;
  assign {o1_o, o2_o, g1_o, g2_o, t_o, t1_o, a1_o, a2_o, r_o, v1_o, v2_o, v3_o, v4_o, lvl_o, trk_o, mlv_o, det1_o, det2_o} =
         {o1_q, o2_q, g1_q, g2_q, t_q, t1_q, a1_q, a2_q, r_q, v1_q, v2_q, v3_q, v4_q, lvl_q, trk_q, mlv_q, det1_q, det2_q};

  // The ramp: {o, frac} + v, saturated to OffsetW + RampFrac bits (round_sat_shr
  // with no shift: the saturation alone).
  localparam integer RampW = OffsetW + RampFrac;
  function automatic signed [RampW+1:0] ramp_sum(input signed [OffsetW-1:0] o, input [RampFrac-1:0] f, input signed [DriftOW-1:0] v);
    ramp_sum = $signed({{2{o[OffsetW-1]}}, o, f}) + $signed({{(RampW + 2 - DriftOW){v[DriftOW-1]}}, v});
  endfunction
  wire signed [OffsetW-1:0] base_o1 = swap_i ? new_o1_i : o1_q;
  wire signed [OffsetW-1:0] base_o2 = swap_i ? new_o2_i : o2_q;
  wire signed [DriftOW-1:0] act_v1 = swap_i ? new_v1_i : v1_q;  // the ramps this tick applies
  wire signed [DriftOW-1:0] act_v2 = swap_i ? new_v2_i : v2_q;
  wire signed [RampW+1:0] rs1 = ramp_sum(base_o1, swap_i ? {RampFrac{1'b0}} : f1_q, act_v1);
  wire signed [RampW+1:0] rs2 = ramp_sum(base_o2, swap_i ? {RampFrac{1'b0}} : f2_q, act_v2);
  wire [RampW-1:0] ext1, ext2;
  round_sat_shr #(.InW(RampW + 2), .Shift(0), .OutW(RampW)) u_ramp1 (.x_i(rs1), .y_o(ext1));
  round_sat_shr #(.InW(RampW + 2), .Shift(0), .OutW(RampW)) u_ramp2 (.x_i(rs2), .y_o(ext2));
  assign act_o1_o = tick_i ? ext1[RampW-1:RampFrac] : base_o1;
  assign act_o2_o = tick_i ? ext2[RampW-1:RampFrac] : base_o2;
  assign act_g1_o = swap_i ? new_g1_i : g1_q;
  assign act_g2_o = swap_i ? new_g2_i : g2_q;
  always @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      o1_q <= {OffsetW{1'b0}}; o2_q <= {OffsetW{1'b0}};
      g1_q <= InitG; g2_q <= InitG; t_q <= InitT; t1_q <= InitT;
      a1_q <= InitR; a2_q <= InitR; r_q <= InitR;
      v1_q <= {DriftOW{1'b0}}; v2_q <= {DriftOW{1'b0}}; v3_q <= {DriftAW{1'b0}}; v4_q <= {DriftAW{1'b0}};
      lvl_q <= 5'd0; trk_q <= 8'd0; mlv_q <= 8'd0;
      det1_q <= {DetectW{1'b0}}; det2_q <= {DetectW{1'b0}}; f1_q <= {RampFrac{1'b0}}; f2_q <= {RampFrac{1'b0}};
    end else begin
      if (swap_i) begin
        g1_q <= new_g1_i; g2_q <= new_g2_i;
        t_q <= new_t_i; t1_q <= new_t1_i; a1_q <= new_a1_i; a2_q <= new_a2_i; r_q <= new_r_i;
        v1_q <= new_v1_i; v2_q <= new_v2_i; v3_q <= new_v3_i; v4_q <= new_v4_i;
        lvl_q <= new_lvl_i; trk_q <= new_trk_i; mlv_q <= new_mlv_i;
        det1_q <= new_det1_i; det2_q <= new_det2_i;
      end
      if (swap_i || tick_i) begin
        o1_q <= act_o1_o; o2_q <= act_o2_o;
        f1_q <= tick_i ? ext1[RampFrac-1:0] : {RampFrac{1'b0}};
        f2_q <= tick_i ? ext2[RampFrac-1:0] : {RampFrac{1'b0}};
      end
    end
  end
endmodule
`default_nettype wire
