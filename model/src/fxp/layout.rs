//! Field layouts of the golden-vector words: which values, in which order,
//! how wide. One source for the writer (`amrcomp golden`), the manifest and
//! any RTL testbench.
//!
//! Each word is the concatenation of its fields, the first field in the
//! most significant bits, each field in two's complement (signed) or plain
//! binary (unsigned) of exactly its width.

use serde::Serialize;

use super::config::PipelineConfig;
use super::{FxFactors, FxOutput};

/// One field of a word.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct Field {
    pub name: &'static str,
    pub bits: u32,
    pub signed: bool,
}

/// A word: its fields, first = most significant.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct Layout {
    pub fields: Vec<Field>,
}

impl Layout {
    /// Total width, bits.
    pub fn width(&self) -> u32 {
        self.fields.iter().map(|f| f.bits).sum()
    }
    /// Hex digits per line.
    pub fn hex_digits(&self) -> u32 {
        self.width().div_ceil(4)
    }
}

const fn s(name: &'static str, bits: u32) -> Field {
    Field { name, bits, signed: true }
}
const fn u(name: &'static str, bits: u32) -> Field {
    Field { name, bits, signed: false }
}

/// `stimulus.hex`: the two ADC codes of a sample.
pub fn stimulus(c: &PipelineConfig) -> Layout {
    let f = c.formats();
    Layout { fields: vec![s("vout1_code", f.x), s("vout2_code", f.x)] }
}

/// `expected.hex`: every output of the pipeline for a sample.
pub fn expected(c: &PipelineConfig) -> Layout {
    let f = c.formats();
    Layout { fields: vec![u("status", f.status), u("theta", f.angle), s("vout1ca", f.comp), s("vout2ca", f.comp)] }
}

/// `factors.hex`: a factor set and the first sample that uses it.
pub fn factors(c: &PipelineConfig) -> Layout {
    let f = c.formats();
    Layout {
        fields: vec![
            u("sample", 32),
            s("offset1", f.offset),
            s("offset2", f.offset),
            u("g1", f.gain),
            u("g2", f.gain),
            u("t", f.t),
            u("t1", f.t),
            u("mean_r", f.r),
        ],
    }
}

/// Field values of a stimulus word.
pub fn stimulus_values(x: i64, y: i64) -> [i128; 2] {
    [x as i128, y as i128]
}

/// Field values of an expected word.
pub fn expected_values(o: &FxOutput) -> [i128; 4] {
    [o.status as i128, o.theta as i128, o.xca as i128, o.yca as i128]
}

/// Field values of a factors word.
pub fn factors_values(sample: u64, f: &FxFactors) -> [i128; 8] {
    [
        sample as i128,
        f.offset1 as i128,
        f.offset2 as i128,
        f.g1 as i128,
        f.g2 as i128,
        f.t as i128,
        f.t1 as i128,
        f.mean_r as i128,
    ]
}
