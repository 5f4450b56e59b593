//! Numerics of amrcomp: the AMR sensor model, the paper's batch method and
//! the max/min baseline, the online calibrator, angle metrics and the
//! reproduction of the paper's tables.
//!
//! Reference: A. Zambrano, H. G. Kerkhoff, "Online Digital Compensation
//! Method for AMR Sensors".

pub mod adc;
pub mod batch;
pub mod error;
pub mod eval;
pub mod evalset;
pub mod explore;
pub mod fxp;
pub mod geometry;
pub mod goals;
pub mod goalset;
pub mod maxmin;
pub mod metrics;
pub mod online;
pub mod paper;
pub mod sensor;
pub mod settle;

pub use adc::Adc;
pub use error::ModelError;
pub use online::factors::Factors;
pub use online::{status, Calibrator, CalibratorConfig, Output};
pub use sensor::{SensorSpec, Simulated, Trace};
