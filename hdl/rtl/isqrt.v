// isqrt: the bit-serial square root, restoring digit by digit, one result
// bit per clock (model: fxp::sqrt::isqrt): root = floor(sqrt(x)), RootW steps:
// rem <- 4*rem + next two bits of x; trial = 4*root + 1;
// root <- 2*root + (rem >= trial); if so rem -= trial.
`default_nettype none
module isqrt #(
  parameter integer RootW = 21  // result bits; x has 2*RootW bits
) (
  input  wire            clk_i,
  input  wire            rst_ni,
  input  wire            start_i,
  input  wire [2*RootW-1:0] x_i,
  output reg             done_o,
  output reg  [RootW-1:0]   root_o
);
  reg          busy_q;
  reg [2*RootW-1:0] x_q;
  reg [RootW+2:0] rem_q;   // rem <= 2*root < 2^(RootW+1)
  reg [6:0]    cnt_q;

  wire [RootW+4:0] rem_sh = {rem_q, x_q[2*RootW-1 -: 2]};
  wire [RootW+4:0] trial = {3'b000, root_o, 2'b01};
  wire          ge = rem_sh >= trial;
  wire [RootW+4:0] rem_n = ge ? rem_sh - trial : rem_sh;

  always @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      busy_q <= 1'b0;
      done_o <= 1'b0;
      root_o <= {RootW{1'b0}};
      x_q <= {(2 * RootW){1'b0}};
      rem_q <= {(RootW + 3){1'b0}};
      cnt_q <= 7'd0;
    end else begin
      done_o <= 1'b0;
      if (start_i) begin
        busy_q <= 1'b1;
        x_q <= x_i;
        rem_q <= {(RootW + 3){1'b0}};
        root_o <= {RootW{1'b0}};
        cnt_q <= RootW[6:0];
      end else if (busy_q) begin
        rem_q <= rem_n[RootW+2:0];
        root_o <= {root_o[RootW-2:0], ge};
        x_q <= x_q << 2;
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
