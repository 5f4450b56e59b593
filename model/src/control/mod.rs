//! The control that the f64 calibrator ([`crate::Calibrator`]) and the
//! fixed-point model ([`crate::fxp`]) share, generic over the number type
//! where it holds values: the sequencer and its gears, the sector and the
//! coverage of a window, the anchor registers, the window's extremes, the
//! noise meter, the offsets' drift detectors, the status bits. Each twin
//! keeps only its own arithmetic; neither reaches into the other.

pub mod anchors;
pub mod drift;
pub mod extremes;
pub mod gears;
pub mod noise;
pub mod sector;
pub mod sequencer;
pub mod status;
