//! The defaults of the point commands' settings, by the names the command line and the
//! Python package give them: one table for both front ends, which their tests compare with
//! their own arguments.

use peel_model::Constants;

use super::point::{Lyapunov, Simulate, Tolerances};

/// The defaults of `command` (`simulate`, `lyapunov`, `stability`, `classify`) by setting
/// name (`t_end`), as text; `None` for another command.
pub fn defaults(command: &str) -> Option<Vec<(&'static str, String)>> {
    let mut out = match command {
        "simulate" => simulate(),
        "lyapunov" => lyapunov(),
        "stability" | "classify" => Vec::new(),
        _ => return None,
    };
    let c = Constants::default();
    out.extend([
        ("stiffness", c.k.to_string()),
        ("radius", c.r.to_string()),
        ("distance", c.l.to_string()),
    ]);
    Some(out)
}

fn tolerances(t: &Tolerances) -> [(&'static str, String); 3] {
    [
        ("rtol", t.rtol.to_string()),
        ("atol", t.atol.to_string()),
        ("method", t.method.name().to_string()),
    ]
}

fn simulate() -> Vec<(&'static str, String)> {
    let s = Simulate::DEFAULT;
    let mut out = vec![
        ("t_end", s.t_end.to_string()),
        ("transient", s.transient.to_string()),
        ("dt", s.dt.to_string()),
        ("perturb", s.perturb.to_string()),
    ];
    out.extend(tolerances(&s.tol));
    out
}

fn lyapunov() -> Vec<(&'static str, String)> {
    let l = Lyapunov::DEFAULT;
    let mut out = vec![
        ("t_end", l.t_end.to_string()),
        ("transient", l.transient.to_string()),
        ("tangent_transient", l.tangent_transient.to_string()),
        ("k", l.k.to_string()),
        ("tau", l.tau.to_string()),
        ("blocks", l.blocks.to_string()),
        ("tangent_tol", l.tangent_tol.to_string()),
        ("perturb", l.perturb.to_string()),
        ("history_dt", l.history_dt.to_string()),
        (
            "integrator",
            match l.integrator {
                peel_lyapunov::Integrator::Rosenbrock => "rosenbrock",
                peel_lyapunov::Integrator::Ndf => "ndf",
            }
            .to_string(),
        ),
    ];
    if let Some(cap) = l.growth_cap {
        out.push(("growth_cap", cap.to_string()));
    }
    out.extend(tolerances(&l.tol));
    out
}
