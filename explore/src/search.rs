//! `amrcomp explore --target-error DEG`: the cheapest configuration whose
//! worst-case angle error over the evaluation set stays under DEG, found as
//! MATLAB's `fxpopt` does, by narrowing one word length at a time from a wide
//! start (docs/exploration.md, "Target-error search").
//!
//! 1. Order: each word-length field's area saving (the Yosys estimate of
//!    [`crate::estimate`]) from the wide start to its narrow end; largest first.
//! 2. Floors: per field, alone, the narrowest value that still meets the
//!    target (binary search, the others wide). No joint solution goes lower.
//! 3. Rounds: in that order, each field one step narrower if the whole
//!    configuration still meets the target; a field that fails is frozen;
//!    until a round changes nothing. Small steps in turn spread the error
//!    budget over the fields instead of spending it on the first.
//! 4. Verification: a full evaluation (longer traces, fresh noise seeds),
//!    widening the latest narrowed fields again while it fails; then the
//!    synthesis counts and a co-simulation of the RTL against the model.

use std::collections::{BTreeMap, HashMap};
use std::fmt::Write as _;
use std::path::Path;
use std::sync::Mutex;

use crate::accuracy::{self as explore, Accuracy, Knob, Partial, Prepared};
use amrcomp_model::fxp::PipelineConfig;
use rayon::prelude::*;

use crate::point_config;

/// The error a target or a Pareto front is taken on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Metric {
    /// Max angle error after convergence against the true angle.
    Max,
    /// Max angle error after convergence against the oracle (the error the
    /// pipeline adds; sensor noise and harmonics drop out).
    Excess,
}

impl Metric {
    /// The metric's value in `a`, degrees.
    pub fn of(self, a: &Accuracy) -> f64 {
        match self {
            Metric::Max => a.max_deg,
            Metric::Excess => a.excess_max_deg,
        }
    }

    /// The column name.
    pub fn column(self) -> &'static str {
        match self {
            Metric::Max => "max_deg",
            Metric::Excess => "excess_max_deg",
        }
    }
}

/// What the search is given.
pub struct Search<'a> {
    pub target_deg: f64,
    /// Every trace must have settled by this electrical cycle.
    pub max_settle_cycles: Option<usize>,
    pub metric: Metric,
    /// Fields fixed over the defaults.
    pub base: BTreeMap<String, u32>,
    pub knobs: Vec<Knob>,
    /// The evaluation set the search scores on.
    pub set: &'a Prepared,
    /// The full evaluation set of the verification.
    pub verify_set: &'a Prepared,
    pub cache: &'a Path,
    /// Whether Yosys is there to estimate area; without it the fields go in
    /// their given order and widenings are chosen by error alone.
    pub estimates: bool,
    /// Where every evaluation is kept (keyed by the executable, the set and
    /// the configuration), so that a rerun and the shards' floors are not
    /// evaluated again; None keeps them in memory only.
    pub store: Option<crate::store::Store>,
    /// Shard (index, count): evaluate only the floors (step 2) of the fields
    /// at positions ≡ index mod count of the order, into the store, and end
    /// with [`ShardDone`].
    pub floors_of: Option<(u32, u32)>,
}

/// How a search shard ends: the floors of its fields are in the store.
#[derive(Debug)]
pub struct ShardDone {
    pub fields: Vec<String>,
    /// Evaluations made (not found in the store).
    pub evaluated: usize,
}

impl std::fmt::Display for ShardDone {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "the floors of {} evaluated ({} evaluations made)", self.fields.join(", "), self.evaluated)
    }
}

impl std::error::Error for ShardDone {}

/// One evaluation on the trail.
#[derive(Clone, Debug)]
pub struct Step {
    pub phase: &'static str,
    pub field: String,
    pub value: u32,
    pub max_deg: f64,
    pub rms_deg: f64,
    pub excess_max_deg: f64,
    pub settle_cycles: usize,
    pub unsettled: usize,
    pub ok: bool,
    pub note: String,
}

/// The search's result.
pub struct Found {
    pub fields: BTreeMap<String, u32>,
    pub config: PipelineConfig,
    pub accuracy: Accuracy,
    pub verified: Accuracy,
    pub start: BTreeMap<String, u32>,
    pub start_accuracy: Accuracy,
    pub order: Vec<(String, i64)>,
    pub trail: Vec<Step>,
}

/// Why a search ends without a result.
#[derive(Debug)]
pub struct NoSolution(pub String);

impl std::fmt::Display for NoSolution {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for NoSolution {}

/// Scores over the traces of a set in parallel.
fn score(cfg: &PipelineConfig, p: &Prepared) -> Result<Accuracy, String> {
    (0..p.len())
        .into_par_iter()
        .map(|i| explore::trace_accuracy(cfg, p, i).map_err(|e| e.to_string()))
        .try_reduce(Partial::default, |a, b| Ok(a.merge(b)))
        .map(Partial::finish)
}

impl Search<'_> {
    /// The estimated LUT4 equivalents of `c`, or 0 without Yosys.
    fn estimate(&self, c: &PipelineConfig) -> anyhow::Result<i64> {
        if !self.estimates {
            return Ok(0);
        }
        Ok(crate::estimate::estimate(c, self.cache)?.lut4 as i64)
    }

    fn meets(&self, a: &Accuracy) -> bool {
        self.metric.of(a) <= self.target_deg
            && self.max_settle_cycles.is_none_or(|n| a.unsettled == 0 && a.settle_cycles <= n)
    }

    fn point(&self, knobs: &BTreeMap<String, u32>) -> BTreeMap<String, u32> {
        let mut p = self.base.clone();
        p.extend(knobs.iter().map(|(k, v)| (k.clone(), *v)));
        p
    }

    fn config(&self, point: &BTreeMap<String, u32>) -> Result<PipelineConfig, String> {
        let c = point_config(point)?;
        c.validate().map_err(|e| e.to_string())?;
        Ok(c)
    }

    /// Runs the search.
    ///
    /// # Errors
    /// [`NoSolution`] when even the wide start misses the target; a failed
    /// evaluation or estimate otherwise.
    pub fn run(&self) -> anyhow::Result<Found> {
        let memo: Mutex<HashMap<BTreeMap<String, u32>, Result<Accuracy, String>>> = Mutex::new(HashMap::new());
        let trail: Mutex<Vec<Step>> = Mutex::new(Vec::new());
        let made = std::sync::atomic::AtomicUsize::new(0);
        // Scores a point (memoised, and kept in the store) and puts it on the trail.
        let eval = |phase: &'static str, field: &str, point: &BTreeMap<String, u32>, par: bool| -> bool {
            let known = memo.lock().map(|m| m.get(point).cloned()).unwrap_or(None);
            let r = known.unwrap_or_else(|| {
                let cfg = self.config(point);
                let key = match (&self.store, &cfg) {
                    (Some(st), Ok(c)) => crate::store::key(&st.fingerprint, c).ok(),
                    _ => None,
                };
                let kept = self.store.as_ref().zip(key.as_deref()).and_then(|(st, k)| st.load(k));
                let r = kept.unwrap_or_else(|| {
                    let r = cfg.and_then(|c| {
                        if par {
                            score(&c, self.set)
                        } else {
                            explore::accuracy(&c, self.set).map_err(|e| e.to_string())
                        }
                    });
                    made.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                    if let (Some(st), Some(k)) = (&self.store, &key) {
                        // A store that cannot be written costs a rerun the
                        // evaluation again, nothing else.
                        if let Err(e) = st.save(k, &r) {
                            eprintln!("search: {e:#}");
                        }
                    }
                    r
                });
                if let Ok(mut m) = memo.lock() {
                    m.insert(point.clone(), r.clone());
                }
                r
            });
            let ok = r.as_ref().is_ok_and(|a| self.meets(a));
            let note = r.as_ref().err().map_or("", String::as_str);
            push(&trail, phase, field, point.get(field).copied().unwrap_or(0), r.as_ref().ok(), ok, note);
            ok
        };
        let wide: BTreeMap<String, u32> = self.knobs.iter().map(|k| (k.field.clone(), k.wide)).collect();
        let start = self.point(&wide);
        let start_cfg = self.config(&start).map_err(|e| NoSolution(format!("the wide start is invalid: {e}")))?;
        let start_acc = score(&start_cfg, self.set).map_err(anyhow::Error::msg)?;
        if !self.meets(&start_acc) {
            return Err(NoSolution(format!(
                "even the wide start misses the target: {} {:.5}° (settled by cycle {}, {} traces never) > {}°",
                self.metric.column(),
                self.metric.of(&start_acc),
                start_acc.settle_cycles,
                start_acc.unsettled,
                self.target_deg
            ))
            .into());
        }
        // The full evaluation's longer, freshly seeded traces have a higher
        // noise floor: a target under it can never be verified.
        let start_full = score(&start_cfg, self.verify_set).map_err(anyhow::Error::msg)?;
        if !self.meets(&start_full) {
            return Err(NoSolution(format!(
                "even the wide start misses the target in the full evaluation (longer traces, fresh noise): \
                 {} {:.5}° (settled by cycle {}, {} traces never) > {}°; with noisy traces and --metric max that \
                 is their noise floor (--metric excess leaves it out)",
                self.metric.column(),
                self.metric.of(&start_full),
                start_full.settle_cycles,
                start_full.unsettled,
                self.target_deg
            ))
            .into());
        }
        eprintln!(
            "search: wide start {} {:.5}° ({:.5}° in the full evaluation; target {}°)",
            self.metric.column(),
            self.metric.of(&start_acc),
            self.metric.of(&start_full),
            self.target_deg
        );

        // 1. Order by the estimated saving of each field's whole range
        //    (without Yosys: all zero, the fields in their given order).
        let base_est = self.estimate(&start_cfg)?;
        let mut order: Vec<(Knob, i64)> = Vec::new();
        for k in &self.knobs {
            if !self.estimates {
                order.push((k.clone(), 0));
                continue;
            }
            // The narrowest valid value (the narrow end may fail validation).
            let mut p = wide.clone();
            let narrowest = k.values().into_iter().rev().find_map(|v| {
                p.insert(k.field.clone(), v);
                self.config(&self.point(&p)).ok()
            });
            let saving = match narrowest {
                Some(c) => base_est - self.estimate(&c)?,
                None => 0,
            };
            order.push((k.clone(), saving));
        }
        order.sort_by_key(|k| std::cmp::Reverse(k.1));
        eprintln!(
            "search: order {}",
            order.iter().map(|(k, s)| format!("{} ({s} LUT4)", k.field)).collect::<Vec<_>>().join(", ")
        );

        // 2. Per-field floors, the fields in parallel (a shard: its own fields).
        let mine = |j: usize| self.floors_of.is_none_or(|(i, n)| j % n as usize == i as usize);
        let floors: Vec<usize> = order
            .par_iter()
            .enumerate()
            .map(|(j, (k, _))| {
                if !mine(j) {
                    return 0;
                }
                let vals = k.values();
                let at = |i: usize| {
                    let mut p = wide.clone();
                    p.insert(k.field.clone(), vals[i]);
                    eval("floor", &k.field, &self.point(&p), false)
                };
                let (mut lo, mut hi) = (0, vals.len() - 1);
                if at(hi) {
                    return hi;
                }
                while hi - lo > 1 {
                    let mid = (lo + hi) / 2;
                    if at(mid) {
                        lo = mid
                    } else {
                        hi = mid
                    }
                }
                lo
            })
            .collect();

        if self.floors_of.is_some() {
            let fields =
                order.iter().enumerate().filter(|&(j, _)| mine(j)).map(|(_, (k, _))| k.field.clone()).collect();
            return Err(ShardDone { fields, evaluated: made.load(std::sync::atomic::Ordering::Relaxed) }.into());
        }
        // The fields ran in parallel: their trail entries in field order
        // (a stable sort keeps each binary search's own order).
        if let Ok(mut t) = trail.lock() {
            t.sort_by_key(|s| order.iter().position(|(k, _)| k.field == s.field));
        }

        // 3. Rounds of one step per field.
        let mut cur = wide.clone();
        let mut idx = vec![0usize; order.len()];
        let mut frozen: Vec<bool> = floors.iter().map(|&f| f == 0).collect();
        loop {
            let mut changed = false;
            for (j, (k, _)) in order.iter().enumerate() {
                if frozen[j] {
                    continue;
                }
                let vals = k.values();
                let mut cand = cur.clone();
                cand.insert(k.field.clone(), vals[idx[j] + 1]);
                if eval("round", &k.field, &self.point(&cand), true) {
                    cur = cand;
                    idx[j] += 1;
                    changed = true;
                    if idx[j] == floors[j] {
                        frozen[j] = true;
                    }
                } else {
                    frozen[j] = true;
                }
            }
            if !changed {
                break;
            }
        }
        eprintln!("search: narrowed to {cur:?}");

        // 4. Full evaluation; while it fails, widen by one step the field
        //    whose widening helps most: the cheapest that passes, else the
        //    one with the lowest error.
        let mut verified;
        loop {
            let c = self.config(&self.point(&cur)).map_err(anyhow::Error::msg)?;
            verified = score(&c, self.verify_set).map_err(anyhow::Error::msg)?;
            let ok = self.meets(&verified);
            push(&trail, "verify", "", 0, Some(&verified), ok, "full evaluation");
            if ok {
                break;
            }
            let tries: Vec<(usize, BTreeMap<String, u32>, Accuracy)> = (0..order.len())
                .into_par_iter()
                .filter(|&j| idx[j] > 0)
                .filter_map(|j| {
                    let mut p = cur.clone();
                    p.insert(order[j].0.field.clone(), order[j].0.values()[idx[j] - 1]);
                    let c = self.config(&self.point(&p)).ok()?;
                    let a = explore::accuracy(&c, self.verify_set).ok()?;
                    Some((j, p, a))
                })
                .collect();
            for (j, p, a) in &tries {
                let f = &order[*j].0.field;
                push(&trail, "widen", f, p[f], Some(a), self.meets(a), "full evaluation");
            }
            let mut passing = Vec::new();
            for (j, p, a) in tries.iter().filter(|t| self.meets(&t.2)) {
                let e = self.estimate(&self.config(&self.point(p)).map_err(anyhow::Error::msg)?)?;
                passing.push((e, *j, p, a));
            }
            // Cheapest first; equal (or no) estimates: lowest error first.
            passing.sort_by(|x, y| x.0.cmp(&y.0).then(self.metric.of(x.3).total_cmp(&self.metric.of(y.3))));
            let pick = match passing.first() {
                Some((_, j, p, _)) => Some((*j, (*p).clone())),
                None => tries
                    .iter()
                    .min_by(|a, b| self.metric.of(&a.2).total_cmp(&self.metric.of(&b.2)))
                    .map(|(j, p, _)| (*j, p.clone())),
            };
            let Some((j, p)) = pick else {
                return Err(NoSolution("the wide start fails the full evaluation".into()).into());
            };
            idx[j] -= 1;
            cur = p;
            let f = &order[j].0.field;
            eprintln!("search: full evaluation {:.5}° fails; widening {f} to {}", self.metric.of(&verified), cur[f]);
        }
        let fields = self.point(&cur);
        let config = self.config(&fields).map_err(anyhow::Error::msg)?;
        let accuracy = score(&config, self.set).map_err(anyhow::Error::msg)?;
        let trail = trail.into_inner().unwrap_or_default();
        Ok(Found {
            fields,
            config,
            accuracy,
            verified,
            start,
            start_accuracy: start_acc,
            order: order.into_iter().map(|(k, s)| (k.field, s)).collect(),
            trail,
        })
    }
}

/// Puts an evaluation on the trail (`a` absent: the point was invalid, `note` says why).
fn push(
    trail: &Mutex<Vec<Step>>,
    phase: &'static str,
    field: &str,
    value: u32,
    a: Option<&Accuracy>,
    ok: bool,
    note: &str,
) {
    let nan = f64::NAN;
    if let Ok(mut t) = trail.lock() {
        t.push(Step {
            phase,
            field: field.to_string(),
            value,
            max_deg: a.map_or(nan, |a| a.max_deg),
            rms_deg: a.map_or(nan, |a| a.rms_deg),
            excess_max_deg: a.map_or(nan, |a| a.excess_max_deg),
            settle_cycles: a.map_or(0, |a| a.settle_cycles),
            unsettled: a.map_or(0, |a| a.unsettled),
            ok,
            note: note.to_string(),
        });
    }
}

/// The trail as CSV.
pub fn trail_csv(trail: &[Step]) -> String {
    let mut s = String::from(
        "eval,phase,field,value,max_deg,rms_deg,excess_max_deg,settle_cycles,unsettled,meets_target,note\n",
    );
    for (i, t) in trail.iter().enumerate() {
        let _ = writeln!(
            s,
            "{i},{},{},{},{:.6},{:.6},{:.6},{},{},{},{}",
            t.phase,
            t.field,
            t.value,
            t.max_deg,
            t.rms_deg,
            t.excess_max_deg,
            t.settle_cycles,
            t.unsettled,
            t.ok,
            t.note.replace(',', ";")
        );
    }
    s
}
