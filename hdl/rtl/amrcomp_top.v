// amrcomp_top: the calibrator pipeline (model: fxp::FxCalibrator).
//
// Interface: a valid/ready stream of ADC code pairs in, a valid/ready stream
// of (status, theta, vout1ca, vout2ca) out, the factors in force as outputs.
// A sample is consumed when in_valid_i && in_ready_o; every state update it
// causes happens at that edge (II = 1) or before the next sample can be
// taken (folded); back-pressure loses and duplicates nothing. The schedule
// is ClocksPerSample (II):
// * II = 1: one sample a clock; in_ready_o is low only while an output
//   waits for out_ready_i. CordicStages = 1: combinational CORDIC, the
//   output register loads at the edge that takes the sample. CordicStages
//   = S > 1: the CORDIC in S stages, status and vout*ca delayed beside it,
//   all advancing when the output register is free or read (latency S).
// * II >= FoldSums + 1 (folded): the edge that takes a sample latches it
//   with the factors and the control of that edge (the sequencer and the
//   factor registers step at it); the compensation x_c*g1, y_c*g2 and
//   r^2 = x^2 + y^2 run on one shared FoldMulW x FoldMulW multiplier in the
//   next clocks, and FoldStep edges later the step edge does everything
//   else the parallel datapath does at the taking edge (coverage, noise
//   meter, step gate, extremes, anchors), loads status, vout1ca, vout2ca
//   into the output register and starts the CORDIC (CordicPerClock
//   iterations a clock); out_valid_o and theta follow at its last
//   iterations (PipelineConfig::latency_clocks edges in all). The triple and
//   pair terms follow on the same multiplier (accumulate_fold), done before
//   the next sample can be taken. in_ready_o is high only once II clocks
//   have passed since the last sample was taken and no output waits.
// The solver runs in the background on its own sequential divider and
// square root (and, folded, its serial multiplier) and finishes within one
// tick (the configuration is validated for it). rst_ni (asynchronous, active low)
// restores the state after reset: initial factors, empty window, INITIAL.
//
// Widths and constants come from the generated header amrcomp_cfg.vh
// (`amrcomp hdl-params`), one per configuration; ports are declared after
// it (non-ANSI style) so that their widths are its parameters.
`default_nettype none
module amrcomp_top (
  clk_i, rst_ni, in_valid_i, in_ready_o, in_x_i, in_y_i,
  out_valid_o, out_ready_i, out_status_o, out_theta_o, out_xca_o, out_yca_o,
  offset1_o, offset2_o, g1_o, g2_o, t_o, t1_o, mean_r_o
);
  `include "amrcomp_cfg.vh"

  input  wire                 clk_i;
  input  wire                 rst_ni;
  input  wire                 in_valid_i;
  output wire                 in_ready_o;
  input  wire [AdcBits-1:0]   in_x_i;
  input  wire [AdcBits-1:0]   in_y_i;
  output reg                  out_valid_o;
  input  wire                 out_ready_i;
  output reg  [StatusW-1:0]   out_status_o;
  output reg  [AngleW-1:0]    out_theta_o;
  output reg  [CompW-1:0]     out_xca_o;
  output reg  [CompW-1:0]     out_yca_o;
  output wire [OffsetW-1:0]   offset1_o;
  output wire [OffsetW-1:0]   offset2_o;
  output wire [GainW-1:0]     g1_o;
  output wire [GainW-1:0]     g2_o;
  output wire [TW-1:0]        t_o;
  output wire [TW-1:0]        t1_o;
  output wire [RW-1:0]        mean_r_o;

  // The schedule: clocks since the last sample was taken (0: ready).
  localparam integer Folded = (ClocksPerSample > 1) ? 1 : 0;  // validated: 1 or > FoldSums
  localparam integer PhaseW = $clog2(ClocksPerSample + 1);
  localparam [PhaseW-1:0] LastPhase = ClocksPerSample[PhaseW-1:0] - 1'b1;
  reg [PhaseW-1:0] phase_q;
  wire adv = !out_valid_o || out_ready_i;  // the output register is free or being read
  assign in_ready_o = (phase_q == {PhaseW{1'b0}}) && adv;
  localparam [StatusW-1:0] StatusSaturated = {{(StatusW - 1){1'b0}}, 1'b1} << StatusBitSaturated;
  localparam [StatusW-1:0] StatusWeak = {{(StatusW - 1){1'b0}}, 1'b1} << StatusBitWeak;
  wire fire = in_valid_i && in_ready_o;

  // Input clamp is the identity here: the ports carry exactly AdcBits.
  wire signed [AdcBits-1:0] x = in_x_i;
  wire signed [AdcBits-1:0] y = in_y_i;
  localparam signed [AdcBits-1:0] CodeMax = {1'b0, {(AdcBits - 1){1'b1}}};
  localparam signed [AdcBits-1:0] CodeMin = {1'b1, {(AdcBits - 1){1'b0}}};
  function automatic at_rail(input signed [AdcBits-1:0] a, input signed [AdcBits-1:0] b);
    at_rail = (a == CodeMax) || (a == CodeMin) || (b == CodeMax) || (b == CodeMin);
  endfunction

  // Control.
  wire covered, swap, restart, clear, tick, hold;
  // The solver's start and done, readable by the co-simulation (which
  // measures the solver's clock count against solver_cycles()).
  wire handover /*verilator public_flat_rd*/;
  wire [8:0] win_ticks;
  wire [1:0] gear;
  wire [StatusW-1:0] seq_status;
  wire sol_done /*verilator public_flat_rd*/;
  wire sol_update, sol_reject, sol_nocov, sol_conv;
  wire [1:0] sol_next;
  sequencer #(.PosW(PosW), .WindowLen(WindowLen), .MaxWindowTicks(MaxWindowTicks), .StatusW(StatusW), .Coarse(Coarse[0]),
              .BitConverged(StatusBitConverged), .BitUpdated(StatusBitUpdated), .BitHold(StatusBitHold),
              .BitNoCoverage(StatusBitNoCoverage), .BitSingular(StatusBitSingular), .BitInitial(StatusBitInitial),
              .BitAcquiring(StatusBitAcquiring), .BitCoarse(StatusBitCoarse)) u_seq (
    .clk_i, .rst_ni, .en_i(fire), .covered_i(covered), .sol_done_i(sol_done), .sol_update_i(sol_update),
    .sol_reject_i(sol_reject), .sol_nocov_i(sol_nocov), .sol_next_i(sol_next), .sol_conv_i(sol_conv),
    .solve_o(handover), .swap_o(swap), .restart_o(restart), .clear_o(clear), .tick_o(tick), .hold_o(hold),
    .win_ticks_o(win_ticks), .gear_o(gear),
    .status_o(seq_status)
  );

  // The state in force (factor registers, drift loop, levels).
  wire signed [OffsetW-1:0] n_o1, n_o2, a_o1, a_o2, q_o1, q_o2;
  wire [GainW-1:0] n_g1, n_g2, a_g1, a_g2, q_g1, q_g2;
  wire [TW-1:0] n_t, n_t1, q_t, q_t1;
  wire [RW-1:0] n_a1, n_a2, n_r, q_a1, q_a2, q_r;
  wire signed [DriftOW-1:0] n_v1, n_v2, q_v1, q_v2;
  wire signed [DriftAW-1:0] n_v3, n_v4, q_v3, q_v4;
  wire [4:0] n_lvl, q_lvl;
  wire [7:0] n_trk, n_mlv, q_trk, q_mlv;
  wire [DetectW-1:0] n_det1, n_det2, q_det1, q_det2;
  factor_regs #(.OffsetW(OffsetW), .GainW(GainW), .TW(TW), .RW(RW), .DriftOW(DriftOW), .DriftAW(DriftAW), .RampFrac(RampFrac),
                .DetectW(DetectW), .InitG(InitG), .InitT(InitT), .InitR(InitR)) u_fac (
    .clk_i, .rst_ni, .swap_i(swap), .tick_i(tick && !hold), .new_det1_i(n_det1), .new_det2_i(n_det2),
    .new_o1_i(n_o1), .new_o2_i(n_o2), .new_g1_i(n_g1), .new_g2_i(n_g2), .new_t_i(n_t), .new_t1_i(n_t1),
    .new_a1_i(n_a1), .new_a2_i(n_a2), .new_r_i(n_r), .new_v1_i(n_v1), .new_v2_i(n_v2), .new_v3_i(n_v3),
    .new_v4_i(n_v4), .new_lvl_i(n_lvl), .new_trk_i(n_trk), .new_mlv_i(n_mlv),
    .act_o1_o(a_o1), .act_o2_o(a_o2), .act_g1_o(a_g1), .act_g2_o(a_g2),
    .o1_o(q_o1), .o2_o(q_o2), .g1_o(q_g1), .g2_o(q_g2), .t_o(q_t), .t1_o(q_t1), .a1_o(q_a1), .a2_o(q_a2), .r_o(q_r),
    .v1_o(q_v1), .v2_o(q_v2), .v3_o(q_v3), .v4_o(q_v4), .lvl_o(q_lvl), .trk_o(q_trk), .mlv_o(q_mlv),
    .det1_o(q_det1), .det2_o(q_det2)
  );
  assign offset1_o = q_o1;
  assign offset2_o = q_o2;
  assign g1_o = q_g1;
  assign g2_o = q_g2;
  assign t_o = q_t;
  assign t1_o = q_t1;
  assign mean_r_o = q_r;

  // The datapath up to vout*ca and r^2, and the step: the edge at which
  // the sample steps everything below the sequencer, with the control of
  // its taking edge (c_*).
  wire step, saturated;
  wire signed [CompW-1:0] xca, yca;
  wire [2*CompW:0] r2;
  wire c_clear, c_restart, c_swap;
  wire [StatusW-1:0] c_status;
  wire signed [PointW-1:0] c_dx, c_dy;
  wire signed [AdcBits-1:0] c_x, c_y;  // the sample's codes at the step
  wire signed [FoldMulW-1:0] acc_ma, acc_mb;  // the folded terms' multiplier operands
  wire signed [2*FoldMulW-1:0] mp;             // the shared multiplier's product register
  wire signed [PointW-1:0] n_dx, n_dy;
  generate
    if (Folded == 0) begin : g_par
      // Parallel: offset_sub, gain_mul and r^2 at the taking edge.
      wire signed [XcW-1:0] xc, yc;
      offset_sub #(.InW(AdcBits), .OffsetW(OffsetW), .OffsetFrac(OffsetFrac), .OutW(XcW)) u_osx (.x_i(x), .o_i(a_o1), .xc_o(xc));
      offset_sub #(.InW(AdcBits), .OffsetW(OffsetW), .OffsetFrac(OffsetFrac), .OutW(XcW)) u_osy (.x_i(y), .o_i(a_o2), .xc_o(yc));
      gain_mul #(.InW(XcW), .GainW(GainW), .Shift(GainShift), .OutW(CompW)) u_gmx (.xc_i(xc), .g_i(a_g1), .xca_o(xca));
      gain_mul #(.InW(XcW), .GainW(GainW), .Shift(GainShift), .OutW(CompW)) u_gmy (.xc_i(yc), .g_i(a_g2), .xca_o(yca));
      wire signed [2*CompW:0] xx = $signed({{(CompW + 1){xca[CompW-1]}}, xca}) * $signed({{(CompW + 1){xca[CompW-1]}}, xca});
      wire signed [2*CompW:0] yy = $signed({{(CompW + 1){yca[CompW-1]}}, yca}) * $signed({{(CompW + 1){yca[CompW-1]}}, yca});
      assign r2 = xx + yy;
      assign step = fire;
      assign {c_x, c_y} = {x, y};
      assign saturated = at_rail(x, y);
      assign {c_clear, c_restart, c_swap, c_status, c_dx, c_dy} = {clear, restart, swap, seq_status, n_dx, n_dy};
      assign mp = {(2 * FoldMulW){1'b0}};
    end else begin : g_fold
      // Folded: the sample and the control of its taking edge latched; the
      // four products on the shared multiplier in front clocks 1..4, the
      // step at front edge FoldStep (r^2 = x^2 + the product in flight).
      localparam integer M = FoldMulW;
      reg [2:0] f_q;  // front clock: 0 idle, 1..FoldStep
      reg signed [AdcBits-1:0] x_q, y_q;
      reg signed [OffsetW-1:0] o1_q, o2_q;
      reg [GainW-1:0] g1_q, g2_q;
      reg signed [CompW-1:0] xca_q, yca_q;
      reg [2*CompW:0] xx_q;
      reg cl_q, rs_q, sw_q;
      reg [StatusW-1:0] st_q;
      reg signed [PointW-1:0] dx_q, dy_q;
      wire signed [XcW-1:0] xc, yc;
      offset_sub #(.InW(AdcBits), .OffsetW(OffsetW), .OffsetFrac(OffsetFrac), .OutW(XcW)) u_osx (.x_i(x_q), .o_i(o1_q), .xc_o(xc));
      offset_sub #(.InW(AdcBits), .OffsetW(OffsetW), .OffsetFrac(OffsetFrac), .OutW(XcW)) u_osy (.x_i(y_q), .o_i(o2_q), .xc_o(yc));
      reg signed [M-1:0] ma, mb;
      reg signed [2*M-1:0] mp_q;
      // The operands extended to M bits (sign, or zero for the gains).
      wire [M+XcW-1:0] xc_m = {{M{xc[XcW-1]}}, xc}, yc_m = {{M{yc[XcW-1]}}, yc};
      wire [M+GainW-1:0] g1_m = {{M{1'b0}}, g1_q}, g2_m = {{M{1'b0}}, g2_q};
      wire [M+CompW-1:0] xa_m = {{M{xca_q[CompW-1]}}, xca_q}, ya_m = {{M{yca_q[CompW-1]}}, yca_q};
      always @(*) begin
        case (f_q)
          3'd1: begin ma = xc_m[M-1:0]; mb = g1_m[M-1:0]; end
          3'd2: begin ma = yc_m[M-1:0]; mb = g2_m[M-1:0]; end
          3'd3: begin ma = xa_m[M-1:0]; mb = xa_m[M-1:0]; end
          3'd4: begin ma = ya_m[M-1:0]; mb = ya_m[M-1:0]; end
          default: begin ma = acc_ma; mb = acc_mb; end
        endcase
      end
      always @(posedge clk_i) mp_q <= ma * mb;
      assign mp = mp_q;
      // A square of vout*ca, 2*CompW + 1 bits, from the product register
      // (sign-extended: 2*M may be as narrow as 2*CompW).
      wire [2*M+2*CompW:0] sq_m = {{(2 * CompW + 1){mp_q[2*M-1]}}, mp_q};
      // gain_mul's rounding and saturation of the product in flight.
      wire signed [CompW-1:0] rs;
      round_sat_shr #(.InW(2 * M), .Shift(GainShift), .OutW(CompW)) u_round (.x_i(mp_q), .y_o(rs));
      always @(posedge clk_i or negedge rst_ni) begin
        if (!rst_ni) begin
          f_q <= 3'd0;
          x_q <= {AdcBits{1'b0}}; y_q <= {AdcBits{1'b0}};
          o1_q <= {OffsetW{1'b0}}; o2_q <= {OffsetW{1'b0}};
          g1_q <= {GainW{1'b0}}; g2_q <= {GainW{1'b0}};
          xca_q <= {CompW{1'b0}}; yca_q <= {CompW{1'b0}};
          xx_q <= {(2 * CompW + 1){1'b0}};
          {cl_q, rs_q, sw_q} <= 3'b000;
          st_q <= {StatusW{1'b0}};
          dx_q <= {PointW{1'b0}}; dy_q <= {PointW{1'b0}};
        end else begin
          f_q <= fire ? 3'd1 : ((f_q == 3'd0 || f_q == FoldStep[2:0]) ? 3'd0 : f_q + 3'd1);
          if (fire) begin
            x_q <= x; y_q <= y;
            o1_q <= a_o1; o2_q <= a_o2;
            g1_q <= a_g1; g2_q <= a_g2;
            {cl_q, rs_q, sw_q} <= {clear, restart, swap};
            st_q <= seq_status;
            dx_q <= n_dx; dy_q <= n_dy;
          end
          if (f_q == 3'd2) xca_q <= rs;
          if (f_q == 3'd3) yca_q <= rs;
          if (f_q == 3'd4) xx_q <= sq_m[2*CompW:0];
        end
      end
      assign xca = xca_q;
      assign yca = yca_q;
      assign r2 = xx_q + sq_m[2*CompW:0];
      assign step = (f_q == FoldStep[2:0]);
      assign {c_x, c_y} = {x_q, y_q};
      assign saturated = at_rail(x_q, y_q);
      assign {c_clear, c_restart, c_swap, c_status, c_dx, c_dy} = {cl_q, rs_q, sw_q, st_q, dx_q, dy_q};
    end
  endgenerate

  // Usable: not saturated, radius at least the minimum amplitude.
  wire is_weak = !saturated && (r2 < MinR2);
  wire usable = !saturated && !is_weak;

  wire [1:0] sec;
  sector_sel #(.InW(CompW)) u_sec (.x_i(xca), .y_i(yca), .s_o(sec));
  coverage u_cov (
    .clk_i, .rst_ni, .en_i(step), .restart_i(c_clear), .visit_i(usable), .s_i(sec), .full_cycle_o(covered)
  );

  // The noise meter (every usable sample) and the step gate (what feeds the estimator).
  wire [NoiseSumW-1:0] nsum;
  wire [NoiseCountW-1:0] ncnt;
  noise_meter #(.InW(CompW), .Rad2W(NoiseR2W), .SumW(NoiseSumW), .CountW(NoiseCountW), .Step(NoiseStep), .Split(Folded)) u_noise (
    .clk_i, .rst_ni, .en_i(step), .clear_i(c_clear), .gap_i(c_swap), .usable_i(usable), .x_i(xca), .y_i(yca),
    .r2_i(r2), .sum_o(nsum), .count_o(ncnt)
  );
  wire feed;
  step_gate #(.InW(CompW), .MinStep(MinStep)) u_gate (
    .clk_i, .rst_ni, .en_i(step), .forget_i(c_restart), .usable_i(usable), .x_i(xca), .y_i(yca), .pass_o(feed)
  );
  wire signed [AdcBits-1:0] ex1, ey1, ex2, ey2, ex3, ey3, ex4, ey4;
  wire [3:0] evld;
  extremes #(.CodeW(AdcBits)) u_ext (
    .clk_i, .rst_ni, .en_i(step), .clear_i(c_clear), .visit_i(feed), .x_i(c_x), .y_i(c_y),
    .x1_o(ex1), .y1_o(ey1), .x2_o(ex2), .y2_o(ey2), .x3_o(ex3), .y3_o(ey3), .x4_o(ex4), .y4_o(ey4), .vld_o(evld)
  );

  // Estimator points: round_sat_shr(vout*ca, EstDrop).
  wire signed [PointW-1:0] px, py;
  round_sat_shr #(.InW(CompW), .Shift(EstDrop), .OutW(PointW)) u_px (.x_i(xca), .y_o(px));
  round_sat_shr #(.InW(CompW), .Shift(EstDrop), .OutW(PointW)) u_py (.x_i(yca), .y_o(py));

  // The sums: the parallel accumulate's registers, or (folded) the words
  // of accumulate_fold's closed bank, read by the solver's loader.
  wire cp_new, cp_free, cp_rd;
  wire [2:0] cp_w;
  wire [SumW-1:0] cp_data;
  wire signed [AccTriNumW-1:0] s_n1, s_n2;
  wire [AccTriDenW-1:0] s_d;
  wire signed [AccPairNumW-1:0] s_n7, s_n8;
  wire [AccPairDenW-1:0] s_d7, s_d8;
  generate
    if (Folded == 0) begin : g_acc
      accumulate #(.PointW(PointW), .AnchorDecim(AnchorDecim), .AnchorSlots(AnchorSlots), .AccTriNumW(AccTriNumW), .AccTriDenW(AccTriDenW),
                   .AccPairNumW(AccPairNumW), .AccPairDenW(AccPairDenW)) u_acc (
        .clk_i, .rst_ni, .en_i(step), .clear_i(c_clear), .empty_i(c_restart), .use_i(feed),
        .move_i(c_swap && !c_restart), .dx_i(c_dx), .dy_i(c_dy), .s_i(sec), .px_i(px),
        .py_i(py), .tri_num1_o(s_n1), .tri_num2_o(s_n2), .tri_den_o(s_d), .pair_num7_o(s_n7), .pair_den7_o(s_d7),
        .pair_num8_o(s_n8), .pair_den8_o(s_d8)
      );
      assign {acc_ma, acc_mb} = {(2 * FoldMulW){1'b0}};
      assign {cp_new, cp_free, cp_data} = {(2 + SumW){1'b0}};
      wire unused_cp_rd = ^{cp_rd, cp_w};
    end else begin : g_acc_fold
      accumulate_fold #(.PointW(PointW), .AnchorDecim(AnchorDecim), .AnchorSlots(AnchorSlots), .AccTriNumW(AccTriNumW),
                        .AccPairNumW(AccPairNumW), .MulW(FoldMulW)) u_acc (
        .clk_i, .rst_ni, .en_i(step), .clear_i(c_clear), .empty_i(c_restart), .use_i(feed),
        .move_i(c_swap && !c_restart), .dx_i(c_dx), .dy_i(c_dy), .s_i(sec), .px_i(px),
        .py_i(py), .mul_a_o(acc_ma), .mul_b_o(acc_mb), .p_i(mp),
        .cp_new_o(cp_new), .cp_free_o(cp_free), .cp_rd_i(cp_rd), .cp_w_i(cp_w), .cp_data_o(cp_data)
      );
      assign {s_n1, s_n2, s_d, s_n7, s_n8, s_d7, s_d8} = '0;
    end
  endgenerate

  // The generated alpha-beta shift table, packed for the solver's parameter.
  function automatic [(DetectMaxK+2)*10-1:0] ab_table(input integer unused);
    integer k;
    begin
      ab_table = {((DetectMaxK + 2) * 10){1'b0}};
      for (k = 1; k <= DetectMaxK + 1; k = k + 1) ab_table[k*10 +: 10] = ab_shifts(k[5:0] + 6'd0 * unused[5:0]);
    end
  endfunction
  localparam [(DetectMaxK+2)*10-1:0] AbTable = ab_table(0);

  // Folded, the solver is the machine that runs the configuration's program
  // (solver_ucode: fxp::ucode); at one sample a clock the FSM (solver).
  generate
    if (Folded != 0) begin : g_solver_ucode
      solver_ucode #(
        .OffsetW(OffsetW), .GainW(GainW), .TW(TW), .RW(RW), .AdcBits(AdcBits), .SumW(SumW), .NoiseSumW(NoiseSumW),
        .NoiseCountW(NoiseCountW), .DriftOW(DriftOW), .PointW(PointW),
        .SqrtW(SqrtW), .Depth(UcodeDepth), .PcW(UcodePcW), .XL(UcodeXL), .YL(UcodeYL), .QW(UcodeQW), .Rom(UcodeRom),
        .SumAt(UcodeSumAt), .SumN(UcodeSumN)
      ) u_solver (
        .clk_i, .rst_ni, .start_i(handover), .covered_i(covered), .gear_i(gear),
        .sum_new_i(cp_new), .sum_free_i(cp_free), .sum_rd_o(cp_rd), .sum_w_o(cp_w), .sum_data_i(cp_data),
        .ex1_i(ex1), .ey1_i(ey1), .ex2_i(ex2), .ey2_i(ey2), .ex3_i(ex3), .ey3_i(ey3), .ex4_i(ex4), .ey4_i(ey4),
        .evld_i(evld), .nsum_i(nsum), .ncnt_i(ncnt),
        .w_o1_i(q_o1), .w_o2_i(q_o2), .w_t_i(q_t), .w_t1_i(q_t1), .w_r_i(q_r),
        .b_o1_i(q_o1), .b_o2_i(q_o2), .swap_i(swap), .n_i(win_ticks),
        .done_o(sol_done), .update_o(sol_update), .reject_o(sol_reject), .nocov_o(sol_nocov), .next_o(sol_next),
        .conv_o(sol_conv),
        .o1_o(n_o1), .o2_o(n_o2), .g1_o(n_g1), .g2_o(n_g2), .t_o(n_t), .t1_o(n_t1), .a1_o(n_a1), .a2_o(n_a2),
        .r_o(n_r), .v1_o(n_v1), .v2_o(n_v2), .dx_o(n_dx), .dy_o(n_dy)
      );
      // The rest of the state (v3, v4, the levels, the detectors) stays in
      // the machine's held registers (fxp::ucode::ports::inp::HELD): the
      // factor registers' copies are never loaded (synthesis drops them).
      assign {n_v3, n_v4, n_lvl, n_trk, n_mlv, n_det1, n_det2} = '0;
      wire unused_sums = ^{s_n1, s_n2, s_d, s_n7, s_n8, s_d7, s_d8};
      wire unused_held = ^{q_a1, q_a2, q_v1, q_v2, q_v3, q_v4, q_lvl, q_trk, q_mlv, q_det1, q_det2};
    end else begin : g_solver
    assign {cp_rd, cp_w} = 4'd0;
    wire unused_cp = ^{cp_new, cp_free, cp_data};
    solver #(
      .OffsetW(OffsetW), .GainW(GainW), .TW(TW), .RW(RW), .AccTriNumW(AccTriNumW), .AccTriDenW(AccTriDenW), .AccPairNumW(AccPairNumW),
      .AccPairDenW(AccPairDenW), .QCentreW(QCentreW), .QAxisW(QAxisW), .QRatioW(QRatioW), .QGainW(QGainW), .SqrtW(SqrtW),
      .DivNumW(DivNumW), .DivDenW(DivDenW), .DivQW(DivQW), .MulAW(MulAW), .MulBW(MulBW), .MulPW(MulPW), .SeedXW(SeedXW),
      .SeedMW(SeedMW), .SeedNW(SeedNW), .SeedEW(SeedEW), .AdcBits(AdcBits), .CompFrac(CompFrac), .OffsetFrac(OffsetFrac), .GainFrac(GainFrac),
      .TFrac(TFrac), .RFrac(RFrac), .DivFrac(DivFrac), .AxisFrac(AxisFrac), .ShiftOffset(ShiftOffset), .ShiftA2(ShiftA2), .SmoothShift(SmoothShift),
      .DriftShift(DriftShift), .RefineTol(RefineTol), .ReacqTol(ReacqTol), .ConvTol(ConvTol), .SeedRhoFrac(SeedRhoFrac), .QRhoW(QRhoW),
      .DriftOW(DriftOW), .DriftAW(DriftAW), .NoiseSumW(NoiseSumW), .NoiseCountW(NoiseCountW), .PointW(PointW), .GainShift(GainShift),
      .EstDrop(EstDrop), .RampFrac(RampFrac), .DetectW(DetectW), .DetectMargin(DetectMargin), .DetectFloor(DetectFloor),
      .DetectRun(DetectRun), .DetectK0(DetectK0), .DetectMaxK(DetectMaxK), .AbTable(AbTable)
    ) u_solver (
      .clk_i, .rst_ni, .start_i(handover), .covered_i(covered), .gear_i(gear),
      .tri_num1_i(s_n1), .tri_num2_i(s_n2), .tri_den_i(s_d), .pair_num7_i(s_n7), .pair_den7_i(s_d7),
      .pair_num8_i(s_n8), .pair_den8_i(s_d8),
      .ex1_i(ex1), .ey1_i(ey1), .ex2_i(ex2), .ey2_i(ey2), .ex3_i(ex3), .ey3_i(ey3), .ex4_i(ex4), .ey4_i(ey4),
      .evld_i(evld), .nsum_i(nsum), .ncnt_i(ncnt),
      .w_o1_i(q_o1), .w_o2_i(q_o2), .w_t_i(q_t), .w_t1_i(q_t1), .w_a1_i(q_a1), .w_a2_i(q_a2), .w_r_i(q_r),
      .b_o1_i(q_o1), .b_o2_i(q_o2), .b_a1_i(q_a1), .b_a2_i(q_a2), .b_v1_i(q_v1), .b_v2_i(q_v2), .b_v3_i(q_v3),
      .b_v4_i(q_v4), .b_lvl_i(q_lvl), .b_trk_i(q_trk), .b_mlv_i(q_mlv), .b_g1_i(q_g1), .b_g2_i(q_g2),
      .b_det1_i(q_det1), .b_det2_i(q_det2), .n_i(win_ticks),
      .done_o(sol_done), .update_o(sol_update), .reject_o(sol_reject), .nocov_o(sol_nocov), .next_o(sol_next),
      .conv_o(sol_conv),
      .o1_o(n_o1), .o2_o(n_o2), .g1_o(n_g1), .g2_o(n_g2), .t_o(n_t), .t1_o(n_t1), .a1_o(n_a1), .a2_o(n_a2),
      .r_o(n_r), .v1_o(n_v1), .v2_o(n_v2), .v3_o(n_v3), .v4_o(n_v4), .lvl_o(n_lvl), .trk_o(n_trk), .mlv_o(n_mlv),
      .det1_o(n_det1), .det2_o(n_det2), .dx_o(n_dx), .dy_o(n_dy)
    );
    end
  endgenerate

  // The generated atan table, packed for the cordic's parameter.
  function automatic [CordicIter*CordicZW-1:0] atan_table(input integer unused);
    integer k;
    begin
      atan_table = {(CordicIter * CordicZW){1'b0}};
      for (k = 0; k < CordicIter; k = k + 1) atan_table[k*CordicZW +: CordicZW] = cordic_atan(k + 0 * unused);
    end
  endfunction
  localparam [CordicIter*CordicZW-1:0] AtanTable = atan_table(0);
  wire [AngleW-1:0] theta;
  wire theta_done;
  cordic #(.InW(CompW), .XyW(CordicW), .ZW(CordicZW), .AngleW(AngleW), .Guard(CordicGuard), .Iter(CordicIter),
           .Folded(Folded), .PerClock(CordicPerClock), .Stages(CordicStages), .Atan(AtanTable)) u_cordic (
    .clk_i, .rst_ni, .start_i(step), .en_i(adv), .x_i(xca), .y_i(yca), .done_o(theta_done), .theta_o(theta)
  );

  // The output word besides theta: status, vout1ca, vout2ca at the step
  // edge; with a pipelined CORDIC (CordicStages > 1, one sample a clock)
  // delayed beside it through CordicStages - 1 registers that advance with
  // its stages.
  localparam integer PayW = StatusW + 2 * CompW;
  wire [PayW-1:0] pay = {c_status | (saturated ? StatusSaturated : {StatusW{1'b0}})
                         | (is_weak ? StatusWeak : {StatusW{1'b0}}), xca, yca};
  wire [PayW-1:0] pay_out;
  generate
    if (CordicStages > 1) begin : g_pay_pipe
      reg [PayW-1:0] pay_q [0:CordicStages-2];
      integer s;
      always @(posedge clk_i or negedge rst_ni) begin
        if (!rst_ni) begin
          for (s = 0; s < CordicStages - 1; s = s + 1) pay_q[s] <= {PayW{1'b0}};
        end else if (adv) begin
          pay_q[0] <= pay;
          for (s = 1; s < CordicStages - 1; s = s + 1) pay_q[s] <= pay_q[s-1];
        end
      end
      assign pay_out = pay_q[CordicStages-2];
    end else begin : g_pay
      assign pay_out = pay;
    end
  endgenerate
  // theta_load: theta (and out_valid_o) into the output register; pay_load:
  // the rest of the word. Pipelined, a finished sample waits in its stage
  // while the output is held, and both load together.
  wire theta_load = (CordicStages > 1) ? theta_done && adv : theta_done;
  wire pay_load = (CordicStages > 1) ? theta_load : step;

  wire [PhaseW-1:0] phase_d = fire ? ((Folded != 0) ? {{(PhaseW - 1){1'b0}}, 1'b1} : {PhaseW{1'b0}})
                            : (phase_q == {PhaseW{1'b0}} || phase_q == LastPhase) ? {PhaseW{1'b0}}
                            : phase_q + 1'b1;
  // The output register: status and vout*ca at the step edge, theta and
  // out_valid_o when the CORDIC is done (the same edge when not folded). An output waiting at a taking edge is consumed then.
  wire out_valid_d = theta_load || (out_valid_o && !out_ready_i);
  always @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      phase_q <= {PhaseW{1'b0}};
      out_valid_o <= 1'b0;
      out_status_o <= {StatusW{1'b0}};
      out_theta_o <= {AngleW{1'b0}};
      out_xca_o <= {CompW{1'b0}};
      out_yca_o <= {CompW{1'b0}};
    end else begin
      phase_q <= phase_d;
      out_valid_o <= out_valid_d;
      if (pay_load) {out_status_o, out_xca_o, out_yca_o} <= pay_out;
      if (theta_load) out_theta_o <= theta;
    end
  end
endmodule
`default_nettype wire
