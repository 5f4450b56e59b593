// solver: the solver FSM (model: fxp::solver::solve, fxp::extremes::seed,
// fxp::levels, control::gears), in the model's order, on one shared signed
// multiplier (one product a clock), the sequential divider and the
// bit-serial square root:
//   coverage check; the estimate (gear Seed: the conic through the window's
//   four extreme samples; otherwise the paper's estimator from the sums:
//   cu, cv, s1, s2 and the absolute estimates through W); the deviation and
//   noise levels (one n a clock); the use of the window (whole, tracking with
//   the per-tick shifts, the offsets' drift detectors and ramps, the
//   amplitudes' drift loop, or re-acquisition); the anchor move
//   round_shr((B.o - o)*B.g, GainShift + EstDrop) mod 2^PointW; the offsets' ramps (two
//   divisions by n*2^s); mean(R);
//   per bridge A^2/R, sqrt, 1/t; the running mean of the levels and
//   CONVERGED. done_o pulses with update_o (new state), reject_o (nocov_o or
//   singular) or neither (re-acquisition: next gear Seed, no update).
// Products are exact: every operand fits the multiplier (MulAW x MulBW, signed;
// the widths come from fxp::hdl::mul_widths), every result its register.
`default_nettype none
module solver #(
  parameter integer OffsetW = 24, parameter integer GainW = 22, parameter integer TW = 22, parameter integer RW = 34,
  parameter integer AccTriNumW = 73, parameter integer AccTriDenW = 56, parameter integer AccPairNumW = 89, parameter integer AccPairDenW = 53,
  parameter integer QCentreW = 35, parameter integer QAxisW = 40, parameter integer QRatioW = 41, parameter integer QGainW = 22,
  parameter integer SqrtW = 21,
  parameter integer DivNumW = 94, parameter integer DivDenW = 71, parameter integer DivQW = 42,
  parameter integer MulAW = 64, parameter integer MulBW = 35, parameter integer MulPW = 99,
  parameter integer SeedXW = 19, parameter integer SeedMW = 73, parameter integer SeedNW = 81,
  parameter integer SeedEW = 28,
  parameter integer AdcBits = 16, parameter integer CompFrac = 6,
  parameter integer OffsetFrac = 8, parameter integer GainFrac = 20, parameter integer TFrac = 20, parameter integer RFrac = 2,
  parameter integer DivFrac = 16, parameter integer AxisFrac = 4,
  parameter integer ShiftOffset = 30, parameter integer ShiftA2 = 46,
  parameter integer SmoothShift = 3, parameter integer DriftShift = 6, parameter integer RefineTol = 11,
  parameter integer ReacqTol = 8, parameter integer ConvTol = 15,
  parameter integer SeedRhoFrac = 20, parameter integer QRhoW = 24,
  parameter integer DriftOW = 41, parameter integer DriftAW = 52,
  parameter integer NoiseSumW = 64, parameter integer NoiseCountW = 15,
  parameter integer PointW = 19, parameter integer GainShift = 22, parameter integer EstDrop = 4,
  parameter integer RampFrac = 16, parameter integer DetectW = 11,
  parameter integer DetectMargin = 2, parameter integer DetectFloor = 12, parameter integer DetectRun = 3,
  parameter integer DetectK0 = 3, parameter integer DetectMaxK = 31,
  // The alpha-beta shifts {a, b} after k windows, k = 0..MAXK+1, 10 bits each
  // at [k*10 +: 10] (generated: amrcomp_cfg.vh's ab_shifts, packed by the top).
  parameter [(DetectMaxK+2)*10-1:0] AbTable = {((DetectMaxK + 2) * 10){1'b0}}
) (
  input  wire                  clk_i,
  input  wire                  rst_ni,
  input  wire                  start_i,
  input  wire                  covered_i,
  input  wire [1:0]            gear_i,
  input  wire signed [AccTriNumW-1:0] tri_num1_i,
  input  wire signed [AccTriNumW-1:0] tri_num2_i,
  input  wire        [AccTriDenW-1:0] tri_den_i,
  input  wire signed [AccPairNumW-1:0] pair_num7_i,
  input  wire        [AccPairDenW-1:0] pair_den7_i,
  input  wire signed [AccPairNumW-1:0] pair_num8_i,
  input  wire        [AccPairDenW-1:0] pair_den8_i,
  // The window's extreme samples (x_max, y_max, x_min, y_min) and noise sums.
  input  wire signed [AdcBits-1:0]  ex1_i, input wire signed [AdcBits-1:0] ey1_i,
  input  wire signed [AdcBits-1:0]  ex2_i, input wire signed [AdcBits-1:0] ey2_i,
  input  wire signed [AdcBits-1:0]  ex3_i, input wire signed [AdcBits-1:0] ey3_i,
  input  wire signed [AdcBits-1:0]  ex4_i, input wire signed [AdcBits-1:0] ey4_i,
  input  wire        [3:0]     evld_i,
  input  wire        [NoiseSumW-1:0] nsum_i,
  input  wire        [NoiseCountW-1:0] ncnt_i,
  // W: the factors the window used.
  input  wire signed [OffsetW-1:0] w_o1_i, input wire signed [OffsetW-1:0] w_o2_i,
  input  wire        [TW-1:0]  w_t_i,  input wire        [TW-1:0]  w_t1_i,
  input  wire        [RW-1:0]  w_a1_i, input wire        [RW-1:0]  w_a2_i, input wire [RW-1:0] w_r_i,
  // B: the state in force while solving, read from the factor registers
  // themselves: they change only at a tick (a swap, the offsets' ramps),
  // and none falls inside a solve (validated: the solver takes fewer clocks
  // than a tick), so B is constant from the clock after start_i to done_o.
  input  wire signed [OffsetW-1:0] b_o1_i, input wire signed [OffsetW-1:0] b_o2_i,
  input  wire        [RW-1:0]  b_a1_i, input wire        [RW-1:0]  b_a2_i,
  input  wire signed [DriftOW-1:0] b_v1_i, input wire signed [DriftOW-1:0] b_v2_i,
  input  wire signed [DriftAW-1:0] b_v3_i, input wire signed [DriftAW-1:0] b_v4_i,
  input  wire        [4:0]     b_lvl_i, input wire [7:0] b_trk_i, input wire [7:0] b_mlv_i,
  input  wire        [GainW-1:0]  b_g1_i, input wire        [GainW-1:0]  b_g2_i,
  input  wire        [DetectW-1:0] b_det1_i, input wire     [DetectW-1:0] b_det2_i,
  input  wire        [8:0]     n_i,     // ticks of the window
  output reg                   done_o,
  output reg                   update_o,
  output reg                   reject_o,
  output reg                   nocov_o,
  output reg         [1:0]     next_o,
  output reg                   conv_o,
  output reg  signed [OffsetW-1:0] o1_o, output reg signed [OffsetW-1:0] o2_o,
  output reg         [GainW-1:0]  g1_o, output reg        [GainW-1:0]  g2_o,
  output reg         [TW-1:0]  t_o,  output reg        [TW-1:0]  t1_o,
  output reg         [RW-1:0]  a1_o, output reg        [RW-1:0]  a2_o, output reg [RW-1:0] r_o,
  output reg  signed [DriftOW-1:0] v1_o, output reg signed [DriftOW-1:0] v2_o,
  output reg  signed [DriftAW-1:0] v3_o, output reg signed [DriftAW-1:0] v4_o,
  output reg         [4:0]     lvl_o, output reg [7:0] trk_o, output reg [7:0] mlv_o,
  output reg         [DetectW-1:0] det1_o, output reg     [DetectW-1:0] det2_o,
  output reg  signed [PointW-1:0]  dx_o, output reg signed [PointW-1:0] dy_o
);
  localparam [1:0] G_SEED = 2'd0, G_REFINE = 2'd1, G_TRACK = 2'd2;
  localparam [4:0] S_IDLE = 5'd0, S_CHECK = 5'd1, S_CU = 5'd2, S_CV = 5'd3, S_S1 = 5'd4, S_S2 = 5'd5,
                   S_EST = 5'd6, S_SEED = 5'd7, S_LVL0 = 5'd8, S_LVL = 5'd9, S_USE = 5'd10, S_R = 5'd11,
                   S_Q1 = 5'd12, S_R1 = 5'd13, S_G1 = 5'd14, S_Q2 = 5'd15, S_R2 = 5'd16, S_G2 = 5'd17,
                   S_FIN = 5'd18, S_WAIT = 5'd19, S_DLT = 5'd20, S_RP1 = 5'd21, S_RP2 = 5'd22,
                   S_TRK = 5'd23, S_RND = 5'd24;
  localparam integer LvlOffW = ((2 * OffsetW + 2) > (RW + 2 * OffsetFrac + 1)) ? (2 * OffsetW + 2) : (RW + 2 * OffsetFrac + 1);  // offset level test
  // The noise level's bound: the count times W.r, scaled by 2^(2 + 2*CompFrac - 1 - RFrac),
  // below 2^(NoiseCountW + RW + 1 + 2*CompFrac - RFrac).
  localparam integer LvlNoiseW = NoiseCountW + RW + 1 + 2 * CompFrac - RFrac;

  reg [4:0] st_q, ret_q;
  reg [5:0] k_q;      // seed step, level n
  // Latched inputs, the sums among them (N1's and N2's signs apart).
  reg                  tn1s_q, tn2s_q;
  reg                  sbad_q;  // the sums are unusable
  reg        [3:0]     evld_q;
  reg        [NoiseSumW-1:0] nsum_q;
  reg        [NoiseCountW-1:0] ncnt_q;
  reg signed [OffsetW-1:0] wo1_q, wo2_q;
  reg        [TW-1:0]  wt_q, wt1_q;
  reg        [RW-1:0]  wa1_q, wa2_q, wr_q;
  reg        [8:0]     n_q;
  reg        [1:0]     gear_q;
  reg                  cov_q, fail_q;
  // The estimate and intermediate results.
  reg signed [QCentreW:0]   cu_q, cv_q;
  reg        [QAxisW-1:0] s1_q, s2_q;
  reg signed [OffsetW-1:0] eo1_q, eo2_q;
  reg        [RW-1:0]  ea1_q, ea2_q;
  reg signed [SeedXW-1:0]  sx_q, sy_q, p_q, q_q, ad_q, as_q, bd_q, bs_q;
  // The extremes' pair sums, each used twice (as = (ey1 + ey3) - sy, bs = (ex2 + ex4) - sx).
  wire signed [SeedXW-1:0] ex13 = $signed(ex1_i) + $signed(ex3_i), ey24 = $signed(ey2_i) + $signed(ey4_i);
  wire signed [SeedXW-1:0] ey13 = $signed(ey1_i) + $signed(ey3_i), ex24 = $signed(ex2_i) + $signed(ex4_i);
  // The seed's products and sums live in the register file (regfile, block
  // RAM) and in one accumulator, acc_q (also the estimate's scratch product).
  reg signed [SeedNW-1:0] acc_q;
  reg                  ph_q;  // seed step phase: 0 read the register file, 1 execute
  reg        [QRhoW-1:0] rho_q;
  reg signed [SeedEW-1:0]  cu2_q, cv2_q, pp_q, ya_q, yb_q;
  // Levels.
  reg        [LvlOffW-1:0] d2a_q, d2b_q, lim_q;
  reg        [RW-1:0]  dab_q;  // the amplitudes' bound at level k: floor(2*W.r / 2^k)
  reg        [LvlNoiseW-1:0] nr_q;
  reg                  drun_q, nrun_q, e1run_q, e2run_q;
  reg        [4:0]     dlvl_q, nlvl_q, e1lvl_q, e2lvl_q;
  reg        [1:0]     use_q;  // 0 whole, 1 track
  // The level scan's tests. Level k holds for the amplitudes while
  // |e.a - W.a| * 2^k <= 2*W.r, i.e. |e.a - W.a| <= floor(2*W.r / 2^k): the
  // deviation stays as it is (e.a and W.a hold through the scan) and the
  // bound halves each level. nsum <= nr as a test of the high bits and a
  // compare of the low ones.
  wire signed [RW:0] dda1 = $signed({1'b0, ea1_q}) - $signed({1'b0, wa1_q});
  wire signed [RW:0] dda2 = $signed({1'b0, ea2_q}) - $signed({1'b0, wa2_q});
  wire [RW:0] ada1 = (dda1 ^ {(RW + 1){dda1[RW]}}) + {{RW{1'b0}}, dda1[RW]};  // |d| = (d ^ s) + s
  wire [RW:0] ada2 = (dda2 ^ {(RW + 1){dda2[RW]}}) + {{RW{1'b0}}, dda2[RW]};
  wire da1_le = ada1 <= {1'b0, dab_q};
  wire da2_le = ada2 <= {1'b0, dab_q};
  wire nsum_le;
  // nr at level 0: the count times W.r (product step 2 of S_LVL0) times 2^(2 + 2*CompFrac), before the shift by 1 + RFrac.
  localparam integer NrIW = NoiseCountW + RW + 2 + 2 * CompFrac;
  wire [NrIW-1:0] nr_init = {{(2 + 2 * CompFrac){1'b0}}, mp[NoiseCountW+RW-1:0]} << (2 + 2 * CompFrac);
  generate
    if (LvlNoiseW < NoiseSumW) begin : g_nsum_hi
      assign nsum_le = !(|nsum_q[NoiseSumW-1:LvlNoiseW]) && (nsum_q[LvlNoiseW-1:0] <= nr_q);
    end else begin : g_nsum_lo
      assign nsum_le = {{(LvlNoiseW - NoiseSumW + 1){1'b0}}, nsum_q} <= {1'b0, nr_q};
    end
  endgenerate

  // The shared multiplier: one product a clock.
  reg  signed [MulAW-1:0] ma;
  reg  signed [MulBW-1:0] mb;
  wire signed [MulPW-1:0] mp = ma * mb;
  wire signed [SeedNW-1:0] mpn = mp[SeedNW-1:0];

  // The shared divider and square root. Both take their operands at the
  // start: the square root rq, the rounded quotient (held: nothing writes rq
  // before the next division); the divider dv_hi, dv_lo and dv_den, and
  // dv_den also through the division (it holds until the next call).
  reg           dv_start;
  reg           dv_hov;  // the numerator's part above the quotient reaches 2^DivDenW
  reg  [DivDenW-1:0] dv_hi;   // the numerator's part above the quotient bits
  reg  [DivQW-1:0] dv_lo;   // the quotient bits' part, left-aligned
  reg  [DivDenW-1:0] dv_den;
  localparam integer DivBitsW = $clog2(DivQW + 1);
  reg  [DivBitsW-1:0] dv_qbits;  // the divider's steps (qbits + 1 <= DivQW)
  wire          dv_done, dv_ovf, dv_zero;
  wire [DivQW-1:0] dv_q;
  divider #(.DenW(DivDenW), .QuotW(DivQW), .BitsW(DivBitsW)) u_div (
    .clk_i, .rst_ni, .start_i(dv_start), .ovf_i(dv_hov), .hi_i(dv_hi), .lo_i(dv_lo), .den_i(dv_den), .qbits_i(dv_qbits),
    .done_o(dv_done), .q_o(dv_q), .overflow_o(dv_ovf), .by_zero_o(dv_zero)
  );
  reg              sq_start;
  wire             sq_done;
  wire [SqrtW-1:0]   sq_root;
  isqrt #(.RootW(SqrtW)) u_sqrt (.clk_i, .rst_ni, .start_i(sq_start), .x_i(rq[2*SqrtW-1:0]), .done_o(sq_done), .root_o(sq_root));

  // div_round_u: the divider ran on 2*num with qbits+1 steps; halve with +1;
  // a failure or a quotient above qbits bits gives all ones and a flag.
  reg [6:0] rq_bits;  // qbits of the rounded result
  // Registered in S_RND, the clock after the divider's done, so that the
  // rounding and the failure test are off the paths of the states that
  // use the quotient.
  wire [DivQW:0] rq_half = ({1'b0, dv_q} + {{DivQW{1'b0}}, 1'b1}) >> 1;
  wire [DivQW:0] rq_ones = ~({(DivQW + 1){1'b1}} << rq_bits);
  wire rq_fail_d = dv_ovf || dv_zero || (|(rq_half & ~rq_ones));  // rq_half > rq_ones
  reg  [DivQW:0] rq;
  reg         rq_fail;
  // The centre +-q (S_CU: N1's sign, S_CV: N2's), as (q ^ s) + s.
  wire        rq_cneg = (st_q == S_CU) ? tn1s_q : tn2s_q;
  wire signed [QCentreW:0] rq_c = ({1'b0, rq[QCentreW-1:0]} ^ {(QCentreW + 1){rq_cneg}}) + {{QCentreW{1'b0}}, rq_cneg};

  // Rounding and saturation (model: arith::round_shr, sat) are round_sat_shr
  // instances on the widths each value needs: the estimate's offsets and
  // amplitudes, the anchor move, the seed's offsets and A1^2, the tracking sums.
  function automatic [3:0] bitlen8(input [8:0] x);
    integer i;
    begin
      bitlen8 = 4'd0;
      for (i = 0; i < 9; i = i + 1) if (x[i]) bitlen8 = i[3:0] + 4'd1;
    end
  endfunction

  // |acc| as (acc ^ s) + s, s its sign: one incrementer, no negation and multiplexer.
  wire [SeedNW-1:0] ann = (acc_q ^ {SeedNW{acc_q[SeedNW-1]}}) + {{(SeedNW - 1){1'b0}}, acc_q[SeedNW-1]};
  // The estimate's offset o = sat(W.o + round_shift(c*W.t, ShiftOffset)) of
  // bridge 1 (S_EST step 0) or 2 (step 1): one adder and saturation for both.
  wire signed [OffsetW-1:0] est_wo = k_q[0] ? wo2_q : wo1_q;
  localparam integer EstRW = MulPW - ShiftOffset + 1;  // round_shift(c*W.t, ShiftOffset)'s bits
  localparam integer EstSW = ((EstRW > OffsetW) ? EstRW : OffsetW) + 1;
  wire signed [EstRW-1:0] est_r;
  round_sat_shr #(.InW(MulPW), .Shift(ShiftOffset), .OutW(EstRW)) u_est_r (.x_i(mp), .y_o(est_r));
  wire signed [EstSW-1:0] est_s = $signed({{(EstSW - EstRW){est_r[EstRW-1]}}, est_r}) + $signed({{(EstSW - OffsetW){est_wo[OffsetW-1]}}, est_wo});
  wire signed [OffsetW-1:0] est_o;
  round_sat_shr #(.InW(EstSW), .Shift(0), .OutW(OffsetW)) u_est_o (.x_i(est_s), .y_o(est_o));
  // a^2 = sat_u(round_shift(s*W.t^2, ShiftA2)) (S_EST steps 3, 5).
  wire [RW-1:0] est_a;
  round_sat_shr #(.InW(MulPW), .Shift(ShiftA2), .OutW(RW), .OutSigned(0)) u_est_a (.x_i(mp), .y_o(est_a));
  // The seed's offsets: sat(+-rq), the sign of acc (steps 32, 39).
  wire signed [DivQW+1:0] rq_sg = ({1'b0, rq} ^ {(DivQW + 2){acc_q[SeedNW-1]}}) + {{(DivQW + 1){1'b0}}, acc_q[SeedNW-1]};
  wire signed [OffsetW-1:0] seed_o;
  round_sat_shr #(.InW(DivQW + 2), .Shift(0), .OutW(OffsetW)) u_seed_o (.x_i(rq_sg), .y_o(seed_o));
  // The seed's A1^2: sat_u(round_shift((m << (RH + 1)) + product, 2*OffsetFrac + RH + 3 - RFrac)) (step 44).
  localparam integer SeedAShift = 2 * OffsetFrac + SeedRhoFrac + 3 - RFrac;
  wire signed [MulPW:0] seed_as = ($signed({{(MulPW + 1 - SeedMW){rdb[SeedMW-1]}}, rdb[SeedMW-1:0]}) <<< (SeedRhoFrac + 1))
                                + $signed({mp[MulPW-1], mp});
  wire [RW-1:0] seed_a;
  round_sat_shr #(.InW(MulPW + 1), .Shift(SeedAShift), .OutW(RW), .OutSigned(0)) u_seed_a (.x_i(seed_as), .y_o(seed_a));

  // The seed on the register file (model: fxp::extremes::seed). Each step k
  // takes two clocks: the read phase (ph_q = 0) reads words ra, rb into rda,
  // rdb; the execute phase forms the product of the step (the base terms,
  // rho, rda or rdb as operands) and the one ALU result
  //   alu = c + (x <<< sh)  or  c - (x <<< sh),  c in {0, rda, acc}, x in {product, rdb},
  // sh in {0, 1, SeedRhoFrac}, written to word wa and/or loaded into acc. Every
  // value is exact in SeedNW bits; the operands fit the multiplier. The step's
  // read addresses come from k_q in its read phase; the rest of its decode is
  // registered at the read edge (*_q), so that the execute phase's path starts
  // at registers: k_q -> decode -> ALU -> the reject test was the solver's
  // longest path (46.8 ns, Yosys sta). For the same reason the seed's tests
  // read words and registers, never the ALU (dl in step 3, m22 - m12 in 23).
  localparam [3:0] R_KPQ = 4'd0, R_KAB = 4'd1, R_DL = 4'd2, R_TMP = 4'd3, R_TMP2 = 4'd4, R_T3 = 4'd5,
                   R_U = 4'd6, R_V = 4'd7, R_W = 4'd8, R_Z = 4'd9, R_M11 = 4'd10, R_M12 = 4'd11,
                   R_M21 = 4'd12, R_M22 = 4'd13;
  localparam [1:0] C_ZERO = 2'd0, C_RDA = 2'd1, C_ACC = 2'd2;
  localparam X_MP = 1'b0, X_RDB = 1'b1;
  localparam [1:0] SH_0 = 2'd0, SH_1 = 2'd1, SH_RHO = 2'd2;
  reg  [3:0] rf_ra, rf_rb, rf_wa, rf_wa_q;
  reg        rf_wr, acc_ld, alu_neg, rf_wr_q, acc_ld_q, alu_neg_q;
  reg  [1:0] c_sel, sh_sel, c_sel_q, sh_sel_q;
  reg        x_sel, x_sel_q;
  // The register file's words: the seed's SeedNW bits.
  wire signed [SeedNW-1:0] rda, rdb;
  always @(*) begin
    rf_ra = R_TMP; rf_rb = R_DL; rf_wa = R_TMP; rf_wr = 1'b0; acc_ld = 1'b0;
    c_sel = C_ZERO; x_sel = X_MP; sh_sel = SH_0; alu_neg = 1'b0;
    case (k_q)
      6'd0: begin rf_wa = R_KPQ; rf_wr = 1'b1; end                                      // kpq = p*q
      6'd1: begin rf_wa = R_KAB; rf_wr = 1'b1; end                                      // kab = ad*bd
      6'd2: begin rf_ra = R_KPQ; rf_rb = R_KAB; c_sel = C_RDA; x_sel = X_RDB; alu_neg = 1'b1;
                  rf_wa = R_DL; rf_wr = 1'b1; end                                       // dl = kpq - kab
      6'd3: begin rf_wr = 1'b1; end                                                     // tmp = p*p; test dl (word b)
      6'd4: begin acc_ld = 1'b1; end                                                    // acc = tmp*dl
      6'd5: begin rf_wa = R_U; rf_wr = 1'b1; end                                        // u = as*bd
      6'd6: begin rf_wa = R_V; rf_wr = 1'b1; end                                        // v = p*bs
      6'd7: begin rf_ra = R_U; rf_rb = R_V; c_sel = C_ACC; sh_sel = SH_1; alu_neg = 1'b1;
                  rf_wa = R_M11; rf_wr = 1'b1; end                                      // m11 = acc - 2*u*v
      6'd8: begin rf_wr = 1'b1; end                                                     // tmp = as*as
      6'd9: begin c_sel = C_RDA; rf_wa = R_T3; rf_wr = 1'b1; end                        // t3 = tmp + ad*ad
      6'd10: begin rf_ra = R_T3; acc_ld = 1'b1; end                                     // acc = t3*dl
      6'd11: begin rf_rb = R_KAB; c_sel = C_ACC; sh_sel = SH_1; rf_wa = R_M12; rf_wr = 1'b1; end  // m12 = acc + 2*tmp*kab
      6'd12: begin rf_wr = 1'b1; end                                                    // tmp = bs*bs
      6'd13: begin c_sel = C_RDA; rf_wa = R_T3; rf_wr = 1'b1; end                       // t3 = tmp + bd*bd
      6'd14: begin rf_ra = R_T3; acc_ld = 1'b1; end                                     // acc = t3*dl
      6'd15: begin rf_rb = R_KAB; c_sel = C_ACC; sh_sel = SH_1; rf_wa = R_M21; rf_wr = 1'b1; end  // m21 = acc + 2*tmp*kab
      6'd16: begin rf_wr = 1'b1; end                                                    // tmp = q*q
      6'd17: begin acc_ld = 1'b1; end                                                   // acc = tmp*dl
      6'd18: begin rf_wa = R_W; rf_wr = 1'b1; end                                       // w = q*bs
      6'd19: begin rf_wa = R_Z; rf_wr = 1'b1; end                                       // z = ad*as
      6'd20: begin rf_ra = R_W; rf_rb = R_Z; c_sel = C_ACC; sh_sel = SH_1; alu_neg = 1'b1;
                   rf_wa = R_M22; rf_wr = 1'b1; end                                     // m22 = acc - 2*w*z
      6'd21: begin rf_ra = R_M11; rf_rb = R_M21; c_sel = C_RDA; x_sel = X_RDB; alu_neg = 1'b1;
                   acc_ld = 1'b1; end                                                   // acc = m11 - m21
      6'd22: begin rf_ra = R_M22; rf_rb = R_M12; c_sel = C_RDA; x_sel = X_RDB; alu_neg = 1'b1;
                   rf_wa = R_T3; rf_wr = 1'b1; end                                      // t3 = m22 - m12
      6'd23: begin rf_rb = R_T3; end                                                    // rho = acc / t3
      6'd24: begin rf_wr = 1'b1; end                                                    // tmp = sx*dl
      6'd25: begin rf_wa = R_TMP2; rf_wr = 1'b1; end                                    // tmp2 = q*as
      6'd26: begin rf_ra = R_TMP2; rf_wa = R_TMP2; rf_wr = 1'b1; end                    // tmp2 = tmp2*rho
      6'd27: begin rf_wa = R_U; rf_wr = 1'b1; end                                       // u = bd*bs
      6'd28: begin rf_ra = R_TMP2; rf_rb = R_U; c_sel = C_RDA; x_sel = X_RDB; sh_sel = SH_RHO; alu_neg = 1'b1;
                   rf_wa = R_T3; rf_wr = 1'b1; end                                      // t3 = tmp2 - (u << RH)
      6'd29: begin rf_ra = R_T3; acc_ld = 1'b1; end                                     // acc = t3*ad
      6'd30: begin rf_rb = R_TMP; c_sel = C_ACC; x_sel = X_RDB; sh_sel = SH_RHO; acc_ld = 1'b1; end  // acc = acc + (tmp << RH)
      6'd31: ;                                                                          // o1 = acc / (dl << RH+1)
      6'd32: begin rf_wr = 1'b1; end                                                    // tmp = sy*rho
      6'd33: begin rf_wr = 1'b1; end                                                    // tmp = tmp*dl
      6'd34: begin rf_ra = R_Z; rf_wa = R_TMP2; rf_wr = 1'b1; end                       // tmp2 = z*rho
      6'd35: begin rf_ra = R_TMP2; rf_rb = R_V; c_sel = C_RDA; x_sel = X_RDB; sh_sel = SH_RHO; alu_neg = 1'b1;
                   rf_wa = R_T3; rf_wr = 1'b1; end                                      // t3 = tmp2 - (v << RH)
      6'd36: begin rf_rb = R_T3; c_sel = C_RDA; alu_neg = 1'b1; acc_ld = 1'b1; end      // acc = tmp - t3*bd
      6'd37: begin rf_ra = R_DL; rf_wa = R_TMP2; rf_wr = 1'b1; end                      // tmp2 = dl*rho
      6'd38: begin rf_rb = R_TMP2; end                                                  // o2 = acc / (2*tmp2)
      6'd40: begin rf_wr = 1'b1; end                                                    // tmp = pp*pp
      6'd41: begin c_sel = C_RDA; rf_wr = 1'b1; end                                     // tmp = tmp + cu2*cu2
      6'd42: begin rf_wa = R_TMP2; rf_wr = 1'b1; end                                    // tmp2 = ya*ya
      6'd43: begin rf_ra = R_TMP2; c_sel = C_RDA; rf_wa = R_TMP2; rf_wr = 1'b1; end     // tmp2 = tmp2 + yb*yb
      6'd44: begin rf_ra = R_TMP2; rf_rb = R_TMP; end                                   // A1^2 from tmp, tmp2*rho
      default: ;
    endcase
  end
  wire rf_step = (st_q == S_SEED);
  always @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      {rf_wa_q, rf_wr_q, acc_ld_q, alu_neg_q, c_sel_q, x_sel_q, sh_sel_q} <= '0;
    end else if (rf_step && !ph_q) begin
      {rf_wa_q, rf_wr_q, acc_ld_q, alu_neg_q, c_sel_q, x_sel_q, sh_sel_q} <= {rf_wa, rf_wr, acc_ld, alu_neg, c_sel, x_sel, sh_sel};
    end
  end
  wire signed [SeedNW-1:0] alu_c = (c_sel_q == C_RDA) ? rda : (c_sel_q == C_ACC) ? acc_q : {SeedNW{1'b0}};
  wire signed [SeedNW-1:0] alu_x0 = (x_sel_q == X_RDB) ? rdb : mpn;
  wire signed [SeedNW-1:0] alu_x = (sh_sel_q == SH_1) ? (alu_x0 <<< 1) : (sh_sel_q == SH_RHO) ? (alu_x0 <<< SeedRhoFrac) : alu_x0;
  wire signed [SeedNW-1:0] alu = alu_c + (alu_x ^ {SeedNW{alu_neg_q}}) + {{(SeedNW - 1){1'b0}}, alu_neg_q};
  regfile #(.Width(SeedNW), .AddrW(4)) u_rf (
    .clk_i, .we_i(rf_step && ph_q && rf_wr_q), .wa_i(rf_wa_q), .wd_i(alu),
    .re_i(rf_step && !ph_q), .ra_i(rf_ra), .rb_i(rf_rb), .rda_o(rda), .rdb_o(rdb)
  );

  // The seed's product operands (execute phase) by step: a register-file
  // word or one of the narrow base terms (SeedOpW bits, sign-extended after
  // the selection, so that the step multiplexer is SeedOpW bits wide, not MulAW).
  localparam integer SeedOpW = (SeedEW > SeedXW) ? SeedEW : SeedXW;
  localparam [1:0] A_NAR = 2'd0, A_RDA = 2'd1, A_RDB = 2'd2;
  localparam [1:0] B_NAR = 2'd0, B_RDB = 2'd1, B_RHO = 2'd2;
  reg  [1:0]              sd_as, sd_bs;
  reg  signed [SeedOpW-1:0] sd_an, sd_bn;
  always @(*) begin
    sd_as = A_NAR; sd_bs = B_NAR;
    sd_an = {SeedOpW{1'b0}}; sd_bn = {SeedOpW{1'b0}};
    case (k_q)
      6'd0: begin sd_an = p_q; sd_bn = q_q; end
      6'd1: begin sd_an = ad_q; sd_bn = bd_q; end
      6'd3: begin sd_an = p_q; sd_bn = p_q; end
      6'd4: begin sd_as = A_RDA; sd_bs = B_RDB; end
      6'd5: begin sd_an = as_q; sd_bn = bd_q; end
      6'd6: begin sd_an = p_q; sd_bn = bs_q; end
      6'd7: begin sd_as = A_RDA; sd_bs = B_RDB; end
      6'd8: begin sd_an = as_q; sd_bn = as_q; end
      6'd9: begin sd_an = ad_q; sd_bn = ad_q; end
      6'd10: begin sd_as = A_RDA; sd_bs = B_RDB; end
      6'd11: begin sd_as = A_RDA; sd_bs = B_RDB; end
      6'd12: begin sd_an = bs_q; sd_bn = bs_q; end
      6'd13: begin sd_an = bd_q; sd_bn = bd_q; end
      6'd14: begin sd_as = A_RDA; sd_bs = B_RDB; end
      6'd15: begin sd_as = A_RDA; sd_bs = B_RDB; end
      6'd16: begin sd_an = q_q; sd_bn = q_q; end
      6'd17: begin sd_as = A_RDA; sd_bs = B_RDB; end
      6'd18: begin sd_an = q_q; sd_bn = bs_q; end
      6'd19: begin sd_an = ad_q; sd_bn = as_q; end
      6'd20: begin sd_as = A_RDA; sd_bs = B_RDB; end
      6'd24: begin sd_an = sx_q; sd_bs = B_RDB; end
      6'd25: begin sd_an = q_q; sd_bn = as_q; end
      6'd26: begin sd_as = A_RDA; sd_bs = B_RHO; end
      6'd27: begin sd_an = bd_q; sd_bn = bs_q; end
      6'd29: begin sd_as = A_RDA; sd_bn = ad_q; end
      6'd32: begin sd_an = sy_q; sd_bs = B_RHO; end
      6'd33: begin sd_as = A_RDA; sd_bs = B_RDB; end
      6'd34: begin sd_as = A_RDA; sd_bs = B_RHO; end
      6'd36: begin sd_as = A_RDB; sd_bn = bd_q; end
      6'd37: begin sd_as = A_RDA; sd_bs = B_RHO; end
      6'd40: begin sd_an = pp_q; sd_bn = pp_q; end
      6'd41: begin sd_an = cu2_q; sd_bn = cu2_q; end
      6'd42: begin sd_an = ya_q; sd_bn = ya_q; end
      6'd43: begin sd_an = yb_q; sd_bn = yb_q; end
      6'd44: begin sd_as = A_RDA; sd_bs = B_RHO; end
      default: ;
    endcase
  end

  // Operands of the shared multiplier, by state and step. Operand a is a
  // register-file word, the accumulator, or one narrow value (MaNW bits,
  // sign-extended after the selection, so the state and step multiplexers
  // are MaNW bits wide, not MulAW).
  localparam integer MaNW0 = (QCentreW + 1 > QAxisW + 1) ? QCentreW + 1 : QAxisW + 1;
  localparam integer MaNW1 = (SeedOpW > OffsetW + 1) ? SeedOpW : OffsetW + 1;
  localparam integer MaNW2 = (MaNW0 > MaNW1) ? MaNW0 : MaNW1;
  localparam integer MaNW = (MaNW2 > RW + 1) ? MaNW2 : RW + 1;
  localparam [1:0] MA_N = 2'd0, MA_RDA = 2'd1, MA_RDB = 2'd2, MA_ACC = 2'd3;
  reg  [1:0]             ma_ws;
  reg  signed [MaNW-1:0] ma_n;
  // The anchor move's B.o - o of bridge 1 (S_DLT step 0) or 2 (step 1), one subtractor.
  wire signed [OffsetW:0] dlt_d = k_q[0] ? $signed(b_o2_i) - $signed(o2_o) : $signed(b_o1_i) - $signed(o1_o);
  always @(*) begin
    ma_ws = MA_N;
    ma_n = {MaNW{1'b0}};
    mb = {MulBW{1'b0}};
    case (st_q)
      S_EST: case (k_q)
        6'd0: begin ma_n = cu_q; mb = $signed({1'b0, wt_q}); end
        6'd1: begin ma_n = cv_q; mb = $signed({1'b0, wt1_q}); end
        6'd2: begin ma_n = $signed({1'b0, s1_q}); mb = $signed({1'b0, wt_q}); end
        6'd3: begin ma_ws = MA_ACC; mb = $signed({1'b0, wt_q}); end
        6'd4: begin ma_n = $signed({1'b0, s2_q}); mb = $signed({1'b0, wt1_q}); end
        6'd5: begin ma_ws = MA_ACC; mb = $signed({1'b0, wt1_q}); end
        default: ;
      endcase
      // The seed's products, in its execute phase (ph_q).
      S_SEED: begin
        ma_ws = (sd_as == A_RDA) ? MA_RDA : (sd_as == A_RDB) ? MA_RDB : MA_N;
        ma_n = sd_an;
        mb = (sd_bs == B_RDB) ? rdb : (sd_bs == B_RHO) ? $signed({1'b0, rho_q}) : sd_bn;
      end
      S_DLT: if (k_q[5:1] == 5'd0) begin
        ma_n = dlt_d; mb = $signed({1'b0, k_q[0] ? b_g2_i : b_g1_i});
      end
      S_LVL0: case (k_q)
        6'd0: begin ma_n = de1; mb = de1; end
        6'd1: begin ma_n = de2; mb = de2; end
        6'd2: begin ma_n = $signed({1'b0, wr_q}); mb = $signed({1'b0, ncnt_q}); end
        default: ;
      endcase
      default: ;
    endcase
  end
  always @(*) begin
    case (ma_ws)
      MA_RDA:  ma = rda;
      MA_RDB:  ma = rdb;
      MA_ACC:  ma = acc_q;
      default: ma = ma_n;
    endcase
  end

  // The use of the window and the tracking update (model: gears::use_of,
  // solver step 4), from the levels and the estimate.
  wire [3:0] tshift_w = bitlen8({1'b0, b_trk_i} + 9'd1);
  wire [3:0] tshift = (tshift_w > SmoothShift[3:0]) ? SmoothShift[3:0] : tshift_w;
  wire [3:0] mshift_w = bitlen8({1'b0, b_trk_i});
  // The tracking's shifts are below bounds the configuration gives (shv_d,
  // jv_d below: shv <= ShvMax, jv <= JvMax; the gains a <= shv, b <= jv), so
  // they are kept and shifted by on the bits of their bounds: the
  // round-shift's s <= JvMax + 1, the ramps' n << s with s <= JvMax, the
  // mean's mshift <= SmoothShift.
  localparam integer ShvMax = (SmoothShift > 1) ? SmoothShift : 1;
  localparam integer JvMax = (DriftShift > ShvMax + 2) ? DriftShift : ShvMax + 2;
  localparam integer ShvW = $clog2(ShvMax + 1);
  localparam integer JvW = $clog2(JvMax + 1);
  localparam integer TrkSW = $clog2(JvMax + 2);
  localparam integer MsW = (SmoothShift > 0) ? $clog2(SmoothShift + 1) : 1;
  wire [MsW-1:0] mshift = (mshift_w > SmoothShift[3:0]) ? SmoothShift[3:0] : mshift_w;
  wire use_whole = (gear_q == G_SEED) || ((gear_q == G_REFINE) && (dlvl_q < RefineTol[4:0]) && ({1'b0, dlvl_q} > {1'b0, b_lvl_i} + 6'd1));
  wire use_reacq = (gear_q == G_TRACK) && (dlvl_q < ReacqTol[4:0]);
  // The tracking arithmetic (model: solver step 4, drift::Detector): one
  // shared round-shift and adder, one term a clock in S_TRK, on TrkW bits,
  // which hold every sum exactly: B.o + two round-shifts of nu (< 2^(OffsetW+2)),
  // B.a + a round-shift of e - B.a + round_shr(v, DriftShift) (< 2^(RW+1) +
  // 2^(DriftAW-1)), B.v + e - W.a and B.v + a signed quotient (< 2^(DriftAW-1) +
  // 2^RW, < 2^(DriftOW-1) + 2^(DivQW+1)).
  localparam integer TrkDiffW = (RW + 2 > OffsetW + 2) ? RW + 2 : OffsetW + 2;
  localparam integer TrkW0 = (TrkDiffW > DriftAW) ? TrkDiffW : DriftAW;
  localparam integer TrkW1 = (DriftOW > DivQW + 2) ? DriftOW : DivQW + 2;
  localparam integer TrkW = ((TrkW0 > TrkW1) ? TrkW0 : TrkW1) + 2;
  // Round half up, then drop s bits, s a variable (model: arith::round_shr),
  // on the TrkDiffW bits of a difference: ((x >>> (s - 1)) + 1) >>> 1, the
  // same integer as (x + 2^(s-1)) >>> s, with one variable shift.
  function automatic signed [TrkDiffW-1:0] rsn(input signed [TrkDiffW-1:0] x, input [TrkSW-1:0] s);
    reg signed [TrkDiffW:0] y;
    begin
      y = $signed({x[TrkDiffW-1], x}) >>> (s - 1'b1);
      y = y + $signed({{TrkDiffW{1'b0}}, 1'b1});
      rsn = (s == '0) ? x : y[TrkDiffW:1];
    end
  endfunction
  // Saturate to a signed register of `bits` bits (zero without a drift loop).
  function automatic signed [TrkW-1:0] vsat(input signed [TrkW-1:0] x, input integer bits);
    reg signed [TrkW-1:0] maxv;
    reg hi_any, hi_all;
    integer i;
    begin
      maxv = ($signed({{(TrkW - 1){1'b0}}, 1'b1}) <<< (bits - 1)) - 1;
      hi_any = 1'b0;
      hi_all = 1'b1;
      for (i = 0; i < TrkW - 1; i = i + 1) if (i >= bits - 1) begin
        hi_any = hi_any | x[i];
        hi_all = hi_all & x[i];
      end
      if (DriftShift == 0) vsat = {TrkW{1'b0}};
      else if (!x[TrkW-1] && hi_any) vsat = maxv;
      else if (x[TrkW-1] && !hi_all) vsat = ~maxv;
      else vsat = x;
    end
  endfunction
  function automatic signed [TrkW-1:0] sx_o(input signed [OffsetW-1:0] x);
    sx_o = {{(TrkW - OffsetW){x[OffsetW-1]}}, x};
  endfunction
  function automatic signed [TrkW-1:0] sx_r(input [RW-1:0] x);
    sx_r = $signed({{(TrkW - RW){1'b0}}, x});
  endfunction
  // Saturate a TrkW-bit sum to the offset and amplitude registers.
  wire signed [OffsetW-1:0] tsat_o;
  wire        [RW-1:0]      tsat_r;
  // The window's shifts, registered in S_CHECK from the latched n and
  // tracked count (off the tracking update's critical path).
  reg [ShvW-1:0] shv;
  reg [JvW-1:0]  jv;

  // The per-tick shifts of a window of n ticks (model: drift::Shifts):
  // l = round(log2 n), sh = max(1, tshift - l), j = max(DriftShift - l, max(1, SmoothShift - l) + 2).
  function automatic [3:0] rlog2(input [8:0] n);
    integer i;
    reg [3:0] m;
    reg [8:0] t;  // ceil(sqrt(2) * 2^m): n^2 >= 2^(2m+1) iff n >= t
    begin
      m = 4'd0;
      for (i = 0; i < 9; i = i + 1) if (n[i]) m = i[3:0];
      case (m)
        4'd0: t = 9'd2; 4'd1: t = 9'd3; 4'd2: t = 9'd6; 4'd3: t = 9'd12; 4'd4: t = 9'd23;
        4'd5: t = 9'd46; 4'd6: t = 9'd91; 4'd7: t = 9'd182; default: t = 9'd363;
      endcase
      rlog2 = (n <= 9'd1) ? 4'd0 : ((n >= t) ? m + 4'd1 : m);
    end
  endfunction
  wire [4:0] ll = {1'b0, rlog2(n_q)};
  wire [ShvW-1:0] shv_d = ({1'b0, tshift} > ll + 5'd1) ? {1'b0, tshift} - ll : 5'd1;
  wire [4:0] jfl = ((SmoothShift[4:0] > ll + 5'd1) ? SmoothShift[4:0] - ll : 5'd1) + 5'd2;
  wire [4:0] jdr = (DriftShift[4:0] > ll) ? DriftShift[4:0] - ll : 5'd0;
  wire [JvW-1:0] jv_d = (jdr > jfl) ? jdr : jfl;

  // The offsets' drift detectors (model: drift::Detector::step): state
  // {k[4:0], run[3:0], sign[1:0]}, sign 01 +, 11 -, 00 none; returned with
  // the alpha-beta shifts of the new k above it, {ab(k), state}, from the
  // one table lookup the step makes: the new k is 0, DetectK0 (a start) or
  // the looked-up k + 1, and the first two are constants of the table.
  localparam [9:0] AbZero = AbTable[0 +: 10];
  localparam [9:0] AbStart = AbTable[DetectK0*10 +: 10];
  // AbTable's entry k, by a compare each (a ROM of k): a variable part
  // select, AbTable[k*10 +: 10], is built as a shifter over the whole table.
  function automatic [9:0] ab_of(input [5:0] k);
    integer i;
    begin
      ab_of = AbZero;
      for (i = 0; i < DetectMaxK + 2; i = i + 1) if (k == i[5:0]) ab_of = AbTable[i*10 +: 10];
    end
  endfunction
  function automatic [DetectW+9:0] detect(input [DetectW-1:0] d, input [4:0] lev, input pos, input [4:0] noise);
    reg above;
    reg [1:0] sg, sgn;
    reg [3:0] run;
    reg [5:0] k;
    reg [9:0] ab, abk;
    begin
      above = ({1'b0, lev} + DetectMargin[5:0] <= {1'b0, noise}) && (lev <= DetectFloor[4:0]);
      sg = pos ? 2'b01 : 2'b11;
      if (above && sg == d[1:0]) begin
        sgn = sg; run = (d[5:2] == 4'd15) ? 4'd15 : d[5:2] + 4'd1;
      end else if (above) begin
        sgn = sg; run = 4'd1;
      end else begin
        sgn = 2'b00; run = 4'd0;
      end
      k = 6'd0;
      ab = AbZero;
      abk = AbZero;
      if (d[10:6] != 5'd0) begin
        k = {1'b0, d[10:6]} + 6'd1;
        ab = ab_of(k);
        abk = ab;
        if (k > DetectMaxK[5:0] || DriftShift == 0 || (ab[4:0] >= jv && ab[9:5] >= shv)) begin
          k = 6'd0; abk = AbZero;
        end
      end
      if (k == 6'd0 && d[10:6] == 5'd0 && {2'b00, run} >= DetectRun[5:0] && DriftShift != 0) begin
        k = DetectK0[5:0]; run = 4'd0; abk = AbStart;
      end
      detect = {abk, k[4:0], run, sgn};
    end
  endfunction
  wire signed [OffsetW:0] nu1 = $signed(eo1_q) - $signed(b_o1_i);
  wire signed [OffsetW:0] nu2 = $signed(eo2_q) - $signed(b_o2_i);
  wire signed [OffsetW:0] de1 = $signed(eo1_q) - $signed(wo1_q);
  wire signed [OffsetW:0] de2 = $signed(eo2_q) - $signed(wo2_q);
  // x > 0 and x <= 0 (here and in the seed's tests) as the sign and a zero
  // test: Yosys builds a compare with 0 as a full-width subtractor (at 89
  // bits 122 LUT4 and 88 carries, against about 31 LUT4 for these).
  wire de1_pos = !de1[OffsetW] && de1 != '0, de2_pos = !de2[OffsetW] && de2 != '0;
  // The tracking update (S_TRK, step k = k_q):
  //   k 0/1: bridge 1/2's detector state det, its gains a = min(alpha, sh)
  //          and b = min(beta, j), and v = sat(B.v + e.a - W.a);
  //   then six terms t = k - 2 through three register stages, one term a clock:
  //   k = t + 2: r = round_shr(x, s) and the term's base,
  //   k = t + 3: acc = (second offset term ? acc : base) + r (0 unengaged),
  //   k 5/7/8/9: o1/o2/a1/a2 = sat(acc), acc after terms 1/3/4/5.
  //   t 0/2 (bridge 1/2): x = nu, s = engaged ? a : sh, base B.o;
  //   t 1/3:              x = nu, s = b + 1, added to acc (only engaged);
  //   t 4/5:              x = e.a - B.a, s = sh, base B.a + round_shr(v, DriftShift);
  //   nu = e.o - B.o has OffsetW + 1 bits (<= TrkDiffW).
  wire       trk_b2 = (k_q[3:0] == 4'd1) || (k_q[3:0] == 4'd4) || (k_q[3:0] == 4'd5) || (k_q[3:0] == 4'd7);
  wire [3:0] trm = k_q[3:0] - 4'd2;  // the term entering the first stage
  wire       trm_b = (trm == 4'd1) || (trm == 4'd3);  // a second offset term
  wire       trm_a = (trm == 4'd4) || (trm == 4'd5);  // an amplitude term
  // One detector for both bridges: the bridge's inputs are selected first.
  wire [DetectW+9:0] dnab = detect(trk_b2 ? b_det2_i : b_det1_i, trk_b2 ? e2lvl_q : e1lvl_q, trk_b2 ? de2_pos : de1_pos, nlvl_q);
  wire [DetectW-1:0] dn = dnab[DetectW-1:0];
  wire [9:0] ab_n = dnab[DetectW+9:DetectW];  // AbTable[dn's k]
  wire [ShvW-1:0] ga_n = (ab_n[9:5] < shv) ? ab_n[9:5] : shv;
  wire [JvW-1:0]  gb_n = (ab_n[4:0] < jv) ? ab_n[4:0] : jv;
  reg  [ShvW-1:0] ga1_q, ga2_q;
  reg  [JvW-1:0]  gb1_q, gb2_q;
  wire eng1 = det1_o[10:6] != 5'd0;
  wire eng2 = det2_o[10:6] != 5'd0;
  wire                 eng_t = trk_b2 ? eng2 : eng1;
  wire signed [OffsetW:0]  nu_t = trk_b2 ? nu2 : nu1;
  // The bridge's operands are selected first, then one adder for both.
  wire        [RW-1:0] ea_t = trk_b2 ? ea2_q : ea1_q;
  wire signed [RW+1:0] da_t = $signed({2'b00, ea_t}) - $signed({2'b00, trk_b2 ? b_a2_i : b_a1_i});
  wire signed [TrkDiffW-1:0] tx_t = trm_a ? {{(TrkDiffW - RW - 2){da_t[RW+1]}}, da_t} : {{(TrkDiffW - OffsetW - 1){nu_t[OffsetW]}}, nu_t};
  wire [TrkSW-1:0] ts_t = trm_b ? {1'b0, trk_b2 ? gb2_q : gb1_q} + 1'b1
                        : (!trm_a && eng_t) ? (trk_b2 ? ga2_q : ga1_q) : shv;
  wire signed [TrkW-1:0] v_t = trk_b2 ? $signed(v4_o) : $signed(v3_o);
  wire signed [TrkW-1:0] dv_t = (DriftShift == 0) ? $signed({TrkW{1'b0}})
                            : (v_t + ($signed({{(TrkW - 1){1'b0}}, 1'b1}) <<< (DriftShift - 1))) >>> DriftShift;
  reg  signed [TrkDiffW-1:0] tr_q;   // stage 1: the round-shifted term
  reg  signed [TrkW-1:0]   tb_q;   // stage 1: its base
  reg                    tacc1_q, tz_q;  // stage 1: add to acc; the term is zero
  reg  signed [TrkW-1:0]   tacc_q;  // stage 2
  round_sat_shr #(.InW(TrkW), .Shift(0), .OutW(OffsetW)) u_tsat_o (.x_i(tacc_q), .y_o(tsat_o));
  round_sat_shr #(.InW(TrkW), .Shift(0), .OutW(RW), .OutSigned(0)) u_tsat_r (.x_i(tacc_q), .y_o(tsat_r));
  wire signed [TrkW-1:0] tsum = (tacc1_q ? tacc_q : tb_q) + (tz_q ? {TrkW{1'b0}} : {{(TrkW - TrkDiffW){tr_q[TrkDiffW-1]}}, tr_q});
  wire signed [DriftAW-1:0] bv_t = trk_b2 ? b_v4_i : b_v3_i;
  wire signed [TrkW-1:0] nv_t = vsat($signed({{(TrkW - DriftAW){bv_t[DriftAW-1]}}, bv_t}) + sx_r(ea_t) - sx_r(trk_b2 ? wa2_q : wa1_q), DriftAW);
  // The ramp divisions: |num| * 2^RampFrac / (n * 2^s), num = nu engaged, e slow;
  // S_RP1 ends bridge 1's and S_RP2 bridge 2's.
  wire signed [OffsetW:0] rn1 = eng1 ? nu1 : de1, rn2 = eng2 ? nu2 : de2;
  wire [JvW-1:0] rs1 = eng1 ? gb1_q : jv, rs2 = eng2 ? gb2_q : jv;
  // The ramps' denominator n * 2^s (S_DLT: bridge 1's s, S_RP1: bridge 2's) on
  // one shifter of the 9 + 31 bits it can reach.
  wire [JvW-1:0] rs_t = (st_q == S_RP1) ? rs2 : rs1;
  wire [39:0] rden = {31'b0, n_q} << rs_t;
  // |num| of the ramp being started (S_DLT: bridge 1's, S_RP1: bridge 2's), one (x ^ s) + s.
  wire signed [OffsetW:0] rn_t = (st_q == S_RP1) ? rn2 : rn1;
  wire [OffsetW:0] ra_t = (rn_t ^ {(OffsetW + 1){rn_t[OffsetW]}}) + {{OffsetW{1'b0}}, rn_t[OffsetW]};
  wire rneg = (st_q == S_RP2) ? rn2[OffsetW] : rn1[OffsetW];
  wire signed [TrkW-1:0] rq_s = ({{(TrkW - DivQW - 1){1'b0}}, rq} ^ {TrkW{rneg}}) + {{(TrkW - 1){1'b0}}, rneg};
  wire signed [TrkW-1:0] rv = vsat(((st_q == S_RP2) ? $signed(b_v2_i) : $signed(b_v1_i)) + rq_s, DriftOW);
  // round_shr(product, GainShift + EstDrop) mod 2^PointW needs the product's
  // low GainShift + EstDrop + PointW bits only.
  localparam integer DmoveInW = GainShift + EstDrop + PointW;
  wire [PointW:0] dmove;
  round_sat_shr #(.InW(DmoveInW), .Shift(GainShift + EstDrop), .OutW(PointW + 1)) u_dmove (.x_i(mp[DmoveInW-1:0]), .y_o(dmove));
  wire [RW+1:0] rsum = {2'b00, a1_o} + {2'b00, a2_o} + 1;
  // The running mean of the levels: m + ((8*dev - m) >>> k).
  wire signed [9:0] mdiff = $signed({2'b00, dlvl_q, 3'b000}) - $signed({2'b00, b_mlv_i});
  wire signed [9:0] mnew = $signed({2'b00, b_mlv_i}) + (mdiff >>> mshift);
  wire [4:0] need = (nlvl_q < ConvTol[4:0]) ? nlvl_q : ConvTol[4:0];

  // The divider's operands for a quotient of qb bits (model: div_u's
  // remainder num >> qb and the bits below it): num >> qb and whether it
  // reaches 2^DivDenW (an overflow whatever den), and the low qb bits of num
  // left-aligned in DivQW bits (shifted in MSB first). qb is a constant at
  // every call, so the shifts are wiring.
  function automatic [DivDenW+DivQW:0] dsplit(input [DivNumW-1:0] num, input [6:0] qb);
    reg [DivNumW-1:0] hi;
    reg [DivQW-1:0] lo;
    begin
      hi = num >> qb;
      lo = num << (DivQW - qb);
      dsplit = {|(hi >> DivDenW), hi[DivDenW-1:0], lo};
    end
  endfunction

  // The divider's calls by operand class: the calls of a class share their
  // numerator's and denominator's sources (bridge 1's or 2's value selected
  // first, by the state) and their shifts, so that each operand register
  // has one multiplexer input a class, not one a call site:
  //   D_CEN   S_CHECK, S_CU: |N1|, |N2| * 2^(DivFrac+1) / d, QCentreW bits;
  //   D_AXIS  S_CV, S_S1:    n7 / d7, n8 / d8, * 2^(AxisFrac+1), QAxisW;
  //   D_RHO   seed step 23:  acc * 2^(RH+1) / t3 (word b), QRhoW;
  //   D_OFF1  seed step 31:  |acc| * 2^(OffsetFrac+1) / (word b << RH+1), OffsetW;
  //   D_OFF2  seed step 38:  |acc| * 2^(OffsetFrac+1) / (word b << 1), OffsetW;
  //   D_SA    seed step 45:  A1^2 * 2^(RH+1) / rho, RW;
  //   D_RAMP  S_DLT, S_RP1:  |num1|, |num2| * 2^(RampFrac+1) / (n << s), DriftOW;
  //   D_RATIO S_R, S_G1:     A1^2, A2^2 * 2^(2 TFrac+1) / R, QRatioW (R = rsum / 2
  //                          in both: a1, a2 do not change in between);
  //   D_ONE   S_R1, S_R2:    2^(TFrac+GainFrac+1) / t, QGainW.
  localparam [3:0] D_CEN = 4'd0, D_AXIS = 4'd1, D_RHO = 4'd2, D_OFF1 = 4'd3, D_OFF2 = 4'd4, D_SA = 4'd5,
                   D_RAMP = 4'd6, D_RATIO = 4'd7, D_ONE = 4'd8;
  reg [3:0] dcls;
  always @(*) begin
    case (st_q)
      S_CHECK, S_CU: dcls = D_CEN;
      S_CV, S_S1:    dcls = D_AXIS;
      S_DLT, S_RP1:  dcls = D_RAMP;
      S_R, S_G1:     dcls = D_RATIO;
      S_R1, S_R2:    dcls = D_ONE;
      default:       dcls = (k_q == 6'd23) ? D_RHO : (k_q == 6'd31) ? D_OFF1 : (k_q == 6'd38) ? D_OFF2 : D_SA;
    endcase
  end
  // |N1| (S_CHECK's call) or |N2| (S_CU's): N selected first, one (x ^ s) + s.
  reg signed [AccTriNumW-1:0] tn1_q, tn2_q;  // N1, N2: the triple sums
  reg        [AccTriDenW-1:0] d_q;
  reg signed [AccPairNumW-1:0] n7_q, n8_q;
  reg        [AccPairDenW-1:0] d7_q, d8_q;
  always @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      {tn1_q, tn2_q, d_q, n7_q, n8_q, d7_q, d8_q} <= '0;
    end else if (st_q == S_IDLE && start_i) begin
      {tn1_q, tn2_q, d_q} <= {tri_num1_i, tri_num2_i, tri_den_i};
      {n7_q, n8_q, d7_q, d8_q} <= {pair_num7_i, pair_num8_i, pair_den7_i, pair_den8_i};
    end
  end
  wire [AccTriNumW-1:0]  n_t = (st_q == S_CU) ? tn2_q : tn1_q;
  wire [AccPairNumW-1:0] n78_t = (st_q == S_S1) ? n8_q : n7_q;
  wire [AccTriDenW-1:0]  dt_t = d_q;
  wire [AccPairDenW-1:0] d78_t = (st_q == S_S1) ? d8_q : d7_q;
  wire [AccTriNumW-1:0]  an_t = (n_t ^ {AccTriNumW{n_t[AccTriNumW-1]}}) + {{(AccTriNumW - 1){1'b0}}, n_t[AccTriNumW-1]};
  wire [RW-1:0]          a12_t = (st_q == S_G1) ? a2_o : a1_o;
  reg  [DivDenW+DivQW:0] dc_split;  // {ovf, hi, lo} of the class's numerator
  reg  [6:0]             dc_qb;     // the rounded quotient's bits
  reg  [DivDenW-1:0]     dc_den;
  always @(*) begin
    case (dcls)
      D_CEN: begin
        dc_split = dsplit({{(DivNumW - AccTriNumW){1'b0}}, an_t} << (DivFrac + 1), QCentreW[6:0] + 7'd1);
        dc_qb = QCentreW[6:0]; dc_den = {{(DivDenW - AccTriDenW){1'b0}}, dt_t};
      end
      D_AXIS: begin
        dc_split = dsplit({{(DivNumW - AccPairNumW){1'b0}}, n78_t} << (AxisFrac + 1), QAxisW[6:0] + 7'd1);
        dc_qb = QAxisW[6:0]; dc_den = {{(DivDenW - AccPairDenW){1'b0}}, d78_t};
      end
      D_RHO: begin
        dc_split = dsplit({{(DivNumW - SeedMW){1'b0}}, acc_q[SeedMW-1:0]} << (SeedRhoFrac + 1), QRhoW[6:0] + 7'd1);
        dc_qb = QRhoW[6:0]; dc_den = {{(DivDenW - SeedMW){1'b0}}, rdb[SeedMW-1:0]};
      end
      D_OFF1, D_OFF2: begin
        dc_split = dsplit({{(DivNumW - SeedNW){1'b0}}, ann} << (OffsetFrac + 1), OffsetW[6:0] + 7'd1);
        dc_qb = OffsetW[6:0];
        dc_den = {{(DivDenW - SeedMW){1'b0}}, rdb[SeedMW-1:0]} << ((dcls == D_OFF1) ? (SeedRhoFrac + 1) : 1);
      end
      D_SA: begin
        dc_split = dsplit({{(DivNumW - RW){1'b0}}, ea1_q} << (SeedRhoFrac + 1), RW[6:0] + 7'd1);
        dc_qb = RW[6:0]; dc_den = {{(DivDenW - QRhoW){1'b0}}, rho_q};
      end
      D_RAMP: begin
        dc_split = dsplit({{(DivNumW - OffsetW - 1){1'b0}}, ra_t} << (RampFrac + 1), DriftOW[6:0] + 7'd1);
        dc_qb = DriftOW[6:0]; dc_den = rden;
      end
      D_RATIO: begin
        dc_split = dsplit({{(DivNumW - RW - 2 * TFrac - 1){1'b0}}, a12_t, {(2 * TFrac + 1){1'b0}}}, QRatioW[6:0] + 7'd1);
        dc_qb = QRatioW[6:0]; dc_den = {{(DivDenW - RW){1'b0}}, rsum[RW:1]};
      end
      default: begin  // D_ONE
        dc_split = dsplit({{(DivNumW - TFrac - GainFrac - 2){1'b0}}, 1'b1, {(TFrac + GainFrac + 1){1'b0}}}, QGainW[6:0] + 7'd1);
        dc_qb = QGainW[6:0]; dc_den = {{(DivDenW - SqrtW){1'b0}}, sq_root};
      end
    endcase
  end

  // The operand registers follow the class of the state (dcls) in every
  // clock but the division's (S_WAIT, where they hold, as the divider needs
  // den and the rounding qbits until done_o): a call leaves its operands
  // there at its edge. They have no input from the FSM's case, which gave
  // each of them one multiplexer input a call site (the same value at
  // every one; ABC had merged most of them: this form saves 26 LUT4).
  always @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      dv_hov <= 1'b0; dv_hi <= '0; dv_lo <= '0; dv_den <= '0;
      dv_qbits <= {{(DivBitsW - 1){1'b0}}, 1'b1}; rq_bits <= 7'd1;
    end else if (st_q != S_WAIT) begin
      {dv_hov, dv_hi, dv_lo} <= dc_split;
      dv_den <= dc_den;
      dv_qbits <= dc_qb[DivBitsW-1:0] + 1'b1; rq_bits <= dc_qb;
    end
  end

  // Starts the divider on the operands above (the class's, dcls) for a
  // rounded quotient of dc_qb bits; the FSM waits and resumes at ret.
  task automatic divide(input [4:0] ret);
    begin
      dv_start <= 1'b1;
      ret_q <= ret; st_q <= S_WAIT;
    end
  endtask

  // Ends the window without new factors (nocov: it lacked coverage).
  task automatic reject(input nocov);
    begin
      update_o <= 1'b0; reject_o <= 1'b1; nocov_o <= nocov; done_o <= 1'b1; st_q <= S_IDLE;
    end
  endtask

  always @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      st_q <= S_IDLE; ret_q <= S_IDLE; k_q <= 6'd0; shv <= '0; jv <= '0;
      done_o <= 1'b0; update_o <= 1'b0; reject_o <= 1'b0; nocov_o <= 1'b0; next_o <= G_SEED; conv_o <= 1'b0;
      o1_o <= '0; o2_o <= '0; g1_o <= '0; g2_o <= '0; t_o <= '0; t1_o <= '0; a1_o <= '0; a2_o <= '0; r_o <= '0;
      v1_o <= '0; v2_o <= '0; v3_o <= '0; v4_o <= '0; lvl_o <= '0; trk_o <= '0; mlv_o <= '0;
      det1_o <= '0; det2_o <= '0; dx_o <= '0; dy_o <= '0; tacc_q <= '0;
      tr_q <= '0; tb_q <= '0; tacc1_q <= 1'b0; tz_q <= 1'b0; ga1_q <= '0; gb1_q <= '0; ga2_q <= '0; gb2_q <= '0;
      n_q <= '0;
      e1run_q <= 1'b0; e2run_q <= 1'b0; e1lvl_q <= '0; e2lvl_q <= '0;
      tn1s_q <= 1'b0; tn2s_q <= 1'b0; sbad_q <= 1'b0;
      evld_q <= '0; nsum_q <= '0; ncnt_q <= '0;
      wo1_q <= '0; wo2_q <= '0; wt_q <= '0; wt1_q <= '0;
      wa1_q <= '0; wa2_q <= '0; wr_q <= '0;
      gear_q <= G_SEED; cov_q <= 1'b0; fail_q <= 1'b0;
      cu_q <= '0; cv_q <= '0; s1_q <= '0; s2_q <= '0; eo1_q <= '0; eo2_q <= '0; ea1_q <= '0; ea2_q <= '0;
      sx_q <= '0; sy_q <= '0; p_q <= '0; q_q <= '0; ad_q <= '0; as_q <= '0; bd_q <= '0; bs_q <= '0;
      acc_q <= '0; ph_q <= 1'b0; rho_q <= '0;
      cu2_q <= '0; cv2_q <= '0; pp_q <= '0; ya_q <= '0; yb_q <= '0;
      d2a_q <= '0; d2b_q <= '0; lim_q <= '0; dab_q <= '0; nr_q <= '0;
      drun_q <= 1'b0; nrun_q <= 1'b0; dlvl_q <= '0; nlvl_q <= '0; use_q <= '0;
      dv_start <= 1'b0; rq <= '0; rq_fail <= 1'b0;
      sq_start <= 1'b0;
    end else begin
      done_o <= 1'b0;
      dv_start <= 1'b0;
      sq_start <= 1'b0;
      case (st_q)
        S_IDLE: if (start_i) begin
          tn1s_q <= tri_num1_i[AccTriNumW-1]; tn2s_q <= tri_num2_i[AccTriNumW-1];
          // The estimator's sums are unusable (tested here, off S_CHECK's path).
          sbad_q <= tri_den_i == '0 || pair_den7_i == '0 || pair_den8_i == '0 || pair_num7_i[AccPairNumW-1] || pair_num7_i == '0 || pair_num8_i[AccPairNumW-1] || pair_num8_i == '0;
          // The seed's base terms from the extremes (used only by gear Seed;
          // the extremes themselves are not kept: step 40's 2*ey1 - sy and
          // 2*ey3 - sy are as + ad and as - ad).
          sx_q <= ex13;
          sy_q <= ey24;
          p_q <= $signed(ex1_i) - $signed(ex3_i);
          q_q <= $signed(ey2_i) - $signed(ey4_i);
          ad_q <= $signed(ey1_i) - $signed(ey3_i);
          as_q <= ey13 - ey24;
          bd_q <= $signed(ex2_i) - $signed(ex4_i);
          bs_q <= ex24 - ex13;
          evld_q <= evld_i;
          nsum_q <= nsum_i; ncnt_q <= ncnt_i;
          wo1_q <= w_o1_i; wo2_q <= w_o2_i; wt_q <= w_t_i; wt1_q <= w_t1_i;
          wa1_q <= w_a1_i; wa2_q <= w_a2_i; wr_q <= w_r_i;
          n_q <= n_i;
          gear_q <= gear_i; cov_q <= covered_i; fail_q <= 1'b0;
          st_q <= S_CHECK;
        end
        S_WAIT: if (dv_done) st_q <= S_RND;
        S_RND: begin
          rq <= rq_fail_d ? rq_ones : rq_half;
          rq_fail <= rq_fail_d;
          st_q <= ret_q;
        end
        S_CHECK: begin
          shv <= shv_d;
          jv <= jv_d;
          k_q <= 6'd0;
          if (!cov_q) begin
            reject(1'b1);
          end else if (gear_q == G_SEED) begin
            if (evld_q != 4'b1111) begin
              reject(1'b0);
            end else begin
              st_q <= S_SEED;
            end
          end else if (sbad_q) begin
            reject(1'b0);
          end else begin
            divide(S_CU);
          end
        end
        S_CU: begin
          cu_q <= rq_c;
          fail_q <= fail_q | rq_fail;
          divide(S_CV);
        end
        S_CV: begin
          cv_q <= rq_c;
          fail_q <= fail_q | rq_fail;
          divide(S_S1);
        end
        S_S1: begin
          s1_q <= rq[QAxisW-1:0];
          fail_q <= fail_q | rq_fail | (rq == '0);
          divide(S_S2);
        end
        S_S2: begin
          s2_q <= rq[QAxisW-1:0];
          if (fail_q | rq_fail | (rq == '0)) begin
            reject(1'b0);
          end else begin
            k_q <= 6'd0; st_q <= S_EST;
          end
        end
        // Absolute estimates through W: o = sat(W.o + round_shift(c*W.t, ShiftOffset)), a^2 = sat_u(round_shift(s*W.t^2, ShiftA2)).
        S_EST: begin
          k_q <= k_q + 6'd1;
          case (k_q)
            6'd0: eo1_q <= est_o;
            6'd1: eo2_q <= est_o;
            6'd2: acc_q <= mpn;
            6'd3: ea1_q <= est_a;
            6'd4: acc_q <= mpn;
            6'd5: begin ea2_q <= est_a; k_q <= 6'd0; st_q <= S_LVL0; end
            default: ;
          endcase
        end
        // The seed: the conic through the four extreme samples (model:
        // fxp::extremes::seed); the register file's steps are above, the
        // tests, divisions and the base-term registers here.
        S_SEED: if (!ph_q) begin
          ph_q <= 1'b1;
        end else begin
          ph_q <= 1'b0;
          k_q <= k_q + 6'd1;
          if (acc_ld_q) acc_q <= alu;
          case (k_q)
            6'd3: if (p_q[SeedXW-1] || p_q == '0 || q_q[SeedXW-1] || q_q == '0 || rdb[SeedNW-1] || rdb == '0) reject(1'b0);
            6'd23: begin
              if (acc_q[SeedNW-1] || acc_q == '0 || rdb[SeedNW-1] || rdb == '0) begin
                reject(1'b0);
              end else begin
                divide(S_SEED);
              end
            end
            6'd24: begin
              rho_q <= rq[QRhoW-1:0];
              if (rq_fail || rq == '0) begin
                reject(1'b0);
              end
            end
            6'd31: begin
              divide(S_SEED);
            end
            6'd32: begin
              eo1_q <= seed_o;
              fail_q <= rq_fail;
            end
            6'd38: begin
              divide(S_SEED);
            end
            6'd39: begin
              if (fail_q || rq_fail) begin
                reject(1'b0);
              end
              eo2_q <= seed_o;
              cu2_q <= ($signed(eo1_q) <<< 1) - ($signed(sx_q) <<< OffsetFrac);
              cv2_q <= ($signed(seed_o) <<< 1)
                     - ($signed(sy_q) <<< OffsetFrac);
              pp_q <= $signed(p_q) <<< OffsetFrac;
            end
            6'd40: begin
              ya_q <= (($signed(as_q) + $signed(ad_q)) <<< OffsetFrac) - cv2_q;  // 2*ey1 - sy
              yb_q <= (($signed(as_q) - $signed(ad_q)) <<< OffsetFrac) - cv2_q;  // 2*ey3 - sy
            end
            6'd44: begin
              ea1_q <= seed_a;
            end
            6'd45: begin
              if (ea1_q == '0) begin
                reject(1'b0);
              end else begin
                divide(S_SEED);
              end
            end
            6'd46: begin
              ea2_q <= rq[RW-1:0];
              if (rq_fail || rq == '0) begin
                reject(1'b0);
              end else begin
                k_q <= 6'd0; st_q <= S_LVL0;
              end
            end
            default: ;
          endcase
        end
        // The levels: squared offset deviations and the noise bound, then one n a clock.
        S_LVL0: begin
          k_q <= k_q + 6'd1;
          case (k_q)
            6'd0: d2a_q <= mp[LvlOffW-1:0];
            6'd1: d2b_q <= mp[LvlOffW-1:0];
            6'd2: begin
              nr_q <= nr_init >> (1 + RFrac);
              lim_q <= ({{(LvlOffW - RW){1'b0}}, wr_q} << (2 * OffsetFrac)) >> (RFrac + 2);
              dab_q <= wr_q;  // floor(2*W.r / 2^1)
              drun_q <= 1'b1;
              e1run_q <= 1'b1;
              e2run_q <= 1'b1;
              nrun_q <= (ncnt_q != '0);
              dlvl_q <= 5'd0;
              e1lvl_q <= 5'd0;
              e2lvl_q <= 5'd0;
              nlvl_q <= (ncnt_q == '0) ? 5'd31 : 5'd0;
              k_q <= 6'd1;
              st_q <= S_LVL;
            end
            default: ;
          endcase
        end
        S_LVL: begin
          if (drun_q && d2a_q <= lim_q && d2b_q <= lim_q && da1_le && da2_le)
            dlvl_q <= k_q[4:0];
          else drun_q <= 1'b0;
          if (e1run_q && d2a_q <= lim_q) e1lvl_q <= k_q[4:0];
          else e1run_q <= 1'b0;
          if (e2run_q && d2b_q <= lim_q) e2lvl_q <= k_q[4:0];
          else e2run_q <= 1'b0;
          if (nrun_q && nsum_le) nlvl_q <= k_q[4:0];
          else nrun_q <= 1'b0;
          lim_q <= lim_q >> 2;
          dab_q <= dab_q >> 1;
          nr_q <= nr_q >> 1;
          k_q <= k_q + 6'd1;
          if (k_q == 6'd31) st_q <= S_USE;
        end
        S_USE: begin
          if (use_reacq) begin
            update_o <= 1'b0; reject_o <= 1'b0; nocov_o <= 1'b0; next_o <= G_SEED; conv_o <= 1'b0;
            done_o <= 1'b1; st_q <= S_IDLE;
          end else begin
            use_q <= use_whole ? 2'd0 : 2'd1;
            next_o <= use_whole ? G_REFINE : G_TRACK;
            v1_o <= '0; v2_o <= '0;
            if (use_whole) begin
              o1_o <= eo1_q; o2_o <= eo2_q; a1_o <= ea1_q; a2_o <= ea2_q;
              v3_o <= '0; v4_o <= '0; det1_o <= '0; det2_o <= '0;
            end
            k_q <= 6'd0;
            st_q <= use_whole ? S_DLT : S_TRK;
          end
        end
        S_TRK: begin
          k_q <= k_q + 6'd1;
          if (k_q[3:0] == 4'd0) begin det1_o <= dn; v3_o <= nv_t[DriftAW-1:0]; ga1_q <= ga_n; gb1_q <= gb_n; end
          if (k_q[3:0] == 4'd1) begin det2_o <= dn; v4_o <= nv_t[DriftAW-1:0]; ga2_q <= ga_n; gb2_q <= gb_n; end
          tr_q <= rsn(tx_t, ts_t);
          tb_q <= trm_a ? sx_r(trk_b2 ? b_a2_i : b_a1_i) + dv_t : sx_o(trk_b2 ? b_o2_i : b_o1_i);
          tacc1_q <= trm_b;
          tz_q <= trm_b && !eng_t;
          tacc_q <= tsum;
          case (k_q[3:0])
            4'd5: o1_o <= tsat_o;
            4'd7: o2_o <= tsat_o;
            4'd8: a1_o <= tsat_r;
            4'd9: begin a2_o <= tsat_r; k_q <= 6'd0; st_q <= S_DLT; end
            default: ;
          endcase
        end
        // The anchor move, then (tracking with a drift loop) the ramps.
        S_DLT: begin
          k_q <= k_q + 6'd1;
          case (k_q)
            6'd0: dx_o <= dmove[PointW-1:0];
            default: begin
              dy_o <= dmove[PointW-1:0];
              if (use_q == 2'd1 && DriftShift != 0) begin
                divide(S_RP1);
              end else begin
                st_q <= S_R;
              end
            end
          endcase
        end
        S_RP1: begin
          v1_o <= rv[DriftOW-1:0];
          divide(S_RP2);
        end
        S_RP2: begin
          v2_o <= rv[DriftOW-1:0];
          st_q <= S_R;
        end
        S_R: begin
          r_o <= rsum[RW:1];
          if (rsum[RW+1:1] == '0 || a1_o == '0 || a2_o == '0) begin
            reject(1'b0);
          end else begin
            divide(S_Q1);
          end
        end
        S_Q1: begin
          fail_q <= rq_fail;
          sq_start <= 1'b1; st_q <= S_R1;
        end
        S_R1: if (sq_done) begin
          t_o <= {{(TW - SqrtW){1'b0}}, sq_root};
          divide(S_G1);
        end
        S_G1: begin
          g1_o <= rq[GainW-1:0];
          fail_q <= fail_q | rq_fail | (t_o == '0);
          divide(S_Q2);
        end
        S_Q2: begin
          fail_q <= fail_q | rq_fail;
          sq_start <= 1'b1; st_q <= S_R2;
        end
        S_R2: if (sq_done) begin
          t1_o <= {{(TW - SqrtW){1'b0}}, sq_root};
          divide(S_G2);
        end
        S_G2: begin
          g2_o <= rq[GainW-1:0];
          fail_q <= fail_q | rq_fail | (t1_o == '0);
          st_q <= S_FIN;
        end
        S_FIN: begin
          lvl_o <= dlvl_q;
          trk_o <= (use_q == 2'd1) ? ((b_trk_i == 8'd255) ? 8'd255 : b_trk_i + 8'd1) : 8'd0;
          mlv_o <= (use_q == 2'd1) ? mnew[7:0] : 8'd0;
          conv_o <= (use_q == 2'd1) && ({1'b0, mnew[7:0]} >= {need, 3'b000});
          update_o <= !fail_q; reject_o <= fail_q; nocov_o <= 1'b0; done_o <= 1'b1; st_q <= S_IDLE;
        end
        default: st_q <= S_IDLE;
      endcase
    end
  end
endmodule
`default_nettype wire
