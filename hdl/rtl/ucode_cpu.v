// ucode_cpu: the solver machine (model: fxp::ucode::machine), which runs the
// program fxp::ucode::program writes for the configuration (the Rom
// parameter, from the generated header): 16-bit limbs in a 256-word register
// file (two block-RAM banks, one a read port), one instruction at a time,
// its limbs least significant first with the carry chained, reads past a
// value's limbs giving its sign limb; products on one 16 x 16 multiplier,
// rounded divisions on ucode_div, square roots on isqrt, saturations in two
// passes. The clocks of every instruction are the machine's (clocks()): the
// word of the next instruction is fetched in the last clock of this one.
//
// Instruction word (fxp::ucode::encode): op [4:0], d [12:5], a [20:13],
// b [28:21], na [32:29], nb [36:33], n [40:37], k [47:41]; an immediate is
// [44:29], a branch's target [40:29] and its condition d[2:0]; a port is b.
// Ports: in_port_o / in_limb_o select the limb in_data_i the parent supplies
// (combinationally, in the same clock); out_we_o writes out_data_o to limb
// out_limb_o of output port out_port_o. While the machine is stopped,
// ld_we_i writes ld_wd_i into register ld_wa_i (the parent's loader: the
// program's preloaded registers, fxp::ucode::program::Program::preloads).
`default_nettype none
module ucode_cpu #(
  parameter integer Depth = 1024,  // program words (a power of two)
  parameter integer PcW = 10,      // clog2(Depth)
  parameter [Depth*48-1:0] Rom = {Depth{48'd0}},
  parameter integer XL = 8,        // limbs of the divider's numerator register
  parameter integer YL = 5,        // limbs of its denominator register
  parameter integer QW = 43,       // quotient bits kept (the largest k + 1)
  parameter integer SqrtW = 21     // the square root's result bits (every Sqrt's k)
) (
  input  wire        clk_i,
  input  wire        rst_ni,
  input  wire        start_i,
  output reg         done_o,
  output wire [7:0]  in_port_o,
  output wire [3:0]  in_limb_o,
  input  wire [15:0] in_data_i,
  output reg         out_we_o,
  output reg  [7:0]  out_port_o,
  output reg  [3:0]  out_limb_o,
  output reg  [15:0] out_data_o,
  input  wire        ld_we_i,
  input  wire [7:0]  ld_wa_i,
  input  wire [15:0] ld_wd_i
);
  localparam [4:0] O_HALT = 5'd0, O_ADD = 5'd1, O_SUB = 5'd2, O_AND = 5'd3, O_OR = 5'd4, O_TST = 5'd5,
                   O_SHR = 5'd6, O_SHL = 5'd7, O_SHRV = 5'd8, O_SHLV = 5'd9, O_ADDB = 5'd10, O_MUL = 5'd11,
                   O_EXT = 5'd12, O_LDI = 5'd13, O_IN = 5'd14, O_OUT = 5'd15, O_LDT = 5'd16, O_DIVU = 5'd17,
                   O_DIVS = 5'd18, O_SQRT = 5'd19, O_SATS = 5'd20, O_SATU = 5'd21, O_BR = 5'd22;

  // ---- program ----
  (* rom_style = "block" *) reg [47:0] rom [0:Depth-1];
  integer ri;
  initial begin
    for (ri = 0; ri < Depth; ri = ri + 1) rom[ri] = Rom[ri*48 +: 48];
  end
  reg  [47:0]    ins_q;
  // The fetch: word 0 at the start, the next word in an instruction's last
  // clock (none after HALT); one read port, so that it is one block RAM.
  wire           fetch;
  wire [PcW-1:0] fetch_pc;
  always @(posedge clk_i) if (fetch) ins_q <= rom[fetch_pc];
  reg  [PcW-1:0] pc_q;
  reg            run_q;
  reg  [7:0]     c_q;   // clock within the instruction (within a row: MUL)
  reg  [3:0]     j_q;   // MUL's row
  wire [4:0] op = ins_q[4:0];
  wire [7:0] fd = ins_q[12:5], fa = ins_q[20:13], fb = ins_q[28:21];
  wire [3:0] fna = ins_q[32:29], fnb = ins_q[36:33], fn = ins_q[40:37];
  wire [6:0] fk = ins_q[47:41];
  wire [15:0] imm = ins_q[44:29];
  wire [11:0] tgt = ins_q[40:29];
  wire [2:0] cond = ins_q[7:5];

  // ---- register file ----
  reg        we;
  reg  [7:0] wa, ra, rb;
  reg  [15:0] wd;
  wire [15:0] rda, rdb;
  // The machine writes only while it runs (its instruction register holds
  // the last word, or none, when it is stopped); the loader only then.
  wire        rf_we = run_q ? we : ld_we_i;
  wire [7:0]  rf_wa = run_q ? wa : ld_wa_i;
  wire [15:0] rf_wd = run_q ? wd : ld_wd_i;
  regfile #(.Width(16), .WidthB(16), .AddrW(8)) u_rf (
    .clk_i, .we_i(rf_we), .wa_i(rf_wa), .wd_i(rf_wd), .re_i(1'b1), .ra_i(ra), .rb_i(rb), .rda_o(rda), .rdb_o(rdb)
  );
  // A read past a value's limbs reads its last limb and gives that limb's
  // sign; a read below limb 0 gives 0 (a left shift's low limbs). The kind of
  // each port's read is kept for the clock its data arrives.
  reg  [1:0] ka_d, kb_d, ka_q, kb_q;  // 0 the limb, 1 its sign, 2 zero
  function automatic [15:0] fill(input [15:0] v, input [1:0] kind);
    fill = (kind == 2'd2) ? 16'd0 : (kind == 2'd1) ? {16{v[15]}} : v;
  endfunction
  wire [15:0] da = fill(rda, ka_q), db = fill(rdb, kb_q);
  // The address of limb idx (signed) of a cnt-limb value at base.
  // The index is clamped to the value's last limb before one address adder.
  function automatic [9:0] limb_at(input [7:0] base, input signed [9:0] idx, input [3:0] cnt);
    // [9:8] kind, [7:0] address
    reg past;
    reg [3:0] at;
    begin
      past = (idx >= $signed({6'd0, cnt}));
      at = past ? cnt - 4'd1 : idx[3:0];
      limb_at = {(idx < 0) ? 2'd2 : past ? 2'd1 : 2'd0, base + {4'd0, at}};
    end
  endfunction

  // ---- flags ----
  reg neg_q, zero_q, fail_q, carry_q;
  reg [16:0] mcarry_q;  // MUL's carry
  reg [15:0] m_q;       // MUL's multiplier limb
  reg [6:0]  amt_q;     // SHRV/SHLV's shift

  // ---- the shifts: k or the register's amount; q limbs and r bits ----
  wire       varsh = (op == O_SHRV) || (op == O_SHLV);
  wire [6:0] sh = varsh ? ((c_q == 8'd1) ? rdb[6:0] : amt_q) : fk;
  wire signed [9:0] shq = {7'd0, sh[6:4]};
  wire [3:0] shr_ = sh[3:0];
  wire       right = (op == O_SHR) || (op == O_SHRV);
  wire       left = (op == O_SHL) || (op == O_SHLV);
  wire       vec = (op == O_ADD) || (op == O_SUB) || (op == O_AND) || (op == O_OR) || (op == O_TST) || right || left
                || (op == O_ADDB);
  // The limb read (li) and the limb processed (pi) this clock.
  wire [7:0] skip = varsh ? 8'd1 : 8'd0;
  wire signed [9:0] li = $signed({2'b00, c_q}) - $signed({2'b00, skip});
  wire signed [9:0] pi = li - 10'sd1;
  // One funnel for both directions: port b reads the upper limb and port a
  // the lower one, so a right shift by r is {db, da} >> r and a left shift
  // by r, the upper half of {db, da} << r, is {db, da} >> (16 - r).
  wire [4:0]  fun_amt = right ? {1'b0, shr_} : 5'd16 - {1'b0, shr_};
  wire [31:0] fun = {db, da} >> fun_amt;
  wire        unused_fun = ^{fun[31:16], tgt};
  wire [15:0] bit_k = (pi[7:0] == {5'd0, fk[6:4]}) ? (16'd1 << fk[3:0]) : 16'd0;
  wire [15:0] opb = (op == O_ADDB) ? bit_k : (op == O_SUB) ? ~db : db;
  wire [16:0] sum = {1'b0, da} + {1'b0, opb} + {16'd0, (pi == 10'sd0) ? (op == O_SUB) : carry_q};
  reg  [15:0] vres;
  always @(*) begin
    case (op)
      O_AND: vres = da & db;
      O_OR: vres = da | db;
      O_TST: vres = da;
      O_SHR, O_SHRV, O_SHL, O_SHLV: vres = fun[15:0];
      default: vres = sum[15:0];
    endcase
  end

  // ---- MUL: row j of n - j limbs, t = D + A*M + carry ----
  wire [31:0] prod = da * m_q;
  wire [32:0] mt = {17'd0, (j_q == 4'd0) ? 16'd0 : db} + {1'b0, prod} + {16'd0, mcarry_q};
  wire [7:0]  row_n = {4'd0, fn} - {4'd0, j_q};  // limbs of this row

  // ---- SAT: the bits of limb i at or above bit p of the value: with p's
  // limb L = p >> 4 and bit b = p & 15, all of them above limb L, none below
  // it, and in limb L those from bit b up (the same as d = p - 16i: all for
  // d <= 0, none for d >= 16, else from bit d up; a compare of 4-bit limb
  // numbers rather than a 13-bit difference) ----
  function automatic [15:0] above(input [7:0] i, input [7:0] p);
    begin
      if (i[7:4] != 4'd0 || i[3:0] > p[7:4]) above = 16'hffff;
      else if (i[3:0] == p[7:4]) above = 16'hffff << p[3:0];
      else above = 16'h0000;
    end
  endfunction
  reg sat_z_q, sat_o_q, sat_s_q;  // the bits above all 0, all 1; the sign
  wire sgn_op = (op == O_SATS);
  wire [7:0] satp = sgn_op ? {1'b0, fk} - 8'd1 : {1'b0, fk};
  wire        sat_p2 = (c_q >= {4'd0, fna} + 8'd2);  // pass 2 (the write)
  wire [15:0] hi_m = above(sat_p2 ? c_q - {4'd0, fna} - 8'd2 : pi[7:0], satp);

  // ---- the divider and the square root ----
  localparam integer XW = 16 * XL, YW = 16 * YL;
  reg dv_clr, dv_set, dv_xin, dv_yin, dv_go, dv_qout;
  wire dv_done, dv_fail;
  wire [15:0] dv_ql;
  ucode_div #(.XW(XW), .YW(YW), .QW(QW), .SW(8)) u_div (
    .clk_i, .rst_ni, .clr_i(dv_clr), .set_i(dv_set), .sgn_i(rda[15] && (op == O_DIVS)), .xin_i(dv_xin),
    .xl_i(da), .yin_i(dv_yin), .yl_i(db), .go_i(dv_go), .steps_i({fna, 4'd0} + 8'd1), .k_i(fk),
    .done_o(dv_done), .fail_o(dv_fail), .qout_i(dv_qout), .ql_o(dv_ql)
  );
  reg  [2*SqrtW-1:0] sx_q;
  reg  sq_go;
  wire sq_done;
  wire [SqrtW-1:0] sq_root;
  isqrt #(.RootW(SqrtW)) u_sqrt (.clk_i, .rst_ni, .start_i(sq_go), .x_i(sx_q), .done_o(sq_done), .root_o(sq_root));
  wire [31:0] root32 = {{(32 - SqrtW){1'b0}}, sq_root};
  reg  sq_fin_q;  // the root is in

  // ---- sequencing ----
  // The divider's phases: load until L = max(na + 1, nb), go at L + 1.
  wire [7:0] dl = ({4'd0, fna} + 8'd1 > {4'd0, fnb}) ? {4'd0, fna} + 8'd1 : {4'd0, fnb};
  reg        last;  // this clock ends the instruction
  // The reads through limb_at: one per port, its index, count and base by
  // the instruction (one address adder and compare per port).
  reg              ua, ub;
  reg signed [9:0] ia, ib;
  reg  [3:0]       ca, cb;
  reg  [7:0]       bb;
  reg [PcW-1:0] pc_d;
  reg        take;
  assign fetch = run_q ? (last && op != O_HALT) : start_i;
  assign fetch_pc = run_q ? pc_d : {PcW{1'b0}};
  assign in_port_o = fb;
  assign in_limb_o = c_q[3:0];

  always @(*) begin
    {we, wa, wd} = {1'b0, 8'd0, 16'd0};
    {ka_d, ra} = {2'd0, 8'd0};
    {kb_d, rb} = {2'd0, 8'd0};
    {dv_clr, dv_set, dv_xin, dv_yin, dv_go, dv_qout, sq_go} = 7'd0;
    {ua, ub, ia, ib, ca, cb, bb} = {2'b00, 10'sd0, 10'sd0, fna, fnb, fb};
    last = 1'b0;
    take = 1'b0;
    case (cond)
      3'd0: take = 1'b1;
      3'd1: take = neg_q;
      3'd2: take = !neg_q;
      3'd3: take = zero_q;
      3'd4: take = !zero_q;
      3'd5: take = neg_q || zero_q;
      3'd6: take = !neg_q && !zero_q;
      default: take = fail_q;
    endcase
    pc_d = (op == O_BR && take) ? tgt[PcW-1:0] : pc_q + 1'b1;
    if (vec) begin
      // Reads of limb li (c < n + skip), processing of limb pi (pi >= 0).
      if (varsh && c_q == 8'd0) rb = fb;
      if (li >= 0 && li < $signed({6'd0, fn})) begin
        {ua, ub} = 2'b11;
        if (right) begin
          {ia, ib, bb, cb} = {li + shq, li + shq + 10'sd1, fa, fna};
        end else if (left) begin
          {ia, ib, bb, cb} = {li - shq - 10'sd1, li - shq, fa, fna};
        end else begin
          {ia, ib} = {li, li};
        end
      end
      if (pi >= 0) begin
        we = (op != O_TST);
        wa = fd + pi[7:0];
        wd = vres;
      end
      last = (pi == $signed({6'd0, fn}) - 10'sd1);
    end else begin
      case (op)
        O_LDI: begin
          {we, wa, wd} = {1'b1, fd, imm};
          last = 1'b1;
        end
        O_BR, O_HALT: last = 1'b1;
        O_IN: begin
          {we, wa, wd} = {1'b1, fd + c_q, in_data_i};
          last = (c_q == {4'd0, fn} - 8'd1);
        end
        O_OUT: begin
          if (c_q < {4'd0, fn}) {ua, ia, ca} = {1'b1, $signed({2'b00, c_q}), fn};
          last = (c_q == {4'd0, fn});
        end
        O_LDT: begin
          if (c_q == 8'd0) rb = fb;
          if (c_q == 8'd1) ra = fa + rdb[7:0];
          if (c_q == 8'd2) {we, wa, wd} = {1'b1, fd, da};
          last = (c_q == 8'd2);
        end
        O_EXT: begin
          // The last limb, read at every clock (no write reaches it).
          ra = fd + {4'd0, fna} - 8'd1;
          if (c_q != 8'd0) {we, wa, wd} = {1'b1, fd + {4'd0, fna} + c_q - 8'd1, {16{rda[15]}}};
          last = (c_q == {4'd0, fn} - {4'd0, fna});
        end
        O_MUL: begin
          // c = 0: read b's limb j; c = 1 .. row_n: read a's limb c - 1 and
          // D's limb j + c - 1; c = 2 .. row_n + 1: process limb c - 2.
          if (c_q == 8'd0) {ub, ib} = {1'b1, $signed({6'd0, j_q})};
          else if (c_q <= row_n) begin
            {ua, ia} = {1'b1, $signed({2'b00, c_q}) - 10'sd1};
            rb = fd + {4'd0, j_q} + c_q - 8'd1;
          end
          if (c_q >= 8'd2) {we, wa, wd} = {1'b1, fd + {4'd0, j_q} + c_q - 8'd2, mt[15:0]};
          last = (c_q == row_n + 8'd1) && (j_q == fn - 4'd1);
        end
        O_DIVU, O_DIVS: begin
          // c = 0: clear, read a's top limb; c = 1: its sign; a's limbs at
          // c = 1 .. na (in at 2 .. na + 1); b's from the top at c = 0 .. nb - 1
          // (in at 1 .. nb); steps from go at dl + 1; then the limbs out.
          if (c_q == 8'd0) begin
            dv_clr = 1'b1;
            ra = fa + {4'd0, fna} - 8'd1;
          end
          if (c_q == 8'd1) dv_set = 1'b1;
          if (c_q >= 8'd1 && c_q <= {4'd0, fna}) ra = fa + c_q - 8'd1;
          if (c_q >= 8'd2 && c_q <= {4'd0, fna} + 8'd1) dv_xin = 1'b1;
          if (c_q < {4'd0, fnb}) rb = fb + {4'd0, fnb} - 8'd1 - c_q;
          if (c_q >= 8'd1 && c_q <= {4'd0, fnb}) dv_yin = 1'b1;
          if (c_q == dl + 8'd1) dv_go = 1'b1;
          if (dv_done && c_q > dl + 8'd1) begin
            {we, wa, wd} = {1'b1, fd + qi_q, dv_ql};
            dv_qout = 1'b1;
            last = (qi_q == {4'd0, fn} - 8'd1);
          end
        end
        O_SQRT: begin
          // a's limbs from the top at c = 0 .. na - 1 (in at 1 .. na); the
          // root from na + 1; its limbs out once done.
          if (c_q < {4'd0, fna}) ra = fa + {4'd0, fna} - 8'd1 - c_q;
          if (c_q == {4'd0, fna} + 8'd1) sq_go = 1'b1;
          if (sq_done || sq_fin_q) begin
            {we, wa, wd} = {1'b1, fd + qi_q, (qi_q == 8'd0) ? root32[15:0] : (qi_q == 8'd1) ? root32[31:16] : 16'd0};
            last = (qi_q == {4'd0, fn} - 8'd1);
          end
        end
        O_SATS, O_SATU: begin
          // Pass 1: a's limbs at c = 0 .. na - 1, tested at 1 .. na; pass 2:
          // read at na + 1 .. na + n, written at na + 2 .. na + n + 1.
          if (c_q < {4'd0, fna}) {ua, ia} = {1'b1, $signed({2'b00, c_q})};
          if (c_q >= {4'd0, fna} + 8'd1 && c_q <= {4'd0, fna} + {4'd0, fn})
            {ua, ia} = {1'b1, $signed({2'b00, c_q}) - $signed({6'd0, fna}) - 10'sd1};
          if (c_q >= {4'd0, fna} + 8'd2) begin
            we = 1'b1;
            wa = fd + c_q - {4'd0, fna} - 8'd2;
            wd = sat_w;
          end
          last = (c_q == {4'd0, fna} + {4'd0, fn} + 8'd1);
        end
        default: last = 1'b1;
      endcase
    end
    if (ua) {ka_d, ra} = limb_at(fa, ia, ca);
    if (ub) {kb_d, rb} = limb_at(bb, ib, cb);
  end

  // The saturation's write of limb i (pass 2): the value, or its rail.
  reg  [7:0]  qi_q;  // a result limb (DIV, SQRT)
  wire [15:0] hi_w = hi_m;
  wire        s_fits = sgn_op ? (sat_s_q ? sat_o_q : sat_z_q) : (!sat_s_q && sat_z_q);
  wire [15:0] sat_w = s_fits ? da : sgn_op ? (sat_s_q ? hi_w : ~hi_w) : (sat_s_q ? 16'd0 : ~hi_w);

  always @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      {run_q, done_o, out_we_o} <= 3'b000;
      pc_q <= {PcW{1'b0}};
      {c_q, j_q, qi_q} <= {8'd0, 4'd0, 8'd0};
      {neg_q, zero_q, fail_q, carry_q} <= 4'b0000;
      {ka_q, kb_q} <= 4'd0;
      {mcarry_q, m_q, amt_q} <= {17'd0, 16'd0, 7'd0};
      {sat_z_q, sat_o_q, sat_s_q, sq_fin_q} <= 4'b0000;
      sx_q <= {(2 * SqrtW){1'b0}};
      {out_port_o, out_limb_o, out_data_o} <= {8'd0, 4'd0, 16'd0};
    end else begin
      done_o <= 1'b0;
      out_we_o <= 1'b0;
      {ka_q, kb_q} <= {ka_d, kb_d};
      if (!run_q) begin
        if (start_i) begin
          run_q <= 1'b1;
          pc_q <= {PcW{1'b0}};
          c_q <= 8'd0;
          j_q <= 4'd0;
          qi_q <= 8'd0;
        end
      end else begin
        c_q <= c_q + 1'b1;
        // Vector flags and carry.
        if (vec && pi >= 0) begin
          carry_q <= sum[16];
          neg_q <= vres[15];
          zero_q <= ((pi == 10'sd0) || zero_q) && (vres == 16'd0);
        end
        if (varsh && c_q == 8'd1) amt_q <= rdb[6:0];
        if (op == O_OUT && c_q >= 8'd1) begin
          out_we_o <= 1'b1;
          out_port_o <= fb;
          out_limb_o <= c_q[3:0] - 4'd1;
          out_data_o <= da;
        end
        if (op == O_MUL) begin
          if (c_q == 8'd0) mcarry_q <= 17'd0;
          if (c_q == 8'd1) m_q <= db;
          if (c_q >= 8'd2) mcarry_q <= mt[32:16];
          if (c_q == row_n + 8'd1) begin
            c_q <= 8'd0;
            j_q <= j_q + 1'b1;
          end
        end
        if ((op == O_DIVU || op == O_DIVS) && dv_done && c_q > dl + 8'd1) begin
          qi_q <= qi_q + 1'b1;
          fail_q <= dv_fail;
        end
        if (op == O_SQRT) begin
          if (c_q >= 8'd1 && c_q <= {4'd0, fna}) sx_q <= {sx_q[2*SqrtW-17:0], rda};
          if (sq_done) sq_fin_q <= 1'b1;
          if (sq_done || sq_fin_q) qi_q <= qi_q + 1'b1;
        end
        if (op == O_SATS || op == O_SATU) begin
          if (c_q == 8'd1) {sat_z_q, sat_o_q} <= 2'b11;
          if (c_q >= 8'd1 && c_q <= {4'd0, fna}) begin
            // pi = c - 1 is the limb tested (vec is off: pi as the vector's).
            if ((da & hi_m) != 16'd0) sat_z_q <= 1'b0;
            if ((da | ~hi_m) != 16'hffff) sat_o_q <= 1'b0;
            if (c_q == 8'd1) begin
              sat_z_q <= (da & hi_m) == 16'd0;
              sat_o_q <= (da | ~hi_m) == 16'hffff;
            end
            if (c_q == {4'd0, fna}) sat_s_q <= da[15];
          end
        end
        if (op == O_HALT) begin
          run_q <= 1'b0;
          done_o <= 1'b1;
        end else if (last) begin
          pc_q <= pc_d;
          c_q <= 8'd0;
          j_q <= 4'd0;
          qi_q <= 8'd0;
          sq_fin_q <= 1'b0;
        end
      end
    end
  end
endmodule
`default_nettype wire
