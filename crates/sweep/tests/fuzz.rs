//! The readers of the input files (sweep definitions, classifier settings) and of the
//! results directory (points files, shard files, `sweep.json`), fed arbitrary bytes and
//! mutated valid files: they never panic, and every error is one line that names the file
//! (and the field, for a definition or settings file that is valid JSON) and is the user's
//! to fix ([`SweepError::is_usage`], exit code 2 in the front end).

use std::fs;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::OnceLock;

use peel_model::Params;
use peel_sweep::store::{read_points, read_sweep_file};
use peel_sweep::testing::ignoring_seed;
use peel_sweep::{
    merge, shard, Class, ClassifierSettings, ClassifyError, PointResult, Progress, RunOptions,
    Runner, Shard, SweepDefinition, SweepError,
};
use proptest::prelude::*;
use serde_json::Value;

/// 2 × 2 × 2 points.
const DEF: &str = r#"{"name": "fuzz", "axes": {"inertia": [1e-3, 1e-2],
    "mass": {"log": {"from": 1e-2, "to": 0.1, "count": 2}}, "velocity": [1, 6]}}"#;

/// Values put in place of a node of a valid file.
const REPLACEMENTS: &[&str] = &[
    "null",
    "true",
    "0",
    "-1",
    "1",
    "0.5",
    "1e308",
    "1e999",
    "18446744073709551616",
    "100001",
    "\"\"",
    "\"x\"",
    "\"../up\"",
    "[]",
    "[1, 1]",
    "{}",
    "{\"log\": {}}",
    "{\"kind\": \"solver\", \"message\": \"m\"}",
    "{\"kind\": \"nope\", \"message\": \"m\"}",
];

/// An edit of the JSON tree of a valid file: node `at` (pre-order, modulo the node count).
#[derive(Debug, Clone)]
enum Edit {
    Replace { at: u32, with: usize },
    Remove { at: u32 },
    AddUnknownKey { at: u32 },
}

/// An edit of the bytes, after the tree edits: position modulo the length.
#[derive(Debug, Clone)]
enum ByteEdit {
    Set(u32, u8),
    Insert(u32, u8),
    Delete(u32),
    Truncate(u32),
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        3 => (any::<u32>(), 0..REPLACEMENTS.len()).prop_map(|(at, with)| Edit::Replace { at, with }),
        1 => any::<u32>().prop_map(|at| Edit::Remove { at }),
        1 => any::<u32>().prop_map(|at| Edit::AddUnknownKey { at }),
    ]
}

/// Mostly printable ASCII: a byte above 0x7f makes most files invalid UTF-8, which stops
/// every reader at its first step.
fn byte() -> impl Strategy<Value = u8> {
    prop_oneof![4 => 0x20u8..0x7f, 1 => any::<u8>()]
}

fn byte_edit() -> impl Strategy<Value = ByteEdit> {
    prop_oneof![
        (any::<u32>(), byte()).prop_map(|(p, b)| ByteEdit::Set(p, b)),
        (any::<u32>(), byte()).prop_map(|(p, b)| ByteEdit::Insert(p, b)),
        any::<u32>().prop_map(ByteEdit::Delete),
        any::<u32>().prop_map(ByteEdit::Truncate),
    ]
}

/// Arbitrary bytes, or one of `valid` (JSON, or JSON lines) with a few tree and byte edits.
fn input(valid: Vec<String>) -> impl Strategy<Value = Vec<u8>> {
    let n = valid.len();
    let mutated = (
        0..n,
        prop::collection::vec(edit(), 0..4),
        prop::collection::vec(byte_edit(), 0..3),
    )
        .prop_map(move |(i, edits, bytes)| mutate(&valid[i], &edits, &bytes));
    prop_oneof![1 => prop::collection::vec(any::<u8>(), 0..400), 4 => mutated]
}

/// Calls `f` on every node of `v`, pre-order.
fn visit(v: &mut Value, f: &mut dyn FnMut(&mut Value)) {
    f(v);
    match v {
        Value::Array(a) => a.iter_mut().for_each(|x| visit(x, f)),
        Value::Object(m) => m.values_mut().for_each(|x| visit(x, f)),
        _ => {}
    }
}

/// Stands for `REPLACEMENTS[i]` in the tree until it is written out.
fn placeholder(i: usize) -> String {
    format!("@@replacement-{i}@@")
}

/// Marks a node for removal from its parent.
const REMOVED: &str = "\u{0}removed";

fn sweep_removed(v: &mut Value) {
    match v {
        Value::Array(a) => {
            a.retain(|x| x.as_str() != Some(REMOVED));
            a.iter_mut().for_each(sweep_removed);
        }
        Value::Object(m) => {
            m.retain(|_, x| x.as_str() != Some(REMOVED));
            m.values_mut().for_each(sweep_removed);
        }
        _ => {}
    }
}

fn apply(v: &mut Value, e: &Edit) {
    let mut count = 0u32;
    visit(v, &mut |_| count += 1);
    let at = match e {
        Edit::Replace { at, .. } | Edit::Remove { at } | Edit::AddUnknownKey { at } => at % count,
    };
    let mut k = 0u32;
    visit(v, &mut |x| {
        if k == at {
            match e {
                Edit::Replace { with, .. } => *x = Value::String(placeholder(*with)),
                Edit::Remove { .. } => *x = Value::String(REMOVED.into()),
                Edit::AddUnknownKey { .. } => match x {
                    Value::Object(m) => {
                        m.insert("zz_unknown".into(), Value::from(1));
                    }
                    _ => *x = serde_json::json!({"zz_unknown": 1}),
                },
            }
        }
        k += 1;
    });
    sweep_removed(v);
}

/// `text` (JSON, or JSON lines, edited as one list of lines) with `edits`, then `bytes`.
fn mutate(text: &str, edits: &[Edit], bytes: &[ByteEdit]) -> Vec<u8> {
    // JSON lines: several lines, each a whole value (a pretty-printed file's first is not).
    let first = text.lines().next().unwrap_or("");
    let jsonl = text.lines().count() > 1 && serde_json::from_str::<Value>(first).is_ok();
    let mut v = if jsonl {
        Value::Array(
            text.lines()
                .map(|l| serde_json::from_str(l).unwrap())
                .collect(),
        )
    } else {
        serde_json::from_str(text).unwrap()
    };
    for e in edits {
        apply(&mut v, e);
    }
    let mut out = match (&v, jsonl) {
        (Value::Array(a), true) => a.iter().map(|x| format!("{x}\n")).collect::<String>(),
        _ => serde_json::to_string_pretty(&v).unwrap(),
    };
    // The replacements go in as text: some (1e999) are no serde_json value.
    for (i, r) in REPLACEMENTS.iter().enumerate() {
        out = out.replace(&format!("\"{}\"", placeholder(i)), r);
    }
    let mut out = out.into_bytes();
    for b in bytes {
        let at = |p: u32, extra: usize| p as usize % (out.len() + extra).max(1);
        match *b {
            ByteEdit::Set(p, x) if !out.is_empty() => {
                let i = at(p, 0);
                out[i] = x;
            }
            ByteEdit::Insert(p, x) => {
                let i = at(p, 1);
                out.insert(i, x);
            }
            ByteEdit::Delete(p) if !out.is_empty() => {
                let i = at(p, 0);
                out.remove(i);
            }
            ByteEdit::Truncate(p) => {
                let i = at(p, 1);
                out.truncate(i);
            }
            _ => {}
        }
    }
    out
}

/// The error is one line naming one of `names`, and the user's to fix; a `Field` error
/// names its field.
fn check(e: &SweepError, names: &[&Path]) -> Result<(), TestCaseError> {
    let msg = e.to_string();
    prop_assert!(
        names.iter().any(|p| msg.contains(&*p.to_string_lossy())),
        "{msg}: names none of {names:?}"
    );
    prop_assert_eq!(msg.lines().count(), 1, "{}", msg);
    prop_assert!(e.is_usage(), "{msg}");
    if let SweepError::Field { field, .. } = e {
        prop_assert!(!field.is_empty(), "{msg}");
    }
    Ok(())
}

/// For a definition or settings file: valid JSON that is refused is refused by field.
fn check_by_field(e: &SweepError, bytes: &[u8], path: &Path) -> Result<(), TestCaseError> {
    check(e, &[path])?;
    if serde_json::from_slice::<Value>(bytes).is_ok() {
        prop_assert!(matches!(e, SweepError::Field { .. }), "{e}");
    }
    Ok(())
}

/// A fresh directory for one case.
fn case_dir(test: &str) -> PathBuf {
    static N: AtomicUsize = AtomicUsize::new(0);
    let d = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("sweep-fuzz")
        .join(format!("{test}-{}", N.fetch_add(1, Ordering::Relaxed)));
    let _ = fs::remove_dir_all(&d);
    fs::create_dir_all(&d).unwrap();
    d
}

fn fake(p: &Params) -> PointResult {
    let mut r = peel_sweep::runner::failed_record(
        p,
        &ClassifierSettings::default(),
        ClassifyError::NoCrossing { t: 1.5 },
    );
    if p.velocity < 5.0 {
        r.class = Class::Periodic;
        r.error = None;
        r.exponents = vec![0.0, -p.mass];
        r.stderr = vec![0.0, 0.0];
        r.period = Some(1.0 / p.velocity);
    }
    r
}

fn quiet(_: &Progress<'_>) {}

fn opts(dir: &Path, shard: Option<Shard>) -> RunOptions {
    RunOptions {
        out_dir: dir.to_path_buf(),
        threads: 1,
        force_new: false,
        shard,
        level: None,
    }
}

fn def() -> SweepDefinition {
    SweepDefinition::from_json_str(DEF, "fuzz.json").unwrap()
}

/// The valid files the mutations start from: a finished sweep and a sweep in two shards.
struct Valid {
    single: PathBuf,
    sharded: PathBuf,
}

fn valid() -> &'static Valid {
    static V: OnceLock<Valid> = OnceLock::new();
    V.get_or_init(|| {
        let base = Path::new(env!("CARGO_TARGET_TMPDIR")).join("sweep-fuzz-valid");
        let _ = fs::remove_dir_all(&base);
        let (single, sharded) = (base.join("single"), base.join("sharded"));
        Runner::new(&def(), opts(&single, None))
            .classifier(&ignoring_seed(fake))
            .progress(quiet)
            .run()
            .unwrap();
        for i in 0..2 {
            let s = Some(Shard::new(i, 2).unwrap());
            Runner::new(&def(), opts(&sharded, s))
                .classifier(&ignoring_seed(fake))
                .progress(quiet)
                .run()
                .unwrap();
        }
        Valid { single, sharded }
    })
}

fn text(path: PathBuf) -> String {
    fs::read_to_string(path).unwrap()
}

/// A copy of the files of `from` in a fresh case directory.
fn copy_dir(from: &Path, test: &str) -> PathBuf {
    let d = case_dir(test);
    for e in fs::read_dir(from).unwrap() {
        let e = e.unwrap();
        fs::copy(e.path(), d.join(e.file_name())).unwrap();
    }
    d
}

fn sweeps() -> Vec<String> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../sweeps");
    let mut v: Vec<String> = ["quick.json", "paper-fig5.json", "overnight.json"]
        .iter()
        .map(|f| text(dir.join(f)))
        .collect();
    v.push(DEF.to_string());
    v.push(
        r#"{"name": "x", "axes": {"inertia": [1e-3], "mass": [0.1], "velocity": {"linear":
            {"from": 1, "to": 4, "count": 4}}}, "classifier": {"rtol": 1e-9}, "output": "o"}"#
            .into(),
    );
    v
}

fn settings_files() -> Vec<String> {
    vec![
        serde_json::to_string_pretty(&ClassifierSettings::default()).unwrap(),
        r#"{"rtol": 1e-9, "k": 3, "lyap_max_s": 100}"#.into(),
        "{}".into(),
    ]
}

/// The finished points file, and the same with the error as a bare string (older files).
fn points_files() -> Vec<String> {
    let new = text(valid().single.join("points.jsonl"));
    let old = new
        .lines()
        .map(|l| {
            let mut v: Value = serde_json::from_str(l).unwrap();
            if let Some(m) = v["error"].get("message").cloned() {
                v["error"] = m;
            }
            format!("{v}\n")
        })
        .collect();
    vec![new, old]
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 256,
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn definitions(bytes in input(sweeps())) {
        let path = case_dir("def").join("def.json");
        fs::write(&path, &bytes).unwrap();
        match SweepDefinition::from_file(&path) {
            Ok(d) => {
                prop_assert!(!d.fingerprint().is_empty());
                if d.len() <= 100_000 {
                    prop_assert_eq!(d.points().len(), d.len());
                }
            }
            Err(e) => check_by_field(&e, &bytes, &path)?,
        }
    }

    #[test]
    fn settings(bytes in input(settings_files())) {
        let path = case_dir("settings").join("settings.json");
        fs::write(&path, &bytes).unwrap();
        if let Err(e) = ClassifierSettings::from_file(&path) {
            check_by_field(&e, &bytes, &path)?;
        }
    }

    #[test]
    fn points_files_read_and_resume(bytes in input(points_files())) {
        let dir = copy_dir(&valid().single, "points");
        let path = dir.join("points.jsonl");
        fs::write(&path, &bytes).unwrap();
        if let Err(e) = read_points(&path) {
            check(&e, &[&path])?;
        }
        if let Err(e) = Runner::new(&def(), opts(&dir, None)).classifier(&ignoring_seed(fake)).progress(quiet).run() {
            check(&e, &[&path])?;
        }
    }

    #[test]
    fn shard_files_merge_and_claim(bytes in input(vec![text(valid().sharded.join("shard.0.json"))])) {
        let dir = copy_dir(&valid().sharded, "shard");
        let meta = dir.join("shard.0.json");
        let names = [meta.as_path(), &dir.join("points.0.jsonl")];
        fs::write(&meta, &bytes).unwrap();
        if let Err(e) = shard::existing_shard_counts(&dir, &def()) {
            check(&e, &names)?;
        }
        if let Err(e) = Runner::new(&def(), opts(&dir, Some(Shard::new(0, 2).unwrap()))).classifier(&ignoring_seed(fake)).progress(quiet).run() {
            check(&e, &names)?;
        }
        if let Err(e) = merge(&dir) {
            check(&e, &names)?;
        }
    }

    #[test]
    fn sweep_files_read_merge_and_resume(bytes in input(vec![text(valid().sharded.join("sweep.json"))])) {
        let dir = copy_dir(&valid().sharded, "sweep");
        let path = dir.join("sweep.json");
        fs::write(&path, &bytes).unwrap();
        if let Err(e) = read_sweep_file(&dir) {
            check(&e, &[&path])?;
        }
        if let Err(e) = merge(&dir) {
            check(&e, &[&path])?;
        }
        // A run into the directory names it (a different or unreadable sweep.json).
        if let Err(e) = Runner::new(&def(), opts(&dir, None)).classifier(&ignoring_seed(fake)).progress(quiet).run() {
            check(&e, &[&path, &dir])?;
        }
    }
}
