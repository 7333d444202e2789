//! The numbers the docs quote about committed results agree with the results:
//! `peel report --check` on the repository's docs, and a stale block caught. And every
//! relative link of the docs resolves to a file of the repository.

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
    let (ok, text, err) = report_on(
        &root_dir,
        "<!-- report:compare:a:b -->\n<!-- report:end -->\n\n\
         <!-- report:attractors:a -->\n<!-- report:end -->\n",
    );
    assert!(ok, "{err}");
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

/// `peel report --results ROOT` on a scratch doc holding `body`: whether it succeeded, the
/// doc as rewritten, and stderr.
fn report_on(root_dir: &Path, body: &str) -> (bool, String, String) {
    let doc = root_dir.join("doc.md");
    fs::write(&doc, body).unwrap();
    let o = cmd(&[
        "report",
        "--results",
        root_dir.to_str().unwrap(),
        doc.to_str().unwrap(),
    ])
    .output()
    .unwrap();
    (
        o.status.success(),
        fs::read_to_string(&doc).unwrap(),
        stderr(&o),
    )
}

/// `census-from` counts per point the attractor one start reached, and `where` lists the
/// points of a class; a start that no point ran and a class that no point has are errors.
#[test]
fn census_from_reads_one_start_and_where_lists_a_class() {
    let root_dir = common::tmp_dir("report", "census-from");
    let mut points: Vec<serde_json::Value> =
        fs::read_to_string(root().join("results/paper-fig5/points.jsonl"))
            .unwrap()
            .lines()
            .filter(|l| l.contains("\"class\":\"periodic\""))
            .take(2)
            .map(|l| serde_json::from_str(l).unwrap())
            .collect();
    // The second point becomes multistable: the `stick` start reached a chaotic attractor.
    let mut other = points[1]["attractors"][0].clone();
    other["class"] = "chaotic".into();
    other["starts"] = serde_json::json!(["stick"]);
    points[1]["attractors"][0]["starts"] = serde_json::json!(["fixed_point", "slip"]);
    points[1]["attractors"].as_array_mut().unwrap().push(other);
    points[1]["class"] = "multistable".into();
    let d = root_dir.join("g");
    fs::create_dir_all(&d).unwrap();
    let text: Vec<String> = points.iter().map(|p| p.to_string()).collect();
    fs::write(d.join("points.jsonl"), text.join("\n") + "\n").unwrap();
    let run = |body: &str| report_on(&root_dir, body);
    let (ok, text, err) = run(
        "a <!-- report:census-from:g:fixed_point --><!-- report:end -->, \
         b <!-- report:census-from:g:stick --><!-- report:end -->, \
         c <!-- report:where:g:multistable --><!-- report:end -->\n",
    );
    assert!(ok, "{err}");
    assert!(
        text.contains("2 points from the `fixed_point` start: 2 periodic"),
        "{text}"
    );
    assert!(
        text.contains("2 points from the `stick` start: 1 chaotic, 1 periodic"),
        "{text}"
    );
    let f = |k: &str| points[1][k].as_f64().unwrap();
    let second = format!("({:e}, {:e}, {})", f("inertia"), f("mass"), f("velocity"));
    assert!(
        text.contains(&format!(
            "c <!-- report:where:g:multistable -->{second}<!--"
        )),
        "{second} in {text}"
    );
    let (ok, _, err) = run("<!-- report:census-from:g:seed --><!-- report:end -->\n");
    assert!(
        !ok && err.contains("no point was run from the start `seed`"),
        "{err}"
    );
    let (ok, _, err) = run("<!-- report:where:g:arrest --><!-- report:end -->\n");
    assert!(!ok && err.contains("no point is arrest"), "{err}");
}

/// `lyapunov` reads a `peel lyapunov --json` file (the flow's zero where `zero_index` puts
/// it) and `history` the running λ1 of its CSV at a horizon; a horizon the CSV does not
/// reach is an error, not its last row.
#[test]
fn lyapunov_and_history_read_one_run_s_files() {
    let root_dir = common::tmp_dir("report", "lyapunov");
    fs::write(
        root_dir.join("run.json"),
        r#"{"exponents":[0.0117,0.0],"stderr":[0.0044,0.0],"zero_index":1,
            "t_measured":3200.0,"flow_tangent_defect":{"rate":3.3e-5},
            "stats":{"n_accepted":202789201}}"#,
    )
    .unwrap();
    fs::write(
        root_dir.join("run.csv"),
        "t,lambda1,lambda2\n400.0000008,2.1e-2,0e0\n800.00001,1.7e-2,0e0\n",
    )
    .unwrap();
    let run = |body: &str| report_on(&root_dir, body);
    let (ok, text, err) = run("a <!-- report:lyapunov:run.json --><!-- report:end -->; \
         b <!-- report:history:run.csv:800 --><!-- report:end -->\n");
    assert!(ok, "{err}");
    assert!(
        text.contains(
            "-->λ = 0.0117 ± 0.0044, 0 (exact) 1/s over 3 200 s, flow-direction defect \
             3.3e-5 1/s, 202 789 201 accepted steps<!--"
        ),
        "{text}"
    );
    assert!(text.contains("-->0.0170<!--"), "{text}");
    let (ok, _, err) = run("<!-- report:history:run.csv:1600 --><!-- report:end -->\n");
    assert!(!ok && err.contains("no estimate at t = 1600 s"), "{err}");
}

/// The relative link targets of a Markdown text, `#anchor` removed, outside fenced code:
/// every `](target)` whose target has no scheme (`https:`, `mailto:`) and is not an anchor
/// alone.
fn relative_links(text: &str) -> Vec<String> {
    let mut out = vec![];
    let mut fenced = false;
    for line in text.lines() {
        if line.trim_start().starts_with("```") {
            fenced = !fenced;
            continue;
        }
        if fenced {
            continue;
        }
        let mut rest = line;
        while let Some(i) = rest.find("](") {
            let after = &rest[i + 2..];
            let Some(end) = after.find(')') else { break };
            let target = after[..end].split_whitespace().next().unwrap_or("");
            let path = target.split('#').next().unwrap_or("");
            let scheme = path
                .split_once(':')
                .is_some_and(|(s, _)| !s.is_empty() && s.chars().all(|c| c.is_ascii_alphabetic()));
            if !path.is_empty() && !scheme {
                out.push(path.to_string());
            }
            rest = &after[end..];
        }
    }
    out
}

/// The parser finds what a reader would click, and nothing in code.
#[test]
fn relative_links_are_found_outside_code_only() {
    let text = "See [a](docs/a.md#x), [b](https://example.org), [c](#top) and \
                [d](../e.png \"title\").\n```\n[f](nowhere.md)\n```\n[g](mailto:x@y.z)";
    assert_eq!(relative_links(text), vec!["docs/a.md", "../e.png"]);
}

/// Every relative link in README.md, BENCHMARKS.md, docs/, REPRODUCTION.md and the Python
/// and peer-benchmark READMEs names a file or directory that exists.
#[test]
fn every_relative_link_of_the_docs_resolves() {
    let mut files: Vec<std::path::PathBuf> = [
        "README.md",
        "BENCHMARKS.md",
        "results/paper/REPRODUCTION.md",
        "python/README.md",
        "bench/peers/README.md",
    ]
    .iter()
    .map(|f| root().join(f))
    .collect();
    for e in fs::read_dir(root().join("docs")).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "md") {
            files.push(p);
        }
    }
    let mut broken = vec![];
    let mut checked = 0;
    for f in &files {
        let text = fs::read_to_string(f).unwrap();
        for link in relative_links(&text) {
            checked += 1;
            if !f.parent().unwrap().join(&link).exists() {
                broken.push(format!("{}: {link}", f.display()));
            }
        }
    }
    assert!(checked > 100, "only {checked} links found");
    assert!(
        broken.is_empty(),
        "links that resolve to nothing:\n{}",
        broken.join("\n")
    );
}
