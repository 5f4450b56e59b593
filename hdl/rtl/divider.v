// divider: the sequential divider, radix-2 restoring, one quotient bit per
// clock (model: fxp::divider::div_u). q = floor(num / den) in qbits_i bits,
// num given split at qbits_i by the caller (the solver's dsplit, constant
// shifts): hi_i = num >> qbits_i with ovf_i set when that reaches 2^DenW,
// and lo_i = the low qbits_i bits of num, left-aligned. rem <- hi (overflow
// if ovf_i or hi >= den), then per step rem <- 2*rem + next bit of lo; if
// rem >= den: rem -= den, quotient bit 1. den = 0 gives the all-ones
// quotient and by_zero; overflow likewise. done_o pulses for one clock when
// q_o and the flags are valid. A start while busy abandons the division in
// progress (its done_o never comes). The caller holds den_i from the start
// to done_o: the divider has no copy of it. hdl/formal/divider_props.sv states
// this as properties; scripts/formal proves them.
//
// The quotient shares the numerator's register: each step shifts lo left
// and the quotient bit enters at bit 0, so after qbits steps the qbits
// bits of lo are gone and the register holds q (the bits above it the
// zeros below lo's left-aligned bits, shifted up).
`default_nettype none
module divider #(
  parameter integer DenW = 56,   // denominator
  parameter integer QuotW = 42,  // largest quotient
  parameter integer BitsW = $clog2(QuotW + 1)  // qbits_i
) (
  input  wire             clk_i,
  input  wire             rst_ni,
  input  wire             start_i,
  input  wire             ovf_i,
  input  wire [DenW-1:0]  hi_i,
  input  wire [QuotW-1:0] lo_i,
  input  wire [DenW-1:0]  den_i,
  input  wire [BitsW-1:0] qbits_i,  // 1..QuotW
  output wire             done_o,
  output wire [QuotW-1:0] q_o,
  output wire             overflow_o,
  output wire             by_zero_o
);
  reg             busy_q, busy_d;
  reg             done_q, done_d;
  reg             ovf_q, ovf_d;
  reg             zero_q, zero_d;
  reg [QuotW-1:0] lo_q, lo_d;  // lo's remaining bits above, the quotient's below
  reg [DenW:0]    rem_q, rem_d;
  reg [BitsW-1:0] cnt_q, cnt_d;

  wire [QuotW-1:0] ones = ~({QuotW{1'b1}} << qbits_i);
  wire [DenW:0]    rem_sh = {rem_q[DenW-1:0], lo_q[QuotW-1]};
  // rem >= den and rem - den on one subtractor: its borrow is the compare.
  wire [DenW+1:0]  rem_df = {1'b0, rem_sh} - {2'b00, den_i};
  wire             ge = !rem_df[DenW+1];
  wire [DenW:0]    rem_n = ge ? rem_df[DenW:0] : rem_sh;

  always @(*) begin
    {busy_d, ovf_d, zero_d, lo_d, rem_d, cnt_d} = {busy_q, ovf_q, zero_q, lo_q, rem_q, cnt_q};
    done_d = 1'b0;
    if (start_i) begin  // also while busy: the new division replaces the old
      busy_d = 1'b0;
      ovf_d = 1'b0;
      zero_d = 1'b0;
      if (den_i == {DenW{1'b0}}) begin
        zero_d = 1'b1;
        lo_d = ones;
        done_d = 1'b1;
      end else if (ovf_i || hi_i >= den_i) begin
        ovf_d = 1'b1;
        lo_d = ones;
        done_d = 1'b1;
      end else begin
        busy_d = 1'b1;
        lo_d = lo_i;
        rem_d = {1'b0, hi_i};
        cnt_d = qbits_i;
      end
    end else if (busy_q) begin
      rem_d = rem_n;
      lo_d = {lo_q[QuotW-2:0], ge};
      cnt_d = cnt_q - 1'b1;
      if (cnt_q == {{(BitsW - 1){1'b0}}, 1'b1}) begin
        busy_d = 1'b0;
        done_d = 1'b1;
      end
    end
  end

  always @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      {busy_q, done_q, ovf_q, zero_q} <= 4'b0000;
      lo_q <= {QuotW{1'b0}};
      rem_q <= {(DenW + 1){1'b0}};
      cnt_q <= {BitsW{1'b0}};
    end else begin
      {busy_q, done_q, ovf_q, zero_q} <= {busy_d, done_d, ovf_d, zero_d};
      lo_q <= lo_d;
      rem_q <= rem_d;
      cnt_q <= cnt_d;
    end
  end
  assign {done_o, q_o, overflow_o, by_zero_o} = {done_q, lo_q, ovf_q, zero_q};
endmodule
`default_nettype wire
