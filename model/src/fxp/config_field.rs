//! One field of a [`PipelineConfig`] by its name: what the word-length
//! exploration varies (`vary.NAME` in a sweep file), set without a round
//! trip through TOML. Every field is a `u32`; the names are the TOML keys.

use super::config::PipelineConfig;
use crate::error::ModelError;

/// The fields, each named once: the list of names and the lookup come from
/// the same line.
macro_rules! fields {
    ($($f:ident),* $(,)?) => {
        impl PipelineConfig {
            /// Every field's name, in declaration order (the TOML keys).
            pub const FIELD_NAMES: &'static [&'static str] = &[$(stringify!($f)),*];

            /// The field called `name`, or `None` if there is none.
            pub fn field(&self, name: &str) -> Option<u32> {
                match name {
                    $(stringify!($f) => Some(self.$f),)*
                    _ => None,
                }
            }

            fn field_mut(&mut self, name: &str) -> Option<&mut u32> {
                match name {
                    $(stringify!($f) => Some(&mut self.$f),)*
                    _ => None,
                }
            }
        }
    };
}

fields!(
    adc_bits,
    full_scale_uv,
    offset_frac_bits,
    comp_frac_bits,
    gain_frac_bits,
    t_frac_bits,
    r_frac_bits,
    est_drop_bits,
    div_frac_bits,
    axis_frac_bits,
    cordic_iterations,
    cordic_guard_bits,
    angle_bits,
    window_len,
    max_window_ticks,
    smoothing_shift,
    drift_shift,
    refine_tol_log2,
    reacquire_tol_log2,
    conv_tol_log2,
    anchor_decimation_log2,
    anchor_slots_log2,
    min_amplitude_lsb,
    min_step_lsb,
    initial_amplitude_lsb,
    clocks_per_sample,
    cordic_stages,
);

impl PipelineConfig {
    /// Sets the field called `name` to `value`. The value is not checked
    /// here: [`PipelineConfig::validate`] checks the whole configuration.
    ///
    /// # Errors
    /// [`ModelError::Field`] when there is no field of that name.
    pub fn set_field(&mut self, name: &str, value: u32) -> Result<(), ModelError> {
        match self.field_mut(name) {
            Some(f) => {
                *f = value;
                Ok(())
            }
            None => Err(ModelError::field(name, "is not a field of the pipeline configuration")),
        }
    }

    /// The default configuration with each of `fields` set.
    ///
    /// # Errors
    /// The first unknown name, as [`PipelineConfig::set_field`].
    pub fn with_fields<'a>(fields: impl IntoIterator<Item = (&'a str, u32)>) -> Result<Self, ModelError> {
        let mut c = PipelineConfig::default();
        for (k, v) in fields {
            c.set_field(k, v)?;
        }
        Ok(c)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The names are exactly the TOML keys, and each one sets its own field
    /// and no other (checked against serde's view of the struct).
    #[test]
    fn every_field_by_name_and_only_that_field() {
        let base = PipelineConfig::default();
        let t = toml::Table::try_from(&base).unwrap();
        let keys: Vec<&str> = t.keys().map(String::as_str).collect();
        let mut names = PipelineConfig::FIELD_NAMES.to_vec();
        names.sort_unstable();
        let mut keys_sorted = keys.clone();
        keys_sorted.sort_unstable();
        assert_eq!(names, keys_sorted);
        for name in PipelineConfig::FIELD_NAMES {
            let mut c = base.clone();
            let v = base.field(name).unwrap() + 1;
            c.set_field(name, v).unwrap();
            let mut want = t.clone();
            want.insert(name.to_string(), toml::Value::Integer(i64::from(v)));
            let want: PipelineConfig = want.try_into().unwrap();
            assert_eq!(c, want, "{name}");
            assert_eq!(c.field(name), Some(v));
        }
    }

    #[test]
    fn an_unknown_name_is_refused_and_named() {
        let mut c = PipelineConfig::default();
        let e = c.set_field("stride", 2).unwrap_err();
        assert_eq!(e.to_string(), "field `stride`: is not a field of the pipeline configuration");
        assert_eq!(c, PipelineConfig::default());
        assert!(PipelineConfig::with_fields([("window_len", 256), ("strid", 1)]).is_err());
        assert_eq!(PipelineConfig::with_fields([("window_len", 256)]).unwrap().window_len, 256);
    }
}
