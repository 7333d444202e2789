//! `peel merge` and `peel slurm`: running a sweep as shards on a cluster and combining them.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result};
use peel_figures::diagram;
use peel_sweep::shard::{self, MAX_SHARDS};
use peel_sweep::store::{self, POINTS_FILE, SUMMARY_FILE, SWEEP_FILE};
use peel_sweep::{SweepDefinition, SweepError};

use super::fake;
use super::submit::{refine_submit_text, submit, submit_script_text};
use crate::cli::{MergeArgs, SlurmArgs};
use crate::report::{fig_err, fmt_duration, point_label, sweep_err, usage, LabelStyle};

/// The directory of the generated scripts and the job logs, inside the results directory.
pub const SLURM_DIR: &str = "slurm";

pub fn merge(a: MergeArgs) -> Result<ExitCode> {
    let dir = a.dir;
    if !dir.is_dir() {
        return Err(usage(format!("{}: not a directory", dir.display())));
    }
    let report = peel_sweep::merge(&dir).map_err(sweep_err)?;
    eprintln!(
        "peel merge: {} ({} points, fingerprint {}) in {}",
        report.name,
        report.total,
        report.fingerprint,
        dir.display()
    );
    for s in &report.sources {
        eprintln!(
            "peel merge: {}{}: {}{}",
            s.path.display(),
            s.shard.map(|s| format!(" (shard {s})")).unwrap_or_default(),
            points(s.records),
            if s.torn {
                " (a torn last line skipped)"
            } else {
                ""
            }
        );
    }
    if report.shard_counts.len() > 1 {
        eprintln!(
            "peel merge: warning: shards of several partitions (N = {:?}); every point is \
             still matched exactly",
            report.shard_counts
        );
    }
    if report.duplicates > 0 {
        eprintln!(
            "peel merge: {} found more than once with the same result, kept once",
            points(report.duplicates)
        );
    }
    if !report.conflicts.is_empty() {
        for c in &report.conflicts {
            eprintln!(
                "peel merge: CONFLICT {}: different results in {} and {}",
                point_label(c.inertia, c.mass, c.velocity, LabelStyle::Exact),
                c.first.display(),
                c.second.display()
            );
        }
        eprintln!(
            "peel merge: {} with conflicting results; nothing written (remove the wrong \
             shard file and merge again)",
            points(report.conflicts.len())
        );
        return Ok(ExitCode::from(1));
    }
    let summary = report
        .summary
        .as_ref()
        .expect("a merge without conflicts writes a summary");
    let files = diagram::draw_dir(&dir).map_err(fig_err)?;
    eprintln!(
        "peel merge: {} of {} points in {}; wrote {}, {}, {}, {}, {}",
        summary.points,
        report.total,
        fmt_duration(summary.wall_s_run),
        dir.join(POINTS_FILE).display(),
        dir.join(SUMMARY_FILE).display(),
        files.svg.display(),
        files.png.display(),
        super::sweep::html_path(&files)
    );
    if !report.missing.is_empty() {
        eprintln!(
            "peel merge: MISSING {} of {} points:",
            report.missing.len(),
            report.total
        );
        for m in &report.missing {
            let at = match (m.shard, m.level) {
                (Some(s), Some(k)) => format!(" (shard {s}, level {k})"),
                (Some(s), None) => format!(" (shard {s})"),
                (None, Some(k)) => format!(" (level {k})"),
                (None, None) => String::new(),
            };
            eprintln!(
                "peel merge:   {}{at}",
                point_label(m.inertia, m.mass, m.velocity, LabelStyle::Exact),
            );
        }
        for s in &report.absent_shards {
            eprintln!(
                "peel merge: shard {s} has not started (no {} in {})",
                s.points_file(),
                dir.display()
            );
        }
        let rerun = report.shards_to_rerun();
        let level = report.missing.iter().find_map(|m| m.level);
        if let (false, Some(k)) = (rerun.is_empty(), level) {
            let script = dir.join(SLURM_DIR).join("submit.sh");
            eprintln!(
                "peel merge: level {k} is incomplete: rerun its shards {} (`peel sweep FILE \
                 --shard I/N --level {k} --out {}`), then the later levels{}, and merge again",
                rerun
                    .iter()
                    .map(|s| s.to_string())
                    .collect::<Vec<_>>()
                    .join(", "),
                dir.display(),
                if script.exists() {
                    format!(" (or all of it: `bash {} {k}`)", script.display())
                } else {
                    String::new()
                }
            );
        } else if !rerun.is_empty() {
            let list: Vec<String> = rerun.iter().map(|s| s.to_string()).collect();
            let script = dir.join(SLURM_DIR).join("sweep.sbatch");
            let ids: Vec<String> = rerun.iter().map(|s| s.index.to_string()).collect();
            let one = match rerun.as_slice() {
                [s] => s.to_string(),
                _ => "I/N".to_string(),
            };
            eprintln!(
                "peel merge: rerun shard{} {} (`peel sweep FILE --shard {one} --out {}`{}), \
                 then merge again",
                if rerun.len() > 1 { "s" } else { "" },
                list.join(", "),
                dir.display(),
                if script.exists() {
                    format!(
                        ", or `sbatch --array={} {}`",
                        ids.join(","),
                        script.display()
                    )
                } else {
                    String::new()
                }
            );
        }
    }
    if let Some(r) = &report.refine {
        eprintln!("peel merge: {}", super::sweep::refine_note(r, None));
    }
    print!("{}", summary.table());
    Ok(if report.missing.is_empty() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

/// `"1 point"`, `"2 points"`.
fn points(n: usize) -> String {
    format!("{n} point{}", if n == 1 { "" } else { "s" })
}

/// `s` quoted for a POSIX shell.
fn sh_quote(s: &str) -> String {
    if !s.is_empty()
        && s.bytes()
            .all(|b| b.is_ascii_alphanumeric() || b"_./:=@+,-".contains(&b))
    {
        s.to_string()
    } else {
        format!("'{}'", s.replace('\'', r"'\''"))
    }
}

/// Paths and values go into `#SBATCH` lines, which sbatch splits on white space and where
/// `%` is a pattern: refuse what would be misread.
fn sbatch_safe(what: &str, s: &str) -> Result<()> {
    if s.is_empty()
        || s.chars().any(|c| {
            c.is_whitespace() || c.is_control() || matches!(c, '%' | '"' | '\'' | '\\' | '$' | '`')
        })
    {
        return Err(usage(format!(
            "{what} {s:?}: a value in an sbatch script may not be empty or contain white \
             space, quotes, %, $, ` or \\"
        )));
    }
    Ok(())
}

fn absolute(p: &Path) -> Result<PathBuf> {
    let abs = if p.is_absolute() {
        p.to_path_buf()
    } else {
        std::env::current_dir()
            .context("cannot read the working directory")?
            .join(p)
    };
    // Tidy `./` components; `..` is kept (the directory may not exist yet).
    Ok(abs.components().collect())
}

fn path_str(what: &str, p: &Path) -> Result<String> {
    let s = p
        .to_str()
        .ok_or_else(|| usage(format!("{what} {}: not valid UTF-8", p.display())))?;
    sbatch_safe(what, s)?;
    Ok(s.to_string())
}

/// The `#SBATCH` lines every job of the array shares.
fn common_options(a: &SlurmArgs, out: &mut String) {
    if let Some(p) = &a.partition {
        let _ = writeln!(out, "#SBATCH --partition={p}");
    }
    if let Some(t) = &a.time {
        let _ = writeln!(out, "#SBATCH --time={t}");
    }
    if let Some(acc) = &a.account {
        let _ = writeln!(out, "#SBATCH --account={acc}");
    }
    for o in &a.sbatch_option {
        let _ = writeln!(out, "#SBATCH {o}");
    }
}

pub fn slurm(a: SlurmArgs) -> Result<ExitCode> {
    let def = SweepDefinition::from_file(&a.file).map_err(sweep_err)?;
    let n = a.tasks;
    if n == 0 || n > MAX_SHARDS {
        return Err(usage(format!(
            "--tasks must be between 1 and {MAX_SHARDS}, got {n}"
        )));
    }
    // A refined sweep's later levels have more points than its grid.
    if n > def.len() && def.refine.is_none() {
        return Err(usage(format!(
            "--tasks {n}: the sweep has only {} points",
            def.len()
        )));
    }
    if a.cpus_per_task == 0 {
        return Err(usage("--cpus-per-task must be at least 1"));
    }
    for (what, v) in [
        ("--partition", &a.partition),
        ("--time", &a.time),
        ("--account", &a.account),
        ("--job-name", &a.job_name),
    ] {
        if let Some(v) = v {
            sbatch_safe(what, v)?;
        }
    }
    for o in &a.sbatch_option {
        if !o.starts_with('-') || o.contains('\n') {
            return Err(usage(format!(
                "--sbatch-option {o:?}: expected one sbatch option, e.g. --mem=4G"
            )));
        }
    }
    let def_path = std::fs::canonicalize(&a.file)
        .with_context(|| format!("cannot resolve {}", a.file.display()))?;
    let def_s = path_str("the definition", &def_path)?;
    let out_dir = absolute(&a.out.clone().unwrap_or_else(|| def.default_output()))?;
    let out_s = path_str("the output directory", &out_dir)?;
    let cwd = std::env::current_dir().context("cannot read the working directory")?;
    let cwd_s = path_str("the working directory", &cwd)?;
    let exe = std::env::current_exe()
        .and_then(std::fs::canonicalize)
        .context("cannot find the peel binary")?;
    let exe_s = exe
        .to_str()
        .ok_or_else(|| usage(format!("{}: not valid UTF-8", exe.display())))?
        .to_string();
    let job_name = a
        .job_name
        .clone()
        .unwrap_or_else(|| format!("peel-{}", def.name));

    // Refuse now what every task would refuse: another sweep, another partition.
    if out_dir.join(SWEEP_FILE).exists() {
        let sf = store::read_sweep_file(&out_dir).map_err(sweep_err)?;
        if sf.fingerprint != def.fingerprint() {
            return Err(sweep_err(SweepError::Changed {
                dir: out_dir,
                found: sf.fingerprint,
                expected: def.fingerprint(),
            }));
        }
    }
    let counts = shard::existing_shard_counts(&out_dir, &def).map_err(sweep_err)?;
    if let Some(other) = counts.iter().find(|&&c| c != n) {
        return Err(usage(format!(
            "{} holds shards of a {other}-way partition: use --tasks {other}, or another --out",
            out_dir.display()
        )));
    }

    let slurm_dir = out_dir.join(SLURM_DIR);
    std::fs::create_dir_all(&slurm_dir)
        .with_context(|| format!("cannot create {}", slurm_dir.display()))?;
    let logs = format!("{out_s}/{SLURM_DIR}");
    let sweep_script = slurm_dir.join("sweep.sbatch");
    let merge_script = slurm_dir.join("merge.sbatch");
    let submit_script = slurm_dir.join("submit.sh");
    let q = |p: &Path| sh_quote(&p.to_string_lossy());
    let fake = fake::of_flags(&a.fake)?
        .map(|f| fake::flags(&f))
        .unwrap_or_default();
    let last = n - 1;
    // A refined sweep runs one array per level, each after the one before has succeeded:
    // the script takes the level as its argument.
    let levels = def.refine.as_ref().map(|r| r.levels);
    let level_arg = match levels {
        Some(_) => " --level \"${1:?usage: sbatch sweep.sbatch LEVEL}\"",
        None => "",
    };

    let mut s = String::new();
    let _ = writeln!(s, "#!/bin/bash");
    match levels {
        None => {
            let _ = writeln!(
                s,
                "# Generated by `peel slurm` (peel {}): sweep {:?} ({} points, fingerprint {}) as an\n\
                 # array of {n} tasks; task I runs shard I/{n} (0-based) into {out_s}.\n\
                 # Submit the array and the merge with `bash {}`, or by hand:\n\
                 #   jid=$(sbatch --parsable {}) && sbatch --dependency=afterok:$jid {}\n\
                 # Rerun task I after a failure: sbatch --array=I {}; then peel merge {}",
                env!("CARGO_PKG_VERSION"),
                def.name,
                def.len(),
                def.fingerprint(),
                q(&submit_script),
                q(&sweep_script),
                q(&merge_script),
                q(&sweep_script),
                sh_quote(&out_s),
            );
        }
        Some(l) => {
            let _ = writeln!(
                s,
                "# Generated by `peel slurm` (peel {}): refined sweep {:?} ({} coarse points, levels\n\
                 # 0 to {l}, fingerprint {}), one array of {n} tasks per level: `sbatch {} K` runs\n\
                 # level K, task I its shard I/{n} (0-based), into {out_s}. Submit every level and the\n\
                 # merge with `bash {}` (`bash {} K` from level K on). Rerun task I of level K\n\
                 # after a failure: sbatch --array=I {} K; then the later levels and the merge.",
                env!("CARGO_PKG_VERSION"),
                def.name,
                def.len(),
                def.fingerprint(),
                q(&sweep_script),
                q(&submit_script),
                q(&submit_script),
                q(&sweep_script),
            );
        }
    }
    let _ = writeln!(s, "#SBATCH --job-name={job_name}");
    let _ = writeln!(s, "#SBATCH --array=0-{last}");
    let _ = writeln!(s, "#SBATCH --ntasks=1");
    let _ = writeln!(s, "#SBATCH --cpus-per-task={}", a.cpus_per_task);
    if levels.is_some() {
        let _ = writeln!(s, "#SBATCH --kill-on-invalid-dep=yes");
    }
    let _ = writeln!(s, "#SBATCH --chdir={cwd_s}");
    let _ = writeln!(s, "#SBATCH --output={logs}/sweep-%A_%a.out");
    let _ = writeln!(s, "#SBATCH --error={logs}/sweep-%A_%a.err");
    common_options(&a, &mut s);
    let _ = writeln!(s, "set -euo pipefail");
    let _ = writeln!(
        s,
        "exec {} sweep {} --out {} --quiet --threads \"${{SLURM_CPUS_PER_TASK:-{}}}\" \
         --shard \"${{SLURM_ARRAY_TASK_ID}}/{n}\"{level_arg}{fake}",
        sh_quote(&exe_s),
        sh_quote(&def_s),
        sh_quote(&out_s),
        a.cpus_per_task
    );

    let mut m = String::new();
    let _ = writeln!(m, "#!/bin/bash");
    let _ = writeln!(
        m,
        "# Generated by `peel slurm`: merges the {n} shards of {out_s}; submitted with\n\
         # --dependency=afterok:<array job id> (cancelled if a task fails: rerun it, then merge)."
    );
    let _ = writeln!(m, "#SBATCH --job-name={job_name}-merge");
    let _ = writeln!(m, "#SBATCH --ntasks=1");
    let _ = writeln!(m, "#SBATCH --cpus-per-task=1");
    let _ = writeln!(m, "#SBATCH --kill-on-invalid-dep=yes");
    let _ = writeln!(m, "#SBATCH --chdir={cwd_s}");
    let _ = writeln!(m, "#SBATCH --output={logs}/merge-%j.out");
    let _ = writeln!(m, "#SBATCH --error={logs}/merge-%j.err");
    common_options(&a, &mut m);
    let _ = writeln!(m, "set -euo pipefail");
    let _ = writeln!(m, "exec {} merge {}", sh_quote(&exe_s), sh_quote(&out_s));

    let sub = match levels {
        None => submit_script_text(n, &q(&sweep_script), &q(&merge_script)),
        Some(l) => refine_submit_text(n, l, &q(&sweep_script), &q(&merge_script)),
    };
    for (path, text) in [
        (&sweep_script, &s),
        (&merge_script, &m),
        (&submit_script, &sub),
    ] {
        write_executable(path, text)?;
    }
    let sizes = shard::shard_sizes(&def, n);
    let total_cost: f64 = sizes.values().map(|v| v.1).sum();
    let max_cost = sizes.values().map(|v| v.1).fold(0.0, f64::max);
    let counts: Vec<usize> = sizes.values().map(|v| v.0).collect();
    eprintln!(
        "peel slurm: {} ({} points) in {n} tasks of {}..{} points (largest expected cost {:.0}% \
         of the total, ideal {:.0}%), logs in {logs}",
        def.name,
        def.len(),
        counts.iter().min().unwrap_or(&0),
        counts.iter().max().unwrap_or(&0),
        100.0 * max_cost / total_cost.max(f64::MIN_POSITIVE),
        100.0 / n as f64
    );
    println!("sweep script: {}", sweep_script.display());
    println!("merge script: {}", merge_script.display());
    println!("submit script: {}", submit_script.display());
    if !a.submit {
        eprintln!(
            "peel slurm: submit with `bash {}` (or rerun with --submit)",
            submit_script.display()
        );
        return Ok(ExitCode::SUCCESS);
    }
    let sweep_s = sweep_script.to_string_lossy().into_owned();
    let merge_s = merge_script.to_string_lossy().into_owned();
    submit(levels, last, &sweep_s, &merge_s)?;
    Ok(ExitCode::SUCCESS)
}

fn write_executable(path: &Path, text: &str) -> Result<()> {
    std::fs::write(path, text).with_context(|| format!("cannot write {}", path.display()))?;
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(path, std::fs::Permissions::from_mode(0o755))
            .with_context(|| format!("cannot make {} executable", path.display()))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quoting() {
        assert_eq!(sh_quote("/a/b-c_d.json"), "/a/b-c_d.json");
        assert_eq!(sh_quote("it's"), r"'it'\''s'");
        assert_eq!(sh_quote(""), "''");
        assert!(sbatch_safe("x", "/a b").is_err());
        assert!(sbatch_safe("x", "/a%b").is_err());
        assert!(sbatch_safe("x", "1-00:00:00").is_ok());
    }
}
