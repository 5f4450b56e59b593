"""Type stubs of the compiled module (python/src/lib.rs)."""

from typing import Optional, TypedDict

import numpy as np
import numpy.typing as npt

class FloatOutputs(TypedDict):
    theta_deg: npt.NDArray[np.float64]
    vout1ca: npt.NDArray[np.float64]
    vout2ca: npt.NDArray[np.float64]
    status: npt.NDArray[np.uint16]

class FixedOutputs(FloatOutputs):
    theta: npt.NDArray[np.int64]
    xca: npt.NDArray[np.int64]
    yca: npt.NDArray[np.int64]

class FixedCalibrator:
    """The bit-accurate fixed-point calibrator (the RTL's golden reference)."""

    def __init__(self, config: Optional[str] = None) -> None:
        """A calibrator after reset; `config` is a pipeline configuration as
        TOML text (what `amrcomp config --default` prints), None for the
        default. Raises ValueError naming the line or field at fault."""
    def step(self, x: int, y: int) -> tuple[int, int, int, int]:
        """One sample of ADC codes: (theta code, xca, yca, status)."""
    def process_codes(self, x: npt.NDArray[np.int64], y: npt.NDArray[np.int64]) -> FixedOutputs:
        """ADC codes: what `amrcomp run --engine fixed --out` writes, and the
        integer codes of `expected.hex` (theta, xca, yca)."""
    def process(self, vout1: npt.NDArray[np.float64], vout2: npt.NDArray[np.float64]) -> FixedOutputs:
        """Bridge voltages, turned into codes by the configuration's ADC."""
    def codes(self, vout1: npt.NDArray[np.float64], vout2: npt.NDArray[np.float64]) -> tuple[npt.NDArray[np.int64], npt.NDArray[np.int64]]:
        """Bridge voltages as the configuration's ADC codes (x, y)."""
    def factors(self) -> dict[str, int]:
        """The factor registers in force."""
    def reset(self) -> None:
        """Back to the state after reset, the configuration kept."""

class FloatCalibrator:
    """The f64 reference calibrator."""

    def __init__(self, config: Optional[str] = None) -> None:
        """`config`: calibrator settings as TOML text, None for the defaults."""
    def step(self, vout1: float, vout2: float) -> tuple[float, float, float, int]:
        """One sample (volts): (theta_deg, vout1ca, vout2ca, status)."""
    def process(self, vout1: npt.NDArray[np.float64], vout2: npt.NDArray[np.float64]) -> FloatOutputs:
        """What `amrcomp run --out` writes."""
    def factors(self) -> dict[str, float]:
        """The factors in force: offsets (V), t, t1, mean(R) (V²), sin α (the phase term)."""
    def reset(self) -> None:
        """Back to the state after construction, the settings kept."""

def simulate(sensor: str) -> dict[str, npt.NDArray[np.float64]]:
    """A simulated trace (vout1, vout2, theta_deg) from a sensor description (TOML text)."""

def pipeline_header(config: Optional[str] = None) -> str:
    """The Verilog header (amrcomp_cfg.vh) of a pipeline configuration."""
