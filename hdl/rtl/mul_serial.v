// mul_serial: a signed OpAW x OpBW multiplier, radix 2, one bit of b a clock
// (the folded solver's multiplier; the parallel one is `a * b`).
//
// {hi, lo} starts as {0, b}; each of OpBW steps adds a (subtracts it at the
// sign bit of b, whose weight is negative) to hi when lo[0] is set, then
// shifts {hi, lo} right arithmetically; after OpBW steps it is a * b, exact.
// Handshake: req_i high with the operands held; the next edge loads b, OpBW
// edges step, then rdy_o is high with p_o for one clock, whose edge is the
// one that consumes the product (rdy_o falls at it). OpBW + 2 clocks a
// product, from the clock req_i rises to the consuming edge.
`default_nettype none
module mul_serial #(
  parameter integer OpAW = 64,
  parameter integer OpBW = 35,
  parameter integer ProdW = 99   // >= OpAW + OpBW; the product sign-extended
) (
  input  wire                 clk_i,
  input  wire                 rst_ni,
  input  wire                 req_i,
  input  wire signed [OpAW-1:0] a_i,
  input  wire signed [OpBW-1:0] b_i,
  output wire signed [ProdW-1:0] p_o,
  output wire                 rdy_o
);
  localparam integer CountW = $clog2(OpBW + 1);
  reg signed [OpAW:0] hi_q;
  reg [OpBW-1:0] lo_q;
  reg [CountW-1:0] n_q;  // steps to go; 0 idle
  wire signed [OpAW:0] a_w = {a_i[OpAW-1], a_i};
  wire last = (n_q == {{(CountW - 1){1'b0}}, 1'b1});
  // hi + a, hi - a (at b's sign bit) or hi, on one adder with a carry-in:
  // bit 0 of {hi, 1} + {x ^ sub, sub} carries sub (hi - a = hi + ~a + 1).
  wire sub = lo_q[0] && last;
  wire [OpAW:0] a_x = (lo_q[0] ? a_w : {(OpAW + 1){1'b0}}) ^ {(OpAW + 1){sub}};
  wire [OpAW+1:0] sum_cin = {hi_q, 1'b1} + {a_x, sub};
  wire signed [OpAW:0] sum = sum_cin[OpAW+1:1];
  wire [ProdW+OpAW+OpBW:0] prod = {{ProdW{hi_q[OpAW]}}, hi_q, lo_q};
  assign p_o = prod[ProdW-1:0];  // the product fits OpAW + OpBW bits
  reg signed [OpAW:0]  hi_d;
  reg        [OpBW-1:0] lo_d;
  reg        [CountW-1:0] n_d;
  reg                   rdy_q, rdy_d;
  always @(*) begin
    {hi_d, lo_d, n_d} = {hi_q, lo_q, n_q};
    rdy_d = 1'b0;
    if (rdy_q) begin
      rdy_d = 1'b0;
    end else if (n_q != {CountW{1'b0}}) begin
      {hi_d, lo_d} = {sum[OpAW], sum, lo_q[OpBW-1:1]};
      n_d = n_q - 1'b1;
      rdy_d = last;
    end else if (req_i) begin
      hi_d = {(OpAW + 1){1'b0}};
      lo_d = b_i;
      n_d = OpBW[CountW-1:0];
    end
  end
  always @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      hi_q <= {(OpAW + 1){1'b0}};
      lo_q <= {OpBW{1'b0}};
      n_q <= {CountW{1'b0}};
      rdy_q <= 1'b0;
    end else begin
      hi_q <= hi_d;
      lo_q <= lo_d;
      n_q <= n_d;
      rdy_q <= rdy_d;
    end
  end
  assign rdy_o = rdy_q;
endmodule
`default_nettype wire
