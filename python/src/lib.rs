//! The Python module `amrcomp._amrcomp` (re-exported by the package
//! `amrcomp`): the fixed-point and f64 calibrators on numpy arrays, the
//! sensor simulator, and a configuration's Verilog header. Every value is
//! computed by the model crates the command line runs; a whole-array
//! `process` runs with the GIL released.

// pyo3 0.22's #[pymethods] expansion converts each PyResult's error into PyErr
// again, which clippy 1.95 reports as a useless conversion in our code.
#![allow(clippy::useless_conversion)]

use numpy::{IntoPyArray, PyArrayMethods, PyReadonlyArray1};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

mod stages;

use amrcomp_eval::eval::fx_output_volts;
use amrcomp_model::{Calibrator, CalibratorConfig, FxCalibrator, FxOutput, PipelineConfig, SensorSpec};
use stages::{two_stage, Recycle, BLOCK};

/// A TOML text as `T`, the error naming the kind of settings and the line.
fn parse<T: serde::de::DeserializeOwned + Default>(text: Option<&str>, kind: &str) -> PyResult<T> {
    match text {
        None => Ok(T::default()),
        Some(t) => toml::from_str(t).map_err(|e| {
            let line =
                e.span().map(|s| t.as_bytes()[..s.start.min(t.len())].iter().filter(|&&b| b == b'\n').count() + 1);
            PyValueError::new_err(match line {
                Some(l) => format!("{kind}: line {l}: {}", e.message()),
                None => format!("{kind}: {}", e.message()),
            })
        }),
    }
}

/// A dict of the named values, in order.
fn dict<'py>(
    py: Python<'py>,
    items: impl IntoIterator<Item = (&'static str, PyObject)>,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new_bound(py);
    for (k, v) in items {
        d.set_item(k, v)?;
    }
    Ok(d)
}

fn value_err(e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// The two arrays of one call, as slices of the same length.
fn pair<'a, T: numpy::Element>(
    a: &'a PyReadonlyArray1<T>,
    b: &'a PyReadonlyArray1<T>,
    names: (&str, &str),
) -> PyResult<(&'a [T], &'a [T])> {
    let (a, b) = (a.as_slice().map_err(value_err)?, b.as_slice().map_err(value_err)?);
    if a.len() != b.len() {
        return Err(PyValueError::new_err(format!("{} has {} samples, {} has {}", names.0, a.len(), names.1, b.len())));
    }
    Ok((a, b))
}

fn finite(v1: &[f64], v2: &[f64]) -> PyResult<()> {
    match v1.iter().zip(v2).position(|(a, b)| !a.is_finite() || !b.is_finite()) {
        Some(i) => Err(PyValueError::new_err(format!("sample {i}: vout1 {}, vout2 {}: not finite", v1[i], v2[i]))),
        None => Ok(()),
    }
}

/// An int64 numpy array of ADC codes.
type Codes<'py> = Bound<'py, numpy::PyArray1<i64>>;

/// The bit-accurate fixed-point calibrator (the RTL's golden reference).
#[pyclass(module = "amrcomp")]
struct FixedCalibrator {
    cal: FxCalibrator,
    cfg: PipelineConfig,
}

impl FixedCalibrator {
    /// The samples (`n` of them, the codes of sample `i` from `code(i)`)
    /// through the calibrator, a block of 4 096 at a time (the block's
    /// codes and outputs stay in cache), their outputs written straight into
    /// the dict's seven numpy arrays, with the GIL released.
    fn run<'py>(
        &mut self,
        py: Python<'py>,
        n: usize,
        code: impl Fn(usize) -> (i64, i64) + Send + Sync,
    ) -> PyResult<Bound<'py, PyDict>> {
        let (theta_deg, vout1ca, vout2ca) = (fresh::<f64>(py, n), fresh::<f64>(py, n), fresh::<f64>(py, n));
        let (status, theta, xca, yca) =
            (fresh::<u16>(py, n), fresh::<i64>(py, n), fresh::<i64>(py, n), fresh::<i64>(py, n));
        {
            // SAFETY: the seven arrays were made by `fresh` just above.
            let c = unsafe {
                (
                    slice(&theta_deg)?,
                    slice(&vout1ca)?,
                    slice(&vout2ca)?,
                    slice(&status)?,
                    slice(&theta)?,
                    slice(&xca)?,
                    slice(&yca)?,
                )
            };
            let (cal, cfg) = (&mut self.cal, &self.cfg);
            let mut codes = Vec::with_capacity(BLOCK);
            py.allow_threads(|| {
                let pool = Recycle::new();
                let give = pool.giver();
                two_stage(
                    n,
                    |r| {
                        let mut fx: Vec<FxOutput> = pool.take();
                        codes.clear();
                        codes.extend(r.map(&code));
                        cal.step_block(&codes, &mut fx);
                        fx
                    },
                    |r, fx| {
                        let cols = c.0[r.clone()]
                            .iter_mut()
                            .zip(&mut c.1[r.clone()])
                            .zip(&mut c.2[r.clone()])
                            .zip(&mut c.3[r.clone()])
                            .zip(&mut c.4[r.clone()])
                            .zip(&mut c.5[r.clone()])
                            .zip(&mut c.6[r]);
                        for (((((((td, v1), v2), st), th), x), y), o) in cols.zip(&fx) {
                            let v = fx_output_volts(cfg, o);
                            (*td, *v1, *v2, *st) = (v.theta_deg, v.vout1ca, v.vout2ca, o.status);
                            (*th, *x, *y) = (i64::from(o.theta), o.xca, o.yca);
                        }
                        // The first stage has stopped only at the end.
                        let _ = give.send(fx);
                    },
                )
            });
        }
        dict(
            py,
            [
                ("theta_deg", theta_deg.into_any().unbind()),
                ("vout1ca", vout1ca.into_any().unbind()),
                ("vout2ca", vout2ca.into_any().unbind()),
                ("status", status.into_any().unbind()),
                ("theta", theta.into_any().unbind()),
                ("xca", xca.into_any().unbind()),
                ("yca", yca.into_any().unbind()),
            ],
        )
    }
}

/// A new numpy array of `n` elements, not yet written: every caller writes
/// all of them before the array reaches Python. numpy's own allocator
/// gives a large array transparent huge pages (`madvise`), so a whole
/// trace's columns cost a few hundred page faults rather than one a 4 KiB
/// page (measured: a third of `process`'s time went to those faults when
/// the columns were Rust vectors).
fn fresh<T: numpy::Element>(py: Python<'_>, n: usize) -> Bound<'_, numpy::PyArray1<T>> {
    // SAFETY: the array's elements are plain numbers (no drop, every bit
    // pattern valid), and each caller writes all `n` of them before the
    // array is returned to Python.
    unsafe { numpy::PyArray1::new_bound(py, n, false) }
}

/// A fresh array's elements, to be written with the GIL released.
///
/// # Safety
/// `a` comes from [`fresh`] in the same call and no Python code has seen
/// it yet, so nothing else reads or writes it while the slice lives.
// numpy's own `as_slice_mut` has this shape: a `&mut` from a shared
// handle, sound only under the contract above.
#[allow(clippy::mut_from_ref)]
unsafe fn slice<'a, T: numpy::Element>(a: &'a Bound<'_, numpy::PyArray1<T>>) -> PyResult<&'a mut [T]> {
    a.as_slice_mut().map_err(value_err)
}

#[pymethods]
impl FixedCalibrator {
    /// A calibrator after reset; `config` is a pipeline configuration as TOML
    /// text (what `amrcomp config --default` prints), None for the default.
    #[new]
    #[pyo3(signature = (config=None))]
    fn new(config: Option<&str>) -> PyResult<Self> {
        let cfg: PipelineConfig = parse(config, "pipeline configuration")?;
        cfg.validate().map_err(|e| PyValueError::new_err(format!("pipeline configuration: {e}")))?;
        let cal = FxCalibrator::new(cfg.clone()).map_err(value_err)?;
        Ok(FixedCalibrator { cal, cfg })
    }

    /// One sample of ADC codes: (theta code, xca, yca, status), the RTL's
    /// output word.
    fn step(&mut self, x: i64, y: i64) -> (u32, i64, i64, u16) {
        let o = self.cal.step(x, y);
        (o.theta, o.xca, o.yca, o.status)
    }

    /// ADC codes (int64 arrays): a dict of numpy arrays, `theta_deg`,
    /// `vout1ca`, `vout2ca`, `status` (what `amrcomp run --engine fixed
    /// --out` writes) and the integer codes of `expected.hex`, `theta`,
    /// `xca`, `yca`.
    fn process_codes<'py>(
        &mut self,
        py: Python<'py>,
        x: PyReadonlyArray1<'py, i64>,
        y: PyReadonlyArray1<'py, i64>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let (x, y) = pair(&x, &y, ("x", "y"))?;
        self.run(py, x.len(), |i| (x[i], y[i]))
    }

    /// Bridge voltages (float64 arrays), turned into codes by the
    /// configuration's ADC as `amrcomp run --engine fixed` does; the same
    /// dict as `process_codes`.
    fn process<'py>(
        &mut self,
        py: Python<'py>,
        vout1: PyReadonlyArray1<'py, f64>,
        vout2: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let (v1, v2) = pair(&vout1, &vout2, ("vout1", "vout2"))?;
        finite(v1, v2)?;
        let adc = self.cfg.adc();
        self.run(py, v1.len(), |i| (adc.code(v1[i]), adc.code(v2[i])))
    }

    /// Bridge voltages as the configuration's ADC codes (x, y), int64
    /// arrays: what `process` steps, for a testbench that drives the RTL.
    fn codes<'py>(
        &self,
        py: Python<'py>,
        vout1: PyReadonlyArray1<'py, f64>,
        vout2: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<(Codes<'py>, Codes<'py>)> {
        let (v1, v2) = pair(&vout1, &vout2, ("vout1", "vout2"))?;
        finite(v1, v2)?;
        let adc = self.cfg.adc();
        let x: Vec<i64> = v1.iter().map(|&v| adc.code(v)).collect();
        let y: Vec<i64> = v2.iter().map(|&v| adc.code(v)).collect();
        Ok((x.into_pyarray_bound(py), y.into_pyarray_bound(py)))
    }

    /// The factor registers in force, as a dict of integers.
    fn factors<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let f = self.cal.factors();
        dict(
            py,
            [
                ("offset1", f.offset1.into_py(py)),
                ("offset2", f.offset2.into_py(py)),
                ("g1", f.g1.into_py(py)),
                ("g2", f.g2.into_py(py)),
                ("t", f.t.into_py(py)),
                ("t1", f.t1.into_py(py)),
                ("a1sq", f.a1sq.into_py(py)),
                ("a2sq", f.a2sq.into_py(py)),
                ("mean_r", f.mean_r.into_py(py)),
            ],
        )
    }

    /// Back to the state after reset, the configuration kept.
    fn reset(&mut self) -> PyResult<()> {
        self.cal = FxCalibrator::new(self.cfg.clone()).map_err(value_err)?;
        Ok(())
    }
}

/// The f64 reference calibrator.
#[pyclass(module = "amrcomp")]
struct FloatCalibrator {
    cal: Calibrator,
    cfg: CalibratorConfig,
}

#[pymethods]
impl FloatCalibrator {
    /// `config`: calibrator settings as TOML text (as examples/calibrator.toml),
    /// None for the defaults.
    #[new]
    #[pyo3(signature = (config=None))]
    fn new(config: Option<&str>) -> PyResult<Self> {
        let cfg: CalibratorConfig = parse(config, "calibrator settings")?;
        let cal =
            Calibrator::new(cfg.clone()).map_err(|e| PyValueError::new_err(format!("calibrator settings: {e}")))?;
        Ok(FloatCalibrator { cal, cfg })
    }

    /// One sample (volts): (theta_deg, vout1ca, vout2ca, status).
    fn step(&mut self, vout1: f64, vout2: f64) -> PyResult<(f64, f64, f64, u16)> {
        finite(&[vout1], &[vout2])?;
        let o = self.cal.step(vout1, vout2);
        Ok((o.theta_deg, o.vout1ca, o.vout2ca, o.status))
    }

    /// Bridge voltages (float64 arrays): `theta_deg`, `vout1ca`, `vout2ca`,
    /// `status`, what `amrcomp run --out` writes.
    fn process<'py>(
        &mut self,
        py: Python<'py>,
        vout1: PyReadonlyArray1<'py, f64>,
        vout2: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let (v1, v2) = pair(&vout1, &vout2, ("vout1", "vout2"))?;
        finite(v1, v2)?;
        let n = v1.len();
        let (theta_deg, vout1ca, vout2ca, status) =
            (fresh::<f64>(py, n), fresh::<f64>(py, n), fresh::<f64>(py, n), fresh::<u16>(py, n));
        {
            // SAFETY: the four arrays were made by `fresh` just above.
            let (a, b, c, d) = unsafe { (slice(&theta_deg)?, slice(&vout1ca)?, slice(&vout2ca)?, slice(&status)?) };
            let mut chunks =
                a.chunks_mut(BLOCK).zip(b.chunks_mut(BLOCK)).zip(c.chunks_mut(BLOCK)).zip(d.chunks_mut(BLOCK));
            let cal = &mut self.cal;
            py.allow_threads(|| {
                // The first stage takes the page faults of a block's columns
                // (it writes them once), the second steps the calibrator
                // into them.
                two_stage(
                    n,
                    |_| {
                        let (((a, b), c), d) = chunks.next().expect("a chunk of each column a block");
                        a.fill(0.0);
                        b.fill(0.0);
                        c.fill(0.0);
                        d.fill(0);
                        (a, b, c, d)
                    },
                    |r, (a, b, c, d)| {
                        let cols = a.iter_mut().zip(b.iter_mut()).zip(c.iter_mut()).zip(d.iter_mut());
                        for ((((td, o1), o2), st), (&x, &y)) in cols.zip(v1[r.clone()].iter().zip(&v2[r])) {
                            let o = cal.step(x, y);
                            (*td, *o1, *o2, *st) = (o.theta_deg, o.vout1ca, o.vout2ca, o.status);
                        }
                    },
                )
            });
        }
        dict(
            py,
            [
                ("theta_deg", theta_deg.into_any().unbind()),
                ("vout1ca", vout1ca.into_any().unbind()),
                ("vout2ca", vout2ca.into_any().unbind()),
                ("status", status.into_any().unbind()),
            ],
        )
    }

    /// The factors in force: offsets (V), t, t1, mean(R) (V²), sin α.
    fn factors<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let f = self.cal.factors();
        dict(
            py,
            [
                ("offset1_v", f.offset1_v.into_py(py)),
                ("offset2_v", f.offset2_v.into_py(py)),
                ("t", f.t.into_py(py)),
                ("t1", f.t1.into_py(py)),
                ("mean_r_v2", f.mean_r_v2.into_py(py)),
                ("sin_alpha", f.sin_alpha.into_py(py)),
            ],
        )
    }

    /// Back to the state after construction, the settings kept.
    fn reset(&mut self) -> PyResult<()> {
        self.cal = Calibrator::new(self.cfg.clone()).map_err(value_err)?;
        Ok(())
    }
}

/// A simulated sensor trace from a sensor description (TOML text, as
/// examples/sensor.toml): a dict of float64 arrays `vout1`, `vout2` and
/// `theta_deg` (the true angle), what `amrcomp simulate` writes.
#[pyfunction]
fn simulate<'py>(py: Python<'py>, sensor: &str) -> PyResult<Bound<'py, PyDict>> {
    let spec: SensorSpec =
        toml::from_str(sensor).map_err(|e| PyValueError::new_err(format!("sensor description: {}", e.message())))?;
    let sim = py.allow_threads(|| spec.simulate()).map_err(value_err)?;
    let t = sim.trace;
    dict(
        py,
        [
            ("theta_deg", t.theta_deg.unwrap_or_default().into_pyarray_bound(py).into_any().unbind()),
            ("vout1", t.vout1.into_pyarray_bound(py).into_any().unbind()),
            ("vout2", t.vout2.into_pyarray_bound(py).into_any().unbind()),
        ],
    )
}

/// The Verilog header (amrcomp_cfg.vh) of a pipeline configuration (TOML
/// text, None for the default): what `amrcomp hdl-params` writes.
#[pyfunction]
#[pyo3(signature = (config=None))]
fn pipeline_header(config: Option<&str>) -> PyResult<String> {
    let cfg: PipelineConfig = parse(config, "pipeline configuration")?;
    cfg.validate().map_err(|e| PyValueError::new_err(format!("pipeline configuration: {e}")))?;
    Ok(amrcomp_model::fxp::hdl::header(&cfg))
}

#[pymodule]
fn _amrcomp(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<FixedCalibrator>()?;
    m.add_class::<FloatCalibrator>()?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(pipeline_header, m)?)?;
    Ok(())
}
