//! `peel plot`: every figure of the paper regenerated from short runs (`peel plot paper
//! --short`, seconds), and the plotting commands on a point and a sweep that are not the
//! paper's. Each SVG must be a complete document holding the expected labels and long
//! polylines (the series), each PNG a valid image of the same size with real content.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::Output;

mod common;
use common::peel;

fn tmp(name: &str) -> PathBuf {
    common::tmp_dir("figures", name)
}

fn ok(o: &Output, what: &str) {
    assert!(
        o.status.success(),
        "{what} failed ({:?}):\n{}",
        o.status,
        String::from_utf8_lossy(&o.stderr)
    );
}

/// The `width` and `height` attributes of the root element.
fn svg_size(svg: &str) -> (u32, u32) {
    let head = &svg[..svg.find('>').expect("an svg element")];
    let attr = |name: &str| -> u32 {
        let k = head
            .find(&format!(" {name}=\""))
            .unwrap_or_else(|| panic!("no {name} in {head}"));
        let rest = &head[k + name.len() + 3..];
        rest[..rest.find('"').unwrap()].parse().unwrap()
    };
    (attr("width"), attr("height"))
}

/// Point counts of the polylines.
fn polylines(svg: &str) -> Vec<usize> {
    svg.split("<polyline")
        .skip(1)
        .map(|p| {
            let k = p.find("points=\"").expect("points") + 8;
            let pts = &p[k..k + p[k..].find('"').unwrap()];
            pts.split_whitespace().count()
        })
        .collect()
}

/// Checks `dir/<stem>.svg` and `.png`: a complete SVG with every `text` and at least
/// `series` polylines of 50 points or more (or that many circles when `circles`), and a PNG
/// of the same size, not blank.
fn check_figure(dir: &Path, stem: &str, texts: &[&str], series: usize, circles: usize) {
    let svg_path = dir.join(format!("{stem}.svg"));
    let svg =
        fs::read_to_string(&svg_path).unwrap_or_else(|e| panic!("{}: {e}", svg_path.display()));
    assert!(svg.trim_start().starts_with("<svg"), "{stem}.svg: no <svg>");
    assert!(svg.trim_end().ends_with("</svg>"), "{stem}.svg: truncated");
    for t in texts {
        assert!(svg.contains(t), "{stem}.svg lacks the text {t:?}");
    }
    let long = polylines(&svg).into_iter().filter(|&n| n >= 50).count();
    assert!(
        long >= series,
        "{stem}.svg: {long} polylines of >= 50 points, expected >= {series}"
    );
    let n_circles = svg.matches("<circle").count();
    assert!(
        n_circles >= circles,
        "{stem}.svg: {n_circles} circles, expected >= {circles}"
    );
    let (w, h) = svg_size(&svg);
    assert!(w >= 600 && h >= 400, "{stem}.svg: {w}x{h}");

    let png_path = dir.join(format!("{stem}.png"));
    let png = fs::read(&png_path).unwrap_or_else(|e| panic!("{}: {e}", png_path.display()));
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n", "{stem}.png: not a PNG");
    assert_eq!(&png[12..16], b"IHDR");
    let be = |b: &[u8]| u32::from_be_bytes([b[0], b[1], b[2], b[3]]);
    assert_eq!(
        (be(&png[16..20]), be(&png[20..24])),
        (w, h),
        "{stem}.png size"
    );
    // A blank canvas of this size compresses to a few kB; text, axes and curves do not.
    assert!(png.len() > 20_000, "{stem}.png: only {} bytes", png.len());
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&fs::read_to_string(path).unwrap()).unwrap()
}

/// A small sweep with the fake classifier (all four of the paper's symbols), standing in
/// for results/paper-fig5.
fn fake_sweep(dir: &Path) -> PathBuf {
    let def = dir.join("tiny.json");
    fs::write(
        &def,
        r#"{"name": "tiny", "axes": {"inertia": [1e-5, 1e-4, 1e-3, 1e-2],
            "mass": [1e-4, 1e-3, 1e-2, 0.1], "velocity": [1, 4]}}"#,
    )
    .unwrap();
    let out = dir.join("sweep");
    let o = peel(&[
        "sweep",
        def.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--fake-classify-ms",
        "0",
        "--threads",
        "1",
        "--quiet",
    ]);
    ok(&o, "peel sweep (fake)");
    out
}

#[test]
fn paper_figures_from_short_runs() {
    let dir = tmp("paper");
    let sweep = fake_sweep(&dir);
    let out = dir.join("figs");
    let o = peel(&[
        "plot",
        "paper",
        "--short",
        "--out",
        out.to_str().unwrap(),
        "--sweep",
        sweep.to_str().unwrap(),
    ]);
    ok(&o, "peel plot paper --short");

    // Fig. 1(b): two curves of f, the folds marked.
    check_figure(
        &out,
        "fig1b",
        &[
            "V = 1 m/s",
            "V = 4 m/s",
            "f(v, V) [N]",
            "v [m/s]",
            "local max 280.8 N",
        ],
        1,
        4,
    );
    // Fig. 2: DAE and ODE v–F, the ODE family, the DAE's step size and ∂f/∂v.
    check_figure(
        &out,
        "fig2",
        &[
            "(a) DAE",
            "(b) ODE, m = 1e-4 kg",
            "m = 1e-3 kg",
            "m = 1e-5 kg",
            "F [N]",
            "t [s]",
            "step size h [s]",
            "∂f/∂v [N s/m]",
            "DAE breakdown",
        ],
        8,
        1,
    );
    // Fig. 3(a)–(d): two v–F plots with f(v, 1), two v(t).
    check_figure(
        &out,
        "fig3",
        &[
            "(a) v–F, m = 1e-4 kg",
            "(b) v–F, m = 0.1 kg",
            "(c) v(t), m = 1e-4 kg",
            "(d) v(t), m = 0.1 kg",
            "f(v, 1)",
            "v [m/s]",
        ],
        6,
        0,
    );
    check_figure(
        &out,
        "fig3e",
        &["λ1", "λ [1/s]", "t [s]", "paper: λ ≈ 4.4 1/s"],
        1,
        0,
    );
    check_figure(
        &out,
        "fig4",
        &[
            "(a) v(t), m = 1e-4 kg",
            "(d) v–F, m = 0.1 kg",
            "f(v, 4)",
            "F [N]",
        ],
        6,
        0,
    );
    check_figure(
        &out,
        "sections",
        &["F at slip n [N]", "fig4: m = 0.1 kg"],
        0,
        20,
    );
    // Fig. 5 from the sweep: one panel per V, the paper's symbols.
    check_figure(
        &out,
        "fig5",
        &["V = 1 m/s", "V = 4 m/s", "m (kg)", "periodic", "chaotic"],
        0,
        4,
    );

    // The DAE breaks down at the fold of f, and the ODE from its start converges on it.
    let f2 = json(&out.join("fig2.json"));
    let b = &f2["dae"]["breakdown"];
    assert!(b.is_object(), "no breakdown recorded: {}", f2["dae"]);
    let fold_v = f2["dae"]["folds"][0]["v"].as_f64().unwrap();
    assert!((b["v"].as_f64().unwrap() - fold_v).abs() < 1e-3, "{b}");
    assert!(b["dfdv"].as_f64().unwrap().abs() < 1e-3 * b["dfdv_start"].as_f64().unwrap());
    let dev: Vec<f64> = f2["dae"]["ode_from_dae_start"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["max_force_dev"].as_f64().unwrap())
        .collect();
    assert_eq!(dev.len(), 3);
    assert!(
        dev[0] > dev[1] && dev[1] > dev[2],
        "no convergence as m falls: {dev:?}"
    );
    let index = json(&out.join("figures.json"));
    assert_eq!(index["figures"].as_array().unwrap().len(), 7, "{index}");
    assert!(fs::read_to_string(out.join("fig3e.csv"))
        .unwrap()
        .starts_with("t,lambda1\n"));
}

#[test]
fn plot_commands_on_other_points_and_sweeps() {
    let dir = tmp("other");
    let d = dir.to_str().unwrap();

    let o = peel(&["plot", "force", "-V", "2,3", "--v-max", "10", "--out", d]);
    ok(&o, "plot force");
    check_figure(&dir, "force", &["V = 2 m/s", "V = 3 m/s"], 1, 2);

    let o = peel(&[
        "plot",
        "phase",
        "-I",
        "3e-4",
        "-m",
        "2e-3,5e-2",
        "-V",
        "2",
        "--t-end",
        "0.6",
        "--transient",
        "0.3",
        "--window",
        "0.2",
        "--out",
        d,
        "--name",
        "p",
    ]);
    ok(&o, "plot phase");
    check_figure(
        &dir,
        "p",
        &[
            "(a) v–F, m = 2e-3 kg",
            "(b) v–F, m = 0.05 kg",
            "f(v, 2)",
            "(f) return map",
        ],
        6,
        0,
    );
    assert_eq!(
        json(&dir.join("p.json"))["runs"].as_array().unwrap().len(),
        2
    );

    let o = peel(&[
        "plot",
        "lyapunov-history",
        "-I",
        "3e-4",
        "-m",
        "5e-2",
        "-V",
        "2",
        "--t-end",
        "1",
        "--transient",
        "0.5",
        "--tangent-transient",
        "0.2",
        "-k",
        "2",
        "--history-dt",
        "0.01",
        "--out",
        d,
    ]);
    ok(&o, "plot lyapunov-history");
    check_figure(&dir, "lyapunov-history", &["λ1", "λ2"], 2, 0);
    let csv = fs::read_to_string(dir.join("lyapunov-history.csv")).unwrap();
    assert!(csv.starts_with("t,lambda1,lambda2\n") && csv.lines().count() > 40);

    let o = peel(&[
        "plot",
        "dae",
        "-I",
        "1e-4",
        "-V",
        "2",
        "--mass",
        "1e-4",
        "--m-list",
        "1e-3,1e-4",
        "--t-end",
        "0.3",
        "--transient",
        "0.1",
        "--dae-t-end",
        "0.2",
        "--out",
        d,
    ]);
    ok(&o, "plot dae");
    check_figure(&dir, "dae", &["(a) DAE", "V = 2 m/s"], 5, 1);

    let sweep = fake_sweep(&dir);
    let o = peel(&[
        "plot",
        "diagram",
        sweep.to_str().unwrap(),
        "--out",
        d,
        "--name",
        "pd",
    ]);
    ok(&o, "plot diagram");
    check_figure(&dir, "pd", &["tiny: phase diagram"], 0, 4);

    // Bad settings are usage errors (exit 2) with a one-line message.
    let o = peel(&[
        "plot",
        "phase",
        "-I",
        "1e-3",
        "-m",
        "1e-3",
        "-V",
        "2",
        "--t-end",
        "1",
        "--transient",
        "2",
        "--out",
        d,
    ]);
    assert_eq!(
        o.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let o = peel(&["plot", "diagram", d, "--out", d]);
    assert_eq!(
        o.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
}
