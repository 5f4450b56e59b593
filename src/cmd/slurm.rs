//! `amrcomp explore --sweep F --out D --emit-slurm DIR [--shards N]`: a
//! Slurm job array of N shards (`--shard $SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT`)
//! and a merge job that runs after all of them succeed (docs/exploration.md,
//! "Sweeps on many machines").

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use amrcomp_explore::cost;
use amrcomp_explore::EvalTrace;
use amrcomp_model::PipelineConfig;
use anyhow::Context;

use super::explore::ExploreArgs;
use super::shard::{self, Shard};

/// Seconds a synthesis is taken to need when the cache has no measured
/// time for the configuration (the default configuration's two Yosys runs
/// take 1.5–3 minutes on a 2-core machine).
const SYNTH_SECS_UNMEASURED: f64 = 240.0;

/// Seconds of nextpnr (and `sta`) a point with `--fmax`.
const FMAX_SECS: f64 = 180.0;

/// Samples a second a core evaluates (the fixed-point model, the f64 oracle
/// and the scoring together, with margin).
const EVAL_SAMPLES_PER_S: f64 = 2.0e6;

/// Memory of a task: Yosys's peak on the default configuration is about
/// 1.5 GB; the evaluation holds its traces (56 bytes a sample).
const SYNTH_MEM_MB: u64 = 3000;

/// Writes the batch scripts for the sweep's valid points `valid` and their
/// synthesis keys `keys`.
///
/// # Errors
/// A path that cannot be made absolute, or a script not written.
pub fn emit(
    a: &ExploreArgs,
    sweep: &Path,
    dir: &Path,
    valid: &[(usize, std::collections::BTreeMap<String, u32>, PipelineConfig)],
    keys: &[String],
    set: &[EvalTrace],
) -> anyhow::Result<()> {
    let abs = |p: &Path| -> anyhow::Result<PathBuf> {
        Ok(if p.is_absolute() { p.to_path_buf() } else { std::env::current_dir()?.join(p) })
    };
    let exe = std::env::current_exe().context("locating the amrcomp executable")?;
    let (sweep, out, cache) = (abs(sweep)?, abs(&a.out)?, abs(&a.cache)?);
    // The longest shard, in seconds: its points' measured synthesis times
    // (or the unmeasured default), nextpnr with --fmax, and the evaluation.
    let samples: usize = set.iter().map(|t| t.spec.sample_count()).sum();
    let eval_secs = samples as f64 / EVAL_SAMPLES_PER_S;
    let point_secs = |i: usize| {
        let synth =
            if a.no_synth { 0.0 } else { cost::synth_secs(&valid[i].2, &cache).unwrap_or(SYNTH_SECS_UNMEASURED) };
        synth + if a.fmax { FMAX_SECS } else { 0.0 } + eval_secs
    };
    let mut longest = 0.0f64;
    for index in 0..a.shards {
        let secs: f64 = shard::select(keys, Shard { index, count: a.shards }).into_iter().map(point_secs).sum();
        longest = longest.max(secs);
    }
    // Twice the estimate and ten minutes of start-up and margin.
    let minutes = ((2.0 * longest) / 60.0).ceil() as u64 + 10;
    let trace_mb = (samples as u64 * 56).div_ceil(1 << 20);
    let mem_mb = trace_mb + if a.no_synth { 500 } else { SYNTH_MEM_MB };
    let q = |p: &Path| shell_quote(&p.display().to_string());
    let mut flags = format!("--sweep {} --out {} --cache {}", q(&sweep), q(&out), q(&cache));
    let metric = clap::ValueEnum::to_possible_value(&a.metric).map(|v| v.get_name().to_string()).unwrap_or_default();
    let _ = write!(flags, " --metric {metric} --max-points {}", a.max_points);
    if a.no_synth {
        flags.push_str(" --no-synth");
    }
    if a.fmax {
        flags.push_str(" --fmax");
    }
    let logs = abs(dir)?;
    let shards = format!(
        "#!/bin/bash\n\
         # amrcomp explore: shard $SLURM_ARRAY_TASK_ID of $SLURM_ARRAY_TASK_COUNT of {sweep}\n\
         # ({n} points; the longest shard estimated at {longest:.0} s). Written by amrcomp explore --emit-slurm.\n\
         #SBATCH --job-name=amrcomp-explore\n\
         #SBATCH --array=0-{last}\n\
         #SBATCH --cpus-per-task=1\n\
         #SBATCH --mem={mem_mb}M\n\
         #SBATCH --time={minutes}\n\
         #SBATCH --output={logdir}/shard-%a.log\n\
         set -euo pipefail\n\
         export RAYON_NUM_THREADS=\"${{SLURM_CPUS_PER_TASK:-1}}\"\n\
         exec {exe} explore {flags} --shard \"$SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT\"\n",
        sweep = sweep.display(),
        n = valid.len(),
        last = a.shards - 1,
        logdir = logs.display(),
        exe = q(&exe),
    );
    let merge = format!(
        "#!/bin/bash\n\
         # amrcomp explore: the merge of the shards of {sweep} into {out}. Written by amrcomp explore --emit-slurm.\n\
         #SBATCH --job-name=amrcomp-merge\n\
         #SBATCH --cpus-per-task=1\n\
         #SBATCH --mem=1000M\n\
         #SBATCH --time=30\n\
         #SBATCH --output={logdir}/merge.log\n\
         set -euo pipefail\n\
         exec {exe} explore {flags} --merge {outq}\n",
        sweep = sweep.display(),
        out = out.display(),
        logdir = logs.display(),
        exe = q(&exe),
        outq = q(&out),
    );
    let submit = "#!/bin/bash\n\
         # Submits the shards as a job array and the merge to run after all of\n\
         # them succeed; prints the two job ids. Written by amrcomp explore --emit-slurm.\n\
         set -euo pipefail\n\
         here=$(cd \"$(dirname \"$0\")\" && pwd)\n\
         array=$(sbatch --parsable \"$here/shards.sbatch\")\n\
         merge=$(sbatch --parsable --dependency=afterok:\"${array%%;*}\" \"$here/merge.sbatch\")\n\
         echo \"$array $merge\"\n";
    std::fs::create_dir_all(dir).with_context(|| format!("{}: cannot create folder", dir.display()))?;
    for (name, text) in [("shards.sbatch", shards.as_str()), ("merge.sbatch", merge.as_str()), ("submit.sh", submit)] {
        let p = dir.join(name);
        cost::write_atomic(&p, text.as_bytes())?;
        set_executable(&p)?;
    }
    eprintln!(
        "{} shards of {} points ({} min, {} MB a task) and the merge in {}/; submit with {}/submit.sh",
        a.shards,
        valid.len(),
        minutes,
        mem_mb,
        dir.display(),
        dir.display()
    );
    Ok(())
}

fn set_executable(p: &Path) -> anyhow::Result<()> {
    use std::os::unix::fs::PermissionsExt;
    std::fs::set_permissions(p, std::fs::Permissions::from_mode(0o755))
        .with_context(|| format!("{}: cannot make executable", p.display()))
}

/// `s` as one word for the shell: as it is when it has only safe bytes, else
/// in single quotes.
fn shell_quote(s: &str) -> String {
    if !s.is_empty() && s.bytes().all(|b| b.is_ascii_alphanumeric() || b"/._-+=:,@".contains(&b)) {
        s.to_string()
    } else {
        format!("'{}'", s.replace('\'', "'\\''"))
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn quoting() {
        assert_eq!(super::shell_quote("/a/b-c.toml"), "/a/b-c.toml");
        assert_eq!(super::shell_quote("/a b/it's"), "'/a b/it'\\''s'");
    }
}
