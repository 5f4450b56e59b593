//! `amrcomp explore --target-error DEG --out DIR [--sweep SWEEP.toml]`: runs
//! the search of [`amrcomp_explore::search`], verifies its result, prints the
//! configuration as TOML on standard output (and nothing else there) and
//! leaves the trail in DIR (config.toml, trail.csv, search.md, vectors/;
//! the Verilated testbench is cached beside the synthesis results).

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

use amrcomp_explore as explore;
use anyhow::Context;

use crate::cmd::explore::{eval_set, load_sweep, values, Evaluation, ExploreArgs};
use crate::{out_path, InputError};
use amrcomp_explore::search::{trail_csv, Found, Search};
use amrcomp_explore::{cost, estimate, tb_run};
use amrcomp_explore::{default_knobs, Knob};
use amrcomp_model::fxp::config::clocks_per_sample_for;
use amrcomp_model::fxp::PipelineConfig;

/// Samples per trace of the verification's full evaluation (each trace at
/// most its own length).
const VERIFY_SAMPLES: usize = 1_000_000;
/// Added to every noise seed of the full evaluation.
const VERIFY_RESEED: u64 = 0x5eed;
/// The stress trace the co-simulation replays, whatever the evaluation set:
/// speed changes, reversals, stand-stills, drift and 25 % imbalance.
const COSIM_TRACE: &str = "varying-reversing-25pct";

/// The search space: the default one, or the sweep's `[vary]` fields, each
/// over its listed values' span, in the default's direction.
fn knobs(
    vary: &BTreeMap<String, crate::cmd::explore::Values>,
    sweep: &Path,
    max_points: u64,
) -> Result<Vec<Knob>, InputError> {
    let all = default_knobs();
    if vary.is_empty() {
        return Ok(all);
    }
    let mut out = Vec::new();
    for (name, v) in vary {
        let bad = |m: String| InputError(format!("{}: vary.{name}: {m}", sweep.display()));
        let Some(k) = all.iter().find(|k| &k.field == name) else {
            let names: Vec<&str> = all.iter().map(|k| k.field.as_str()).collect();
            return Err(bad(format!("not a word length the search narrows (one of {})", names.join(", "))));
        };
        let vs = values(name, v, max_points).map_err(|e| InputError(format!("{}: {e}", sweep.display())))?;
        let (lo, hi) = (vs.iter().copied().min().unwrap_or(0), vs.iter().copied().max().unwrap_or(0));
        out.push(if k.narrow < k.wide {
            Knob { field: name.clone(), wide: hi, narrow: lo }
        } else {
            Knob { field: name.clone(), wide: lo, narrow: hi }
        });
    }
    Ok(out)
}

/// Runs the search command.
///
/// # Errors
/// Bad input ([`InputError`]), no configuration meeting the target, or a
/// failed verification.
pub fn target_search(a: &ExploreArgs, target: f64) -> anyhow::Result<()> {
    if !(target.is_finite() && target > 0.0) {
        return Err(InputError(format!("--target-error: {target} is not a positive angle in degrees")).into());
    }
    let (evaluation, base, vary, origin) = match a.sweep.as_deref() {
        Some(p) => {
            let s = load_sweep(p, a.max_points)?;
            (s.evaluation, s.base, s.vary, p.to_path_buf())
        }
        None => (Evaluation::default(), BTreeMap::new(), BTreeMap::new(), Path::new("sweep.toml").to_path_buf()),
    };
    let knobs = knobs(&vary, &origin, a.max_points)?;
    if let Some(k) = knobs.iter().find(|k| base.contains_key(&k.field)) {
        return Err(InputError(format!("{}: base.{}: also a searched field", origin.display(), k.field)).into());
    }
    let mut base = base;
    let rate = match (a.sample_rate, a.clock_mhz) {
        (Some(rate), Some(clock)) => {
            if base.contains_key(SCHEDULE) {
                return Err(InputError(format!(
                    "{}: base.{SCHEDULE}: the schedule is set by --sample-rate; give one or the other",
                    origin.display()
                ))
                .into());
            }
            let ii = clocks_per_sample_for(rate, clock * 1e6).map_err(|e| InputError(format!("--sample-rate: {e}")))?;
            base.insert(SCHEDULE.to_string(), ii);
            eprintln!("search: {rate} samples/s at {clock} MHz: {SCHEDULE} = {ii}");
            Some(Rate { rate, clock, ii })
        }
        _ => None,
    };
    // Missing Verilator stops the search before it runs, not after.
    if let (false, Some(why)) = (a.no_cosim, tb_run::unavailable()) {
        anyhow::bail!("the search verifies its result by co-simulation: {why} (or pass --no-cosim)");
    }
    let no_yosys = cost::unavailable();
    if let Some(why) = &no_yosys {
        eprintln!("search: {why}: fields in their default order, no area estimate, no synthesis");
    }
    let set = eval_set(&evaluation, &origin, evaluation.samples, 0)?;
    let vset = eval_set(&evaluation, &origin, VERIFY_SAMPLES.max(evaluation.samples), VERIFY_RESEED)?;
    let bad = |e: amrcomp_model::ModelError| InputError(format!("{}: evaluation: {e}", origin.display()));
    let prepared = explore::prepare(&set).map_err(bad)?;
    let vprepared = explore::prepare(&vset).map_err(bad)?;
    std::fs::create_dir_all(&a.out).with_context(|| format!("{}: cannot create folder", a.out.display()))?;
    eprintln!(
        "search: target {target}°, {} traces of up to {} samples, {} fields",
        set.len(),
        evaluation.samples,
        knobs.len()
    );
    let search = Search {
        target_deg: target,
        max_settle_cycles: a.max_settle_cycles,
        metric: a.metric,
        base,
        knobs,
        set: &prepared,
        verify_set: &vprepared,
        cache: &a.cache,
        estimates: no_yosys.is_none(),
        store: Some(explore::store::Store {
            dir: a.out.join("evals"),
            fingerprint: explore::store::fingerprint(
                "amrcomp explore search evaluation v1",
                &[serde_json::to_string(&set)?.as_bytes(), a.max_settle_cycles.unwrap_or(0).to_string().as_bytes()],
            )?,
        }),
        floors_of: a.shard.map(|s| (s.index, s.count)),
    };
    let found = match search.run() {
        Ok(f) => f,
        Err(e) => match (e.downcast_ref::<explore::search::ShardDone>(), a.shard) {
            (Some(done), Some(s)) => {
                eprintln!(
                    "search shard {}/{}: {done}, kept in {}/; the search without --shard uses them",
                    s.index,
                    s.count,
                    a.out.join("evals").display()
                );
                return Ok(());
            }
            _ => return Err(e),
        },
    };
    out_path::write_with(&a.out.join("trail.csv"), &[], |w| w.write_all(trail_csv(&found.trail).as_bytes()))?;
    let toml = format!(
        "# amrcomp explore --target-error {target} --metric {}: {:.5}° (full evaluation {:.5}°)\n{}",
        a.metric.column(),
        a.metric.of(&found.accuracy),
        a.metric.of(&found.verified),
        toml::to_string(&found.config)?
    );
    out_path::write_with(&a.out.join("config.toml"), &[], |w| w.write_all(toml.as_bytes()))?;

    // The silicon cost of the start and the result.
    let (est_start, est) = match &no_yosys {
        Some(_) => (None, None),
        None => (
            Some(estimate::estimate(&search_config(&found.start)?, &a.cache)?),
            Some(estimate::estimate(&found.config, &a.cache)?),
        ),
    };
    let synth = if a.no_synth {
        Err("skipped (--no-synth)".to_string())
    } else if let Some(why) = &no_yosys {
        Err(why.clone())
    } else {
        eprintln!("search: synthesising the result (minutes; cached in {}/)", a.cache.display());
        cost::cost(&found.config, &a.cache).map_err(|e| format!("{e:#}"))
    };

    // Co-simulation: golden vectors of one stress trace through the RTL.
    let cosim = if a.no_cosim {
        Err("skipped (--no-cosim)".to_string())
    } else {
        let spec = explore::default_set(VERIFY_SAMPLES)
            .into_iter()
            .find(|t| t.name == COSIM_TRACE)
            .context("the co-simulation trace is in the stress set")?;
        // Streamed from the sensor description: nothing held per sample.
        let stream = spec.spec.stream().map_err(anyhow::Error::msg)?;
        let adc = found.config.adc();
        let codes = stream.map(|s| Ok((adc.code(s.vout1), adc.code(s.vout2))));
        let vectors = a.out.join("vectors");
        let (samples, updates) = crate::cmd::golden::write_vectors(codes, &found.config, &vectors, &[])?;
        eprintln!("search: co-simulating {samples} samples of {COSIM_TRACE} under Verilator");
        let n = tb_run::check(&found.config, &vectors, samples, updates + 1, &a.cache)
            .with_context(|| format!("co-simulation of the result ({}/config.toml)", a.out.display()))?;
        Ok((n, COSIM_TRACE.to_string()))
    };
    let mut md = report(target, a.metric, &found, est_start, est, &synth, &cosim);
    let clock = match (&rate, a.fmax, &synth) {
        (Some(r), true, Ok(_)) => Some(clock_check(&found.config, &a.cache, r.clock)?),
        _ => None,
    };
    if let Some(r) = &rate {
        let _ = writeln!(
            md,
            "\nSchedule: {} samples/s at {} MHz: {SCHEDULE} = {} ({:.4} M samples/s at that clock).",
            r.rate,
            r.clock,
            r.ii,
            r.clock / r.ii as f64
        );
        let _ = match &clock {
            Some(Ok(m)) | Some(Err(m)) => writeln!(md, "Clock: {m}."),
            None => writeln!(md, "Clock: not checked (pass --fmax to place and route the result)."),
        };
    }
    out_path::write_with(&a.out.join("search.md"), &[], |w| w.write_all(md.as_bytes()))?;
    eprintln!("search: done; trail and report in {}/", a.out.display());
    if let Some(Err(m)) = clock {
        anyhow::bail!("the result does not reach --clock-mhz: {m} (search.md, config.toml in {})", a.out.display());
    }
    crate::stdout::put(&toml)?;
    Ok(())
}

/// The field `--sample-rate` sets.
const SCHEDULE: &str = "clocks_per_sample";

/// A required sample rate, the clock it is asked at and the schedule chosen.
struct Rate {
    rate: f64,
    clock: f64,
    ii: u32,
}

/// The result's clock against `clock` MHz: nextpnr's routed Fmax where the
/// design fits the part, else the Yosys `sta` bound (cell delays only, an
/// upper bound), which can only rule a clock out. `Err` when the clock is
/// out of reach; the message says by what.
fn clock_check(cfg: &PipelineConfig, cache: &Path, clock: f64) -> anyhow::Result<Result<String, String>> {
    if let Some(why) = cost::fmax_unavailable() {
        return Ok(Ok(format!("not checked: {why}")));
    }
    Ok(match cost::fmax(cfg, cache)? {
        Ok(f) if f >= clock => Ok(format!("routed Fmax {f:.2} MHz (nextpnr-ice40, seed 1) reaches {clock} MHz")),
        Ok(f) => Err(format!("routed Fmax {f:.2} MHz (nextpnr-ice40, seed 1) is below {clock} MHz")),
        Err(why) => {
            let sta = cost::sta_bound(cfg, cache)?;
            if sta < clock {
                Err(format!("not routed ({why}); the Yosys sta bound, {sta:.2} MHz, is already below {clock} MHz"))
            } else {
                Ok(format!(
                    "not confirmed: not routed ({why}); the Yosys sta bound, {sta:.2} MHz (cell delays only), does not \
                     rule {clock} MHz out"
                ))
            }
        }
    })
}

fn search_config(point: &BTreeMap<String, u32>) -> anyhow::Result<amrcomp_model::fxp::PipelineConfig> {
    amrcomp_explore::point_config(point).map_err(anyhow::Error::msg)
}

fn report(
    target: f64,
    metric: amrcomp_explore::search::Metric,
    f: &Found,
    est_start: Option<estimate::Estimate>,
    est: Option<estimate::Estimate>,
    synth: &Result<cost::Cost, String>,
    cosim: &Result<(usize, String), String>,
) -> String {
    let mut md = String::new();
    let _ = writeln!(md, "# Target-error search: {} ≤ {target}°\n", metric.column());
    let _ = writeln!(md, "{} evaluations (trail.csv). Result in config.toml.\n", f.trail.len());
    let _ = writeln!(md, "| | start | result |\n|---|---|---|");
    for (k, v) in &f.fields {
        if let Some(s) = f.start.get(k) {
            if s != v || !f.order.iter().any(|(n, _)| n == k) {
                let _ = writeln!(md, "| {k} | {s} | {v} |");
            }
        }
    }
    let _ = writeln!(md, "| max error (search set) | {:.5}° | {:.5}° |", f.start_accuracy.max_deg, f.accuracy.max_deg);
    let _ = writeln!(md, "| rms error (search set) | {:.5}° | {:.5}° |", f.start_accuracy.rms_deg, f.accuracy.rms_deg);
    let _ = writeln!(
        md,
        "| excess max error (search set) | {:.5}° | {:.5}° |",
        f.start_accuracy.excess_max_deg, f.accuracy.excess_max_deg
    );
    let _ = writeln!(md, "| max error (full evaluation) | | {:.5}° |", f.verified.max_deg);
    let _ = writeln!(md, "| excess max error (full evaluation) | | {:.5}° |", f.verified.excess_max_deg);
    if let (Some(s), Some(e)) = (est_start, est) {
        let _ = writeln!(md, "| estimated LUT4 equivalents | {} | {} |", s.lut4, e.lut4);
        let _ = writeln!(md, "| estimated flip-flops | {} | {} |", s.ff, e.ff);
    }
    match synth {
        Ok(c) => {
            let _ = writeln!(
                md,
                "\nsynth_ice40 -dsp of the result: {} LUT4, {} carry, {} flip-flops, {} DSP, {} block RAM; generic synth \
                 {} cells; ASIC {} NAND2 equivalents.",
                c.lut4, c.carry, c.ff, c.dsp, c.bram, c.cells, c.asic_ge
            );
        }
        Err(e) => {
            let _ = writeln!(md, "\nSynthesis of the result: {e}.");
        }
    }
    match cosim {
        Ok((n, name)) => {
            let _ = writeln!(md, "\nCo-simulation: RTL matched the model on all {n} samples of `{name}` (Verilator).");
        }
        Err(e) => {
            let _ = writeln!(md, "\nCo-simulation: {e}.");
        }
    }
    if est.is_some() {
        let _ = writeln!(md, "\nField order (estimated saving over its whole range):\n");
        for (k, s) in &f.order {
            let _ = writeln!(md, "- {k}: {s} LUT4 equivalents");
        }
    } else {
        let _ = writeln!(
            md,
            "\nField order (no area estimate): {}.",
            f.order.iter().map(|(k, _)| k.as_str()).collect::<Vec<_>>().join(", ")
        );
    }
    md
}
