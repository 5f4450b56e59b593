"""Builds amrcomp_top with cocotb's runner (cocotb 1.9: Icarus, or Verilator
with the flags cocotb adds, --vpi --public-flat-rw) and runs test_golden.py
on a vector folder, or test_live.py (the Python package as a live
scoreboard; its trace and configuration from AMRCOMP_TRACE and
AMRCOMP_CONFIG). Usage (scripts/cocotb and scripts/cocotb-live set it up):
  python run.py SIM WORK_DIR VECTOR_DIR SAMPLES [TEST_MODULE]
WORK_DIR holds the configuration's amrcomp_cfg.vh."""

import os
import sys
from pathlib import Path

try:  # cocotb 2.x
    from cocotb_tools.runner import get_results, get_runner
except ImportError:  # cocotb 1.9
    from cocotb.runner import get_results, get_runner


def main():
    sim, work, vectors, samples = sys.argv[1], Path(sys.argv[2]), sys.argv[3], sys.argv[4]
    module = sys.argv[5] if len(sys.argv) > 5 else "test_golden"
    here = Path(__file__).resolve().parent
    rtl = here.parent.parent / "rtl"
    sources = sorted(str(p) for p in rtl.glob("*.v"))
    runner = get_runner(sim)
    runner.build(
        verilog_sources=sources,
        includes=[str(work)],
        hdl_toplevel="amrcomp_top",
        build_dir=str(work / f"build-{sim}"),
        build_args=["-Wno-fatal"] if sim == "verilator" else [],
        always=True,
        timescale=("1ns", "1ps"),
    )
    results = runner.test(
        hdl_toplevel="amrcomp_top",
        test_module=module,
        test_dir=str(here),
        build_dir=str(work / f"build-{sim}"),
        results_xml=str(work / f"results-{sim}-{module}.xml"),  # not into the source tree
        extra_env={
            "AMRCOMP_HEADER": str(work / "amrcomp_cfg.vh"),
            "AMRCOMP_VECTORS": vectors,
            "AMRCOMP_SAMPLES": samples,
            **{k: os.environ[k] for k in ("AMRCOMP_TRACE", "AMRCOMP_CONFIG", "AMRCOMP_SEED") if k in os.environ},
            "PYTHONPATH": str(here) + os.pathsep + os.environ.get("PYTHONPATH", ""),
        },
    )
    # The results file lists failures; get_results counts them.
    tests, fails = get_results(results)
    if tests == 0 or fails != 0:
        print(f"cocotb ({sim}): {fails} of {tests} tests failed", file=sys.stderr)
        sys.exit(1)
    print(f"cocotb ({sim}): PASS {samples} samples")


if __name__ == "__main__":
    main()
