use serde::{Deserialize, Serialize};

/// Work counters of an integration (diffsol/Hairer style).
#[derive(
    Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema,
)]
pub struct Stats {
    /// Step attempts (accepted + rejected).
    pub n_steps: u64,
    pub n_accepted: u64,
    /// Rejected by the error test or because a stage left the domain.
    pub n_rejected: u64,
    /// Of `n_rejected`, those where a stage left the domain (e.g. `v <= 0`).
    pub n_domain_rejections: u64,
    pub n_rhs: u64,
    pub n_jac: u64,
    /// Evaluations of the Jacobian's derivative (tangent integration only).
    pub n_jac_derivative: u64,
    pub n_lu: u64,
    /// Triangular solves with one right-hand side.
    pub n_solve: u64,
    /// Steps shortened by the tangent growth cap ([`crate::RodasConfig::tangent_growth_cap`]).
    #[serde(default)]
    pub n_growth_capped: u64,
}

impl std::ops::AddAssign for Stats {
    fn add_assign(&mut self, o: Stats) {
        self.n_steps += o.n_steps;
        self.n_accepted += o.n_accepted;
        self.n_rejected += o.n_rejected;
        self.n_domain_rejections += o.n_domain_rejections;
        self.n_rhs += o.n_rhs;
        self.n_jac += o.n_jac;
        self.n_jac_derivative += o.n_jac_derivative;
        self.n_lu += o.n_lu;
        self.n_solve += o.n_solve;
        self.n_growth_capped += o.n_growth_capped;
    }
}

impl std::ops::Sub for Stats {
    type Output = Stats;
    /// The work between two snapshots of the same solver's counters (`later - earlier`).
    fn sub(self, o: Stats) -> Stats {
        Stats {
            n_steps: self.n_steps - o.n_steps,
            n_accepted: self.n_accepted - o.n_accepted,
            n_rejected: self.n_rejected - o.n_rejected,
            n_domain_rejections: self.n_domain_rejections - o.n_domain_rejections,
            n_rhs: self.n_rhs - o.n_rhs,
            n_jac: self.n_jac - o.n_jac,
            n_jac_derivative: self.n_jac_derivative - o.n_jac_derivative,
            n_lu: self.n_lu - o.n_lu,
            n_solve: self.n_solve - o.n_solve,
            n_growth_capped: self.n_growth_capped - o.n_growth_capped,
        }
    }
}
