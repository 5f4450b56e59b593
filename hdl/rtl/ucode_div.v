// ucode_div: the solver machine's rounded divider (model: fxp::ucode::machine,
// Divr: fxp::divider::div_round_u of the magnitude, the sign restored).
//
// Load: clr_i clears X and Y; set_i takes the numerator's sign s (and +s as
// the carry of its magnitude); each xin_i shifts one numerator limb in at the
// top of X, least significant first, as its magnitude (limb ^ s) + carry;
// each yin_i shifts one denominator limb in at the bottom of Y, most
// significant first. So X holds |num| left-aligned and Y the denominator.
// Steps: go_i starts steps_i restoring steps (16 per numerator limb and one
// more: the rounding's doubled numerator), one a clock, each moving X's top
// bit into the remainder; a quotient bit of 1 at a position above k_i sets
// the overflow (a quotient of more than k + 1 bits, the model's
// num >> k >= den). The clock after the last step rounds: q = (q' + 1) >> 1
// of the k + 1 bits q', failed on Y = 0, an overflow, or q' all ones (then q
// is all ones in k bits); done_o is high from the next clock. Result: ql_o is
// the low limb of (q ^ s) + s, and each qout_i shifts the next one down.
`default_nettype none
module ucode_div #(
  parameter integer XW = 128,  // numerator bits (16 x its most limbs)
  parameter integer YW = 80,   // denominator bits (16 x its most limbs)
  parameter integer QW = 43,   // quotient bits kept: the largest k + 1
  parameter integer SW = 8     // bits of the step count
) (
  input  wire          clk_i,
  input  wire          rst_ni,
  input  wire          clr_i,
  input  wire          set_i,
  input  wire          sgn_i,
  input  wire          xin_i,
  input  wire [15:0]   xl_i,
  input  wire          yin_i,
  input  wire [15:0]   yl_i,
  input  wire          go_i,
  input  wire [SW-1:0] steps_i,
  input  wire [6:0]    k_i,
  output wire          done_o,
  output wire          fail_o,
  input  wire          qout_i,
  output wire [15:0]   ql_o
);
  reg [XW-1:0] x_q;
  reg [YW-1:0] y_q, rem_q;
  reg [QW-1:0] q_q;
  reg          s_q, c_q, ovf_q, busy_q, rnd_q, done_q, fail_q;
  reg [SW-1:0] cnt_q;
  reg [6:0]    k_q;

  // One restoring step: rem2 = 2*rem + X's top bit, compared with Y by the
  // subtractor's borrow.
  wire [YW:0]   rem2 = {rem_q, x_q[XW-1]};
  wire [YW+1:0] diff = {1'b0, rem2} - {2'b00, y_q};
  wire          ge = !diff[YW+1];
  // The quotient bit's position is cnt - 1 (cnt steps to go, this one
  // included); above k it is an overflow.
  wire          high = ({1'b0, cnt_q} > {{(SW - 6){1'b0}}, k_q} + 1'b1);
  // The rounding of q' = q[k:0]: without an overflow no quotient bit above
  // k is set, so q' is q itself; q' all ones (an overflow of q) is q' + 1 =
  // 2^(k+1), bit k of the rounded (q' + 1) >> 1 (with an overflow both are
  // garbage, and the division fails anyway).
  wire [QW:0]   qr = ({1'b0, q_q} + 1'b1) >> 1;
  wire [QW:0]   qr_k = qr >> k_q;  // bit k of qr at bit 0
  wire          q_ones = qr_k[0];
  wire          unused_qr = ^{qr[QW], qr_k[QW:1]};
  wire [QW-1:0] ones_k = ~({QW{1'b1}} << k_q);
  wire          y_zero = (y_q == {YW{1'b0}});
  wire [16:0]   xl_m = {1'b0, xl_i ^ {16{s_q}}} + {16'd0, c_q};
  wire [16:0]   ql_m = {1'b0, q_q[15:0] ^ {16{s_q}}} + {16'd0, c_q};

  // The data registers have no reset: every division clears and loads them
  // before they are read (ql_o is read after done_o). Without it, the clears
  // and loads map onto the flip-flops' own synchronous reset and enable
  // (an iCE40 flip-flop has one reset, asynchronous or synchronous, not
  // both) rather than a LUT a bit: 902 -> 740 LUT4 alone at the default.
  always @(posedge clk_i) begin
    if (clr_i) begin
      x_q <= {XW{1'b0}};
      y_q <= {YW{1'b0}};
    end
    if (xin_i) x_q <= {xl_m[15:0], x_q[XW-1:16]};
    if (yin_i) y_q <= {y_q[YW-17:0], yl_i};
    if (go_i) begin
      rem_q <= {YW{1'b0}};
      q_q <= {QW{1'b0}};
    end else if (busy_q) begin
      rem_q <= ge ? diff[YW-1:0] : rem2[YW-1:0];
      q_q <= {q_q[QW-2:0], ge};
      x_q <= x_q << 1;
    end
    if (rnd_q) q_q <= (y_zero || ovf_q || q_ones) ? ones_k : qr[QW-1:0];
    if (qout_i) q_q <= q_q >> 16;
  end
  always @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      {s_q, c_q, ovf_q, busy_q, rnd_q, done_q, fail_q} <= 7'd0;
      cnt_q <= {SW{1'b0}};
      k_q <= 7'd0;
    end else begin
      rnd_q <= 1'b0;
      if (clr_i) begin
        done_q <= 1'b0;
      end
      if (set_i) begin
        s_q <= sgn_i;
        c_q <= sgn_i;
      end
      if (xin_i) begin
        c_q <= xl_m[16];
      end
      if (go_i) begin
        busy_q <= 1'b1;
        cnt_q <= steps_i;
        k_q <= k_i;
        ovf_q <= 1'b0;
      end else if (busy_q) begin
        if (ge && high) ovf_q <= 1'b1;
        cnt_q <= cnt_q - 1'b1;
        if (cnt_q == {{(SW - 1){1'b0}}, 1'b1}) begin
          busy_q <= 1'b0;
          rnd_q <= 1'b1;
        end
      end
      if (rnd_q) begin
        fail_q <= y_zero || ovf_q || q_ones;
        c_q <= s_q;
        done_q <= 1'b1;
      end
      if (qout_i) begin
        c_q <= ql_m[16];
      end
    end
  end
  assign done_o = done_q;
  assign fail_o = fail_q;
  assign ql_o = ql_m[15:0];
endmodule
`default_nettype wire
