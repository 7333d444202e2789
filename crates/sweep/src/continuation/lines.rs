//! Continuation sweeps ([`crate::SweepDefinition::continuation`]): the points sharing the
//! other two coordinates form a line along the continuation axis, and a line is the unit of
//! work. It is walked up from its lowest value (the first point from the settings' starts,
//! each next one seeded by the previous one's final state as well), then down from the top
//! (each point seeded by its upper neighbour's final state, the top's from the up leg's
//! record there), and each point's two records are merged into one ([`merge_legs`]): its
//! attractors are those of both legs, told apart by their fingerprints, the seeds' starts
//! named `up` and `down`. Where the legs reach different attractors the point is
//! `multistable`: hysteresis. Lines run in parallel; a point's record depends only on its
//! line, so the results are the same whatever the thread count, and a killed run redoes the
//! lines it had not finished.

use std::collections::BTreeMap;

use peel_model::Params;

use crate::bifurcation::ParamAxis;
use crate::classify::{StartKind, Survey};
use crate::key::PointKey;
use crate::{Class, ClassifierSettings, PointResult, Seeds};

/// A point's classifier as a line walks it: point, settings, seed.
pub(crate) type Seeded<'a> =
    dyn Fn(&Params, &ClassifierSettings, Option<[f64; 4]>) -> PointResult + Sync + 'a;

/// The coordinate of `p` along `axis`.
fn along(p: &Params, axis: ParamAxis) -> f64 {
    match axis {
        ParamAxis::Inertia => p.inertia,
        ParamAxis::Mass => p.mass,
        ParamAxis::Velocity => p.velocity,
    }
}

/// The lines of `all` along `axis` that hold a point of `pending`, each sorted along the
/// axis, in a fixed order (by the other coordinates' bits).
pub(crate) fn lines_of(all: &[Params], pending: &[&Params], axis: ParamAxis) -> Vec<Vec<Params>> {
    let rest = |p: &Params| PointKey::of(p).line(axis);
    let mut lines: BTreeMap<[u64; 2], Vec<Params>> = BTreeMap::new();
    for p in all {
        lines.entry(rest(p)).or_default().push(*p);
    }
    let wanted: std::collections::HashSet<[u64; 2]> = pending.iter().map(|p| rest(p)).collect();
    lines
        .into_iter()
        .filter(|(k, _)| wanted.contains(k))
        .map(|(_, mut l)| {
            l.sort_by(|a, b| along(a, axis).total_cmp(&along(b, axis)));
            l
        })
        .collect()
}

/// The merged records of one line, in its order along the axis.
pub(crate) fn walk_line(
    line: &[Params],
    settings: &ClassifierSettings,
    seeded: &Seeded<'_>,
) -> Vec<PointResult> {
    let mut up: Vec<PointResult> = Vec::with_capacity(line.len());
    let mut up_seeds = Vec::with_capacity(line.len());
    for p in line {
        let seed = up.last().and_then(|r| r.final_state);
        up_seeds.push(seed);
        up.push(seeded(p, settings, seed));
    }
    let only_seed = ClassifierSettings {
        starts: vec![],
        ..settings.clone()
    };
    let mut down: Vec<Option<PointResult>> = vec![None; line.len()];
    let mut down_seeds = vec![None; line.len()];
    let mut seed = up.last().and_then(|r| r.final_state);
    for i in (0..line.len().saturating_sub(1)).rev() {
        let Some(y) = seed else { break };
        down_seeds[i] = Some(y);
        let r = seeded(&line[i], &only_seed, Some(y));
        seed = r.final_state;
        down[i] = Some(r);
    }
    up.into_iter()
        .zip(down)
        .zip(up_seeds.into_iter().zip(down_seeds))
        .map(|((u, d), (up, down))| {
            let mut r = merge_legs(u, d, settings);
            if up.is_some() || down.is_some() {
                r.seeds = Some(Seeds { up, down });
            }
            r
        })
        .collect()
}

/// One record from a point's up-leg and down-leg records: the up leg's fields, the
/// attractors of both (a down-leg attractor matching an up-leg one by fingerprint, or by
/// its numbers ([`crate::Attractor::same_by_numbers`]), joins it), the seeds' starts renamed `up` and `down`,
/// `multistable` with two or more attractors, the work of both.
pub fn merge_legs(
    mut up: PointResult,
    down: Option<PointResult>,
    s: &ClassifierSettings,
) -> PointResult {
    let rename = |r: &mut PointResult, to: StartKind| {
        for a in &mut r.attractors {
            for k in &mut a.starts {
                if *k == StartKind::Seed {
                    *k = to;
                }
            }
        }
    };
    rename(&mut up, StartKind::Up);
    let Some(mut down) = down else {
        return up;
    };
    rename(&mut down, StartKind::Down);
    let down_first = down.attractors.first().map_or(down.class, |a| a.class);
    let mut survey = Survey::new(s.attractor_rel, s.attractor_z);
    for (i, a) in up.attractors.iter().enumerate() {
        survey.place(a.fingerprint.clone(), i);
    }
    for a in down.attractors {
        let same_cycle = up
            .attractors
            .iter()
            .position(|b| b.same_by_numbers(&a).is_some());
        let known = match survey.place(a.fingerprint.clone(), usize::MAX) {
            crate::classify::Placed::Known(j) => Some(j),
            crate::classify::Placed::New(_) => {
                survey.drop_last();
                same_cycle
            }
        };
        match known {
            Some(j) => up.attractors[j].starts.extend(a.starts),
            None => {
                let mut a = a;
                if a.chain.is_empty() {
                    a.chain = down.evidence.chain.clone();
                }
                survey.place(a.fingerprint.clone(), usize::MAX);
                up.attractors.push(a);
            }
        }
    }
    up.stats += down.stats;
    up.wall_s += down.wall_s;
    let real = up
        .attractors
        .iter()
        .filter(|a| a.class != Class::Failed)
        .count();
    if real > 1 {
        up.class = Class::Multistable;
    }
    let names: Vec<String> = up
        .attractors
        .iter()
        .enumerate()
        .map(|(j, a)| {
            let starts: Vec<&str> = a.starts.iter().map(|k| k.as_str()).collect();
            format!("{} {} (from {})", j + 1, a.class, starts.join(", "))
        })
        .collect();
    up.evidence.say(format!(
        "Continuation: the down leg's seed reached {}; attractors of both legs: {}{}.",
        down_first,
        names.join("; "),
        if real > 1 { ": multistable" } else { "" }
    ));
    if up.error.is_none() {
        up.error = down.error;
    }
    up
}
