//! Where a figure goes: [`Output`], a directory for `<stem>.svg`, `.png` and `.json`, and a
//! sink for progress lines (the front end decides where they are printed).

use std::path::{Path, PathBuf};

use peel_model::Params;
use peel_solver::RodasConfig;

use crate::text::{point_label, LabelStyle};
use crate::{ode_trajectory, Figure, FigureError, FigureFiles, Sampling, Trajectory};

/// An output directory and the sink of the progress lines.
pub struct Output<'a> {
    dir: PathBuf,
    log: &'a dyn Fn(&str),
}

impl std::fmt::Debug for Output<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Output").field("dir", &self.dir).finish()
    }
}

impl<'a> Output<'a> {
    /// Figures go to `dir` (created when the first is written), progress lines to `log`.
    pub fn new(dir: impl Into<PathBuf>, log: &'a dyn Fn(&str)) -> Self {
        Self {
            dir: dir.into(),
            log,
        }
    }

    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// One progress line.
    pub fn log(&self, line: &str) {
        (self.log)(line)
    }

    /// Saves `fig` as `<stem>.svg` and `<stem>.png`.
    pub fn figure(&self, fig: &Figure, stem: &str) -> Result<FigureFiles, FigureError> {
        let files = fig.save(&self.dir, stem)?;
        self.log(&format!(
            "wrote {} and {}",
            files.svg.display(),
            files.png.display()
        ));
        Ok(files)
    }

    /// Writes the numbers behind a figure as `<stem>.json` (pretty-printed).
    pub fn json(&self, stem: &str, value: &serde_json::Value) -> Result<(), FigureError> {
        std::fs::create_dir_all(&self.dir).map_err(|e| FigureError::io("create", &self.dir, e))?;
        let path = self.dir.join(format!("{stem}.json"));
        let text = serde_json::to_string_pretty(value).expect("a JSON value serialises") + "\n";
        std::fs::write(&path, text).map_err(|e| FigureError::io("write", &path, e))
    }

    /// [`ode_trajectory`], with a progress line; an error names the point.
    pub(crate) fn ode(
        &self,
        p: Params,
        cfg: &RodasConfig,
        perturb: f64,
        sampling: &Sampling,
    ) -> Result<Trajectory, FigureError> {
        let label = point_label(p.inertia, p.mass, p.velocity, LabelStyle::Short);
        let tr = ode_trajectory(p, cfg, perturb, sampling).map_err(|e| FigureError::At {
            point: label.clone(),
            error: Box::new(e),
        })?;
        self.log(&format!(
            "{label}: {} s to {} s, {} steps, {} points, {:.1} s wall",
            sampling.transient,
            sampling.t_end,
            tr.stats.n_steps,
            tr.len(),
            tr.wall_s
        ));
        Ok(tr)
    }
}
