// amrcomp_dpi_pkg: the bit-accurate model (the Rust crate amrcomp-ffi,
// libamrcomp_ffi.a or .so) in a SystemVerilog testbench through DPI-C. The
// imports are the library's C functions (ffi/include/amrcomp.h); each returns
// 0 or an error code, and amrcomp_last_error() the message. A configuration
// is TOML text ("" for the default), the one the RTL's amrcomp_cfg.vh was
// generated from. amrcomp_model wraps a calibrator, amrcomp_trace a trace
// (CSV or .npy) read as the configuration's ADC codes; both stop the
// simulation with the message on any error.
package amrcomp_dpi_pkg;
  import "DPI-C" function int amrcomp_fx_new(input string config_toml, output chandle h);
  import "DPI-C" function void amrcomp_fx_free(input chandle h);
  import "DPI-C" function int amrcomp_fx_reset(input chandle h);
  import "DPI-C" function int amrcomp_fx_step_dpi(input chandle h, input longint x, input longint y,
                                                  output longint theta, output longint xca, output longint yca,
                                                  output longint status);
  import "DPI-C" function int amrcomp_fx_factors_dpi(input chandle h, output longint offset1, output longint offset2,
                                                     output longint g1, output longint g2, output longint t,
                                                     output longint t1, output longint mean_r, output longint a1sq,
                                                     output longint a2sq);
  import "DPI-C" function int amrcomp_trace_open(input string path, input string config_toml, output chandle h);
  import "DPI-C" function int amrcomp_trace_next(input chandle h, output longint x, output longint y,
                                                 output longint more);
  import "DPI-C" function void amrcomp_trace_free(input chandle h);
  import "DPI-C" function string amrcomp_last_error();

  function automatic void check(int rc, string what);
    if (rc != 0) $fatal(1, "amrcomp %s: %s (code %0d)", what, amrcomp_last_error(), rc);
  endfunction

  // One sample's outputs, and the factor registers in the RTL's order.
  typedef struct packed {
    longint theta, xca, yca, status;
  } out_t;
  typedef struct packed {
    longint offset1, offset2, g1, g2, t, t1, mean_r;
  } factors_t;

  class amrcomp_model;
    chandle h;
    function new(string config_toml = "");
      check(amrcomp_fx_new(config_toml, h), "model");
    endfunction
    // (Outputs as arguments: Verilator 5.006 returns nothing wider than
    // 64 bits from a class's function.)
    function void step(longint x, longint y, output out_t o);
      longint th, xa, ya, s;
      check(amrcomp_fx_step_dpi(h, x, y, th, xa, ya, s), "step");
      o = '{theta: th, xca: xa, yca: ya, status: s};
    endfunction
    function void factors(output factors_t f);
      longint o1, o2, g1, g2, t, t1, mr, a1sq, a2sq;
      check(amrcomp_fx_factors_dpi(h, o1, o2, g1, g2, t, t1, mr, a1sq, a2sq), "factors");
      f = '{offset1: o1, offset2: o2, g1: g1, g2: g2, t: t, t1: t1, mean_r: mr};
    endfunction
    function void reset();
      check(amrcomp_fx_reset(h), "reset");
    endfunction
    function void free();
      amrcomp_fx_free(h);
      h = null;
    endfunction
  endclass

  class amrcomp_trace;
    chandle h;
    function new(string path, string config_toml = "");
      check(amrcomp_trace_open(path, config_toml, h), "trace");
    endfunction
    // 1 and the next sample's codes, or 0 at the end.
    function int next(output longint x, output longint y);
      longint more;
      check(amrcomp_trace_next(h, x, y, more), "trace");
      return int'(more);
    endfunction
    function void free();
      amrcomp_trace_free(h);
      h = null;
    endfunction
  endclass
endpackage
