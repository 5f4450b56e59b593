//! Numerics of amrcomp: the AMR sensor model, the paper's batch method and
//! the max/min baseline, the online calibrator (f64) and the bit-accurate fixed-point
//! model of the pipeline ([`fxp`]), angle metrics. Scoring and the paper's
//! reproduction are in `amrcomp-eval`, the word-length exploration in
//! `amrcomp-explore`.
//!
//! Reference: A. Zambrano, H. G. Kerkhoff, "Online Digital Compensation
//! Method for AMR Sensors".

pub mod adc;
pub mod batch;
pub mod control;
pub mod error;
pub mod fxp;
pub mod geometry;
pub mod maxmin;
pub mod metrics;
pub mod online;
pub mod sensor;

pub use adc::Adc;
pub use control::status;
pub use error::ModelError;
pub use online::factors::Factors;
pub use online::{Calibrator, CalibratorConfig, Output};
pub use sensor::{SensorSpec, Simulated, Trace};
