//! The numbers the docs quote about committed results agree with the results:
//! `peel report --check` on the repository's docs, and a stale block caught.

use std::fs;
use std::path::Path;

mod common;
use common::{cmd, stderr, stdout};

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// Every generated block of README.md, BENCHMARKS.md, REPRODUCTION.md and docs/ is what
/// `peel report` makes of the committed results; after recomputing results, run
/// `peel report` and commit the docs with them.
#[test]
fn committed_blocks_agree_with_their_results() {
    let o = cmd(&["report", "--check"])
        .current_dir(root())
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "the docs disagree with the results (run `peel report` to rewrite them):\n{}{}",
        stdout(&o),
        stderr(&o)
    );
    assert!(stderr(&o).contains(" 0 differ"), "{}", stderr(&o));
}

/// A block whose text is not the generator's is reported with a diff and exit code 1, and
/// `peel report` rewrites it to what `--check` then accepts.
#[test]
fn a_stale_block_fails_the_check_and_is_rewritten() {
    let dir = common::tmp_dir("report", "stale");
    let results = root().join("results");
    let doc = dir.join("doc.md");
    fs::write(
        &doc,
        "# Doc\n\nThe grid: <!-- report:census:paper-fig5 -->3 points<!-- report:end -->.\n\n\
         <!-- report:slowest:paper-fig5 -->\n| stale |\n<!-- report:end -->\n",
    )
    .unwrap();
    let args = |check: bool| {
        let mut a = vec!["report", "--results", results.to_str().unwrap()];
        if check {
            a.push("--check");
        }
        a.push(doc.to_str().unwrap());
        a.into_iter().map(String::from).collect::<Vec<_>>()
    };
    let run = |check: bool| {
        let a = args(check);
        let a: Vec<&str> = a.iter().map(String::as_str).collect();
        cmd(&a).output().unwrap()
    };
    let o = run(true);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let diff = stdout(&o);
    assert!(diff.contains("report:census:paper-fig5"), "{diff}");
    assert!(diff.contains("-3 points"), "{diff}");
    assert!(diff.contains("-| stale |"), "{diff}");
    assert!(fs::read_to_string(&doc).unwrap().contains("3 points"));

    let o = run(false);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = fs::read_to_string(&doc).unwrap();
    assert!(!text.contains("3 points<"), "{text}");
    assert!(text.contains(" points: "), "{text}");
    assert!(text.contains("| (I, m, V) | class |"), "{text}");
    let o = run(true);
    assert!(o.status.success(), "{}{}", stdout(&o), stderr(&o));
    assert_eq!(fs::read_to_string(&doc).unwrap(), text);
}

/// A marker without its end stops the command with exit code 2, naming file and line.
#[test]
fn an_unmatched_marker_is_a_usage_error() {
    let dir = common::tmp_dir("report", "unmatched");
    let doc = dir.join("doc.md");
    fs::write(&doc, "a\nb\n<!-- report:classes:paper-fig5 -->\nc\n").unwrap();
    let o = cmd(&["report", "--check", doc.to_str().unwrap()])
        .current_dir(root())
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(e.contains(&format!("{}:3:", doc.display())), "{e}");
}

/// `compare:<a>:<b>` on two directories made from three points of the committed grid, the
/// second with one class changed and every point's accepted steps doubled: the changed point
/// in a table, two of three the same, the step ratio 2×; and `attractors:<dir>` lists the
/// points with more than one attractor, or says there are none.
#[test]
fn compare_names_the_points_that_differ_and_the_cost_ratio() {
    let root_dir = common::tmp_dir("report", "compare");
    let lines: Vec<serde_json::Value> =
        fs::read_to_string(root().join("results/paper-fig5/points.jsonl"))
            .unwrap()
            .lines()
            .filter(|l| !l.contains("\"multistable\""))
            .take(3)
            .map(|l| serde_json::from_str(l).unwrap())
            .collect();
    let write = |name: &str, points: &[serde_json::Value]| {
        let d = root_dir.join(name);
        fs::create_dir_all(&d).unwrap();
        let text: Vec<String> = points.iter().map(|p| p.to_string()).collect();
        fs::write(d.join("points.jsonl"), text.join("\n") + "\n").unwrap();
    };
    write("a", &lines);
    let mut b = lines.clone();
    b[1]["class"] = "chaotic".into();
    for p in &mut b {
        let n = p["stats"]["n_accepted"].as_u64().unwrap();
        p["stats"]["n_accepted"] = (2 * n).into();
    }
    write("b", &b);
    let doc = root_dir.join("doc.md");
    fs::write(
        &doc,
        "<!-- report:compare:a:b -->\n<!-- report:end -->\n\n\
         <!-- report:attractors:a -->\n<!-- report:end -->\n",
    )
    .unwrap();
    let o = cmd(&[
        "report",
        "--results",
        root_dir.to_str().unwrap(),
        doc.to_str().unwrap(),
    ])
    .output()
    .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let text = fs::read_to_string(&doc).unwrap();
    assert!(
        text.contains("| (I, m, V) | a | b | steps a | steps b |"),
        "{text}"
    );
    let changed = lines[1]["class"].as_str().unwrap();
    assert!(text.contains(&format!("| {changed} | chaotic |")), "{text}");
    assert!(
        text.contains("3 points in both, 2 with the same class."),
        "{text}"
    );
    assert!(text.contains("accepted steps 2.00×"), "{text}");
    assert!(
        text.contains("median per point 2.00×), point walls 1.00×"),
        "{text}"
    );
    assert!(
        text.contains("No point has more than one attractor."),
        "{text}"
    );
}
