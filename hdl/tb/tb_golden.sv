// tb_golden: self-checking testbench on the vectors of `amrcomp golden`.
// +dir=VECTOR_DIR (stimulus.hex, expected.hex, factors.hex), +n=SAMPLES,
// +nf=FACTOR_LINES, optional +gaps=1 for random input gaps and output
// back-pressure, optional +maxerr=N to stop at the N-th mismatch (the
// mutation campaign's early exit; 0, the default, compares every sample).
// Every output word is compared with expected.hex; the
// factor outputs are compared with factors.hex line k when the output of
// that line's sample is taken (line 0, the reset value, at sample 0), and an
// output carrying UPDATED must have its factors.hex line. Prints PASS <n>
// or the first mismatches and a count; exits non-zero ($fatal) on any.
// Widths come from the configuration's generated header amrcomp_cfg.vh.
`default_nettype none
module tb_golden;
  `include "amrcomp_cfg.vh"
  localparam integer InW = 2 * AdcBits;
  localparam integer OutW = StatusW + AngleW + 2 * CompW;
  localparam integer MaxN = 4194304;
  localparam integer FacW = 32 + 2 * OffsetW + 2 * GainW + 2 * TW + RW;  // docs/golden-vectors.md
  localparam integer FacHexW = ((FacW + 3) / 4) * 4;  // a line's digits
  localparam integer MaxF = 65536;

  reg clk = 1'b0;
  reg rst_n = 1'b0;
  reg [InW-1:0] stim [0:MaxN-1];
  reg [OutW-1:0] gold [0:MaxN-1];
  reg [FacHexW-1:0] fac [0:MaxF-1];
  integer n, nf, k, i_in, i_out, errors, gaps, cycles, maxerr;
  reg [1023:0] dir;

  reg in_valid;
  wire in_ready;
  reg [AdcBits-1:0] in_x, in_y;
  wire out_valid;
  reg out_ready;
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

  initial begin
    if (!$value$plusargs("dir=%s", dir)) dir = ".";
    if (!$value$plusargs("n=%d", n)) n = 0;
    if (!$value$plusargs("nf=%d", nf)) nf = 0;
    if (!$value$plusargs("gaps=%d", gaps)) gaps = 0;
    if (!$value$plusargs("maxerr=%d", maxerr)) maxerr = 0;
    if (nf <= 0 || nf > MaxF) begin
      $display("FAIL: +nf=%0d out of range 1..%0d (factors.hex lines)", nf, MaxF);
      $fatal(1);
    end
    if (n <= 0 || n > MaxN) begin
      $display("FAIL: +n=%0d out of range 1..%0d", n, MaxN);
      $fatal(1);
    end
    $readmemh({dir, "/stimulus.hex"}, stim, 0, n - 1);
    $readmemh({dir, "/expected.hex"}, gold, 0, n - 1);
    $readmemh({dir, "/factors.hex"}, fac, 0, nf - 1);
    k = 0;
    i_in = 0;
    i_out = 0;
    errors = 0;
    cycles = 0;
    in_valid = 1'b0;
    out_ready = 1'b1;
    in_x = {AdcBits{1'b0}};
    in_y = {AdcBits{1'b0}};
    repeat (3) @(posedge clk);
    rst_n = 1'b1;
  end

  // Handshakes are taken at the rising edge (pre-edge values), the
  // stimulus and back-pressure change at the falling edge.
  always @(posedge clk) begin
    if (rst_n) begin
      cycles = cycles + 1;
      if (out_valid && out_ready) begin
        if ({st, th, xa, ya} !== gold[i_out]) begin
          if (errors < 10)
            $display("MISMATCH sample %0d: got status %h theta %h vout1ca %h vout2ca %h, expected %h", i_out, st, th,
                     xa, ya, gold[i_out]);
          errors = errors + 1;
        end
        if (k < nf && fac[k][FacW-1 -: 32] == i_out) begin
          if ({o1, o2, g1, g2, t, t1, r} !== fac[k][FacW-33:0]) begin
            if (errors < 10)
              $display("MISMATCH factors.hex line %0d (sample %0d): got %h, expected %h", k + 1, i_out,
                       {o1, o2, g1, g2, t, t1, r}, fac[k][FacW-33:0]);
            errors = errors + 1;
          end
          k = k + 1;
        end else if (st[StatusBitUpdated]) begin
          if (errors < 10) $display("MISMATCH sample %0d: UPDATED without its factors.hex line", i_out);
          errors = errors + 1;
        end
        i_out = i_out + 1;
      end
      if (in_valid && in_ready) i_in = i_in + 1;
    end
  end

  always @(negedge clk) begin
    if (rst_n) begin
      if (i_out >= n) begin
        if (k != nf) begin
          $display("FAIL: factors.hex lines %0d.. (of %0d) never reached", k + 1, nf);
          errors = errors + 1;
        end
        if (errors == 0) begin
          $display("PASS %0d", n);
          $finish;
        end else begin
          $display("FAIL %0d mismatches in %0d samples", errors, n);
          $fatal(1);
        end
      end
      if (maxerr > 0 && errors >= maxerr) begin
        $display("FAIL: stopped at mismatch %0d (+maxerr)", errors);
        $fatal(1);
      end
      if (cycles > 4 * ClocksPerSample * n + 100000) begin
        $display("FAIL: timeout after %0d cycles, %0d outputs", cycles, i_out);
        $fatal(1);
      end
      in_valid = (i_in < n) && (gaps == 0 || ($random & 3) != 0);
      out_ready = (gaps == 0) || (($random & 7) != 0);
      if (i_in < n) begin
        in_x = stim[i_in][InW-1:AdcBits];
        in_y = stim[i_in][AdcBits-1:0];
      end
    end
  end
endmodule
`default_nettype wire
