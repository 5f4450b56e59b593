"""The Python package against the command line: the same trace through
`amrcomp run --out o.npy` (both engines) and `amrcomp golden`, and through
the package, must give the same numbers, bit for bit. Run by scripts/python
(AMRCOMP_BIN names the command-line binary; default target/release/amrcomp)."""

import os
import re
import subprocess
import tempfile
import unittest

import numpy as np

import amrcomp

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BIN = os.environ.get("AMRCOMP_BIN", os.path.join(ROOT, "target", "release", "amrcomp"))


def read(path):
    with open(path) as f:
        return f.read()


SENSOR = read(os.path.join(ROOT, "examples", "sensor.toml"))


def cli(*args):
    subprocess.run([BIN, *args], check=True, capture_output=True)


class AgainstTheCommandLine(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.TemporaryDirectory()
        d = cls.dir.name
        cls.trace = os.path.join(d, "t.npy")
        # 60 000 samples of the example sensor (a few factor updates).
        cli("simulate", "--sensor", os.path.join(ROOT, "examples", "sensor.toml"), "--duration-s", "0.06",
            "--speed-hz", "1900", "--out", cls.trace)
        t = np.load(cls.trace)
        cls.v1, cls.v2 = np.ascontiguousarray(t[:, 0]), np.ascontiguousarray(t[:, 1])

    @classmethod
    def tearDownClass(cls):
        cls.dir.cleanup()

    def run_out(self, *engine):
        out = os.path.join(self.dir.name, "o.npy")
        cli("run", "--input", self.trace, "--out", out, *engine)
        return np.load(out)

    def same(self, got, want):
        for i, k in enumerate(["theta_deg", "vout1ca", "vout2ca", "status"]):
            self.assertTrue(np.array_equal(got[k].astype(np.float64), want[:, i]), k)

    def test_fixed_process_is_run_engine_fixed(self):
        c = amrcomp.FixedCalibrator()
        got = c.process(self.v1, self.v2)
        self.same(got, self.run_out("--engine", "fixed"))
        # process is codes, then process_codes.
        again = amrcomp.FixedCalibrator().process_codes(*c.codes(self.v1, self.v2))
        self.assertTrue(all(np.array_equal(got[k], again[k]) for k in got))
        self.assertGreater(int(np.count_nonzero(got["status"] & 2)), 3, "the trace updates the factors")

    def test_float_process_is_run(self):
        self.same(amrcomp.FloatCalibrator().process(self.v1, self.v2), self.run_out())

    def test_calls_of_any_length_continue_the_stream(self):
        # Pieces of one and zero samples, one block (4 096, run on the
        # calling thread), one past it and the rest (the two-thread path,
        # its last block short): the same outputs as one call over the whole.
        cuts = [0, 0, 1, 4097, 8193, 8194, 20000, len(self.v1)]
        for make, args in [(amrcomp.FixedCalibrator, (self.v1, self.v2)),
                           (amrcomp.FloatCalibrator, (self.v1, self.v2))]:
            whole = make().process(*args)
            c = make()
            parts = [c.process(args[0][a:b], args[1][a:b]) for a, b in zip(cuts, cuts[1:])]
            for k in whole:
                self.assertTrue(np.array_equal(np.concatenate([p[k] for p in parts]), whole[k]), (make, k))
                self.assertEqual(whole[k].dtype, parts[1][k].dtype)

    def test_codes_are_expected_hex(self):
        gold = os.path.join(self.dir.name, "gold")
        csv = os.path.join(self.dir.name, "t.csv")
        cli("simulate", "--sensor", os.path.join(ROOT, "examples", "sensor.toml"), "--duration-s", "0.02",
            "--speed-hz", "1900", "--out", csv)
        cli("golden", "--input", csv, "--out", gold)
        w = {k: int(v) for k, v in re.findall(r"localparam integer (\w+) = (\d+);", amrcomp.pipeline_header())}
        s = read(os.path.join(gold, "stimulus.hex")).split()
        e = read(os.path.join(gold, "expected.hex")).split()
        ab = w["AdcBits"]

        def signed(v, bits):
            return v - (1 << bits) if v >> (bits - 1) else v

        x = np.array([signed(int(l, 16) >> ab, ab) for l in s], dtype=np.int64)
        y = np.array([signed(int(l, 16) & ((1 << ab) - 1), ab) for l in s], dtype=np.int64)
        got = amrcomp.FixedCalibrator().process_codes(x, y)
        cw, aw = w["CompW"], w["AngleW"]
        want = [int(l, 16) for l in e]
        self.assertEqual(len(want), len(x))
        for i, v in enumerate(want):
            fields = (v >> (aw + 2 * cw), (v >> (2 * cw)) & ((1 << aw) - 1),
                      signed((v >> cw) & ((1 << cw) - 1), cw), signed(v & ((1 << cw) - 1), cw))
            g = (int(got["status"][i]), int(got["theta"][i]), int(got["xca"][i]), int(got["yca"][i]))
            if g != fields:
                self.fail(f"expected.hex line {i + 1}: {fields}, the package {g}")

    def test_step_reset_and_factors(self):
        c = amrcomp.FixedCalibrator()
        first = [c.step(int(a), int(b)) for a, b in zip(range(0, 5000, 50), range(100))]
        c.reset()
        self.assertEqual([c.step(int(a), int(b)) for a, b in zip(range(0, 5000, 50), range(100))], first)
        f = c.factors()
        self.assertEqual(set(f), {"offset1", "offset2", "g1", "g2", "t", "t1", "a1sq", "a2sq", "mean_r"})

    def test_simulate_is_the_simulator(self):
        sim = amrcomp.simulate(SENSOR)
        csv = os.path.join(self.dir.name, "s.npy")
        cli("simulate", "--sensor", os.path.join(ROOT, "examples", "sensor.toml"), "--out", csv)
        t = np.load(csv)
        self.assertTrue(np.array_equal(sim["vout1"], t[:, 0]) and np.array_equal(sim["vout2"], t[:, 1]))

    def test_bad_input_is_a_value_error_that_says_what(self):
        with self.assertRaisesRegex(ValueError, "window_len"):
            amrcomp.FixedCalibrator("window_len = 3\n")
        with self.assertRaisesRegex(ValueError, "line 2"):
            amrcomp.FixedCalibrator("window_len = 512\nno_such_field = 1\n")
        with self.assertRaisesRegex(ValueError, "conv_windows"):
            amrcomp.FloatCalibrator("conv_windows = 0\n")
        with self.assertRaisesRegex(ValueError, "vout1 has 2 samples, vout2 has 1"):
            amrcomp.FloatCalibrator().process(np.zeros(2), np.zeros(1))
        with self.assertRaisesRegex(ValueError, "sample 1: .*not finite"):
            amrcomp.FixedCalibrator().process(np.array([0.0, np.nan]), np.zeros(2))


if __name__ == "__main__":
    unittest.main()
