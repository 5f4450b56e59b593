// anchor_ctl: the control of the sector anchors, shared by accumulate
// (parallel) and accumulate_fold (model: online::accumulate::SectorRegs):
// the 16-bit Galois LFSR x^16+x^14+x^13+x^11+1 (seed 0xACE1), stepped by
// every sample that feeds the estimator, whose bits 8.. pick the slot j;
// the indices {sector, j} of the sample's sector and the next two; the
// valid bits (emptied by empty_i before the sample); the store rule (p
// replaces reg[s][j] if it is empty or the new LFSR's low AnchorDecim bits are
// zero); and the move register (mx, my) every stored point is relative to
// (move_i moves every anchor by (dx_i, dy_i) before the sample, modulo
// 2^PointW). Everything steps at en_i; mx_o/my_o are the sample's (after the
// move), mq_x_o/mq_y_o the registered ones.
`default_nettype none
module anchor_ctl #(
  parameter integer PointW = 19,
  parameter integer AnchorDecim = 3,
  parameter integer AnchorSlots = 2,       // log2 of the slots a sector
  parameter integer IdxW = 2 + AnchorSlots   // index bits: {sector, slot}
) (
  input  wire                 clk_i,
  input  wire                 rst_ni,
  input  wire                 en_i,
  input  wire                 empty_i,
  input  wire                 use_i,
  input  wire                 move_i,
  input  wire signed [PointW-1:0] dx_i,
  input  wire signed [PointW-1:0] dy_i,
  input  wire        [1:0]    s_i,
  output wire        [IdxW-1:0] i0_o,
  output wire        [IdxW-1:0] i1_o,
  output wire        [IdxW-1:0] i2_o,
  output wire                 b_vld_o,   // reg[s+1][j] valid (before this sample's store)
  output wire                 c_vld_o,   // reg[s+2][j] valid
  output wire                 store_o,   // use_i and p is stored at reg[s][j]
  output wire signed [PointW-1:0] mx_o,
  output wire signed [PointW-1:0] my_o,
  output wire signed [PointW-1:0] mq_x_o,
  output wire signed [PointW-1:0] mq_y_o
);
  localparam integer Anchors = 4 << AnchorSlots;
  reg [Anchors-1:0] av_q;
  reg [15:0]  lfsr_q;
  reg signed [PointW-1:0] mx_q, my_q;
  wire [15:0] lfsr_d = {1'b0, lfsr_q[15:1]} ^ (lfsr_q[0] ? 16'hB400 : 16'h0000);
  wire [4:0] slot = {2'b00, lfsr_d[10:8]} & ((5'd1 << AnchorSlots) - 5'd1);
  function automatic [IdxW-1:0] index(input [1:0] sec, input [4:0] sl);
    reg [6:0] w;
    begin
      w = ({5'd0, sec} << AnchorSlots) | {2'd0, sl};
      index = w[IdxW-1:0];
    end
  endfunction
  assign i0_o = index(s_i, slot);
  assign i1_o = index(s_i + 2'd1, slot);
  assign i2_o = index(s_i + 2'd2, slot);
  wire [Anchors-1:0] av = empty_i ? {Anchors{1'b0}} : av_q;
  // The stored anchor's one-hot index: a decoder (1 << i0 is a barrel shifter).
  reg [Anchors-1:0] i0_hot;
  integer hi;
  always @(*) for (hi = 0; hi < Anchors; hi = hi + 1) i0_hot[hi] = (i0_o == hi[IdxW-1:0]);
  assign b_vld_o = av[i1_o];
  assign c_vld_o = av[i2_o];
  assign store_o = use_i && (!av[i0_o] || ((lfsr_d & ((16'd1 << AnchorDecim) - 16'd1)) == 16'd0));
  assign mx_o = move_i ? mx_q + dx_i : mx_q;
  assign my_o = move_i ? my_q + dy_i : my_q;
  assign mq_x_o = mx_q;
  assign mq_y_o = my_q;
  always @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      av_q <= {Anchors{1'b0}};
      lfsr_q <= 16'hACE1;
      mx_q <= {PointW{1'b0}};
      my_q <= {PointW{1'b0}};
    end else if (en_i) begin
      av_q <= av | (store_o ? i0_hot : {Anchors{1'b0}});
      mx_q <= mx_o;
      my_q <= my_o;
      if (use_i) lfsr_q <= lfsr_d;
    end
  end
endmodule
`default_nettype wire
