// regfile: a register file of 2^AddrW words of Width bits, one write port
// and two synchronous read ports (block RAM: on the iCE40 each read port is
// a bank of SB_RAM40_4K, both banks written alike): the solver FSM's scratch
// words (solver.v) and the solver machine's registers (ucode_cpu.v). Port
// b's bank keeps the low WidthB bits of each word (WidthB <= Width): the
// bits its reader takes.
//
// Write: we_i at an edge stores wd_i at wa_i. Read: re_i at an edge loads
// mem[ra_i] into rda_o and mem[rb_i] into rdb_o; without re_i the outputs
// hold. No user reads a word at the edge that writes it (the FSM's seed
// reads in a step's read phase and writes in its execute phase; the
// machine's reads never see a limb its instruction wrote, which
// fxp::ucode::machine asserts), so the memories carry no_rw_check: Yosys
// adds no read-during-write bypass (169 LUT4 and 169 flip-flops at the FSM's
// widths without it). No reset: a word is read only after it is written.
`default_nettype none
module regfile #(
  parameter integer Width = 81,
  parameter integer WidthB = Width,
  parameter integer AddrW = 4
) (
  input  wire             clk_i,
  input  wire             we_i,
  input  wire [AddrW-1:0] wa_i,
  input  wire [Width-1:0] wd_i,
  input  wire             re_i,
  input  wire [AddrW-1:0] ra_i,
  input  wire [AddrW-1:0] rb_i,
  output reg  [Width-1:0] rda_o,
  output reg  [WidthB-1:0] rdb_o
);
  localparam integer Words = 1 << AddrW;
  (* ram_style = "block", no_rw_check *) reg [Width-1:0] mem_a [0:Words-1];
  (* ram_style = "block", no_rw_check *) reg [WidthB-1:0] mem_b [0:Words-1];

  always @(posedge clk_i) begin
    if (we_i) begin
      mem_a[wa_i] <= wd_i;
      mem_b[wa_i] <= wd_i[WidthB-1:0];
    end
    if (re_i) begin
      rda_o <= mem_a[ra_i];
      rdb_o <= mem_b[rb_i];
    end
  end
endmodule
`default_nettype wire
