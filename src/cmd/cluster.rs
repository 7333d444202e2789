//! `peel merge` and `peel slurm`: running a sweep as shards on a cluster and combining them.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result};
use peel_figures::diagram;
use peel_sweep::shard::{self, MAX_SHARDS};
use peel_sweep::store::{self, POINTS_FILE, SUMMARY_FILE, SWEEP_FILE};
use peel_sweep::{MergeReport, Shard, SweepDefinition, SweepError};

use super::fake;
use super::slurm_script::Scripts;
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
    print_sources(&report);
    if !report.conflicts.is_empty() {
        print_conflicts(&report);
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
        print_missing(&report, &dir);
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

/// Each file merged, the partitions and the duplicates.
fn print_sources(report: &MergeReport) {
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
}

/// The points whose results differ between files, for which nothing was written.
fn print_conflicts(report: &MergeReport) {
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
}

/// The points no file has, the shards not started, and what to rerun.
fn print_missing(report: &MergeReport, dir: &Path) {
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
        print_rerun(&rerun, dir);
    }
}

/// How to rerun the shards of a grid that left points missing.
fn print_rerun(rerun: &[Shard], dir: &Path) {
    let list: Vec<String> = rerun.iter().map(|s| s.to_string()).collect();
    let script = dir.join(SLURM_DIR).join("sweep.sbatch");
    let ids: Vec<String> = rerun.iter().map(|s| s.index.to_string()).collect();
    let one = match rerun {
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
fn common_options(a: &SlurmArgs) -> String {
    let mut out = String::new();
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
    out
}

pub fn slurm(a: SlurmArgs) -> Result<ExitCode> {
    let def = SweepDefinition::from_file(&a.file).map_err(sweep_err)?;
    check_slurm_args(&a, &def)?;
    let paths = Paths::resolve(&a, &def)?;
    refuse_other_runs(&paths.out_dir, &def, a.tasks)?;
    let files = write_scripts(&a, &def, &paths)?;
    let n = a.tasks;
    let sizes = shard::shard_sizes(&def, n);
    let total_cost: f64 = sizes.values().map(|v| v.1).sum();
    let max_cost = sizes.values().map(|v| v.1).fold(0.0, f64::max);
    let counts: Vec<usize> = sizes.values().map(|v| v.0).collect();
    eprintln!(
        "peel slurm: {} ({} points) in {n} tasks of {}..{} points (largest expected cost {:.0}% \
         of the total, ideal {:.0}%), logs in {}",
        def.name,
        def.len(),
        counts.iter().min().unwrap_or(&0),
        counts.iter().max().unwrap_or(&0),
        100.0 * max_cost / total_cost.max(f64::MIN_POSITIVE),
        100.0 / n as f64,
        paths.logs
    );
    println!("sweep script: {}", files.sweep.display());
    println!("merge script: {}", files.merge.display());
    println!("submit script: {}", files.submit.display());
    if !a.submit {
        eprintln!(
            "peel slurm: submit with `bash {}` (or rerun with --submit)",
            files.submit.display()
        );
        return Ok(ExitCode::SUCCESS);
    }
    let sweep_s = files.sweep.to_string_lossy().into_owned();
    let merge_s = files.merge.to_string_lossy().into_owned();
    let levels = def.refine.as_ref().map(|r| r.levels);
    submit(levels, n - 1, &sweep_s, &merge_s)?;
    Ok(ExitCode::SUCCESS)
}

/// The flags every task would refuse, refused before any script is written.
fn check_slurm_args(a: &SlurmArgs, def: &SweepDefinition) -> Result<()> {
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
    Ok(())
}

/// The absolute paths the scripts name, checked for `#SBATCH` lines.
struct Paths {
    def_s: String,
    out_dir: PathBuf,
    out_s: String,
    cwd_s: String,
    exe_s: String,
    /// The directory of the job logs, `<out>/slurm`.
    logs: String,
}

impl Paths {
    fn resolve(a: &SlurmArgs, def: &SweepDefinition) -> Result<Paths> {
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
        let logs = format!("{out_s}/{SLURM_DIR}");
        Ok(Paths {
            def_s,
            out_dir,
            out_s,
            cwd_s,
            exe_s,
            logs,
        })
    }
}

/// Refuses now what every task would refuse: another sweep, another partition.
fn refuse_other_runs(out_dir: &Path, def: &SweepDefinition, n: usize) -> Result<()> {
    if out_dir.join(SWEEP_FILE).exists() {
        let sf = store::read_sweep_file(out_dir).map_err(sweep_err)?;
        if sf.fingerprint != def.fingerprint() {
            return Err(sweep_err(SweepError::Changed {
                dir: out_dir.to_path_buf(),
                found: sf.fingerprint,
                expected: def.fingerprint(),
            }));
        }
    }
    let counts = shard::existing_shard_counts(out_dir, def).map_err(sweep_err)?;
    if let Some(other) = counts.iter().find(|&&c| c != n) {
        return Err(usage(format!(
            "{} holds shards of a {other}-way partition: use --tasks {other}, or another --out",
            out_dir.display()
        )));
    }
    Ok(())
}

/// The three scripts of a run, in `<out>/slurm`.
struct ScriptFiles {
    sweep: PathBuf,
    merge: PathBuf,
    submit: PathBuf,
}

fn write_scripts(a: &SlurmArgs, def: &SweepDefinition, p: &Paths) -> Result<ScriptFiles> {
    let slurm_dir = p.out_dir.join(SLURM_DIR);
    std::fs::create_dir_all(&slurm_dir)
        .with_context(|| format!("cannot create {}", slurm_dir.display()))?;
    let files = ScriptFiles {
        sweep: slurm_dir.join("sweep.sbatch"),
        merge: slurm_dir.join("merge.sbatch"),
        submit: slurm_dir.join("submit.sh"),
    };
    let q = |p: &Path| sh_quote(&p.to_string_lossy());
    let fake = fake::of_flags(&a.fake)?
        .map(|f| fake::flags(&f))
        .unwrap_or_default();
    let job_name = a
        .job_name
        .clone()
        .unwrap_or_else(|| format!("peel-{}", def.name));
    let (n, levels) = (a.tasks, def.refine.as_ref().map(|r| r.levels));
    let (sweep_q, merge_q, submit_q) = (q(&files.sweep), q(&files.merge), q(&files.submit));
    let fingerprint = def.fingerprint();
    let common = common_options(a);
    let (exe_q, def_q, out_q) = (sh_quote(&p.exe_s), sh_quote(&p.def_s), sh_quote(&p.out_s));
    let scripts = Scripts {
        name: &def.name,
        points: def.len(),
        fingerprint: &fingerprint,
        levels,
        tasks: n,
        cpus_per_task: a.cpus_per_task,
        job_name: &job_name,
        common: &common,
        cwd: &p.cwd_s,
        out: &p.out_s,
        logs: &p.logs,
        exe_q: &exe_q,
        def_q: &def_q,
        out_q: &out_q,
        sweep_q: &sweep_q,
        merge_q: &merge_q,
        submit_q: &submit_q,
        fake: &fake,
    };
    let sub = match levels {
        None => submit_script_text(n, &sweep_q, &merge_q),
        Some(l) => refine_submit_text(n, l, &sweep_q, &merge_q),
    };
    write_executable(&files.sweep, &scripts.sweep())?;
    write_executable(&files.merge, &scripts.merge())?;
    write_executable(&files.submit, &sub)?;
    Ok(files)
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
