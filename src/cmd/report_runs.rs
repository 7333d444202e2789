//! Generators that read one run's file rather than a sweep's points: `lyapunov:<file>`, the
//! JSON that `peel lyapunov --json` prints (a convergence study keeps one per run), as a
//! phrase: the exponents with their standard errors, the measured time, the flow-direction
//! defect and the accepted steps; `history:<file>:<t>`, the running λ1 that
//! `peel lyapunov --history` writes, at one horizon.

use std::fs;

use anyhow::{anyhow, bail, Context, Result};
use serde_json::Value;

use super::report_blocks::Results;
use super::report_format::{grouped, secs, sig, with_error};

/// `λ = 0.0117 ± 0.0044, 0 (exact) 1/s over 3 200 s, flow-direction defect 3.34e-5 1/s,
/// 202 789 201 accepted steps`.
pub(super) fn lyapunov(results: &Results, args: &[&str]) -> Result<String> {
    let path = results.root().join(args[0]);
    let text = fs::read_to_string(&path).with_context(|| format!("{}", path.display()))?;
    let v: Value =
        serde_json::from_str(&text).with_context(|| format!("{}: not JSON", path.display()))?;
    let field = |k: &str| {
        v.get(k)
            .ok_or_else(|| anyhow!("{}: no `{k}` (not `peel lyapunov --json`?)", path.display()))
    };
    let numbers = |k: &str| -> Result<Vec<f64>> {
        field(k)?
            .as_array()
            .and_then(|a| a.iter().map(Value::as_f64).collect::<Option<Vec<f64>>>())
            .ok_or_else(|| anyhow!("{}: `{k}` is not a list of numbers", path.display()))
    };
    let (exponents, stderr) = (numbers("exponents")?, numbers("stderr")?);
    // The flow's zero, put in by construction where `zero_index` names it.
    let zero = v.get("zero_index").and_then(Value::as_u64);
    let each: Vec<String> = exponents
        .iter()
        .zip(&stderr)
        .enumerate()
        .map(|(j, (&l, &s))| match zero {
            Some(z) if z as usize == j => "0 (exact)".to_string(),
            _ if s > 0.0 => with_error(l, s),
            _ => sig(l, 4),
        })
        .collect();
    let t = field("t_measured")?.as_f64().unwrap_or(f64::NAN);
    let mut out = format!("λ = {} 1/s over {} s", each.join(", "), secs(t));
    if let Some(d) = v
        .pointer("/flow_tangent_defect/rate")
        .and_then(Value::as_f64)
    {
        out.push_str(&format!(", flow-direction defect {} 1/s", sig(d, 2)));
    }
    if let Some(n) = v.pointer("/stats/n_accepted").and_then(Value::as_u64) {
        out.push_str(&format!(", {} accepted steps", grouped(n)));
    }
    Ok(out)
}

/// The running λ1 of a `peel lyapunov --history` CSV (`t,lambda1,…`) at the last row whose
/// time is within 1 % of `t` or before it, to three digits: `0.0129`. A row is written
/// every `--history-dt`, so a horizon the file does not reach is an error, not the end.
pub(super) fn history(results: &Results, args: &[&str]) -> Result<String> {
    let path = results.root().join(args[0]);
    let t: f64 = args[1]
        .parse()
        .map_err(|_| anyhow!("report:history: `{}` is not a time", args[1]))?;
    let text = fs::read_to_string(&path).with_context(|| format!("{}", path.display()))?;
    let mut rows = text.lines();
    if !rows.next().is_some_and(|h| h.starts_with("t,")) {
        bail!("{}: not a `peel lyapunov --history` file", path.display());
    }
    let mut found: Option<Vec<f64>> = None;
    for line in rows {
        let values: Vec<f64> = line
            .split(',')
            .map(str::parse)
            .collect::<Result<_, _>>()
            .with_context(|| format!("{}: `{line}`", path.display()))?;
        if values[0] > t * 1.01 {
            break;
        }
        found = Some(values);
    }
    match found {
        Some(v) if v[0] >= t * 0.99 && v.len() > 1 => Ok(sig(v[1], 3)),
        _ => bail!("{}: no estimate at t = {t} s", path.display()),
    }
}
