// coverage: unwrapped sector position of the open window (model:
// online::sector::Coverage). A move to a neighbouring sector steps the
// position by +-1; a jump across two sectors breaks the window. The window
// covers a full electrical cycle when not broken and max - min >= 5.
// restart_i clears the span (the last sector is kept) before visit_i applies.
`default_nettype none
module coverage #(
  parameter integer CountW = 17
) (
  input  wire       clk_i,
  input  wire       rst_ni,
  input  wire       en_i,       // a sample is consumed this cycle
  input  wire       restart_i,  // the window closes before this sample
  input  wire       visit_i,    // the sample is usable
  input  wire [1:0] s_i,
  output wire       full_cycle_o
);
  reg               last_vld_q;
  reg        [1:0]  last_q;
  reg signed [CountW-1:0] pos_q, min_q, max_q;
  reg               broken_q;

  wire signed [CountW-1:0] span = max_q - min_q;
  assign full_cycle_o = !broken_q && (span >= 5);

  reg signed [CountW-1:0] pos_r, min_r, max_r, pos_d, min_d, max_d;
  reg broken_r, broken_d, last_vld_d;
  reg [1:0] last_d, step;
  always @(*) begin
    pos_r = restart_i ? {CountW{1'b0}} : pos_q;
    min_r = restart_i ? {CountW{1'b0}} : min_q;
    max_r = restart_i ? {CountW{1'b0}} : max_q;
    broken_r = restart_i ? 1'b0 : broken_q;
    pos_d = pos_r;
    min_d = min_r;
    max_d = max_r;
    broken_d = broken_r;
    last_d = last_q;
    last_vld_d = last_vld_q;
    step = s_i - last_q;
    if (visit_i) begin
      if (last_vld_q) begin
        if (step == 2'd1) pos_d = pos_r + 1;
        else if (step == 2'd3) pos_d = pos_r - 1;
        else if (step == 2'd2) broken_d = 1'b1;
        if (pos_d < min_r) min_d = pos_d;
        if (pos_d > max_r) max_d = pos_d;
      end
      last_d = s_i;
      last_vld_d = 1'b1;
    end
  end

  always @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      last_vld_q <= 1'b0;
      last_q <= 2'd0;
      pos_q <= {CountW{1'b0}};
      min_q <= {CountW{1'b0}};
      max_q <= {CountW{1'b0}};
      broken_q <= 1'b0;
    end else if (en_i) begin
      last_vld_q <= last_vld_d;
      last_q <= last_d;
      pos_q <= pos_d;
      min_q <= min_d;
      max_q <= max_d;
      broken_q <= broken_d;
    end
  end
endmodule
`default_nettype wire
