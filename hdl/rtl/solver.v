// solver: the solver FSM (model: fxp::solver::solve), on one sequential
// divider and one bit-serial square root, in the model's order:
// checks; cu, cv, s1, s2 (rounded divisions); absolute estimates through
// the window's factors W; smoothing from the active factors B; mean(R);
// per bridge A^2/R, sqrt, 1/t; the settled test. done_o pulses with either
// ok_o (new factors) or a rejection (nocov_o / singular).
`default_nettype none
module solver #(
  parameter integer OFW = 24, parameter integer GW = 22, parameter integer TW = 22, parameter integer RW = 34,
  parameter integer TNW = 73, parameter integer TDW = 56, parameter integer PNW = 89, parameter integer PDW = 53,
  parameter integer QCW = 35, parameter integer QAW = 40, parameter integer QRW = 41, parameter integer QGW = 22,
  parameter integer SQW = 21,
  parameter integer NW = 94, parameter integer DW = 56, parameter integer QW = 42,
  parameter integer OF = 8, parameter integer GF = 20, parameter integer TF = 20, parameter integer RF = 2,
  parameter integer DF = 16, parameter integer AF = 4,
  parameter integer SHO = 30, parameter integer SHA = 46, parameter integer SMOOTH = 3, parameter integer TOL = 8
) (
  input  wire                  clk_i,
  input  wire                  rst_ni,
  input  wire                  start_i,
  input  wire                  covered_i,
  input  wire                  first_i,
  input  wire signed [TNW-1:0] tri_num1_i,
  input  wire signed [TNW-1:0] tri_num2_i,
  input  wire        [TDW-1:0] tri_den_i,
  input  wire signed [PNW-1:0] pair_num7_i,
  input  wire        [PDW-1:0] pair_den7_i,
  input  wire signed [PNW-1:0] pair_num8_i,
  input  wire        [PDW-1:0] pair_den8_i,
  // W: the factors the window used.
  input  wire signed [OFW-1:0] w_o1_i, input wire signed [OFW-1:0] w_o2_i,
  input  wire        [TW-1:0]  w_t_i,  input wire        [TW-1:0]  w_t1_i,
  // B: the factors in force while solving.
  input  wire signed [OFW-1:0] b_o1_i, input wire signed [OFW-1:0] b_o2_i,
  input  wire        [RW-1:0]  b_a1_i, input wire        [RW-1:0]  b_a2_i, input wire [RW-1:0] b_r_i,
  output reg                   done_o,
  output reg                   ok_o,
  output reg                   nocov_o,
  output reg                   within_o,
  output reg  signed [OFW-1:0] o1_o, output reg signed [OFW-1:0] o2_o,
  output reg         [GW-1:0]  g1_o, output reg        [GW-1:0]  g2_o,
  output reg         [TW-1:0]  t_o,  output reg        [TW-1:0]  t1_o,
  output reg         [RW-1:0]  a1_o, output reg        [RW-1:0]  a2_o, output reg [RW-1:0] r_o
);
  localparam [4:0] S_IDLE = 5'd0, S_CHECK = 5'd1, S_CU = 5'd2, S_CV = 5'd3, S_S1 = 5'd4, S_S2 = 5'd5,
                   S_EST = 5'd6, S_SMOOTH = 5'd7, S_Q1 = 5'd8, S_R1 = 5'd9, S_G1 = 5'd10, S_Q2 = 5'd11,
                   S_R2 = 5'd12, S_G2 = 5'd13, S_CONV = 5'd14, S_WAIT = 5'd15;

  reg [4:0] st_q, ret_q;
  // Latched inputs.
  reg signed [TNW-1:0] n1_q, n2_q;
  reg        [TDW-1:0] d_q;
  reg signed [PNW-1:0] n7_q, n8_q;
  reg        [PDW-1:0] d7_q, d8_q;
  reg signed [OFW-1:0] wo1_q, wo2_q, bo1_q, bo2_q;
  reg        [TW-1:0]  wt_q, wt1_q;
  reg        [RW-1:0]  ba1_q, ba2_q, br_q;
  reg                  cov_q, first_q, fail_q;
  // Intermediate results.
  reg signed [QCW:0]   cu_q, cv_q;
  reg        [QAW-1:0] s1_q, s2_q;
  reg signed [OFW-1:0] eo1_q, eo2_q;
  reg        [RW-1:0]  ea1_q, ea2_q;

  // The shared divider and square root.
  reg           dv_start;
  reg  [NW-1:0] dv_num;
  reg  [DW-1:0] dv_den;
  reg  [6:0]    dv_qbits;
  wire          dv_done, dv_ovf, dv_zero;
  wire [QW-1:0] dv_q;
  divider #(.NW(NW), .DW(DW), .QW(QW)) u_div (
    .clk_i, .rst_ni, .start_i(dv_start), .num_i(dv_num), .den_i(dv_den), .qbits_i(dv_qbits),
    .done_o(dv_done), .q_o(dv_q), .overflow_o(dv_ovf), .by_zero_o(dv_zero)
  );
  reg              sq_start;
  reg  [2*SQW-1:0] sq_x;
  wire             sq_done;
  wire [SQW-1:0]   sq_root;
  isqrt #(.RW(SQW)) u_sqrt (.clk_i, .rst_ni, .start_i(sq_start), .x_i(sq_x), .done_o(sq_done), .root_o(sq_root));

  // div_round_u: the divider ran on 2*num with qbits+1 steps; halve with +1;
  // a failure or a quotient above qbits bits gives all ones and a flag.
  reg [6:0] rq_bits;  // qbits of the rounded result
  wire [QW:0] rq_half = ({1'b0, dv_q} + {{QW{1'b0}}, 1'b1}) >> 1;
  wire [QW:0] rq_ones = ~({(QW + 1){1'b1}} << rq_bits);
  wire rq_fail = dv_ovf || dv_zero || (rq_half > rq_ones);
  wire [QW:0] rq = (dv_ovf || dv_zero || (rq_half > rq_ones)) ? rq_ones : rq_half;

  // Absolute estimates (model steps 3): o = sat(W.o + round_shift(c*W.t, SHO)), a^2 = sat_u(round_shift(s*W.t^2, SHA)).
  localparam integer CPW = QCW + 1 + TW + 2;
  function automatic signed [OFW-1:0] est_off(input signed [OFW-1:0] o, input signed [QCW:0] c, input [TW-1:0] t);
    reg signed [CPW-1:0] p, r, s;
    reg signed [CPW-1:0] maxv, minv;
    begin
      p = $signed({{(CPW - QCW - 1){c[QCW]}}, c}) * $signed({{(CPW - TW){1'b0}}, t});
      r = (SHO == 0) ? p : ((p + ($signed({{(CPW - 1){1'b0}}, 1'b1}) <<< (SHO - 1))) >>> SHO);
      s = r + $signed({{(CPW - OFW){o[OFW-1]}}, o});
      maxv = $signed({{(CPW - OFW + 1){1'b0}}, {(OFW - 1){1'b1}}});
      minv = ~maxv;
      if (s > maxv) est_off = maxv[OFW-1:0];
      else if (s < minv) est_off = minv[OFW-1:0];
      else est_off = s[OFW-1:0];
    end
  endfunction
  localparam integer APW = QAW + 2 * TW;
  function automatic [RW-1:0] est_amp(input [QAW-1:0] s, input [TW-1:0] t);
    reg [APW-1:0] p, r;
    begin
      p = {{(2 * TW){1'b0}}, s} * {{(QAW + TW){1'b0}}, t} * {{(QAW + TW){1'b0}}, t};
      r = (SHA == 0) ? p : ((p + ({{(APW - 1){1'b0}}, 1'b1} << (SHA - 1))) >> SHA);
      if (r > {{(APW - RW){1'b0}}, {RW{1'b1}}}) est_amp = {RW{1'b1}};
      else est_amp = r[RW-1:0];
    end
  endfunction
  // Smoothing: B + round_shr(est - B, SMOOTH), or est on the first update.
  function automatic signed [RW+1:0] smooth(input signed [RW+1:0] b, input signed [RW+1:0] e, input f);
    reg signed [RW+1:0] d;
    begin
      d = e - b;
      if (f || SMOOTH == 0) smooth = e;
      else smooth = b + ((d + ($signed({{(RW + 1){1'b0}}, 1'b1}) <<< (SMOOTH - 1))) >>> SMOOTH);
    end
  endfunction

  wire signed [RW+1:0] so1 = smooth({{(RW + 2 - OFW){bo1_q[OFW-1]}}, bo1_q}, {{(RW + 2 - OFW){eo1_q[OFW-1]}}, eo1_q}, first_q);
  wire signed [RW+1:0] so2 = smooth({{(RW + 2 - OFW){bo2_q[OFW-1]}}, bo2_q}, {{(RW + 2 - OFW){eo2_q[OFW-1]}}, eo2_q}, first_q);
  wire signed [RW+1:0] sa1 = smooth({2'b00, ba1_q}, {2'b00, ea1_q}, first_q);
  wire signed [RW+1:0] sa2 = smooth({2'b00, ba2_q}, {2'b00, ea2_q}, first_q);
  wire        [RW+1:0] rsum = sa1 + sa2 + 1;

  // The settled test (model step 6).
  localparam integer DSW = 2 * OFW + 4;
  function automatic off_ok(input signed [OFW-1:0] e, input signed [OFW-1:0] b, input [RW-1:0] r);
    reg signed [OFW:0] d;
    reg [DSW-1:0] d2;
    reg [RW+2*OF-1:0] lim;
    begin
      d = $signed({e[OFW-1], e}) - $signed({b[OFW-1], b});
      d2 = $signed({{(DSW - OFW - 1){d[OFW]}}, d}) * $signed({{(DSW - OFW - 1){d[OFW]}}, d});
      lim = ({{(2 * OF){1'b0}}, r} << (2 * OF)) >> (RF + 2 * TOL);
      off_ok = {{(RW + 2 * OF){1'b0}}, d2} <= {{DSW{1'b0}}, lim};
    end
  endfunction
  function automatic amp_ok(input [RW-1:0] e, input [RW-1:0] b, input [RW-1:0] r);
    reg [RW+TOL+1:0] d;
    begin
      d = (e >= b) ? {{(TOL + 2){1'b0}}, e - b} : {{(TOL + 2){1'b0}}, b - e};
      amp_ok = (d << TOL) <= ({{(TOL + 2){1'b0}}, r} << 1);
    end
  endfunction

  wire [TNW-1:0] an1 = n1_q[TNW-1] ? -n1_q : n1_q;
  wire [TNW-1:0] an2 = n2_q[TNW-1] ? -n2_q : n2_q;

  always @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      st_q <= S_IDLE; ret_q <= S_IDLE;
      done_o <= 1'b0; ok_o <= 1'b0; nocov_o <= 1'b0; within_o <= 1'b0;
      o1_o <= '0; o2_o <= '0; g1_o <= '0; g2_o <= '0; t_o <= '0; t1_o <= '0; a1_o <= '0; a2_o <= '0; r_o <= '0;
      n1_q <= '0; n2_q <= '0; d_q <= '0; n7_q <= '0; n8_q <= '0; d7_q <= '0; d8_q <= '0;
      wo1_q <= '0; wo2_q <= '0; bo1_q <= '0; bo2_q <= '0; wt_q <= '0; wt1_q <= '0;
      ba1_q <= '0; ba2_q <= '0; br_q <= '0; cov_q <= 1'b0; first_q <= 1'b0; fail_q <= 1'b0;
      cu_q <= '0; cv_q <= '0; s1_q <= '0; s2_q <= '0; eo1_q <= '0; eo2_q <= '0; ea1_q <= '0; ea2_q <= '0;
      dv_start <= 1'b0; dv_num <= '0; dv_den <= '0; dv_qbits <= 7'd1; rq_bits <= 7'd1;
      sq_start <= 1'b0; sq_x <= '0;
    end else begin
      done_o <= 1'b0;
      dv_start <= 1'b0;
      sq_start <= 1'b0;
      case (st_q)
        S_IDLE: if (start_i) begin
          n1_q <= tri_num1_i; n2_q <= tri_num2_i; d_q <= tri_den_i;
          n7_q <= pair_num7_i; n8_q <= pair_num8_i; d7_q <= pair_den7_i; d8_q <= pair_den8_i;
          wo1_q <= w_o1_i; wo2_q <= w_o2_i; wt_q <= w_t_i; wt1_q <= w_t1_i;
          bo1_q <= b_o1_i; bo2_q <= b_o2_i; ba1_q <= b_a1_i; ba2_q <= b_a2_i; br_q <= b_r_i;
          cov_q <= covered_i; first_q <= first_i; fail_q <= 1'b0;
          st_q <= S_CHECK;
        end
        S_CHECK: begin
          if (!cov_q) begin
            ok_o <= 1'b0; nocov_o <= 1'b1; done_o <= 1'b1; st_q <= S_IDLE;
          end else if (d_q == '0 || d7_q == '0 || d8_q == '0 || n7_q <= 0 || n8_q <= 0) begin
            ok_o <= 1'b0; nocov_o <= 1'b0; done_o <= 1'b1; st_q <= S_IDLE;
          end else begin
            dv_num <= {{(NW - TNW){1'b0}}, an1} << (DF + 1); dv_den <= {{(DW - TDW){1'b0}}, d_q};
            dv_qbits <= QCW[6:0] + 7'd1; rq_bits <= QCW[6:0]; dv_start <= 1'b1;
            ret_q <= S_CU; st_q <= S_WAIT;
          end
        end
        S_WAIT: if (dv_done) st_q <= ret_q;
        S_CU: begin
          cu_q <= n1_q[TNW-1] ? -$signed({1'b0, rq[QCW-1:0]}) : $signed({1'b0, rq[QCW-1:0]});
          fail_q <= fail_q | rq_fail;
          dv_num <= {{(NW - TNW){1'b0}}, an2} << (DF + 1); dv_den <= {{(DW - TDW){1'b0}}, d_q};
          dv_qbits <= QCW[6:0] + 7'd1; rq_bits <= QCW[6:0]; dv_start <= 1'b1;
          ret_q <= S_CV; st_q <= S_WAIT;
        end
        S_CV: begin
          cv_q <= n2_q[TNW-1] ? -$signed({1'b0, rq[QCW-1:0]}) : $signed({1'b0, rq[QCW-1:0]});
          fail_q <= fail_q | rq_fail;
          dv_num <= {{(NW - PNW){1'b0}}, n7_q} << (AF + 1); dv_den <= {{(DW - PDW){1'b0}}, d7_q};
          dv_qbits <= QAW[6:0] + 7'd1; rq_bits <= QAW[6:0]; dv_start <= 1'b1;
          ret_q <= S_S1; st_q <= S_WAIT;
        end
        S_S1: begin
          s1_q <= rq[QAW-1:0];
          fail_q <= fail_q | rq_fail | (rq == '0);
          dv_num <= {{(NW - PNW){1'b0}}, n8_q} << (AF + 1); dv_den <= {{(DW - PDW){1'b0}}, d8_q};
          dv_qbits <= QAW[6:0] + 7'd1; rq_bits <= QAW[6:0]; dv_start <= 1'b1;
          ret_q <= S_S2; st_q <= S_WAIT;
        end
        S_S2: begin
          s2_q <= rq[QAW-1:0];
          if (fail_q | rq_fail | (rq == '0)) begin
            ok_o <= 1'b0; nocov_o <= 1'b0; done_o <= 1'b1; st_q <= S_IDLE;
          end else st_q <= S_EST;
        end
        S_EST: begin
          eo1_q <= est_off(wo1_q, cu_q, wt_q);
          eo2_q <= est_off(wo2_q, cv_q, wt1_q);
          ea1_q <= est_amp(s1_q, wt_q);
          ea2_q <= est_amp(s2_q, wt1_q);
          st_q <= S_SMOOTH;
        end
        S_SMOOTH: begin
          o1_o <= so1[OFW-1:0]; o2_o <= so2[OFW-1:0];
          a1_o <= sa1[RW-1:0]; a2_o <= sa2[RW-1:0]; r_o <= rsum[RW:1];
          if (rsum[RW+1:1] == '0 || sa1 <= 0 || sa2 <= 0) begin
            ok_o <= 1'b0; nocov_o <= 1'b0; done_o <= 1'b1; st_q <= S_IDLE;
          end else begin
            dv_num <= {{(NW - RW - 2 * TF - 1){1'b0}}, sa1[RW-1:0], {(2 * TF + 1){1'b0}}};
            dv_den <= {{(DW - RW){1'b0}}, rsum[RW:1]};
            dv_qbits <= QRW[6:0] + 7'd1; rq_bits <= QRW[6:0]; dv_start <= 1'b1;
            ret_q <= S_Q1; st_q <= S_WAIT;
          end
        end
        S_Q1: begin
          fail_q <= rq_fail;
          sq_x <= rq[2*SQW-1:0]; sq_start <= 1'b1; st_q <= S_R1;
        end
        S_R1: if (sq_done) begin
          t_o <= {{(TW - SQW){1'b0}}, sq_root};
          dv_num <= {{(NW - TF - GF - 2){1'b0}}, 1'b1, {(TF + GF + 1){1'b0}}};
          dv_den <= {{(DW - SQW){1'b0}}, sq_root};
          dv_qbits <= QGW[6:0] + 7'd1; rq_bits <= QGW[6:0]; dv_start <= 1'b1;
          ret_q <= S_G1; st_q <= S_WAIT;
        end
        S_G1: begin
          g1_o <= rq[GW-1:0];
          fail_q <= fail_q | rq_fail | (t_o == '0);
          dv_num <= {{(NW - RW - 2 * TF - 1){1'b0}}, a2_o, {(2 * TF + 1){1'b0}}};
          dv_den <= {{(DW - RW){1'b0}}, r_o};
          dv_qbits <= QRW[6:0] + 7'd1; rq_bits <= QRW[6:0]; dv_start <= 1'b1;
          ret_q <= S_Q2; st_q <= S_WAIT;
        end
        S_Q2: begin
          fail_q <= fail_q | rq_fail;
          sq_x <= rq[2*SQW-1:0]; sq_start <= 1'b1; st_q <= S_R2;
        end
        S_R2: if (sq_done) begin
          t1_o <= {{(TW - SQW){1'b0}}, sq_root};
          dv_num <= {{(NW - TF - GF - 2){1'b0}}, 1'b1, {(TF + GF + 1){1'b0}}};
          dv_den <= {{(DW - SQW){1'b0}}, sq_root};
          dv_qbits <= QGW[6:0] + 7'd1; rq_bits <= QGW[6:0]; dv_start <= 1'b1;
          ret_q <= S_G2; st_q <= S_WAIT;
        end
        S_G2: begin
          g2_o <= rq[GW-1:0];
          fail_q <= fail_q | rq_fail | (t1_o == '0);
          st_q <= S_CONV;
        end
        S_CONV: begin
          within_o <= !first_q && off_ok(eo1_q, bo1_q, br_q) && off_ok(eo2_q, bo2_q, br_q)
                    && amp_ok(ea1_q, ba1_q, br_q) && amp_ok(ea2_q, ba2_q, br_q);
          ok_o <= !fail_q; nocov_o <= 1'b0; done_o <= 1'b1; st_q <= S_IDLE;
        end
        default: st_q <= S_IDLE;
      endcase
    end
  end
endmodule
`default_nettype wire
