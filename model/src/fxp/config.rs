//! `PipelineConfig`: every word length and count of the fixed-point
//! pipeline, the single source of truth from which the model, the Verilog
//! parameters and the golden vectors take their widths.
//!
//! Every field is an integer with a documented range; [`PipelineConfig::formats`]
//! derives every other width (the rule for each is in [`Formats`]).
//! Units: `LSB` is one ADC code; a value "in LSB·2^−F" is an integer with F
//! fractional bits.

use serde::{Deserialize, Serialize};

use super::arith::bit_len;
use crate::error::ModelError;

/// The configuration. See the field docs for ranges; `Default` is the
/// design point documented in `docs/fixed-point.md`.
#[derive(Clone, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PipelineConfig {
    /// ADC word length, signed two's complement; 8..=24.
    pub adc_bits: u32,
    /// ADC full scale in µV (code −2^(adc_bits−1) is −full scale), for
    /// conversions to and from volts only; 1..=10_000_000.
    pub full_scale_uv: u32,
    /// Fractional bits of the offset registers (LSB·2^−F); 0..=16.
    pub offset_frac_bits: u32,
    /// Fractional bits of the compensated signals vout1ca, vout2ca; 0..=8.
    pub comp_frac_bits: u32,
    /// Fractional bits of the reciprocal gains g = 1/t (unsigned, 2 integer bits); 8..=30.
    pub gain_frac_bits: u32,
    /// Fractional bits of t, t1 (unsigned, 2 integer bits); 8..=30.
    pub t_frac_bits: u32,
    /// Fractional bits of A1², A2² and mean(R) (unsigned, LSB²·2^−F); 0..=8.
    pub r_frac_bits: u32,
    /// Fractional bits the estimator drops from the compensated signals
    /// (rounded) before forming triples and pairs; 0..=comp_frac_bits+8.
    pub est_drop_bits: u32,
    /// Fractional bits of the residual-centre quotients (estimator point units); 4..=24.
    pub div_frac_bits: u32,
    /// Fractional bits of the squared semi-axis quotients (point² units); 0..=16.
    pub axis_frac_bits: u32,
    /// CORDIC iterations; 4..=32.
    pub cordic_iterations: u32,
    /// CORDIC guard bits (angle and data); 0..=8.
    pub cordic_guard_bits: u32,
    /// θ output width: `2^angle_bits` codes per 180°; 8..=28.
    pub angle_bits: u32,
    /// Samples per tick (the solver's time budget); 64..=1_048_576.
    pub window_len: u32,
    /// Most ticks a window may span; 1..=256.
    pub max_window_ticks: u32,
    /// Tracking: smoothing shift of the factor updates; 2..=8.
    pub smoothing_shift: u32,
    /// Tracking: drift-loop gain 2^−n; 0 (no drift loop) or
    /// smoothing_shift+2..=16.
    pub drift_shift: u32,
    /// Acquisition: a refining window within 2^−n (deviation level ≥ n)
    /// ends the acquisition; 4..=30.
    pub refine_tol_log2: u32,
    /// Tracking: a window deviating by more than 2^−n (level < n) starts a
    /// new acquisition; 2..=16.
    pub reacquire_tol_log2: u32,
    /// CONVERGED tolerance 2^−n (or the noise level, when larger); 15..=30.
    pub conv_tol_log2: u32,
    /// Anchor replacement probability 2^−n (LFSR); 0..=8.
    pub anchor_decimation_log2: u32,
    /// 2^n anchor slots per sector; 0..=3.
    pub anchor_slots_log2: u32,
    /// Minimum compensated radius of a usable sample, LSB; 0..=2^(adc_bits−1).
    pub min_amplitude_lsb: u32,
    /// A usable sample feeds the estimator once it is at least this far
    /// (|Δx| + |Δy|, compensated) from the last one that did, LSB;
    /// 0..=2^(adc_bits−1).
    pub min_step_lsb: u32,
    /// Amplitude assumed by the factors after reset (t = t1 = 1), LSB; 1..=2^(adc_bits−1).
    pub initial_amplitude_lsb: u32,
    /// The RTL's schedule: at most one sample every `clocks_per_sample`
    /// clocks (the initiation interval); 1 or [`FOLD_MIN_CLOCKS`]..=64.
    /// 1: the parallel datapath, one sample a clock, combinational; N ≥ 30
    /// (default 32): the folded one, a shared multiplier over the sample's
    /// clocks and the CORDIC running [`PipelineConfig::cordic_per_clock`]
    /// iterations a clock. Timing only: every output is the same whatever
    /// the schedule (docs/hdl.md).
    pub clocks_per_sample: u32,
    /// One sample a clock (`clocks_per_sample` = 1) only: the CORDIC's
    /// register stages, the output register counted; 1..=`cordic_iterations`.
    /// 1 (default): the CORDIC is combinational between the taking edge and
    /// the output register; S > 1: pipelined, ⌈n / S⌉ iterations a stage and
    /// S − 1 registers between them, for a higher clock at the same one
    /// sample a clock and a latency of S clocks. Timing only, like the
    /// schedule; folded schedules need 1 (their CORDIC is iterative).
    pub cordic_stages: u32,
}

impl Default for PipelineConfig {
    fn default() -> Self {
        PipelineConfig {
            adc_bits: 16,
            full_scale_uv: 100_000,
            offset_frac_bits: 8,
            comp_frac_bits: 6,
            gain_frac_bits: 20,
            t_frac_bits: 20,
            r_frac_bits: 2,
            est_drop_bits: 4,
            div_frac_bits: 16,
            axis_frac_bits: 4,
            cordic_iterations: 20,
            cordic_guard_bits: 7,
            angle_bits: 20,
            window_len: 512,
            max_window_ticks: 32,
            smoothing_shift: 3,
            drift_shift: 6,
            refine_tol_log2: 11,
            reacquire_tol_log2: 8,
            conv_tol_log2: 15,
            anchor_decimation_log2: 3,
            anchor_slots_log2: 3,
            min_amplitude_lsb: 3277,
            min_step_lsb: 66,
            initial_amplitude_lsb: 22282,
            clocks_per_sample: 32,
            cordic_stages: 1,
        }
    }
}

/// Every derived width, in bits. Signed words are two's complement.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct Formats {
    /// ADC codes: signed `adc_bits`.
    pub x: u32,
    /// Offsets, signed, LSB·2^−OF: `adc_bits + OF` (±full scale).
    pub offset: u32,
    /// Offset-compensated signal `x·2^OF − o`, signed: `adc_bits + OF + 1`
    /// (exact: |x·2^OF − o| < 2^(adc_bits+OF)).
    pub xc: u32,
    /// Reciprocal gain g, unsigned, 2 integer bits: `GF + 2` (g < 4).
    pub gain: u32,
    /// t, t1, unsigned, 2 integer bits: `TF + 2`.
    pub t: u32,
    /// A1², A2², mean(R), unsigned LSB²·2^−RF: `2·adc_bits + RF`
    /// (amplitudes below 2^adc_bits LSB, twice full scale).
    pub r: u32,
    /// Compensated signals, signed LSB·2^−CF, saturated: `adc_bits + 1 + CF` (±2 full scales).
    pub comp: u32,
    /// Estimator points, signed, LSB·2^(ED−CF), saturated: `comp − ED`.
    pub point: u32,
    /// Triple numerators num1, num2: `3·P + 1`; denominator 2(CE−DF): `2·P + 3` (P = point).
    pub tri_num: u32,
    pub tri_den: u32,
    /// Pair numerator (x_b·y_a)² − (x_a·y_b)²: `4·P − 2`; denominators: `2·P`.
    pub pair_num: u32,
    pub pair_den: u32,
    /// Most samples in a window: `window_len · max_window_ticks`.
    pub max_window_samples: u64,
    /// Accumulators: term width + `bit_len(max_window_samples)`, so that
    /// N terms of the largest magnitude cannot overflow.
    pub acc_tri_num: u32,
    pub acc_tri_den: u32,
    pub acc_pair_num: u32,
    pub acc_pair_den: u32,
    /// Quotient magnitudes: centre `P + DF`, squared semi-axis `2P − 2 + AF`,
    /// A²/R `2·TF + 1`, g `GF + 2`.
    pub q_centre: u32,
    pub q_axis: u32,
    pub q_ratio: u32,
    pub q_gain: u32,
    /// Square-root result bits: `TF + 1` (t < √2).
    pub sqrt: u32,
    /// CORDIC x/y registers: `comp + 3 + guard`.
    pub cordic_xy: u32,
    /// θ output, unsigned: `angle_bits`.
    pub angle: u32,
    /// Status word: 10.
    pub status: u32,
    /// Drift-loop accumulators, signed: offsets `offset + 17`, squared
    /// amplitudes `r + 18` (saturated).
    pub drift_o: u32,
    pub drift_a: u32,
    /// Noise meter: r² of a compensated sample, unsigned `2·comp + 1`; the
    /// sum of |Δ²r²| over a window, unsigned `2·comp + 3 + bit_len(N)`; the
    /// count, unsigned `bit_len(N)` (N = `max_window_samples`).
    pub noise_r2: u32,
    pub noise_sum: u32,
    pub noise_count: u32,
    /// Step gate: |Δx| + |Δy| of compensated samples, unsigned `comp + 1`.
    pub step: u32,
    /// Seed: ρ = A1²/A2², unsigned with [`SEED_RHO_FRAC`] fractional bits:
    /// `SEED_RHO_FRAC + 4` (ρ < 16).
    pub q_rho: u32,
    /// Point LSB exponent relative to the ADC LSB: `ED − CF`.
    pub point_exp: i32,
    /// Solver rescaling shifts (right shifts, rounded): centre·t → offset
    /// `DF + TF + CF − ED − OF`; s·t² → A² `AF + 2TF + 2CF − 2ED − RF`.
    pub shift_offset: i32,
    pub shift_a2: i32,
}

/// Largest datapath angle error bound for which CONVERGED can be vouched
/// for, degrees: half the 0.002° that the honesty bound allows above twice
/// the oracle's error.
pub const COARSE_BOUND_DEG: f64 = 0.001;

/// Fractional bits of the seed's ratio ρ = A1²/A2² (`docs/fixed-point.md`).
pub const SEED_RHO_FRAC: u32 = 20;

/// The folded datapath (`clocks_per_sample` ≥ [`FOLD_MIN_CLOCKS`]): rising
/// edges after the one that takes a sample to the one that steps the state
/// with it. The four products of the compensation (x_c·g1, y_c·g2, x², y²)
/// run on the shared multiplier in the clocks between (docs/hdl.md).
pub const FOLD_STEP_EDGES: u32 = 5;

/// The folded datapath: edges after the one that takes a sample to the one
/// that adds its triple and pair terms to the window sums (twenty passes of
/// the shared multiplier after the step; docs/hdl.md). The next sample may
/// be taken one edge later at the earliest.
pub const FOLD_SUM_EDGES: u32 = FOLD_STEP_EDGES + 24;

/// The shortest folded schedule, clocks a sample: 1 (the parallel datapath)
/// or at least this.
pub const FOLD_MIN_CLOCKS: u32 = FOLD_SUM_EDGES + 1;

/// Folded: the passes after a sample's step at which `accumulate_fold`
/// reads its sum memory (the clock after the step is pass 1); the solver's
/// loader reads the closed window's words in the other clocks.
pub const FOLD_SUM_READ_PASSES: [u32; 7] = [4, 5, 12, 16, 17, 20, 23];

/// The longest schedule, clocks a sample (the sample counter's range).
pub const FOLD_MAX_CLOCKS: u32 = 64;

/// The most folded schedule (the cheapest: one shared multiplier, an
/// iterative CORDIC) that still takes `sample_rate_hz` samples a second at a
/// clock of `clock_hz`: the largest valid `clocks_per_sample` with
/// `clock_hz / clocks_per_sample ≥ sample_rate_hz`, that is
/// ⌊clock / rate⌋ capped at [`FOLD_MAX_CLOCKS`]; 1 (the parallel datapath)
/// where that is below [`FOLD_MIN_CLOCKS`].
///
/// # Errors
/// A rate or clock that is not a positive finite number, or a rate above
/// the clock (no schedule takes more than one sample a clock); the message
/// says which.
pub fn clocks_per_sample_for(sample_rate_hz: f64, clock_hz: f64) -> Result<u32, String> {
    if !(sample_rate_hz.is_finite() && sample_rate_hz > 0.0) {
        return Err(format!("sample rate {sample_rate_hz} Hz is not a positive number"));
    }
    if !(clock_hz.is_finite() && clock_hz > 0.0) {
        return Err(format!("clock {clock_hz} Hz is not a positive number"));
    }
    let ii = (clock_hz / sample_rate_hz).floor();
    if ii < 1.0 {
        return Err(format!(
            "{sample_rate_hz} samples/s need a clock of at least {sample_rate_hz} Hz (one sample a clock), not {clock_hz}"
        ));
    }
    Ok(if ii >= FOLD_MIN_CLOCKS as f64 { (ii as u32).min(FOLD_MAX_CLOCKS) } else { 1 })
}

fn range(name: &str, v: u32, lo: u32, hi: u32) -> Result<(), ModelError> {
    if (lo..=hi).contains(&v) {
        Ok(())
    } else {
        Err(ModelError::field(name, &format!("is {v}, must be in {lo}..={hi}")))
    }
}

impl PipelineConfig {
    /// The derived widths (valid only for a validated config).
    pub fn formats(&self) -> Formats {
        let (a, of, cf, ed) = (self.adc_bits, self.offset_frac_bits, self.comp_frac_bits, self.est_drop_bits);
        let comp = a + 1 + cf;
        let point = comp - ed;
        let n = self.window_len as u64 * self.max_window_ticks as u64;
        let nb = bit_len(n as u128);
        let (tri_num, tri_den, pair_num, pair_den) = (3 * point + 1, 2 * point + 3, 4 * point - 2, 2 * point);
        let point_exp = ed as i32 - cf as i32;
        Formats {
            x: a,
            offset: a + of,
            xc: a + of + 1,
            gain: self.gain_frac_bits + 2,
            t: self.t_frac_bits + 2,
            r: 2 * a + self.r_frac_bits,
            comp,
            point,
            tri_num,
            tri_den,
            pair_num,
            pair_den,
            max_window_samples: n,
            acc_tri_num: tri_num + nb,
            acc_tri_den: tri_den + nb,
            acc_pair_num: pair_num + nb,
            acc_pair_den: pair_den + nb,
            q_centre: point + self.div_frac_bits,
            q_axis: 2 * point - 2 + self.axis_frac_bits,
            q_ratio: 2 * self.t_frac_bits + 1,
            q_gain: self.gain_frac_bits + 2,
            sqrt: self.t_frac_bits + 1,
            cordic_xy: comp + 3 + self.cordic_guard_bits,
            angle: self.angle_bits,
            status: 10,
            drift_o: a + of + 17,
            drift_a: 2 * a + self.r_frac_bits + 18,
            noise_r2: 2 * comp + 1,
            noise_sum: 2 * comp + 3 + nb,
            noise_count: nb,
            step: comp + 1,
            q_rho: SEED_RHO_FRAC + 4,
            point_exp,
            shift_offset: (self.div_frac_bits + self.t_frac_bits) as i32 - point_exp - of as i32,
            shift_a2: (self.axis_frac_bits + 2 * self.t_frac_bits) as i32 - 2 * point_exp - self.r_frac_bits as i32,
        }
    }

    /// Checks every field and every derived width against what the model
    /// (i128 arithmetic) and the solver (one tick) can hold.
    ///
    /// # Errors
    /// [`ModelError::Field`] naming the field and the bound it breaks.
    pub fn validate(&self) -> Result<(), ModelError> {
        range("adc_bits", self.adc_bits, 8, 24)?;
        range("full_scale_uv", self.full_scale_uv, 1, 10_000_000)?;
        range("offset_frac_bits", self.offset_frac_bits, 0, 16)?;
        range("comp_frac_bits", self.comp_frac_bits, 0, 8)?;
        range("gain_frac_bits", self.gain_frac_bits, 8, 30)?;
        range("t_frac_bits", self.t_frac_bits, 8, 30)?;
        range("r_frac_bits", self.r_frac_bits, 0, 8)?;
        range("est_drop_bits", self.est_drop_bits, 0, self.comp_frac_bits + 8)?;
        range("div_frac_bits", self.div_frac_bits, 4, 24)?;
        range("axis_frac_bits", self.axis_frac_bits, 0, 16)?;
        range("cordic_iterations", self.cordic_iterations, 4, 32)?;
        range("cordic_guard_bits", self.cordic_guard_bits, 0, 8)?;
        range("angle_bits", self.angle_bits, 8, 28)?;
        range("window_len", self.window_len, 64, 1 << 20)?;
        range("max_window_ticks", self.max_window_ticks, 1, 256)?;
        range("clocks_per_sample", self.clocks_per_sample, 1, FOLD_MAX_CLOCKS)?;
        if (2..FOLD_MIN_CLOCKS).contains(&self.clocks_per_sample) {
            return Err(ModelError::field(
                "clocks_per_sample",
                &format!(
                    "is {}: it must be 1 (the parallel datapath) or at least {FOLD_MIN_CLOCKS} (the folded one, whose \
                     shared multiplier takes {FOLD_SUM_EDGES} clocks a sample)",
                    self.clocks_per_sample
                ),
            ));
        }
        range("cordic_stages", self.cordic_stages, 1, self.cordic_iterations)?;
        if self.folded() && self.cordic_stages != 1 {
            return Err(ModelError::field(
                "cordic_stages",
                &format!(
                    "is {}: the folded schedule (clocks_per_sample {}) has an iterative CORDIC; register stages \
                     need clocks_per_sample = 1",
                    self.cordic_stages, self.clocks_per_sample
                ),
            ));
        }
        self.calibrator_config().validate()?;
        let half = 1u32 << (self.adc_bits - 1);
        range("min_amplitude_lsb", self.min_amplitude_lsb, 0, half)?;
        range("min_step_lsb", self.min_step_lsb, 0, half)?;
        range("initial_amplitude_lsb", self.initial_amplitude_lsb, 1, half)?;
        let f = self.formats();
        if f.point < 6 {
            return Err(ModelError::field(
                "est_drop_bits",
                &format!("leaves {}-bit estimator points; at least 6 bits are needed", f.point),
            ));
        }
        if self.offset_frac_bits + self.gain_frac_bits < self.comp_frac_bits {
            return Err(ModelError::field("comp_frac_bits", "must not exceed offset_frac_bits + gain_frac_bits"));
        }
        // i128 holds every accumulator, every solver numerator and product.
        let widest = [
            ("est_drop_bits", f.acc_pair_num, "the pair accumulator"),
            ("est_drop_bits", f.acc_tri_num + self.div_frac_bits + 1, "the centre divider's numerator"),
            ("axis_frac_bits", f.acc_pair_num + self.axis_frac_bits + 1, "the semi-axis divider's numerator"),
            ("t_frac_bits", f.r + 2 * self.t_frac_bits + 1, "the A²/R divider's numerator"),
            ("axis_frac_bits", f.q_axis + 2 * f.t, "the s·t² product"),
            ("adc_bits", 4 * self.adc_bits + 7 + SEED_RHO_FRAC, "the seed's ratio numerator"),
            (
                "offset_frac_bits",
                3 * self.adc_bits + SEED_RHO_FRAC + 8 + self.offset_frac_bits,
                "the seed's centre numerator",
            ),
            (
                "offset_frac_bits",
                2 * self.adc_bits + 2 * self.offset_frac_bits + SEED_RHO_FRAC + 10,
                "the seed's squared semi-axis",
            ),
            ("adc_bits", f.drift_o.max(f.drift_a) + 1, "the drift loop"),
        ];
        for (field, bits, what) in widest {
            if bits > 126 {
                return Err(ModelError::field(field, &format!("{what} would need {bits} bits; the limit is 126")));
            }
        }
        if f.shift_offset < 0 {
            return Err(ModelError::field(
                "offset_frac_bits",
                "must not exceed div_frac_bits + t_frac_bits + comp_frac_bits − est_drop_bits",
            ));
        }
        if f.shift_a2 < 0 {
            return Err(ModelError::field(
                "r_frac_bits",
                "must not exceed axis_frac_bits + 2·t_frac_bits + 2·(comp_frac_bits − est_drop_bits)",
            ));
        }
        if self.angle_bits + self.cordic_guard_bits > 40 || f.cordic_xy > 62 {
            return Err(ModelError::field("cordic_guard_bits", "CORDIC registers would exceed 62 bits"));
        }
        // The solver's cycle count must fit in one tick (sequential divider
        // and square root, one bit per clock; a tick is at least
        // window_len · clocks_per_sample clocks).
        let cycles = self.solver_cycles();
        let tick = self.window_len as u64 * self.clocks_per_sample as u64;
        if cycles >= tick {
            return Err(ModelError::field(
                "window_len",
                &format!(
                    "is {}, so a tick is {tick} clocks at {} clock(s) a sample; it must exceed the {cycles} clocks \
                     the solver takes (it must be done before the next tick)",
                    self.window_len, self.clocks_per_sample
                ),
            ));
        }
        Ok(())
    }

    /// True when the RTL is the folded datapath (`clocks_per_sample` ≥ 2,
    /// which validation raises to at least [`FOLD_MIN_CLOCKS`]).
    pub fn folded(&self) -> bool {
        self.clocks_per_sample > 1
    }

    /// CORDIC iterations the RTL does per clock: ⌈n / cordic_stages⌉ (all
    /// of them, combinational, with one stage) when `clocks_per_sample` is 1,
    /// else `⌈n / (clocks_per_sample − 1 − FOLD_STEP_EDGES)⌉`, so that the
    /// folded CORDIC, loaded at the step edge, is done an edge before the
    /// next sample can be taken.
    pub fn cordic_per_clock(&self) -> u32 {
        match self.clocks_per_sample {
            0 | 1 => self.cordic_iterations.div_ceil(self.cordic_stages.max(1)),
            ii => self.cordic_iterations.div_ceil(ii.saturating_sub(1 + FOLD_STEP_EDGES).max(1)),
        }
    }

    /// Rising edges from the one that takes a sample to the one that loads
    /// its output register, both counted: `cordic_stages` (1 unpipelined)
    /// when `clocks_per_sample` is 1, else the taking edge, [`FOLD_STEP_EDGES`] to the step edge (which
    /// loads the CORDIC) and `⌈n / cordic_per_clock⌉` edges of iterations,
    /// the last of which loads the output register (less than
    /// `clocks_per_sample`).
    pub fn latency_clocks(&self) -> u32 {
        match self.clocks_per_sample {
            0 | 1 => self.cordic_stages.max(1),
            _ => 1 + FOLD_STEP_EDGES + self.cordic_iterations.div_ceil(self.cordic_per_clock()),
        }
    }

    /// Clocks the RTL solver (`hdl/rtl/solver.v`) takes from its start to
    /// its done pulse, the longer of its two paths, as measured on the
    /// Verilated RTL (docs/fixed-point.md): a rounded division with a q-bit
    /// quotient takes q + 5 clocks with its hand-over and the registered rounding, a root of r bits
    /// r + 2; the estimator path has 2 centre, 2 semi-axis divisions, the 2
    /// ramp divisions (`drift_o` bits; none without a drift loop) and 57
    /// clocks of products, levels, the tracking update (10: two detector
    /// clocks, six terms through three register stages) and bookkeeping; the
    /// seed path the ratio, 2 offset and 1 squared-amplitude division and 131
    /// clocks (47 steps on the solver's register file, each a read clock and
    /// an execute clock, and the bookkeeping); both then
    /// 2 A²/R and 2 gain divisions and 2 roots. `cosim/configs/tight.toml`
    /// runs the RTL with a tick one clock longer than this count (one clock
    /// more in the RTL fails it). Folded: [`PipelineConfig::ucode_solver_cycles`].
    pub fn solver_cycles(&self) -> u64 {
        if self.folded() {
            return self.ucode_solver_cycles();
        }
        let f = self.formats();
        let div = |q: u32| q as u64 + 5;
        let tail = 2 * div(f.q_ratio) + 2 * div(f.q_gain) + 2 * (f.sqrt as u64 + 2);
        let ramps = if self.drift_shift > 0 { 2 * div(f.drift_o) } else { 0 };
        let sums = 2 * div(f.q_centre) + 2 * div(f.q_axis) + 57 + ramps;
        let seed = div(f.q_rho) + 2 * div(f.offset) + div(f.r) + 131;
        sums.max(seed) + tail
    }

    /// The folded schedule's solver (`hdl/rtl/solver_ucode.v`, the machine
    /// of [`super::ucode`] running this configuration's program):
    /// [`FOLD_STEP_EDGES`] to the step of the sample whose clear closes the
    /// window, [`PipelineConfig::fold_load_edges`] until the loader has
    /// written the sums' last limb into the machine's register file, one
    /// clock to start the machine and one to take its first word, the
    /// program's worst case (the longest path of its clocks,
    /// [`super::ucode::program::Program`]), and the done register.
    pub fn ucode_solver_cycles(&self) -> u64 {
        let p = super::ucode::program::solver_program(self);
        let limbs = p.preload_limbs();
        u64::from(FOLD_STEP_EDGES) + self.fold_load_edges(limbs) + 3 + p.worst_clocks
    }

    /// Folded: the edges from a clear's step to the one at which the loader
    /// (`solver_ucode.v`) has written the last of `limbs` limbs, at the
    /// worst: it reads one limb a clock from the clock after next, but not
    /// in a clock where `accumulate_fold` reads (the passes
    /// [`FOLD_SUM_READ_PASSES`] of the clear's sample and of each sample
    /// after it, taken every `clocks_per_sample` clocks at the fastest, each
    /// using the estimator: the most reads); each limb is written at the
    /// edge after the clock of its read.
    pub fn fold_load_edges(&self, limbs: u32) -> u64 {
        let ii = self.clocks_per_sample.max(1);
        let blocked = |c: u32| (0..=c / ii).any(|k| c > k * ii && FOLD_SUM_READ_PASSES.contains(&(c - k * ii)));
        let (mut c, mut left) = (1u32, limbs);
        while left > 0 {
            c += 1;
            if !blocked(c) {
                left -= 1;
            }
        }
        u64::from(c) + 1
    }

    /// The bound on the angle error the datapath adds to the f64 reference
    /// at the nominal amplitude `initial_amplitude_lsb` (r), degrees: the
    /// sum of the rows of `docs/fixed-point.md`'s error budget,
    /// vout·ca rounding `√2·2^−(CF+1)/r` rad, CORDIC output rounding ½ LSB,
    /// table rounding `n·2^−(g+1)` LSB, residual angle `atan(2^−(n−1))` rad
    /// and shift truncation `2n·2^−(CF+g)/r` rad (electrical; θ is half).
    pub fn angle_error_bound_deg(&self) -> f64 {
        let n = self.cordic_iterations as f64;
        let r = self.initial_amplitude_lsb as f64;
        let (cf, g) = (self.comp_frac_bits as f64, self.cordic_guard_bits as f64);
        let lsb_rad = std::f64::consts::TAU / (2f64).powi(self.angle_bits as i32);
        let rad = std::f64::consts::SQRT_2 * (2f64).powf(-(cf + 1.0)) / r
            + (2f64).powf(-(n - 1.0)).atan()
            + 2.0 * n * (2f64).powf(-(cf + g)) / r;
        let lsb = 0.5 + n * (2f64).powf(-(g + 1.0));
        (rad + lsb * lsb_rad).to_degrees() / 2.0
    }

    /// True when [`PipelineConfig::angle_error_bound_deg`] exceeds
    /// [`COARSE_BOUND_DEG`]: the status then carries COARSE and never
    /// CONVERGED.
    pub fn coarse(&self) -> bool {
        self.angle_error_bound_deg() > COARSE_BOUND_DEG
    }

    /// The thresholds of the gears.
    pub fn gear_params(&self) -> crate::control::gears::GearParams {
        crate::control::gears::GearParams {
            refine_tol_log2: self.refine_tol_log2,
            reacquire_tol_log2: self.reacquire_tol_log2,
            conv_tol_log2: self.conv_tol_log2,
            smoothing_shift: self.smoothing_shift,
        }
    }

    /// One ADC LSB in volts.
    pub fn lsb_v(&self) -> f64 {
        self.full_scale_uv as f64 * 1e-6 / (1u64 << (self.adc_bits - 1)) as f64
    }

    /// The ADC of this pipeline.
    pub fn adc(&self) -> crate::Adc {
        crate::Adc { bits: self.adc_bits, full_scale_v: self.full_scale_uv as f64 * 1e-6 }
    }

    /// The f64 calibrator with the same settings (window, smoothing,
    /// convergence, thresholds, ADC, initial factors, no phase term).
    pub fn calibrator_config(&self) -> crate::CalibratorConfig {
        let a = self.initial_amplitude_lsb as f64 * self.lsb_v();
        crate::CalibratorConfig {
            window_len: self.window_len,
            max_window_ticks: self.max_window_ticks,
            smoothing_shift: self.smoothing_shift,
            drift_shift: self.drift_shift,
            refine_tol_log2: self.refine_tol_log2,
            reacquire_tol_log2: self.reacquire_tol_log2,
            conv_tol_log2: self.conv_tol_log2,
            anchor_decimation_log2: self.anchor_decimation_log2,
            anchor_slots_log2: self.anchor_slots_log2,
            min_amplitude_v: self.min_amplitude_lsb as f64 * self.lsb_v(),
            min_step_v: self.min_step_lsb as f64 * self.lsb_v(),
            adc: Some(self.adc()),
            // The fixed-point pipeline has no phase term yet: its f64 twin
            // is the paper's method.
            phase_term: false,
            initial: crate::Factors {
                offset1_v: 0.0,
                offset2_v: 0.0,
                t: 1.0,
                t1: 1.0,
                mean_r_v2: a * a,
                sin_alpha: 0.0,
            },
        }
    }
}
