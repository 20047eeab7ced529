//! The swarm propagator: one chief, integrated once into a [`ChiefEphemeris`], and the deputies
//! in fixed blocks, each block an independent adaptive integration of its deputies' LVLH states
//! relative to that chief, run in parallel with rayon.
//!
//! Design (an equivalent of integrating "one chief plus n deputies together", chosen for
//! accuracy, speed and determinism; docs/MODELS.md):
//! - the chief is integrated once, with error control on its own scales; no deputy repeats it;
//! - the step size of a block is controlled by its deputies' relative states only (metres and
//!   m/s), with every deputy meeting the tolerance ([`ErrorNorm::MaxGroupRms`]), so the mixed
//!   scales of the chief (h ~ 5e10 m^2/s, theta ~ 1e3 rad) never enter the deputies' control;
//! - the chief quantities are computed once per block stage and shared by the block's deputies;
//! - blocks are fixed by deputy index, never by thread, so the numbers are identical on any
//!   thread count; samples come out of dense output, so the step sequence does not depend on the
//!   sample times or on how the run is cut into windows;
//! - samples stream out window by window to a [`SampleSink`]: memory is O(n) whatever the length
//!   of the run;
//! - re-burns (multi-burn guidance, [`propagate_swarm_with_burns`]) happen at times located on
//!   the chief's trajectory ([`BurnClock`]); every block stops exactly at each burn time, applies
//!   the law to its deputies and continues from the new state.

use super::ephemeris::{ChiefEphemeris, ChiefPropagator, SegmentHint};
use crate::dynamics::array6;
use crate::dynamics::{ChiefDynamics, DynamicsError, Hcw, RelativeModel};
use crate::guidance::{burn_velocity, Burn, BurnClock, ManeuverPlan};
use crate::integrate::{
    AdamsPece, AdamsStepper, DenseOutput, ErrorNorm, Integrator, IntegratorOptions, Method,
    OdeSystem, OptionsError, Outcome, Stats, Tolerance,
};
use rayon::prelude::*;

/// How deputies move relative to the chief.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum DeputyDynamics {
    /// HCW equations with a constant mean motion [rad/s].
    Hcw {
        /// Mean motion n [rad/s].
        n_rad_s: f64,
    },
    /// Nonlinear relative dynamics (Keplerian, J2, J2 + drag).
    Nonlinear(RelativeModel),
}

/// Integration settings of a swarm run.
#[derive(Clone, Debug, PartialEq)]
pub struct PropagationSettings {
    /// Method (deputies and chief).
    pub method: Method,
    /// Relative tolerance of the deputies' states.
    pub rtol: f64,
    /// Absolute tolerance of the deputies' states [m, m/s].
    pub atol: f64,
    /// Tolerance of the chief, relative to its initial r, v, h and in rad for its angles.
    pub chief_tol: f64,
    /// Fixed step for RK4 [s] (ignored by the adaptive methods).
    pub fixed_step_s: f64,
    /// Largest step of any integrator [s].
    pub h_max_s: f64,
    /// Deputies per block.
    pub block_size: usize,
    /// Dense output of the deputy blocks (the chief always uses its method's own).
    pub dense_output: DenseOutput,
    /// Samples per output window (memory: two buffers of window x n x 6 values, one being
    /// integrated while the sink reads the other).
    pub window_samples: usize,
    /// How the deputy blocks step (the chief always uses `method`).
    pub deputy_stepper: DeputyStepper,
}

/// How the deputy blocks are integrated.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum DeputyStepper {
    /// `method` with error control on every deputy; samples from dense output.
    #[default]
    Method,
    /// Fixed-step Adams-Bashforth-Moulton PECE ([`crate::integrate::adams`]) on the sample grid:
    /// `steps_per_sample` equal steps between samples, started by `method` over the first
    /// `order - 1` steps. Needs uniformly spaced samples from t = 0 (a shorter last interval is
    /// integrated by `method`) and no re-burns. The run fails if Milne's estimate of a step's
    /// local error exceeds the tolerance.
    AdamsPece {
        /// Order, `adams::MIN_ORDER..=adams::MAX_ORDER`.
        order: usize,
        /// Steps per sample interval, >= 1.
        steps_per_sample: usize,
    },
}

/// A swarm to propagate.
#[derive(Clone, Debug, PartialEq)]
pub struct SwarmProblem {
    /// Chief hybrid elements at t = 0.
    pub chief0: [f64; 6],
    /// Chief dynamics.
    pub chief_dynamics: ChiefDynamics,
    /// Deputy dynamics.
    pub deputy_dynamics: DeputyDynamics,
    /// Deputy LVLH states at t = 0 [m, m/s].
    pub deputies0: Vec<[f64; 6]>,
    /// `1/2 C_d A/m` of each deputy [m^2/kg] (unused without drag).
    pub deputy_half_cd_a_over_m_m2_kg: Vec<f64>,
}

/// The samples of one output window.
#[derive(Debug)]
pub struct SampleWindow<'a> {
    /// Global index of the first sample of the window.
    pub first_sample: usize,
    /// Sample times [s].
    pub t_s: &'a [f64],
    /// Chief hybrid elements at each sample.
    pub chief: &'a [[f64; 6]],
    states: &'a [f64],
    block_size: usize,
    n_deputies: usize,
    burns: &'a [Burn],
}

impl<'a> SampleWindow<'a> {
    /// A window over `states`, laid out block by block (`block_size` deputies per block), each
    /// block as `[sample][deputy][6]`.
    pub fn new(
        first_sample: usize,
        t_s: &'a [f64],
        chief: &'a [[f64; 6]],
        states: &'a [f64],
        block_size: usize,
        n_deputies: usize,
    ) -> Self {
        debug_assert_eq!(states.len(), t_s.len() * n_deputies * 6);
        SampleWindow {
            first_sample,
            t_s,
            chief,
            states,
            block_size,
            n_deputies,
            burns: &[],
        }
    }

    /// The same window with the burns that happened during it (after the previous window's last
    /// sample, up to and including this window's last sample time).
    pub fn with_burns(self, burns: &'a [Burn]) -> Self {
        SampleWindow { burns, ..self }
    }

    /// The burns of this window, by time then deputy. A sample at the time of a burn holds the
    /// state before the burn.
    pub fn burns(&self) -> &'a [Burn] {
        self.burns
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.t_s.len()
    }

    /// True if the window has no sample.
    pub fn is_empty(&self) -> bool {
        self.t_s.is_empty()
    }

    /// Number of deputies.
    pub fn n_deputies(&self) -> usize {
        self.n_deputies
    }

    /// LVLH state `[x, y, z, x', y', z']` [m, m/s] of deputy `j` at sample `k` of the window.
    #[inline]
    pub fn deputy(&self, k: usize, j: usize) -> &'a [f64] {
        let w = self.t_s.len();
        let b = j / self.block_size;
        let first = b * self.block_size;
        let nb = self.block_size.min(self.n_deputies - first);
        let off = w * 6 * first + (k * nb + (j - first)) * 6;
        &self.states[off..off + 6]
    }

    /// The states of every deputy at sample `k`, in deputy order, without per-deputy index
    /// arithmetic (block by block).
    pub fn deputies_at(&self, k: usize) -> impl Iterator<Item = &'a [f64]> + 'a {
        self.blocks_at(k).flat_map(|b| b.chunks_exact(6))
    }

    /// The states of every deputy at sample `k` as one slice per block (`[deputy][6]`), in
    /// deputy order.
    pub fn blocks_at(&self, k: usize) -> impl Iterator<Item = &'a [f64]> + 'a {
        let w = self.t_s.len();
        let (bs, n, states) = (self.block_size, self.n_deputies, self.states);
        (0..n.div_ceil(bs)).map(move |b| {
            let first = b * bs;
            let nb = bs.min(n - first);
            let off = w * 6 * first + k * nb * 6;
            &states[off..off + nb * 6]
        })
    }
}

/// Error of a sink (CLI file output, metrics), carried through the propagator.
pub type SinkError = Box<dyn std::error::Error + Send + Sync>;

/// A consumer of sample windows, called in time order (from a worker thread, while the next
/// window is being integrated: hence `Send`).
pub trait SampleSink: Send {
    /// Receives one window.
    ///
    /// # Errors
    /// Whatever the sink fails with; the propagation stops.
    fn on_window(&mut self, w: &SampleWindow<'_>) -> Result<(), SinkError>;
}

/// Work counters of a run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct PropagationReport {
    /// The chief integrator.
    pub chief: Stats,
    /// All deputy blocks together.
    pub deputies: Stats,
    /// Number of blocks.
    pub blocks: usize,
}

/// Why a propagation stopped early. Every window before the failure was delivered.
#[derive(Debug, thiserror::Error)]
pub enum PropagationError {
    /// Invalid integrator settings.
    #[error(transparent)]
    Options(#[from] OptionsError),
    /// Invalid problem (sizes, sample times).
    #[error("{0}")]
    Problem(String),
    /// The chief integration failed.
    #[error("chief integration: {0}")]
    Chief(String),
    /// A deputy block failed.
    #[error("deputies {first}..{end}: {outcome}")]
    Deputies {
        /// First deputy of the failing block.
        first: usize,
        /// One past its last deputy.
        end: usize,
        /// What happened.
        outcome: String,
    },
    /// The sink failed.
    #[error("output: {0}")]
    Sink(SinkError),
}

/// A block of deputies: the ODE system of their LVLH states, without the chief attached.
#[derive(Clone, Debug)]
struct BlockData {
    model: DeputyDynamics,
    half_b: Vec<f64>,
    /// Where in the chief ephemeris the block's last stage was.
    chief_hint: SegmentHint,
}

impl OdeSystem for BlockData {
    type Error = DynamicsError;
    fn dim(&self) -> usize {
        6 * self.half_b.len()
    }
    fn rhs(&self, t: f64, _y: &[f64], _d: &mut [f64]) -> Result<(), DynamicsError> {
        // A detached block has no chief; it is never integrated in this state.
        Err(DynamicsError::OutsideEphemeris { t_s: t })
    }
}

/// A block of deputies with the chief ephemeris attached for one window.
struct AttachedBlock<'a> {
    data: BlockData,
    chief: &'a ChiefEphemeris,
}

impl OdeSystem for AttachedBlock<'_> {
    type Error = DynamicsError;

    fn dim(&self) -> usize {
        self.data.dim()
    }

    #[inline]
    fn rhs(&self, t: f64, y: &[f64], dydt: &mut [f64]) -> Result<(), DynamicsError> {
        deputy_rhs(&self.data, self.chief, t, y, dydt)
    }
}

/// The derivative of a block of deputy states at time `t`, given the chief ephemeris.
#[inline]
fn deputy_rhs(
    block: &BlockData,
    chief: &ChiefEphemeris,
    t: f64,
    y: &[f64],
    dydt: &mut [f64],
) -> Result<(), DynamicsError> {
    let half_b = &block.half_b;
    match &block.model {
        DeputyDynamics::Hcw { n_rad_s } => {
            let hcw = Hcw {
                n_rad_s: *n_rad_s,
                n_deputies: half_b.len(),
            };
            for (s, d) in y.chunks_exact(6).zip(dydt.chunks_exact_mut(6)) {
                d[..3].copy_from_slice(&s[3..]);
                d[3..].copy_from_slice(&hcw.acceleration(&array6(s)));
            }
        }
        DeputyDynamics::Nonlinear(m) => {
            let f = chief.frame_at_hinted(t, &block.chief_hint)?;
            m.block_derivative(&f, half_b, y, dydt)?;
        }
    }
    Ok(())
}

/// The double buffer's slot `current` (being filled) and the other one (the previous window).
fn now_and_previous<T>(pair: &mut [T; 2], current: usize) -> (&mut T, &mut T) {
    let [a, b] = pair;
    if current == 0 {
        (a, b)
    } else {
        (b, a)
    }
}

struct BlockRun {
    integrator: Option<Integrator<BlockData>>,
    first: usize,
    n: usize,
    next_sample: usize,
    failure: Option<String>,
    /// Index of the next burn time.
    next_burn: usize,
    /// The burns of the current window.
    burns: Vec<Burn>,
    /// The block's state at a burn.
    scratch: Vec<f64>,
    /// The fixed-step stepper, with [`DeputyStepper::AdamsPece`].
    adams: Option<AdamsBlock>,
}

/// A block's Adams integration: the stepper and where on the grid it is.
struct AdamsBlock {
    stepper: AdamsStepper,
    /// The stepper's state is at substep `substep` of the interval from sample `sample`.
    sample: usize,
    substep: usize,
    steps_per_sample: usize,
    /// Steps taken by the stepper (each two evaluations).
    steps: u64,
    /// A derivative, for the start-up points.
    f: Vec<f64>,
    /// Tolerances of the error estimate.
    atol: f64,
    rtol: f64,
}

/// Sample times `k dt` for `k = 0..` up to and including `t_end`, with `t_end` itself last:
/// the output grid of `orbits` periods at `samples_per_orbit`.
pub fn sample_times(period_s: f64, orbits: f64, samples_per_orbit: u32) -> Vec<f64> {
    let dt = period_s / f64::from(samples_per_orbit);
    let t_end = orbits * period_s;
    let n = (orbits * f64::from(samples_per_orbit) - 1e-9)
        .ceil()
        .max(0.0) as usize;
    let mut t: Vec<f64> = (0..n).map(|k| k as f64 * dt).collect();
    t.push(t_end);
    t
}

fn block_options(s: &PropagationSettings) -> IntegratorOptions {
    let mut o = IntegratorOptions::new(s.method, s.rtol, s.atol);
    o.rtol = Tolerance::Scalar(s.rtol);
    o.atol = Tolerance::Scalar(s.atol);
    o.h_max_s = s.h_max_s;
    o.norm = ErrorNorm::MaxGroupRms { group: 6 };
    o.dense = s.dense_output;
    if s.method == Method::Rk4 {
        o.h_init_s = s.fixed_step_s;
    }
    o
}

/// Checks a problem and its sample times; returns the number of deputies.
pub(crate) fn check_problem(
    problem: &SwarmProblem,
    times: &[f64],
) -> Result<usize, PropagationError> {
    let n = problem.deputies0.len();
    if n == 0 || problem.deputy_half_cd_a_over_m_m2_kg.len() != n {
        return Err(PropagationError::Problem(
            "the swarm needs at least one deputy and one drag value per deputy".into(),
        ));
    }
    check_times(times)?;
    Ok(n)
}

/// Checks that sample times are non-empty, finite, sorted, >= 0 and end after 0.
fn check_times(times: &[f64]) -> Result<(), PropagationError> {
    let ok = !times.is_empty()
        && times.iter().all(|t| t.is_finite() && *t >= 0.0)
        && times.windows(2).all(|w| w[0] <= w[1])
        && times[times.len() - 1] > 0.0;
    if ok {
        Ok(())
    } else {
        Err(PropagationError::Problem(
            "sample times must be finite, sorted, >= 0, and end after t = 0".into(),
        ))
    }
}

/// The window being integrated: its samples `s0..s1` ending at `t_w`, the end of the run, and
/// the burns known so far.
struct WindowSpan<'a> {
    times: &'a [f64],
    s0: usize,
    s1: usize,
    t_w: f64,
    t_final: f64,
    burn_times: &'a [f64],
    plan: Option<&'a ManeuverPlan>,
}

/// Applies the re-burn of `plan` at `t_s` to every deputy of a block whose states are `y`,
/// recording the burns.
fn apply_burn(
    plan: &ManeuverPlan,
    eph: &ChiefEphemeris,
    t_s: f64,
    first: usize,
    y: &mut [f64],
    burns: &mut Vec<Burn>,
) -> Result<(), String> {
    let f = eph.frame_at(t_s).map_err(|e| e.to_string())?;
    for (i, s) in y.chunks_exact_mut(6).enumerate() {
        let p = [s[0], s[1], s[2]];
        let before = [s[3], s[4], s[5]];
        let v = burn_velocity(plan.law, &plan.field, &f, &p, &before, &plan.options).ok_or_else(
            || {
                format!(
                    "maneuvers.law: {} gives no finite burn for deputy {} at t = {t_s} s, \
                     position {p:?} m",
                    plan.law,
                    first + i
                )
            },
        )?;
        s[3..].copy_from_slice(&v);
        burns.push(Burn {
            t_s,
            deputy: first + i,
            chief_theta_rad: f.x[5].rem_euclid(std::f64::consts::TAU),
            delta_v_m_s: [v[0] - before[0], v[1] - before[1], v[2] - before[2]],
        });
    }
    Ok(())
}

/// Integrates one block over a window, writing its samples into `out` (`[sample][deputy][6]`)
/// and stopping at each burn of the window to apply it.
fn integrate_block(run: &mut BlockRun, out: &mut [f64], eph: &ChiefEphemeris, w: &WindowSpan<'_>) {
    let (times, s0, s1, t_w, t_final) = (w.times, w.s0, w.s1, w.t_w, w.t_final);
    if run.failure.is_some() {
        return;
    }
    if run.adams.is_some() {
        integrate_block_adams(run, out, eph, w);
        return;
    }
    let Some(integ) = run.integrator.take() else {
        return;
    };
    let mut att = integ.map_system(|d| AttachedBlock {
        data: d,
        chief: eph,
    });
    let nb = run.n;
    let mut on_sample = |idx: usize, _t: f64, y: &[f64]| {
        let k = idx - s0;
        out[k * nb * 6..(k + 1) * nb * 6].copy_from_slice(y);
    };
    loop {
        let next_burn = w.burn_times.get(run.next_burn).copied();
        match (next_burn, w.plan) {
            (Some(tb), Some(plan)) if tb <= t_w => {
                // Land exactly on the burn time, then change the velocities.
                let outcome = att.advance(
                    tb,
                    tb,
                    &times[..s1],
                    &mut run.next_sample,
                    &[],
                    &mut on_sample,
                );
                if !outcome.is_ok() {
                    run.failure = Some(outcome.to_string());
                    break;
                }
                run.scratch.clear();
                run.scratch.extend_from_slice(att.y());
                if let Err(e) =
                    apply_burn(plan, eph, tb, run.first, &mut run.scratch, &mut run.burns)
                {
                    run.failure = Some(e);
                    break;
                }
                if let Err(o) = att.reset_state(&run.scratch) {
                    run.failure = Some(o.to_string());
                    break;
                }
                run.next_burn += 1;
            }
            _ => {
                // No step may pass the next burn.
                let bound = next_burn.map_or(t_final, |tb| tb.min(t_final));
                let outcome = att.advance(
                    t_w,
                    bound,
                    &times[..s1],
                    &mut run.next_sample,
                    &[],
                    &mut on_sample,
                );
                if !outcome.is_ok() {
                    run.failure = Some(outcome.to_string());
                }
                break;
            }
        }
    }
    run.integrator = Some(att.map_system(|a| a.data));
}

/// [`integrate_block`] with [`DeputyStepper::AdamsPece`]: steps the block along the sample
/// grid, writing each sample from the stepper's state. The first `order - 1` grid points and a
/// shorter last interval come from the block's Runge-Kutta integrator.
fn integrate_block_adams(
    run: &mut BlockRun,
    out: &mut [f64],
    eph: &ChiefEphemeris,
    w: &WindowSpan<'_>,
) {
    let (times, s0, s1) = (w.times, w.s0, w.s1);
    let (Some(integ), Some(ab)) = (run.integrator.take(), run.adams.as_mut()) else {
        return;
    };
    let mut att = integ.map_system(|d| AttachedBlock {
        data: d,
        chief: eph,
    });
    let d = 6 * run.n;
    let (atol, rtol) = (ab.atol, ab.rtol);
    let dt = times.get(1).map_or(0.0, |t1| t1 - times[0]);
    let h = dt / ab.steps_per_sample as f64;
    let mut failure: Option<String> = None;
    while run.next_sample < s1 {
        let (k, i) = (ab.sample, ab.substep);
        if i == 0 && k == run.next_sample {
            let o = (k - s0) * d;
            out[o..o + d].copy_from_slice(ab.stepper.y());
            run.next_sample += 1;
            continue;
        }
        let (t_new, next) = if i + 1 == ab.steps_per_sample {
            (times[k + 1], (k + 1, 0))
        } else {
            (times[k] + (i + 1) as f64 * h, (k, i + 1))
        };
        let uniform = uniform_interval(times, k, dt);
        if !ab.stepper.is_started() || !uniform {
            // Start-up (or the shorter last interval): the Runge-Kutta integrator, landing on
            // the grid point, from the stepper's state if the stepper has moved on.
            if ab.stepper.is_started() {
                let t = times[k] + i as f64 * h;
                run.scratch.clear();
                run.scratch.extend_from_slice(ab.stepper.y());
                if let Err(o) = att.reset(t, &run.scratch) {
                    failure = Some(o.to_string());
                    break;
                }
            }
            while att.t() < t_new {
                if let Err(o) = att.step(t_new) {
                    failure = Some(o.to_string());
                    break;
                }
            }
            if failure.is_some() {
                break;
            }
            if let Err(e) = deputy_rhs(&att.system().data, eph, t_new, att.y(), &mut ab.f) {
                failure = Some(e.to_string());
                break;
            }
            ab.stepper.push(att.y(), &ab.f);
        } else {
            let data = &att.system().data;
            let mut rhs = |t: f64, y: &[f64], dy: &mut [f64]| deputy_rhs(data, eph, t, y, dy);
            match ab.stepper.step(t_new, h, atol, rtol, 6, &mut rhs) {
                Ok(err) if err <= 1.0 => {}
                Ok(err) => {
                    failure = Some(format!(
                        "the Adams step to t = {t_new} s has an estimated local error of {err:.3} \
                         times the tolerance: raise integrator.adams_steps_per_sample (now {}) \
                         or use integrator.deputy_stepper = \"method\"",
                        ab.steps_per_sample
                    ));
                    break;
                }
                Err(e) => {
                    failure = Some(e.to_string());
                    break;
                }
            }
            ab.steps += 1;
        }
        (ab.sample, ab.substep) = next;
    }
    run.failure = failure;
    run.integrator = Some(att.map_system(|a| a.data));
}

/// True if the interval from sample `k` to `k + 1` has the grid's length `dt`, to 1e-9 of it
/// plus the rounding of the times themselves (`k dt` is rounded to about 1e-16 of itself).
fn uniform_interval(times: &[f64], k: usize, dt: f64) -> bool {
    ((times[k + 1] - times[k]) - dt).abs() <= 1e-9 * dt + 1e-15 * times[k + 1].abs()
}

/// Checks that [`DeputyStepper::AdamsPece`] can run on `times` without re-burns.
fn check_adams(
    order: usize,
    steps_per_sample: usize,
    times: &[f64],
    plan: Option<&ManeuverPlan>,
) -> Result<AdamsPece, PropagationError> {
    let method = AdamsPece::new(order).map_err(PropagationError::Problem)?;
    if steps_per_sample == 0 {
        return Err(PropagationError::Problem(
            "adams steps_per_sample must be >= 1".into(),
        ));
    }
    if plan.is_some() {
        return Err(PropagationError::Problem(
            "the Adams deputy stepper cannot apply re-burns: use the Runge-Kutta method".into(),
        ));
    }
    let dt = times.get(1).map_or(0.0, |t1| t1 - times[0]);
    let n = times.len();
    let uniform = n >= 2
        && times[0] == 0.0
        && dt > 0.0
        && (0..n.saturating_sub(2)).all(|k| uniform_interval(times, k, dt))
        && times[n - 1] - times[n - 2] <= dt * (1.0 + 1e-9) + 1e-15 * times[n - 1].abs();
    if !uniform {
        return Err(PropagationError::Problem(
            "the Adams deputy stepper needs samples uniformly spaced from t = 0 (the last \
             interval may be shorter)"
                .into(),
        ));
    }
    Ok(method)
}

/// Propagates the swarm over `times` (sorted, starting at 0 or later), streaming samples to
/// `sink`. The sink receives window `k` while the blocks integrate window `k + 1`.
///
/// # Errors
/// Invalid settings or problem, an integration failure of the chief or of a deputy block, or the
/// sink's error. Windows completed before the failure have been delivered.
pub fn propagate_swarm(
    problem: &SwarmProblem,
    settings: &PropagationSettings,
    times: &[f64],
    sink: &mut dyn SampleSink,
) -> Result<PropagationReport, PropagationError> {
    propagate_swarm_with_burns(problem, None, settings, times, sink)
}

/// [`propagate_swarm`] with the re-burns of `plan` (multi-burn guidance, Morgan et al.,
/// Section V.B): burns at the times of its schedule after t = 0 and before the end of the run,
/// located on the chief's dense output as it is integrated, delivered with the windows
/// ([`SampleWindow::burns`]).
///
/// # Errors
/// As [`propagate_swarm`]; a law without a finite burn for a deputy fails its block.
pub fn propagate_swarm_with_burns(
    problem: &SwarmProblem,
    plan: Option<&ManeuverPlan>,
    settings: &PropagationSettings,
    times: &[f64],
    sink: &mut dyn SampleSink,
) -> Result<PropagationReport, PropagationError> {
    let n = check_problem(problem, times)?;
    if settings.block_size == 0 || settings.window_samples == 0 {
        return Err(PropagationError::Problem(
            "block_size and window_samples must be >= 1".into(),
        ));
    }
    let t0 = 0.0;
    let t_final = *times.last().unwrap_or(&0.0);
    if t_final <= t0 {
        return Err(PropagationError::Problem(
            "the run must end after t = 0".into(),
        ));
    }
    // No step (nor the initial-step probe) may reach past the end of the run or beyond the
    // chief's coverage margin.
    let mut settings = settings.clone();
    settings.h_max_s = settings.h_max_s.min(t_final - t0);
    let settings = &settings;
    let margin = settings.h_max_s;
    if !(margin.is_finite() && margin > 0.0) {
        return Err(PropagationError::Problem(
            "h_max_s must be finite and > 0".into(),
        ));
    }

    // Chief.
    let mut eph = ChiefEphemeris::new(problem.chief_dynamics);
    let mut chief = ChiefPropagator::new(
        problem.chief_dynamics,
        settings.method,
        settings.chief_tol,
        &problem.chief0,
        settings.fixed_step_s,
        settings.h_max_s,
    )?;
    let chief_err = |o: Outcome<DynamicsError>| PropagationError::Chief(o.to_string());
    chief.start(t0, &problem.chief0).map_err(chief_err)?;
    // Cover the blocks' initial-step probes.
    chief
        .extend(&mut eph, (t0 + margin).min(t_final), t_final)
        .map_err(chief_err)?;
    // Burn times, found on the chief as far as it is integrated (a block never steps beyond the
    // chief, so it always knows the next burn before it could pass it).
    let mut clock = plan.map(|p| BurnClock::new(&p.schedule, problem.chief0[5]));
    let mut burn_times: Vec<f64> = Vec::new();
    let mut scan_burns = |eph: &ChiefEphemeris, burn_times: &mut Vec<f64>| {
        if let Some(c) = clock.as_mut() {
            for (t0, t1) in eph.steps_after(c.scanned_s()) {
                c.scan_step(t0, t1, |t| eph.state_at(t).map(|x| x[5]), burn_times)
                    .map_err(|e| PropagationError::Chief(e.to_string()))?;
            }
            // A burn at the very end of the run would change nothing that is output.
            while burn_times.last().is_some_and(|&t| t >= t_final) {
                burn_times.pop();
            }
        }
        Ok::<(), PropagationError>(())
    };
    scan_burns(&eph, &mut burn_times)?;

    let adams = match settings.deputy_stepper {
        DeputyStepper::Method => None,
        DeputyStepper::AdamsPece {
            order,
            steps_per_sample,
        } => Some((
            check_adams(order, steps_per_sample, times, plan)?,
            steps_per_sample,
        )),
    };

    // Blocks.
    let mut opts = block_options(settings);
    if adams.is_some() {
        // The Runge-Kutta start-up feeds the Adams history: 1000x tighter than the run, so that
        // its errors do not show in the first steps' error estimates (a few extra steps, once).
        opts.rtol = Tolerance::Scalar((settings.rtol * 1e-3).max(1e-15));
        opts.atol = Tolerance::Scalar(settings.atol * 1e-3);
    }
    let mut blocks: Vec<BlockRun> = Vec::new();
    let mut first = 0;
    while first < n {
        let nb = settings.block_size.min(n - first);
        let data = BlockData {
            model: problem.deputy_dynamics,
            half_b: problem.deputy_half_cd_a_over_m_m2_kg[first..first + nb].to_vec(),
            chief_hint: SegmentHint::default(),
        };
        let mut y0 = Vec::with_capacity(6 * nb);
        for s in &problem.deputies0[first..first + nb] {
            y0.extend_from_slice(s);
        }
        let mut run = BlockRun {
            integrator: None,
            first,
            n: nb,
            next_sample: 0,
            failure: None,
            next_burn: 0,
            burns: Vec::new(),
            scratch: Vec::with_capacity(6 * nb),
            adams: None,
        };
        let integ = Integrator::new(data, settings.method, opts.clone())?;
        let mut i = integ.map_system(|d| AttachedBlock {
            data: d,
            chief: &eph,
        });
        if let Err(o) = i.reset(t0, &y0) {
            run.failure = Some(o.to_string());
        }
        if let Some((method, steps_per_sample)) = &adams {
            let mut ab = AdamsBlock {
                stepper: AdamsStepper::new(method.clone(), 6 * nb),
                sample: 0,
                substep: 0,
                steps_per_sample: *steps_per_sample,
                steps: 0,
                f: vec![0.0; 6 * nb],
                atol: settings.atol,
                rtol: settings.rtol,
            };
            match deputy_rhs(&i.system().data, &eph, t0, &y0, &mut ab.f) {
                Ok(()) => ab.stepper.push(&y0, &ab.f),
                Err(e) => run.failure = Some(e.to_string()),
            }
            run.adams = Some(ab);
        }
        run.integrator = Some(i.map_system(|a| a.data));
        if let Some(f) = &run.failure {
            return Err(PropagationError::Deputies {
                first,
                end: first + nb,
                outcome: f.clone(),
            });
        }
        blocks.push(run);
        first += nb;
    }

    let block_size = settings.block_size;
    let window_len = settings.window_samples.min(times.len());
    // Two buffers: the sink consumes window k while the blocks integrate window k + 1.
    let mut buffers = [vec![0.0; window_len * n * 6], vec![0.0; window_len * n * 6]];
    let mut chief_states: [Vec<[f64; 6]>; 2] = [
        Vec::with_capacity(window_len),
        Vec::with_capacity(window_len),
    ];
    let mut window_burns: [Vec<Burn>; 2] = [Vec::new(), Vec::new()];
    // The window waiting for the sink: (first sample, end sample, buffer index).
    let mut pending: Option<(usize, usize, usize)> = None;
    let mut s0 = 0;
    let mut current = 0;
    while s0 < times.len() || pending.is_some() {
        let integrate = s0 < times.len();
        let s1 = (s0 + settings.window_samples).min(times.len());
        let w = s1 - s0;
        let t_w = if integrate { times[s1 - 1] } else { t_final };
        let chief_failure = if integrate {
            chief
                .extend(&mut eph, (t_w + margin).min(t_final), t_final)
                .err()
        } else {
            None
        };
        if chief_failure.is_none() && integrate {
            scan_burns(&eph, &mut burn_times)?;
        }
        if let Some(o) = chief_failure {
            // Deliver the finished window before reporting.
            if let Some((p0, p1, b)) = pending {
                let len = p1 - p0;
                let window = SampleWindow::new(
                    p0,
                    &times[p0..p1],
                    &chief_states[b],
                    &buffers[b][..len * n * 6],
                    block_size,
                    n,
                )
                .with_burns(&window_burns[b]);
                sink.on_window(&window).map_err(PropagationError::Sink)?;
            }
            return Err(chief_err(o));
        }
        let (buf_now, buf_prev) = now_and_previous(&mut buffers, current);
        let (chief_now, chief_prev) = now_and_previous(&mut chief_states, current);
        let (burns_now, burns_prev) = now_and_previous(&mut window_burns, current);
        let span = WindowSpan {
            times,
            s0,
            s1,
            t_w,
            t_final,
            burn_times: &burn_times,
            plan,
        };
        let eph_ref = &eph;
        let blocks_ref = &mut blocks;
        let sink_ref = &mut *sink;
        let (_, sink_result) = rayon::join(
            || {
                if !integrate {
                    return;
                }
                let buf = &mut buf_now[..w * n * 6];
                blocks_ref
                    .par_iter_mut()
                    .zip(buf.par_chunks_mut(w * 6 * block_size))
                    .for_each(|(run, out)| integrate_block(run, out, eph_ref, &span));
            },
            || match pending {
                Some((p0, p1, _)) => {
                    let len = p1 - p0;
                    let window = SampleWindow::new(
                        p0,
                        &times[p0..p1],
                        chief_prev,
                        &buf_prev[..len * n * 6],
                        block_size,
                        n,
                    )
                    .with_burns(burns_prev);
                    sink_ref.on_window(&window)
                }
                None => Ok(()),
            },
        );
        sink_result.map_err(PropagationError::Sink)?;
        if !integrate {
            break;
        }
        if let Some(r) = blocks.iter().find(|r| r.failure.is_some()) {
            return Err(PropagationError::Deputies {
                first: r.first,
                end: r.first + r.n,
                outcome: r.failure.clone().unwrap_or_default(),
            });
        }
        burns_now.clear();
        for r in &mut blocks {
            burns_now.append(&mut r.burns);
        }
        burns_now.sort_by(|a, b| a.t_s.total_cmp(&b.t_s).then(a.deputy.cmp(&b.deputy)));
        chief_now.clear();
        for &t in &times[s0..s1] {
            chief_now.push(
                eph.state_at(t)
                    .map_err(|e| PropagationError::Chief(e.to_string()))?,
            );
        }
        pending = Some((s0, s1, current));
        // Keep the chief back to the earliest step any block may still need for dense output.
        let oldest = blocks
            .iter()
            .filter_map(|r| r.integrator.as_ref().map(Integrator::t_prev))
            .fold(f64::INFINITY, f64::min);
        eph.drop_before(oldest);
        s0 = s1;
        current = 1 - current;
    }

    let mut report = PropagationReport {
        chief: chief.stats(),
        deputies: Stats::default(),
        blocks: blocks.len(),
    };
    for r in &blocks {
        if let Some(i) = &r.integrator {
            report.deputies += i.stats();
        }
        if let Some(ab) = &r.adams {
            report.deputies += Stats {
                steps: ab.steps,
                accepted: ab.steps,
                rejected: 0,
                rhs_evaluations: 2 * ab.steps,
                dense_evaluations: 0,
            };
        }
    }
    Ok(report)
}
