// amrcomp_top: the calibrator pipeline (model: fxp::FxCalibrator).
//
// Interface: a valid/ready stream of ADC code pairs in, a valid/ready stream
// of (status, theta, vout1ca, vout2ca) out, the factors in force as outputs.
// A sample is consumed when in_valid_i && in_ready_o, and every state update
// it causes happens at that edge; back-pressure loses and duplicates
// nothing. The schedule is ClocksPerSample (II):
// * II = 1: one sample a clock, combinational CORDIC; the output register
//   loads at the edge that takes the sample. in_ready_o is low only while
//   an output waits for out_ready_i.
// * II >= 2: the CORDIC is folded (CordicPerClock iterations a clock).
//   The edge that takes a sample loads status, vout1ca, vout2ca into the
//   output register and starts the CORDIC; out_valid_o and theta follow at
//   the edge of its last iterations (PipelineConfig::latency_clocks edges
//   in all). in_ready_o is high only once II clocks have passed since the
//   last sample was taken and no output waits. The solver runs in the background on its own
// sequential divider and square root and finishes within one tick (the
// configuration is validated for it). rst_ni (asynchronous, active low)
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
  localparam integer Folded = (ClocksPerSample > 1) ? 1 : 0;
  localparam integer PhaseW = $clog2(ClocksPerSample + 1);
  localparam [PhaseW-1:0] LastPhase = ClocksPerSample[PhaseW-1:0] - 1'b1;
  reg [PhaseW-1:0] phase_q;
  assign in_ready_o = (phase_q == {PhaseW{1'b0}}) && (!out_valid_o || out_ready_i);
  localparam [StatusW-1:0] StatusSaturated = {{(StatusW - 1){1'b0}}, 1'b1} << 5;
  localparam [StatusW-1:0] StatusWeak = {{(StatusW - 1){1'b0}}, 1'b1} << 6;
  wire fire = in_valid_i && in_ready_o;

  // Input clamp is the identity here: the ports carry exactly AdcBits.
  wire signed [AdcBits-1:0] x = in_x_i;
  wire signed [AdcBits-1:0] y = in_y_i;
  localparam signed [AdcBits-1:0] CODE_MAX = {1'b0, {(AdcBits - 1){1'b1}}};
  localparam signed [AdcBits-1:0] CODE_MIN = {1'b1, {(AdcBits - 1){1'b0}}};
  wire saturated = (x == CODE_MAX) || (x == CODE_MIN) || (y == CODE_MAX) || (y == CODE_MIN);

  // Control.
  wire covered, handover, swap, restart, clear, tick, hold;
  wire [8:0] win_ticks;
  wire [1:0] gear;
  wire [StatusW-1:0] seq_status;
  wire sol_done, sol_update, sol_reject, sol_nocov, sol_conv;
  wire [1:0] sol_next;
  sequencer #(.CW(CountW), .WINDOW(WindowLen), .MAXTICKS(MaxWindowTicks), .SW(StatusW), .COARSE(Coarse[0])) u_seq (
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
  wire [RW-1:0] n_a1, n_a2, n_r, a_a1, a_a2, q_a1, q_a2, q_r;
  wire signed [DriftOW-1:0] n_v1, n_v2, a_v1, a_v2;
  wire signed [DriftAW-1:0] n_v3, n_v4, a_v3, a_v4;
  wire [4:0] n_lvl, a_lvl;
  wire [7:0] n_trk, a_trk, n_mlv, a_mlv;
  wire [DetectW-1:0] n_det1, n_det2, a_det1, a_det2;
  factor_regs #(.OFW(OffsetW), .GW(GainW), .TW(TW), .RW(RW), .DOW(DriftOW), .DAW(DriftAW), .RampF(RampFrac),
                .DetW(DetectW), .INIT_G(InitG), .INIT_T(InitT), .INIT_R(InitR)) u_fac (
    .clk_i, .rst_ni, .swap_i(swap), .tick_i(tick && !hold), .new_det1_i(n_det1), .new_det2_i(n_det2),
    .act_det1_o(a_det1), .act_det2_o(a_det2),
    .new_o1_i(n_o1), .new_o2_i(n_o2), .new_g1_i(n_g1), .new_g2_i(n_g2), .new_t_i(n_t), .new_t1_i(n_t1),
    .new_a1_i(n_a1), .new_a2_i(n_a2), .new_r_i(n_r), .new_v1_i(n_v1), .new_v2_i(n_v2), .new_v3_i(n_v3),
    .new_v4_i(n_v4), .new_lvl_i(n_lvl), .new_trk_i(n_trk), .new_mlv_i(n_mlv),
    .act_o1_o(a_o1), .act_o2_o(a_o2), .act_g1_o(a_g1), .act_g2_o(a_g2), .act_a1_o(a_a1), .act_a2_o(a_a2),
    .act_v1_o(a_v1), .act_v2_o(a_v2), .act_v3_o(a_v3), .act_v4_o(a_v4), .act_lvl_o(a_lvl), .act_trk_o(a_trk),
    .act_mlv_o(a_mlv),
    .o1_q(q_o1), .o2_q(q_o2), .g1_q(q_g1), .g2_q(q_g2), .t_q(q_t), .t1_q(q_t1), .a1_q(q_a1), .a2_q(q_a2), .r_q(q_r)
  );
  assign offset1_o = q_o1;
  assign offset2_o = q_o2;
  assign g1_o = q_g1;
  assign g2_o = q_g2;
  assign t_o = q_t;
  assign t1_o = q_t1;
  assign mean_r_o = q_r;

  // Datapath: offset_sub, gain_mul (with the factors this sample uses).
  wire signed [XcW-1:0] xc, yc;
  offset_sub #(.XW(AdcBits), .OW(OffsetW), .OF(OffsetFrac), .YW(XcW)) u_osx (.x_i(x), .o_i(a_o1), .xc_o(xc));
  offset_sub #(.XW(AdcBits), .OW(OffsetW), .OF(OffsetFrac), .YW(XcW)) u_osy (.x_i(y), .o_i(a_o2), .xc_o(yc));
  wire signed [CompW-1:0] xca, yca;
  gain_mul #(.XCW(XcW), .GW(GainW), .SH(GainShift), .CW(CompW)) u_gmx (.xc_i(xc), .g_i(a_g1), .xca_o(xca));
  gain_mul #(.XCW(XcW), .GW(GainW), .SH(GainShift), .CW(CompW)) u_gmy (.xc_i(yc), .g_i(a_g2), .xca_o(yca));

  // Usable: not saturated, radius at least the minimum amplitude.
  wire signed [2*CompW:0] xx = $signed({{(CompW + 1){xca[CompW-1]}}, xca}) * $signed({{(CompW + 1){xca[CompW-1]}}, xca});
  wire signed [2*CompW:0] yy = $signed({{(CompW + 1){yca[CompW-1]}}, yca}) * $signed({{(CompW + 1){yca[CompW-1]}}, yca});
  wire [2*CompW:0] r2 = xx + yy;
  wire is_weak = !saturated && (r2 < MinR2);
  wire usable = !saturated && !is_weak;

  wire [1:0] sec;
  sector_sel #(.W(CompW)) u_sec (.x_i(xca), .y_i(yca), .s_o(sec));
  coverage #(.CW(CountW)) u_cov (
    .clk_i, .rst_ni, .en_i(fire), .restart_i(clear), .visit_i(usable), .s_i(sec), .full_cycle_o(covered)
  );

  // The noise meter (every usable sample) and the step gate (what feeds the estimator).
  wire [NoiseSumW-1:0] nsum;
  wire [NoiseCountW-1:0] ncnt;
  noise_meter #(.W(CompW), .R2W(NoiseR2W), .SW(NoiseSumW), .NW(NoiseCountW), .STEP(NoiseStep)) u_noise (
    .clk_i, .rst_ni, .en_i(fire), .clear_i(clear), .gap_i(swap), .usable_i(usable), .x_i(xca), .y_i(yca),
    .r2_i(r2), .sum_o(nsum), .count_o(ncnt)
  );
  wire feed;
  step_gate #(.W(CompW), .MINSTEP(MinStep)) u_gate (
    .clk_i, .rst_ni, .en_i(fire), .forget_i(restart), .usable_i(usable), .x_i(xca), .y_i(yca), .pass_o(feed)
  );
  wire signed [AdcBits-1:0] ex1, ey1, ex2, ey2, ex3, ey3, ex4, ey4;
  wire [3:0] evld;
  extremes #(.AW(AdcBits)) u_ext (
    .clk_i, .rst_ni, .en_i(fire), .clear_i(clear), .visit_i(feed), .x_i(x), .y_i(y),
    .x1_o(ex1), .y1_o(ey1), .x2_o(ex2), .y2_o(ey2), .x3_o(ex3), .y3_o(ey3), .x4_o(ex4), .y4_o(ey4), .vld_o(evld)
  );

  // Estimator points: round_sat_shr(vout*ca, EstDrop).
  wire signed [PointW-1:0] px, py;
  round_sat_shr #(.IW(CompW), .SH(EstDrop), .OW(PointW)) u_px (.x_i(xca), .y_o(px));
  round_sat_shr #(.IW(CompW), .SH(EstDrop), .OW(PointW)) u_py (.x_i(yca), .y_o(py));

  wire signed [PointW-1:0] n_dx, n_dy;
  wire signed [AccTriNumW-1:0] s_n1, s_n2;
  wire [AccTriDenW-1:0] s_d;
  wire signed [AccPairNumW-1:0] s_n7, s_n8;
  wire [AccPairDenW-1:0] s_d7, s_d8;
  accumulate #(.PW(PointW), .DECIM(AnchorDecim), .SLOTS(AnchorSlots), .TNW(AccTriNumW), .TDW(AccTriDenW),
               .PNW(AccPairNumW), .PDW(AccPairDenW)) u_acc (
    .clk_i, .rst_ni, .en_i(fire), .clear_i(clear), .empty_i(restart), .use_i(feed),
    .move_i(swap && !restart), .dx_i(n_dx), .dy_i(n_dy), .s_i(sec), .px_i(px),
    .py_i(py), .tri_num1_o(s_n1), .tri_num2_o(s_n2), .tri_den_o(s_d), .pair_num7_o(s_n7), .pair_den7_o(s_d7),
    .pair_num8_o(s_n8), .pair_den8_o(s_d8)
  );

  // The generated alpha-beta shift table, packed for the solver's parameter.
  function automatic [(DetectMaxK+2)*10-1:0] ab_table(input integer unused);
    integer k;
    begin
      ab_table = {((DetectMaxK + 2) * 10){1'b0}};
      for (k = 1; k <= DetectMaxK + 1; k = k + 1) ab_table[k*10 +: 10] = ab_shifts(k[5:0] + 6'd0 * unused[5:0]);
    end
  endfunction
  localparam [(DetectMaxK+2)*10-1:0] AbTable = ab_table(0);

  solver #(
    .OFW(OffsetW), .GW(GainW), .TW(TW), .RW(RW), .TNW(AccTriNumW), .TDW(AccTriDenW), .PNW(AccPairNumW),
    .PDW(AccPairDenW), .QCW(QCentreW), .QAW(QAxisW), .QRW(QRatioW), .QGW(QGainW), .SQW(SqrtW),
    .NW(DivNumW), .DW(DivDenW), .QW(DivQW), .MAW(MulAW), .MBW(MulBW), .MPW(MulPW), .XW(SeedXW),
    .MW(SeedMW), .NNW(SeedNW), .EW(SeedEW), .AW(AdcBits), .CF(CompFrac), .OF(OffsetFrac), .GF(GainFrac),
    .TF(TFrac), .RF(RFrac), .DF(DivFrac), .AF(AxisFrac), .SHO(ShiftOffset), .SHA(ShiftA2), .SMOOTH(SmoothShift),
    .DRIFT(DriftShift), .REFINE(RefineTol), .REACQ(ReacqTol), .CONVTOL(ConvTol), .RH(SeedRhoFrac), .QRHOW(QRhoW),
    .DOW(DriftOW), .DAW(DriftAW), .NSW(NoiseSumW), .NCW(NoiseCountW), .PW(PointW), .GS(GainShift),
    .ED(EstDrop), .RampF(RampFrac), .DetW(DetectW), .MARGIN(DetectMargin), .FLOOR(DetectFloor),
    .RUN(DetectRun), .K0(DetectK0), .MAXK(DetectMaxK), .AB(AbTable)
  ) u_solver (
    .clk_i, .rst_ni, .start_i(handover), .covered_i(covered), .gear_i(gear),
    .tri_num1_i(s_n1), .tri_num2_i(s_n2), .tri_den_i(s_d), .pair_num7_i(s_n7), .pair_den7_i(s_d7),
    .pair_num8_i(s_n8), .pair_den8_i(s_d8),
    .ex1_i(ex1), .ey1_i(ey1), .ex2_i(ex2), .ey2_i(ey2), .ex3_i(ex3), .ey3_i(ey3), .ex4_i(ex4), .ey4_i(ey4),
    .evld_i(evld), .nsum_i(nsum), .ncnt_i(ncnt),
    .w_o1_i(q_o1), .w_o2_i(q_o2), .w_t_i(q_t), .w_t1_i(q_t1), .w_a1_i(q_a1), .w_a2_i(q_a2), .w_r_i(q_r),
    .b_o1_i(a_o1), .b_o2_i(a_o2), .b_a1_i(a_a1), .b_a2_i(a_a2), .b_v1_i(a_v1), .b_v2_i(a_v2), .b_v3_i(a_v3),
    .b_v4_i(a_v4), .b_lvl_i(a_lvl), .b_trk_i(a_trk), .b_mlv_i(a_mlv), .b_g1_i(a_g1), .b_g2_i(a_g2),
    .b_det1_i(a_det1), .b_det2_i(a_det2), .n_i(win_ticks),
    .done_o(sol_done), .update_o(sol_update), .reject_o(sol_reject), .nocov_o(sol_nocov), .next_o(sol_next),
    .conv_o(sol_conv),
    .o1_o(n_o1), .o2_o(n_o2), .g1_o(n_g1), .g2_o(n_g2), .t_o(n_t), .t1_o(n_t1), .a1_o(n_a1), .a2_o(n_a2),
    .r_o(n_r), .v1_o(n_v1), .v2_o(n_v2), .v3_o(n_v3), .v4_o(n_v4), .lvl_o(n_lvl), .trk_o(n_trk), .mlv_o(n_mlv),
    .det1_o(n_det1), .det2_o(n_det2), .dx_o(n_dx), .dy_o(n_dy)
  );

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
           .Folded(Folded), .PerClock(CordicPerClock), .Atan(AtanTable)) u_cordic (
    .clk_i, .rst_ni, .start_i(fire), .x_i(xca), .y_i(yca), .done_o(theta_done), .theta_o(theta)
  );

  wire [PhaseW-1:0] phase_d = fire ? ((Folded != 0) ? {{(PhaseW - 1){1'b0}}, 1'b1} : {PhaseW{1'b0}})
                            : (phase_q == {PhaseW{1'b0}} || phase_q == LastPhase) ? {PhaseW{1'b0}}
                            : phase_q + 1'b1;
  // The output register: status and vout*ca at the edge that takes the
  // sample, theta and out_valid_o when the CORDIC is done (the same edge
  // when not folded). An output waiting at a taking edge is consumed then.
  wire out_valid_d = theta_done || (out_valid_o && !out_ready_i);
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
      if (fire) begin
        out_status_o <= seq_status | (saturated ? StatusSaturated : {StatusW{1'b0}})
                      | (is_weak ? StatusWeak : {StatusW{1'b0}});
        out_xca_o <= xca;
        out_yca_o <= yca;
      end
      if (theta_done) out_theta_o <= theta;
    end
  end
endmodule
`default_nettype wire
