"""amrcomp: the AMR angle sensor calibrators on numpy arrays.

The same Rust code as the `amrcomp` command line and the RTL's golden
reference: ``FixedCalibrator`` is the bit-accurate fixed-point model (its
integer outputs are the RTL's, bit for bit), ``FloatCalibrator`` the f64
reference, ``simulate`` the sensor simulator, ``pipeline_header`` the
Verilog header of a configuration. A configuration is TOML text, the files
``amrcomp run --config`` takes (None: the built-in default).
"""

from ._amrcomp import FixedCalibrator, FloatCalibrator, pipeline_header, simulate

__all__ = ["FixedCalibrator", "FloatCalibrator", "pipeline_header", "simulate"]
