//! `amrcomp golden`: test vectors for any RTL testbench, from the
//! bit-accurate model (format: docs/golden-vectors.md).

use std::fs::File;
use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};

use amrcomp_model::fxp::layout::{self, Layout};
use amrcomp_model::fxp::PipelineConfig;
use anyhow::Context;
use clap::Args;
use serde::Serialize;
use sha2::{Digest, Sha256};

use crate::load_pipeline_config;
use crate::out_path::Output;
use crate::progress::Progress;
use crate::trace_io::TraceReader;
use amrcomp_model::fxp::hexwords::{parse_word, push_word};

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

/// One vector file being written: its [`Output`], its line count and the
/// SHA-256 of its bytes so far.
struct HexFile {
    out: Output,
    sha: Sha256,
    lines: usize,
    line: String,
}

impl HexFile {
    fn create(dir: &Path, name: &str, inputs: &[&Path]) -> anyhow::Result<HexFile> {
        Ok(HexFile { out: Output::create(&dir.join(name), inputs)?, sha: Sha256::new(), lines: 0, line: String::new() })
    }

    fn push(&mut self, layout: &Layout, values: &[i128]) -> anyhow::Result<()> {
        self.line.clear();
        push_word(&mut self.line, layout, values);
        self.sha.update(self.line.as_bytes());
        self.lines += 1;
        self.out
            .write_all(self.line.as_bytes())
            .map_err(|e| anyhow::Error::new(e).context(format!("{}: cannot write", self.out.shown())))
    }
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
    if out.as_os_str() == "-" {
        return Err(crate::InputError("golden: --out names a folder (four files); `-` is not one".into()).into());
    }
    let cfg = load_pipeline_config(a.config.as_deref())?;
    let inputs: Vec<&Path> = std::iter::once(input.as_path()).chain(a.config.as_deref()).collect();
    let adc = cfg.adc();
    let mut rdr = TraceReader::open(input, &adc)?;
    let codes = std::iter::from_fn(move || match rdr.next_sample() {
        Ok(Some(s)) => Some(Ok((adc.code(s.vout1), adc.code(s.vout2)))),
        Ok(None) => None,
        Err(e) => Some(Err(e)),
    });
    let (samples, updates) = write_vectors(codes, &cfg, out, &inputs)?;
    eprintln!(
        "wrote {samples} samples, {updates} factor updates to {}/ (stimulus.hex, expected.hex, factors.hex, manifest.json)",
        out.display()
    );
    Ok(())
}

/// Writes the golden vectors of `codes` under `cfg` to `out` (created if
/// missing): stimulus.hex, expected.hex, factors.hex and manifest.json, one
/// sample at a time. None of the four is in place before all are complete.
/// Returns the number of samples and of factor updates.
///
/// # Errors
/// An invalid configuration or the first bad sample ([`crate::InputError`]),
/// an output that is one of `inputs`, or a failed write.
pub fn write_vectors(
    codes: impl Iterator<Item = Result<(i64, i64), crate::InputError>>,
    cfg: &PipelineConfig,
    out: &Path,
    inputs: &[&Path],
) -> anyhow::Result<(usize, usize)> {
    let mut cal = amrcomp_model::fxp::FxCalibrator::new(cfg.clone()).map_err(|e| crate::InputError(e.to_string()))?;
    std::fs::create_dir_all(out).with_context(|| format!("{}: cannot create folder", out.display()))?;
    let (ls, le, lf) = (layout::stimulus(cfg), layout::expected(cfg), layout::factors(cfg));
    let mut stim = HexFile::create(out, "stimulus.hex", inputs)?;
    let mut exp = HexFile::create(out, "expected.hex", inputs)?;
    let mut fac = HexFile::create(out, "factors.hex", inputs)?;
    fac.push(&lf, &layout::factors_values(0, &cal.factors()))?;
    let mut progress = Progress::new(0, "golden");
    for (i, c) in codes.enumerate() {
        let (x, y) = c?;
        stim.push(&ls, &layout::stimulus_values(x, y))?;
        let o = cal.step(x, y);
        exp.push(&le, &layout::expected_values(&o))?;
        if o.status & amrcomp_model::status::UPDATED != 0 {
            fac.push(&lf, &layout::factors_values(i as u64, &cal.factors()))?;
        }
        progress.tick(i as u64 + 1);
    }
    progress.finish();
    let samples = stim.lines;
    let updates = fac.lines - 1;
    let entry = |name, f: &HexFile, l| FileEntry {
        file: name,
        lines: f.lines,
        width_bits: Layout::width(l),
        hex_digits: Layout::hex_digits(l),
        layout: l,
        sha256: format!("{:x}", f.sha.clone().finalize()),
    };
    let files =
        vec![entry("stimulus.hex", &stim, &ls), entry("expected.hex", &exp, &le), entry("factors.hex", &fac, &lf)];
    let m = Manifest {
        tool: format!("amrcomp {}", env!("CARGO_PKG_VERSION")),
        samples,
        factor_updates: updates,
        config: cfg,
        formats: cfg.formats(),
        status_bits: &amrcomp_model::status::NAMES,
        files,
    };
    let json = serde_json::to_string_pretty(&m)? + "\n";
    let mut man = Output::create(&out.join("manifest.json"), inputs)?;
    man.write_all(json.as_bytes())
        .map_err(|e| anyhow::Error::new(e).context(format!("{}: cannot write", man.shown())))?;
    for f in [stim, exp, fac] {
        f.out.commit()?;
    }
    man.commit()?;
    Ok((samples, updates))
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

/// One vector file read a line at a time, hashed and counted as it goes.
struct HexReader {
    path: PathBuf,
    r: BufReader<File>,
    sha: Sha256,
    lines: u64,
    buf: String,
}

impl HexReader {
    fn open(dir: &Path, name: &str) -> Result<HexReader, crate::InputError> {
        let path = dir.join(name);
        let f = File::open(&path).map_err(|e| crate::InputError(format!("{}: cannot read: {e}", path.display())))?;
        Ok(HexReader {
            path,
            r: BufReader::with_capacity(1 << 16, f),
            sha: Sha256::new(),
            lines: 0,
            buf: String::new(),
        })
    }

    /// The next word, `None` at the end of the file.
    fn next_word(&mut self, layout: &Layout) -> Result<Option<Vec<i128>>, crate::InputError> {
        self.buf.clear();
        let n = self
            .r
            .read_line(&mut self.buf)
            .map_err(|e| crate::InputError(format!("{}: cannot read: {e}", self.path.display())))?;
        if n == 0 {
            return Ok(None);
        }
        self.sha.update(self.buf.as_bytes());
        self.lines += 1;
        parse_word(self.buf.trim(), layout).map(Some).ok_or_else(|| {
            crate::InputError(format!(
                "{}: line {}: not a {}-digit hex word",
                self.path.display(),
                self.lines,
                layout.hex_digits()
            ))
        })
    }

    /// Reads the rest of the file (checking every word), then compares it
    /// with its manifest entry and layout: SHA-256 of the bytes, line
    /// count, word width and digits; each disagreement is added to
    /// `problems`. Returns the number of lines.
    fn finish(mut self, e: &Entry, layout: &Layout, problems: &mut Vec<String>) -> Result<u64, crate::InputError> {
        while self.next_word(layout)?.is_some() {}
        let shown = self.path.display();
        let sha = format!("{:x}", self.sha.finalize());
        if sha != e.sha256 {
            problems.push(format!(
                "{shown}: SHA-256 {sha} is not the manifest's {} (the file changed after it was written)",
                e.sha256
            ));
        }
        if e.width_bits != u64::from(layout.width()) || e.hex_digits != u64::from(layout.hex_digits()) {
            problems.push(format!(
                "{shown}: the manifest gives {} bits in {} digits, the configuration's layout {} bits in {}",
                e.width_bits,
                e.hex_digits,
                layout.width(),
                layout.hex_digits()
            ));
        }
        if self.lines != e.lines {
            problems.push(format!("{shown}: {} lines, the manifest says {}", self.lines, e.lines));
        }
        Ok(self.lines)
    }
}

/// Compares the model's factor set `k` (0: the reset value) with the next
/// line of factors.hex, when there is one.
struct FactorCheck {
    bad: usize,
    diffs: Vec<String>,
}

impl FactorCheck {
    fn check(&mut self, k: usize, got: &[i128], fac: &mut HexReader, lf: &Layout) -> Result<(), crate::InputError> {
        if let Some(want) = fac.next_word(lf)? {
            if got != &want[..] {
                if self.bad < 5 {
                    self.diffs.push(format!("factors.hex line {}: {}", k + 1, differing(lf, got, &want)));
                }
                self.bad += 1;
            }
        }
        Ok(())
    }
}

/// `--verify DIR`: the files against the manifest (SHA-256, line counts,
/// layouts, sample and update counts), then the model re-run on
/// stimulus.hex against expected.hex and factors.hex, one sample at a time.
/// Every disagreement is reported; any one fails the check (exit 1).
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
    let entries =
        [entry(&v, &mpath, "stimulus.hex")?, entry(&v, &mpath, "expected.hex")?, entry(&v, &mpath, "factors.hex")?];
    let mut stim = HexReader::open(dir, "stimulus.hex")?;
    let mut exp = HexReader::open(dir, "expected.hex")?;
    let mut fac = HexReader::open(dir, "factors.hex")?;
    let mut cal = amrcomp_model::fxp::FxCalibrator::new(cfg.clone())?;
    let mut fc = FactorCheck { bad: 0, diffs: Vec::new() };
    fc.check(0, &layout::factors_values(0, &cal.factors()), &mut fac, &lf)?;
    // Factor sets the model made (the reset value first).
    let mut model_sets = 1usize;
    let (mut bad, mut compared, mut sample_diffs) = (0usize, 0usize, Vec::new());
    let mut i = 0usize;
    let mut progress = Progress::new(samples, "verify");
    while let Some(w) = stim.next_word(&ls)? {
        let o = cal.step(w[0] as i64, w[1] as i64);
        if o.status & amrcomp_model::status::UPDATED != 0 {
            fc.check(model_sets, &layout::factors_values(i as u64, &cal.factors()), &mut fac, &lf)?;
            model_sets += 1;
        }
        if let Some(want) = exp.next_word(&le)? {
            compared += 1;
            let got = layout::expected_values(&o);
            if got[..] != want[..] {
                if bad < 5 {
                    sample_diffs.push(format!("sample {i}: {}", differing(&le, &got, &want)));
                }
                bad += 1;
            }
        }
        i += 1;
        progress.tick(i as u64);
    }
    progress.finish();
    // The files' own problems first, then the comparison's.
    let mut problems = Vec::new();
    let n_stim = stim.finish(&entries[0], &ls, &mut problems)?;
    let n_exp = exp.finish(&entries[1], &le, &mut problems)?;
    let n_fac = fac.finish(&entries[2], &lf, &mut problems)?;
    for (name, n, want) in [("stimulus.hex", n_stim, samples), ("expected.hex", n_exp, samples)] {
        if n != want {
            problems.push(format!("{name}: {n} lines for {want} samples (manifest.json `samples`)"));
        }
    }
    if n_fac != updates + 1 {
        problems.push(format!(
            "factors.hex: {n_fac} lines for {updates} factor updates and the reset value (manifest.json `factor_updates`)"
        ));
    }
    problems.extend(sample_diffs);
    if bad > 0 {
        problems.push(format!("{bad} of {compared} samples differ"));
    }
    problems.extend(fc.diffs);
    if model_sets as u64 != n_fac {
        problems.push(format!("the model makes {model_sets} factor sets, factors.hex has {n_fac}"));
    }
    if !problems.is_empty() {
        for p in &problems {
            eprintln!("{p}");
        }
        anyhow::bail!("{}: FAIL ({} problems)", dir.display(), problems.len());
    }
    crate::stdout::line(&format!("PASS {n_exp}"))?;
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
