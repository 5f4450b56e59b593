//! `amrcomp simulate`: a trace from a sensor description (TOML file, flags, or both).

use std::path::PathBuf;

use amrcomp_eval::paper;
use amrcomp_model::sensor::Segment;
use amrcomp_model::{Adc, SensorSpec};
use clap::Args;

use std::io::Write;

use crate::out_path::Output;
use crate::out_room;
use crate::progress::Progress;
use amrcomp::trace_npy;

use crate::{toml_file, trace_io, InputError};

/// Sensor description: a TOML file (see `examples/sensor.toml`), a paper
/// case, or the default paper case 5; the flags override any field.
#[derive(Args)]
pub struct SimulateArgs {
    /// Sensor description TOML file.
    #[arg(long)]
    sensor: Option<PathBuf>,
    /// Start from the paper's case N (1..=5) of Tables II/III instead of a file.
    #[arg(long, conflicts_with = "sensor")]
    paper_case: Option<u32>,
    /// Output trace: CSV vout1,vout2,theta_deg and the true parameters of each sample, or for a `.npy` path
    /// float64 of shape (N, 7), the same columns; `-` for standard output (CSV).
    #[arg(long)]
    out: PathBuf,
    #[arg(long)]
    offset1: Option<f64>,
    #[arg(long)]
    offset2: Option<f64>,
    #[arg(long)]
    amplitude1: Option<f64>,
    #[arg(long)]
    amplitude2: Option<f64>,
    /// Phase shift α of bridge 2, electrical degrees.
    #[arg(long)]
    alpha_deg: Option<f64>,
    /// White noise per bridge, V rms.
    #[arg(long)]
    noise_rms: Option<f64>,
    #[arg(long)]
    seed: Option<u64>,
    #[arg(long)]
    sample_rate: Option<f64>,
    /// Replace the rotation by one constant-speed segment (electrical Hz) ...
    #[arg(long, requires = "duration_s")]
    speed_hz: Option<f64>,
    /// ... lasting this long, seconds.
    #[arg(long, requires = "speed_hz")]
    duration_s: Option<f64>,
    /// ADC word length (full scale as in the description, default ±0.1 V).
    #[arg(long)]
    adc_bits: Option<u32>,
    /// No ADC: write the unquantised voltages.
    #[arg(long, conflicts_with = "adc_bits")]
    no_adc: bool,
}

/// Builds the sensor description from the file or case and the flags.
fn spec(a: &SimulateArgs) -> Result<SensorSpec, InputError> {
    let mut s = match (&a.sensor, a.paper_case) {
        (Some(p), _) => toml_file::load_kind::<SensorSpec>(p, 2)?,
        (None, n) => {
            let n = n.unwrap_or(5);
            let c = paper::cases()
                .into_iter()
                .find(|c| c.case == n)
                .ok_or_else(|| InputError(format!("--paper-case: {n} is not a case of the paper (1..=5)")))?;
            paper::case_sensor(&c, paper::F_ELEC_HZ, 100_000)
        }
    };
    if let Some(v) = a.offset1 {
        s.bridge1.offset_v = v;
    }
    if let Some(v) = a.offset2 {
        s.bridge2.offset_v = v;
    }
    if let Some(v) = a.amplitude1 {
        s.bridge1.amplitude_v = v;
    }
    if let Some(v) = a.amplitude2 {
        s.bridge2.amplitude_v = v;
    }
    if let Some(v) = a.alpha_deg {
        s.alpha_deg = v;
    }
    if let Some(v) = a.noise_rms {
        s.noise_rms_v = v;
    }
    if let Some(v) = a.seed {
        s.seed = v;
    }
    if let Some(v) = a.sample_rate {
        s.sample_rate_hz = v;
    }
    if let (Some(speed_hz), Some(duration_s)) = (a.speed_hz, a.duration_s) {
        s.rotation = vec![Segment::Constant { speed_hz, duration_s }];
    }
    if let Some(bits) = a.adc_bits {
        s.adc = Some(Adc { bits, ..s.adc.unwrap_or_default() });
    }
    if a.no_adc {
        s.adc = None;
    }
    let origin = a.sensor.as_ref().map_or("sensor description".to_string(), |p| p.display().to_string());
    s.validate().map_err(|e| InputError(format!("{origin}: {e}")))?;
    Ok(s)
}

/// Runs the command.
///
/// # Errors
/// Bad description ([`InputError`]) or a failed write.
pub fn simulate(a: &SimulateArgs) -> anyhow::Result<()> {
    let s = spec(a)?;
    let origin = a.sensor.as_ref().map_or("sensor description".to_string(), |p| p.display().to_string());
    let inputs: Vec<&std::path::Path> = a.sensor.iter().map(PathBuf::as_path).collect();
    let stream = s.stream().map_err(|e| InputError(e.to_string()))?;
    let n = stream.len();
    // The smallest the trace can be: exact for .npy, a lower bound for CSV
    // (src/out_room.rs).
    let needed = if trace_io::is_npy(&a.out) {
        trace_npy::header(n as u64, 7).len() as u64 + 56 * n as u64
    } else {
        14 * n as u64
    };
    out_room::check(&a.out, needed, out_room::free_bytes(&a.out), &format!("a trace of {n} samples"))?;
    let mut out = Output::create(&a.out, &inputs)?;
    let mut progress = Progress::new(n as u64, "simulate");
    let res = (|| -> anyhow::Result<()> {
        let npy = trace_io::is_npy(&a.out);
        if npy {
            out.write_all(&trace_npy::header(n as u64, 7))?;
        } else {
            out.write_all(trace_io::header(true, true).as_bytes())?;
        }
        let mut buf = Vec::with_capacity(trace_io::BLOCK * 160);
        for (i, x) in stream.enumerate() {
            let vals = [x.vout1, x.vout2, x.theta_deg, x.offset1_v, x.offset2_v, x.amplitude1_v, x.amplitude2_v];
            if let Some(k) = vals.iter().position(|v| !v.is_finite()) {
                let col = match k {
                    0..=2 => ["vout1", "vout2", "theta_deg"][k],
                    _ => trace_io::TRUTH_COLUMNS[k - 3],
                };
                return Err(InputError(format!(
                    "{origin}: sample {i}: `{col}` is {}: the description's values overflow f64; nothing written",
                    vals[k]
                ))
                .into());
            }
            if npy {
                trace_npy::push_row(&mut buf, &vals);
            } else {
                let sample = trace_io::Sample {
                    vout1: x.vout1,
                    vout2: x.vout2,
                    theta_deg: Some(x.theta_deg),
                    truth: Some([x.offset1_v, x.offset2_v, x.amplitude1_v, x.amplitude2_v]),
                };
                trace_io::push_sample(&mut buf, &sample);
            }
            if (i + 1) % trace_io::BLOCK == 0 {
                out.write_all(&buf)?;
                buf.clear();
                progress.tick(i as u64 + 1);
            }
        }
        out.write_all(&buf)?;
        Ok(())
    })();
    res.map_err(|e| match e.downcast::<std::io::Error>() {
        Ok(io) => anyhow::Error::new(io).context(format!("{}: cannot write", out.shown())),
        Err(e) => e,
    })?;
    out.commit()?;
    progress.finish();
    eprintln!("wrote {n} samples to {}", a.out.display());
    Ok(())
}
