// mul_serial: a signed AW x BW multiplier, radix 2, one bit of b a clock
// (the folded solver's multiplier; the parallel one is `a * b`).
//
// {hi, lo} starts as {0, b}; each of BW steps adds a (subtracts it at the
// sign bit of b, whose weight is negative) to hi when lo[0] is set, then
// shifts {hi, lo} right arithmetically; after BW steps it is a * b, exact.
// Handshake: req_i high with the operands held; the next edge loads b, BW
// edges step, then rdy_o is high with p_o for one clock, whose edge is the
// one that consumes the product (rdy_o falls at it). BW + 2 clocks a
// product, from the clock req_i rises to the consuming edge.
`default_nettype none
module mul_serial #(
  parameter integer AW = 64,
  parameter integer BW = 35,
  parameter integer PW = 99   // >= AW + BW; the product sign-extended
) (
  input  wire                 clk_i,
  input  wire                 rst_ni,
  input  wire                 req_i,
  input  wire signed [AW-1:0] a_i,
  input  wire signed [BW-1:0] b_i,
  output wire signed [PW-1:0] p_o,
  output reg                  rdy_o
);
  localparam integer NW = $clog2(BW + 1);
  reg signed [AW:0] hi_q;
  reg [BW-1:0] lo_q;
  reg [NW-1:0] n_q;  // steps to go; 0 idle
  wire signed [AW:0] a_w = {a_i[AW-1], a_i};
  wire last = (n_q == {{(NW - 1){1'b0}}, 1'b1});
  wire signed [AW:0] sum = !lo_q[0] ? hi_q : (last ? hi_q - a_w : hi_q + a_w);
  wire [PW+AW+BW:0] prod = {{PW{hi_q[AW]}}, hi_q, lo_q};
  assign p_o = prod[PW-1:0];  // the product fits AW + BW bits
  always @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      hi_q <= {(AW + 1){1'b0}};
      lo_q <= {BW{1'b0}};
      n_q <= {NW{1'b0}};
      rdy_o <= 1'b0;
    end else if (rdy_o) begin
      rdy_o <= 1'b0;
    end else if (n_q != {NW{1'b0}}) begin
      {hi_q, lo_q} <= {sum[AW], sum, lo_q[BW-1:1]};
      n_q <= n_q - 1'b1;
      rdy_o <= last;
    end else if (req_i) begin
      hi_q <= {(AW + 1){1'b0}};
      lo_q <= b_i;
      n_q <= BW[NW-1:0];
    end
  end
endmodule
`default_nettype wire
