//! The closed-loop formation simulation of Vadali et al.'s simulation section: a chief and PCO
//! deputies propagated by the inertial J2 truth model ([`InertialBodies`]), each deputy
//! controlled by the LQR with feed-forward of Eq. 72 on its filtered relative state.
//!
//! Loop, at every control step `t_k = k dt` (zero-order hold):
//! 1. the chief's and the deputies' ECI states are filtered ([`AveragingFilter`]);
//! 2. `u = u_c - K [x - x_r; x' - x_r']` (Eq. 72) with the feed-forward `u_c` (Eqs. 55, 60, or
//!    53-55 with radial thrust) and the reference `x_r` (Eqs. 51-52 with 61, or 50-52);
//! 3. `u` is held constant in the chief's LVLH axes over `[t_k, t_k + dt]`, and the truth model
//!    is integrated over that interval (DOP853, steps never cross a control update);
//! 4. the cost `int (u_y^2 + u_z^2 [+ u_x^2]) dt` (Eq. 65 summed over time) is accumulated exactly
//!    for the held control.
//!
//! With `control = None` the deputies fly free (Figs. 1-3).

use super::filter::{AveragingFilter, FilterKind, MeanHistory, MeanState, ReferenceBias};
use super::fuel::{
    alpha_dot_formation_optimum_eq69_rad_s, alpha_dot_satellite_optimum_eq70_rad_s,
    predicted_cost_m2_s3,
};
use super::lqr::{design_hcw_lqr, HcwLqr, LqrWeights};
use super::model::ChiefRates;
use super::reference::{ForcingPhase, ReferenceMotion};
use crate::dynamics::array6;
use crate::dynamics::{DynamicsError, InertialBodies};
use crate::error::ErrorKind;
use crate::formation::pco::{gravity_field, pco_formation, LvlhFrame, PcoFormation};
use crate::formation::{ElementsError, J2Model, OrbitElements, PcoDesign, PcoError, RateMatching};
use crate::frames::CartesianState;
use crate::integrate::{
    ErrorNorm, Integrator, IntegratorOptions, Method, OdeSystem, Outcome, Stats,
};
use crate::propagation::{Body, Failure, SinkError};
use rayon::prelude::*;
use std::time::Instant;

/// Seconds per Julian year, for the yearly extrapolation of costs [s].
pub const YEAR_S: f64 = 365.25 * 86400.0;

/// How the control-induced phase rate alpha' is chosen.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PhaseRate {
    /// alpha' = 0 (no fuel balancing).
    Zero,
    /// The formation optimum of Eq. 69, the same for every deputy.
    FormationOptimum,
    /// Each deputy's own optimum, Eq. 70.
    SatelliteOptimum,
    /// A given value [rad/s].
    Fixed(f64),
}

/// The controller's settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ControlSettings {
    /// The phase rate.
    pub phase_rate: PhaseRate,
    /// Radial thrust allowed (3-axis LQR, Eqs. 50, 53-55) or not (Eqs. 55, 59-61).
    pub radial_thrust: bool,
    /// Whether the feed-forward is added (Eq. 72) or the LQR acts alone.
    pub feedforward: bool,
    /// The state the feedback sees.
    pub filter: FilterKind,
    /// The radial offset of the reference.
    pub reference_bias: ReferenceBias,
    /// Which alpha enters the node forcing (Eq. 55) and the radial bias (Eq. 64).
    pub forcing_phase: ForcingPhase,
    /// LQR weights relative to the paper's.
    pub weights: LqrWeights,
    /// Interval between recomputations of the filter's short-periodic averages [s].
    pub bias_refresh_s: f64,
}

/// A formation simulation.
#[derive(Clone, Debug, PartialEq)]
pub struct FormationSimulation {
    /// Gravity model (the truth model and the theory use the same constants).
    pub model: J2Model,
    /// The chief's mean elements at t = 0.
    pub chief_mean: OrbitElements,
    /// One PCO design per deputy.
    pub designs: Vec<PcoDesign>,
    /// The semi-major-axis matching of the initial conditions.
    pub rate_matching: RateMatching,
    /// The controller (`None`: free flight).
    pub control: Option<ControlSettings>,
    /// Length of the run [s].
    pub duration_s: f64,
    /// Control update interval (zero-order hold) [s].
    pub control_step_s: f64,
    /// Control steps between recorded samples (states and cumulative costs).
    pub sample_every: usize,
    /// Every control step up to this time is recorded in the control history [s].
    pub history_s: f64,
    /// Method of the truth integration (`integrator.method`, default DOP853).
    pub method: Method,
    /// Relative tolerance of the truth integration.
    pub rtol: f64,
    /// Absolute tolerance of the truth integration [m, m/s].
    pub atol: f64,
    /// Fewest deputies for which the filter runs in parallel
    /// ([`DEFAULT_PARALLEL_MIN_DEPUTIES`]). Below it every control update runs serially: the
    /// fork-join of each update costs more than a few deputies' filtering saves. The numbers
    /// are the same either way.
    pub parallel_min_deputies: usize,
}

/// The default of [`FormationSimulation::parallel_min_deputies`]. On 2 cores the parallel
/// filter never paid (docs/BENCHMARKS.md): the paper's seven deputies over 1500 orbits take
/// 2.0 s serially and 2.7 s in parallel, and 8, 16 and 32 deputies over 300 orbits
/// 0.52/0.54, 0.94/1.00 and 1.71/1.72 s. Larger formations on more cores are untested.
pub const DEFAULT_PARALLEL_MIN_DEPUTIES: usize = 64;

/// A failure of the simulation.
#[derive(Debug, thiserror::Error)]
pub enum SimulationError {
    /// An invalid setting.
    #[error("{0}")]
    Config(String),
    /// The PCO design failed.
    #[error("PCO design: {0}")]
    Design(#[from] PcoError),
    /// The LQR design failed.
    #[error("LQR design: {0}")]
    Lqr(#[from] super::care::CareError),
    /// The filter failed (elements outside the Brouwer-Lyddane domain).
    #[error("filter at t = {t_s} s: {error}")]
    Filter {
        /// Time [s].
        t_s: f64,
        /// Cause.
        error: ElementsError,
    },
    /// The truth integration failed.
    #[error("integration: {}", .0.describe())]
    Integration(Failure),
    /// The progress callback asked to stop.
    #[error("cancelled at t = {t_s} s")]
    Cancelled {
        /// Time reached [s].
        t_s: f64,
    },
    /// The sink of the samples failed (e.g. writing a file).
    #[error("writing samples: {0}")]
    Sink(SinkError),
}

impl SimulationError {
    /// The class of the error.
    pub fn kind(&self) -> ErrorKind {
        match self {
            SimulationError::Config(_) | SimulationError::Design(_) | SimulationError::Lqr(_) => {
                ErrorKind::Input
            }
            SimulationError::Filter { .. } => ErrorKind::ModelDomain,
            SimulationError::Integration(f) => f.kind.error_kind(),
            SimulationError::Cancelled { .. } => ErrorKind::Cancelled,
            SimulationError::Sink(_) => ErrorKind::Output,
        }
    }

    /// The integration failure (what, when), if the run failed in one.
    pub fn failure(&self) -> Option<&Failure> {
        match self {
            SimulationError::Integration(f) => Some(f),
            _ => None,
        }
    }
}

/// Recorded samples at one time.
#[derive(Clone, Debug, PartialEq)]
pub struct Sample {
    /// Time [s].
    pub t_s: f64,
    /// Cumulative cost of each deputy up to `t_s` [m^2/s^3].
    pub cost_m2_s3: Vec<f64>,
    /// True (osculating) LVLH state of each deputy [m, m/s].
    pub relative: Vec<[f64; 6]>,
    /// Filtered state of each deputy (the true state without control) [m, m/s].
    pub filtered: Vec<[f64; 6]>,
    /// Reference state of each deputy (zeros without control) [m, m/s].
    pub reference: Vec<[f64; 6]>,
}

/// One control update of one deputy.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ControlRecord {
    /// Time [s].
    pub t_s: f64,
    /// Deputy index.
    pub deputy: usize,
    /// Total control `[u_x, u_y, u_z]` [m/s^2].
    pub total_m_s2: [f64; 3],
    /// Its feed-forward part [m/s^2].
    pub feedforward_m_s2: [f64; 3],
}

/// Per-deputy results.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DeputySummary {
    /// Initial phase alpha(0) [rad].
    pub alpha0_rad: f64,
    /// The phase rate used [rad/s].
    pub alpha_dot_rad_s: f64,
    /// Total cost over the run [m^2/s^3].
    pub cost_m2_s3: f64,
    /// The cost extrapolated to a year [m^2/s^3 per year].
    pub cost_per_year_m2_s3: f64,
    /// Eq. 66 with the rotating phase, integrated over the run, per year (no radial thrust).
    pub predicted_per_year_m2_s3: f64,
    /// RMS of the filtered position error |x - x_r| over the run [m].
    pub rms_tracking_m: f64,
    /// Largest filtered position error [m].
    pub max_tracking_m: f64,
    /// Largest distance of the recorded samples' (y, z) from the PCO's circle,
    /// `max |sqrt(y^2 + z^2) - rho|` [m].
    pub max_yz_circle_error_m: f64,
}

/// Where a simulation's recorded samples and control history go as they are made: the CLI
/// writes them to files, so a long run keeps none of them in memory.
pub trait FormationSink {
    /// A recorded sample (every `sample_every` control steps, and the last).
    ///
    /// # Errors
    /// An error stops the run with [`SimulationError::Sink`].
    fn on_sample(&mut self, sample: &Sample) -> Result<(), SinkError>;

    /// The control records of one update, one per deputy (up to `history_s`).
    ///
    /// # Errors
    /// As [`FormationSink::on_sample`].
    fn on_controls(&mut self, records: &[ControlRecord]) -> Result<(), SinkError>;
}

/// The result of a simulation.
#[derive(Clone, Debug, PartialEq)]
pub struct SimulationResult {
    /// The formation at t = 0.
    pub formation: PcoFormation,
    /// The chief's rates.
    pub rates: ChiefRates,
    /// The LQR (with control).
    pub lqr: Option<HcwLqr>,
    /// Recorded samples.
    pub samples: Vec<Sample>,
    /// Control history up to `history_s`.
    pub history: Vec<ControlRecord>,
    /// Per-deputy results.
    pub deputies: Vec<DeputySummary>,
    /// Length of the run [s].
    pub duration_s: f64,
    /// Integrator work.
    pub stats: Stats,
    /// Wall time of the loop [s].
    pub wall_time_s: f64,
}

impl SimulationResult {
    /// The total cost of the formation per year [m^2/s^3 per year].
    pub fn formation_cost_per_year_m2_s3(&self) -> f64 {
        self.deputies.iter().map(|d| d.cost_per_year_m2_s3).sum()
    }

    /// Eq. 66's prediction of the same [m^2/s^3 per year].
    pub fn predicted_formation_cost_per_year_m2_s3(&self) -> f64 {
        self.deputies
            .iter()
            .map(|d| d.predicted_per_year_m2_s3)
            .sum()
    }
}

/// The truth model with a control acceleration per deputy, held in the chief's LVLH axes.
/// Body 0 is the chief; `controls[j]` acts on body `j + 1`.
#[derive(Clone, Debug, PartialEq)]
pub struct ControlledBodies {
    /// Gravity (and drag, unused here) of every body.
    pub bodies: InertialBodies,
    /// LVLH control accelerations `[u_x, u_y, u_z]` of the deputies [m/s^2].
    pub controls: Vec<[f64; 3]>,
}

impl OdeSystem for ControlledBodies {
    type Error = DynamicsError;

    fn dim(&self) -> usize {
        self.bodies.dim()
    }

    fn rhs(&self, t: f64, y: &[f64], dydt: &mut [f64]) -> Result<(), DynamicsError> {
        self.bodies.rhs(t, y, dydt)?;
        // The chief's LVLH axes: x = r/|r|, z = h/|h|, y = z x x.
        let (r, v) = (&y[..3], &y[3..6]);
        let rn = (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]).sqrt();
        let h = [
            r[1] * v[2] - r[2] * v[1],
            r[2] * v[0] - r[0] * v[2],
            r[0] * v[1] - r[1] * v[0],
        ];
        let hn = (h[0] * h[0] + h[1] * h[1] + h[2] * h[2]).sqrt();
        if !(rn > 0.0 && hn > 0.0) {
            return Err(DynamicsError::Degenerate {
                r_m: rn,
                h_m2_s: hn,
            });
        }
        let xh = [r[0] / rn, r[1] / rn, r[2] / rn];
        let zh = [h[0] / hn, h[1] / hn, h[2] / hn];
        let yh = [
            zh[1] * xh[2] - zh[2] * xh[1],
            zh[2] * xh[0] - zh[0] * xh[2],
            zh[0] * xh[1] - zh[1] * xh[0],
        ];
        for (j, u) in self.controls.iter().enumerate() {
            let d = &mut dydt[6 * (j + 1) + 3..6 * (j + 2)];
            for k in 0..3 {
                d[k] += u[0] * xh[k] + u[1] * yh[k] + u[2] * zh[k];
            }
        }
        Ok(())
    }
}

impl FormationSimulation {
    fn validate(&self) -> Result<(), SimulationError> {
        let bad = |m: String| Err(SimulationError::Config(m));
        if self.designs.is_empty() {
            return bad("the formation needs at least one deputy".into());
        }
        if !(self.duration_s.is_finite() && self.duration_s > 0.0) {
            return bad(format!("duration {} s must be > 0", self.duration_s));
        }
        if !(self.control_step_s.is_finite() && self.control_step_s > 0.0) {
            return bad(format!(
                "control step {} s must be > 0",
                self.control_step_s
            ));
        }
        if self.duration_s / self.control_step_s > 1e8 {
            return bad("more than 1e8 control steps".into());
        }
        if self.sample_every == 0 {
            return bad("sample_every must be >= 1".into());
        }
        if !(self.rtol > 0.0 && self.atol > 0.0) {
            return bad("tolerances must be > 0".into());
        }
        if let Some(c) = &self.control {
            if !(c.bias_refresh_s.is_finite() && c.bias_refresh_s > 0.0) {
                return bad("bias refresh interval must be > 0".into());
            }
            if let PhaseRate::Fixed(v) = c.phase_rate {
                if !v.is_finite() {
                    return bad("phase rate must be finite".into());
                }
            }
        }
        Ok(())
    }

    /// Runs the simulation.
    ///
    /// # Errors
    /// [`SimulationError`] for invalid settings, a design outside the theory, a failing LQR
    /// design, filter or integration.
    pub fn run(&self) -> Result<SimulationResult, SimulationError> {
        self.run_with_progress(&mut |_| true)
    }

    /// Runs the simulation, calling `progress(fraction done)` at every recorded sample; the run
    /// stops with [`SimulationError::Cancelled`] when it returns false.
    ///
    /// The deputies are filtered and controlled in parallel on the current rayon pool (the
    /// global one, or the pool of an enclosing `ThreadPool::install`); each deputy's numbers
    /// depend only on its own state and the chief's, so the result is the same on any number
    /// of threads. The truth model is integrated as one system (serial).
    ///
    /// # Errors
    /// As [`FormationSimulation::run`], or [`SimulationError::Cancelled`].
    pub fn run_with_progress(
        &self,
        progress: &mut (dyn FnMut(f64) -> bool + Send),
    ) -> Result<SimulationResult, SimulationError> {
        self.validate()?;
        // The loop runs on a worker of the pool, so that its parallel sections start without
        // crossing into the pool from outside at every control update.
        rayon::scope(|_| self.run_loop(progress, None))
    }

    /// As [`FormationSimulation::run_with_progress`], sending every recorded sample and
    /// control record to `sink` as it is made instead of keeping it: the result's `samples`
    /// and `history` are empty, and the memory does not grow with the length of the run. The
    /// other numbers are the same.
    ///
    /// # Errors
    /// As [`FormationSimulation::run_with_progress`], or [`SimulationError::Sink`].
    pub fn run_streaming(
        &self,
        progress: &mut (dyn FnMut(f64) -> bool + Send),
        sink: &mut (dyn FormationSink + Send),
    ) -> Result<SimulationResult, SimulationError> {
        self.validate()?;
        rayon::scope(|_| self.run_loop(progress, Some(sink)))
    }

    fn references(
        &self,
        c: &ControlSettings,
        formation: &PcoFormation,
        rates: &ChiefRates,
    ) -> Vec<ReferenceMotion> {
        self.designs
            .iter()
            .zip(&formation.differences)
            .map(|(d, diff)| {
                let (off, per_cos) =
                    c.reference_bias
                        .offset_parts_m(&self.chief_mean, d, diff.da_m, &self.model);
                ReferenceMotion {
                    rho_m: d.rho_m,
                    alpha0_rad: d.alpha0_rad,
                    alpha_dot_rad_s: match c.phase_rate {
                        PhaseRate::Zero => 0.0,
                        PhaseRate::FormationOptimum => {
                            alpha_dot_formation_optimum_eq69_rad_s(rates)
                        }
                        PhaseRate::SatelliteOptimum => {
                            alpha_dot_satellite_optimum_eq70_rad_s(rates, d.alpha0_rad)
                        }
                        PhaseRate::Fixed(v) => v,
                    },
                    radial_offset_m: off,
                    radial_offset_per_cos_m: per_cos,
                    radial_thrust: c.radial_thrust,
                    forcing_phase: c.forcing_phase,
                }
            })
            .collect()
    }

    /// The loop; with `sink` the samples and history go there instead of into the result.
    fn run_loop(
        &self,
        progress: &mut (dyn FnMut(f64) -> bool + Send),
        mut sink: Option<&mut (dyn FormationSink + Send)>,
    ) -> Result<SimulationResult, SimulationError> {
        let model = self.model;
        let formation = pco_formation(&self.chief_mean, &self.designs, &model, self.rate_matching)?;
        let n = self.designs.len();
        let rates = ChiefRates::from_mean(&self.chief_mean, &model);

        let mut controller = match &self.control {
            Some(c) => Some(Controller {
                lqr: design_hcw_lqr(rates.n0_rad_s, c.radial_thrust, &c.weights)?,
                references: self.references(c, &formation, &rates),
                filter: AveragingFilter::new(c.filter, model),
                feedforward: c.feedforward,
            }),
            None => None,
        };

        let mut y = Vec::with_capacity(6 * (n + 1));
        y.extend_from_slice(&formation.chief.eci.to_array());
        for d in &formation.deputies {
            y.extend_from_slice(&d.eci.to_array());
        }
        let system = ControlledBodies {
            bodies: InertialBodies {
                field: gravity_field(&model),
                drag: vec![None; n + 1],
            },
            controls: vec![[0.0; 3]; n],
        };
        let mut opts = IntegratorOptions::new(self.method, self.rtol, self.atol);
        opts.norm = ErrorNorm::MaxGroupRms { group: 6 };
        opts.h_max_s = self.control_step_s;
        let mut integ = Integrator::new(system, self.method, opts)
            .map_err(|e| SimulationError::Config(e.to_string()))?;
        let body = Body::Deputies {
            first: 0,
            end: n,
            deputy: None,
        };
        let fail =
            |o: Outcome<DynamicsError>| SimulationError::Integration(Failure::of_outcome(&o, body));
        integ.reset(0.0, &y).map_err(fail)?;

        let steps = (self.duration_s / self.control_step_s - 1e-9)
            .ceil()
            .max(1.0) as usize;
        let refresh_every = self
            .control
            .map(|c| ((c.bias_refresh_s / self.control_step_s).round() as usize).max(1))
            .unwrap_or(1);
        let mut deputies = vec![DeputyLoop::default(); n];
        let mut chief_history = MeanHistory::default();
        let keep = sink.is_none();
        let mut samples = Vec::with_capacity(if keep {
            steps / self.sample_every + 2
        } else {
            0
        });
        let history_steps =
            ((self.history_s / self.control_step_s).floor() as usize + 1).min(steps);
        let mut history = Vec::with_capacity(if controller.is_some() {
            if keep {
                history_steps * n
            } else {
                n
            }
        } else {
            0
        });
        let mut max_yz_circle_error_m = vec![0.0f64; n];
        let parallel = deputies.len() >= self.parallel_min_deputies;
        let start = Instant::now();
        for k in 0..=steps {
            let t = integ.t();
            y.copy_from_slice(integ.y());
            let record = k % self.sample_every == 0 || k == steps;
            if record && !progress(t / self.duration_s) {
                return Err(SimulationError::Cancelled { t_s: t });
            }
            let chief = CartesianState::from_array(&array6(&y[..6]));
            if let Some(ctl) = controller.as_mut() {
                let refresh = k % refresh_every == 0;
                let states = &y[6..];
                let filter_error = |error| SimulationError::Filter { t_s: t, error };
                // 1. Every spacecraft's mean state, the deputies' references and feed-forwards:
                //    independent of each other, in parallel.
                let chief_mean = {
                    let ctl: &Controller = ctl;
                    let prepare = |(j, d): (usize, &mut DeputyLoop)| {
                        d.prepare(ctl, j, &rates, &deputy_state(states, j), t);
                    };
                    if parallel {
                        rayon::join(
                            || ctl.filter.mean_state(&chief, t, &mut chief_history),
                            || deputies.par_iter_mut().enumerate().for_each(prepare),
                        )
                        .0
                    } else {
                        deputies.iter_mut().enumerate().for_each(prepare);
                        ctl.filter.mean_state(&chief, t, &mut chief_history)
                    }
                    .map_err(filter_error)?
                };
                if let Some(error) = deputies.iter().find_map(|d| d.failure) {
                    return Err(filter_error(error));
                }
                // 2. The chief's frames (and quadrature nodes on refresh).
                ctl.filter
                    .update_chief(&chief, chief_mean, refresh)
                    .map_err(filter_error)?;
                let ctl: &Controller = ctl;
                // 3. On refresh, the deputies' short-periodic averages, in parallel.
                if refresh {
                    if parallel {
                        deputies.par_iter_mut().for_each(|d| d.refresh(ctl));
                    } else {
                        deputies.iter_mut().for_each(|d| d.refresh(ctl));
                    }
                    if let Some(error) = deputies.iter().find_map(|d| d.failure) {
                        return Err(filter_error(error));
                    }
                }
                // 4. The filtered states and the controls (a few dozen flops each).
                for (j, d) in deputies.iter_mut().enumerate() {
                    d.control(ctl, &deputy_state(states, j))
                        .map_err(filter_error)?;
                }
                if t <= self.history_s && k < steps {
                    if !keep {
                        history.clear();
                    }
                    history.extend(deputies.iter().enumerate().map(|(j, d)| ControlRecord {
                        t_s: t,
                        deputy: j,
                        total_m_s2: d.control,
                        feedforward_m_s2: d.feedforward,
                    }));
                    if let Some(sink) = sink.as_deref_mut() {
                        sink.on_controls(&history).map_err(SimulationError::Sink)?;
                    }
                }
            }
            if record {
                let frame = LvlhFrame::j2(&chief, &model).map_err(|e| {
                    SimulationError::Integration(Failure::of_dynamics(e, t, Body::Chief))
                })?;
                let relative: Vec<[f64; 6]> = (0..n)
                    .map(|j| frame.relative(&deputy_state(&y[6..], j)))
                    .collect();
                for ((e, r), d) in max_yz_circle_error_m
                    .iter_mut()
                    .zip(&relative)
                    .zip(&self.designs)
                {
                    *e = e.max((r[1].hypot(r[2]) - d.rho_m).abs());
                }
                let controlled = controller.is_some();
                let sample = Sample {
                    t_s: t,
                    cost_m2_s3: deputies.iter().map(|d| d.cost_m2_s3).collect(),
                    filtered: if controlled {
                        deputies.iter().map(|d| d.filtered).collect()
                    } else {
                        relative.clone()
                    },
                    reference: deputies.iter().map(|d| d.reference).collect(),
                    relative,
                };
                match sink.as_deref_mut() {
                    Some(sink) => sink.on_sample(&sample).map_err(SimulationError::Sink)?,
                    None => samples.push(sample),
                }
            }
            if k == steps {
                break;
            }
            let t_next = if k + 1 == steps {
                self.duration_s
            } else {
                (k + 1) as f64 * self.control_step_s
            };
            let dt = t_next - t;
            for (d, u) in deputies
                .iter_mut()
                .zip(integ.system_mut().controls.iter_mut())
            {
                let c = d.control;
                d.cost_m2_s3 += (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]) * dt;
                *u = c;
            }
            integ.reset_state(&y).map_err(fail)?;
            let mut next = 0;
            let outcome = integ.advance(t_next, t_next, &[], &mut next, &[], &mut |_, _, _| {});
            if outcome != Outcome::Finished {
                return Err(fail(outcome));
            }
        }
        let wall_time_s = start.elapsed().as_secs_f64();
        let scale = YEAR_S / self.duration_s;
        let count = (steps + 1) as f64;
        let references = controller.as_ref().map_or(&[][..], |c| &c.references[..]);
        let summaries = deputies
            .iter()
            .enumerate()
            .map(|(j, d)| {
                let (alpha_dot, predicted) = match references.get(j) {
                    Some(r) => (
                        r.alpha_dot_rad_s,
                        predicted_cost_m2_s3(
                            &rates,
                            r.rho_m,
                            r.alpha0_rad,
                            r.alpha_dot_rad_s,
                            self.duration_s,
                        ),
                    ),
                    None => (0.0, 0.0),
                };
                DeputySummary {
                    alpha0_rad: self.designs[j].alpha0_rad,
                    alpha_dot_rad_s: alpha_dot,
                    cost_m2_s3: d.cost_m2_s3,
                    cost_per_year_m2_s3: d.cost_m2_s3 * scale,
                    predicted_per_year_m2_s3: predicted * scale,
                    rms_tracking_m: (d.err_sq_m2 / count).sqrt(),
                    max_tracking_m: d.err_max_m,
                    max_yz_circle_error_m: max_yz_circle_error_m[j],
                }
            })
            .collect();
        Ok(SimulationResult {
            formation,
            rates,
            lqr: controller.map(|c| c.lqr),
            samples,
            history: if keep { history } else { Vec::new() },
            deputies: summaries,
            duration_s: self.duration_s,
            stats: integ.stats(),
            wall_time_s,
        })
    }
}

/// The controller's fixed parts, shared read-only by the deputies' updates.
struct Controller {
    lqr: HcwLqr,
    references: Vec<ReferenceMotion>,
    filter: AveragingFilter,
    feedforward: bool,
}

/// Deputy `j`'s ECI state in the deputies' part of the truth state vector.
fn deputy_state(states: &[f64], j: usize) -> CartesianState {
    CartesianState::from_array(&array6(&states[6 * j..6 * j + 6]))
}

/// One deputy's part of the loop: its filter state, the control it holds until the next
/// update, and its running totals.
#[derive(Clone, Copy, Debug, Default)]
struct DeputyLoop {
    /// Mean state of the current update (averaged filter).
    mean: Option<MeanState>,
    /// Its previous mean states, the start of the next inversion.
    history: MeanHistory,
    /// The short-periodic average of the filter (Eq. 62), refreshed periodically.
    average: [f64; 6],
    /// Filtered relative state [m, m/s].
    filtered: [f64; 6],
    /// Reference state [m, m/s].
    reference: [f64; 6],
    /// Total control held until the next update [m/s^2].
    control: [f64; 3],
    /// Its feed-forward part [m/s^2].
    feedforward: [f64; 3],
    /// Cumulative cost `int |u|^2 dt` [m^2/s^3].
    cost_m2_s3: f64,
    /// Sum of the squared filtered position errors [m^2].
    err_sq_m2: f64,
    /// Largest filtered position error [m].
    err_max_m: f64,
    /// A failure of a parallel step (reported by the loop).
    failure: Option<ElementsError>,
}

impl DeputyLoop {
    /// Step 1 for deputy `j` at `t_s`: its mean state, reference (Eqs. 51-52 or 50-52) and
    /// feed-forward (Eqs. 55, 60 or 53-55); nothing here depends on the chief's state.
    fn prepare(
        &mut self,
        ctl: &Controller,
        j: usize,
        rates: &ChiefRates,
        state: &CartesianState,
        t_s: f64,
    ) {
        match ctl.filter.mean_state(state, t_s, &mut self.history) {
            Ok(m) => self.mean = m,
            Err(e) => self.failure = Some(e),
        }
        let r = &ctl.references[j];
        self.reference = r.state(rates, t_s);
        self.feedforward = if ctl.feedforward {
            r.feedforward(rates, t_s)
        } else {
            [0.0; 3]
        };
    }

    /// Step 3: the short-periodic average at the current mean state.
    fn refresh(&mut self, ctl: &Controller) {
        match ctl.filter.deputy_average(self.mean.as_ref()) {
            Ok(a) => self.average = a,
            Err(e) => self.failure = Some(e),
        }
    }

    /// Step 4: the filtered state, its error from the reference and the control
    /// `u = u_c - K e` (Eq. 72).
    fn control(&mut self, ctl: &Controller, state: &CartesianState) -> Result<(), ElementsError> {
        let est = ctl
            .filter
            .deputy_relative(state, self.mean.as_ref(), &self.average)?;
        let xr = self.reference;
        let mut e = [0.0; 6];
        for i in 0..6 {
            e[i] = est[i] - xr[i];
        }
        let pos = (e[0] * e[0] + e[1] * e[1] + e[2] * e[2]).sqrt();
        self.err_sq_m2 += pos * pos;
        self.err_max_m = self.err_max_m.max(pos);
        let fb = ctl.lqr.feedback(&e);
        let uff = self.feedforward;
        self.control = [uff[0] + fb[0], uff[1] + fb[1], uff[2] + fb[2]];
        self.filtered = est;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frames::{eci_to_hybrid, lvlh_to_eci_rotation};

    /// The control acceleration enters each deputy along the chief's LVLH axes, and only there.
    #[test]
    fn controls_act_along_the_chief_lvlh_axes() {
        let model = J2Model::EARTH;
        let chief = OrbitElements {
            a_m: 7.1e6,
            e: 0.001,
            inc_rad: 0.9,
            raan_rad: 0.3,
            argp_rad: 0.2,
            mean_anomaly_rad: 1.0,
        };
        let c = chief.to_eci(model.mu_m3_s2);
        let d = OrbitElements {
            mean_anomaly_rad: 1.0001,
            ..chief
        }
        .to_eci(model.mu_m3_s2);
        let y: Vec<f64> = [c.to_array(), d.to_array()].concat();
        let mut sys = ControlledBodies {
            bodies: InertialBodies {
                field: gravity_field(&model),
                drag: vec![None; 2],
            },
            controls: vec![[0.0; 3]],
        };
        let mut free = vec![0.0; 12];
        sys.rhs(0.0, &y, &mut free).unwrap();
        let u = [1e-6, -2e-6, 3e-6];
        sys.controls[0] = u;
        let mut forced = vec![0.0; 12];
        sys.rhs(0.0, &y, &mut forced).unwrap();
        let x = eci_to_hybrid(&c);
        let rot = lvlh_to_eci_rotation(x[3], x[4], x[5]);
        for k in 0..3 {
            let want: f64 = (0..3).map(|j| rot[(k, j)] * u[j]).sum();
            // Round-off of the 8 m/s^2 gravity it is added to (ulp ~ 2e-15).
            assert!((forced[9 + k] - free[9 + k] - want).abs() < 1e-14);
        }
        assert_eq!(&forced[..9], &free[..9]);
    }
}
