//! `amrcomp explore --sweep SWEEP.toml --out DIR`: accuracy and silicon cost
//! over a sweep of pipeline configurations (docs/exploration.md).

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use amrcomp_model::explore::{self, Accuracy, EvalTrace};
use amrcomp_model::fxp::PipelineConfig;
use anyhow::Context;
use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::cost::{self, Cost};
use crate::{toml_file, trace_io, InputError};

#[derive(Args)]
pub struct ExploreArgs {
    /// Sweep description TOML (see examples/sweep.toml).
    #[arg(long)]
    sweep: PathBuf,
    /// Output folder: results.csv, results.json, pareto.csv, pareto.svg, report.md.
    #[arg(long)]
    out: PathBuf,
    /// Skip synthesis: the cost columns stay empty and say so.
    #[arg(long)]
    no_synth: bool,
    /// Synthesis cache folder.
    #[arg(long, default_value = "target/explore-cache")]
    cache: PathBuf,
}

/// A field's values: a list, or an inclusive range with a step.
#[derive(Clone, Debug, Deserialize)]
#[serde(untagged)]
enum Values {
    List(Vec<u32>),
    Range {
        from: u32,
        to: u32,
        #[serde(default = "one")]
        step: u32,
    },
}

fn one() -> u32 {
    1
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
struct Evaluation {
    #[serde(default = "default_samples")]
    samples: usize,
    #[serde(default = "yes")]
    paper_cases: bool,
    #[serde(default = "yes")]
    stress: bool,
    #[serde(default)]
    trace: Vec<TraceRef>,
}

fn default_samples() -> usize {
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
struct Sweep {
    /// Fields to vary.
    vary: BTreeMap<String, Values>,
    /// Fields fixed for every point (over the defaults).
    #[serde(default)]
    base: BTreeMap<String, u32>,
    #[serde(default)]
    evaluation: Evaluation,
}

#[derive(Serialize)]
struct Row {
    point: usize,
    fields: BTreeMap<String, u32>,
    #[serde(flatten)]
    acc: Accuracy,
    cost: Option<Cost>,
    cost_note: Option<String>,
}

/// A config with `fields` set over the defaults, through serde so that an
/// unknown name is an error naming it.
fn with_fields(fields: &BTreeMap<String, u32>) -> Result<PipelineConfig, String> {
    let mut t = toml::Table::try_from(PipelineConfig::default()).map_err(|e| e.to_string())?;
    for (k, v) in fields {
        if !t.contains_key(k) {
            return Err(format!("unknown field `{k}`"));
        }
        t.insert(k.clone(), toml::Value::Integer(*v as i64));
    }
    t.try_into().map_err(|e: toml::de::Error| e.to_string())
}

fn values(name: &str, v: &Values) -> Result<Vec<u32>, String> {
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
    let sweep: Sweep = toml_file::load(&a.sweep)?;
    let shown = a.sweep.display().to_string();
    let bad = |m: String| InputError(format!("{shown}: {m}"));
    with_fields(&sweep.base).map_err(|e| bad(format!("base: {e}")))?;
    let mut axes: Vec<(String, Vec<u32>)> = Vec::new();
    for (k, v) in &sweep.vary {
        with_fields(&BTreeMap::from([(k.clone(), 0)])).map_err(|e| bad(format!("vary: {e}")))?;
        axes.push((k.clone(), values(k, v).map_err(bad)?));
    }
    if axes.is_empty() {
        return Err(bad("vary: names no field".into()).into());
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
    let mut set: Vec<EvalTrace> = explore::default_set(sweep.evaluation.samples);
    if !sweep.evaluation.paper_cases {
        set.retain(|t| !t.name.starts_with("paper-case"));
    }
    if !sweep.evaluation.stress {
        set.retain(|t| t.name.starts_with("paper-case"));
    }
    let dir = a.sweep.parent().unwrap_or(Path::new("."));
    for t in &sweep.evaluation.trace {
        let spec: amrcomp_model::SensorSpec = toml_file::load(&dir.join(&t.sensor))?;
        set.push(EvalTrace { name: t.name.clone(), spec });
    }
    let prepared = explore::prepare(&set).map_err(|e| bad(format!("evaluation: {e}")))?;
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
    let bar = ProgressBar::new(valid.len() as u64);
    bar.set_style(
        ProgressStyle::with_template("{elapsed} [{bar:40}] {pos}/{len} points").unwrap_or(ProgressStyle::default_bar()),
    );
    let accs: Vec<Result<Accuracy, String>> = valid
        .par_iter()
        .map(|(_, _, c)| {
            let r = explore::accuracy(c, &prepared).map_err(|e| e.to_string());
            bar.inc(1);
            r
        })
        .collect();
    bar.finish_and_clear();
    let synth_note = if a.no_synth { Some("skipped (--no-synth)".to_string()) } else { cost::unavailable() };
    let mut rows = Vec::new();
    for ((i, p, c), acc) in valid.iter().zip(accs) {
        let acc = acc.map_err(|e| anyhow::anyhow!("point {i}: {e}"))?;
        let (cost, cost_note) = match &synth_note {
            Some(n) => (None, Some(n.clone())),
            None => match cost::cost(c, &a.cache) {
                Ok(k) => (Some(k), None),
                Err(e) => (None, Some(format!("{e:#}"))),
            },
        };
        rows.push(Row { point: *i, fields: p.clone(), acc, cost, cost_note });
    }
    std::fs::create_dir_all(&a.out).with_context(|| format!("{}: cannot create folder", a.out.display()))?;
    write_outputs(&a.out, &axes, &rows, &rejected, set.len())?;
    eprintln!("{} points evaluated, {} rejected; results in {}/", rows.len(), rejected.len(), a.out.display());
    Ok(())
}

/// Points not dominated in (max error, LUT4): indices into `rows`.
fn pareto(rows: &[Row]) -> Vec<usize> {
    let key = |r: &Row| r.cost.map(|c| (r.acc.max_deg, c.lut4));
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
) -> anyhow::Result<()> {
    let names: Vec<&str> = axes.iter().map(|(k, _)| k.as_str()).collect();
    let line = |r: &Row| {
        let mut s = String::new();
        let _ = write!(s, "{}", r.point);
        for n in &names {
            let _ = write!(s, ",{}", r.fields.get(*n).copied().unwrap_or(0));
        }
        let _ = write!(
            s,
            ",{:.6},{:.6},{:.4},{:.3e},{},{}",
            r.acc.max_deg,
            r.acc.rms_deg,
            r.acc.offset_err_lsb,
            r.acc.gain_err,
            r.acc.convergence_samples,
            r.acc.unconverged
        );
        match r.cost {
            Some(c) => {
                let _ = write!(s, ",{},{},{},{},{},", c.cells, c.lut4, c.carry, c.ff, c.dsp);
            }
            None => {
                let _ = write!(s, ",,,,,,{}", r.cost_note.clone().unwrap_or_default().replace(',', ";"));
            }
        }
        s
    };
    let header = format!(
        "point,{},max_deg,rms_deg,offset_err_lsb,gain_err,convergence_samples,unconverged,cells,lut4,carry,ff,dsp,cost_note",
        names.join(",")
    );
    let csv = std::iter::once(header.clone()).chain(rows.iter().map(line)).collect::<Vec<_>>().join("\n") + "\n";
    trace_io::write_atomically(&out.join("results.csv"), |w| w.write_all(csv.as_bytes()))?;
    let json = serde_json::to_string_pretty(
        &serde_json::json!({ "points": rows, "rejected": rejected.iter().map(|(p, e)| serde_json::json!({"fields": p, "reason": e})).collect::<Vec<_>>() }),
    )?;
    trace_io::write_atomically(&out.join("results.json"), |w| w.write_all(json.as_bytes()))?;
    let front = pareto(rows);
    let pcsv =
        std::iter::once(header).chain(front.iter().map(|&i| line(&rows[i]))).collect::<Vec<_>>().join("\n") + "\n";
    trace_io::write_atomically(&out.join("pareto.csv"), |w| w.write_all(pcsv.as_bytes()))?;
    crate::plots::pareto_svg(
        &out.join("pareto.svg"),
        &rows.iter().filter_map(|r| r.cost.map(|c| (c.lut4 as f64, r.acc.max_deg))).collect::<Vec<_>>(),
        &front.iter().filter_map(|&i| rows[i].cost.map(|c| (c.lut4 as f64, rows[i].acc.max_deg))).collect::<Vec<_>>(),
        0.0017,
    )?;
    let mut md = String::new();
    let _ = writeln!(
        md,
        "# Word-length exploration\n\n{} points evaluated over {traces} traces, {} rejected.\n",
        rows.len(),
        rejected.len()
    );
    let best = rows.iter().min_by(|a, b| a.acc.max_deg.total_cmp(&b.acc.max_deg));
    if let Some(b) = best {
        let _ = writeln!(md, "Lowest max error: point {} ({:?}), {:.5}°.\n", b.point, b.fields, b.acc.max_deg);
    }
    let _ =
        writeln!(md, "Pareto front (max error against LUT4): {} points, in pareto.csv and pareto.svg.\n", front.len());
    if let Some(n) = rows.iter().find_map(|r| r.cost_note.clone()) {
        let _ = writeln!(md, "Cost columns empty: {n}.\n");
    }
    if !rejected.is_empty() {
        let _ = writeln!(md, "## Rejected points\n");
        for (p, e) in rejected {
            let _ = writeln!(md, "- {p:?}: {e}");
        }
    }
    trace_io::write_atomically(&out.join("report.md"), |w| w.write_all(md.as_bytes()))?;
    Ok(())
}
