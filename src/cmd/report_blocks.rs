//! The generators of `peel report`: each block name (`classes:paper-fig5`) is a generator
//! (`classes`) and its arguments, and the generator prints what a results directory's
//! `points.jsonl` says, read by the sweep crate's reader and summarised by
//! [`SweepSummary::from_points`], the code that writes `summary.json`.
//!
//! Every number is printed by the formatters of `report_format`, to fixed
//! significant digits, so the same files give the same bytes; the docs quote whatever the
//! committed files hold and follow them when the results are recomputed.

use std::cell::RefCell;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::rc::Rc;

use anyhow::{anyhow, bail, Result};
use peel_sweep::refine::{Known, Plan};
use peel_sweep::{
    store, Class, ExponentKind, PointKey, PointResult, SweepDefinition, SweepSummary,
};

use super::report_format::{coord, grouped, median, percent, row, secs, sig, table, with_error};
use super::sweep::refine_note;
use crate::report::{fmt_duration, sweep_message};

/// Where a generator's text goes: between marker lines (tables, several lines) or inside a
/// line of prose.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Shape {
    Block,
    Inline,
}

/// A named generator: `NAME:ARGS` in a marker.
#[derive(Debug)]
pub struct Generator {
    pub name: &'static str,
    /// The arguments after the name, as the docs write them.
    pub args: &'static str,
    pub shape: Shape,
    run: fn(&Results, &[&str]) -> Result<String>,
}

/// Every generator, by name.
pub const GENERATORS: &[Generator] = &[
    Generator {
        name: "classes",
        args: "<dir>",
        shape: Shape::Block,
        run: classes,
    },
    Generator {
        name: "slowest",
        args: "<dir>",
        shape: Shape::Block,
        run: slowest,
    },
    Generator {
        name: "by-mass",
        args: "<dir>",
        shape: Shape::Block,
        run: by_mass,
    },
    Generator {
        name: "by-level",
        args: "<dir>",
        shape: Shape::Block,
        run: by_level,
    },
    Generator {
        name: "point",
        args: "<dir>:<I>:<m>:<V>",
        shape: Shape::Inline,
        run: point,
    },
    Generator {
        name: "exponent",
        args: "<dir>:<I>:<m>:<V>:<k>",
        shape: Shape::Inline,
        run: exponent,
    },
    Generator {
        name: "wall",
        args: "<dir>:<I>:<m>:<V>",
        shape: Shape::Inline,
        run: wall,
    },
    Generator {
        name: "census",
        args: "<dir>",
        shape: Shape::Inline,
        run: census,
    },
    Generator {
        name: "census-from",
        args: "<dir>:<start>",
        shape: Shape::Inline,
        run: super::report_compare::census_from,
    },
    Generator {
        name: "where",
        args: "<dir>:<class>",
        shape: Shape::Inline,
        run: super::report_compare::where_class,
    },
    Generator {
        name: "walls",
        args: "<dir>",
        shape: Shape::Inline,
        run: walls,
    },
    Generator {
        name: "compare",
        args: "<dir>:<dir>",
        shape: Shape::Block,
        run: super::report_compare::compare,
    },
    Generator {
        name: "attractors",
        args: "<dir>",
        shape: Shape::Block,
        run: super::report_compare::attractors,
    },
    Generator {
        name: "lyapunov",
        args: "<file>",
        shape: Shape::Inline,
        run: super::report_runs::lyapunov,
    },
    Generator {
        name: "history",
        args: "<file>:<t>",
        shape: Shape::Inline,
        run: super::report_runs::history,
    },
    Generator {
        name: "refined",
        args: "<dir>",
        shape: Shape::Inline,
        run: refined,
    },
];

/// The generator of a block name (`classes:paper-fig5` → `classes`), if there is one.
pub fn generator(block: &str) -> Option<&'static Generator> {
    let name = block.split(':').next().unwrap_or("");
    GENERATORS.iter().find(|g| g.name == name)
}

impl Generator {
    /// The text of `block` (this generator's name and its arguments).
    pub fn run(&self, results: &Results, block: &str) -> Result<String> {
        let args: Vec<&str> = block.split(':').skip(1).collect();
        let wanted = self.args.split(':').count();
        if args.len() != wanted || args.iter().any(|a| a.is_empty()) {
            bail!("report:{block}: `{}` takes {}", self.name, self.args);
        }
        (self.run)(results, &args)
    }
}

/// The results directories the blocks name, each read once.
#[derive(Debug)]
pub struct Results {
    root: PathBuf,
    read: RefCell<BTreeMap<String, Rc<Dir>>>,
}

/// One results directory as read.
#[derive(Debug)]
pub(super) struct Dir {
    pub(super) path: PathBuf,
    pub(super) points: Vec<PointResult>,
    summary: SweepSummary,
}

impl Results {
    pub fn new(root: &Path) -> Results {
        Results {
            root: root.to_path_buf(),
            read: RefCell::new(BTreeMap::new()),
        }
    }

    /// The directory that block arguments are relative to (`results/`).
    pub(super) fn root(&self) -> &Path {
        &self.root
    }

    pub(super) fn dir(&self, name: &str) -> Result<Rc<Dir>> {
        if let Some(d) = self.read.borrow().get(name) {
            return Ok(d.clone());
        }
        let path = self.root.join(name);
        let points = store::read_points(&path.join(store::POINTS_FILE))
            .map_err(|e| anyhow!("{}", sweep_message(&e)))?;
        if points.is_empty() {
            bail!("{}: no points", path.join(store::POINTS_FILE).display());
        }
        let summary = SweepSummary::from_points(name, "", &points);
        let d = Rc::new(Dir {
            path,
            points,
            summary,
        });
        self.read.borrow_mut().insert(name.to_string(), d.clone());
        Ok(d)
    }
}

/// A table of the classes (most points first) with their points, the sum of their point
/// walls, its share and the mean; the total row with the median point wall; then the
/// points, walls and steps in words and the points with an error by kind.
fn classes(results: &Results, args: &[&str]) -> Result<String> {
    let d = results.dir(args[0])?;
    let total = d.summary.wall_s_points;
    let mut rows = vec![row(&[
        "class",
        "points",
        "sum of point walls (s)",
        "share",
        "mean per point (s)",
    ])];
    for (c, n) in by_count(&d) {
        let walls: f64 = d
            .points
            .iter()
            .filter(|p| p.class == c)
            .map(|p| p.wall_s)
            .sum();
        rows.push(row(&[
            c.as_str(),
            &n.to_string(),
            &secs(walls),
            &percent(walls, total),
            &secs(walls / n as f64),
        ]));
    }
    let all: Vec<&PointResult> = d.points.iter().collect();
    rows.push(row(&[
        "all",
        &d.points.len().to_string(),
        &secs(total),
        "",
        &format!("median {}", secs(median_wall(&all))),
    ]));
    let mut out = table(&rows);
    out.push('\n');
    out.push_str(&format!(
        "{}; {} integration steps. {}\n",
        walls_text(&d),
        sig(steps(&all), 3),
        errors_text(&d)
    ));
    Ok(out)
}

/// The five points with the largest point walls: (I, m, V), class, point wall, accepted
/// steps.
fn slowest(results: &Results, args: &[&str]) -> Result<String> {
    let d = results.dir(args[0])?;
    let mut points: Vec<&PointResult> = d.points.iter().collect();
    points.sort_by(|a, b| b.wall_s.total_cmp(&a.wall_s));
    let mut rows = vec![row(&[
        "(I, m, V)",
        "class",
        "point wall (s)",
        "accepted steps",
    ])];
    for p in points.iter().take(5) {
        rows.push(row(&[
            &triple(p),
            p.class.as_str(),
            &secs(p.wall_s),
            &grouped(p.stats.n_accepted),
        ]));
    }
    Ok(table(&rows))
}

/// Per tape mass, smallest first: points, classes, and the sum, median and largest of the
/// point walls.
fn by_mass(results: &Results, args: &[&str]) -> Result<String> {
    let d = results.dir(args[0])?;
    let mut masses: Vec<f64> = d.points.iter().map(|p| p.mass).collect();
    masses.sort_by(f64::total_cmp);
    masses.dedup_by(|a, b| a.to_bits() == b.to_bits());
    let mut rows = vec![row(&[
        "m (kg)",
        "points",
        "classes",
        "sum of point walls (s)",
        "median (s)",
        "largest (s)",
    ])];
    for m in masses {
        let pts: Vec<&PointResult> = d
            .points
            .iter()
            .filter(|p| p.mass.to_bits() == m.to_bits())
            .collect();
        rows.push(group_row(&coord(m), &pts, true));
    }
    Ok(table(&rows))
}

/// For a refined sweep, per level of the refinement as the current rule plans it from the
/// points: points, classes, integration steps, and the sum and median of the point walls;
/// points the plan does not reach (classified by an older rule) in a row of their own.
fn by_level(results: &Results, args: &[&str]) -> Result<String> {
    let d = results.dir(args[0])?;
    let plan = plan(&d)?;
    let mut level_of: BTreeMap<PointKey, usize> = BTreeMap::new();
    for (l, pts) in plan.levels.iter().enumerate() {
        for n in pts {
            level_of.insert(plan.lattice.key(n), l);
        }
    }
    let mut rows = vec![row(&[
        "level",
        "points",
        "classes",
        "integration steps",
        "sum of point walls (s)",
        "median point wall (s)",
    ])];
    let group = |l: Option<usize>| -> Vec<&PointResult> {
        d.points
            .iter()
            .filter(|p| level_of.get(&PointKey::of_record(p)).copied() == l)
            .collect()
    };
    for l in 0..plan.levels.len() {
        rows.push(level_row(&l.to_string(), &group(Some(l))));
    }
    let other = group(None);
    if !other.is_empty() {
        rows.push(level_row("not in the plan", &other));
    }
    let all: Vec<&PointResult> = d.points.iter().collect();
    rows.push(level_row("all", &all));
    Ok(table(&rows))
}

/// One point's class, period, exponents with their standard errors, and point wall, in a
/// line: `periodic, period 0.0300228 s, exponents 0 (exact), -1.181, -1.181, -165.3 1/s;
/// 5.53 s of point wall`.
fn point(results: &Results, args: &[&str]) -> Result<String> {
    let d = results.dir(args[0])?;
    let p = find_point(&d, args)?;
    let mut parts = vec![p.class.as_str().to_string()];
    if let Some(t) = p.period {
        parts.push(format!("period {} s", sig(t, 6)));
    }
    if !p.exponents.is_empty() {
        let e: Vec<String> = (0..p.exponents.len())
            .map(|j| exponent_text(p, j))
            .collect();
        parts.push(format!("exponents {} 1/s", e.join(", ")));
    }
    Ok(format!(
        "{}; {} s of point wall",
        parts.join(", "),
        secs(p.wall_s)
    ))
}

/// One exponent of a point, the k-th of its `exponents` from 1 (λ1 is `:1`), with its
/// standard error: `4.44 ± 0.16`.
fn exponent(results: &Results, args: &[&str]) -> Result<String> {
    let d = results.dir(args[0])?;
    let p = find_point(&d, &args[..4])?;
    let k: usize = args[4]
        .parse()
        .ok()
        .filter(|&k| k >= 1 && k <= p.exponents.len())
        .ok_or_else(|| {
            anyhow!(
                "report:{}: the point has exponents 1 to {}",
                args.join(":"),
                p.exponents.len()
            )
        })?;
    Ok(exponent_text(p, k - 1))
}

/// Exponent `j` of `p` as its kind reads: the flow's zero, a bound, a value with its error.
fn exponent_text(p: &PointResult, j: usize) -> String {
    let l = p.exponents[j];
    match (p.exponent_kinds.get(j), p.stderr.get(j)) {
        (Some(ExponentKind::ExactZero), _) => "0 (exact)".to_string(),
        (Some(ExponentKind::UpperBound), _) => format!("< {}", sig(l, 3)),
        (_, Some(&s)) if s > 0.0 => with_error(l, s),
        _ => sig(l, 4),
    }
}

/// One point's point wall: `3 696 s`.
fn wall(results: &Results, args: &[&str]) -> Result<String> {
    let d = results.dir(args[0])?;
    Ok(format!("{} s", secs(find_point(&d, args)?.wall_s)))
}

/// The point of `d` at the (I, m, V) of `args[1..4]`, each matched to three significant
/// digits, as the docs write coordinates.
fn find_point<'a>(d: &'a Dir, args: &[&str]) -> Result<&'a PointResult> {
    let want: Vec<f64> = args[1..]
        .iter()
        .map(|a| {
            a.parse::<f64>()
                .map_err(|_| anyhow!("report:{}: `{a}` is not a number", args.join(":")))
        })
        .collect::<Result<_>>()?;
    let close = |x: f64, y: f64| (x - y).abs() <= 5e-3 * y.abs();
    let found: Vec<&PointResult> = d
        .points
        .iter()
        .filter(|p| {
            close(p.inertia, want[0]) && close(p.mass, want[1]) && close(p.velocity, want[2])
        })
        .collect();
    let at = format!("(I, m, V) = ({}, {}, {})", args[1], args[2], args[3]);
    match found.as_slice() {
        [p] => Ok(p),
        [] => bail!("{}: no point at {at}", d.path.display()),
        _ => bail!(
            "{}: {} points match {at}; give more digits",
            d.path.display(),
            found.len()
        ),
    }
}

/// The points and their classes in words, most points first: `64 points: 42 periodic,
/// 8 long periodic, …`.
fn census(results: &Results, args: &[&str]) -> Result<String> {
    let d = results.dir(args[0])?;
    let classes: Vec<String> = by_count(&d)
        .into_iter()
        .map(|(c, n)| format!("{n} {}", class_words(c)))
        .collect();
    Ok(format!("{} points: {}", d.points.len(), classes.join(", ")))
}

/// The points and the sum of their point walls: `64 points, 12 761 s of point walls
/// (3h33m)`.
fn walls(results: &Results, args: &[&str]) -> Result<String> {
    Ok(walls_text(&*results.dir(args[0])?))
}

/// How far a refined sweep's levels go, as `peel sweep` reports it: points per level
/// against the full grid at the finest spacing, and why it stopped.
fn refined(results: &Results, args: &[&str]) -> Result<String> {
    let d = results.dir(args[0])?;
    Ok(refine_note(&plan(&d)?.summary(), None))
}

/// The refinement plan of a refined sweep's directory, from its `sweep.json` and points.
fn plan(d: &Dir) -> Result<Plan> {
    let sf = store::read_sweep_file(&d.path).map_err(|e| anyhow!("{}", sweep_message(&e)))?;
    let origin = d.path.join(store::SWEEP_FILE);
    let def = SweepDefinition::from_recorded(&sf.definition, &origin)
        .map_err(|e| anyhow!("{}", sweep_message(&e)))?;
    if def.refine.is_none() {
        bail!("{}: not a refined sweep", origin.display());
    }
    let mut known = Known::new();
    for p in &d.points {
        known.add(p.clone());
    }
    Ok(Plan::new(&def, &known))
}

/// The classes present, most points first (ties in the order of [`Class::ALL`]).
fn by_count(d: &Dir) -> Vec<(Class, usize)> {
    let mut v: Vec<(Class, usize)> = d.summary.counts.iter().filter(|&(_, n)| n > 0).collect();
    v.sort_by_key(|&(_, n)| std::cmp::Reverse(n));
    v
}

fn walls_text(d: &Dir) -> String {
    let w = d.summary.wall_s_points;
    format!(
        "{} points, {} s of point walls ({})",
        d.points.len(),
        secs(w),
        fmt_duration(w)
    )
}

/// `Points with an error: 3 (lyapunov 1, solver 2).`, or that there are none.
fn errors_text(d: &Dir) -> String {
    let mut kinds: BTreeMap<String, usize> = BTreeMap::new();
    for e in d.points.iter().filter_map(|p| p.error.as_ref()) {
        // The kind as points.jsonl spells it, which is what a reader greps for.
        let kind = serde_json::to_value(e.kind)
            .ok()
            .and_then(|v| v.as_str().map(str::to_string))
            .unwrap_or_else(|| format!("{:?}", e.kind));
        *kinds.entry(kind).or_default() += 1;
    }
    if kinds.is_empty() {
        return "No point has an error.".into();
    }
    let n: usize = kinds.values().sum();
    let list: Vec<String> = kinds.iter().map(|(k, n)| format!("{k} {n}")).collect();
    format!(
        "Points with an error (a failure, or a doubt beside the class): {n} ({}).",
        list.join(", ")
    )
}

fn group_row(label: &str, pts: &[&PointResult], largest: bool) -> Vec<String> {
    let mut counts = peel_sweep::ClassCounts::default();
    for p in pts {
        counts.add(p.class);
    }
    let sum: f64 = pts.iter().map(|p| p.wall_s).sum();
    let mut r = row(&[
        label,
        &pts.len().to_string(),
        &counts.brief(),
        &secs(sum),
        &secs(median_wall(pts)),
    ]);
    if largest {
        let max = pts.iter().map(|p| p.wall_s).fold(0.0, f64::max);
        r.push(secs(max));
    }
    r
}

fn level_row(label: &str, pts: &[&PointResult]) -> Vec<String> {
    let mut r = group_row(label, pts, false);
    r.insert(3, sig(steps(pts), 3));
    r
}

fn steps(pts: &[&PointResult]) -> f64 {
    pts.iter().map(|p| p.stats.n_steps as f64).sum()
}

fn median_wall(pts: &[&PointResult]) -> f64 {
    median(pts.iter().map(|p| p.wall_s).collect()).unwrap_or(0.0)
}

/// A class as prose names it: `long periodic`, `quasi-periodic`.
pub(super) fn class_words(c: Class) -> String {
    match c {
        Class::QuasiPeriodic => "quasi-periodic".into(),
        c => c.as_str().replace('_', " "),
    }
}

/// `(1e-3, 1e-4, 1)`.
pub(super) fn triple(p: &PointResult) -> String {
    format!(
        "({}, {}, {})",
        coord(p.inertia),
        coord(p.mass),
        coord(p.velocity)
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_block_names_its_generator() {
        assert_eq!(generator("classes:paper-fig5").unwrap().name, "classes");
        assert_eq!(generator("point:x:1:2:3").unwrap().shape, Shape::Inline);
        assert!(generator("nope:x").is_none());
        let r = Results::new(Path::new("/nonexistent"));
        let e = generator("point:x")
            .unwrap()
            .run(&r, "point:x")
            .unwrap_err();
        assert!(e.to_string().contains("takes <dir>:<I>:<m>:<V>"), "{e}");
    }
}
