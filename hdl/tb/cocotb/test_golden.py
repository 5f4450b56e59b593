"""The golden-vector check of tb_golden.sv as a cocotb test.

Reads the vectors of `amrcomp golden` (AMRCOMP_VECTORS: the folder with
stimulus.hex, expected.hex and factors.hex) and the configuration's header
(AMRCOMP_HEADER: amrcomp_cfg.vh, for the widths), drives amrcomp_top with
the input always valid and the output always ready, and compares every
output word {status, theta, vout1ca, vout2ca} with the expected one, and
the factor outputs with factors.hex line k when the output of that line's
sample is taken (docs/golden-vectors.md); an output carrying UPDATED must
have its line. AMRCOMP_SAMPLES limits the samples checked. Run by
scripts/cocotb.
"""

import os
import re

import cocotb
from cocotb.clock import Clock
from cocotb.triggers import FallingEdge, RisingEdge


def header_params(path):
    """The integer localparams of a generated amrcomp_cfg.vh."""
    params = {}
    with open(path, encoding="utf-8") as f:
        for line in f:
            m = re.match(r"\s*localparam integer (\w+) = (-?\d+);", line)
            if m:
                params[m.group(1)] = int(m.group(2))
    return params


def read_hex(path, count):
    """The first `count` words of a $readmemh file, as integers."""
    words = []
    with open(path, encoding="utf-8") as f:
        for lineno, line in enumerate(f, 1):
            line = line.strip()
            if not line:
                continue
            try:
                words.append(int(line, 16))
            except ValueError as e:
                raise ValueError(f"{path}:{lineno}: not a hex word: {line!r}") from e
            if len(words) == count:
                break
    return words


@cocotb.test()
async def golden_vectors(dut):
    """Every output of the RTL equals the model's, bit for bit."""
    p = header_params(os.environ["AMRCOMP_HEADER"])
    vectors = os.environ["AMRCOMP_VECTORS"]
    n = int(os.environ.get("AMRCOMP_SAMPLES", "0")) or None
    stim = read_hex(os.path.join(vectors, "stimulus.hex"), n)
    gold = read_hex(os.path.join(vectors, "expected.hex"), len(stim))
    assert len(gold) == len(stim), f"{vectors}: {len(stim)} stimulus words but {len(gold)} expected"
    adc, comp, angle = p["AdcBits"], p["CompW"], p["AngleW"]
    mask = (1 << adc) - 1
    # factors.hex: {sample (32 bits), o1, o2, g1, g2, t, t1, mean_r}, the
    # lines whose sample is among those checked.
    fields = [("offset1_o", p["OffsetW"]), ("offset2_o", p["OffsetW"]), ("g1_o", p["GainW"]), ("g2_o", p["GainW"]),
              ("t_o", p["TW"]), ("t1_o", p["TW"]), ("mean_r_o", p["RW"])]
    fac_w = sum(w for _, w in fields)
    fac = [(w >> fac_w, w & ((1 << fac_w) - 1)) for w in read_hex(os.path.join(vectors, "factors.hex"), None)]
    fac = [f for f in fac if f[0] < len(stim)]
    assert fac and fac[0][0] == 0, f"{vectors}/factors.hex: no line for sample 0 (the reset factors)"
    updated = 1 << p["StatusBitUpdated"]

    cocotb.start_soon(Clock(dut.clk_i, 10, units="ns").start())
    dut.rst_ni.value = 0
    dut.in_valid_i.value = 0
    dut.out_ready_i.value = 1
    dut.in_x_i.value = 0
    dut.in_y_i.value = 0
    for _ in range(3):
        await RisingEdge(dut.clk_i)
    dut.rst_ni.value = 1

    i_in = i_out = errors = k = 0
    limit = 4 * p["ClocksPerSample"] * len(stim) + 1000
    for _ in range(limit):
        await FallingEdge(dut.clk_i)
        # Values are stable here; the handshakes below are those the next
        # rising edge takes (the output is always ready).
        if dut.out_valid_o.value:
            got = (
                (int(dut.out_status_o.value) << (angle + 2 * comp))
                | (int(dut.out_theta_o.value) << (2 * comp))
                | (int(dut.out_xca_o.value) << comp)
                | int(dut.out_yca_o.value)
            )
            if got != gold[i_out]:
                if errors < 10:
                    dut._log.error("sample %d: got %x, expected %x", i_out, got, gold[i_out])
                errors += 1
            if k < len(fac) and fac[k][0] == i_out:
                word = 0
                for name, w in fields:
                    word = (word << w) | int(getattr(dut, name).value)
                if word != fac[k][1]:
                    if errors < 10:
                        dut._log.error("factors.hex line %d (sample %d): got %x, expected %x", k + 1, i_out, word,
                                       fac[k][1])
                    errors += 1
                k += 1
            elif int(dut.out_status_o.value) & updated:
                if errors < 10:
                    dut._log.error("sample %d: UPDATED without its factors.hex line", i_out)
                errors += 1
            i_out += 1
            if i_out == len(gold):
                break
        if i_in < len(stim):
            dut.in_valid_i.value = 1
            dut.in_x_i.value = (stim[i_in] >> adc) & mask
            dut.in_y_i.value = stim[i_in] & mask
            if dut.in_ready_o.value:
                i_in += 1
        else:
            dut.in_valid_i.value = 0
    assert i_out == len(gold), f"timeout: {i_out} of {len(gold)} outputs"
    assert k == len(fac), f"factors.hex lines {k + 1}.. (of {len(fac)}) never reached"
    assert errors == 0, f"{errors} mismatches in {len(gold)} samples"
    dut._log.info("PASS %d (%d factors.hex lines)", len(gold), k)
