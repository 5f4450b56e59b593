// isqrt: the bit-serial square root, restoring digit by digit, one result
// bit per clock (model: fxp::sqrt::isqrt): root = floor(sqrt(x)), RootW steps:
// rem <- 4*rem + next two bits of x; trial = 4*root + 1;
// root <- 2*root + (rem >= trial); if so rem -= trial.
`default_nettype none
module isqrt #(
  parameter integer RootW = 21,  // result bits; x has 2*RootW bits
  parameter integer CntW = $clog2(RootW + 1)
) (
  input  wire               clk_i,
  input  wire               rst_ni,
  input  wire               start_i,
  input  wire [2*RootW-1:0] x_i,
  output wire               done_o,
  output wire [RootW-1:0]   root_o
);
  reg               busy_q, busy_d;
  reg               done_q, done_d;
  reg [RootW-1:0]   root_q, root_d;
  reg [2*RootW-1:0] x_q, x_d;
  reg [RootW+2:0]   rem_q, rem_d;  // rem <= 2*root < 2^(RootW+1)
  reg [CntW-1:0]    cnt_q, cnt_d;

  wire [RootW+4:0] rem_sh = {rem_q, x_q[2*RootW-1 -: 2]};
  wire [RootW+4:0] trial = {3'b000, root_q, 2'b01};
  // rem >= trial and rem - trial on one subtractor: its borrow is the compare.
  wire [RootW+5:0] rem_df = {1'b0, rem_sh} - {1'b0, trial};
  wire             ge = !rem_df[RootW+5];
  wire [RootW+4:0] rem_n = ge ? rem_df[RootW+4:0] : rem_sh;

  always @(*) begin
    {busy_d, root_d, x_d, rem_d, cnt_d} = {busy_q, root_q, x_q, rem_q, cnt_q};
    done_d = 1'b0;
    if (start_i) begin
      busy_d = 1'b1;
      x_d = x_i;
      rem_d = {(RootW + 3){1'b0}};
      root_d = {RootW{1'b0}};
      cnt_d = RootW[CntW-1:0];
    end else if (busy_q) begin
      rem_d = rem_n[RootW+2:0];
      root_d = {root_q[RootW-2:0], ge};
      x_d = x_q << 2;
      cnt_d = cnt_q - 1'b1;
      if (cnt_q == {{(CntW - 1){1'b0}}, 1'b1}) begin
        busy_d = 1'b0;
        done_d = 1'b1;
      end
    end
  end

  always @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      {busy_q, done_q} <= 2'b00;
      cnt_q <= {CntW{1'b0}};
    end else begin
      {busy_q, done_q} <= {busy_d, done_d};
      cnt_q <= cnt_d;
    end
  end
  // The data registers have no reset: a start loads them before they are
  // read (root_o is read at done_o, after one). Without it their start and
  // step selects map onto the flip-flops' own synchronous reset and enable
  // (an iCE40 flip-flop has one reset, asynchronous or synchronous, not
  // both): 141 -> 96 LUT4 at the default.
  always @(posedge clk_i) begin
    root_q <= root_d;
    x_q <= x_d;
    rem_q <= rem_d;
  end
  assign {done_o, root_o} = {done_q, root_q};
endmodule
`default_nettype wire
