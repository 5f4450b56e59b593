// accumulate: the sector anchor registers (2^SLOTS slots a sector; their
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
// (model: the anchor move at a tracking swap, modulo 2^PW): the move is
// kept in one register pair (mx, my) that every stored point is relative
// to, so that a point reads as reg + m and is stored as p - m, all modulo
// 2^PW. Widths: docs/fixed-point.md.
`default_nettype none
module accumulate #(
  parameter integer PW = 19,
  parameter integer DECIM = 3,
  parameter integer SLOTS = 2,  // log2 of the slots a sector
  parameter integer TNW = 73,  // triple numerator sums
  parameter integer TDW = 56,  // triple denominator sum
  parameter integer PNW = 89,  // pair numerator sums
  parameter integer PDW = 53   // pair denominator sums
) (
  input  wire                  clk_i,
  input  wire                  rst_ni,
  input  wire                  en_i,     // a sample is consumed this cycle
  input  wire                  clear_i,  // the window closed before it
  input  wire                  empty_i,  // the anchors are emptied before it
  input  wire                  use_i,    // it feeds the estimator
  input  wire                  move_i,   // the anchors move by (dx_i, dy_i) before it
  input  wire signed [PW-1:0]  dx_i,
  input  wire signed [PW-1:0]  dy_i,
  input  wire        [1:0]     s_i,
  input  wire signed [PW-1:0]  px_i,
  input  wire signed [PW-1:0]  py_i,
  output reg  signed [TNW-1:0] tri_num1_o,
  output reg  signed [TNW-1:0] tri_num2_o,
  output reg         [TDW-1:0] tri_den_o,
  output reg  signed [PNW-1:0] pair_num7_o,
  output reg         [PDW-1:0] pair_den7_o,
  output reg  signed [PNW-1:0] pair_num8_o,
  output reg         [PDW-1:0] pair_den8_o
);
  // Anchor registers (index sector*K + slot) and their control (anchor_ctl).
  localparam integer K = 1 << SLOTS;
  localparam integer IW = 2 + SLOTS;  // index bits: {sector, slot}
  reg signed [PW-1:0] ax_q [0:4*K-1];
  reg signed [PW-1:0] ay_q [0:4*K-1];
  wire [IW-1:0] i0, i1, i2;
  wire b_vld, c_vld, store;
  wire signed [PW-1:0] mx, my, mq_x, mq_y;  // mq_*: the registered move, unused here
  anchor_ctl #(.PW(PW), .DECIM(DECIM), .SLOTS(SLOTS)) u_ctl (
    .clk_i, .rst_ni, .en_i, .empty_i, .use_i, .move_i, .dx_i, .dy_i, .s_i,
    .i0_o(i0), .i1_o(i1), .i2_o(i2), .b_vld_o(b_vld), .c_vld_o(c_vld), .store_o(store),
    .mx_o(mx), .my_o(my), .mq_x_o(mq_x), .mq_y_o(mq_y)
  );
  wire signed [PW-1:0] bx = ax_q[i1] + mx, by = ay_q[i1] + my;
  wire signed [PW-1:0] cx = ax_q[i2] + mx, cy = ay_q[i2] + my;

  // Triple terms, exact (model: triple_terms).
  localparam integer SQW = 2 * PW + 2;
  localparam integer DW = PW + 1;
  localparam integer NW = SQW + DW + 1;
  function automatic signed [SQW-1:0] sq(input signed [PW-1:0] x, input signed [PW-1:0] y);
    sq = $signed({{(SQW - PW){x[PW-1]}}, x}) * $signed({{(SQW - PW){x[PW-1]}}, x})
       + $signed({{(SQW - PW){y[PW-1]}}, y}) * $signed({{(SQW - PW){y[PW-1]}}, y});
  endfunction
  function automatic signed [DW-1:0] dif(input signed [PW-1:0] a, input signed [PW-1:0] b);
    dif = $signed({a[PW-1], a}) - $signed({b[PW-1], b});
  endfunction
  wire signed [SQW-1:0] ra = sq(px_i, py_i);
  wire signed [SQW-1:0] ta = sq(bx, by) - ra;
  wire signed [SQW-1:0] tb = sq(cx, cy) - ra;
  wire signed [DW-1:0] tc = dif(cy, py_i);
  wire signed [DW-1:0] td = dif(by, py_i);
  wire signed [DW-1:0] te = dif(bx, px_i);
  wire signed [DW-1:0] tf = dif(cx, px_i);
  wire signed [NW-1:0] ta_w = {{(NW - SQW){ta[SQW-1]}}, ta};
  wire signed [NW-1:0] tb_w = {{(NW - SQW){tb[SQW-1]}}, tb};
  wire signed [NW-1:0] tc_w = {{(NW - DW){tc[DW-1]}}, tc};
  wire signed [NW-1:0] td_w = {{(NW - DW){td[DW-1]}}, td};
  wire signed [NW-1:0] te_w = {{(NW - DW){te[DW-1]}}, te};
  wire signed [NW-1:0] tf_w = {{(NW - DW){tf[DW-1]}}, tf};
  wire signed [NW-1:0] num1 = ta_w * tc_w - tb_w * td_w;
  wire signed [NW-1:0] num2 = tb_w * te_w - ta_w * tf_w;
  localparam integer DENW = 2 * PW + 4;
  wire signed [DENW-1:0] tc_d = {{(DENW - DW){tc[DW-1]}}, tc};
  wire signed [DENW-1:0] td_d = {{(DENW - DW){td[DW-1]}}, td};
  wire signed [DENW-1:0] te_d = {{(DENW - DW){te[DW-1]}}, te};
  wire signed [DENW-1:0] tf_d = {{(DENW - DW){tf[DW-1]}}, tf};
  wire signed [DENW-1:0] den = (tc_d * te_d - td_d * tf_d) <<< 1;

  // Pair terms, exact (model: pair_terms).
  localparam integer PPW = 2 * PW;
  localparam integer PQW = 4 * PW + 1;
  wire signed [PPW-1:0] pp = $signed({{PW{bx[PW-1]}}, bx}) * $signed({{PW{py_i[PW-1]}}, py_i});
  wire signed [PPW-1:0] pq = $signed({{PW{px_i[PW-1]}}, px_i}) * $signed({{PW{by[PW-1]}}, by});
  wire signed [PQW-1:0] pp_w = {{(PQW - PPW){pp[PPW-1]}}, pp};
  wire signed [PQW-1:0] pq_w = {{(PQW - PPW){pq[PPW-1]}}, pq};
  wire signed [PQW-1:0] pnum = pp_w * pp_w - pq_w * pq_w;
  wire signed [SQW-1:0] d7 = $signed({{(SQW - PW){py_i[PW-1]}}, py_i}) * $signed({{(SQW - PW){py_i[PW-1]}}, py_i})
                           - $signed({{(SQW - PW){by[PW-1]}}, by}) * $signed({{(SQW - PW){by[PW-1]}}, by});
  wire signed [SQW-1:0] d8 = $signed({{(SQW - PW){bx[PW-1]}}, bx}) * $signed({{(SQW - PW){bx[PW-1]}}, bx})
                           - $signed({{(SQW - PW){px_i[PW-1]}}, px_i}) * $signed({{(SQW - PW){px_i[PW-1]}}, px_i});

  // Sign folding and accumulation (terms fit their sums by construction).
  wire signed [NW-1:0] f1 = den[DENW-1] ? -num1 : num1;
  wire signed [NW-1:0] f2 = den[DENW-1] ? -num2 : num2;
  wire        [DENW-1:0] fd = den[DENW-1] ? -den : den;
  wire signed [PQW-1:0] f7 = d7[SQW-1] ? -pnum : pnum;
  wire signed [PQW-1:0] f8 = d8[SQW-1] ? -pnum : pnum;
  wire        [SQW-1:0] a7 = d7[SQW-1] ? -d7 : d7;
  wire        [SQW-1:0] a8 = d8[SQW-1] ? -d8 : d8;

  wire do_tri = en_i && use_i && b_vld && c_vld;
  wire do_pair = en_i && use_i && b_vld;
  wire signed [TNW-1:0] n1_base = clear_i ? {TNW{1'b0}} : tri_num1_o;
  wire signed [TNW-1:0] n2_base = clear_i ? {TNW{1'b0}} : tri_num2_o;
  wire        [TDW-1:0] d_base = clear_i ? {TDW{1'b0}} : tri_den_o;
  wire signed [PNW-1:0] p7_base = clear_i ? {PNW{1'b0}} : pair_num7_o;
  wire signed [PNW-1:0] p8_base = clear_i ? {PNW{1'b0}} : pair_num8_o;
  wire        [PDW-1:0] q7_base = clear_i ? {PDW{1'b0}} : pair_den7_o;
  wire        [PDW-1:0] q8_base = clear_i ? {PDW{1'b0}} : pair_den8_o;

  integer k;
  always @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      tri_num1_o <= {TNW{1'b0}};
      tri_num2_o <= {TNW{1'b0}};
      tri_den_o <= {TDW{1'b0}};
      pair_num7_o <= {PNW{1'b0}};
      pair_den7_o <= {PDW{1'b0}};
      pair_num8_o <= {PNW{1'b0}};
      pair_den8_o <= {PDW{1'b0}};
      for (k = 0; k < 4 * K; k = k + 1) begin
        ax_q[k] <= {PW{1'b0}};
        ay_q[k] <= {PW{1'b0}};
      end
    end else if (en_i) begin
      tri_num1_o <= do_tri ? n1_base + {{(TNW - NW){f1[NW-1]}}, f1} : n1_base;
      tri_num2_o <= do_tri ? n2_base + {{(TNW - NW){f2[NW-1]}}, f2} : n2_base;
      tri_den_o <= do_tri ? d_base + {{(TDW - DENW){1'b0}}, fd} : d_base;
      pair_num7_o <= do_pair ? p7_base + {{(PNW - PQW){f7[PQW-1]}}, f7} : p7_base;
      pair_den7_o <= do_pair ? q7_base + {{(PDW - SQW){1'b0}}, a7} : q7_base;
      pair_num8_o <= do_pair ? p8_base + {{(PNW - PQW){f8[PQW-1]}}, f8} : p8_base;
      pair_den8_o <= do_pair ? q8_base + {{(PDW - SQW){1'b0}}, a8} : q8_base;
      if (store) begin
        ax_q[i0] <= px_i - mx;
        ay_q[i0] <= py_i - my;
      end
    end
  end
endmodule
`default_nettype wire
