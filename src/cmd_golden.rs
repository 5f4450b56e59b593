//! `amrcomp golden`: test vectors for any RTL testbench, from the
//! bit-accurate model (format: docs/golden-vectors.md).

use std::path::{Path, PathBuf};

use amrcomp_model::eval;
use amrcomp_model::fxp::layout::{self, Layout};
use amrcomp_model::fxp::PipelineConfig;
use anyhow::Context;
use clap::Args;
use serde::Serialize;
use sha2::{Digest, Sha256};

use crate::hexwords::{parse_word, push_word};
use crate::{load_pipeline_config, trace_io};

#[derive(Args)]
pub struct GoldenArgs {
    /// Trace CSV: vout1,vout2 in volts (converted to codes by the config's ADC).
    #[arg(long, required_unless_present = "verify")]
    input: Option<PathBuf>,
    /// Pipeline configuration TOML (`amrcomp config --default` prints the default).
    #[arg(long)]
    config: Option<PathBuf>,
    /// Output folder.
    #[arg(long, required_unless_present = "verify")]
    out: Option<PathBuf>,
    /// Instead of writing: check DIR's files against DIR/manifest.json
    /// (SHA-256, line counts, layouts; an empty set is refused), re-run the
    /// model on stimulus.hex with the manifest's configuration and compare
    /// every line of expected.hex and factors.hex.
    #[arg(long, conflicts_with_all = ["input", "out", "config"])]
    verify: Option<PathBuf>,
}

#[derive(Serialize)]
struct FileEntry<'a> {
    file: &'a str,
    lines: usize,
    width_bits: u32,
    hex_digits: u32,
    /// Fields, most significant first.
    layout: &'a Layout,
    sha256: String,
}

#[derive(Serialize)]
struct Manifest<'a> {
    tool: String,
    samples: usize,
    factor_updates: usize,
    config: &'a PipelineConfig,
    formats: amrcomp_model::fxp::Formats,
    status_bits: &'static [&'static str],
    files: Vec<FileEntry<'a>>,
}

fn write(dir: &Path, name: &str, text: &str) -> anyhow::Result<String> {
    trace_io::write_atomically(&dir.join(name), |w| w.write_all(text.as_bytes()))?;
    Ok(format!("{:x}", Sha256::digest(text.as_bytes())))
}

/// Runs the command.
///
/// # Errors
/// Bad trace or config ([`crate::InputError`]), or a failed write.
pub fn golden(a: &GoldenArgs) -> anyhow::Result<()> {
    if let Some(dir) = &a.verify {
        return verify(dir);
    }
    let (Some(input), Some(out)) = (&a.input, &a.out) else {
        return Err(crate::InputError("golden: --input and --out are required".into()).into());
    };
    let cfg = load_pipeline_config(a.config.as_deref())?;
    let (tr, _) = trace_io::read_trace(input)?;
    let adc = cfg.adc();
    let codes: Vec<(i64, i64)> = tr.vout1.iter().zip(&tr.vout2).map(|(&x, &y)| (adc.code(x), adc.code(y))).collect();
    let updates = write_vectors(&codes, &cfg, out)?;
    eprintln!(
        "wrote {} samples, {updates} factor updates to {}/ (stimulus.hex, expected.hex, factors.hex, manifest.json)",
        codes.len(),
        out.display()
    );
    Ok(())
}

/// Reads a hex file of words in `layout`, naming the file and line of a bad one.
/// Writes the golden vectors of `codes` under `cfg` to `out` (created if
/// missing): stimulus.hex, expected.hex, factors.hex and manifest.json.
/// Returns the number of factor updates.
///
/// # Errors
/// An invalid configuration ([`crate::InputError`]) or a failed write.
pub fn write_vectors(codes: &[(i64, i64)], cfg: &PipelineConfig, out: &Path) -> anyhow::Result<usize> {
    let run = eval::run_codes(codes, cfg).map_err(|e| crate::InputError(e.to_string()))?;
    std::fs::create_dir_all(out).with_context(|| format!("{}: cannot create folder", out.display()))?;
    let (ls, le, lf) = (layout::stimulus(cfg), layout::expected(cfg), layout::factors(cfg));
    let mut stim = String::with_capacity(codes.len() * (ls.hex_digits() as usize + 1));
    for &(x, y) in codes {
        push_word(&mut stim, &ls, &layout::stimulus_values(x, y));
    }
    let mut exp = String::with_capacity(codes.len() * (le.hex_digits() as usize + 1));
    for o in &run.raw {
        push_word(&mut exp, &le, &layout::expected_values(o));
    }
    let mut fac = String::new();
    for (n, f) in &run.updates {
        push_word(&mut fac, &lf, &layout::factors_values(*n, f));
    }
    let files = vec![
        FileEntry {
            file: "stimulus.hex",
            lines: codes.len(),
            width_bits: ls.width(),
            hex_digits: ls.hex_digits(),
            layout: &ls,
            sha256: write(out, "stimulus.hex", &stim)?,
        },
        FileEntry {
            file: "expected.hex",
            lines: run.raw.len(),
            width_bits: le.width(),
            hex_digits: le.hex_digits(),
            layout: &le,
            sha256: write(out, "expected.hex", &exp)?,
        },
        FileEntry {
            file: "factors.hex",
            lines: run.updates.len(),
            width_bits: lf.width(),
            hex_digits: lf.hex_digits(),
            layout: &lf,
            sha256: write(out, "factors.hex", &fac)?,
        },
    ];
    let m = Manifest {
        tool: format!("amrcomp {}", env!("CARGO_PKG_VERSION")),
        samples: codes.len(),
        factor_updates: run.updates.len() - 1,
        config: cfg,
        formats: cfg.formats(),
        status_bits: &amrcomp_model::status::NAMES,
        files,
    };
    let json = serde_json::to_string_pretty(&m)?;
    write(out, "manifest.json", &(json + "\n"))?;
    Ok(run.updates.len() - 1)
}

fn read_words(path: &Path, layout: &Layout) -> Result<Vec<Vec<i128>>, crate::InputError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| crate::InputError(format!("{}: cannot read: {e}", path.display())))?;
    text.lines()
        .enumerate()
        .map(|(i, l)| {
            parse_word(l.trim(), layout).ok_or_else(|| {
                crate::InputError(format!(
                    "{}: line {}: not a {}-digit hex word",
                    path.display(),
                    i + 1,
                    layout.hex_digits()
                ))
            })
        })
        .collect()
}

/// The manifest's entry for one vector file.
struct Entry {
    lines: u64,
    width_bits: u64,
    hex_digits: u64,
    sha256: String,
}

fn entry(v: &serde_json::Value, mpath: &Path, name: &str) -> Result<Entry, crate::InputError> {
    let bad = |what: &str| crate::InputError(format!("{}: files: {name}: {what}", mpath.display()));
    let f = v["files"]
        .as_array()
        .ok_or_else(|| crate::InputError(format!("{}: field `files` missing or not a list", mpath.display())))?
        .iter()
        .find(|f| f["file"] == name)
        .ok_or_else(|| bad("no entry"))?;
    let num = |k: &str| f[k].as_u64().ok_or_else(|| bad(&format!("field `{k}` missing or not a count")));
    Ok(Entry {
        lines: num("lines")?,
        width_bits: num("width_bits")?,
        hex_digits: num("hex_digits")?,
        sha256: f["sha256"].as_str().ok_or_else(|| bad("field `sha256` missing"))?.to_string(),
    })
}

/// Reads one vector file and checks it against its manifest entry and
/// layout: SHA-256 of the bytes, line count, word width and digits. Each
/// disagreement is added to `problems`; the words are returned whatever
/// the checksum says, so that the comparison can still locate a damage.
fn checked_words(
    dir: &Path,
    name: &str,
    e: &Entry,
    layout: &Layout,
    problems: &mut Vec<String>,
) -> Result<Vec<Vec<i128>>, crate::InputError> {
    let path = dir.join(name);
    let bytes =
        std::fs::read(&path).map_err(|err| crate::InputError(format!("{}: cannot read: {err}", path.display())))?;
    let sha = format!("{:x}", Sha256::digest(&bytes));
    if sha != e.sha256 {
        problems.push(format!(
            "{}: SHA-256 {sha} is not the manifest's {} (the file changed after it was written)",
            path.display(),
            e.sha256
        ));
    }
    if e.width_bits != u64::from(layout.width()) || e.hex_digits != u64::from(layout.hex_digits()) {
        problems.push(format!(
            "{}: the manifest gives {} bits in {} digits, the configuration's layout {} bits in {}",
            path.display(),
            e.width_bits,
            e.hex_digits,
            layout.width(),
            layout.hex_digits()
        ));
    }
    let words = read_words(&path, layout)?;
    if words.len() as u64 != e.lines {
        problems.push(format!("{}: {} lines, the manifest says {}", path.display(), words.len(), e.lines));
    }
    Ok(words)
}

/// `--verify DIR`: the files against the manifest (SHA-256, line counts,
/// layouts, sample and update counts), then the model re-run on
/// stimulus.hex against expected.hex and factors.hex. Every disagreement
/// is reported; any one fails the check (exit 1).
fn verify(dir: &Path) -> anyhow::Result<()> {
    let mpath = dir.join("manifest.json");
    let text = std::fs::read_to_string(&mpath)
        .map_err(|e| crate::InputError(format!("{}: cannot read: {e}", mpath.display())))?;
    let v: serde_json::Value =
        serde_json::from_str(&text).map_err(|e| crate::InputError(format!("{}: {e}", mpath.display())))?;
    let cfg: PipelineConfig = serde_json::from_value(v["config"].clone())
        .map_err(|e| crate::InputError(format!("{}: field `config`: {e}", mpath.display())))?;
    cfg.validate().map_err(|e| crate::InputError(format!("{}: {e}", mpath.display())))?;
    let count = |k: &str| {
        v[k].as_u64()
            .ok_or_else(|| crate::InputError(format!("{}: field `{k}` missing or not a count", mpath.display())))
    };
    let (samples, updates) = (count("samples")?, count("factor_updates")?);
    if samples == 0 {
        return Err(crate::InputError(format!(
            "{}: an empty vector set (samples = 0) verifies nothing",
            mpath.display()
        ))
        .into());
    }
    let (ls, le, lf) = (layout::stimulus(&cfg), layout::expected(&cfg), layout::factors(&cfg));
    let mut problems = Vec::new();
    let stim = checked_words(dir, "stimulus.hex", &entry(&v, &mpath, "stimulus.hex")?, &ls, &mut problems)?;
    let exp = checked_words(dir, "expected.hex", &entry(&v, &mpath, "expected.hex")?, &le, &mut problems)?;
    let fac = checked_words(dir, "factors.hex", &entry(&v, &mpath, "factors.hex")?, &lf, &mut problems)?;
    for (name, n, want) in [("stimulus.hex", stim.len(), samples), ("expected.hex", exp.len(), samples)] {
        if n as u64 != want {
            problems.push(format!("{name}: {n} lines for {want} samples (manifest.json `samples`)"));
        }
    }
    if fac.len() as u64 != updates + 1 {
        problems.push(format!(
            "factors.hex: {} lines for {updates} factor updates and the reset value (manifest.json `factor_updates`)",
            fac.len()
        ));
    }
    let codes: Vec<(i64, i64)> = stim.iter().map(|w| (w[0] as i64, w[1] as i64)).collect();
    let run = eval::run_codes(&codes, &cfg)?;
    let mut bad = 0usize;
    for (i, (o, want)) in run.raw.iter().zip(&exp).enumerate() {
        let got = layout::expected_values(o);
        if got[..] != want[..] {
            if bad < 5 {
                problems.push(format!("sample {i}: {}", differing(&le, &got, want)));
            }
            bad += 1;
        }
    }
    if bad > 0 {
        problems.push(format!("{bad} of {} samples differ", exp.len().min(run.raw.len())));
    }
    let mut fbad = 0usize;
    for (k, ((n, f), want)) in run.updates.iter().zip(&fac).enumerate() {
        let got = layout::factors_values(*n, f);
        if got[..] != want[..] {
            if fbad < 5 {
                problems.push(format!("factors.hex line {}: {}", k + 1, differing(&lf, &got, want)));
            }
            fbad += 1;
        }
    }
    if run.updates.len() != fac.len() {
        problems.push(format!("the model makes {} factor sets, factors.hex has {}", run.updates.len(), fac.len()));
    }
    if !problems.is_empty() {
        for p in &problems {
            eprintln!("{p}");
        }
        anyhow::bail!("{}: FAIL ({} problems)", dir.display(), problems.len());
    }
    println!("PASS {}", exp.len());
    Ok(())
}

/// The fields of `layout` where `got` (the model) and `want` (the file) differ.
fn differing(layout: &Layout, got: &[i128], want: &[i128]) -> String {
    let fields: Vec<String> = layout
        .fields
        .iter()
        .zip(got.iter().zip(want))
        .filter(|(_, (g, w))| g != w)
        .map(|(f, (g, w))| format!("{} model {g} file {w}", f.name))
        .collect();
    fields.join(", ")
}
