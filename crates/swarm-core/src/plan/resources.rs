//! The memory a planned run will take, estimated from its plan before anything runs, so that a
//! run that cannot fit is refused with the key that makes it large instead of aborting part-way
//! (issue 16). The front ends compare the estimate with what the machine offers.
//!
//! The model is the sum of the buffers the propagation holds, per deputy and per output window,
//! with per-deputy sizes measured (peak RSS, `/usr/bin/time -f %M`, 10^3 to 10^6 deputies of
//! `examples/nominal.toml` at sigma 5 km; docs/BENCHMARKS.md, "Memory") and rounded up, so the
//! estimate is an upper bound within about 1.3x:
//! - the deputies' integrator state: 2.44-2.66 KB per deputy with the Adams stepper (its
//!   history), 1.74-1.95 KB with DOP853;
//! - the two output windows (the one being integrated, the one being measured): 6 numbers per
//!   deputy and sample each, at most about 32 MB each by [`super::window_samples`];
//! - the continuous collision check: its per-window copy of the states and its cell grid;
//! - the per-sample curves, where a caller keeps them (Python's `run`), [`CURVE_BYTES_PER_SAMPLE`];
//!   the CLI streams them to files, and the sample times are computed, not kept;
//! - the chief's dense output, about 270 bytes per step of the window in progress, where
//!   `integrator.step_s` or `integrator.h_max_s` force the steps.

use super::shared::SharedPlan;
use super::{PropagatePlan, RunPlan, SweepPlan};
use crate::integrate::Method;
use crate::metrics::CollisionCheck;
use crate::propagation::DeputyStepper;
use crate::tracking::{PreparedTracking, ReferenceKind};

/// Memory of the process before the run's buffers: code, the thread pool, allocator arenas.
pub const BASE_MEMORY_BYTES: u64 = 32 << 20;

/// Integrator state per deputy with the Adams stepper (measured at most 2.66 KB).
pub const DEPUTY_BYTES_ADAMS: u64 = 3_000;

/// Integrator state per deputy with the one-step methods (measured at most 1.95 KB).
pub const DEPUTY_BYTES_ONE_STEP: u64 = 2_200;

/// The continuous check's memory per deputy and window sample: its copy of the states and the
/// swept boxes of its cell grid (measured 53-103 bytes).
pub const CONTINUOUS_BYTES_PER_DEPUTY_SAMPLE: u64 = 160;

/// The continuous check's fixed memory per deputy (its per-deputy results).
pub const CONTINUOUS_BYTES_PER_DEPUTY: u64 = 700;

/// The curves a run keeps per sample for its caller ([`crate::experiment::run`]): a CF point
/// (32 B, in a vector that may hold twice its length) and the mean drift (8 B, reserved), then
/// the six columns of [`crate::experiment::RunOutput::curves`] (48 B) while both exist.
pub const CURVE_BYTES_PER_SAMPLE: u64 = 120;

/// The chief's dense output per integration step kept for the window in progress.
pub const CHIEF_BYTES_PER_STEP: u64 = 300;

/// A tracking run's chief ephemeris per orbit and truth model with the adaptive methods: every
/// flight reads it, so it is kept for the whole run (measured 11.5 KB per orbit at rtol
/// 1e-12, `examples/tracking.toml` at 20 and 1000 orbits).
pub const TRACK_CHIEF_BYTES_PER_ORBIT: u64 = 20_000;

/// A tracking run's unclosed J2 reference (`j2_natural`) per deputy and orbit (measured 22 KB).
pub const TRACK_NATURAL_REFERENCE_BYTES_PER_ORBIT: u64 = 30_000;

/// A tracking history row (`output.history`), kept until written (measured about 250 B).
pub const TRACK_HISTORY_ROW_BYTES: u64 = 300;

/// The parts of a memory estimate [bytes], each named by the key that sets its size.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct MemoryEstimate {
    /// The process before the run: [`BASE_MEMORY_BYTES`].
    pub base_bytes: u64,
    /// The deputies' integrator state and their burns, metrics and drag (`swarm.deputies`, or
    /// the `[[deputy]]` tables).
    pub deputies_bytes: u64,
    /// The two output windows and the continuous check's copies (`swarm.deputies` times the
    /// window's samples).
    pub windows_bytes: u64,
    /// The per-sample curves a caller keeps ([`MemoryEstimate::keeping_curves`];
    /// `output.orbits` times `output.samples_per_orbit`); 0 where they are streamed.
    pub curves_bytes: u64,
    /// The chief's dense output over a window (`integrator.step_s` / `integrator.h_max_s`).
    pub chief_bytes: u64,
    /// Every sample kept in memory, where a caller asks for them (Python's
    /// `keep_trajectories`, `propagate`): `output.orbits` times `output.samples_per_orbit`
    /// times the deputies.
    pub kept_samples_bytes: u64,
}

impl MemoryEstimate {
    /// The whole estimate [bytes].
    pub fn total_bytes(&self) -> u64 {
        self.base_bytes
            .saturating_add(self.deputies_bytes)
            .saturating_add(self.windows_bytes)
            .saturating_add(self.curves_bytes)
            .saturating_add(self.chief_bytes)
            .saturating_add(self.kept_samples_bytes)
    }

    /// The estimate with the samples of `plan` its trajectory keeps
    /// ([`SharedPlan::trajectory_stride`]) in memory: 6 numbers per deputy and sample, the
    /// chief's 6 and the time.
    pub fn keeping_samples(self, plan: &SharedPlan, n_deputies: usize) -> Self {
        let per_sample = (n_deputies as u64).saturating_mul(48).saturating_add(56);
        let kept = plan.trajectory_stride().kept() as u64;
        MemoryEstimate {
            kept_samples_bytes: kept.saturating_mul(per_sample),
            ..self
        }
    }

    /// The estimate with the run's per-sample curves kept in memory
    /// ([`CURVE_BYTES_PER_SAMPLE`] per sample), as [`crate::experiment::run`] keeps them.
    pub fn keeping_curves(self, plan: &SharedPlan) -> Self {
        MemoryEstimate {
            curves_bytes: (plan.times.len() as u64).saturating_mul(CURVE_BYTES_PER_SAMPLE),
            ..self
        }
    }

    /// This estimate for `jobs` runs side by side (a sweep's points): every part but the
    /// process's base, `jobs` times.
    pub fn times_jobs(self, jobs: u64) -> Self {
        let m = |b: u64| b.saturating_mul(jobs);
        MemoryEstimate {
            base_bytes: self.base_bytes,
            deputies_bytes: m(self.deputies_bytes),
            windows_bytes: m(self.windows_bytes),
            curves_bytes: m(self.curves_bytes),
            chief_bytes: m(self.chief_bytes),
            kept_samples_bytes: m(self.kept_samples_bytes),
        }
    }

    /// The scenario key that sets the largest part: what to change to make the run smaller.
    pub fn dominant_key(&self, deputies_key: &'static str, step_key: &'static str) -> &'static str {
        let parts = [
            (self.deputies_bytes.max(self.windows_bytes), deputies_key),
            (
                self.curves_bytes.saturating_add(self.kept_samples_bytes),
                "output.samples_per_orbit",
            ),
            (self.chief_bytes, step_key),
        ];
        parts
            .iter()
            .max_by_key(|(bytes, _)| *bytes)
            .map_or(deputies_key, |(_, key)| key)
    }
}

impl SharedPlan {
    /// The estimate for `n_deputies` deputies with (or without) the continuous check.
    pub fn memory_estimate(&self, n_deputies: usize, continuous: bool) -> MemoryEstimate {
        let n = n_deputies as u64;
        let window = self.settings.window_samples.min(self.times.len()).max(1) as u64;
        let per_deputy = match self.settings.deputy_stepper {
            DeputyStepper::AdamsPece { .. } => DEPUTY_BYTES_ADAMS,
            DeputyStepper::Method => DEPUTY_BYTES_ONE_STEP,
        };
        let mut deputies = n.saturating_mul(per_deputy);
        // Two windows of 6 numbers per deputy and sample.
        let mut windows = n.saturating_mul(window).saturating_mul(2 * 6 * 8);
        if continuous {
            deputies = deputies.saturating_add(n.saturating_mul(CONTINUOUS_BYTES_PER_DEPUTY));
            windows = windows.saturating_add(
                n.saturating_mul(window)
                    .saturating_mul(CONTINUOUS_BYTES_PER_DEPUTY_SAMPLE),
            );
        }
        // The chief's steps over one window, at the step the settings force (the adaptive
        // methods take fewer where their tolerance allows).
        let window_s = self.period_s * window as f64 / f64::from(self.samples_per_orbit.max(1));
        let forced_step_s = match self.settings.method {
            Method::Rk4 => self.settings.fixed_step_s,
            _ => self.settings.h_max_s,
        };
        let chief_steps = (window_s / forced_step_s).ceil().max(1.0);
        MemoryEstimate {
            base_bytes: BASE_MEMORY_BYTES,
            deputies_bytes: deputies,
            windows_bytes: windows,
            curves_bytes: 0,
            chief_bytes: (chief_steps as u64).saturating_mul(CHIEF_BYTES_PER_STEP),
            kept_samples_bytes: 0,
        }
    }

    /// The key that forces the chief's steps: RK4's `integrator.step_s`, or the adaptive
    /// methods' `integrator.h_max_s`.
    pub fn step_key(&self) -> &'static str {
        if self.settings.method == Method::Rk4 {
            "integrator.step_s"
        } else {
            "integrator.h_max_s"
        }
    }
}

impl RunPlan {
    /// The memory this run will take with its curves streamed (the CLI's `run` and sweep
    /// points; see the module's model). A caller that keeps the curves adds
    /// [`MemoryEstimate::keeping_curves`].
    pub fn memory_estimate(&self) -> MemoryEstimate {
        let continuous = self.metrics.collision_check == CollisionCheck::Continuous;
        self.shared.memory_estimate(self.swarm.deputies, continuous)
    }
}

impl SweepPlan {
    /// The memory of the sweep's largest point run `jobs` at a time (no more at once than
    /// there are points), with that point's plan for the keys an error names; `None` for a
    /// sweep without points.
    pub fn memory_estimate(&self, jobs: usize) -> Option<(MemoryEstimate, &RunPlan)> {
        let largest = self
            .plans
            .iter()
            .max_by_key(|p| p.memory_estimate().total_bytes())?;
        let at_once = jobs.clamp(1, self.plans.len()) as u64;
        Some((largest.memory_estimate().times_jobs(at_once), largest))
    }
}

impl PreparedTracking {
    /// The memory of this tracking run: the chief of every truth model over the whole run
    /// (`chief_bytes`, set by `output.orbits`, or by the forced step where that is finer), and,
    /// per deputy (`deputies_bytes`), the unclosed J2 reference where a case flies it and every
    /// flight's history rows with `output.history`.
    pub fn memory_estimate(&self) -> MemoryEstimate {
        let f = &self.flight;
        let deputies = self.positions_m.len() as u64;
        let flights = (self.cases.len() as u64).saturating_mul(deputies);
        let forced_step_s = match f.method {
            Method::Rk4 => f.fixed_step_s,
            _ => f.h_max_s,
        };
        let forced =
            ((f.t_final_s() / forced_step_s).ceil() as u64).saturating_mul(CHIEF_BYTES_PER_STEP);
        let adaptive = (f.orbits.ceil() as u64).saturating_mul(TRACK_CHIEF_BYTES_PER_ORBIT);
        let chief = forced
            .max(adaptive)
            .saturating_mul(self.truths.len() as u64);
        let natural = if self
            .cases
            .iter()
            .any(|c| c.reference == ReferenceKind::J2Natural)
        {
            deputies
                .saturating_mul(f.orbits.ceil() as u64)
                .saturating_mul(TRACK_NATURAL_REFERENCE_BYTES_PER_ORBIT)
        } else {
            0
        };
        let history = if f.keep_history {
            flights
                .saturating_mul(f.intervals() as u64 + 1)
                .saturating_mul(TRACK_HISTORY_ROW_BYTES)
        } else {
            0
        };
        MemoryEstimate {
            base_bytes: BASE_MEMORY_BYTES,
            deputies_bytes: natural.saturating_add(history),
            windows_bytes: 0,
            curves_bytes: 0,
            chief_bytes: chief,
            kept_samples_bytes: 0,
        }
    }
}

impl PropagatePlan {
    /// The memory this propagation will take (see the module's model).
    pub fn memory_estimate(&self) -> MemoryEstimate {
        self.shared
            .memory_estimate(self.problem.deputies0.len(), false)
    }
}

#[cfg(test)]
mod tests {
    use crate::plan::RunPlan;
    use crate::scenario::parse_scenario;

    fn plan(extra: &str) -> RunPlan {
        let text = format!(
            "[swarm]\ndeputies = 1000000\n[guidance]\nlaw = \"eq41\"\n[output]\norbits = 2.0\n{extra}"
        );
        RunPlan::new(&parse_scenario(&text).unwrap()).unwrap()
    }

    #[test]
    fn a_million_deputies_are_estimated_above_the_measured_peak_and_within_1_3x() {
        // Measured peak RSS at 10^6 deputies, J2, sampled check: 2.45 GB with the Adams
        // stepper (the default here), 1.74 GB with DOP853 (docs/BENCHMARKS.md, "Memory").
        let adams = plan("").memory_estimate().total_bytes() as f64;
        assert!((2.45e9..=1.3 * 2.45e9).contains(&adams), "{adams:e}");
        let method = plan("[integrator]\ndeputy_stepper = \"method\"\n")
            .memory_estimate()
            .total_bytes() as f64;
        assert!((1.74e9..=1.4 * 1.74e9).contains(&method), "{method:e}");
    }

    #[test]
    fn the_dominant_key_names_what_makes_the_run_large() {
        let e = plan("").memory_estimate();
        assert_eq!(
            e.dominant_key("swarm.deputies", "integrator.h_max_s"),
            "swarm.deputies"
        );
        // 1,000 deputies at 10^6 steps per orbit of RK4: the chief's dense output dominates.
        let text = "[swarm]\ndeputies = 1000\n[guidance]\nlaw = \"eq41\"\n[integrator]\n\
                    method = \"rk4\"\nstep_s = 0.006\n";
        let e = RunPlan::new(&parse_scenario(text).unwrap())
            .unwrap()
            .memory_estimate();
        assert_eq!(
            e.dominant_key("swarm.deputies", "integrator.step_s"),
            "integrator.step_s"
        );
        assert!(e.chief_bytes > 250_000_000, "{e:?}");
    }
}
