// divider_props: the divider (hdl/rtl/divider.v) against its specification
// under any pattern of starts, for yosys `sat` (scripts/formal). Inputs are
// free on every clock; a start records them. Properties, checked on every
// clock from reset:
//   * done_o only after a start whose result is still owed;
//   * the result is owed at most QuotW + 1 clocks after its start
//     (qbits_i steps, 1..QuotW; an immediate result the next clock);
//   * at done_o: den = 0 → by_zero, the all-ones qbits-bit quotient;
//     hi ≥ den or ovf_i → overflow, all ones; else q = floor(num / den),
//     num = hi·2^qbits + (the top qbits bits of lo, the rest of lo zero), no flag.
// A start while busy restarts the divider (the last start's result is owed).
// The caller holds den_i from a start until its result (assumed).
`default_nettype none
module divider_props #(
  parameter integer DenW = 4,
  parameter integer QuotW = 5
) (
  input wire clk_i,
  input wire rst_ni,
  input wire start_i,
  input wire ovf_i,
  input wire [DenW-1:0] hi_i,
  input wire [QuotW-1:0] lo_i,
  input wire [DenW-1:0] den_i,
  input wire [$clog2(QuotW + 1)-1:0] qbits_i
);
  localparam integer BitsW = $clog2(QuotW + 1);
  localparam integer NumW = DenW + QuotW;
  wire done;
  wire [QuotW-1:0] q;
  wire ovf, zero;
  divider #(.DenW(DenW), .QuotW(QuotW)) dut (
    .clk_i, .rst_ni, .start_i, .ovf_i, .hi_i, .lo_i, .den_i, .qbits_i, .done_o(done), .q_o(q), .overflow_o(ovf),
    .by_zero_o(zero)
  );

  // The caller's contract: 1 ≤ qbits ≤ QuotW at a start, and lo's bits
  // below its top qbits zero (lo left-aligned, as the solver's dsplit
  // shifts it: the divider's lo register then becomes the quotient's).
  always @(*) if (start_i) assume (qbits_i >= 1 && qbits_i <= QuotW);
  always @(*) if (start_i) assume ((lo_i & ~({QuotW{1'b1}} << (QuotW - qbits_i))) == {QuotW{1'b0}});

  reg owed_q;
  reg [7:0] age_q;
  reg [DenW-1:0] h_q, d_q;
  reg [QuotW-1:0] l_q;
  reg [BitsW-1:0] n_q;
  reg o_q;
  // den_i held from a start while its result is owed (the divider keeps no copy).
  always @(*) if (!start_i && owed_q) assume (den_i == d_q);
  always @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      owed_q <= 1'b0;
      age_q <= 8'd0;
      {h_q, d_q, l_q, n_q, o_q} <= 0;
    end else if (start_i) begin
      owed_q <= 1'b1;
      age_q <= 8'd0;
      {h_q, d_q, l_q, n_q, o_q} <= {hi_i, den_i, lo_i, qbits_i, ovf_i};
    end else begin
      if (done) owed_q <= 1'b0;
      if (age_q != 8'hff) age_q <= age_q + 8'd1;
    end
  end

  wire [NumW-1:0] num = ({{QuotW{1'b0}}, h_q} << n_q) | ({{DenW{1'b0}}, l_q} >> (QuotW - n_q));
  wire [QuotW-1:0] ones = ~({QuotW{1'b1}} << n_q);
  wire [NumW-1:0] quot = num / {{QuotW{1'b0}}, d_q};
  always @(*) begin
    if (rst_ni) begin
      assert (!done || owed_q);
      assert (!owed_q || age_q <= QuotW);
      if (done && owed_q) begin
        if (d_q == 0) assert (zero && !ovf && q == ones);
        else if (o_q || h_q >= d_q) assert (ovf && !zero && q == ones);
        else assert (!ovf && !zero && {{DenW{1'b0}}, q} == quot);
      end
    end
  end
endmodule
`default_nettype wire
