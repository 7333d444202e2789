//! The flags of `peel bifurcation` and their validation into a [`BifurcationDef`].

use std::path::PathBuf;

use clap::{Args, ValueEnum};
use peel_sweep::bifurcation::{BifurcationDef, ParamAxis, Variable};

use crate::report::UsageError;

#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum VariableArg {
    Force,
    Alpha,
    Omega,
    U,
    V,
}

#[derive(Debug, Args)]
pub struct BifurcationArgs {
    /// Moment of inertia I (kg m²): a value, or FROM:TO for the parameter walked.
    #[arg(short = 'I', long, value_name = "I|FROM:TO")]
    pub inertia: String,
    /// Mass m of the stretched tape (kg): a value, or FROM:TO.
    #[arg(short = 'm', long, value_name = "M|FROM:TO")]
    pub mass: String,
    /// Pull velocity V (m/s): a value, or FROM:TO.
    #[arg(short = 'V', long, value_name = "V|FROM:TO")]
    pub velocity: String,
    /// Values along the line, both ends included.
    #[arg(long, default_value_t = 100)]
    pub steps: usize,
    /// Log-spaced values.
    #[arg(long)]
    pub log: bool,
    /// Walk down the values as well as up (two legs, in parallel).
    #[arg(long)]
    pub both_ways: bool,
    /// The state variable recorded at the upward crossings of v = V.
    #[arg(long, value_enum, default_value_t = VariableArg::Force)]
    pub variable: VariableArg,
    /// State-only transient at every value seeded by its neighbour (s).
    #[arg(long, default_value_t = 200.0)]
    pub transient: f64,
    /// State-only transient at each leg's first value, from the perturbed fixed point (s).
    #[arg(long, default_value_t = 600.0)]
    pub first_transient: f64,
    /// Time over which the section is recorded (s).
    #[arg(long, default_value_t = 100.0)]
    pub record: f64,
    /// Time over which λ1 is measured after the record (s); 0: no λ1.
    #[arg(long, default_value_t = 100.0)]
    pub lyapunov: f64,
    #[arg(long, default_value_t = 1e-8)]
    pub rtol: f64,
    #[arg(long, default_value_t = 1e-10)]
    pub atol: f64,
    /// Tolerance of the tangent columns.
    #[arg(long, default_value_t = 1e-6)]
    pub tangent_tol: f64,
    /// Section values kept per point (the last ones).
    #[arg(long, default_value_t = 300)]
    pub max_points: usize,
    /// Each leg's first start: the fixed point with v raised by this fraction.
    #[arg(long, default_value_t = 0.01)]
    pub perturb: f64,
    /// Output directory (bifurcation.json, bifurcation.jsonl, bifurcation.svg/png).
    #[arg(short, long, value_name = "DIR", default_value = "results/bifurcation")]
    pub out: PathBuf,
    /// Move a directory holding another line aside (to DIR.old-N) and start afresh.
    #[arg(long)]
    pub force_new: bool,
    /// Draw the figure from the points already in DIR (a run stopped part-way included);
    /// compute nothing.
    #[arg(long)]
    pub draw_only: bool,
    /// Plain log lines instead of the progress bar.
    #[arg(short, long)]
    pub quiet: bool,
}

/// A value or a `FROM:TO` range of one parameter.
fn value_or_range(name: &str, s: &str) -> Result<(f64, Option<f64>), UsageError> {
    let num = |x: &str| {
        x.trim()
            .parse::<f64>()
            .map_err(|_| UsageError(format!("--{name} {s}: `{x}` is not a number")))
    };
    match s.split_once(':') {
        Some((a, b)) => Ok((num(a)?, Some(num(b)?))),
        None => Ok((num(s)?, None)),
    }
}

impl BifurcationArgs {
    pub fn definition(&self) -> Result<BifurcationDef, UsageError> {
        let i = value_or_range("inertia", &self.inertia)?;
        let m = value_or_range("mass", &self.mass)?;
        let v = value_or_range("velocity", &self.velocity)?;
        let ranged: Vec<(ParamAxis, f64, f64)> = [
            (ParamAxis::Inertia, i),
            (ParamAxis::Mass, m),
            (ParamAxis::Velocity, v),
        ]
        .into_iter()
        .filter_map(|(a, (from, to))| to.map(|to| (a, from, to)))
        .collect();
        let [(axis, from, to)] = ranged[..] else {
            return Err(UsageError(format!(
                "give exactly one parameter as FROM:TO (the one walked), got {}",
                ranged.len()
            )));
        };
        let def = BifurcationDef {
            axis,
            from,
            to,
            steps: self.steps,
            log: self.log,
            both_ways: self.both_ways,
            inertia: i.0,
            mass: m.0,
            velocity: v.0,
            variable: match self.variable {
                VariableArg::Force => Variable::Force,
                VariableArg::Alpha => Variable::Alpha,
                VariableArg::Omega => Variable::Omega,
                VariableArg::U => Variable::U,
                VariableArg::V => Variable::V,
            },
            transient: self.transient,
            first_transient: self.first_transient,
            record: self.record,
            lyapunov: self.lyapunov,
            rtol: self.rtol,
            atol: self.atol,
            tangent_tol: self.tangent_tol,
            max_points: self.max_points,
            perturb: self.perturb,
        };
        match def.invalid() {
            Some(m) => Err(UsageError(m)),
            None => Ok(def),
        }
    }
}
