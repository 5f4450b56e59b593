// noise_meter: the window's sum of |r2[n] - 2 r2[n-1] + r2[n-2]| over
// consecutive usable samples that moved at most Step (|dx| + |dy|) from the
// one before, and its count (model: fxp::noise::FxNoiseMeter). gap_i (a
// factor swap) breaks the run before this sample, as an unusable sample does
// after it; clear_i restarts the sums before this sample.
//
// Split = 0: the sums take the sample's term at its edge (a sample a clock
// may come). Split = 1 (the folded schedule, samples at least two clocks
// apart): the edge of en_i registers the term (|d2| with its select
// applied) and zeroes the sums if clear_i; the clock after it adds the term.
// So the clear is the flip-flops' own synchronous reset and the select is
// before a register, not two LUT levels around the sum's carry chain.
// sum_o/count_o hold the sums up to the sample before en_i's from its edge
// until the clock after, then up to it; a reset zeroes them at the first
// clock after it.
`default_nettype none
module noise_meter #(
  parameter integer InW = 23,      // compensated signal width
  parameter integer Rad2W = 47,    // r2 width, unsigned
  parameter integer SumW = 64,     // sum width
  parameter integer CountW = 15,     // count width
  parameter [InW:0]   Step = 0,
  parameter integer Split = 0      // 1: the sums' add in the clock after en_i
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
  // |d2| - neg, >= 0, and neg its carry: sum + |d2| on one adder with a
  // carry-in (bit 0 of {s, 1} + {x, c} carries c), no negation in front of
  // the sum (r2 -> d2 -> -d2 -> sum was the design's longest path).
  wire neg = d2[Rad2W+2];
  wire [Rad2W+2:0] ad2 = d2 ^ {(Rad2W + 3){neg}};
  generate
    if (Split == 0) begin : g_one
      wire [CountW-1:0] one = {{(CountW - 1){1'b0}}, 1'b1};
      // term selects after the adder, off its carry chain (gating the
      // adder's input with it made dx -> |dx| + |dy| -> term -> the 64-bit
      // sum the longest path).
      wire [SumW-1:0]   sum_b = clear_i ? {SumW{1'b0}} : sum_q;
      wire [CountW-1:0] cnt_b = clear_i ? {CountW{1'b0}} : count_q;
      wire [SumW:0]     sum_cin = {sum_b, 1'b1} + {{(SumW - Rad2W - 3){1'b0}}, ad2, neg};
      always @(posedge clk_i or negedge rst_ni) begin
        if (!rst_ni) begin
          sum_q <= {SumW{1'b0}};
          count_q <= {CountW{1'b0}};
        end else if (en_i) begin
          sum_q <= term ? sum_cin[SumW:1] : sum_b;
          count_q <= term ? cnt_b + one : cnt_b;
        end
      end
    end else begin : g_split
      // The term registered with its select (0 when it does not count),
      // added in the clock after the edge (add_q); the sums without a reset
      // of their own: init_q zeroes them at the first clock after a reset,
      // and a clear at en_i's edge.
      reg [Rad2W+2:0] a_q;
      reg             c_q, t_q, add_q, init_q;
      wire [SumW:0]   sum_cin = {sum_q, 1'b1} + {{(SumW - Rad2W - 3){1'b0}}, a_q, c_q};
      always @(posedge clk_i or negedge rst_ni) begin
        if (!rst_ni) {add_q, init_q} <= 2'b01;
        else {add_q, init_q} <= {en_i, 1'b0};
      end
      always @(posedge clk_i) begin
        if (en_i) {a_q, c_q, t_q} <= {ad2 & {(Rad2W + 3){term}}, neg && term, term};
        if (init_q || (en_i && clear_i)) begin
          sum_q <= {SumW{1'b0}};
          count_q <= {CountW{1'b0}};
        end else if (add_q) begin
          sum_q <= sum_cin[SumW:1];
          count_q <= count_q + {{(CountW - 1){1'b0}}, t_q};
        end
      end
    end
  endgenerate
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
    end else if (en_i) begin
      {r1_q, r0_q, px_q, py_q, h_q} <= {r1_d, r0_d, px_d, py_d, h_d};
    end
  end
  assign sum_o = sum_q;
  assign count_o = count_q;
endmodule
`default_nettype wire
