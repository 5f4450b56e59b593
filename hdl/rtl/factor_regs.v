// factor_regs: the factors in force, swapped atomically (all nine
// registers at once) when swap_i is high with a consumed sample. act_* is
// the set that sample uses: the new one on a swap.
`default_nettype none
module factor_regs #(
  parameter integer OFW = 24, parameter integer GW = 22, parameter integer TW = 22, parameter integer RW = 34,
  parameter [GW-1:0] INIT_G = 22'd1048576, parameter [TW-1:0] INIT_T = 22'd1048576,
  parameter [RW-1:0] INIT_R = 34'd0
) (
  input  wire                  clk_i,
  input  wire                  rst_ni,
  input  wire                  swap_i,
  input  wire signed [OFW-1:0] new_o1_i, input wire signed [OFW-1:0] new_o2_i,
  input  wire        [GW-1:0]  new_g1_i, input wire        [GW-1:0]  new_g2_i,
  input  wire        [TW-1:0]  new_t_i,  input wire        [TW-1:0]  new_t1_i,
  input  wire        [RW-1:0]  new_a1_i, input wire        [RW-1:0]  new_a2_i, input wire [RW-1:0] new_r_i,
  output wire signed [OFW-1:0] act_o1_o, output wire signed [OFW-1:0] act_o2_o,
  output wire        [GW-1:0]  act_g1_o, output wire        [GW-1:0]  act_g2_o,
  output wire        [TW-1:0]  act_t_o,  output wire        [TW-1:0]  act_t1_o,
  output wire        [RW-1:0]  act_a1_o, output wire        [RW-1:0]  act_a2_o, output wire [RW-1:0] act_r_o,
  // The registers themselves (the factors before this sample's swap).
  output reg  signed [OFW-1:0] o1_q, output reg signed [OFW-1:0] o2_q,
  output reg         [GW-1:0]  g1_q, output reg        [GW-1:0]  g2_q,
  output reg         [TW-1:0]  t_q,  output reg        [TW-1:0]  t1_q,
  output reg         [RW-1:0]  a1_q, output reg        [RW-1:0]  a2_q, output reg [RW-1:0] r_q
);
  assign act_o1_o = swap_i ? new_o1_i : o1_q;
  assign act_o2_o = swap_i ? new_o2_i : o2_q;
  assign act_g1_o = swap_i ? new_g1_i : g1_q;
  assign act_g2_o = swap_i ? new_g2_i : g2_q;
  assign act_t_o = swap_i ? new_t_i : t_q;
  assign act_t1_o = swap_i ? new_t1_i : t1_q;
  assign act_a1_o = swap_i ? new_a1_i : a1_q;
  assign act_a2_o = swap_i ? new_a2_i : a2_q;
  assign act_r_o = swap_i ? new_r_i : r_q;
  always @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      o1_q <= {OFW{1'b0}}; o2_q <= {OFW{1'b0}};
      g1_q <= INIT_G; g2_q <= INIT_G; t_q <= INIT_T; t1_q <= INIT_T;
      a1_q <= INIT_R; a2_q <= INIT_R; r_q <= INIT_R;
    end else if (swap_i) begin
      o1_q <= new_o1_i; o2_q <= new_o2_i; g1_q <= new_g1_i; g2_q <= new_g2_i;
      t_q <= new_t_i; t1_q <= new_t1_i; a1_q <= new_a1_i; a2_q <= new_a2_i; r_q <= new_r_i;
    end
  end
endmodule
`default_nettype wire
