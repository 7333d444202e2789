//! The filled-region view and the page, on a refined sweep of a classifier with a known
//! boundary: a circle of radius 1.35 decades in the (log10 I, log10 m) plane, refined to
//! 1/16 decade. The regions must cover the plane, give the circle its area, and put the
//! boundary on the circle with the length a staircase of that spacing has (8r: the L1
//! length of a circle).

use std::f64::consts::PI;
use std::fs;
use std::path::{Path, PathBuf};

use peel_figures::diagram::{self, DiagramOptions, View};
use peel_sweep::refine::Lattice;
use peel_sweep::store::{read_points, POINTS_FILE};
use peel_sweep::testing::Circle;
use peel_sweep::{Class, PointResult, Progress, RunOptions, Runner, SweepDefinition};

fn tmp(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("figures-regions")
        .join(name);
    let _ = fs::remove_dir_all(&d);
    fs::create_dir_all(d.parent().unwrap()).unwrap();
    d
}

const CENTRE: (f64, f64) = (-3.1, -1.9);
const RADIUS: f64 = 1.35;
const STEP: f64 = 1.0 / 16.0;

/// Chaotic inside the circle, periodic outside, a fixed point at V = 6.
const CIRCLE: Circle = Circle {
    log_inertia: CENTRE.0,
    log_mass: CENTRE.1,
    radius: RADIUS,
    fixed_above: 5.0,
};

fn definition(refine: &str) -> SweepDefinition {
    SweepDefinition::from_json_str(
        &format!(
            r#"{{"name": "circle", "axes": {{
                "inertia": {{"log": {{"from": 1e-5, "to": 1e-1, "count": 5}}}},
                "mass": {{"log": {{"from": 1e-4, "to": 1, "count": 5}}}},
                "velocity": [1, 6]}}{refine}}}"#
        ),
        "circle.json",
    )
    .unwrap()
}

const REFINE: &str = r#", "refine": {"axes": ["inertia", "mass"], "levels": 4}"#;

fn run(def: &SweepDefinition, dir: &Path) -> Vec<PointResult> {
    Runner::new(def, RunOptions::new(dir))
        .classifier(&CIRCLE)
        .progress(|_: &Progress<'_>| {})
        .run()
        .unwrap();
    read_points(&dir.join(POINTS_FILE)).unwrap()
}

#[test]
fn regions_give_the_circle_its_area_and_its_boundary() {
    let def = definition(REFINE);
    let dir = tmp("circle");
    let points = run(&def, &dir);
    let panels = diagram::regions(&Lattice::of(&def), &points);
    assert_eq!(panels.len(), 2);
    let area = |p: &diagram::PanelRegions, c: Option<Class>| -> f64 {
        p.fills
            .iter()
            .filter(|f| c.is_none_or(|c| f.class == c))
            .map(|f| (f.m1 - f.m0) * (f.i1 - f.i0))
            .sum()
    };
    let (at1, at6) = (&panels[0], &panels[1]);
    // The fills tile the 4 × 4 decades of the grid, without gaps or overlaps.
    for p in [at1, at6] {
        assert!((area(p, None) - 16.0).abs() < 1e-9, "{}", area(p, None));
    }
    let chaotic = area(at1, Some(Class::Chaotic));
    let disc = PI * RADIUS * RADIUS;
    assert!(
        (chaotic - disc).abs() < 0.02 * disc,
        "{chaotic} against {disc}"
    );
    // Every boundary segment lies on the circle, to the finest spacing.
    let mut length = 0.0;
    for s in &at1.boundaries {
        let mid = (0.5 * (s.from.0 + s.to.0), 0.5 * (s.from.1 + s.to.1));
        let d = ((mid.1 - CENTRE.0).hypot(mid.0 - CENTRE.1) - RADIUS).abs();
        assert!(d < STEP, "segment {s:?} is {d} decades off the circle");
        length += (s.to.0 - s.from.0).abs() + (s.to.1 - s.from.1).abs();
    }
    assert!(
        (length - 8.0 * RADIUS).abs() < 0.05 * 8.0 * RADIUS,
        "{length}"
    );
    // Outside the Hopf window: one region, the 16 coarse cells, no boundary.
    assert_eq!(at6.cells, 16);
    assert!(at6.boundaries.is_empty());
    assert!(at6.fills.iter().all(|f| f.class == Class::FixedPoint));
}

#[test]
fn a_refined_sweep_is_drawn_as_regions_and_a_grid_as_symbols() {
    let dir = tmp("views");
    let points = run(&definition(REFINE), &dir);
    let files = diagram::draw_dir(&dir).unwrap();
    assert_eq!(files.view, View::Regions);
    let svg = fs::read_to_string(&files.svg).unwrap();
    // The regions' tints (Okabe–Ito vermillion for chaotic, bluish green for periodic).
    let [r, g, b] = diagram::class_rgb(Class::Chaotic);
    assert!(
        svg.contains(&format!("#{r:02X}{g:02X}{b:02X}")),
        "chaotic fill"
    );
    assert!(svg.contains("opacity=\"0.35\""), "tinted fills");
    // The page: every point's record and its command.
    let html = fs::read_to_string(files.html.as_ref().unwrap()).unwrap();
    let data = diagram::page_data(&html).expect("the page's data");
    assert_eq!(data["points"].as_array().unwrap().len(), points.len());
    assert_eq!(data["commands"].as_array().unwrap().len(), points.len());
    assert_eq!(data["regions_on"], true);
    assert!(data["points"][0].get("settings").is_none());
    assert_eq!(data["points"][3]["class"], points[3].class.as_str());
    // No address but the SVG namespace (a name, never fetched).
    assert_eq!(
        html.matches("http").count(),
        html.matches("http://www.w3.org/2000/svg").count()
    );
    for needle in ["src=", "href="] {
        assert!(!html.contains(needle), "the page loads nothing: {needle}");
    }

    // The paper's symbols in colour, on request.
    let opts = DiagramOptions {
        view: View::Regions,
        paper_symbols: true,
    };
    let with_symbols = diagram::draw_dir_with(&dir, &opts).unwrap();
    assert_ne!(fs::read_to_string(&with_symbols.svg).unwrap(), svg);

    // A grid: symbols by default, regions of its cells on request.
    let grid_dir = tmp("grid");
    run(&definition(""), &grid_dir);
    assert_eq!(diagram::draw_dir(&grid_dir).unwrap().view, View::Symbols);
    let forced = DiagramOptions {
        view: View::Regions,
        paper_symbols: false,
    };
    assert_eq!(
        diagram::draw_dir_with(&grid_dir, &forced).unwrap().view,
        View::Regions
    );
}
