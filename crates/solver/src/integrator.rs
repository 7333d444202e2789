//! The one place that turns a choice of integrator into a running one: [`Integrator`], the
//! choice as settings files record it, [`IntegratorConfig`], the choice with its
//! method's settings, and [`IntegratorConfig::run`], which builds the chosen integrator and
//! hands it to a [`Task`] written once over [`TangentFlow`] (and so over [`crate::Stepper`]).

use serde::{Deserialize, Serialize};

use crate::{Bdf, BdfConfig, JacobianDerivative, Rodas, RodasConfig, SolverError, TangentFlow};

/// Which integrator carries the state (and the tangent columns), as settings record it.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, schemars::JsonSchema,
)]
#[serde(rename_all = "snake_case")]
pub enum Integrator {
    /// [`Rodas`] with the configuration's method.
    #[default]
    Rosenbrock,
    /// [`Bdf`], the variable-order NDF (the flow column of the exact zero is put in with its
    /// history).
    Ndf,
}

impl Integrator {
    pub fn is_default(&self) -> bool {
        *self == Integrator::default()
    }

    /// This choice with the settings of `cfg`: all of them for Rodas, its [`crate::Common`]
    /// ones for the NDF (orders 1–5).
    pub fn configure(self, cfg: &RodasConfig) -> IntegratorConfig {
        match self {
            Integrator::Rosenbrock => IntegratorConfig::Rosenbrock(cfg.clone()),
            Integrator::Ndf => IntegratorConfig::Ndf(BdfConfig::ndf(cfg.common.clone())),
        }
    }
}

/// An integrator and its settings.
#[derive(Debug, Clone, PartialEq)]
pub enum IntegratorConfig {
    Rosenbrock(RodasConfig),
    /// The NDF or the BDF, as the configuration's formula says.
    Ndf(BdfConfig),
}

/// Work to do with an integrator of the configured kind, whichever it is: `make` starts one
/// at a time and state (a run may start more than one, e.g. a fresh one after a transient).
pub trait Task<const N: usize> {
    type Output;
    fn run<S: TangentFlow<N>>(
        self,
        make: impl Fn(f64, [f64; N]) -> Result<S, SolverError>,
    ) -> Self::Output;
}

impl IntegratorConfig {
    /// `task` with the configured integrator over `problem`.
    pub fn run<P: JacobianDerivative<N>, T: Task<N>, const N: usize>(
        &self,
        problem: &P,
        task: T,
    ) -> T::Output {
        match self {
            IntegratorConfig::Rosenbrock(cfg) => {
                task.run(|t, y| Rodas::new(problem, cfg.clone(), t, y))
            }
            IntegratorConfig::Ndf(cfg) => task.run(|t, y| Bdf::new(problem, cfg.clone(), t, y)),
        }
    }
}
