//! Numerics of amrcomp: the AMR sensor model, the paper's batch method and
//! the max/min baseline, the online calibrator (f64) and the bit-accurate
//! fixed-point model of the pipeline, angle metrics. No I/O. Scoring and the
//! paper's reproduction are in `amrcomp-eval`, the word-length exploration
//! in `amrcomp-explore`.
//!
//! # The API
//!
//! At the crate root:
//! * **sensor simulation**: [`SensorSpec`] (a sensor and its rotation, from
//!   TOML or built) → [`SensorSpec::simulate`] → [`Simulated`] (the
//!   [`Trace`] of bridge voltages with the true angle and parameters), and
//!   the [`Adc`] that turns volts into codes;
//! * **the f64 calibrator**: [`Calibrator`] with its [`CalibratorConfig`],
//!   one [`Output`] a sample, the [`Factors`] in force, the [`status`] bits;
//! * **the fixed-point calibrator**, the golden reference of the RTL:
//!   [`FxCalibrator`] on ADC codes, configured by a [`PipelineConfig`]
//!   (every word length; [`PipelineConfig::set_field`] sets one by name,
//!   [`PipelineConfig::formats`] derives the rest as [`Formats`]), one
//!   [`FxOutput`] a sample, its [`FxFactors`] and [`FxState`];
//! * **golden vectors**: the word layouts of the vector files
//!   ([`fxp::layout`]), their `$readmemh` words ([`fxp::hexwords`]) and
//!   the Verilog header of a configuration ([`fxp::hdl::header`]);
//!   `amrcomp golden` writes the files;
//! * [`ModelError`], every error, naming the field at fault.
//!
//! ```
//! use amrcomp_model::{status, FxCalibrator, PipelineConfig};
//!
//! // A narrower angle output, set by name as the exploration does.
//! let mut cfg = PipelineConfig::default();
//! cfg.set_field("angle_bits", 16)?;
//! let mut cal = FxCalibrator::new(cfg)?;
//! // ADC codes of an offset, imbalanced bridge pair turning at 97 samples a cycle.
//! let mut updates = 0;
//! for i in 0..20_000 {
//!     let p = i as f64 * std::f64::consts::TAU / 97.3;
//!     let (x, y) = ((20_000.0 * p.cos() + 310.0) as i64, (16_500.0 * p.sin() - 215.0) as i64);
//!     let o = cal.step(x, y); // o.theta, o.xca, o.yca, o.status: the RTL's outputs
//!     updates += usize::from(o.status & status::UPDATED != 0);
//! }
//! assert!(updates > 0);
//! // The offset found, in LSB·2^−offset_frac_bits (8): about 310 LSB.
//! assert!((cal.factors().offset1 - 310 * 256).abs() < 256);
//! # Ok::<(), amrcomp_model::ModelError>(())
//! ```
//!
//! The modules below the root that stay public are the twins the RTL's
//! block tests check one module at a time ([`fxp`]'s blocks: divider, square
//! root, CORDIC, accumulation, solver, …; [`control`]: the sequencer,
//! coverage, sector, anchors, extremes, noise meter, drift detectors that
//! both calibrators share; [`geometry`]: the paper's circumcentre and pair
//! terms), public because the co-simulation crate drives each twin beside
//! its Verilog module, and documented as such, not as the API; the paper's
//! methods ([`batch`], [`maxmin`]), the angle [`metrics`] and the sensor's
//! parts ([`sensor`]: bridges, harmonics, drift, speed segments), which a
//! user of the simulator and the scoring needs. The f64 calibrator's module
//! (`online`: its blocks and factors), the ADC and the error type are
//! private, their types re-exported above.
//!
//! Reference: A. Zambrano, H. G. Kerkhoff, "Online Digital Compensation
//! Method for AMR Sensors".

mod adc;
pub mod batch;
pub mod control;
mod error;
pub mod fxp;
pub mod geometry;
pub mod maxmin;
pub mod metrics;
mod online;
pub mod sensor;

pub use adc::Adc;
pub use control::status;
pub use error::ModelError;
pub use fxp::{Formats, FxCalibrator, FxFactors, FxOutput, FxState, PipelineConfig};
pub use online::factors::Factors;
pub use online::{Calibrator, CalibratorConfig, Output};
pub use sensor::{SensorSpec, Simulated, Trace};
