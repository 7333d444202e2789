//! GNU parallel as the scheduler-free backend (the recipe of docs/cluster.md): the shards of the
//! quick sweep run under `parallel`, on the local cores (`-j 2`) and on the sshlogin `:`
//! (`-S 2/:`, this machine addressed as a host, which exercises parallel's remote path
//! without ssh), then `peel merge`; the merged `points.jsonl` must be the single-machine
//! run's, point for point (`wall_s` aside), with the real classifier.
//!
//! Built only with the feature `parallel-test`: `bash tests/parallel/ci.sh` installs GNU
//! parallel and runs it.

mod common;

use std::path::Path;
use std::process::Command;

use common::{lines_without_timing, peel, stderr, tmp_dir, PEEL};

const DEF: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/sweeps/quick.json");
const SHARDS: usize = 4;

fn under_parallel(hosts: &[&str], out: &Path) {
    let seq: Vec<String> = (0..SHARDS).map(|i| i.to_string()).collect();
    let o = Command::new("parallel")
        .arg("--will-cite")
        .arg("--halt")
        .arg("now,fail=1")
        .args(hosts)
        .arg(format!(
            "{PEEL} sweep {DEF} --shard {{}}/{SHARDS} --out {} --threads 1 --quiet",
            out.display()
        ))
        .arg(":::")
        .args(&seq)
        .env_remove("SLURM_ARRAY_TASK_ID")
        .env_remove("SLURM_ARRAY_TASK_COUNT")
        .output()
        .expect("GNU parallel on PATH (tests/parallel/ci.sh installs it)");
    assert!(
        o.status.success(),
        "parallel {hosts:?}: {}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    for i in 0..SHARDS {
        assert!(out.join(format!("points.{i}.jsonl")).exists(), "shard {i}");
    }
    let m = peel(&["merge", out.to_str().unwrap()]);
    assert_eq!(m.status.code(), Some(0), "{}", stderr(&m));
    assert!(out.join("points.parquet").exists() && out.join("summary.json").exists());
}

#[test]
fn shards_under_gnu_parallel_merge_to_the_single_machine_run() {
    let v = Command::new("parallel").arg("--version").output().unwrap();
    assert!(String::from_utf8_lossy(&v.stdout).contains("GNU parallel"));
    let single = tmp_dir("parallel", "single");
    let o = peel(&[
        "sweep",
        DEF,
        "--out",
        single.to_str().unwrap(),
        "--threads",
        "2",
        "-q",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let expected = lines_without_timing(&single.join("points.jsonl"));
    assert_eq!(expected.len(), 6);
    for (name, hosts) in [
        ("local", &["-j", "2"][..]),
        ("sshlogin", &["-S", "2/:"][..]),
    ] {
        let out = tmp_dir("parallel", name);
        under_parallel(hosts, &out);
        assert_eq!(
            lines_without_timing(&out.join("points.jsonl")),
            expected,
            "{name}: merged points differ from the single-machine run"
        );
    }
}
