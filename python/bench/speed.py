"""Samples/s of the package's whole-array calls on the example sensor's
trace repeated to N samples (default 2 000 000, the criterion benchmark's
count in scripts/python-speed): each call on a fresh calibrator, the first
call of the process (its output columns fresh memory) and the best of
three. Usage: python speed.py [N]"""

import os
import sys
import time

import numpy as np

import amrcomp

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def rate(n, call):
    t0 = time.perf_counter()
    out = call()
    dt = time.perf_counter() - t0
    assert len(out["theta_deg"]) == n
    return n / dt / 1e6


def main():
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 2_000_000
    with open(os.path.join(ROOT, "examples", "sensor.toml")) as f:
        t = amrcomp.simulate(f.read())
    v1, v2 = np.resize(t["vout1"], n), np.resize(t["vout2"], n)
    x, y = amrcomp.FixedCalibrator().codes(v1, v2)
    calls = {
        "fixed_process_codes": lambda: amrcomp.FixedCalibrator().process_codes(x, y),
        "fixed_process": lambda: amrcomp.FixedCalibrator().process(v1, v2),
        "float_process": lambda: amrcomp.FloatCalibrator().process(v1, v2),
    }
    for name, call in calls.items():
        first = rate(n, call)
        best = max(rate(n, call) for _ in range(3))
        print(f"{name} first {first:.2f} best {best:.2f} M samples/s")


if __name__ == "__main__":
    main()
