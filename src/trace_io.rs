//! Trace CSV files: header, columns `vout1,vout2` in volts, optional
//! `theta_deg` (true magnetic angle, degrees, period 180°); other columns
//! are ignored, except that `amrcomp simulate` also writes the true
//! parameters of each sample (`true_offset1_v,true_offset2_v,
//! true_amplitude1_v,true_amplitude2_v`), which `amrcomp run` uses, when
//! all four are present, to score the oracle beside the calibrator.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use amrcomp_model::sensor::TrueParams;
use amrcomp_model::Trace;

use crate::InputError;

/// Columns of the true parameters, in [`TrueParams`] order.
const TRUTH_COLUMNS: [&str; 4] = ["true_offset1_v", "true_offset2_v", "true_amplitude1_v", "true_amplitude2_v"];

/// Reads a trace, naming the file and line of the first problem.
///
/// # Errors
/// [`InputError`] for a missing file, an empty file, a missing column, a
/// field that is not a finite number, or no sample.
pub fn read_trace(path: &Path) -> Result<(Trace, Option<TrueParams>), InputError> {
    let shown = path.display();
    let file = File::open(path).map_err(|e| InputError(format!("{shown}: cannot open: {e}")))?;
    let mut rdr = csv::ReaderBuilder::new().has_headers(true).flexible(true).trim(csv::Trim::All).from_reader(file);
    let headers = rdr.headers().map_err(|e| InputError(format!("{shown}: line 1: {e}")))?.clone();
    if headers.is_empty() || headers.iter().all(str::is_empty) {
        return Err(InputError(format!("{shown}: empty file: expected a header with columns vout1,vout2")));
    }
    let col = |name: &str| headers.iter().position(|h| h == name);
    let need = |name: &str| {
        col(name).ok_or_else(|| {
            InputError(format!(
                "{shown}: line 1: missing column `{name}` (header is `{}`)",
                headers.iter().collect::<Vec<_>>().join(",")
            ))
        })
    };
    let (c1, c2) = (need("vout1")?, need("vout2")?);
    let ct = col("theta_deg");
    let ctruth: Option<Vec<usize>> = TRUTH_COLUMNS.iter().map(|c| col(c)).collect();
    let mut truth = ctruth.as_ref().map(|_| TrueParams::default());
    let mut tr = Trace { theta_deg: ct.map(|_| Vec::new()), ..Trace::default() };
    let mut rec = csv::StringRecord::new();
    loop {
        match rdr.read_record(&mut rec) {
            Ok(false) => break,
            Ok(true) => {}
            Err(e) => {
                let line = e.position().map_or(0, |p| p.line());
                return Err(InputError(format!("{shown}: line {line}: {e}")));
            }
        }
        let line = rec.position().map_or(0, |p| p.line());
        if rec.iter().all(str::is_empty) {
            continue;
        }
        let field = |c: usize, name: &str| -> Result<f64, InputError> {
            let s = rec.get(c).ok_or_else(|| InputError(format!("{shown}: line {line}: missing field `{name}`")))?;
            let v: f64 = s
                .parse()
                .map_err(|_| InputError(format!("{shown}: line {line}: column `{name}`: `{s}` is not a number")))?;
            if !v.is_finite() {
                return Err(InputError(format!("{shown}: line {line}: column `{name}`: `{s}` is not a finite number")));
            }
            Ok(v)
        };
        tr.vout1.push(field(c1, "vout1")?);
        tr.vout2.push(field(c2, "vout2")?);
        if let (Some(c), Some(th)) = (ct, tr.theta_deg.as_mut()) {
            th.push(field(c, "theta_deg")?.rem_euclid(180.0));
        }
        if let (Some(cs), Some(t)) = (&ctruth, truth.as_mut()) {
            t.offset1_v.push(field(cs[0], TRUTH_COLUMNS[0])?);
            t.offset2_v.push(field(cs[1], TRUTH_COLUMNS[1])?);
            t.amplitude1_v.push(field(cs[2], TRUTH_COLUMNS[2])?);
            t.amplitude2_v.push(field(cs[3], TRUTH_COLUMNS[3])?);
        }
    }
    if tr.is_empty() {
        return Err(InputError(format!("{shown}: no samples after the header")));
    }
    Ok((tr, truth))
}

/// Writes `rows` to `path` through a temporary file in the same folder,
/// renamed into place at the end, so that an existing file is never left
/// half written.
///
/// # Errors
/// I/O errors, with the path.
pub fn write_atomically(path: &Path, fill: impl FnOnce(&mut dyn Write) -> std::io::Result<()>) -> anyhow::Result<()> {
    let dir = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_else(|| "out".into());
    let tmp: PathBuf = dir.join(format!(".{name}.tmp{}", std::process::id()));
    let res = (|| -> std::io::Result<()> {
        let mut w = BufWriter::new(File::create(&tmp)?);
        fill(&mut w)?;
        w.flush()?;
        w.into_inner().map_err(|e| e.into_error())?.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if let Err(e) = res {
        let _ = std::fs::remove_file(&tmp);
        return Err(anyhow::anyhow!("{}: cannot write: {e}", path.display()));
    }
    Ok(())
}

/// Writes a trace as CSV (`vout1,vout2[,theta_deg][,true_…]`), shortest
/// round-trip decimal form, so reading it back gives the same bits.
///
/// # Errors
/// I/O errors, with the path.
pub fn write_trace(path: &Path, tr: &Trace, truth: Option<&TrueParams>) -> anyhow::Result<()> {
    write_atomically(path, |w| {
        write!(w, "vout1,vout2")?;
        if tr.theta_deg.is_some() {
            write!(w, ",theta_deg")?;
        }
        if truth.is_some() {
            write!(w, ",{}", TRUTH_COLUMNS.join(","))?;
        }
        writeln!(w)?;
        for i in 0..tr.len() {
            write!(w, "{},{}", tr.vout1[i], tr.vout2[i])?;
            if let Some(th) = &tr.theta_deg {
                write!(w, ",{}", th[i])?;
            }
            if let Some(t) = truth {
                write!(w, ",{},{},{},{}", t.offset1_v[i], t.offset2_v[i], t.amplitude1_v[i], t.amplitude2_v[i])?;
            }
            writeln!(w)?;
        }
        Ok(())
    })
}
