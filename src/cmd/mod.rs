//! The commands, one file each; `main.rs` parses the command line and
//! dispatches here. The helpers they share (output paths, progress,
//! scoring, reports) are the binary's other modules.

pub mod config;
pub mod explore;
pub mod golden;
pub mod hdl_params;
pub mod paper;
pub mod run;
pub mod search;
pub mod shard;
pub mod simulate;
pub mod slurm;
