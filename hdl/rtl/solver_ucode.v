// solver_ucode: the folded schedule's solver (model: fxp::solver::solve and
// the swap's anchor move), as the program fxp::ucode::program writes for the
// configuration, run by ucode_cpu. At start_i it takes the window
// (coverage, gear, ticks, extremes, noise sums) and W; after the clear that
// follows (sum_new_i) its loader copies the closed window's sums from
// accumulate_fold's memory into the machine's register file, one limb a
// clock in the clocks the memory's read port is free (sum_free_i): limb l of
// sum i (sign-extended) into register SumAt[i] + l, SumN[i] limbs
// (fxp::ucode::program::Program::preloads; PipelineConfig::fold_load_edges
// counts the clocks). The machine starts with the last limb, reads the
// other inputs through its input ports (fxp::ucode::ports::inp, one 16-bit
// limb a clock, each value sign-extended), B's offsets from the factor
// registers (constant through a solve) and the rest of B from its own held
// registers (ports::inp::HELD: an update writes the new state there, and the
// swap after it puts the same values in force; FRESH, high from a reset to
// the first swap, has the program load the initial state into them first),
// and W's A1², A2² from them too, or, where the start's tick swapped the last
// update in (SWAP_NOW, swap_i at start_i), from the registers the update
// copied the held values into before it wrote them (ports::inp::W_HELD);
// it writes what the factor registers take through its output ports
// (fxp::ucode::ports::out) into the output registers; done_o pulses with
// update_o, reject_o (nocov_o) or neither (re-acquisition) from the ending
// kind.
`default_nettype none
module solver_ucode #(
  parameter integer OffsetW = 24, parameter integer GainW = 22, parameter integer TW = 22, parameter integer RW = 34,
  parameter integer AdcBits = 16, parameter integer SumW = 89,
  parameter integer NoiseSumW = 64, parameter integer NoiseCountW = 15,
  parameter integer DriftOW = 41, parameter integer PointW = 19, parameter integer SqrtW = 21,
  parameter integer Depth = 1024, parameter integer PcW = 10, parameter integer XL = 7,
  parameter integer YL = 7, parameter integer QW = 42,
  parameter [Depth*48-1:0] Rom = {Depth{48'd0}},
  parameter [55:0] SumAt = 56'd0,  // sum i's register at [8i +: 8]
  parameter [27:0] SumN = 28'd0    // and its limbs at [4i +: 4]
) (
  input  wire                  clk_i,
  input  wire                  rst_ni,
  input  wire                  start_i,
  input  wire                  covered_i,
  input  wire [1:0]            gear_i,
  input  wire                  sum_new_i,   // accumulate_fold's copy port
  input  wire                  sum_free_i,
  output wire                  sum_rd_o,
  output wire        [2:0]     sum_w_o,
  input  wire        [SumW-1:0] sum_data_i,
  input  wire signed [AdcBits-1:0]  ex1_i, input wire signed [AdcBits-1:0] ey1_i,
  input  wire signed [AdcBits-1:0]  ex2_i, input wire signed [AdcBits-1:0] ey2_i,
  input  wire signed [AdcBits-1:0]  ex3_i, input wire signed [AdcBits-1:0] ey3_i,
  input  wire signed [AdcBits-1:0]  ex4_i, input wire signed [AdcBits-1:0] ey4_i,
  input  wire        [3:0]     evld_i,
  input  wire        [NoiseSumW-1:0] nsum_i,
  input  wire        [NoiseCountW-1:0] ncnt_i,
  input  wire signed [OffsetW-1:0] w_o1_i, input wire signed [OffsetW-1:0] w_o2_i,
  input  wire        [TW-1:0]  w_t_i,  input wire        [TW-1:0]  w_t1_i,
  input  wire        [RW-1:0]  w_r_i,
  input  wire signed [OffsetW-1:0] b_o1_i, input wire signed [OffsetW-1:0] b_o2_i,
  input  wire                  swap_i,   // the factor registers take the outputs
  input  wire        [8:0]     n_i,
  output reg                   done_o,
  output wire                  update_o,
  output wire                  reject_o,
  output wire                  nocov_o,
  output wire        [1:0]     next_o,
  output wire                  conv_o,
  output wire signed [OffsetW-1:0] o1_o, output wire signed [OffsetW-1:0] o2_o,
  output wire        [GainW-1:0]  g1_o, output wire        [GainW-1:0]  g2_o,
  output wire        [TW-1:0]  t_o,  output wire        [TW-1:0]  t1_o,
  output wire        [RW-1:0]  a1_o, output wire        [RW-1:0]  a2_o, output wire [RW-1:0] r_o,
  output wire signed [DriftOW-1:0] v1_o, output wire signed [DriftOW-1:0] v2_o,
  output wire signed [PointW-1:0]  dx_o, output wire signed [PointW-1:0] dy_o
);
  // ---- the window and W, latched at start_i ----
  reg                   cov_q;
  reg        [1:0]      gear_q;
  reg        [8:0]      n_q;
  reg        [3:0]      evld_q;
  reg signed [AdcBits-1:0] ex_q [0:7];
  reg        [NoiseSumW-1:0] nsum_q;
  reg        [NoiseCountW-1:0] ncnt_q;
  reg signed [OffsetW-1:0] wo1_q, wo2_q;
  reg        [TW-1:0]   wt_q, wt1_q;
  reg        [RW-1:0]   wr_q;
  reg                   sw_now_q;  // this start's tick swapped the last update in
  integer e;
  always @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      {cov_q, gear_q, n_q, evld_q, nsum_q, ncnt_q} <= '0;
      {wo1_q, wo2_q, wt_q, wt1_q, wr_q, sw_now_q} <= '0;
      for (e = 0; e < 8; e = e + 1) ex_q[e] <= '0;
    end else if (start_i) begin
      {cov_q, gear_q, n_q, evld_q, nsum_q, ncnt_q} <= {covered_i, gear_i, n_i, evld_i, nsum_i, ncnt_i};
      {ex_q[0], ex_q[1], ex_q[2], ex_q[3]} <= {ex1_i, ey1_i, ex2_i, ey2_i};
      {ex_q[4], ex_q[5], ex_q[6], ex_q[7]} <= {ex3_i, ey3_i, ex4_i, ey4_i};
      {wo1_q, wo2_q, wt_q, wt1_q, wr_q, sw_now_q} <= {w_o1_i, w_o2_i, w_t_i, w_t1_i, w_r_i, swap_i};
    end
  end

  // ---- the loader: the sums into the register file ----
  // A start waits for the clear after it (the copy port also serves a clear
  // without a solve, a restart: only a start's window is loaded). Each clock
  // with the port free reads the next limb's word (li_q, ll_q); the clock
  // after, the limb goes in (ld_*); the clock after the last, the machine
  // starts (go_q).
  reg        wait_q, ld_q, wv_q, fin_q, go_q;
  reg  [2:0] li_q;
  reg  [3:0] ll_q, wl_q;
  reg  [7:0] wa_q;
  wire [3:0] ln = SumN[li_q*4 +: 4];
  wire       issue = ld_q && sum_free_i;
  wire       last_limb = (ll_q == ln - 4'd1);
  assign sum_rd_o = issue;
  assign sum_w_o = li_q;
  always @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      {wait_q, ld_q, wv_q, fin_q, go_q} <= 5'd0;
      {li_q, ll_q, wl_q, wa_q} <= '0;
    end else begin
      if (start_i) wait_q <= 1'b1;
      if (wait_q && sum_new_i) begin
        {wait_q, ld_q} <= 2'b01;
        {li_q, ll_q} <= '0;
      end
      wv_q <= issue;
      fin_q <= issue && last_limb && (li_q == 3'd6);
      go_q <= fin_q;
      if (issue) begin
        wa_q <= SumAt[li_q*8 +: 8] + {4'd0, ll_q};
        wl_q <= ll_q;
        if (last_limb) begin
          ll_q <= 4'd0;
          li_q <= (li_q == 3'd6) ? 3'd0 : li_q + 3'd1;
          if (li_q == 3'd6) ld_q <= 1'b0;
        end else begin
          ll_q <= ll_q + 4'd1;
        end
      end
    end
  end
  // Limb wl_q of the word read, sign-extended to 128 bits.
  wire [127:0] sum_x = {{(128 - SumW){sum_data_i[SumW-1]}}, sum_data_i};
  wire [15:0]  ld_wd = sum_x[wl_q[2:0]*16 +: 16];
  wire         unused_wl = wl_q[3];

  // ---- the machine ----
  wire [7:0]  in_port, out_port;
  wire [3:0]  in_limb, out_limb;
  wire [15:0] out_data;
  wire        out_we, cpu_done;
  reg  [15:0] in_data;
  ucode_cpu #(.Depth(Depth), .PcW(PcW), .Rom(Rom), .XL(XL), .YL(YL), .QW(QW), .SqrtW(SqrtW)) u_cpu (
    .clk_i, .rst_ni, .start_i(go_q), .done_o(cpu_done), .in_port_o(in_port), .in_limb_o(in_limb),
    .in_data_i(in_data), .out_we_o(out_we), .out_port_o(out_port), .out_limb_o(out_limb), .out_data_o(out_data),
    .ld_we_i(wv_q), .ld_wa_i(wa_q), .ld_wd_i(ld_wd)
  );

  // ---- input ports: each value sign-extended (unsigned ones with a 0) to
  // 128 bits, limb in_limb of it ----
  reg [127:0] pv;
  always @(*) begin
    case (in_port)
      8'd0: pv = {127'd0, cov_q};
      8'd1: pv = {126'd0, gear_q};
      8'd2: pv = {119'd0, n_q};
      8'd3: pv = {124'd0, evld_q};
      // 4..10: the sums, loaded into the register file.
      8'd11: pv = {{(128 - AdcBits){ex_q[0][AdcBits-1]}}, ex_q[0]};
      8'd12: pv = {{(128 - AdcBits){ex_q[1][AdcBits-1]}}, ex_q[1]};
      8'd13: pv = {{(128 - AdcBits){ex_q[2][AdcBits-1]}}, ex_q[2]};
      8'd14: pv = {{(128 - AdcBits){ex_q[3][AdcBits-1]}}, ex_q[3]};
      8'd15: pv = {{(128 - AdcBits){ex_q[4][AdcBits-1]}}, ex_q[4]};
      8'd16: pv = {{(128 - AdcBits){ex_q[5][AdcBits-1]}}, ex_q[5]};
      8'd17: pv = {{(128 - AdcBits){ex_q[6][AdcBits-1]}}, ex_q[6]};
      8'd18: pv = {{(128 - AdcBits){ex_q[7][AdcBits-1]}}, ex_q[7]};
      8'd19: pv = {{(128 - NoiseSumW){1'b0}}, nsum_q};
      8'd20: pv = {{(128 - NoiseCountW){1'b0}}, ncnt_q};
      8'd21: pv = {{(128 - OffsetW){wo1_q[OffsetW-1]}}, wo1_q};
      8'd22: pv = {{(128 - OffsetW){wo2_q[OffsetW-1]}}, wo2_q};
      8'd23: pv = {{(128 - TW){1'b0}}, wt_q};
      8'd24: pv = {{(128 - TW){1'b0}}, wt1_q};
      // 25, 26: W's A1², A2², in the held or the previous registers.
      8'd27: pv = {{(128 - RW){1'b0}}, wr_q};
      8'd28: pv = {{(128 - OffsetW){b_o1_i[OffsetW-1]}}, b_o1_i};
      8'd29: pv = {{(128 - OffsetW){b_o2_i[OffsetW-1]}}, b_o2_i};
      // 30..46: the rest of B, in the held registers.
      8'd47: pv = {127'd0, fresh_q};
      8'd48: pv = {127'd0, sw_now_q};
      default: pv = 128'd0;
    endcase
    in_data = in_limb[3] ? {16{pv[127]}} : pv[in_limb[2:0]*16 +: 16];
  end

  // ---- FRESH: from a reset to the first swap (the held registers are not
  // yet B: a reset leaves the register file as it was) ----
  reg fresh_q;
  always @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) fresh_q <= 1'b1;
    else if (swap_i) fresh_q <= 1'b0;
  end

  // ---- output ports into the registers: port p's limb l at bits [16l +: 16]
  // of oreg[p] (the bits no output takes, and ports 14..24, which the
  // program no longer writes, are left to synthesis to drop) ----
  reg [1:0] kind_q, next_q;
  reg       conv_q;
  wire      unused_limb = out_limb[3];
  wire [127:0] oreg [0:26];
  genvar gp, gl;
  generate
    for (gp = 0; gp < 27; gp = gp + 1) begin : g_out
      for (gl = 0; gl < 8; gl = gl + 1) begin : g_limb
        reg [15:0] r_q;
        always @(posedge clk_i or negedge rst_ni) begin
          if (!rst_ni) r_q <= 16'd0;
          else if (out_we && out_port == gp && out_limb[2:0] == gl) r_q <= out_data;
        end
        assign oreg[gp][gl*16 +: 16] = r_q;
      end
    end
  endgenerate
  always @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      {kind_q, next_q, conv_q, done_o} <= '0;
    end else begin
      done_o <= cpu_done;
      if (out_we && out_port == 8'd0) kind_q <= out_data[1:0];
      if (out_we && out_port == 8'd1) next_q <= out_data[1:0];
      if (out_we && out_port == 8'd2) conv_q <= out_data[0];
    end
  end
  assign update_o = (kind_q == 2'd2);
  assign reject_o = !kind_q[1];
  assign nocov_o = (kind_q == 2'd0);
  assign next_o = next_q;
  assign conv_o = conv_q;
  assign {o1_o, o2_o} = {oreg[3][OffsetW-1:0], oreg[4][OffsetW-1:0]};
  assign {g1_o, g2_o, t_o, t1_o} = {oreg[5][GainW-1:0], oreg[6][GainW-1:0], oreg[7][TW-1:0], oreg[8][TW-1:0]};
  assign {a1_o, a2_o, r_o} = {oreg[9][RW-1:0], oreg[10][RW-1:0], oreg[11][RW-1:0]};
  assign {v1_o, v2_o} = {oreg[12][DriftOW-1:0], oreg[13][DriftOW-1:0]};
  assign {dx_o, dy_o} = {oreg[25][PointW-1:0], oreg[26][PointW-1:0]};
endmodule
`default_nettype wire
