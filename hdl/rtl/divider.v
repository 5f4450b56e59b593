// divider: the sequential divider, radix-2 restoring, one quotient bit per
// clock (model: fxp::divider::div_u). q = floor(num / den) in qbits_i bits,
// num given split at qbits_i by the caller (the solver's dsplit, constant
// shifts): hi_i = num >> qbits_i with ovf_i set when that reaches 2^DenW,
// and lo_i = the low qbits_i bits of num, left-aligned. rem <- hi (overflow
// if ovf_i or hi >= den), then per step rem <- 2*rem + next bit of lo; if
// rem >= den: rem -= den, quotient bit 1. den = 0 gives the all-ones
// quotient and by_zero; overflow likewise. done_o pulses for one clock when
// q_o and the flags are valid.
`default_nettype none
module divider #(
  parameter integer DenW = 56,  // denominator
  parameter integer QuotW = 42   // largest quotient
) (
  input  wire          clk_i,
  input  wire          rst_ni,
  input  wire          start_i,
  input  wire          ovf_i,
  input  wire [DenW-1:0] hi_i,
  input  wire [QuotW-1:0] lo_i,
  input  wire [DenW-1:0] den_i,
  input  wire [6:0]    qbits_i,  // 1..QW
  output reg           done_o,
  output reg  [QuotW-1:0] q_o,
  output reg           overflow_o,
  output reg           by_zero_o
);
  reg          busy_q;
  reg [QuotW-1:0] lo_q;
  reg [DenW:0]   rem_q;
  reg [DenW-1:0] den_q;
  reg [6:0]    cnt_q;

  wire [QuotW-1:0] ones = ~({QuotW{1'b1}} << qbits_i);
  wire [DenW:0]   rem_sh = {rem_q[DenW-1:0], lo_q[QuotW-1]};
  wire          ge = rem_sh >= {1'b0, den_q};
  wire [DenW:0]   rem_n = ge ? rem_sh - {1'b0, den_q} : rem_sh;

  always @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      busy_q <= 1'b0;
      done_o <= 1'b0;
      q_o <= {QuotW{1'b0}};
      overflow_o <= 1'b0;
      by_zero_o <= 1'b0;
      lo_q <= {QuotW{1'b0}};
      rem_q <= {(DenW + 1){1'b0}};
      den_q <= {DenW{1'b0}};
      cnt_q <= 7'd0;
    end else begin
      done_o <= 1'b0;
      if (start_i) begin
        overflow_o <= 1'b0;
        by_zero_o <= 1'b0;
        q_o <= {QuotW{1'b0}};
        if (den_i == {DenW{1'b0}}) begin
          by_zero_o <= 1'b1;
          q_o <= ones;
          done_o <= 1'b1;
        end else if (ovf_i || hi_i >= den_i) begin
          overflow_o <= 1'b1;
          q_o <= ones;
          done_o <= 1'b1;
        end else begin
          busy_q <= 1'b1;
          lo_q <= lo_i;
          den_q <= den_i;
          rem_q <= {1'b0, hi_i};
          cnt_q <= qbits_i;
        end
      end else if (busy_q) begin
        rem_q <= rem_n;
        lo_q <= lo_q << 1;
        q_o <= {q_o[QuotW-2:0], ge};
        cnt_q <= cnt_q - 7'd1;
        if (cnt_q == 7'd1) begin
          busy_q <= 1'b0;
          done_o <= 1'b1;
        end
      end
    end
  end
endmodule
`default_nettype wire
