//! `amrcomp paper`: reproduces the paper's tables and figures.

use std::fmt::Write as _;
use std::path::Path;

use amrcomp_eval::evalset::{self, BiasRow, Score};
use amrcomp_eval::paper::{self, CaseResult, Table6, Table6Row};
use amrcomp_eval::phase::PhaseRow;
use amrcomp_model::fxp::PipelineConfig;
use anyhow::Context;
use serde::Serialize;

use crate::{goals_report, out_path, plots};

#[derive(Serialize)]
struct PaperOut<'a> {
    cases: &'a [CaseResult],
    table6: &'a Table6,
    stress: &'a [Score],
    bias: &'a [BiasRow],
    phase: &'a [PhaseRow],
    goals: &'a amrcomp_eval::goalset::Summary,
    setup: Setup,
}

#[derive(Serialize)]
struct Setup {
    f_elec_hz: f64,
    sample_rate_hz: f64,
    batch_cycle_samples: usize,
    online_f_elec_hz: f64,
    online_samples: usize,
    adc: &'static str,
}

fn cyc(c: Option<usize>) -> String {
    c.map_or("never".into(), |v| v.to_string())
}
fn uv(v: f64) -> String {
    format!("{:.2}", v * 1e6)
}
fn mv(v: f64) -> String {
    format!("{:.2}", v * 1e3)
}

/// The tables as Markdown.
fn tables(cases: &[CaseResult], t6: &Table6) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "### Table II: offset voltages before and after compensation (batch method, one cycle)\n");
    let _ = writeln!(s, "| case | offset1 before (mV) | after (µV) | paper after (µV) | offset2 before (mV) | after (µV) | paper after (µV) |");
    let _ = writeln!(s, "|---|---|---|---|---|---|---|");
    for c in cases {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {} |",
            c.case,
            mv(c.offset_before_v[0]),
            uv(c.offset_after_v[0]),
            uv(c.published.offset_after_v[0]),
            mv(c.offset_before_v[1]),
            uv(c.offset_after_v[1]),
            uv(c.published.offset_after_v[1])
        );
    }
    let _ =
        writeln!(s, "\n### Table III: amplitudes of the bridge signals before and after compensation (batch method)\n");
    let _ = writeln!(s, "| case | bridge1 before (mV) | bridge2 before (mV) | bridge1 after (mV) | bridge2 after (mV) | paper after (mV) |");
    let _ = writeln!(s, "|---|---|---|---|---|---|");
    for c in cases {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {:.3} | {:.3} | {} |",
            c.case,
            mv(c.amplitude_before_v[0]),
            mv(c.amplitude_before_v[1]),
            c.amplitude_after_v[0] * 1e3,
            c.amplitude_after_v[1] * 1e3,
            mv(c.published.amplitude_after_v[0])
        );
    }
    let _ = writeln!(s, "\n### Table IV: maximum angle error (degrees)\n");
    let _ = writeln!(s, "Error1 uncompensated, Error2 offset compensated, Error3 offset and amplitude compensated. Batch = the paper's method on one cycle; online = the streaming calibrator (f64) from reset, its errors over the second half of the trace (the steady state) beside the oracle (true factors) on the same samples, the electrical cycle it settled in (every later cycle within 1.25× the oracle + 0.0005°) and the sample that first carried CONVERGED; fixed-point = the bit-accurate model of the default pipeline configuration on the same trace.\n");
    let _ = writeln!(s, "| case | Error1 | paper | Error2 | paper | Error3 batch | paper | Error3 online | oracle | settled (cycle) | CONVERGED at sample | Error3 fixed-point | fixed settled (cycle) |");
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    for c in cases {
        let p = &c.published;
        let _ = writeln!(
            s,
            "| {} | {:.3} | {} | {:.3} | {} | {:.5} | {} | {:.5} | {:.5} | {} | {} | {:.5} | {} |",
            c.case,
            c.error1_deg,
            p.error1_deg,
            c.error2_deg,
            p.error2_deg,
            c.error3_deg,
            p.error3_deg,
            c.online.error3_deg,
            c.online.oracle_deg,
            cyc(c.online.settled_cycle),
            c.online.converged_at.map_or("never".into(), |v| v.to_string()),
            c.online.fixed_error3_deg,
            cyc(c.online.fixed_settled_cycle)
        );
    }
    let _ = writeln!(s, "\n### Table VI: proposed method against max/min on the simulated sensor 1 (degrees)\n");
    let _ = writeln!(s, "Case 1: the sampled extremes are the true ones. Case 2: samples within {}° (magnetic) of each bridge's maximum were not acquired. E1 uncompensated; E2, E3 proposed method (offset; offset and amplitude); E4, E5 max/min (offset; offset and amplitude).\n", t6.miss_deg);
    let _ = writeln!(s, "| case | | E1 | E2 | E3 | E4 | E5 |");
    let _ = writeln!(s, "|---|---|---|---|---|---|---|");
    let row = |s: &mut String, n: u32, who: &str, r: &Table6Row| {
        let _ = writeln!(
            s,
            "| {n} | {who} | {:.4} | {:.4} | {:.4} | {:.4} | {:.4} |",
            r.e1_deg, r.e2_deg, r.e3_deg, r.e4_deg, r.e5_deg
        );
    };
    row(&mut s, 1, "ours", &t6.case1);
    row(&mut s, 1, "paper", &t6.published_case1);
    row(&mut s, 2, "ours", &t6.case2);
    row(&mut s, 2, "paper", &t6.published_case2);
    let deg = |a: f64, b: f64| if a > 0.0 { b / a } else { f64::NAN };
    let _ = writeln!(
        s,
        "\nDegradation from case 1 to case 2: max/min E5 ×{:.2} (paper ×{:.2}), proposed E3 ×{:.2} (paper ×{:.2}).",
        deg(t6.case1.e5_deg, t6.case2.e5_deg),
        deg(t6.published_case1.e5_deg, t6.published_case2.e5_deg),
        deg(t6.case1.e3_deg, t6.case2.e3_deg),
        deg(t6.published_case1.e3_deg, t6.published_case2.e3_deg)
    );
    s
}

/// The stress set and the α / harmonics study as Markdown.
fn beyond(stress: &[Score], bias: &[BiasRow]) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "### Online calibrator on the stress set (16-bit ADC, noise, varying speed, reversals, stand-stills, drift, imbalance)\n");
    let _ = writeln!(s, "From reset: the electrical cycle each run settled in (every later cycle within 1.25× the oracle + 0.0005°), the first sample carrying CONVERGED, and the max angle error over the second half of the trace beside the oracle's (each sample compensated with the true offsets and amplitudes of that instant) on the same samples, for the f64 calibrator and the bit-accurate model.\n");
    let _ = writeln!(
        s,
        "| trace | samples | samples/cycle | settled (cycle) | CONVERGED at | 2nd-half max (deg) | oracle | ratio | fixed settled | fixed CONVERGED at | fixed ratio |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|---|---|");
    for r in stress {
        let (f, x) = (&r.float, &r.fixed);
        let _ = writeln!(
            s,
            "| {} | {} | {:.0} | {} | {} | {:.5} | {:.5} | {:.3} | {} | {} | {:.3} |",
            r.name,
            r.samples,
            r.samples_per_cycle,
            cyc(f.settled_cycle),
            cyc(f.first_converged),
            f.half_max_deg,
            f.half_oracle_deg,
            r.ratio(),
            cyc(x.settled_cycle),
            cyc(x.first_converged),
            r.fixed_ratio()
        );
    }
    let _ = writeln!(s, "\n### Phase shift α and harmonics: measured bias of the online calibrator\n");
    let _ = writeln!(s, "Paper case 5, no noise, 16-bit ADC, one impairment at a time. The oracle uses the true offsets and amplitudes and so keeps the error the impairment itself causes.\n");
    let _ = writeln!(s, "| impairment | offset1 bias (µV) | offset2 bias (µV) | A1/A2 bias | CONVERGED at | 2nd-half max (deg) | oracle (deg) |");
    let _ = writeln!(s, "|---|---|---|---|---|---|---|");
    for r in bias {
        let _ = writeln!(
            s,
            "| {} | {:.2} | {:.2} | {:+.2e} | {} | {:.5} | {:.5} |",
            r.name,
            r.offset_bias_v[0] * 1e6,
            r.offset_bias_v[1] * 1e6,
            r.ratio_bias,
            r.converged_at.map_or("never".into(), |v| v.to_string()),
            r.max_deg,
            r.oracle_max_deg
        );
    }
    s
}

/// The f64 calibrator's phase term on paper case 5 with a phase error α.
fn phase_table(rows: &[PhaseRow]) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "### Beyond the paper: the phase error α, estimated online (f64 calibrator)\n");
    let _ = writeln!(s, "Paper case 5, no noise, 16-bit ADC, from reset, the default settings with the phase term (`phase_term`) off (the paper's method) and on. The fixed-point model and the RTL do not have the term yet. Max errors over the second half; the oracle knows the offsets, amplitudes and α, offset-and-gain compensation only the first two (docs/online-calibrator.md, \"The phase term\").\n");
    let _ = writeln!(s, "| α (deg) | phase term | settled (cycle) | first CONVERGED (cycle) | 2nd-half max (deg) | oracle (deg) | offset and gain only (deg) | α found (deg) |");
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|");
    for r in rows {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {:.5} | {:.5} | {:.5} | {:.4} |",
            r.alpha_deg,
            if r.phase_term { "on" } else { "off" },
            cyc(r.settled_cycle),
            cyc(r.first_converged_cycle),
            r.half_max_deg,
            r.oracle_deg,
            r.gain_oracle_deg,
            r.alpha_found_deg
        );
    }
    s
}

/// Runs the command.
///
/// # Errors
/// A failed write of the report or figures.
pub fn paper(out: &Path, json: bool) -> anyhow::Result<()> {
    let cfg = PipelineConfig::default();
    let cases: Vec<CaseResult> = paper::cases().iter().map(|c| paper::run_case(c, &cfg)).collect::<Result<_, _>>()?;
    let t6 = paper::table6()?;
    let stress: Vec<Score> =
        evalset::stress_set().iter().map(|(n, spec)| evalset::score(n, spec, &cfg)).collect::<Result<_, _>>()?;
    let bias = evalset::bias_study(&cfg.calibrator_config())?;
    let phase = amrcomp_eval::phase::study()?;
    let c5 = paper::cases()[4];
    let (spectra, liss) = paper::figures(&c5)?;
    std::fs::create_dir_all(out).with_context(|| format!("{}: cannot create folder", out.display()))?;
    plots::spectra_svg(&out.join("fig5_spectrum.svg"), &spectra)?;
    plots::lissajous_svg(&out.join("fig6_lissajous.svg"), &liss)?;
    let goals = amrcomp_eval::goalset::measure(&cfg)?;
    goals_report::convergence_figure(&out.join("fig_convergence.svg"), &cases, &stress)?;
    let tables = format!(
        "{}\n{}\n{}\n{}",
        tables(&cases, &t6),
        beyond(&stress, &bias),
        phase_table(&phase),
        goals_report::markdown(&goals, &cfg)
    );
    let report = format!(
        "# Reproduction of the paper's experiments\n\nGenerated by `amrcomp paper`. Set-up: electrical frequency {} Hz, sample rate {} Hz ({} samples a cycle), 16-bit ±0.1 V ADC, no noise. The batch method runs on one recorded cycle; the online calibrator on {} samples at {} Hz with its default settings. Every number below comes from this run; the paper's values are the comparison columns.\n\n{tables}\n## Convergence from reset\n\nMax angle error per electrical cycle from reset, f64 calibrator (solid), fixed-point model (thin) and oracle (grey), for the paper's cases and the stress set.\n\n![Convergence](fig_convergence.svg)\n\n## Fig. 5: angle-error spectrum of case 5\n\n![Fig. 5](fig5_spectrum.svg)\n\n## Fig. 6: Lissajous curves of case 5\n\n![Fig. 6](fig6_lissajous.svg)\n",
        paper::F_ELEC_HZ,
        paper::FS_HZ,
        paper::CYCLE,
        paper::ONLINE_SAMPLES,
        paper::F_ONLINE_HZ
    );
    out_path::write_with(&out.join("report.md"), &[], |w| w.write_all(report.as_bytes()))?;
    if json {
        let o = PaperOut {
            cases: &cases,
            table6: &t6,
            stress: &stress,
            bias: &bias,
            phase: &phase,
            goals: &goals,
            setup: Setup {
                f_elec_hz: paper::F_ELEC_HZ,
                sample_rate_hz: paper::FS_HZ,
                batch_cycle_samples: paper::CYCLE,
                online_f_elec_hz: paper::F_ONLINE_HZ,
                online_samples: paper::ONLINE_SAMPLES,
                adc: "16-bit, ±0.1 V",
            },
        };
        crate::stdout::line(&serde_json::to_string(&o)?)?;
    } else {
        crate::stdout::line(&format!("{tables}\nreport and figures in {}/", out.display()))?;
    }
    Ok(())
}
