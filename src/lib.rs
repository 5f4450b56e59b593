//! The library half of the `amrcomp` command line: trace I/O (CSV and
//! NumPy `.npy`, streamed), shared with its benchmarks (`benches/trace_io.rs`).
//! The commands themselves are in the binary (`src/main.rs`).

pub mod csv_number;
pub mod field_cache;
pub mod fmt_f64;
pub mod trace_blocks;
pub mod trace_csv;
pub mod trace_io;
pub mod trace_npy;

/// An error in what the user gave us: exit code 2.
#[derive(Debug)]
pub struct InputError(pub String);

impl std::fmt::Display for InputError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for InputError {}
