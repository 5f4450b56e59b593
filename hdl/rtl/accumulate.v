// accumulate: the sector anchor registers (2^AnchorSlots slots a sector; their
// LFSR, valid bits and move register in anchor_ctl, shared with
// accumulate_fold), the exact triple and pair terms, and the seven window sums
// (model: fxp::accumulate::accumulate, online::accumulate::SectorRegs).
//
// For a point p in sector s that feeds the estimator (use_i): the LFSR steps
// and its bits 8.. pick the slot j; the triple (p, reg[s+1][j], reg[s+2][j])
// adds sign(den)*num1, sign(den)*num2, |den| if both anchors are valid; the
// pair (p, reg[s+1][j]) adds sign(den7)*num, |den7|, sign(den8)*num, |den8| if
// reg[s+1][j] is valid; then p replaces reg[s][j] if it is empty or the new
// LFSR's low AnchorDecim bits are zero. clear_i empties the sums and
// empty_i the anchors before this sample (a window closed; an acquisition
// swap). move_i moves every anchor by (dx_i, dy_i) before this sample
// (model: the anchor move at a tracking swap, modulo 2^PointW): the move is
// kept in one register pair (mx, my) that every stored point is relative
// to, so that a point reads as reg + m and is stored as p - m, all modulo
// 2^PointW. Widths: docs/fixed-point.md.
`default_nettype none
module accumulate #(
  parameter integer PointW = 19,
  parameter integer AnchorDecim = 3,
  parameter integer AnchorSlots = 2,  // log2 of the slots a sector
  parameter integer AccTriNumW = 73,  // triple numerator sums
  parameter integer AccTriDenW = 56,  // triple denominator sum
  parameter integer AccPairNumW = 89,  // pair numerator sums
  parameter integer AccPairDenW = 53   // pair denominator sums
) (
  input  wire                  clk_i,
  input  wire                  rst_ni,
  input  wire                  en_i,     // a sample is consumed this cycle
  input  wire                  clear_i,  // the window closed before it
  input  wire                  empty_i,  // the anchors are emptied before it
  input  wire                  use_i,    // it feeds the estimator
  input  wire                  move_i,   // the anchors move by (dx_i, dy_i) before it
  input  wire signed [PointW-1:0]  dx_i,
  input  wire signed [PointW-1:0]  dy_i,
  input  wire        [1:0]     s_i,
  input  wire signed [PointW-1:0]  px_i,
  input  wire signed [PointW-1:0]  py_i,
  output reg  signed [AccTriNumW-1:0] tri_num1_o,
  output reg  signed [AccTriNumW-1:0] tri_num2_o,
  output reg         [AccTriDenW-1:0] tri_den_o,
  output reg  signed [AccPairNumW-1:0] pair_num7_o,
  output reg         [AccPairDenW-1:0] pair_den7_o,
  output reg  signed [AccPairNumW-1:0] pair_num8_o,
  output reg         [AccPairDenW-1:0] pair_den8_o
);
  // Anchor registers (index sector*Slots + slot) and their control (anchor_ctl).
  localparam integer Slots = 1 << AnchorSlots;
  localparam integer IdxW = 2 + AnchorSlots;  // index bits: {sector, slot}
  reg signed [PointW-1:0] ax_q [0:4*Slots-1];
  reg signed [PointW-1:0] ay_q [0:4*Slots-1];
  wire [IdxW-1:0] i0, i1, i2;
  wire b_vld, c_vld, store;
  wire signed [PointW-1:0] mx, my, mq_x, mq_y;  // mq_*: the registered move, unused here
  anchor_ctl #(.PointW(PointW), .AnchorDecim(AnchorDecim), .AnchorSlots(AnchorSlots)) u_ctl (
    .clk_i, .rst_ni, .en_i, .empty_i, .use_i, .move_i, .dx_i, .dy_i, .s_i,
    .i0_o(i0), .i1_o(i1), .i2_o(i2), .b_vld_o(b_vld), .c_vld_o(c_vld), .store_o(store),
    .mx_o(mx), .my_o(my), .mq_x_o(mq_x), .mq_y_o(mq_y)
  );
  wire signed [PointW-1:0] bx = ax_q[i1] + mx, by = ay_q[i1] + my;
  wire signed [PointW-1:0] cx = ax_q[i2] + mx, cy = ay_q[i2] + my;

  // Triple terms, exact (model: triple_terms).
  localparam integer SqW = 2 * PointW + 2;
  localparam integer DiffW = PointW + 1;
  localparam integer TriNumW = SqW + DiffW + 1;
  function automatic signed [SqW-1:0] sq(input signed [PointW-1:0] x, input signed [PointW-1:0] y);
    sq = $signed({{(SqW - PointW){x[PointW-1]}}, x}) * $signed({{(SqW - PointW){x[PointW-1]}}, x})
       + $signed({{(SqW - PointW){y[PointW-1]}}, y}) * $signed({{(SqW - PointW){y[PointW-1]}}, y});
  endfunction
  function automatic signed [DiffW-1:0] dif(input signed [PointW-1:0] a, input signed [PointW-1:0] b);
    dif = $signed({a[PointW-1], a}) - $signed({b[PointW-1], b});
  endfunction
  wire signed [SqW-1:0] ra = sq(px_i, py_i);
  wire signed [SqW-1:0] ta = sq(bx, by) - ra;
  wire signed [SqW-1:0] tb = sq(cx, cy) - ra;
  wire signed [DiffW-1:0] tc = dif(cy, py_i);
  wire signed [DiffW-1:0] td = dif(by, py_i);
  wire signed [DiffW-1:0] te = dif(bx, px_i);
  wire signed [DiffW-1:0] tf = dif(cx, px_i);
  wire signed [TriNumW-1:0] ta_w = {{(TriNumW - SqW){ta[SqW-1]}}, ta};
  wire signed [TriNumW-1:0] tb_w = {{(TriNumW - SqW){tb[SqW-1]}}, tb};
  wire signed [TriNumW-1:0] tc_w = {{(TriNumW - DiffW){tc[DiffW-1]}}, tc};
  wire signed [TriNumW-1:0] td_w = {{(TriNumW - DiffW){td[DiffW-1]}}, td};
  wire signed [TriNumW-1:0] te_w = {{(TriNumW - DiffW){te[DiffW-1]}}, te};
  wire signed [TriNumW-1:0] tf_w = {{(TriNumW - DiffW){tf[DiffW-1]}}, tf};
  wire signed [TriNumW-1:0] num1 = ta_w * tc_w - tb_w * td_w;
  wire signed [TriNumW-1:0] num2 = tb_w * te_w - ta_w * tf_w;
  localparam integer TriDenW = 2 * PointW + 4;
  wire signed [TriDenW-1:0] tc_d = {{(TriDenW - DiffW){tc[DiffW-1]}}, tc};
  wire signed [TriDenW-1:0] td_d = {{(TriDenW - DiffW){td[DiffW-1]}}, td};
  wire signed [TriDenW-1:0] te_d = {{(TriDenW - DiffW){te[DiffW-1]}}, te};
  wire signed [TriDenW-1:0] tf_d = {{(TriDenW - DiffW){tf[DiffW-1]}}, tf};
  wire signed [TriDenW-1:0] den = (tc_d * te_d - td_d * tf_d) <<< 1;

  // Pair terms, exact (model: pair_terms).
  localparam integer PairProdW = 2 * PointW;
  localparam integer PairNumW = 4 * PointW + 1;
  wire signed [PairProdW-1:0] pp = $signed({{PointW{bx[PointW-1]}}, bx}) * $signed({{PointW{py_i[PointW-1]}}, py_i});
  wire signed [PairProdW-1:0] pq = $signed({{PointW{px_i[PointW-1]}}, px_i}) * $signed({{PointW{by[PointW-1]}}, by});
  wire signed [PairNumW-1:0] pp_w = {{(PairNumW - PairProdW){pp[PairProdW-1]}}, pp};
  wire signed [PairNumW-1:0] pq_w = {{(PairNumW - PairProdW){pq[PairProdW-1]}}, pq};
  wire signed [PairNumW-1:0] pnum = pp_w * pp_w - pq_w * pq_w;
  wire signed [SqW-1:0] d7 = $signed({{(SqW - PointW){py_i[PointW-1]}}, py_i}) * $signed({{(SqW - PointW){py_i[PointW-1]}}, py_i})
                           - $signed({{(SqW - PointW){by[PointW-1]}}, by}) * $signed({{(SqW - PointW){by[PointW-1]}}, by});
  wire signed [SqW-1:0] d8 = $signed({{(SqW - PointW){bx[PointW-1]}}, bx}) * $signed({{(SqW - PointW){bx[PointW-1]}}, bx})
                           - $signed({{(SqW - PointW){px_i[PointW-1]}}, px_i}) * $signed({{(SqW - PointW){px_i[PointW-1]}}, px_i});

  // Sign folding and accumulation (terms fit their sums by construction).
  wire signed [TriNumW-1:0] f1 = den[TriDenW-1] ? -num1 : num1;
  wire signed [TriNumW-1:0] f2 = den[TriDenW-1] ? -num2 : num2;
  wire        [TriDenW-1:0] fd = den[TriDenW-1] ? -den : den;
  wire signed [PairNumW-1:0] f7 = d7[SqW-1] ? -pnum : pnum;
  wire signed [PairNumW-1:0] f8 = d8[SqW-1] ? -pnum : pnum;
  wire        [SqW-1:0] a7 = d7[SqW-1] ? -d7 : d7;
  wire        [SqW-1:0] a8 = d8[SqW-1] ? -d8 : d8;

  wire do_tri = en_i && use_i && b_vld && c_vld;
  wire do_pair = en_i && use_i && b_vld;
  wire signed [AccTriNumW-1:0] n1_base = clear_i ? {AccTriNumW{1'b0}} : tri_num1_o;
  wire signed [AccTriNumW-1:0] n2_base = clear_i ? {AccTriNumW{1'b0}} : tri_num2_o;
  wire        [AccTriDenW-1:0] d_base = clear_i ? {AccTriDenW{1'b0}} : tri_den_o;
  wire signed [AccPairNumW-1:0] p7_base = clear_i ? {AccPairNumW{1'b0}} : pair_num7_o;
  wire signed [AccPairNumW-1:0] p8_base = clear_i ? {AccPairNumW{1'b0}} : pair_num8_o;
  wire        [AccPairDenW-1:0] q7_base = clear_i ? {AccPairDenW{1'b0}} : pair_den7_o;
  wire        [AccPairDenW-1:0] q8_base = clear_i ? {AccPairDenW{1'b0}} : pair_den8_o;

  integer k;
  always @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      tri_num1_o <= {AccTriNumW{1'b0}};
      tri_num2_o <= {AccTriNumW{1'b0}};
      tri_den_o <= {AccTriDenW{1'b0}};
      pair_num7_o <= {AccPairNumW{1'b0}};
      pair_den7_o <= {AccPairDenW{1'b0}};
      pair_num8_o <= {AccPairNumW{1'b0}};
      pair_den8_o <= {AccPairDenW{1'b0}};
      for (k = 0; k < 4 * Slots; k = k + 1) begin
        ax_q[k] <= {PointW{1'b0}};
        ay_q[k] <= {PointW{1'b0}};
      end
    end else if (en_i) begin
      tri_num1_o <= do_tri ? n1_base + {{(AccTriNumW - TriNumW){f1[TriNumW-1]}}, f1} : n1_base;
      tri_num2_o <= do_tri ? n2_base + {{(AccTriNumW - TriNumW){f2[TriNumW-1]}}, f2} : n2_base;
      tri_den_o <= do_tri ? d_base + {{(AccTriDenW - TriDenW){1'b0}}, fd} : d_base;
      pair_num7_o <= do_pair ? p7_base + {{(AccPairNumW - PairNumW){f7[PairNumW-1]}}, f7} : p7_base;
      pair_den7_o <= do_pair ? q7_base + {{(AccPairDenW - SqW){1'b0}}, a7} : q7_base;
      pair_num8_o <= do_pair ? p8_base + {{(AccPairNumW - PairNumW){f8[PairNumW-1]}}, f8} : p8_base;
      pair_den8_o <= do_pair ? q8_base + {{(AccPairDenW - SqW){1'b0}}, a8} : q8_base;
      if (store) begin
        ax_q[i0] <= px_i - mx;
        ay_q[i0] <= py_i - my;
      end
    end
  end
endmodule
`default_nettype wire
