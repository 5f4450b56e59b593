/* stream.c: the fixed-point calibrator through the C ABI, as a C testbench
 * would call it. Reads ADC code pairs "x y" (one a line) from stdin, runs
 * the first half sample by sample (amrcomp_fx_step) and the rest as one
 * block (amrcomp_fx_step_block), and prints one line a sample:
 * "theta xca yca xc yc status", then "factors o1 o2 g1 g2 t t1 a1sq a2sq mr".
 * Then it checks that amrcomp_fx_reset starts over (the first sample's
 * output again) and that a bad configuration and a NULL are refused with a
 * code and a message. Exit 0 when every call did what it should.
 *
 * Build: cc -Iffi/include ffi/examples/stream.c target/release/libamrcomp_ffi.a -lpthread -ldl -lm
 * (the test ffi/tests/c_api.rs builds and runs it). Argument: a pipeline
 * configuration file (TOML), or none for the default. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "amrcomp.h"

static char *slurp(const char *path) {
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  fseek(f, 0, SEEK_SET);
  char *s = malloc((size_t)n + 1);
  if (s && fread(s, 1, (size_t)n, f) != (size_t)n) { free(s); s = NULL; }
  if (s) s[n] = 0;
  fclose(f);
  return s;
}

static void print_out(const AmrcompFxOutput *o) {
  printf("%u %lld %lld %lld %lld %u\n", o->theta, (long long)o->xca, (long long)o->yca, (long long)o->xc,
         (long long)o->yc, o->status);
}

int main(int argc, char **argv) {
  char *cfg = argc > 1 ? slurp(argv[1]) : NULL;
  if (argc > 1 && !cfg) { fprintf(stderr, "%s: cannot read\n", argv[1]); return 2; }
  AmrcompFx *h = NULL;
  if (amrcomp_fx_new(cfg, &h) != AMRCOMP_OK) { fprintf(stderr, "new: %s\n", amrcomp_last_error()); return 1; }

  size_t cap = 1024, n = 0;
  int64_t *x = malloc(cap * sizeof *x), *y = malloc(cap * sizeof *y);
  long long a, b;
  while (scanf("%lld %lld", &a, &b) == 2) {
    if (n == cap) { cap *= 2; x = realloc(x, cap * sizeof *x); y = realloc(y, cap * sizeof *y); }
    x[n] = a; y[n] = b; n++;
  }
  AmrcompFxOutput *out = calloc(n ? n : 1, sizeof *out);
  size_t half = n / 2;
  for (size_t i = 0; i < half; i++)
    if (amrcomp_fx_step(h, x[i], y[i], &out[i]) != AMRCOMP_OK) { fprintf(stderr, "step: %s\n", amrcomp_last_error()); return 1; }
  if (amrcomp_fx_step_block(h, x + half, y + half, n - half, out + half) != AMRCOMP_OK) {
    fprintf(stderr, "step_block: %s\n", amrcomp_last_error()); return 1;
  }
  for (size_t i = 0; i < n; i++) print_out(&out[i]);
  AmrcompFxFactors f;
  if (amrcomp_fx_factors(h, &f) != AMRCOMP_OK) { fprintf(stderr, "factors: %s\n", amrcomp_last_error()); return 1; }
  printf("factors %lld %lld %llu %llu %llu %llu %llu %llu %llu\n", (long long)f.offset1, (long long)f.offset2,
         (unsigned long long)f.g1, (unsigned long long)f.g2, (unsigned long long)f.t, (unsigned long long)f.t1,
         (unsigned long long)f.a1sq, (unsigned long long)f.a2sq, (unsigned long long)f.mean_r);

  int bad = 0;
  if (n > 0) {
    AmrcompFxOutput again;
    if (amrcomp_fx_reset(h) != AMRCOMP_OK || amrcomp_fx_step(h, x[0], y[0], &again) != AMRCOMP_OK ||
        memcmp(&again, &out[0], sizeof again) != 0) { fprintf(stderr, "reset did not start over\n"); bad = 1; }
  }
  AmrcompFx *h2 = (AmrcompFx *)1;
  if (amrcomp_fx_new("window_len = 3\n", &h2) != AMRCOMP_ERR_CONFIG || h2 != NULL ||
      !strstr(amrcomp_last_error(), "window_len")) { fprintf(stderr, "a bad config was not refused by name\n"); bad = 1; }
  if (amrcomp_fx_step(NULL, 0, 0, &out[0]) != AMRCOMP_ERR_NULL || !strstr(amrcomp_last_error(), "NULL")) {
    fprintf(stderr, "a NULL calibrator was not refused\n"); bad = 1;
  }
  amrcomp_fx_free(h);
  amrcomp_fx_free(NULL);
  free(x); free(y); free(out); free(cfg);
  return bad;
}
