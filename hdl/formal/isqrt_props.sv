// isqrt_props: the bit-serial square root (hdl/rtl/isqrt.v) against its
// specification under any pattern of starts, for yosys `sat`
// (scripts/formal). Properties, on every clock from reset:
//   * done_o only after a start whose result is still owed;
//   * the result is owed at most RootW + 1 clocks after its start;
//   * at done_o: root² ≤ x < (root + 1)², x the start's input.
// A start while busy restarts the root (the last start's result is owed).
`default_nettype none
module isqrt_props #(
  parameter integer RootW = 5
) (
  input wire clk_i,
  input wire rst_ni,
  input wire start_i,
  input wire [2*RootW-1:0] x_i
);
  wire done;
  wire [RootW-1:0] root;
  isqrt #(.RootW(RootW)) dut (.clk_i, .rst_ni, .start_i, .x_i, .done_o(done), .root_o(root));

  reg owed_q;
  reg [7:0] age_q;
  reg [2*RootW-1:0] x_q;
  always @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      owed_q <= 1'b0;
      age_q <= 8'd0;
      x_q <= 0;
    end else if (start_i) begin
      owed_q <= 1'b1;
      age_q <= 8'd0;
      x_q <= x_i;
    end else begin
      if (done) owed_q <= 1'b0;
      if (age_q != 8'hff) age_q <= age_q + 8'd1;
    end
  end

  wire [2*RootW+1:0] r = {{(RootW + 2){1'b0}}, root};
  wire [2*RootW+1:0] x = {2'b00, x_q};
  always @(*) begin
    if (rst_ni) begin
      assert (!done || owed_q);
      assert (!owed_q || age_q <= RootW);
      if (done && owed_q) assert (r * r <= x && x < (r + 1) * (r + 1));
    end
  end
endmodule
`default_nettype wire
