//! SVG figures (plotters, SVG backend).

use std::path::Path;

use amrcomp_eval::paper::{Lissajous, Spectra, SpectrumLineOut};
use plotters::prelude::*;

fn err(e: impl std::fmt::Display, path: &Path) -> anyhow::Error {
    anyhow::anyhow!("{}: cannot draw: {e}", path.display())
}

/// Fig. 5: three stacked bar spectra, amplitude (degrees) against frequency (kHz).
///
/// # Errors
/// Drawing or writing failures.
pub fn spectra_svg(path: &Path, s: &Spectra) -> anyhow::Result<()> {
    let root = SVGBackend::new(path, (800, 900)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(e, path))?;
    let panels = root.split_evenly((3, 1));
    let stages: [(&str, &[SpectrumLineOut]); 3] = [
        ("(A) uncompensated", &s.uncompensated),
        ("(B) offset compensated", &s.offset_compensated),
        ("(C) offset and amplitude compensated", &s.compensated),
    ];
    for (area, (title, lines)) in panels.iter().zip(stages) {
        let top = lines.iter().map(|l| l.amplitude_deg).fold(1e-9, f64::max) * 1.15;
        let fmax = lines.last().map_or(1.0, |l| l.freq_hz / 1e3) + 2.0;
        let mut chart = ChartBuilder::on(area)
            .caption(title, ("sans-serif", 18))
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(70)
            .build_cartesian_2d(0.0..fmax, 0.0..top)
            .map_err(|e| err(e, path))?;
        chart
            .configure_mesh()
            .x_desc("frequency (kHz)")
            .y_desc("angle error (deg)")
            .draw()
            .map_err(|e| err(e, path))?;
        chart
            .draw_series(lines.iter().map(|l| {
                let f = l.freq_hz / 1e3;
                Rectangle::new([(f - 0.4, 0.0), (f + 0.4, l.amplitude_deg)], BLUE.filled())
            }))
            .map_err(|e| err(e, path))?;
    }
    root.present().map_err(|e| err(e, path))?;
    Ok(())
}

/// A panel of Fig. 6: title, points, colour.
type Stage<'a> = (&'a str, &'a [(f64, f64)], RGBColor);

/// Fig. 6: the three Lissajous curves side by side, in mV, equal axes.
///
/// # Errors
/// Drawing or writing failures.
pub fn lissajous_svg(path: &Path, l: &Lissajous) -> anyhow::Result<()> {
    let root = SVGBackend::new(path, (1200, 440)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(e, path))?;
    let panels = root.split_evenly((1, 3));
    let stages: [Stage; 3] = [
        ("(vout1, vout2)", &l.raw, RED),
        ("(vout1c, vout2c)", &l.offset_compensated, BLUE),
        ("(vout1ca, vout2ca)", &l.compensated, BLACK),
    ];
    let lim = stages.iter().flat_map(|s| s.1.iter()).fold(0.0f64, |m, &(x, y)| m.max(x.abs()).max(y.abs())) * 1e3 * 1.1;
    for (area, (title, pts, color)) in panels.iter().zip(stages) {
        let mut chart = ChartBuilder::on(area)
            .caption(title, ("sans-serif", 18))
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(45)
            .build_cartesian_2d(-lim..lim, -lim..lim)
            .map_err(|e| err(e, path))?;
        chart.configure_mesh().x_desc("mV").y_desc("mV").draw().map_err(|e| err(e, path))?;
        let mut v: Vec<(f64, f64)> = pts.iter().map(|&(x, y)| (x * 1e3, y * 1e3)).collect();
        if let Some(&first) = v.first() {
            v.push(first);
        }
        chart.draw_series(LineSeries::new(v, color.stroke_width(2))).map_err(|e| err(e, path))?;
        chart.draw_series(std::iter::once(Circle::new((0.0, 0.0), 3, BLACK.filled()))).map_err(|e| err(e, path))?;
    }
    root.present().map_err(|e| err(e, path))?;
    Ok(())
}

/// Pareto plot: max error against an area (`axis`: "iCE40 LUT4 (…)" or
/// "NAND2 equivalents (…)"), the front marked, a reference line.
///
/// # Errors
/// Drawing or writing failures.
pub fn pareto_svg(
    path: &Path,
    axis: &str,
    all: &[(f64, f64)],
    front: &[(f64, f64)],
    reference_deg: f64,
    excess: bool,
) -> anyhow::Result<()> {
    let what = if excess { "excess error over the oracle" } else { "max angle error" };
    let root = SVGBackend::new(path, (800, 520)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(e, path))?;
    let xmax = all.iter().map(|p| p.0).fold(1.0, f64::max) * 1.1;
    let xmin = all.iter().map(|p| p.0).fold(xmax, f64::min) * 0.9;
    // Errors span decades (the paper's 0.0017° against a noise floor near
    // 0.05°): a log axis.
    let ymax = all.iter().map(|p| p.1).filter(|e| e.is_finite()).fold(reference_deg, f64::max) * 1.5;
    let ymin = all.iter().map(|p| p.1).filter(|e| *e > 0.0).fold(reference_deg, f64::min) * 0.7;
    let mut chart = ChartBuilder::on(&root)
        .caption(format!("{what} against {axis}"), ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(xmin..xmax, (ymin..ymax).log_scale())
        .map_err(|e| err(e, path))?;
    chart
        .configure_mesh()
        .x_desc(axis.split(" (").next().unwrap_or(axis))
        .y_desc(if excess { "max excess error (deg)" } else { "max error (deg)" })
        .x_label_formatter(&|x| format!("{x:.0}"))
        .draw()
        .map_err(|e| err(e, path))?;
    chart
        .draw_series(all.iter().map(|&p| Circle::new(p, 3, BLUE.filled())))
        .map_err(|e| err(e, path))?
        .label("configurations")
        .legend(|(x, y)| Circle::new((x + 10, y), 3, BLUE.filled()));
    let mut f = front.to_vec();
    f.sort_by(|a, b| a.0.total_cmp(&b.0));
    chart
        .draw_series(LineSeries::new(f, RED.stroke_width(2)))
        .map_err(|e| err(e, path))?
        .label("Pareto front")
        .legend(|(x, y)| PathElement::new([(x, y), (x + 20, y)], RED.stroke_width(2)));
    chart
        .draw_series(LineSeries::new([(xmin, reference_deg), (xmax, reference_deg)], BLACK.stroke_width(1)))
        .map_err(|e| err(e, path))?
        .label(format!("paper's best Error3, {reference_deg}°"))
        .legend(|(x, y)| PathElement::new([(x, y), (x + 20, y)], BLACK.stroke_width(1)));
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .position(SeriesLabelPosition::UpperRight)
        .draw()
        .map_err(|e| err(e, path))?;
    root.present().map_err(|e| err(e, path))?;
    Ok(())
}
