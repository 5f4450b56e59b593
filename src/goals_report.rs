//! The online-calibration goals in `amrcomp paper`'s report: the measured
//! selections of `amrcomp_eval::goalset` as Markdown, and the convergence
//! figure (max error per electrical cycle from reset).

use std::fmt::Write as _;
use std::path::Path;

use amrcomp_eval::evalset::Score;
use amrcomp_eval::goals::Scored;
use amrcomp_eval::goalset::Summary;
use amrcomp_eval::paper::{CaseResult, Convergence};
use amrcomp_model::fxp::PipelineConfig;
use plotters::prelude::*;

fn opt(v: Option<usize>) -> String {
    v.map_or("never".into(), |c| c.to_string())
}

/// Largest of `f` over the scored runs, `None` if any is `None`.
fn worst<'a>(runs: impl Iterator<Item = &'a Scored>, f: impl Fn(&Scored) -> Option<f64>) -> Option<f64> {
    runs.map(f).try_fold(f64::NEG_INFINITY, |m, v| v.map(|v| m.max(v)))
}

/// The goals section of the report.
pub fn markdown(g: &Summary, cfg: &PipelineConfig) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "### Online calibration from reset: the goals (docs/online-calibrator.md)\n");
    let _ = writeln!(s, "Default configuration (window_len {}), 16-bit ±0.1 V ADC, 1 MHz, both engines; every trace scored per electrical cycle from reset against the oracle. *Settled*: every later cycle's max error within 1.25× the oracle's + 0.0005°.\n", cfg.window_len);
    let both = |r: &amrcomp_eval::goalset::Pair| [r.float.settled_cycle, r.fixed.settled_cycle];
    let mut worst_rel: f64 = 0.0;
    let mut fails = 0;
    for r in &g.clean {
        for c in both(&r.run) {
            match c {
                Some(c) => worst_rel = worst_rel.max(c as f64 / r.limit_cycles as f64),
                None => fails += 1,
            }
            fails += c.is_some_and(|c| c > r.limit_cycles) as usize;
        }
    }
    let _ = writeln!(s, "**Goal 1**, {} noise-free sensors (imbalance to 25%, offsets to 10%, 8 to 4000 samples a cycle, both directions): {} of {} runs late; the latest settles at {:.2} of its limit (4 cycles or 4 × window_len, whichever is longer).\n", g.clean.len(), fails, 2 * g.clean.len(), worst_rel);
    let _ = writeln!(s, "| samples/cycle | limit (cycles) | settled f64 | settled fixed |");
    let _ = writeln!(s, "|---|---|---|---|");
    for r in g.clean.iter().step_by(4) {
        let _ = writeln!(
            s,
            "| {:.1} | {} | {} | {} |",
            r.samples_per_cycle,
            r.limit_cycles,
            opt(r.run.float.settled_cycle),
            opt(r.run.fixed.settled_cycle)
        );
    }
    let runs = || g.noisy.iter().flat_map(|r| [&r.run.float, &r.run.fixed]);
    let late = worst(runs(), |r| r.settled_cycle.map(|c| c as f64));
    let margin = worst(runs(), |r| Some(r.half_max_deg / (1.15 * r.half_oracle_deg + 0.0005)));
    let _ = writeln!(s, "\n**Goal 2**, {} noisy traces (5–20 µV rms, 300–2300 Hz with a wobble, a reversal through a stand-still, reverse rotation): latest settle at cycle {} (goal 8); second half at most {:.3} of the 1.15× oracle + 0.0005° bound.\n", g.noisy.len(), late.map_or("never".into(), |v| format!("{v:.0}")), margin.unwrap_or(f64::NAN));
    let _ = writeln!(s, "**Goal 3**, tracking a linear offset drift (noise 10 µV rms): max error over the second half of 80 000 samples over the oracle's, f64 / fixed-point.\n");
    let spcs: Vec<f64> = g.drift.iter().map(|r| r.samples_per_cycle).collect();
    let spcs: Vec<f64> =
        spcs.iter().copied().enumerate().filter(|(i, v)| !spcs[..*i].contains(v)).map(|(_, v)| v).collect();
    let _ = writeln!(
        s,
        "| drift per 80 000 samples | {} |",
        spcs.iter().map(|v| format!("{v:.0} samples/cycle")).collect::<Vec<_>>().join(" | ")
    );
    let _ = writeln!(s, "|---|{}", "---|".repeat(spcs.len()));
    for chunk in g.drift.chunks(spcs.len()) {
        let cells: Vec<String> = chunk.iter().map(|r| format!("{:.2} / {:.2}", r.float_ratio, r.fixed_ratio)).collect();
        let _ = writeln!(s, "| {:.2} mV | {} |", chunk[0].drift_v * 1e3, cells.join(" | "));
    }
    let _ = writeln!(s, "\n**Goal 4**, a step of ±2 mV in both offsets and 2% in one amplitude mid-stream: cycles until settled again, f64 / fixed-point; stationary noisy traces re-acquired {} times in {} runs.\n", g.stationary_acquisitions.iter().map(|&a| a - 1).sum::<u64>(), g.stationary_acquisitions.len());
    let _ = writeln!(s, "| samples/cycle | noise (µV) | cycles after the step | re-acquisitions |");
    let _ = writeln!(s, "|---|---|---|---|");
    for r in &g.steps {
        let _ = writeln!(
            s,
            "| {:.0} | {:.0} | {} / {} | {} / {} |",
            r.samples_per_cycle,
            r.noise_v * 1e6,
            opt(r.float_cycles),
            opt(r.fixed_cycles),
            r.run.float.acquisitions - 1,
            r.run.fixed.acquisitions - 1
        );
    }
    let h = &g.honesty;
    let steady =
        || g.clean.iter().map(|r| &r.run).chain(g.noisy.iter().map(|r| &r.run)).flat_map(|p| [&p.float, &p.fixed]);
    let dishonest = steady().filter(|r| r.dishonest_samples > 0).count();
    let stale_of =
        |r: &amrcomp_eval::goalset::StepRow| r.run.float.dishonest_samples.max(r.run.fixed.dishonest_samples);
    let stale = g.steps.iter().map(stale_of).max().unwrap_or(0);
    let stale_cycles = g.steps.iter().map(|r| stale_of(r) as f64 / r.samples_per_cycle).fold(0.0, f64::max);
    let conv: Vec<String> = g
        .paper_converged_cycles
        .iter()
        .map(|c| c.map(|v| v.map_or("never".into(), |v| format!("{v:.1}"))).join(" / "))
        .collect();
    let _ = writeln!(s, "\n**Goal 5**, CONVERGED honest (never set on a sample whose error exceeds 2× the oracle's max of its cycle + 0.002°): {dishonest} dishonest runs among the {} runs of goals 1 and 2; after a step, CONVERGED stays set until the change is detected, for at most {stale} samples ({stale_cycles:.1} cycles at most) over the bound; over {} runs of random valid configurations (word lengths, CORDIC length, smoothing, drift loop, thresholds, windows) on a clean, a noisy and a drifting trace, {} set CONVERGED, {} had a COARSE angle output and never did, {} were dishonest. First CONVERGED on the paper's noise-free cases, in cycles (f64 / fixed): {}.\n", g.clean.len() * 2 + g.noisy.len() * 2, h.runs, h.converged_runs, h.coarse_runs, h.dishonest_runs, conv.join(", "));
    s
}

/// One panel of the convergence figure: a title and per-trace curves.
type Panel<'a> = (&'a str, Vec<(String, &'a Convergence)>);

/// The convergence figure: max error per cycle from reset, log scale, for
/// the paper's cases (top) and the stress set (bottom).
///
/// # Errors
/// Drawing or writing failures.
pub fn convergence_figure(path: &Path, cases: &[CaseResult], stress: &[Score]) -> anyhow::Result<()> {
    let stress_conv: Vec<(String, Convergence)> =
        stress.iter().map(|s| (s.name.clone(), Convergence::of(&s.float, &s.fixed))).collect();
    let panels: [Panel; 2] = [
        (
            "paper cases (noise-free, 500 samples a cycle)",
            cases.iter().map(|c| (format!("case {}", c.case), &c.online.convergence)).collect(),
        ),
        ("stress set (noise, varying speed, drift)", stress_conv.iter().map(|(n, c)| (n.clone(), c)).collect()),
    ];
    let e = |e: &dyn std::fmt::Display| anyhow::anyhow!("{}: cannot draw: {e}", path.display());
    let root = SVGBackend::new(path, (900, 900)).into_drawing_area();
    root.fill(&WHITE).map_err(|x| e(&x))?;
    let colors = [RED, BLUE, GREEN, MAGENTA, CYAN, BLACK];
    for (area, (title, curves)) in root.split_evenly((2, 1)).iter().zip(panels) {
        let all = curves.iter().flat_map(|(_, c)| c.float_deg.iter().chain(&c.fixed_deg).chain(&c.oracle_deg));
        let (lo, hi) = all.fold((f64::MAX, 0.0f64), |(l, h), &v| (if v > 0.0 { l.min(v) } else { l }, h.max(v)));
        let n = curves.iter().map(|(_, c)| c.float_deg.len()).max().unwrap_or(1) as f64;
        let mut chart = ChartBuilder::on(area)
            .caption(title, ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(70)
            .build_cartesian_2d(0.0..n, (lo * 0.7..hi * 1.5).log_scale())
            .map_err(|x| e(&x))?;
        chart
            .configure_mesh()
            .x_desc("electrical cycles from reset")
            .y_desc("max angle error in the cycle (deg)")
            .draw()
            .map_err(|x| e(&x))?;
        for (k, (name, c)) in curves.iter().enumerate() {
            let col = colors[k % colors.len()];
            let pts = |v: &[f64]| v.iter().enumerate().map(|(i, &y)| (i as f64, y)).collect::<Vec<_>>();
            chart
                .draw_series(LineSeries::new(pts(&c.float_deg), col.stroke_width(2)))
                .map_err(|x| e(&x))?
                .label(name.as_str())
                .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], col.stroke_width(2)));
            chart.draw_series(LineSeries::new(pts(&c.fixed_deg), col.stroke_width(1))).map_err(|x| e(&x))?;
            chart
                .draw_series(LineSeries::new(pts(&c.oracle_deg), RGBColor(160, 160, 160).stroke_width(1)))
                .map_err(|x| e(&x))?;
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .position(SeriesLabelPosition::UpperRight)
            .draw()
            .map_err(|x| e(&x))?;
    }
    root.present().map_err(|x| e(&x))?;
    Ok(())
}
