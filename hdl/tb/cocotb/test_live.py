"""The RTL against the Python package's fixed calibrator, live: no vectors.

Reads a trace (AMRCOMP_TRACE: a .npy of float64 columns vout1, vout2, …, as
`amrcomp simulate --out t.npy` writes; its first AMRCOMP_SAMPLES samples),
turns it into the configuration's ADC codes with the package, and drives
amrcomp_top with random input gaps and output back-pressure
(AMRCOMP_SEED). Each sample the RTL takes is stepped through
amrcomp.FixedCalibrator at that edge; each output the RTL gives is compared
when it is taken (status, theta, xca, yca), and the factor outputs with the
model's factors at sample 0 and at every sample carrying UPDATED. Fails on
any mismatch. Run by scripts/cocotb-live.
"""

import os
import random

import cocotb
import numpy as np
from cocotb.clock import Clock
from cocotb.triggers import FallingEdge, ReadOnly, RisingEdge

import amrcomp
from test_golden import header_params


def signed(v, bits):
    return v - (1 << bits) if v >> (bits - 1) & 1 else v


@cocotb.test()
async def live_scoreboard(dut):
    """Every output of the RTL equals the package's, on every transfer."""
    p = header_params(os.environ["AMRCOMP_HEADER"])
    with open(os.environ["AMRCOMP_CONFIG"], encoding="utf-8") as f:
        config = f.read() or None
    n = int(os.environ.get("AMRCOMP_SAMPLES", "2000"))
    rng = random.Random(int(os.environ.get("AMRCOMP_SEED", "1")))
    t = np.load(os.environ["AMRCOMP_TRACE"])[:n]
    model = amrcomp.FixedCalibrator(config)
    xs, ys = model.codes(np.ascontiguousarray(t[:, 0]), np.ascontiguousarray(t[:, 1]))
    adc, comp = p["AdcBits"], p["CompW"]
    mask = (1 << adc) - 1
    updated = 1 << p["StatusBitUpdated"]
    fields = [("offset1_o", "offset1", p["OffsetW"], True), ("offset2_o", "offset2", p["OffsetW"], True),
              ("g1_o", "g1", p["GainW"], False), ("g2_o", "g2", p["GainW"], False), ("t_o", "t", p["TW"], False),
              ("t1_o", "t1", p["TW"], False), ("mean_r_o", "mean_r", p["RW"], False)]

    # cocotb 2 names the period's unit `unit`, cocotb 1.9 `units`.
    two = int(cocotb.__version__.split(".")[0]) >= 2
    clock = Clock(dut.clk_i, 10, unit="ns") if two else Clock(dut.clk_i, 10, units="ns")
    cocotb.start_soon(clock.start())
    dut.rst_ni.value = 0
    dut.in_valid_i.value = 0
    dut.out_ready_i.value = 1
    dut.in_x_i.value = 0
    dut.in_y_i.value = 0
    for _ in range(3):
        await RisingEdge(dut.clk_i)
    dut.rst_ni.value = 1

    want = []  # (theta, xca, yca, status, factors or None), in the order taken
    i_in = i_out = errors = checked = 0
    limit = 8 * p["ClocksPerSample"] * n + 1000
    for _ in range(limit):
        await FallingEdge(dut.clk_i)
        # This clock's inputs, then the handshakes the next rising edge takes.
        valid = i_in < n and rng.random() < 0.75
        dut.in_valid_i.value = int(valid)
        if i_in < n:
            dut.in_x_i.value = int(xs[i_in]) & mask
            dut.in_y_i.value = int(ys[i_in]) & mask
        ready = rng.random() < 0.875
        dut.out_ready_i.value = int(ready)
        await ReadOnly()
        if dut.out_valid_o.value and ready:
            got = (int(dut.out_theta_o.value), signed(int(dut.out_xca_o.value), comp),
                   signed(int(dut.out_yca_o.value), comp), int(dut.out_status_o.value))
            if not want:
                dut._log.error("output %d with no sample taken for it", i_out)
                errors += 1
            else:
                w = want.pop(0)
                if got != w[:4]:
                    if errors < 10:
                        dut._log.error("sample %d: got %s, model %s (theta, xca, yca, status)", i_out, got, w[:4])
                    errors += 1
                if w[4] is not None:
                    checked += 1
                    rtl = {k: (signed(int(getattr(dut, s).value), b) if sg else int(getattr(dut, s).value))
                           for s, k, b, sg in fields}
                    if any(rtl[k] != w[4][k] for k in rtl):
                        if errors < 10:
                            dut._log.error("factors at sample %d: got %s, model %s", i_out, rtl, w[4])
                        errors += 1
            i_out += 1
        if valid and dut.in_ready_o.value:
            before = model.factors() if i_in == 0 else None
            th, xa, ya, st = model.step(int(xs[i_in]), int(ys[i_in]))
            fac = before if i_in == 0 else (model.factors() if st & updated else None)
            want.append((th, xa, ya, st, fac))
            i_in += 1
        if i_out == n:
            break
    assert i_out == n, f"timeout: {i_out} of {n} outputs"
    assert errors == 0, f"{errors} mismatches in {n} samples"
    dut._log.info("PASS %d (factors checked at %d samples)", n, checked)
