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
// mul_b_o in clock t; their product p_i in clock t+1), and the sums take them
// at edge 24 after the step (FoldSums - FoldStep). With e1 = bx-px,
// s1 = bx+px, e2 = by-py, s2 = by+py, f = cx-px, u = cx+px, g = cy-py,
// v = cy+py (exact algebra, the same integers as the model):
//   ta = e1*s1 + e2*s2, tb = f*u + g*v, den = 2(g*e1 - e2*f),
//   num1 = ta*g - tb*e2, num2 = tb*e1 - ta*f,
//   pnum = (pp - pq)(pp + pq) with pp = bx*py, pq = px*by,
//   d7 = -e2*s2, d8 = e1*s1.
// Operands wider than MulW - 1 bits (ta, tb, pp -+ pq) are split into a
// signed high part and an unsigned low part of L = MulW - 1 bits.
`default_nettype none
module accumulate_fold #(
  parameter integer PW = 19,
  parameter integer DECIM = 3,
  parameter integer SLOTS = 2,   // log2 of the slots a sector
  parameter integer TNW = 73,    // triple numerator sums
  parameter integer TDW = 56,    // triple denominator sum
  parameter integer PNW = 89,    // pair numerator sums
  parameter integer PDW = 53,    // pair denominator sums
  parameter integer MulW = 25    // the shared multiplier's operands (>= PW + 2)
) (
  input  wire                    clk_i,
  input  wire                    rst_ni,
  input  wire                    en_i,     // the sample's step
  input  wire                    clear_i,  // the window closed before it
  input  wire                    empty_i,  // the anchors are emptied before it
  input  wire                    use_i,    // it feeds the estimator
  input  wire                    move_i,   // the anchors move by (dx_i, dy_i) before it
  input  wire signed [PW-1:0]    dx_i,
  input  wire signed [PW-1:0]    dy_i,
  input  wire        [1:0]       s_i,
  input  wire signed [PW-1:0]    px_i,
  input  wire signed [PW-1:0]    py_i,
  output reg  signed [MulW-1:0]  mul_a_o,
  output reg  signed [MulW-1:0]  mul_b_o,
  input  wire signed [2*MulW-1:0] p_i,
  output reg  signed [TNW-1:0]   tri_num1_o,
  output reg  signed [TNW-1:0]   tri_num2_o,
  output reg         [TDW-1:0]   tri_den_o,
  output reg  signed [PNW-1:0]   pair_num7_o,
  output reg         [PDW-1:0]   pair_den7_o,
  output reg  signed [PNW-1:0]   pair_num8_o,
  output reg         [PDW-1:0]   pair_den8_o
);
  localparam integer K = 1 << SLOTS;
  localparam integer N = 4 * K;
  localparam integer IW = 2 + SLOTS;  // index bits: {sector, slot}
  localparam integer DW = PW + 1;     // differences and sums of coordinates
  localparam integer SQW = 2 * PW + 2;  // ta, tb, d7, d8
  localparam integer PPW = 2 * PW + 1;  // pp -+ pq
  localparam integer NW = SQW + DW + 1;  // num1, num2
  localparam integer DENW = 2 * PW + 4;
  localparam integer PQW = 4 * PW + 1;  // pnum
  localparam integer AW = PQW;          // the pass accumulator
  localparam integer L = MulW - 1;      // low part of a split operand
  localparam [4:0] LastPass = 5'd24;

  // Anchors: a memory of {x, y} (no reset: only valid slots are read) and
  // their control (anchor_ctl: LFSR, indices, valid bits, store, move).
  reg [2*PW-1:0] mem [0:N-1];
  reg [2*PW-1:0] rd_q;
  wire [IW-1:0] i0, i1, i2;
  wire b_vld, c_vld, store;
  wire signed [PW-1:0] mx, my, mx_q, my_q;
  anchor_ctl #(.PW(PW), .DECIM(DECIM), .SLOTS(SLOTS)) u_ctl (
    .clk_i, .rst_ni, .en_i, .empty_i, .use_i, .move_i, .dx_i, .dy_i, .s_i,
    .i0_o(i0), .i1_o(i1), .i2_o(i2), .b_vld_o(b_vld), .c_vld_o(c_vld), .store_o(store),
    .mx_o(mx), .my_o(my), .mq_x_o(mx_q), .mq_y_o(my_q)
  );
  wire signed [PW-1:0] sx = px_i - mx, sy = py_i - my;

  // The pass counter: 1 in the clock after the step, up to LastPass.
  reg [4:0] t_q;
  reg [IW-1:0] i1_q, i2_q;
  reg do_tri_q, do_pair_q;
  wire [IW-1:0] raddr = (t_q == 5'd2) ? i2_q : i1_q;  // b in clock 1, c in clock 2
  always @(posedge clk_i) begin
    if (en_i && store) mem[i0] <= {sx, sy};
    rd_q <= mem[raddr];
  end
  wire signed [PW-1:0] rdx = rd_q[2*PW-1:PW], rdy = rd_q[PW-1:0];

  // The sample's points and the pass results.
  reg signed [PW-1:0] px_q, py_q, bx_q, by_q, cx_q, cy_q;
  reg signed [SQW-1:0] d8_q, q7_q, tb_q;
  reg signed [2*PW-1:0] pp_q, pq_q;
  reg signed [DENW-1:0] den_q;  // den / 2
  reg signed [PQW-1:0] pn_q;
  reg signed [NW-1:0] n1_q;
  reg signed [AW-1:0] acc_q;
  function automatic signed [DW-1:0] dif(input signed [PW-1:0] a, input signed [PW-1:0] b);
    dif = $signed({a[PW-1], a}) - $signed({b[PW-1], b});
  endfunction
  function automatic signed [DW-1:0] add(input signed [PW-1:0] a, input signed [PW-1:0] b);
    add = $signed({a[PW-1], a}) + $signed({b[PW-1], b});
  endfunction
  wire signed [DW-1:0] e1 = dif(bx_q, px_q), s1 = add(bx_q, px_q), e2 = dif(by_q, py_q), s2 = add(by_q, py_q);
  wire signed [DW-1:0] f = dif(cx_q, px_q), u = add(cx_q, px_q), g = dif(cy_q, py_q), v = add(cy_q, py_q);
  wire signed [SQW-1:0] ta = d8_q + q7_q;
  wire signed [PPW-1:0] pd = $signed({pp_q[2*PW-1], pp_q}) - $signed({pq_q[2*PW-1], pq_q});
  wire signed [PPW-1:0] ps = $signed({pp_q[2*PW-1], pp_q}) + $signed({pq_q[2*PW-1], pq_q});
  // Operands: sign-extended to MulW, or split at L.
  function automatic signed [MulW-1:0] ext(input signed [DW-1:0] x);
    ext = {{(MulW - DW){x[DW-1]}}, x};
  endfunction
  function automatic signed [MulW-1:0] hi(input signed [SQW-1:0] x);
    reg [SQW+MulW-1:0] h;
    begin
      h = {{MulW{x[SQW-1]}}, x};
      hi = h[L+MulW-1:L];
    end
  endfunction
  function automatic signed [MulW-1:0] lo(input signed [SQW-1:0] x);
    lo = {1'b0, x[L-1:0]};
  endfunction
  wire signed [SQW-1:0] pd_w = {{(SQW - PPW){pd[PPW-1]}}, pd}, ps_w = {{(SQW - PPW){ps[PPW-1]}}, ps};
  always @(*) begin
    mul_a_o = {MulW{1'b0}};
    mul_b_o = {MulW{1'b0}};
    case (t_q)
      5'd3:  begin mul_a_o = ext(e1); mul_b_o = ext(s1); end
      5'd4:  begin mul_a_o = ext(e2); mul_b_o = ext(s2); end
      5'd5:  begin mul_a_o = ext({bx_q[PW-1], bx_q}); mul_b_o = ext({py_q[PW-1], py_q}); end
      5'd6:  begin mul_a_o = ext({px_q[PW-1], px_q}); mul_b_o = ext({by_q[PW-1], by_q}); end
      5'd7:  begin mul_a_o = ext(f); mul_b_o = ext(u); end
      5'd8:  begin mul_a_o = ext(g); mul_b_o = ext(v); end
      5'd9:  begin mul_a_o = ext(g); mul_b_o = ext(e1); end
      5'd10: begin mul_a_o = ext(e2); mul_b_o = ext(f); end
      5'd11: begin mul_a_o = hi(pd_w); mul_b_o = hi(ps_w); end
      5'd12: begin mul_a_o = hi(pd_w); mul_b_o = lo(ps_w); end
      5'd13: begin mul_a_o = lo(pd_w); mul_b_o = hi(ps_w); end
      5'd14: begin mul_a_o = lo(pd_w); mul_b_o = lo(ps_w); end
      5'd15: begin mul_a_o = hi(ta); mul_b_o = ext(g); end
      5'd16: begin mul_a_o = lo(ta); mul_b_o = ext(g); end
      5'd17: begin mul_a_o = hi(tb_q); mul_b_o = ext(e2); end
      5'd18: begin mul_a_o = lo(tb_q); mul_b_o = ext(e2); end
      5'd19: begin mul_a_o = hi(tb_q); mul_b_o = ext(e1); end
      5'd20: begin mul_a_o = lo(tb_q); mul_b_o = ext(e1); end
      5'd21: begin mul_a_o = hi(ta); mul_b_o = ext(f); end
      5'd22: begin mul_a_o = lo(ta); mul_b_o = ext(f); end
      default: ;
    endcase
  end

  // The pass accumulator: load, add or subtract p_i shifted by 0, L or 2L.
  wire [2*MulW+AW-1:0] p_ext = {{AW{p_i[2*MulW-1]}}, p_i};
  wire signed [AW-1:0] pw = p_ext[AW-1:0];
  wire signed [AW-1:0] p1 = pw <<< L, p2 = pw <<< (2 * L);
  reg signed [AW-1:0] acc_d;
  always @(*) begin
    case (t_q)
      5'd8, 5'd10:  acc_d = pw;
      5'd12:        acc_d = p2;
      5'd16, 5'd20: acc_d = p1;
      5'd9, 5'd15, 5'd17, 5'd21: acc_d = acc_q + pw;
      5'd13, 5'd14: acc_d = acc_q + p1;
      5'd11, 5'd19, 5'd23: acc_d = acc_q - pw;
      5'd18, 5'd22: acc_d = acc_q - p1;
      default:      acc_d = acc_q;
    endcase
  end

  // Sign folding and accumulation (terms fit their sums by construction).
  wire signed [NW-1:0] num2 = acc_q[NW-1:0];
  wire den_neg = den_q[DENW-1];
  wire signed [NW-1:0] f1 = den_neg ? -n1_q : n1_q;
  wire signed [NW-1:0] f2 = den_neg ? -num2 : num2;
  wire [DENW-1:0] fd = (den_neg ? -den_q : den_q) << 1;
  wire d7_neg = !q7_q[SQW-1] && (q7_q != {SQW{1'b0}});  // d7 = -q7 < 0
  wire signed [PQW-1:0] f7 = d7_neg ? -pn_q : pn_q;
  wire signed [PQW-1:0] f8 = d8_q[SQW-1] ? -pn_q : pn_q;
  wire [SQW-1:0] a7 = q7_q[SQW-1] ? -q7_q : q7_q;
  wire [SQW-1:0] a8 = d8_q[SQW-1] ? -d8_q : d8_q;
  wire last = (t_q == LastPass);
  wire add_tri = last && do_tri_q;
  wire add_pair = last && do_pair_q;

  always @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      tri_num1_o <= {TNW{1'b0}};
      tri_num2_o <= {TNW{1'b0}};
      tri_den_o <= {TDW{1'b0}};
      pair_num7_o <= {PNW{1'b0}};
      pair_den7_o <= {PDW{1'b0}};
      pair_num8_o <= {PNW{1'b0}};
      pair_den8_o <= {PDW{1'b0}};
      t_q <= 5'd0;
      i1_q <= {IW{1'b0}};
      i2_q <= {IW{1'b0}};
      do_tri_q <= 1'b0;
      do_pair_q <= 1'b0;
      px_q <= {PW{1'b0}}; py_q <= {PW{1'b0}};
      bx_q <= {PW{1'b0}}; by_q <= {PW{1'b0}};
      cx_q <= {PW{1'b0}}; cy_q <= {PW{1'b0}};
      d8_q <= {SQW{1'b0}}; q7_q <= {SQW{1'b0}}; tb_q <= {SQW{1'b0}};
      pp_q <= {(2 * PW){1'b0}}; pq_q <= {(2 * PW){1'b0}};
      den_q <= {DENW{1'b0}}; pn_q <= {PQW{1'b0}}; n1_q <= {NW{1'b0}};
      acc_q <= {AW{1'b0}};
    end else begin
      acc_q <= acc_d;
      t_q <= (en_i && use_i) ? 5'd1 : ((t_q == 5'd0 || last) ? 5'd0 : t_q + 5'd1);
      if (en_i) begin
        if (clear_i) begin
          tri_num1_o <= {TNW{1'b0}};
          tri_num2_o <= {TNW{1'b0}};
          tri_den_o <= {TDW{1'b0}};
          pair_num7_o <= {PNW{1'b0}};
          pair_den7_o <= {PDW{1'b0}};
          pair_num8_o <= {PNW{1'b0}};
          pair_den8_o <= {PDW{1'b0}};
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
      if (t_q == 5'd4) d8_q <= p_i[SQW-1:0];
      if (t_q == 5'd5) q7_q <= p_i[SQW-1:0];
      if (t_q == 5'd6) pp_q <= p_i[2*PW-1:0];
      if (t_q == 5'd7) pq_q <= p_i[2*PW-1:0];
      if (t_q == 5'd10) tb_q <= acc_q[SQW-1:0];
      if (t_q == 5'd12) den_q <= acc_q[DENW-1:0];
      if (t_q == 5'd16) pn_q <= acc_q[PQW-1:0];
      if (t_q == 5'd20) n1_q <= acc_q[NW-1:0];
      if (add_tri) begin
        tri_num1_o <= tri_num1_o + {{(TNW - NW){f1[NW-1]}}, f1};
        tri_num2_o <= tri_num2_o + {{(TNW - NW){f2[NW-1]}}, f2};
        tri_den_o <= tri_den_o + {{(TDW - DENW){1'b0}}, fd};
      end
      if (add_pair) begin
        pair_num7_o <= pair_num7_o + {{(PNW - PQW){f7[PQW-1]}}, f7};
        pair_den7_o <= pair_den7_o + {{(PDW - SQW){1'b0}}, a7};
        pair_num8_o <= pair_num8_o + {{(PNW - PQW){f8[PQW-1]}}, f8};
        pair_den8_o <= pair_den8_o + {{(PDW - SQW){1'b0}}, a8};
      end
    end
  end
endmodule
`default_nettype wire
