//! The word-length exploration of amrcomp's fixed-point pipeline, above
//! the model ([`amrcomp_model`]) and its scoring ([`amrcomp_eval`]): the
//! accuracy of a configuration over an evaluation set ([`accuracy`](mod@accuracy)), its
//! silicon cost from Yosys and nextpnr, cached by content hash ([`cost`]),
//! a quick area estimate for the search ([`estimate`]), the golden
//! testbench run that checks a result ([`tb_run`]) and the cheapest
//! configuration under a target error ([`search`]). `amrcomp explore` is
//! its command line.

pub mod accuracy;
pub mod cost;
pub mod estimate;
pub mod search;
pub mod store;
pub mod tb_run;

use std::collections::BTreeMap;

use amrcomp_model::fxp::PipelineConfig;

pub use accuracy::{
    accuracy, default_knobs, default_set, prepare, trace_accuracy, Accuracy, EvalTrace, Knob, Partial, Prepared,
};

/// The default configuration with a point's fields set (a sweep's `base`,
/// one point of its `vary` grid, a step of the search).
///
/// # Errors
/// The first name that is not a field: ``unknown field `NAME` ``.
pub fn point_config(fields: &BTreeMap<String, u32>) -> Result<PipelineConfig, String> {
    let mut c = PipelineConfig::default();
    for (k, v) in fields {
        c.set_field(k, *v).map_err(|_| format!("unknown field `{k}`"))?;
    }
    Ok(c)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_point_sets_its_fields_and_names_an_unknown_one() {
        let c =
            point_config(&BTreeMap::from([("window_len".to_string(), 256), ("angle_bits".to_string(), 12)])).unwrap();
        assert_eq!((c.window_len, c.angle_bits), (256, 12));
        assert_eq!(c.adc_bits, PipelineConfig::default().adc_bits);
        let e = point_config(&BTreeMap::from([("stride".to_string(), 2)])).unwrap_err();
        assert_eq!(e, "unknown field `stride`");
    }
}
