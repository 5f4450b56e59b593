// noise_meter: the window's sum of |r2[n] - 2 r2[n-1] + r2[n-2]| over
// consecutive usable samples that moved at most Step (|dx| + |dy|) from the
// one before, and its count (model: fxp::noise::FxNoiseMeter). gap_i (a
// factor swap) breaks the run before this sample, as an unusable sample does
// after it; clear_i restarts the sums before this sample.
`default_nettype none
module noise_meter #(
  parameter integer InW = 23,      // compensated signal width
  parameter integer Rad2W = 47,    // r2 width, unsigned
  parameter integer SumW = 64,     // sum width
  parameter integer CountW = 15,     // count width
  parameter [InW:0]   Step = 0
) (
  input  wire                clk_i,
  input  wire                rst_ni,
  input  wire                en_i,
  input  wire                clear_i,
  input  wire                gap_i,
  input  wire                usable_i,
  input  wire signed [InW-1:0] x_i,
  input  wire signed [InW-1:0] y_i,
  input  wire        [Rad2W-1:0] r2_i,
  output wire        [SumW-1:0]   sum_o,
  output wire        [CountW-1:0] count_o
);
  reg [SumW-1:0]   sum_q;
  reg [CountW-1:0] count_q;
  reg [Rad2W-1:0] r1_q, r0_q;
  reg signed [InW-1:0] px_q, py_q;
  reg [1:0] h_q;  // history valid: [0] newest
  wire [1:0] h = gap_i ? 2'b00 : h_q;
  wire signed [InW:0] dx = $signed({x_i[InW-1], x_i}) - $signed({px_q[InW-1], px_q});
  wire signed [InW:0] dy = $signed({y_i[InW-1], y_i}) - $signed({py_q[InW-1], py_q});
  // |dx| + |dy| = (dx ^ sx) + (dy ^ sy) + sx + sy, s the signs (as in
  // step_gate): one adder takes sy as its carry-in, and sx moves to the
  // compare: l1c + sx <= Step iff l1c <= Step, unless sx and l1c = Step (no
  // incrementers for the absolute values).
  wire [InW:0] xdx = dx ^ {(InW + 1){dx[InW]}};
  wire [InW:0] xdy = dy ^ {(InW + 1){dy[InW]}};
  wire [InW+2:0] l1_cin = {1'b0, xdx, 1'b1} + {1'b0, xdy, dy[InW]};
  wire [InW+1:0] l1c = l1_cin[InW+2:1];
  wire near = (l1c <= {1'b0, Step}) && !(dx[InW] && l1c == {1'b0, Step});
  wire signed [Rad2W+2:0] d2 = $signed({3'b000, r2_i}) - $signed({2'b00, r1_q, 1'b0}) + $signed({3'b000, r0_q});
  wire term = usable_i && h[0] && h[1] && near;
  wire [SumW-1:0]   sum_b = clear_i ? {SumW{1'b0}} : sum_q;
  wire [CountW-1:0] cnt_b = clear_i ? {CountW{1'b0}} : count_q;
  // sum_b + |d2| on one adder with a carry-in: d2 or its complement plus
  // the carry (bit 0 of {s, 1} + {x, c} carries c), no negation in front of
  // the sum (r2 -> d2 -> -d2 -> sum was the design's longest path). term
  // selects after the adder, off its carry chain (gating the adder's input
  // with it made dx -> |dx| + |dy| -> term -> the 64-bit sum the longest).
  wire neg = d2[Rad2W+2];
  wire [SumW-1:0] ad2_x = {{(SumW - Rad2W - 3){1'b0}}, d2 ^ {(Rad2W + 3){neg}}};  // |d2| - neg, >= 0
  wire [SumW:0]   sum_cin = {sum_b, 1'b1} + {ad2_x, neg};
  wire [SumW-1:0] sum_d = term ? sum_cin[SumW:1] : sum_b;
  wire [CountW-1:0] count_d = term ? cnt_b + {{(CountW - 1){1'b0}}, 1'b1} : cnt_b;
  // The history: a usable sample shifts in, an unusable one empties it.
  wire [Rad2W-1:0]     r1_d = usable_i ? r2_i : r1_q;
  wire [Rad2W-1:0]     r0_d = usable_i ? r1_q : r0_q;
  wire signed [InW-1:0] px_d = usable_i ? x_i : px_q;
  wire signed [InW-1:0] py_d = usable_i ? y_i : py_q;
  wire [1:0]           h_d = usable_i ? {h[0], 1'b1} : 2'b00;

  always @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      r1_q <= {Rad2W{1'b0}};
      r0_q <= {Rad2W{1'b0}};
      px_q <= {InW{1'b0}};
      py_q <= {InW{1'b0}};
      h_q <= 2'b00;
      sum_q <= {SumW{1'b0}};
      count_q <= {CountW{1'b0}};
    end else if (en_i) begin
      {r1_q, r0_q, px_q, py_q, h_q} <= {r1_d, r0_d, px_d, py_d, h_d};
      sum_q <= sum_d;
      count_q <= count_d;
    end
  end
  assign sum_o = sum_q;
  assign count_o = count_q;
endmodule
`default_nettype wire
