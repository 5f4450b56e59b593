//! The f64 calibrator's C functions, called as C would (from Rust through
//! the rlib): the same outputs as `Calibrator`, whole blocks refused on a
//! non-finite voltage, settings refused by name, NULLs refused.

use std::ffi::CStr;

use amrcomp_ffi::*;
use amrcomp_model::{Calibrator, CalibratorConfig};

fn last() -> String {
    // SAFETY: the library returns a NUL-terminated string.
    unsafe { CStr::from_ptr(amrcomp_last_error()) }.to_string_lossy().into_owned()
}

fn volts(n: usize) -> (Vec<f64>, Vec<f64>) {
    (0..n)
        .map(|i| {
            let p = i as f64 * std::f64::consts::TAU / 211.7;
            (0.068 * p.cos() + 0.0021, 0.055 * p.sin() - 0.0013)
        })
        .unzip()
}

#[test]
fn step_and_block_give_the_calibrators_outputs() {
    let (v1, v2) = volts(30_000);
    let mut h = std::ptr::null_mut();
    // SAFETY: valid arguments throughout; h freed once at the end.
    unsafe {
        assert_eq!(amrcomp_f64_new(std::ptr::null(), &mut h), AmrcompStatus::AmrcompOk);
        let mut got = vec![AmrcompF64Output::default(); v1.len()];
        let half = v1.len() / 2;
        for i in 0..half {
            assert_eq!(amrcomp_f64_step(h, v1[i], v2[i], &mut got[i]), AmrcompStatus::AmrcompOk);
        }
        let rest = v1.len() - half;
        assert_eq!(
            amrcomp_f64_step_block(h, v1[half..].as_ptr(), v2[half..].as_ptr(), rest, got[half..].as_mut_ptr()),
            AmrcompStatus::AmrcompOk
        );
        let mut cal = Calibrator::new(CalibratorConfig::default()).unwrap();
        for (i, g) in got.iter().enumerate() {
            let w: AmrcompF64Output = {
                let o = cal.step(v1[i], v2[i]);
                AmrcompF64Output {
                    vout1ca: o.vout1ca,
                    vout2ca: o.vout2ca,
                    vout1c: o.vout1c,
                    vout2c: o.vout2c,
                    theta_deg: o.theta_deg,
                    status: o.status,
                }
            };
            assert_eq!(*g, w, "sample {i}");
        }
        let mut f = AmrcompF64Factors::default();
        assert_eq!(amrcomp_f64_factors(h, &mut f), AmrcompStatus::AmrcompOk);
        let w = cal.factors();
        assert_eq!(
            (f.offset1_v, f.offset2_v, f.t, f.t1, f.mean_r_v2),
            (w.offset1_v, w.offset2_v, w.t, w.t1, w.mean_r_v2)
        );
        assert!(f.offset1_v != 0.0, "the trace moved the factors");

        // A block with a NaN is refused whole: the state is unchanged.
        let bad1 = [0.01, f64::NAN];
        let bad2 = [0.02, 0.0];
        let mut two = [AmrcompF64Output::default(); 2];
        assert_eq!(
            amrcomp_f64_step_block(h, bad1.as_ptr(), bad2.as_ptr(), 2, two.as_mut_ptr()),
            AmrcompStatus::AmrcompErrInput
        );
        assert!(last().contains("sample 1") && last().contains("not finite"), "{}", last());
        let mut f2 = AmrcompF64Factors::default();
        amrcomp_f64_factors(h, &mut f2);
        assert_eq!(f, f2);

        // Reset starts over.
        assert_eq!(amrcomp_f64_reset(h), AmrcompStatus::AmrcompOk);
        let mut o = AmrcompF64Output::default();
        amrcomp_f64_step(h, v1[0], v2[0], &mut o);
        assert_eq!(o, got[0]);
        amrcomp_f64_free(h);
    }
}

#[test]
fn bad_settings_and_nulls_are_refused_with_a_message() {
    let mut h = std::ptr::NonNull::dangling().as_ptr();
    let text = c"conv_windows = 0\n";
    // SAFETY: valid pointers; nothing is made.
    unsafe {
        assert_eq!(amrcomp_f64_new(text.as_ptr(), &mut h), AmrcompStatus::AmrcompErrConfig);
        assert!(h.is_null());
        assert!(last().contains("conv_windows"), "{}", last());
        let mut fx = std::ptr::NonNull::dangling().as_ptr();
        assert_eq!(amrcomp_fx_new(c"no_such_field = 1\n".as_ptr(), &mut fx), AmrcompStatus::AmrcompErrConfig);
        assert!(fx.is_null() && last().contains("no_such_field"), "{}", last());
        let mut o = AmrcompF64Output::default();
        assert_eq!(amrcomp_f64_step(std::ptr::null_mut(), 0.0, 0.0, &mut o), AmrcompStatus::AmrcompErrNull);
        assert_eq!(amrcomp_f64_new(std::ptr::null(), std::ptr::null_mut()), AmrcompStatus::AmrcompErrNull);
        assert!(last().contains("out is NULL"), "{}", last());
        amrcomp_f64_free(std::ptr::null_mut());
    }
}
