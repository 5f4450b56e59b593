//! Scoring of amrcomp's calibrators, above the model crate
//! ([`amrcomp_model`], which holds the sensor and both calibrators): a run
//! from reset and its errors ([`eval`]), errors per electrical cycle and the
//! settle time ([`settle`]), the goal families and their fixed selections
//! ([`goals`], [`goalset`]), the stress set ([`evalset`]), the
//! reproduction of the paper's tables and figures ([`paper`]) and the f64
//! calibrator's phase term beyond them ([`phase`]). The
//! command line (`amrcomp paper`, `run`'s scoring) and the word-length
//! exploration (`amrcomp-explore`) are built on it.

pub mod eval;
pub mod evalset;
pub mod goals;
pub mod goalset;
pub mod paper;
pub mod phase;
pub mod settle;
