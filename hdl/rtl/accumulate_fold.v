// accumulate_fold: accumulate (the sector anchors, the exact triple and pair
// terms, the seven window sums) folded onto the shared multiplier, for the
// folded schedule (model: fxp::accumulate::accumulate; the parallel twin is
// accumulate.v, whose header gives the rules).
//
// The edge of en_i (the sample's step) does what accumulate does at it:
// clear_i/empty_i/move_i, the LFSR, the store of p and the validity of the
// anchors b = reg[s+1][j], c = reg[s+2][j]. The anchors are a memory with one
// synchronous read port (block RAM) read at the next two edges; the terms
// follow in twenty passes of the MulW x MulW multiplier (operands mul_a_o,
// mul_b_o in clock t; their product p_i in clock t+1), and each of the seven
// sums takes its term at the first pass it is ready, the last at edge 24
// after the step (FoldSums - FoldStep). With e1 = bx-px,
// s1 = bx+px, e2 = by-py, s2 = by+py, f = cx-px, u = cx+px, g = cy-py,
// v = cy+py (exact algebra, the same integers as the model):
//   ta = e1*s1 + e2*s2, tb = f*u + g*v, den = 2(g*e1 - e2*f),
//   num1 = ta*g - tb*e2, num2 = tb*e1 - ta*f,
//   pnum = (pp - pq)(pp + pq) with pp = bx*py, pq = px*by,
//   d7 = -e2*s2, d8 = e1*s1.
// Operands wider than MulW - 1 bits (ta, tb, pp -+ pq) are split into a
// signed high part and an unsigned low part of LowW = MulW - 1 bits.
//
// The sums are words of a memory (block RAM, one read and one write port,
// SumW bits each, sign-extended), each read one pass before its term is
// added on one shared adder and written back:
//   word 6 pair_den8 += |d8| at pass 5, 5 pair_den7 += |q7| at 6,
//   2 tri_den += 2|den/2| at 13, 3 pair_num7 += pnum (sign of d7) at 17,
//   4 pair_num8 at 18 (sign of d8), 0 tri_num1 += num1 at 21 and
//   1 tri_num2 += num2 at 24 (both with den's sign).
// The memory holds two banks of eight words, the open window's and the
// closed one's; a clear (at the step, before the sample's own writes)
// swaps them and marks the new open bank's seven words fresh: a fresh word
// is read from word 7, never written, so 0 (the memory's initial value).
// The closed window's words stay in their bank until the next clear, and
// the copy port reads them for the solver's loader: cp_new_o is high in
// the clock after a clear's step; in any clock with cp_free_o (no pass
// reads the memory) cp_rd_i reads word cp_w_i of the closed bank, which
// cp_data_o holds in the next clock. A word the closed window never wrote
// reads 0.
`default_nettype none
module accumulate_fold #(
  parameter integer PointW = 19,
  parameter integer AnchorDecim = 3,
  parameter integer AnchorSlots = 2,   // log2 of the slots a sector
  parameter integer AccTriNumW = 73,    // triple numerator sums
  parameter integer AccPairNumW = 89,    // pair numerator sums
  parameter integer MulW = 25    // the shared multiplier's operands (>= PointW + 2)
) (
  input  wire                    clk_i,
  input  wire                    rst_ni,
  input  wire                    en_i,     // the sample's step
  input  wire                    clear_i,  // the window closed before it
  input  wire                    empty_i,  // the anchors are emptied before it
  input  wire                    use_i,    // it feeds the estimator
  input  wire                    move_i,   // the anchors move by (dx_i, dy_i) before it
  input  wire signed [PointW-1:0]    dx_i,
  input  wire signed [PointW-1:0]    dy_i,
  input  wire        [1:0]       s_i,
  input  wire signed [PointW-1:0]    px_i,
  input  wire signed [PointW-1:0]    py_i,
  output reg  signed [MulW-1:0]  mul_a_o,
  output reg  signed [MulW-1:0]  mul_b_o,
  input  wire signed [2*MulW-1:0] p_i,
  // The closed window's sums (above).
  output reg                     cp_new_o,
  output wire                    cp_free_o,
  input  wire                    cp_rd_i,
  input  wire        [2:0]       cp_w_i,
  output wire [((AccPairNumW > AccTriNumW) ? AccPairNumW : AccTriNumW)-1:0] cp_data_o
);
  localparam integer Slots = 1 << AnchorSlots;
  localparam integer Anchors = 4 * Slots;
  localparam integer IdxW = 2 + AnchorSlots;  // index bits: {sector, slot}
  localparam integer DiffW = PointW + 1;     // differences and sums of coordinates
  localparam integer SqW = 2 * PointW + 2;  // ta, tb, d7, d8
  localparam integer PairProdW = 2 * PointW + 1;  // pp -+ pq
  localparam integer TriNumW = SqW + DiffW + 1;  // num1, num2
  localparam integer TriDenW = 2 * PointW + 4;
  localparam integer PairNumW = 4 * PointW + 1;  // pnum
  localparam integer PassW = PairNumW;          // the pass accumulator
  localparam integer LowW = MulW - 1;      // low part of a split operand
  localparam [4:0] LastPass = 5'd24;

  // Anchors: a memory of {x, y} (no reset: only valid slots are read) and
  // their control (anchor_ctl: LFSR, indices, valid bits, store, move).
  reg [2*PointW-1:0] mem [0:Anchors-1];
  reg [2*PointW-1:0] rd_q;
  wire [IdxW-1:0] i0, i1, i2;
  wire b_vld, c_vld, store;
  wire signed [PointW-1:0] mx, my, mx_q, my_q;
  anchor_ctl #(.PointW(PointW), .AnchorDecim(AnchorDecim), .AnchorSlots(AnchorSlots)) u_ctl (
    .clk_i, .rst_ni, .en_i, .empty_i, .use_i, .move_i, .dx_i, .dy_i, .s_i,
    .i0_o(i0), .i1_o(i1), .i2_o(i2), .b_vld_o(b_vld), .c_vld_o(c_vld), .store_o(store),
    .mx_o(mx), .my_o(my), .mq_x_o(mx_q), .mq_y_o(my_q)
  );
  wire signed [PointW-1:0] sx = px_i - mx, sy = py_i - my;

  // The pass counter: 1 in the clock after the step, up to LastPass.
  reg [4:0] t_q;
  reg [IdxW-1:0] i1_q, i2_q;
  reg do_tri_q, do_pair_q;
  wire [IdxW-1:0] raddr = (t_q == 5'd2) ? i2_q : i1_q;  // b in clock 1, c in clock 2
  always @(posedge clk_i) begin
    if (en_i && store) mem[i0] <= {sx, sy};
    rd_q <= mem[raddr];
  end
  wire signed [PointW-1:0] rdx = rd_q[2*PointW-1:PointW], rdy = rd_q[PointW-1:0];

  // The sample's points and the pass results.
  reg signed [PointW-1:0] px_q, py_q, bx_q, by_q, cx_q, cy_q;
  reg signed [SqW-1:0] d8_q, q7_q, tb_q;
  reg signed [2*PointW-1:0] pp_q, pq_q;
  reg signed [TriDenW-1:0] den_q;  // den / 2
  reg signed [PairNumW-1:0] pn_q;
  reg signed [TriNumW-1:0] n1_q;
  reg signed [PassW-1:0] acc_q;
  function automatic signed [DiffW-1:0] dif(input signed [PointW-1:0] a, input signed [PointW-1:0] b);
    dif = $signed({a[PointW-1], a}) - $signed({b[PointW-1], b});
  endfunction
  wire signed [SqW-1:0] ta = d8_q + q7_q;
  wire signed [PairProdW-1:0] pd = $signed({pp_q[2*PointW-1], pp_q}) - $signed({pq_q[2*PointW-1], pq_q});
  wire signed [PairProdW-1:0] ps = $signed({pp_q[2*PointW-1], pp_q}) + $signed({pq_q[2*PointW-1], pq_q});
  // Operands: sign-extended to MulW, or split at LowW.
  function automatic signed [MulW-1:0] ext(input signed [DiffW-1:0] x);
    ext = {{(MulW - DiffW){x[DiffW-1]}}, x};
  endfunction
  // x = hi * 2^LowW + lo, lo unsigned: both taken from x sign-extended to
  // SplitW bits, so that the selects stay in range whether x is wider than
  // LowW (the default) or narrower (a wide multiplier at narrow points).
  localparam integer SplitW = ((SqW > LowW) ? SqW : LowW) + MulW;
  function automatic [SplitW-1:0] sext(input signed [SqW-1:0] x);
    sext = {{(SplitW - SqW){x[SqW-1]}}, x};
  endfunction
  function automatic signed [MulW-1:0] hi(input signed [SqW-1:0] x);
    reg [SplitW-1:0] h;
    begin
      h = sext(x);
      hi = h[LowW+MulW-1:LowW];
    end
  endfunction
  function automatic signed [MulW-1:0] lo(input signed [SqW-1:0] x);
    reg [SplitW-1:0] h;
    begin
      h = sext(x);
      lo = {1'b0, h[LowW-1:0]};
    end
  endfunction
  wire signed [SqW-1:0] pd_w = {{(SqW - PairProdW){pd[PairProdW-1]}}, pd}, ps_w = {{(SqW - PairProdW){ps[PairProdW-1]}}, ps};
  // The operands: the differences and sums of points (e1, s1, ..., v) on
  // one pre-adder per operand, whose inputs are selected from the points
  // (pre_a = P - Q, pre_b = P +- Q, Q a point or 0), rather than eight
  // adders and a wide selection among their results: a-side passes 3..10
  // e1 e2 bx px f g g e2, b-side passes 3..10 s1 s2 py by u v e1 f and
  // 15..22 g g e2 e2 e1 e1 f f. The split operands come after it. Outside
  // the passes the operands are not read (the top's multiplier takes the
  // front's then, or nothing), so they are left to the cheapest choice.
  reg [2:0] ap, bp;     // P: 0 bx, 1 by, 2 cx, 3 cy, 4 px (a) / py (b)
  reg [1:0] aq, bq;     // Q: 0 px, 1 py, 2 zero
  reg       bsub;       // b: P - Q
  reg [2:0] asel;       // a: 0 pre, 1 hi(pd), 2 lo(pd), 3 hi(ta), 4 lo(ta), 5 hi(tb), 6 lo(tb)
  reg [1:0] bsel;       // b: 0 pre, 1 hi(ps), 2 lo(ps)
  always @(*) begin
    {ap, aq, bp, bq, bsub, asel, bsel} = {3'd0, 2'd0, 3'd0, 2'd0, 1'b0, 3'd0, 2'd0};
    case (t_q)
      5'd3:  begin ap = 3'd0; aq = 2'd0; bp = 3'd0; bq = 2'd0; end           // e1, s1
      5'd4:  begin ap = 3'd1; aq = 2'd1; bp = 3'd1; bq = 2'd1; end           // e2, s2
      5'd5:  begin ap = 3'd0; aq = 2'd2; bp = 3'd4; bq = 2'd2; end           // bx, py
      5'd6:  begin ap = 3'd4; aq = 2'd2; bp = 3'd1; bq = 2'd2; end           // px, by
      5'd7:  begin ap = 3'd2; aq = 2'd0; bp = 3'd2; bq = 2'd0; end           // f, u
      5'd8:  begin ap = 3'd3; aq = 2'd1; bp = 3'd3; bq = 2'd1; end           // g, v
      5'd9:  begin ap = 3'd3; aq = 2'd1; bp = 3'd0; bq = 2'd0; bsub = 1'b1; end  // g, e1
      5'd10: begin ap = 3'd1; aq = 2'd1; bp = 3'd2; bq = 2'd0; bsub = 1'b1; end  // e2, f
      5'd11: begin asel = 3'd1; bsel = 2'd1; end
      5'd12: begin asel = 3'd1; bsel = 2'd2; end
      5'd13: begin asel = 3'd2; bsel = 2'd1; end
      5'd14: begin asel = 3'd2; bsel = 2'd2; end
      5'd15, 5'd16: begin asel = (t_q == 5'd15) ? 3'd3 : 3'd4; bp = 3'd3; bq = 2'd1; bsub = 1'b1; end  // ta, g
      5'd17, 5'd18: begin asel = (t_q == 5'd17) ? 3'd5 : 3'd6; bp = 3'd1; bq = 2'd1; bsub = 1'b1; end  // tb, e2
      5'd19, 5'd20: begin asel = (t_q == 5'd19) ? 3'd5 : 3'd6; bp = 3'd0; bq = 2'd0; bsub = 1'b1; end  // tb, e1
      5'd21, 5'd22: begin asel = (t_q == 5'd21) ? 3'd3 : 3'd4; bp = 3'd2; bq = 2'd0; bsub = 1'b1; end  // ta, f
      default: ;
    endcase
  end
  // The pre-adders' inputs (in an always block, not a function of the
  // point registers: a continuous assignment is sensitive to a function's
  // arguments only, so Icarus would not re-evaluate it when a point changes).
  reg signed [PointW-1:0] pa, qa, pb, qb;
  always @(*) begin
    case (ap)
      3'd0: pa = bx_q;
      3'd1: pa = by_q;
      3'd2: pa = cx_q;
      3'd3: pa = cy_q;
      default: pa = px_q;
    endcase
    case (bp)
      3'd0: pb = bx_q;
      3'd1: pb = by_q;
      3'd2: pb = cx_q;
      3'd3: pb = cy_q;
      default: pb = py_q;
    endcase
    qa = (aq == 2'd0) ? px_q : (aq == 2'd1) ? py_q : {PointW{1'b0}};
    qb = (bq == 2'd0) ? px_q : (bq == 2'd1) ? py_q : {PointW{1'b0}};
  end
  wire signed [DiffW-1:0] pre_a = dif(pa, qa);
  // pre_b = P + Q or P - Q on one adder: bit 0 of {P, 1} + {Q ^ sub, sub}
  // carries sub in (P + ~Q + 1).
  wire [DiffW:0] pre_b_cin = {pb[PointW-1], pb, 1'b1} + {{qb[PointW-1], qb} ^ {DiffW{bsub}}, bsub};
  wire signed [DiffW-1:0] pre_b = pre_b_cin[DiffW:1];
  always @(*) begin
    case (asel)
      3'd1: mul_a_o = hi(pd_w);
      3'd2: mul_a_o = lo(pd_w);
      3'd3: mul_a_o = hi(ta);
      3'd4: mul_a_o = lo(ta);
      3'd5: mul_a_o = hi(tb_q);
      3'd6: mul_a_o = lo(tb_q);
      default: mul_a_o = ext(pre_a);
    endcase
    case (bsel)
      2'd1: mul_b_o = hi(ps_w);
      2'd2: mul_b_o = lo(ps_w);
      default: mul_b_o = ext(pre_b);
    endcase
  end

  // The pass accumulator: load, add or subtract p_i shifted by 0, LowW or
  // 2 * LowW, on one adder: acc_d = acc_q + (x ^ neg) + neg, the carry-in
  // neg entering below the LSB (cin_add). A load (passes 8, 10, 12, 16, 20)
  // adds to 0: acc_q is cleared at the edge before it by the flip-flops'
  // own synchronous reset (acc_clr), not by gating its adder input (an
  // operand gated before an iCE40 carry chain costs a LUT a bit), and the
  // value it held then is latched from acc_d at that edge.
  wire [2*MulW+PassW-1:0] p_ext = {{PassW{p_i[2*MulW-1]}}, p_i};
  wire signed [PassW-1:0] pw = p_ext[PassW-1:0];
  wire signed [PassW-1:0] p1 = pw <<< LowW, p2 = pw <<< (2 * LowW);
  reg  [1:0] px_sel;  // 0 none, 1 pw, 2 p1, 3 p2
  reg        pneg;  // subtract
  always @(*) begin
    px_sel = 2'd0; pneg = 1'b0;
    case (t_q)
      5'd8, 5'd10:  px_sel = 2'd1;
      5'd12:        px_sel = 2'd3;
      5'd16, 5'd20: px_sel = 2'd2;
      5'd9, 5'd15, 5'd17, 5'd21: px_sel = 2'd1;
      5'd13, 5'd14: px_sel = 2'd2;
      5'd11, 5'd19, 5'd23: begin px_sel = 2'd1; pneg = 1'b1; end
      5'd18, 5'd22: begin px_sel = 2'd2; pneg = 1'b1; end
      default: ;
    endcase
  end
  wire [PassW-1:0] px_w = (px_sel == 2'd1) ? pw : (px_sel == 2'd2) ? p1 : (px_sel == 2'd3) ? p2 : {PassW{1'b0}};
  // s + (neg ? -x : x) mod 2^W on one W-bit adder with carry-in neg: the LSB
  // of {s, 1} + {x ^ neg, neg} carries neg into bit 1.
  function automatic [PassW:0] cin_add(input [PassW-1:0] s, input [PassW-1:0] x, input neg);
    cin_add = {s, 1'b1} + {x ^ {PassW{neg}}, neg};
  endfunction
  wire [PassW:0] acc_cin = cin_add(acc_q, px_w, pneg);
  wire signed [PassW-1:0] acc_d = acc_cin[PassW:1];
  wire acc_clr = (t_q == 5'd7) || (t_q == 5'd9) || (t_q == 5'd11) || (t_q == 5'd15) || (t_q == 5'd19);
  // No reset: every pass adds to an acc_q cleared at pass 7 or later.
  always @(posedge clk_i) acc_q <= acc_clr ? {PassW{1'b0}} : acc_d;

  // Sign folding and accumulation (terms fit their sums by construction):
  // the word read one pass before (0 if fresh) plus the term or minus it,
  // on one adder with a carry-in (sum_add), never a negation and an adder.
  localparam integer SumW = (AccPairNumW > AccTriNumW) ? AccPairNumW : AccTriNumW;  // >= the den sums
  function automatic [SumW:0] sum_add(input [SumW-1:0] s, input [SumW-1:0] x, input neg);
    sum_add = {s, 1'b1} + {x ^ {SumW{neg}}, neg};
  endfunction
  localparam integer TermW = (PairNumW > TriNumW) ? PairNumW : TriNumW;  // every term (TriNumW > TriDenW > SqW), signed
  function automatic [SumW-1:0] sx_sum(input signed [TermW-1:0] x);  // x sign-extended
    sx_sum = {{(SumW - TermW){x[TermW-1]}}, x};
  endfunction
  wire signed [TermW-1:0] t_n1 = {{(TermW - TriNumW){n1_q[TriNumW-1]}}, n1_q};
  wire signed [TermW-1:0] t_n2 = {{(TermW - TriNumW){acc_q[TriNumW-1]}}, acc_q[TriNumW-1:0]};
  wire signed [TermW-1:0] t_den = {{(TermW - TriDenW){den_q[TriDenW-1]}}, den_q};
  wire signed [TermW-1:0] t_pn = {{(TermW - PairNumW){pn_q[PairNumW-1]}}, pn_q};
  wire signed [TermW-1:0] t_q7 = {{(TermW - SqW){q7_q[SqW-1]}}, q7_q};
  wire signed [TermW-1:0] t_d8 = {{(TermW - SqW){d8_q[SqW-1]}}, d8_q};
  wire den_neg = den_q[TriDenW-1];
  wire d7_neg = !q7_q[SqW-1] && (q7_q != {SqW{1'b0}});  // d7 = -q7 < 0
  localparam [2:0] W_N1 = 3'd0, W_N2 = 3'd1, W_D = 3'd2, W_N7 = 3'd3, W_N8 = 3'd4, W_D7 = 3'd5, W_D8 = 3'd6,
                   W_ZERO = 3'd7;
  // The word a pass reads (for its add at the next pass) and the add at this
  // pass: word, term, sign, and whether the sample adds it (pair or triple).
  reg        add_now, add_pair_w;
  reg  [2:0] rd_w, add_w;
  reg  [SumW-1:0] term;
  reg        tneg;
  always @(*) begin
    rd_w = W_ZERO;  // nothing to read: word 7
    case (t_q)
      5'd4:  rd_w = W_D8;
      5'd5:  rd_w = W_D7;
      5'd12: rd_w = W_D;
      5'd16: rd_w = W_N7;
      5'd17: rd_w = W_N8;
      5'd20: rd_w = W_N1;
      5'd23: rd_w = W_N2;
      default: ;
    endcase
    add_now = 1'b1; add_w = W_D8; add_pair_w = 1'b1; term = sx_sum(t_d8); tneg = d8_q[SqW-1];
    case (t_q)
      5'd5:  ;
      5'd6:  begin add_w = W_D7; term = sx_sum(t_q7); tneg = q7_q[SqW-1]; end
      5'd13: begin add_w = W_D; add_pair_w = 1'b0; term = sx_sum(t_den) << 1; tneg = den_neg; end
      5'd17: begin add_w = W_N7; term = sx_sum(t_pn); tneg = d7_neg; end
      5'd18: begin add_w = W_N8; term = sx_sum(t_pn); tneg = d8_q[SqW-1]; end
      5'd21: begin add_w = W_N1; add_pair_w = 1'b0; term = sx_sum(t_n1); tneg = den_neg; end
      5'd24: begin add_w = W_N2; add_pair_w = 1'b0; term = sx_sum(t_n2); tneg = den_neg; end
      default: add_now = 1'b0;
    endcase
  end
  wire add_en = add_now && (add_pair_w ? do_pair_q : do_tri_q);

  // The sum memory (no reset; word 7 of each bank is never written and
  // starts at 0, as every word does): bank_q the open window's, fresh_q its
  // words not yet written, old_q the closed window's (read by the copy port).
  reg [SumW-1:0] smem [0:15];
  integer wi;
  initial for (wi = 0; wi < 16; wi = wi + 1) smem[wi] = {SumW{1'b0}};
  reg  [SumW-1:0] srd_q;
  reg  [6:0] fresh_q, old_q;
  reg        bank_q;
  wire [7:0] fresh8 = {1'b1, fresh_q}, old8 = {1'b1, old_q};  // word 7 reads as fresh
  assign cp_free_o = (rd_w == W_ZERO);
  wire [3:0] sra = cp_rd_i ? {!bank_q, old8[cp_w_i] ? W_ZERO : cp_w_i} : {bank_q, fresh8[rd_w] ? W_ZERO : rd_w};
  wire [SumW:0] sum_cin = sum_add(srd_q, term, tneg);
  always @(posedge clk_i) begin
    if (add_en) smem[{bank_q, add_w}] <= sum_cin[SumW:1];
    srd_q <= smem[sra];
  end
  assign cp_data_o = srd_q;
  wire last = (t_q == LastPass);

  always @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      fresh_q <= 7'h7f;
      old_q <= 7'h7f;
      bank_q <= 1'b0;
      cp_new_o <= 1'b0;
      t_q <= 5'd0;
      i1_q <= {IdxW{1'b0}};
      i2_q <= {IdxW{1'b0}};
      do_tri_q <= 1'b0;
      do_pair_q <= 1'b0;
      px_q <= {PointW{1'b0}}; py_q <= {PointW{1'b0}};
      bx_q <= {PointW{1'b0}}; by_q <= {PointW{1'b0}};
      cx_q <= {PointW{1'b0}}; cy_q <= {PointW{1'b0}};
      d8_q <= {SqW{1'b0}}; q7_q <= {SqW{1'b0}}; tb_q <= {SqW{1'b0}};
      pp_q <= {(2 * PointW){1'b0}}; pq_q <= {(2 * PointW){1'b0}};
      den_q <= {TriDenW{1'b0}}; pn_q <= {PairNumW{1'b0}}; n1_q <= {TriNumW{1'b0}};
    end else begin
      t_q <= (en_i && use_i) ? 5'd1 : ((t_q == 5'd0 || last) ? 5'd0 : t_q + 5'd1);
      // A write clears its word's fresh bit; a clear (at the step, before
      // the sample's own writes) makes every word fresh and starts the copy.
      if (add_en) fresh_q <= fresh_q & ~(7'd1 << add_w);
      cp_new_o <= en_i && clear_i;
      if (en_i) begin
        if (clear_i) begin
          old_q <= fresh_q;
          fresh_q <= 7'h7f;
          bank_q <= !bank_q;
        end
        i1_q <= i1;
        i2_q <= i2;
        do_pair_q <= use_i && b_vld;
        do_tri_q <= use_i && b_vld && c_vld;
        px_q <= px_i;
        py_q <= py_i;
      end
      if (t_q == 5'd2) begin bx_q <= rdx + mx_q; by_q <= rdy + my_q; end
      if (t_q == 5'd3) begin cx_q <= rdx + mx_q; cy_q <= rdy + my_q; end
      if (t_q == 5'd4) d8_q <= p_i[SqW-1:0];
      if (t_q == 5'd5) q7_q <= p_i[SqW-1:0];
      if (t_q == 5'd6) pp_q <= p_i[2*PointW-1:0];
      if (t_q == 5'd7) pq_q <= p_i[2*PointW-1:0];
      // The sums of passes 8-9, 10-11, 12-15, 16-19, at the clear after them.
      if (t_q == 5'd9) tb_q <= acc_d[SqW-1:0];
      if (t_q == 5'd11) den_q <= acc_d[TriDenW-1:0];
      if (t_q == 5'd15) pn_q <= acc_d[PairNumW-1:0];
      if (t_q == 5'd19) n1_q <= acc_d[TriNumW-1:0];
    end
  end
endmodule
`default_nettype wire
