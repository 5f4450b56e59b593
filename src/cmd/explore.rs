//! `amrcomp explore --sweep SWEEP.toml --out DIR`: accuracy and silicon cost
//! over a sweep of pipeline configurations (docs/exploration.md).

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use crate::progress::Steps;
use amrcomp_explore::{self as explore, point_config as with_fields, Accuracy, EvalTrace};
use amrcomp_model::fxp::PipelineConfig;
use anyhow::Context;
use clap::Args;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::shard;
use crate::{out_path, toml_file, InputError};
use amrcomp_explore::cost::{self, Cost};
use amrcomp_explore::search::Metric;

#[derive(Args)]
pub struct ExploreArgs {
    /// Sweep description TOML (see examples/sweep.toml). With --target-error,
    /// optional: its [evaluation] is the set, [base] the fixed fields and
    /// [vary] the fields to narrow and their ranges.
    #[arg(long, required_unless_present = "target_error")]
    pub(crate) sweep: Option<PathBuf>,
    /// Output folder: results.csv, results.json, pareto.csv, pareto.svg,
    /// report.md; with --target-error config.toml, trail.csv, search.md.
    #[arg(long)]
    pub(crate) out: PathBuf,
    /// Search for the cheapest configuration whose worst-case error over the
    /// evaluation set stays under DEG degrees; prints it as TOML on stdout.
    #[arg(long, value_name = "DEG")]
    pub(crate) target_error: Option<f64>,
    /// Skip synthesis: the cost columns stay empty and say so.
    #[arg(long)]
    pub(crate) no_synth: bool,
    /// Also place and route each point with nextpnr-ice40 and report its
    /// Fmax, and bound it from above by Yosys `sta` (cell delays only).
    #[arg(long, conflicts_with = "no_synth")]
    pub(crate) fmax: bool,
    /// With --target-error: also require every trace to have settled (every
    /// cycle within 1.25× the oracle + 0.0005°) by electrical cycle N.
    #[arg(long, value_name = "N", requires = "target_error")]
    pub(crate) max_settle_cycles: Option<usize>,
    /// With --target-error: the sample rate the result must take, samples
    /// a second, at the clock of --clock-mhz. Fixes `clocks_per_sample` to
    /// the most folded schedule that reaches it (⌊clock / rate⌋ up to 64;
    /// below 30, one sample a clock); with --fmax the result's clock is
    /// checked against --clock-mhz.
    #[arg(long, value_name = "HZ", requires_all = ["target_error", "clock_mhz"])]
    pub(crate) sample_rate: Option<f64>,
    /// With --sample-rate: the clock the design runs at, MHz.
    #[arg(long, value_name = "MHZ", requires = "sample_rate")]
    pub(crate) clock_mhz: Option<f64>,
    /// With --target-error: skip the co-simulation check of the result.
    #[arg(long, requires = "target_error")]
    pub(crate) no_cosim: bool,
    /// The error the target and the Pareto front are taken on: `max` against
    /// the true angle, or `excess` against the oracle (what the pipeline
    /// adds; noise and harmonics drop out).
    #[arg(long, value_enum, default_value = "max")]
    pub(crate) metric: Metric,
    /// Synthesis cache folder.
    #[arg(long, default_value = "target/explore-cache")]
    pub(crate) cache: PathBuf,
    /// Refuse a sweep of more points than this (counted before anything
    /// is made).
    #[arg(long, default_value_t = 10_000)]
    pub(crate) max_points: u64,
    /// Evaluate (and synthesise) only shard I of N of the sweep's points,
    /// leaving each point's result in OUT/points/ for `--merge`; a rerun
    /// evaluates only what is missing. With --target-error: only the floors
    /// of the search's fields I, I + N, … into OUT/evals/, which the search
    /// without --shard then reads. For job arrays (Slurm's
    /// `$SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT`, a Kubernetes Indexed
    /// Job's `$JOB_COMPLETION_INDEX`, a CI matrix).
    #[arg(long, value_name = "I/N", conflicts_with_all = ["merge", "emit_slurm"])]
    pub(crate) shard: Option<super::shard::Shard>,
    /// Write OUT's results from the per-point results the shards left in
    /// these folders (their --out; one shared folder will do): the same
    /// files, byte for byte, as one unsharded run. Fails naming the points
    /// no folder holds.
    #[arg(long, value_name = "DIR", num_args = 1.., conflicts_with_all = ["target_error", "emit_slurm"])]
    pub(crate) merge: Vec<PathBuf>,
    /// Write a Slurm job array of --shards tasks (one shard each) and a merge
    /// job that depends on it into DIR (shards.sbatch, merge.sbatch,
    /// submit.sh), sized from the synthesis times in the cache.
    #[arg(long, value_name = "DIR", conflicts_with = "target_error")]
    pub(crate) emit_slurm: Option<PathBuf>,
    /// With --emit-slurm: how many shards.
    #[arg(long, value_name = "N", default_value_t = 4, requires = "emit_slurm", value_parser = clap::value_parser!(u32).range(1..=10_000))]
    pub(crate) shards: u32,
}

/// Largest `evaluation.samples` (per trace; each trace is held in memory
/// for the sweep): the sensor model's own limit.
const MAX_EVAL_SAMPLES: usize = 200_000_000;

/// A field's values: a list, or an inclusive range with a step.
#[derive(Clone, Debug)]
pub(crate) enum Values {
    List(Vec<u32>),
    Range { from: u32, to: u32, step: u32 },
}

/// What a `[vary]` value must look like, for the messages.
const VALUES_SHAPE: &str =
    "a list of integers (`[10, 15, 20]`) or a range `{ from = 10, to = 20, step = 5 }` (step optional, 1 by default)";

impl<'de> Deserialize<'de> for Values {
    /// By hand rather than `untagged`, so that a wrong shape says what was
    /// expected and an unknown key of a range table is an error.
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Values, D::Error> {
        use serde::de::Error;
        let int = |v: &toml::Value, what: &str| -> Result<u32, D::Error> {
            match v {
                toml::Value::Integer(i) => {
                    u32::try_from(*i).map_err(|_| D::Error::custom(format!("{what}: {i} is not in 0..={}", u32::MAX)))
                }
                other => Err(D::Error::custom(format!("{what}: expected an integer, found `{other}`"))),
            }
        };
        match toml::Value::deserialize(d)? {
            toml::Value::Array(a) => a
                .iter()
                .enumerate()
                .map(|(i, v)| int(v, &format!("element {i}")))
                .collect::<Result<_, _>>()
                .map(Values::List),
            toml::Value::Table(t) => {
                if let Some(k) = t.keys().find(|k| !["from", "to", "step"].contains(&k.as_str())) {
                    return Err(D::Error::custom(format!("unknown key `{k}` in a range: expected {VALUES_SHAPE}")));
                }
                let need = |k: &str| {
                    t.get(k).ok_or_else(|| D::Error::custom(format!("a range needs `{k}`: expected {VALUES_SHAPE}")))
                };
                let step = match t.get("step") {
                    Some(v) => int(v, "step")?,
                    None => 1,
                };
                Ok(Values::Range { from: int(need("from")?, "from")?, to: int(need("to")?, "to")?, step })
            }
            other => Err(D::Error::custom(format!("found `{other}`: expected {VALUES_SHAPE}"))),
        }
    }
}

impl Values {
    /// How many values, without making them.
    pub(crate) fn count(&self) -> u64 {
        match *self {
            Values::List(ref l) => l.len() as u64,
            Values::Range { from, to, step } if step > 0 && to >= from => u64::from((to - from) / step) + 1,
            Values::Range { .. } => 0,
        }
    }
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct TraceRef {
    name: String,
    /// A sensor description as for `amrcomp simulate`, relative to the sweep file.
    sensor: PathBuf,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct Evaluation {
    #[serde(default = "default_samples")]
    pub samples: usize,
    #[serde(default = "yes")]
    paper_cases: bool,
    #[serde(default = "yes")]
    stress: bool,
    #[serde(default)]
    trace: Vec<TraceRef>,
}

pub(crate) fn default_samples() -> usize {
    400_000
}
fn yes() -> bool {
    true
}

impl Default for Evaluation {
    fn default() -> Self {
        Evaluation { samples: default_samples(), paper_cases: true, stress: true, trace: vec![] }
    }
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct Sweep {
    /// Fields to vary.
    #[serde(default)]
    pub vary: BTreeMap<String, Values>,
    /// Fields fixed for every point (over the defaults).
    #[serde(default)]
    pub base: BTreeMap<String, u32>,
    #[serde(default)]
    pub evaluation: Evaluation,
}

#[derive(Serialize)]
struct Row {
    point: usize,
    fields: BTreeMap<String, u32>,
    #[serde(flatten)]
    acc: Accuracy,
    /// The synthesis cache key (folder `--cache`/KEY holds the Yosys output).
    config_hash: String,
    cost: Option<Cost>,
    /// nextpnr-ice40's Fmax (with `--fmax`, where the design fits).
    fmax_mhz: Option<f64>,
    /// The Yosys `sta` bound on Fmax: cell delays only (with `--fmax`).
    sta_bound_mhz: Option<f64>,
    /// The schedule (initiation interval) of the point.
    clocks_per_sample: u32,
    /// Throughput at the routed Fmax, M samples/s: `fmax_mhz / clocks_per_sample`.
    msps: Option<f64>,
    /// Throughput at the `sta` bound, M samples/s (an upper bound).
    sta_bound_msps: Option<f64>,
    cost_note: Option<String>,
}

/// The values of `vary.NAME`, refused when there are more than `max`
/// (counted before any is made).
pub(crate) fn values(name: &str, v: &Values, max: u64) -> Result<Vec<u32>, String> {
    if v.count() > max {
        return Err(format!("vary.{name}: {} values, more than --max-points {max}", v.count()));
    }
    let out: Vec<u32> = match v {
        Values::List(l) => l.clone(),
        Values::Range { from, to, step } => {
            if *step == 0 {
                return Err(format!("vary.{name}: step must be > 0"));
            }
            (*from..=*to).step_by(*step as usize).collect()
        }
    };
    if out.is_empty() {
        return Err(format!("vary.{name}: empty range"));
    }
    Ok(out)
}

/// Runs the command.
///
/// # Errors
/// A bad sweep file ([`InputError`]) or a failed write.
pub fn explore(a: &ExploreArgs) -> anyhow::Result<()> {
    let started = std::time::Instant::now();
    let Some(path) = &a.sweep else {
        return Err(InputError("explore: --sweep or --target-error is required".into()).into());
    };
    let sweep = load_sweep(path, a.max_points)?;
    let shown = path.display().to_string();
    let bad = |m: String| InputError(format!("{shown}: {m}"));
    if sweep.vary.is_empty() {
        return Err(bad("vary: names no field".into()).into());
    }
    // The size first: nothing is made for a sweep above the limit.
    let sizes: Vec<String> = sweep.vary.iter().map(|(k, v)| format!("{} {k}", v.count())).collect();
    let total = sweep.vary.values().try_fold(1u64, |n, v| n.checked_mul(v.count()));
    match total {
        Some(n) if n <= a.max_points => {}
        _ => {
            let n = total.map_or("more than 2^64".to_string(), |n| n.to_string());
            return Err(bad(format!(
                "vary: {n} points ({}), more than --max-points {}: narrow [vary] or raise --max-points",
                sizes.join(" × "),
                a.max_points
            ))
            .into());
        }
    }
    let mut axes: Vec<(String, Vec<u32>)> = Vec::new();
    for (k, v) in &sweep.vary {
        axes.push((k.clone(), values(k, v, a.max_points).map_err(bad)?));
    }
    // Cartesian product of the axes.
    let mut points: Vec<BTreeMap<String, u32>> = vec![sweep.base.clone()];
    for (k, vs) in &axes {
        points = points
            .iter()
            .flat_map(|p| {
                vs.iter().map(move |v| {
                    let mut q = p.clone();
                    q.insert(k.clone(), *v);
                    q
                })
            })
            .collect();
    }
    let set = eval_set(&sweep.evaluation, path, sweep.evaluation.samples, 0)?;
    let mut rejected: Vec<(BTreeMap<String, u32>, String)> = Vec::new();
    let mut valid: Vec<(usize, BTreeMap<String, u32>, PipelineConfig)> = Vec::new();
    for (i, p) in points.into_iter().enumerate() {
        match with_fields(&p)
            .map_err(|e| e.to_string())
            .and_then(|c| c.validate().map(|_| c).map_err(|e| e.to_string()))
        {
            Ok(c) => valid.push((i, p, c)),
            Err(e) => rejected.push((p, e)),
        }
    }
    let keys: Vec<String> = valid.iter().map(|(_, _, c)| cost::key(c)).collect::<anyhow::Result<_>>()?;
    if let Some(dir) = &a.emit_slurm {
        return super::slurm::emit(a, path, dir, &valid, &keys, &set);
    }
    let fp = shard::fingerprint(&set, a.no_synth, a.fmax)?;
    let pkeys: Vec<String> =
        valid.iter().map(|(_, _, c)| amrcomp_explore::store::key(&fp, c)).collect::<anyhow::Result<_>>()?;
    let numbers: Vec<usize> = valid.iter().map(|v| v.0).collect();
    let results = if a.merge.is_empty() {
        let store = shard::store(&a.out);
        let mine: Vec<usize> = match a.shard {
            Some(s) => shard::select(&keys, s),
            None => (0..valid.len()).collect(),
        };
        let todo: Vec<usize> = mine.iter().copied().filter(|&i| shard::load(&store, &pkeys[i]).is_none()).collect();
        if todo.len() < mine.len() {
            eprintln!(
                "{} of {} points already evaluated in {}/ (kept)",
                mine.len() - todo.len(),
                mine.len(),
                store.display()
            );
        }
        // The points evaluated now, each kept in the store as it is.
        let mut now: Vec<shard::PointResult> = Vec::with_capacity(todo.len());
        if !todo.is_empty() {
            let prepared = explore::prepare(&set).map_err(|e| bad(format!("evaluation: {e}")))?;
            let sel: Vec<(usize, &PipelineConfig, &str)> =
                todo.iter().map(|&i| (valid[i].0, &valid[i].2, keys[i].as_str())).collect();
            for (j, r) in todo.iter().zip(evaluate(a, &prepared, &sel)?) {
                let i = *j;
                let r = shard::PointResult { fields: valid[i].1.clone(), config_hash: keys[i].clone(), ..r };
                shard::save(&store, &pkeys[i], &r)?;
                now.push(r);
            }
        }
        if let Some(s) = a.shard {
            shard::save_log(
                &a.out,
                &shard::ShardLog {
                    index: s.index,
                    count: s.count,
                    points: mine.iter().map(|&i| numbers[i]).collect(),
                    evaluated: todo.len(),
                    kept: mine.len() - todo.len(),
                    synth_runs: now.iter().filter(|r| r.synth_secs.is_some() && !r.synth_cached).count(),
                    synth_cached: now.iter().filter(|r| r.synth_cached).count(),
                    wall_secs: started.elapsed().as_secs_f64(),
                    cpu_secs: shard::cpu_secs(),
                },
            )?;
            eprintln!(
                "shard {}/{}: {} of {} points ({} evaluated now) in {}/; merge with --merge",
                s.index,
                s.count,
                mine.len(),
                valid.len(),
                todo.len(),
                store.display()
            );
            return Ok(());
        }
        shard::gather(std::slice::from_ref(&a.out), &pkeys, &numbers)?
    } else {
        let r = shard::gather(&a.merge, &pkeys, &numbers)?;
        let md = shard::accounting(&a.merge, &numbers, &r);
        eprint!("{md}");
        std::fs::create_dir_all(&a.out).with_context(|| format!("{}: cannot create folder", a.out.display()))?;
        out_path::write_with(&a.out.join("shards.md"), &[], |w| w.write_all(md.as_bytes()))?;
        r
    };
    let rows: Vec<Row> = valid
        .iter()
        .zip(results)
        .zip(&keys)
        .map(|(((i, p, c), r), key)| Row {
            point: *i,
            fields: p.clone(),
            acc: r.acc,
            config_hash: key.clone(),
            cost: r.cost,
            fmax_mhz: r.fmax_mhz,
            sta_bound_mhz: r.sta_bound_mhz,
            clocks_per_sample: c.clocks_per_sample,
            msps: r.fmax_mhz.map(|f| f / c.clocks_per_sample as f64),
            sta_bound_msps: r.sta_bound_mhz.map(|f| f / c.clocks_per_sample as f64),
            cost_note: r.note,
        })
        .collect();
    std::fs::create_dir_all(&a.out).with_context(|| format!("{}: cannot create folder", a.out.display()))?;
    write_outputs(&a.out, &axes, &rows, &rejected, set.len(), a.metric)?;
    eprintln!("{} points evaluated, {} rejected; results in {}/", rows.len(), rejected.len(), a.out.display());
    Ok(())
}

/// The accuracy and the cost columns of the points `sel` (point number,
/// configuration, synthesis key): accuracy over `prepared` in parallel,
/// then one synthesis (and with `--fmax` place and route) per distinct key.
/// The results' `fields` and `config_hash` are left for the caller.
///
/// # Errors
/// A point whose accuracy cannot be computed.
fn evaluate(
    a: &ExploreArgs,
    prepared: &explore::Prepared,
    sel: &[(usize, &PipelineConfig, &str)],
) -> anyhow::Result<Vec<shard::PointResult>> {
    let bar1 = Steps::new(sel.len(), "points");
    let accs: Vec<Result<(Accuracy, f64), String>> = sel
        .par_iter()
        .map(|(i, c, _)| {
            let t = std::time::Instant::now();
            let r = explore::accuracy(c, prepared).map_err(|e| e.to_string());
            let secs = t.elapsed().as_secs_f64();
            if a.shard.is_some() {
                eprintln!(
                    "point {i}: accuracy {secs:.2} s{}",
                    r.as_ref().err().map_or(String::new(), |e| format!(": {e}"))
                );
            }
            bar1.inc();
            r.map(|r| (r, secs))
        })
        .collect();
    bar1.finish();
    let synth_note = if a.no_synth { Some("skipped (--no-synth)".to_string()) } else { cost::unavailable() };
    let fmax_note = if a.fmax { cost::fmax_unavailable() } else { None };
    if synth_note.is_none() {
        eprintln!("synthesising up to {} points (cached in {}/)", sel.len(), a.cache.display());
    }
    // One synthesis per distinct configuration (two equal points would
    // otherwise race on the same cache folder).
    let mut unique: BTreeMap<&str, &PipelineConfig> = BTreeMap::new();
    for (_, c, k) in sel {
        unique.entry(k).or_insert(c);
    }
    let bar = Steps::new(if synth_note.is_none() { unique.len() } else { 0 }, "synthesised");
    let costs: BTreeMap<&str, PointCost> = unique
        .par_iter()
        .map(|(&k, &c)| {
            let mut r = PointCost::default();
            let mut notes: Vec<String> = Vec::new();
            match &synth_note {
                Some(n) => notes.push(n.clone()),
                None => match timed_cost(c, &a.cache, &mut r) {
                    Ok(counts) => {
                        r.cost = Some(counts);
                        if a.fmax {
                            match &fmax_note {
                                Some(n) => notes.push(format!("fmax: {n}")),
                                None => match cost::fmax(c, &a.cache) {
                                    Ok(Ok(f)) => r.fmax_mhz = Some(f),
                                    Ok(Err(why)) => notes.push(format!("fmax: {why}")),
                                    Err(e) => notes.push(format!("fmax: {e:#}")),
                                },
                            }
                            match cost::sta_bound(c, &a.cache) {
                                Ok(f) => r.sta_bound_mhz = Some(f),
                                Err(e) => notes.push(format!("sta: {e:#}")),
                            }
                        }
                    }
                    Err(e) => notes.push(format!("{e:#}")),
                },
            }
            r.note = (!notes.is_empty()).then(|| notes.join("; "));
            if let (Some(_), Some(secs)) = (a.shard, r.synth_secs) {
                let how = if r.synth_cached { "cached" } else { "synthesised" };
                eprintln!(
                    "config {k}: {how} in {secs:.1} s{}",
                    r.note.as_ref().map_or(String::new(), |n| format!(" ({n})"))
                );
            }
            bar.inc();
            (k, r)
        })
        .collect();
    bar.finish();
    sel.iter()
        .zip(accs)
        .map(|((i, _, key), acc)| {
            let (acc, eval_secs) = acc.map_err(|e| anyhow::anyhow!("point {i}: {e}"))?;
            let pc = costs.get(key).cloned().unwrap_or_default();
            Ok(shard::PointResult {
                fields: BTreeMap::new(),
                config_hash: String::new(),
                acc,
                cost: pc.cost,
                fmax_mhz: pc.fmax_mhz,
                sta_bound_mhz: pc.sta_bound_mhz,
                note: pc.note,
                eval_secs,
                synth_secs: pc.synth_secs,
                synth_cached: pc.synth_cached,
            })
        })
        .collect()
}

/// [`cost::cost`] of `c`, its seconds and whether the cache had it noted in `r`.
fn timed_cost(c: &PipelineConfig, cache: &Path, r: &mut PointCost) -> anyhow::Result<Cost> {
    let t = std::time::Instant::now();
    r.synth_cached = cost::is_cached(c, cache);
    let counts = cost::cost(c, cache);
    r.synth_secs = Some(t.elapsed().as_secs_f64());
    counts
}

/// A point's synthesis counts, clock figures (MHz) and what is missing.
#[derive(Clone, Default)]
struct PointCost {
    cost: Option<Cost>,
    fmax_mhz: Option<f64>,
    sta_bound_mhz: Option<f64>,
    note: Option<String>,
    /// Seconds `cost::cost` took (with the synthesis unless cached).
    synth_secs: Option<f64>,
    /// The counts were in the cache.
    synth_cached: bool,
}

/// Loads a sweep file and checks every field name in it.
///
/// # Errors
/// [`InputError`] naming the file and the field.
pub(crate) fn load_sweep(path: &Path, max_points: u64) -> anyhow::Result<Sweep> {
    let sweep: Sweep = toml_file::load(path)?;
    let bad = |m: String| InputError(format!("{}: {m}", path.display()));
    with_fields(&sweep.base).map_err(|e| bad(format!("base: {e}")))?;
    for (k, v) in &sweep.vary {
        with_fields(&BTreeMap::from([(k.clone(), 0)])).map_err(|e| bad(format!("vary: {e}")))?;
        values(k, v, max_points).map_err(bad)?;
    }
    let n = sweep.evaluation.samples;
    if !(1..=MAX_EVAL_SAMPLES).contains(&n) {
        return Err(bad(format!("evaluation.samples: {n} is not in 1..={MAX_EVAL_SAMPLES} (samples per trace)")).into());
    }
    Ok(sweep)
}

/// The evaluation set of `ev` (traces cut to `samples`), sensor files
/// relative to the sweep file `sweep`; `reseed` is added to every noise seed.
///
/// # Errors
/// A sensor file that does not load ([`InputError`]).
pub(crate) fn eval_set(ev: &Evaluation, sweep: &Path, samples: usize, reseed: u64) -> anyhow::Result<Vec<EvalTrace>> {
    let mut set: Vec<EvalTrace> = explore::default_set(samples);
    if !ev.paper_cases {
        set.retain(|t| !t.name.starts_with("paper-case"));
    }
    if !ev.stress {
        set.retain(|t| t.name.starts_with("paper-case"));
    }
    let dir = sweep.parent().unwrap_or(Path::new("."));
    for t in &ev.trace {
        let spec: amrcomp_model::SensorSpec = toml_file::load(&dir.join(&t.sensor))?;
        set.push(EvalTrace { name: t.name.clone(), spec });
    }
    if set.is_empty() {
        return Err(InputError(format!("{}: evaluation: the set is empty", sweep.display())).into());
    }
    for t in &mut set {
        t.spec.seed = t.spec.seed.wrapping_add(reseed);
    }
    Ok(set)
}

/// An area measure of a cost (LUT4, transistors).
type Area = fn(&amrcomp_explore::cost::Cost) -> u64;

/// Points not dominated in (error, area): indices into `rows`; `area` is
/// LUT4 for the iCE40 front, transistors for the ASIC one.
fn pareto(rows: &[Row], metric: Metric, area: Area) -> Vec<usize> {
    let key = |r: &Row| r.cost.map(|c| (metric.of(&r.acc), area(&c)));
    (0..rows.len())
        .filter(|&i| {
            let Some((e, l)) = key(&rows[i]) else { return false };
            !rows
                .iter()
                .enumerate()
                .any(|(j, r)| j != i && key(r).is_some_and(|(e2, l2)| e2 <= e && l2 <= l && (e2 < e || l2 < l)))
        })
        .collect()
}

fn write_outputs(
    out: &Path,
    axes: &[(String, Vec<u32>)],
    rows: &[Row],
    rejected: &[(BTreeMap<String, u32>, String)],
    traces: usize,
    metric: Metric,
) -> anyhow::Result<()> {
    let names: Vec<&str> = axes.iter().map(|(k, _)| k.as_str()).collect();
    // The schedule's own column, unless the sweep varies it (then it is an axis).
    let ii_col = !names.contains(&"clocks_per_sample");
    let line = |r: &Row| {
        let mut s = String::new();
        let _ = write!(s, "{}", r.point);
        for n in &names {
            let _ = write!(s, ",{}", r.fields.get(*n).copied().unwrap_or(0));
        }
        let _ = write!(
            s,
            ",{:.6},{:.6},{:.6},{:.6},{:.4},{:.3e},{},{}",
            r.acc.max_deg,
            r.acc.rms_deg,
            r.acc.excess_max_deg,
            r.acc.excess_rms_deg,
            r.acc.offset_err_lsb,
            r.acc.gain_err,
            r.acc.settle_cycles,
            r.acc.unsettled
        );
        let _ = write!(s, ",{}", r.config_hash);
        match r.cost {
            Some(c) => {
                let _ = write!(
                    s,
                    ",{},{},{},{},{},{},{},{},",
                    c.cells, c.lut4, c.carry, c.ff, c.dsp, c.bram, c.transistors, c.asic_ge
                );
                if let Some(f) = r.fmax_mhz {
                    let _ = write!(s, "{f:.2}");
                }
                let _ = write!(s, ",");
                if let Some(f) = r.sta_bound_mhz {
                    let _ = write!(s, "{f:.2}");
                }
                if ii_col {
                    let _ = write!(s, ",{}", r.clocks_per_sample);
                }
                let _ = write!(s, ",");
                if let Some(f) = r.msps {
                    let _ = write!(s, "{f:.3}");
                }
                let _ = write!(s, ",");
                if let Some(f) = r.sta_bound_msps {
                    let _ = write!(s, "{f:.3}");
                }
                let _ = write!(s, ",{}", r.cost_note.clone().unwrap_or_default().replace(',', ";"));
            }
            None => {
                let _ = write!(s, ",,,,,,,,,,,");
                if ii_col {
                    let _ = write!(s, "{},", r.clocks_per_sample);
                }
                let _ = write!(s, ",,{}", r.cost_note.clone().unwrap_or_default().replace(',', ";"));
            }
        }
        s
    };
    let header = format!(
        "point,{},max_deg,rms_deg,excess_max_deg,excess_rms_deg,offset_err_lsb,gain_err,settle_cycles,unsettled,config_hash,cells,lut4,carry,ff,dsp,bram,transistors,asic_ge,fmax_mhz,sta_bound_mhz,{}msps,sta_bound_msps,cost_note",
        names.join(","),
        if ii_col { "clocks_per_sample," } else { "" }
    );
    let csv = std::iter::once(header.clone()).chain(rows.iter().map(line)).collect::<Vec<_>>().join("\n") + "\n";
    out_path::write_with(&out.join("results.csv"), &[], |w| w.write_all(csv.as_bytes()))?;
    let json = serde_json::to_string_pretty(
        &serde_json::json!({ "points": rows, "rejected": rejected.iter().map(|(p, e)| serde_json::json!({"fields": p, "reason": e})).collect::<Vec<_>>() }),
    )?;
    out_path::write_with(&out.join("results.json"), &[], |w| w.write_all(json.as_bytes()))?;
    let front = pareto(rows, metric, |c| c.lut4);
    let fronts: [(&str, &str, Area, &[usize]); 2] = [
        ("pareto", "iCE40 LUT4 (synth_ice40 -dsp)", |c| c.lut4, &front),
        (
            "pareto_asic",
            "NAND2 equivalents (generic synth, stat -tech cmos)",
            |c| c.asic_ge,
            &pareto(rows, metric, |c| c.asic_ge),
        ),
    ];
    for (name, axis, area, front) in fronts {
        let pcsv =
            std::iter::once(header.clone()).chain(front.iter().map(|&i| line(&rows[i]))).collect::<Vec<_>>().join("\n")
                + "\n";
        out_path::write_with(&out.join(format!("{name}.csv")), &[], |w| w.write_all(pcsv.as_bytes()))?;
        let point = |r: &Row| r.cost.map(|c| (area(&c) as f64, metric.of(&r.acc)));
        crate::plots::pareto_svg(
            &out.join(format!("{name}.svg")),
            axis,
            &rows.iter().filter_map(point).collect::<Vec<_>>(),
            &front.iter().filter_map(|&i| point(&rows[i])).collect::<Vec<_>>(),
            0.0017,
            metric == Metric::Excess,
        )?;
    }
    let mut md = String::new();
    let _ = writeln!(
        md,
        "# Word-length exploration\n\n{} points evaluated over {traces} traces, {} rejected.\n",
        rows.len(),
        rejected.len()
    );
    let best = rows.iter().min_by(|a, b| metric.of(&a.acc).total_cmp(&metric.of(&b.acc)));
    if let Some(b) = best {
        let _ = writeln!(
            md,
            "Lowest {}: point {} ({:?}), {:.5}°.\n",
            metric.column(),
            b.point,
            b.fields,
            metric.of(&b.acc)
        );
    }
    let _ = writeln!(
        md,
        "Pareto front ({} against LUT4): {} points, in pareto.csv and pareto.svg.\n",
        metric.column(),
        front.len()
    );
    if let Some(n) = rows.iter().filter(|r| r.cost.is_none()).find_map(|r| r.cost_note.clone()) {
        let _ = writeln!(md, "Cost columns empty: {n}.\n");
    } else if let Some(n) = rows.iter().find_map(|r| r.cost_note.clone()) {
        let _ = writeln!(md, "Clock columns (fmax_mhz, sta_bound_mhz): {n}.\n");
    }
    if !rejected.is_empty() {
        let _ = writeln!(md, "## Rejected points\n");
        for (p, e) in rejected {
            let _ = writeln!(md, "- {p:?}: {e}");
        }
    }
    out_path::write_with(&out.join("report.md"), &[], |w| w.write_all(md.as_bytes()))?;
    Ok(())
}
