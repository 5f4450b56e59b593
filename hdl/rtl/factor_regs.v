// factor_regs: the state in force (model: fxp::FxState), swapped atomically
// (every register at once) when swap_i is high with a consumed sample: the
// nine factor registers, the four drift-loop accumulators, the deviation
// level of the estimate they came from, the count of tracking updates and
// the running mean of the levels, the offsets' drift detectors. At a tick
// without HOLD (tick_i, after the swap if any) the offsets move by their
// ramps v1, v2
// (model: fxp::FxCalibrator::step): {o, frac} + v saturated to OFW + RampF
// bits, frac the offsets' RampF fraction bits (0 after a swap). act_* are
// the offsets and gains that sample uses; *_q are the registers before it
// (the solver reads them as the state in force once it has started).
`default_nettype none
module factor_regs #(
  parameter integer OFW = 24, parameter integer GW = 22, parameter integer TW = 22, parameter integer RW = 34,
  parameter integer DOW = 41, parameter integer DAW = 52, parameter integer RampF = 16,
  parameter integer DetW = 11,
  parameter [GW-1:0] INIT_G = 22'd1048576, parameter [TW-1:0] INIT_T = 22'd1048576,
  parameter [RW-1:0] INIT_R = 34'd0
) (
  input  wire                  clk_i,
  input  wire                  rst_ni,
  input  wire                  swap_i,
  input  wire                  tick_i,
  input  wire signed [OFW-1:0] new_o1_i, input wire signed [OFW-1:0] new_o2_i,
  input  wire        [GW-1:0]  new_g1_i, input wire        [GW-1:0]  new_g2_i,
  input  wire        [TW-1:0]  new_t_i,  input wire        [TW-1:0]  new_t1_i,
  input  wire        [RW-1:0]  new_a1_i, input wire        [RW-1:0]  new_a2_i, input wire [RW-1:0] new_r_i,
  input  wire signed [DOW-1:0] new_v1_i, input wire signed [DOW-1:0] new_v2_i,
  input  wire signed [DAW-1:0] new_v3_i, input wire signed [DAW-1:0] new_v4_i,
  input  wire        [4:0]     new_lvl_i, input wire [7:0] new_trk_i, input wire [7:0] new_mlv_i,
  input  wire        [DetW-1:0] new_det1_i, input wire [DetW-1:0] new_det2_i,
  output wire signed [OFW-1:0] act_o1_o, output wire signed [OFW-1:0] act_o2_o,
  output wire        [GW-1:0]  act_g1_o, output wire        [GW-1:0]  act_g2_o,
  // The registers themselves (the state before this sample's swap).
  output reg  signed [OFW-1:0] o1_q, output reg signed [OFW-1:0] o2_q,
  output reg         [GW-1:0]  g1_q, output reg        [GW-1:0]  g2_q,
  output reg         [TW-1:0]  t_q,  output reg        [TW-1:0]  t1_q,
  output reg         [RW-1:0]  a1_q, output reg        [RW-1:0]  a2_q, output reg [RW-1:0] r_q,
  output reg  signed [DOW-1:0] v1_q, output reg signed [DOW-1:0] v2_q,
  output reg  signed [DAW-1:0] v3_q, output reg signed [DAW-1:0] v4_q,
  output reg         [4:0]     lvl_q, output reg [7:0] trk_q, output reg [7:0] mlv_q,
  output reg         [DetW-1:0] det1_q, output reg [DetW-1:0] det2_q
);
  reg        [RampF-1:0] f1_q, f2_q;

  // The ramp: {o, frac} + v, saturated to OFW + RampF bits.
  localparam integer EW = OFW + RampF;
  function automatic [EW-1:0] ramp(input signed [OFW-1:0] o, input [RampF-1:0] f, input signed [DOW-1:0] v);
    reg signed [EW+1:0] s, maxv;
    begin
      s = $signed({{2{o[OFW-1]}}, o, f}) + $signed({{(EW + 2 - DOW){v[DOW-1]}}, v});
      maxv = $signed({3'b000, {(EW - 1){1'b1}}});
      if (s > maxv) ramp = maxv[EW-1:0];
      else if (s < ~maxv) ramp = ~maxv[EW-1:0];
      else ramp = s[EW-1:0];
    end
  endfunction
  wire signed [OFW-1:0] base_o1 = swap_i ? new_o1_i : o1_q;
  wire signed [OFW-1:0] base_o2 = swap_i ? new_o2_i : o2_q;
  wire signed [DOW-1:0] act_v1 = swap_i ? new_v1_i : v1_q;  // the ramps this tick applies
  wire signed [DOW-1:0] act_v2 = swap_i ? new_v2_i : v2_q;
  wire [EW-1:0] ext1 = ramp(base_o1, swap_i ? {RampF{1'b0}} : f1_q, act_v1);
  wire [EW-1:0] ext2 = ramp(base_o2, swap_i ? {RampF{1'b0}} : f2_q, act_v2);
  assign act_o1_o = tick_i ? ext1[EW-1:RampF] : base_o1;
  assign act_o2_o = tick_i ? ext2[EW-1:RampF] : base_o2;
  assign act_g1_o = swap_i ? new_g1_i : g1_q;
  assign act_g2_o = swap_i ? new_g2_i : g2_q;
  always @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      o1_q <= {OFW{1'b0}}; o2_q <= {OFW{1'b0}};
      g1_q <= INIT_G; g2_q <= INIT_G; t_q <= INIT_T; t1_q <= INIT_T;
      a1_q <= INIT_R; a2_q <= INIT_R; r_q <= INIT_R;
      v1_q <= {DOW{1'b0}}; v2_q <= {DOW{1'b0}}; v3_q <= {DAW{1'b0}}; v4_q <= {DAW{1'b0}};
      lvl_q <= 5'd0; trk_q <= 8'd0; mlv_q <= 8'd0;
      det1_q <= {DetW{1'b0}}; det2_q <= {DetW{1'b0}}; f1_q <= {RampF{1'b0}}; f2_q <= {RampF{1'b0}};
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
        f1_q <= tick_i ? ext1[RampF-1:0] : {RampF{1'b0}};
        f2_q <= tick_i ? ext2[RampF-1:0] : {RampF{1'b0}};
      end
    end
  end
endmodule
`default_nettype wire
