// tb_dpi: the RTL and the bit-accurate model side by side, the model called
// live through DPI-C (amrcomp_dpi_pkg): no vector files. The stimulus is a
// trace (+trace=PATH: CSV or .npy, as `amrcomp run --input` takes) read as
// the configuration's ADC codes (+config=PATH: the pipeline configuration
// the header amrcomp_cfg.vh was generated from; none: the default). Each
// sample the RTL takes is stepped through the model at that edge, and every
// output the RTL gives is compared with the model's when it is taken
// (status, θ, xca, yca), and the factor outputs with the model's factors at
// sample 0 (the reset values) and at every sample that carries UPDATED.
// Random input gaps and output back-pressure unless +gaps=0 (+seed=N).
// Prints PASS <n> or the first mismatches and a count; exits non-zero
// ($fatal) on any. Built by scripts/tb-dpi.
`default_nettype none
module tb_dpi;
  import amrcomp_dpi_pkg::*;
  `include "amrcomp_cfg.vh"

  reg clk = 1'b0;
  reg rst_n = 1'b0;
  reg in_valid = 1'b0;
  wire in_ready;
  reg [AdcBits-1:0] in_x = '0, in_y = '0;
  wire out_valid;
  reg out_ready = 1'b1;
  wire [StatusW-1:0] st;
  wire [AngleW-1:0] th;
  wire [CompW-1:0] xa, ya;
  wire [OffsetW-1:0] o1, o2;
  wire [GainW-1:0] g1, g2;
  wire [TW-1:0] t, t1;
  wire [RW-1:0] r;

  amrcomp_top dut (
    .clk_i(clk), .rst_ni(rst_n), .in_valid_i(in_valid), .in_ready_o(in_ready), .in_x_i(in_x), .in_y_i(in_y),
    .out_valid_o(out_valid), .out_ready_i(out_ready), .out_status_o(st), .out_theta_o(th), .out_xca_o(xa),
    .out_yca_o(ya), .offset1_o(o1), .offset2_o(o2), .g1_o(g1), .g2_o(g2), .t_o(t), .t1_o(t1), .mean_r_o(r)
  );

  always #5 clk = ~clk;

  amrcomp_model model;
  amrcomp_trace trace;
  out_t want_q[$];
  factors_t fac_q[$];
  bit fac_check_q[$];
  string cfg_text, path, cfg_path, line;
  longint nx, ny;
  bit have, ended;
  integer gaps, seed, fd, i_in, i_out, errors, cycles, checked_factors;

  initial begin
    if (!$value$plusargs("trace=%s", path)) $fatal(1, "tb_dpi: +trace=PATH is required");
    cfg_text = "";
    if ($value$plusargs("config=%s", cfg_path)) begin
      fd = $fopen(cfg_path, "r");
      if (fd == 0) $fatal(1, "tb_dpi: %s: cannot open", cfg_path);
      while ($fgets(line, fd) != 0) cfg_text = {cfg_text, line};
      $fclose(fd);
    end
    if (!$value$plusargs("gaps=%d", gaps)) gaps = 1;
    if (!$value$plusargs("seed=%d", seed)) seed = 1;
    void'($urandom(seed));
    model = new(cfg_text);
    trace = new(path, cfg_text);
    {have, ended} = 2'b00;
    {i_in, i_out, errors, cycles, checked_factors} = '0;
    repeat (3) @(posedge clk);
    rst_n = 1'b1;
  end

  function automatic bit factors_equal(factors_t f);
    return $signed(o1) == f.offset1 && $signed(o2) == f.offset2 && {1'b0, g1} == f.g1 && {1'b0, g2} == f.g2 &&
           {1'b0, t} == f.t && {1'b0, t1} == f.t1 && {1'b0, r} == f.mean_r;
  endfunction

  // Handshakes are taken at the rising edge (pre-edge values), the stimulus
  // and the back-pressure change at the falling edge.
  always @(posedge clk) begin
    if (rst_n) begin
      cycles = cycles + 1;
      if (out_valid && out_ready) begin
        if (want_q.size() == 0) begin
          $display("MISMATCH: an output with no sample taken for it (output %0d)", i_out);
          errors = errors + 1;
        end else begin
          out_t w = want_q.pop_front();
          factors_t f = fac_q.pop_front();
          bit fc = fac_check_q.pop_front();
          if (longint'(st) != w.status || longint'(th) != w.theta || longint'($signed(xa)) != w.xca ||
              longint'($signed(ya)) != w.yca) begin
            if (errors < 10)
              $display("MISMATCH sample %0d: got status %h theta %0d xca %0d yca %0d, model status %h theta %0d xca %0d yca %0d",
                       i_out, st, th, $signed(xa), $signed(ya), w.status, w.theta, w.xca, w.yca);
            errors = errors + 1;
          end
          if (fc) begin
            checked_factors = checked_factors + 1;
            if (!factors_equal(f)) begin
              if (errors < 10)
                $display("MISMATCH factors at sample %0d: got %0d %0d %0d %0d %0d %0d %0d, model %0d %0d %0d %0d %0d %0d %0d",
                         i_out, $signed(o1), $signed(o2), g1, g2, t, t1, r, f.offset1, f.offset2, f.g1, f.g2, f.t,
                         f.t1, f.mean_r);
              errors = errors + 1;
            end
          end
        end
        i_out = i_out + 1;
      end
      if (in_valid && in_ready) begin
        factors_t f0, f1;
        out_t w;
        model.factors(f0);
        model.step(nx, ny, w);
        model.factors(f1);
        want_q.push_back(w);
        fac_q.push_back(i_in == 0 ? f0 : f1);
        fac_check_q.push_back(i_in == 0 || w.status[StatusBitUpdated]);
        i_in = i_in + 1;
        have = 1'b0;
      end
    end
  end

  always @(negedge clk) begin
    if (rst_n) begin
      if (!have && !ended) begin
        if (trace.next(nx, ny) != 0) have = 1'b1;
        else ended = 1'b1;
      end
      if (ended && !have && want_q.size() == 0) begin
        if (i_in == 0) $fatal(1, "FAIL: the trace has no samples");
        if (errors == 0) begin
          $display("PASS %0d (factors checked at %0d samples)", i_out, checked_factors);
          $finish;
        end else begin
          $display("FAIL %0d mismatches in %0d samples", errors, i_out);
          $fatal(1);
        end
      end
      if (cycles > 4 * ClocksPerSample * (i_in + 1) + 100000) $fatal(1, "FAIL: timeout after %0d cycles, %0d outputs", cycles, i_out);
      in_valid = have && (gaps == 0 || ($urandom & 3) != 0);
      out_ready = (gaps == 0) || (($urandom & 7) != 0);
      in_x = nx[AdcBits-1:0];
      in_y = ny[AdcBits-1:0];
    end
  end
endmodule
`default_nettype wire
