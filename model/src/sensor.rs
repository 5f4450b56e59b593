//! AMR sensor model: the bridge outputs of the paper's eq. (2), generalised.
//!
//! For a magnetic angle θ (period 180°) the electrical angle is φ = 2θ and
//!
//! ```text
//! vout1 = o1(t) + A1(t)·[cos φ       + Σ_h k_h·cos(n_h·φ + p_h)] + n1
//! vout2 = o2(t) + A2(t)·[sin(φ + α)  + Σ_h k_h·sin(n_h·φ + p_h)] + n2
//! ```
//!
//! where each bridge has its own harmonic list (order `n_h`, amplitude `k_h`
//! relative to the fundamental, phase `p_h`), `α` is the phase shift of
//! bridge 2, `n1`, `n2` are independent white Gaussian noise samples (seeded
//! ChaCha8 stream, so a trace is reproducible bit for bit) and `o(t)`, `A(t)`
//! drift over the trace (see [`Drift`]). The angle follows a [`Segment`]
//! list; the ADC ([`Adc`]) quantises and saturates at the end.
//!
//! Speeds are electrical frequencies: one electrical cycle (360° of φ) is
//! 180° of θ.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use serde::{Deserialize, Serialize};

use crate::adc::Adc;
use crate::error::ModelError;

/// One extra harmonic of a bridge.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Harmonic {
    /// Order n (2 = second harmonic of the electrical frequency), 2..=64.
    pub order: u32,
    /// Amplitude relative to the bridge's fundamental.
    pub rel_amplitude: f64,
    /// Phase in degrees (electrical).
    #[serde(default)]
    pub phase_deg: f64,
}

/// Static parameters of one bridge.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Bridge {
    /// Offset voltage at the start of the trace, V.
    #[serde(default)]
    pub offset_v: f64,
    /// Amplitude of the fundamental at the start of the trace, V.
    pub amplitude_v: f64,
    /// Extra harmonics.
    #[serde(default)]
    pub harmonics: Vec<Harmonic>,
}

/// Shape of the aging curve `f(t)`, with `f(0) = 0`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum DriftModel {
    /// `f(t) = t / T` over the whole trace of duration T (f(T) = 1).
    Linear,
    /// `f(t) = 1 − exp(−t / tau_s)`: fast early aging that settles.
    Exponential,
    /// `f(t) = 0` before `tau_s`, 1 from then on: a sudden change (a magnet
    /// swapped, a temperature step, a mechanical shock).
    Step,
}

/// Drift of offsets and amplitudes over the trace.
///
/// `offset_i(t) = offset_i + offset_i_v · f(t)`,
/// `amplitude_i(t) = amplitude_i · (1 + amplitude_i_rel · f(t))`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Drift {
    pub model: DriftModel,
    /// Time constant of the exponential model, or the time of the step, s
    /// (ignored by linear).
    #[serde(default)]
    pub tau_s: f64,
    #[serde(default)]
    pub offset1_v: f64,
    #[serde(default)]
    pub offset2_v: f64,
    #[serde(default)]
    pub amplitude1_rel: f64,
    #[serde(default)]
    pub amplitude2_rel: f64,
}

/// One piece of the rotation profile. Durations in seconds, speeds as signed
/// electrical frequencies in Hz (negative = reverse rotation).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase", tag = "kind", deny_unknown_fields)]
pub enum Segment {
    /// Constant speed.
    Constant { speed_hz: f64, duration_s: f64 },
    /// Speed changing linearly from `from_hz` to `to_hz` (a reversal when the signs differ).
    Ramp { from_hz: f64, to_hz: f64, duration_s: f64 },
    /// Stand-still at the current angle.
    Hold { duration_s: f64 },
    /// Speed `mean_hz + depth_hz·sin(2π·mod_hz·t)`.
    Wobble { mean_hz: f64, depth_hz: f64, mod_hz: f64, duration_s: f64 },
    /// Back and forth (triangle) between the magnetic angles `from_deg` and
    /// `to_deg`, starting at `from_deg`, `period_s` per round trip. A sweep of
    /// less than 180° never covers a full electrical cycle.
    Sweep { from_deg: f64, to_deg: f64, period_s: f64, duration_s: f64 },
}

impl Segment {
    /// θ in degrees at time `t` into the segment that started at `theta0`.
    /// A sweep starts at its own `from_deg`, wherever the previous segment
    /// left the angle.
    fn angle_deg(&self, theta0: f64, t: f64) -> f64 {
        // θ advances 180° per electrical cycle.
        match *self {
            Segment::Constant { speed_hz, .. } => theta0 + 180.0 * speed_hz * t,
            Segment::Ramp { from_hz, to_hz, duration_s } => {
                let a = if duration_s > 0.0 { (to_hz - from_hz) / duration_s } else { 0.0 };
                theta0 + 180.0 * (from_hz * t + 0.5 * a * t * t)
            }
            Segment::Hold { .. } => theta0,
            Segment::Wobble { mean_hz, depth_hz, mod_hz, .. } => {
                let w = 2.0 * std::f64::consts::PI * mod_hz;
                let osc = if mod_hz != 0.0 { depth_hz * (1.0 - (w * t).cos()) / w } else { 0.0 };
                theta0 + 180.0 * (mean_hz * t + osc)
            }
            Segment::Sweep { from_deg, to_deg, period_s, .. } => {
                let ph = (t / period_s).fract();
                let tri = if ph < 0.5 { 2.0 * ph } else { 2.0 - 2.0 * ph };
                from_deg + (to_deg - from_deg) * tri
            }
        }
    }

    fn duration_s(&self) -> f64 {
        match *self {
            Segment::Constant { duration_s, .. }
            | Segment::Ramp { duration_s, .. }
            | Segment::Hold { duration_s }
            | Segment::Wobble { duration_s, .. }
            | Segment::Sweep { duration_s, .. } => duration_s,
        }
    }
}

/// A complete sensor and acquisition description.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SensorSpec {
    /// Sample rate, Hz.
    pub sample_rate_hz: f64,
    /// Magnetic angle θ at the first sample, degrees.
    #[serde(default)]
    pub start_deg: f64,
    pub bridge1: Bridge,
    pub bridge2: Bridge,
    /// Phase shift α of bridge 2, degrees (electrical).
    #[serde(default)]
    pub alpha_deg: f64,
    /// RMS of the white Gaussian noise added to each bridge, V.
    #[serde(default)]
    pub noise_rms_v: f64,
    /// Noise seed.
    #[serde(default)]
    pub seed: u64,
    #[serde(default)]
    pub drift: Option<Drift>,
    /// Rotation profile, played in order.
    pub rotation: Vec<Segment>,
    /// The ADC; `None` leaves the voltages unquantised.
    #[serde(default)]
    pub adc: Option<Adc>,
}

/// A recorded or simulated trace: bridge voltages and, when known, the true
/// magnetic angle.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Trace {
    pub vout1: Vec<f64>,
    pub vout2: Vec<f64>,
    /// True θ in degrees, in [0, 180).
    pub theta_deg: Option<Vec<f64>>,
}

impl Trace {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.vout1.len()
    }
    /// True when the trace holds no sample.
    pub fn is_empty(&self) -> bool {
        self.vout1.is_empty()
    }
}

/// True per-sample parameters of the sensor, for the oracle compensation.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TrueParams {
    pub offset1_v: Vec<f64>,
    pub offset2_v: Vec<f64>,
    pub amplitude1_v: Vec<f64>,
    pub amplitude2_v: Vec<f64>,
    /// The phase shift α of bridge 2, radians (constant over a trace).
    pub alpha_rad: f64,
}

/// A simulation result: the trace and the truth behind it.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Simulated {
    pub trace: Trace,
    pub truth: TrueParams,
}

impl SensorSpec {
    /// The nominal paper-like sensor: the given offsets and amplitudes, a
    /// constant speed, the default 16-bit ADC, no noise.
    pub fn simple(o1: f64, o2: f64, a1: f64, a2: f64, speed_hz: f64, fs: f64, n: usize) -> Self {
        SensorSpec {
            sample_rate_hz: fs,
            start_deg: 0.0,
            bridge1: Bridge { offset_v: o1, amplitude_v: a1, harmonics: vec![] },
            bridge2: Bridge { offset_v: o2, amplitude_v: a2, harmonics: vec![] },
            alpha_deg: 0.0,
            noise_rms_v: 0.0,
            seed: 0,
            drift: None,
            rotation: vec![Segment::Constant { speed_hz, duration_s: n as f64 / fs }],
            adc: Some(Adc::default()),
        }
    }

    /// Number of samples the rotation profile spans.
    pub fn sample_count(&self) -> usize {
        let total: f64 = self.rotation.iter().map(Segment::duration_s).sum();
        (total * self.sample_rate_hz).round().max(0.0) as usize
    }

    /// Checks every field, naming the first that is out of range.
    ///
    /// # Errors
    /// [`ModelError::Field`] with the field's name and the bound it breaks.
    pub fn validate(&self) -> Result<(), ModelError> {
        let fin = |name: &str, v: f64| {
            if v.is_finite() {
                Ok(())
            } else {
                Err(ModelError::field(name, "must be a finite number"))
            }
        };
        if !(self.sample_rate_hz.is_finite() && self.sample_rate_hz > 0.0) {
            return Err(ModelError::field("sample_rate_hz", "must be > 0"));
        }
        fin("start_deg", self.start_deg)?;
        fin("alpha_deg", self.alpha_deg)?;
        if !(self.noise_rms_v.is_finite() && self.noise_rms_v >= 0.0) {
            return Err(ModelError::field("noise_rms_v", "must be >= 0"));
        }
        for (name, b) in [("bridge1", &self.bridge1), ("bridge2", &self.bridge2)] {
            fin(&format!("{name}.offset_v"), b.offset_v)?;
            if !(b.amplitude_v.is_finite() && b.amplitude_v > 0.0) {
                return Err(ModelError::field(&format!("{name}.amplitude_v"), "must be > 0"));
            }
            for (i, h) in b.harmonics.iter().enumerate() {
                if !(2..=64).contains(&h.order) {
                    return Err(ModelError::field(&format!("{name}.harmonics[{i}].order"), "must be in 2..=64"));
                }
                fin(&format!("{name}.harmonics[{i}].rel_amplitude"), h.rel_amplitude)?;
                fin(&format!("{name}.harmonics[{i}].phase_deg"), h.phase_deg)?;
            }
        }
        if let Some(d) = &self.drift {
            if d.model == DriftModel::Exponential && !(d.tau_s.is_finite() && d.tau_s > 0.0) {
                return Err(ModelError::field("drift.tau_s", "must be > 0 for the exponential model"));
            }
            if d.model == DriftModel::Step && !(d.tau_s.is_finite() && d.tau_s >= 0.0) {
                return Err(ModelError::field("drift.tau_s", "must be >= 0 for the step model"));
            }
            fin("drift.offset1_v", d.offset1_v)?;
            fin("drift.offset2_v", d.offset2_v)?;
            if !(d.amplitude1_rel.is_finite() && d.amplitude1_rel > -1.0) {
                return Err(ModelError::field("drift.amplitude1_rel", "must be > -1"));
            }
            if !(d.amplitude2_rel.is_finite() && d.amplitude2_rel > -1.0) {
                return Err(ModelError::field("drift.amplitude2_rel", "must be > -1"));
            }
        }
        if self.rotation.is_empty() {
            return Err(ModelError::field("rotation", "needs at least one segment"));
        }
        for (i, s) in self.rotation.iter().enumerate() {
            let at = |f: &str| format!("rotation[{i}].{f}");
            let d = s.duration_s();
            if !(d.is_finite() && d >= 0.0) {
                return Err(ModelError::field(&at("duration_s"), "must be >= 0"));
            }
            // An electrical speed above half the sample rate aliases: the
            // samples would show a slower rotation (and a huge one, 1e308,
            // overflows the angle to NaN).
            let nyquist = self.sample_rate_hz / 2.0;
            let speed = |f: &str, v: f64| {
                fin(&at(f), v)?;
                if v.abs() > nyquist {
                    return Err(ModelError::field(
                        &at(f),
                        &format!("{v} Hz is beyond half the sample rate ({nyquist} Hz): the trace would alias"),
                    ));
                }
                Ok(())
            };
            match *s {
                Segment::Constant { speed_hz, .. } => speed("speed_hz", speed_hz)?,
                Segment::Ramp { from_hz, to_hz, .. } => {
                    speed("from_hz", from_hz)?;
                    speed("to_hz", to_hz)?;
                }
                Segment::Hold { .. } => {}
                Segment::Wobble { mean_hz, depth_hz, mod_hz, .. } => {
                    fin(&at("mean_hz"), mean_hz)?;
                    fin(&at("depth_hz"), depth_hz)?;
                    speed("mean_hz + |depth_hz|", mean_hz.abs() + depth_hz.abs())?;
                    fin(&at("mod_hz"), mod_hz)?;
                }
                Segment::Sweep { from_deg, to_deg, period_s, .. } => {
                    fin(&at("from_deg"), from_deg)?;
                    fin(&at("to_deg"), to_deg)?;
                    if !(period_s.is_finite() && period_s > 0.0) {
                        return Err(ModelError::field(&at("period_s"), "must be > 0"));
                    }
                }
            }
        }
        if let Some(adc) = &self.adc {
            adc.validate()?;
        }
        if self.sample_count() == 0 {
            return Err(ModelError::field("rotation", "spans no sample (durations too short)"));
        }
        if self.sample_count() > 200_000_000 {
            return Err(ModelError::field("rotation", "spans more than 200 million samples"));
        }
        Ok(())
    }

    /// The magnetic angle θ (degrees, unwrapped) of every sample, all at
    /// once: the reference [`SampleStream`] is tested against.
    #[cfg(test)]
    fn angles_deg(&self, n: usize) -> Vec<f64> {
        let dt = 1.0 / self.sample_rate_hz;
        let mut out = Vec::with_capacity(n);
        let mut theta = self.start_deg;
        // Each segment starts at its own sample index; the angle is
        // integrated in closed form within a segment, and the next segment
        // starts where this one stands at its end.
        let mut seg_start = 0usize;
        let mut t_end = 0.0;
        for seg in &self.rotation {
            t_end += seg.duration_s();
            let seg_end = ((t_end * self.sample_rate_hz).round() as usize).clamp(seg_start, n);
            let theta0 = theta;
            for k in 0..seg_end - seg_start {
                out.push(seg.angle_deg(theta0, k as f64 * dt));
            }
            theta = seg.angle_deg(theta0, (seg_end - seg_start) as f64 * dt);
            seg_start = seg_end;
        }
        while out.len() < n {
            out.push(theta);
        }
        out
    }

    /// Simulates the trace.
    ///
    /// # Errors
    /// The first invalid field, as [`SensorSpec::validate`].
    pub fn simulate(&self) -> Result<Simulated, ModelError> {
        let stream = self.stream()?;
        let n = stream.len();
        let mut sim = Simulated::default();
        let tr = &mut sim.trace;
        let truth = &mut sim.truth;
        truth.alpha_rad = self.alpha_deg.to_radians();
        tr.vout1.reserve(n);
        tr.vout2.reserve(n);
        let mut th_out = Vec::with_capacity(n);
        for s in stream {
            tr.vout1.push(s.vout1);
            tr.vout2.push(s.vout2);
            th_out.push(s.theta_deg);
            truth.offset1_v.push(s.offset1_v);
            truth.offset2_v.push(s.offset2_v);
            truth.amplitude1_v.push(s.amplitude1_v);
            truth.amplitude2_v.push(s.amplitude2_v);
        }
        tr.theta_deg = Some(th_out);
        Ok(sim)
    }

    /// The same samples as [`SensorSpec::simulate`], one at a time, in
    /// constant memory.
    ///
    /// # Errors
    /// The first invalid field, as [`SensorSpec::validate`].
    pub fn stream(&self) -> Result<SampleStream<'_>, ModelError> {
        self.validate()?;
        let n = self.sample_count();
        // validate() checked noise_rms_v >= 0 and finite.
        let noise = Normal::new(0.0, self.noise_rms_v).map_err(|_| ModelError::field("noise_rms_v", "invalid"))?;
        let st = SampleStream {
            spec: self,
            n,
            i: 0,
            rng: ChaCha8Rng::seed_from_u64(self.seed),
            noise,
            duration: n as f64 / self.sample_rate_hz,
            alpha: self.alpha_deg.to_radians(),
            seg: 0,
            active: false,
            seg_start: 0,
            seg_end: 0,
            t_end: 0.0,
            theta0: self.start_deg,
            theta: self.start_deg,
        };
        Ok(st)
    }

    /// Offsets and amplitudes at time `t` of a trace lasting `duration`.
    fn params_at(&self, t: f64, duration: f64) -> (f64, f64, f64, f64) {
        let (b1, b2) = (&self.bridge1, &self.bridge2);
        match &self.drift {
            None => (b1.offset_v, b2.offset_v, b1.amplitude_v, b2.amplitude_v),
            Some(d) => {
                let f = match d.model {
                    DriftModel::Linear => {
                        if duration > 0.0 {
                            t / duration
                        } else {
                            0.0
                        }
                    }
                    DriftModel::Exponential => 1.0 - (-t / d.tau_s).exp(),
                    DriftModel::Step => {
                        if t >= d.tau_s {
                            1.0
                        } else {
                            0.0
                        }
                    }
                };
                (
                    b1.offset_v + d.offset1_v * f,
                    b2.offset_v + d.offset2_v * f,
                    b1.amplitude_v * (1.0 + d.amplitude1_rel * f),
                    b2.amplitude_v * (1.0 + d.amplitude2_rel * f),
                )
            }
        }
    }
}

/// One simulated sample with the truth behind it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SimSample {
    pub vout1: f64,
    pub vout2: f64,
    /// True θ, degrees in [0, 180).
    pub theta_deg: f64,
    pub offset1_v: f64,
    pub offset2_v: f64,
    pub amplitude1_v: f64,
    pub amplitude2_v: f64,
}

/// The samples of a [`SensorSpec`], generated one at a time
/// ([`SensorSpec::stream`]): the angle integrated segment by segment as
/// [`SensorSpec::simulate`] does, the noise from the same seeded stream.
pub struct SampleStream<'a> {
    spec: &'a SensorSpec,
    n: usize,
    i: usize,
    rng: ChaCha8Rng,
    noise: Normal<f64>,
    duration: f64,
    alpha: f64,
    /// Index of the current segment (`rotation.len()`: past the last).
    seg: usize,
    /// Whether segment `seg` has been entered (its end computed).
    active: bool,
    seg_start: usize,
    seg_end: usize,
    t_end: f64,
    /// θ where the current segment started.
    theta0: f64,
    /// θ after the last segment (held to the end of the trace).
    theta: f64,
}

impl SampleStream<'_> {
    /// Number of samples the stream yields in all.
    pub fn len(&self) -> usize {
        self.n
    }

    /// True for a stream of no sample.
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// θ of sample `i` (called with `i` increasing by one), as
    /// `angles_deg` computes it.
    fn angle_deg(&mut self) -> f64 {
        let rot = &self.spec.rotation;
        let dt = 1.0 / self.spec.sample_rate_hz;
        loop {
            if self.seg >= rot.len() {
                return self.theta;
            }
            if !self.active {
                self.t_end += rot[self.seg].duration_s();
                self.seg_end = ((self.t_end * self.spec.sample_rate_hz).round() as usize).clamp(self.seg_start, self.n);
                self.theta0 = self.theta;
                self.active = true;
            }
            if self.i < self.seg_end {
                return rot[self.seg].angle_deg(self.theta0, (self.i - self.seg_start) as f64 * dt);
            }
            // The segment has ended: the next starts where it stands.
            self.theta = rot[self.seg].angle_deg(self.theta0, (self.seg_end - self.seg_start) as f64 * dt);
            self.seg_start = self.seg_end;
            self.seg += 1;
            self.active = false;
        }
    }
}

impl Iterator for SampleStream<'_> {
    type Item = SimSample;

    fn next(&mut self) -> Option<SimSample> {
        if self.i >= self.n {
            return None;
        }
        let spec = self.spec;
        let th = self.angle_deg();
        let t = self.i as f64 / spec.sample_rate_hz;
        let (o1, o2, a1, a2) = spec.params_at(t, self.duration);
        let phi = 2.0 * th.to_radians();
        let mut s1 = phi.cos();
        for h in &spec.bridge1.harmonics {
            s1 += h.rel_amplitude * (h.order as f64 * phi + h.phase_deg.to_radians()).cos();
        }
        let mut s2 = (phi + self.alpha).sin();
        for h in &spec.bridge2.harmonics {
            s2 += h.rel_amplitude * (h.order as f64 * phi + h.phase_deg.to_radians()).sin();
        }
        let (n1, n2) = if spec.noise_rms_v > 0.0 {
            (self.noise.sample(&mut self.rng), self.noise.sample(&mut self.rng))
        } else {
            (0.0, 0.0)
        };
        let mut v1 = o1 + a1 * s1 + n1;
        let mut v2 = o2 + a2 * s2 + n2;
        if let Some(adc) = &spec.adc {
            v1 = adc.volts(adc.code(v1));
            v2 = adc.volts(adc.code(v2));
        }
        self.i += 1;
        Some(SimSample {
            vout1: v1,
            vout2: v2,
            theta_deg: th.rem_euclid(180.0),
            offset1_v: o1,
            offset2_v: o2,
            amplitude1_v: a1,
            amplitude2_v: a2,
        })
    }

    fn size_hint(&self) -> (usize, Option<usize>) {
        let left = self.n - self.i;
        (left, Some(left))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The stream's angles are `angles_deg`'s, bit for bit, through every
    /// kind of segment, an empty one, and the hold past the last.
    #[test]
    fn stream_angles_match_the_whole_trace_integration() {
        let mut s = SensorSpec::simple(0.001, -0.002, 0.07, 0.06, 97.0, 10_000.0, 100);
        s.rotation = vec![
            Segment::Constant { speed_hz: 97.0, duration_s: 0.0123 },
            Segment::Ramp { from_hz: 50.0, to_hz: -80.0, duration_s: 0.02 },
            Segment::Hold { duration_s: 0.00004 },
            Segment::Constant { speed_hz: 10.0, duration_s: 0.0 },
            Segment::Wobble { mean_hz: 40.0, depth_hz: 10.0, mod_hz: 3.0, duration_s: 0.0311 },
            Segment::Sweep { from_deg: 10.0, to_deg: 150.0, period_s: 0.004, duration_s: 0.01 },
        ];
        let n = s.sample_count();
        let want: Vec<f64> = s.angles_deg(n).iter().map(|t| t.rem_euclid(180.0)).collect();
        let got: Vec<f64> = s.stream().unwrap().map(|x| x.theta_deg).collect();
        assert_eq!(got.len(), n);
        for (i, (g, w)) in got.iter().zip(&want).enumerate() {
            assert_eq!(g.to_bits(), w.to_bits(), "sample {i}: stream {g}, whole {w}");
        }
    }
}
