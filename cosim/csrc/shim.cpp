// extern "C" shim around one Verilated configuration of amrcomp_top.
// Compiled once per configuration with -DAMRCOMP_CFG=<name> and
// -DAMRCOMP_TOP=V<name>; every instance owns its own VerilatedContext.
#include <cstdint>
#include <memory>
#include "verilated.h"
#include "verilated_vcd_c.h"
#define STR2(x) #x
#define STR(x) STR2(x)
#define HDR(x) STR(x.h)
#include HDR(AMRCOMP_TOP)
#define CAT2(a, b) a##b
#define CAT(a, b) CAT2(a, b)
#define ROOTHDR(x) STR(CAT(x, ___024root).h)
#include ROOTHDR(AMRCOMP_TOP)
#define FN(name) CAT(CAT(amrcomp_, AMRCOMP_CFG), CAT(_, name))

struct AmrOut {
  uint8_t in_ready;
  uint8_t out_fire;
  uint8_t sol_start;  // the solver's start_i and done_o in this clock (before the edge)
  uint8_t sol_done;
  uint16_t status;
  uint64_t theta;
  uint64_t xca;
  uint64_t yca;
};

struct AmrFactors {
  uint64_t offset1, offset2, g1, g2, t, t1, mean_r;
};

struct Inst {
  std::unique_ptr<VerilatedContext> ctx;
  std::unique_ptr<AMRCOMP_TOP> top;
  std::unique_ptr<VerilatedVcdC> vcd;
  uint64_t time = 0;
};

static void tick_half(Inst* s, int clk) {
  s->top->clk_i = clk;
  s->top->eval();
  if (s->vcd) s->vcd->dump(s->time);
  s->time += 5;
}

extern "C" {
Inst* FN(new)() {
  Inst* s = new Inst;
  s->ctx.reset(new VerilatedContext);
  s->ctx->traceEverOn(true);
  s->top.reset(new AMRCOMP_TOP(s->ctx.get(), "top"));
  s->top->in_valid_i = 0;
  s->top->out_ready_i = 1;
  s->top->rst_ni = 0;
  tick_half(s, 0);
  tick_half(s, 1);
  s->top->rst_ni = 1;
  tick_half(s, 0);
  return s;
}

void FN(free)(Inst* s) {
  if (s->vcd) s->vcd->close();
  s->top->final();
  delete s;
}

int FN(trace)(Inst* s, const char* path) {
  s->vcd.reset(new VerilatedVcdC);
  s->top->trace(s->vcd.get(), 99);
  s->vcd->open(path);
  return s->vcd->isOpen() ? 0 : -1;
}

// Asynchronous reset pulse between two clocks.
void FN(reset)(Inst* s) {
  s->top->in_valid_i = 0;
  s->top->rst_ni = 0;
  tick_half(s, 0);
  s->top->rst_ni = 1;
  tick_half(s, 0);
}

// One clock: present the inputs, settle, take the handshakes (pre-edge
// values), then the rising edge.
void FN(cycle)(Inst* s, int in_valid, int64_t x, int64_t y, int out_ready, AmrOut* o) {
  s->top->in_valid_i = in_valid;
  s->top->in_x_i = (uint64_t)x;
  s->top->in_y_i = (uint64_t)y;
  s->top->out_ready_i = out_ready;
  tick_half(s, 0);
  o->in_ready = s->top->in_ready_o;
  o->out_fire = s->top->out_valid_o && out_ready;
  o->status = s->top->out_status_o;
  o->theta = s->top->out_theta_o;
  o->xca = s->top->out_xca_o;
  o->yca = s->top->out_yca_o;
  o->sol_start = s->top->rootp->amrcomp_top__DOT__handover;
  o->sol_done = s->top->rootp->amrcomp_top__DOT__sol_done;
  tick_half(s, 1);
}

// The same clock loop entirely in C++ (no FFI per cycle), for measuring
// the harness overhead: streams n code pairs with in_valid and out_ready
// high (a pair stays presented until it is taken, every clocks_per_sample
// clocks) and returns the XOR of all theta outputs.
uint64_t FN(run_direct)(Inst* s, const int64_t* xy, uint64_t n) {
  uint64_t acc = 0;
  AmrOut o;
  for (uint64_t i = 0; i < n;) {
    FN(cycle)(s, 1, xy[2 * i], xy[2 * i + 1], 1, &o);
    if (o.in_ready) ++i;
    if (o.out_fire) acc ^= o.theta;
  }
  return acc;
}

void FN(factors)(Inst* s, AmrFactors* f) {
  f->offset1 = s->top->offset1_o;
  f->offset2 = s->top->offset2_o;
  f->g1 = s->top->g1_o;
  f->g2 = s->top->g2_o;
  f->t = s->top->t_o;
  f->t1 = s->top->t1_o;
  f->mean_r = s->top->mean_r_o;
}
}
