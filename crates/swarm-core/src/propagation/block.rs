//! One block of deputies: the ODE system of their LVLH states relative to the chief
//! ephemeris, and its integration over an output window, by the Runge-Kutta method with error
//! control and dense output or by fixed-step Adams-Bashforth-Moulton on the sample grid,
//! stopping at every impulse of the window to apply it.

use super::ephemeris::{ChiefEphemeris, SegmentHint};
use super::failure::{Body, Failure, FailureKind, PropagationError};
use super::grid::SampleTimes;
use super::impulse::{Burn, ImpulseHook};
use super::problem::{DeputyDynamics, DeputyStepper, PropagationSettings, SwarmProblem};
use crate::dynamics::{array6, DynamicsError, Hcw};
use crate::integrate::{
    AdamsPece, AdamsStepper, ErrorNorm, Integrator, IntegratorOptions, Method, OdeSystem, Stats,
    Tolerance,
};

/// A block of deputies: the ODE system of their LVLH states, without the chief attached.
#[derive(Clone, Debug)]
pub(super) struct BlockData {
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

/// A block's integration: its integrator, where it is on the sample grid, its failure, and the
/// burns of the window in progress.
pub(super) struct BlockRun {
    integrator: Option<Integrator<BlockData>>,
    /// First deputy of the block.
    pub(super) first: usize,
    /// Deputies in the block.
    pub(super) n: usize,
    next_sample: usize,
    /// Why the block stopped, if it did.
    pub(super) failure: Option<Failure>,
    /// Index of the next burn time.
    next_burn: usize,
    /// The burns of the current window.
    pub(super) burns: Vec<Burn>,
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
    /// The time of that point [s] (as of the end of the last window integrated).
    t_s: f64,
    steps_per_sample: usize,
    /// Steps taken by the stepper (each two evaluations).
    steps: u64,
    /// A derivative, for the start-up points.
    f: Vec<f64>,
    /// Tolerances of the error estimate.
    atol: f64,
    rtol: f64,
}

/// The options of every block's Runge-Kutta integrator: each deputy meets the tolerance
/// ([`ErrorNorm::MaxGroupRms`]). With the Adams stepper the Runge-Kutta start-up feeds the
/// Adams history: 1000x tighter than the run, so that its errors do not show in the first
/// steps' error estimates (a few extra steps, once).
fn block_options(s: &PropagationSettings, adams: bool) -> IntegratorOptions {
    let mut o = IntegratorOptions::new(s.method, s.rtol, s.atol);
    o.rtol = Tolerance::Scalar(s.rtol);
    o.atol = Tolerance::Scalar(s.atol);
    o.h_max_s = s.h_max_s;
    o.norm = ErrorNorm::MaxGroupRms { group: 6 };
    o.dense = s.dense_output;
    if s.method == Method::Rk4 {
        o.h_init_s = s.fixed_step_s;
    }
    if adams {
        o.rtol = Tolerance::Scalar((s.rtol * 1e-3).max(1e-15));
        o.atol = Tolerance::Scalar(s.atol * 1e-3);
    }
    o
}

/// The blocks of `problem`: `settings.block_size` deputies each, by deputy index, started at
/// t = 0 on the chief `eph` (which covers the first step margin).
///
/// # Errors
/// Invalid settings or Adams configuration, or a block failing at its initial state.
pub(super) fn start_blocks(
    problem: &SwarmProblem,
    settings: &PropagationSettings,
    times: SampleTimes<'_>,
    eph: &ChiefEphemeris,
) -> Result<Vec<BlockRun>, PropagationError> {
    let n = problem.deputies0.len();
    let adams = match settings.deputy_stepper {
        DeputyStepper::Method => None,
        DeputyStepper::AdamsPece {
            order,
            steps_per_sample,
        } => Some((
            check_adams(order, steps_per_sample, times)?,
            steps_per_sample,
        )),
    };
    let opts = block_options(settings, adams.is_some());
    let t0 = 0.0;
    let mut blocks: Vec<BlockRun> = Vec::new();
    let mut first = 0;
    while first < n {
        let nb = settings.block_size.min(n - first);
        let body = Body::Deputies {
            first,
            end: first + nb,
            deputy: None,
        };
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
            chief: eph,
        });
        if let Err(o) = i.reset(t0, &y0) {
            run.failure = Some(Failure::of_outcome(&o, body));
        }
        if let Some((method, steps_per_sample)) = &adams {
            let mut ab = AdamsBlock {
                stepper: AdamsStepper::new(method.clone(), 6 * nb),
                sample: 0,
                substep: 0,
                t_s: t0,
                steps_per_sample: *steps_per_sample,
                steps: 0,
                f: vec![0.0; 6 * nb],
                atol: settings.atol,
                rtol: settings.rtol,
            };
            match deputy_rhs(&i.system().data, eph, t0, &y0, &mut ab.f) {
                Ok(()) => ab.stepper.push(&y0, &ab.f),
                Err(e) => run.failure = Some(Failure::of_dynamics(e, t0, body)),
            }
            run.adams = Some(ab);
        }
        run.integrator = Some(i.map_system(|a| a.data));
        if let Some(f) = run.failure.take() {
            return Err(f.into());
        }
        blocks.push(run);
        first += nb;
    }
    Ok(blocks)
}

impl BlockRun {
    /// The block's deputies as a failure location.
    fn body(&self, deputy: Option<usize>) -> Body {
        Body::Deputies {
            first: self.first,
            end: self.first + self.n,
            deputy,
        }
    }

    /// The earliest time any block may still need from the chief for its dense output.
    pub(super) fn oldest_needed_s(&self) -> f64 {
        let Some(integ) = self.integrator.as_ref() else {
            return f64::INFINITY;
        };
        match &self.adams {
            // The Runge-Kutta integrator left behind by the stepper (after the start-up) is
            // reset at the stepper's point before it steps again: only the stepper's point on
            // is needed. Without this the chief was kept from the start (12 KB an orbit).
            Some(ab) if integ.t() < ab.t_s => ab.t_s,
            _ => integ.t_prev(),
        }
    }

    /// The block's integrator work.
    pub(super) fn stats(&self) -> Stats {
        let mut s = self
            .integrator
            .as_ref()
            .map(Integrator::stats)
            .unwrap_or_default();
        if let Some(ab) = &self.adams {
            s += Stats {
                steps: ab.steps,
                accepted: ab.steps,
                rejected: 0,
                rhs_evaluations: 2 * ab.steps,
                dense_evaluations: 0,
            };
        }
        s
    }
}

/// The window being integrated: its samples `s0..s1` ending at `t_w`, the end of the run, and
/// the impulses known so far.
pub(super) struct WindowSpan<'a> {
    pub(super) times: SampleTimes<'a>,
    /// Samples `s0..s1` themselves.
    pub(super) window_times: &'a [f64],
    pub(super) s0: usize,
    pub(super) s1: usize,
    pub(super) t_w: f64,
    pub(super) t_final: f64,
    pub(super) burn_times: &'a [f64],
    pub(super) impulses: Option<&'a dyn ImpulseHook>,
}

/// Applies the impulse of `hook` at `t_s` to every deputy of a block whose states are `y`
/// (deputies `first..`), recording the burns.
fn apply_impulse(
    hook: &dyn ImpulseHook,
    eph: &ChiefEphemeris,
    t_s: f64,
    first: usize,
    y: &mut [f64],
    burns: &mut Vec<Burn>,
) -> Result<(), (FailureKind, Option<usize>)> {
    let f = eph
        .frame_at(t_s)
        .map_err(|e| (FailureKind::from(e), None))?;
    for (i, s) in y.chunks_exact_mut(6).enumerate() {
        let state = array6(s);
        let before = [s[3], s[4], s[5]];
        let v = hook
            .velocity_after(t_s, &f, first + i, &state)
            .map_err(|k| (k, Some(first + i)))?;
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
/// and stopping at each impulse of the window to apply it.
pub(super) fn integrate_block(
    run: &mut BlockRun,
    out: &mut [f64],
    eph: &ChiefEphemeris,
    w: &WindowSpan<'_>,
) {
    let (s0, t_w, t_final) = (w.s0, w.t_w, w.t_final);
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
    let body = run.body(None);
    // The integrator reads the window's samples, indexed from s0.
    debug_assert_eq!(
        run.next_sample, s0,
        "samples before the window were all emitted"
    );
    let mut next_in_window = run.next_sample - s0;
    let mut on_sample = |k: usize, _t: f64, y: &[f64]| {
        out[k * nb * 6..(k + 1) * nb * 6].copy_from_slice(y);
    };
    loop {
        let next_burn = w.burn_times.get(run.next_burn).copied();
        match (next_burn, w.impulses) {
            (Some(tb), Some(hook)) if tb <= t_w => {
                // Land exactly on the burn time, then change the velocities.
                let outcome = att.advance(
                    tb,
                    tb,
                    w.window_times,
                    &mut next_in_window,
                    &[],
                    &mut on_sample,
                );
                if !outcome.is_ok() {
                    run.failure = Some(Failure::of_outcome(&outcome, body));
                    break;
                }
                run.scratch.clear();
                run.scratch.extend_from_slice(att.y());
                if let Err((kind, deputy)) =
                    apply_impulse(hook, eph, tb, run.first, &mut run.scratch, &mut run.burns)
                {
                    run.failure = Some(Failure {
                        kind,
                        t_s: tb,
                        body: run.body(deputy),
                    });
                    break;
                }
                if let Err(o) = att.reset_state(&run.scratch) {
                    run.failure = Some(Failure::of_outcome(&o, body));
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
                    w.window_times,
                    &mut next_in_window,
                    &[],
                    &mut on_sample,
                );
                if !outcome.is_ok() {
                    run.failure = Some(Failure::of_outcome(&outcome, body));
                }
                break;
            }
        }
    }
    run.next_sample = s0 + next_in_window;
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
    let body = run.body(None);
    let (Some(integ), Some(ab)) = (run.integrator.take(), run.adams.as_mut()) else {
        return;
    };
    let mut att = integ.map_system(|d| AttachedBlock {
        data: d,
        chief: eph,
    });
    let d = 6 * run.n;
    let (atol, rtol) = (ab.atol, ab.rtol);
    let dt = grid_step(times);
    let h = dt / ab.steps_per_sample as f64;
    let mut failure: Option<Failure> = None;
    while run.next_sample < s1 {
        let (k, i) = (ab.sample, ab.substep);
        if i == 0 && k == run.next_sample {
            let o = (k - s0) * d;
            out[o..o + d].copy_from_slice(ab.stepper.y());
            run.next_sample += 1;
            continue;
        }
        let (t_new, next) = if i + 1 == ab.steps_per_sample {
            (times.at(k + 1), (k + 1, 0))
        } else {
            (times.at(k) + (i + 1) as f64 * h, (k, i + 1))
        };
        if let Some(hook) = w.impulses {
            let t_here = times.at(k) + i as f64 * h;
            let due = |tb: f64| tb < t_new && tb <= w.t_w;
            if w.burn_times.get(run.next_burn).is_some_and(|&tb| due(tb)) {
                let mut burns = AdamsBurns {
                    att: &mut att,
                    ab,
                    next_burn: &mut run.next_burn,
                    burns: &mut run.burns,
                    scratch: &mut run.scratch,
                    first: run.first,
                    body,
                };
                if let Err(f) = burns.apply(hook, eph, w.burn_times, t_here, t_new, due) {
                    failure = Some(f);
                    break;
                }
                (ab.sample, ab.substep) = next;
                continue;
            }
        }
        let uniform = uniform_interval(times, k, dt);
        if !ab.stepper.is_started() || !uniform {
            // Start-up (or the shorter last interval): the Runge-Kutta integrator, landing on
            // the grid point, from the stepper's state if the stepper has moved on.
            if ab.stepper.is_started() {
                let t = times.at(k) + i as f64 * h;
                run.scratch.clear();
                run.scratch.extend_from_slice(ab.stepper.y());
                if let Err(o) = att.reset(t, &run.scratch) {
                    failure = Some(Failure::of_outcome(&o, body));
                    break;
                }
            }
            while att.t() < t_new {
                if let Err(o) = att.step(t_new) {
                    failure = Some(Failure::of_outcome(&o, body));
                    break;
                }
            }
            if failure.is_some() {
                break;
            }
            if let Err(e) = deputy_rhs(&att.system().data, eph, t_new, att.y(), &mut ab.f) {
                failure = Some(Failure::of_dynamics(e, t_new, body));
                break;
            }
            ab.stepper.push(att.y(), &ab.f);
        } else {
            let data = &att.system().data;
            let mut rhs = |t: f64, y: &[f64], dy: &mut [f64]| deputy_rhs(data, eph, t, y, dy);
            match ab.stepper.step(t_new, h, atol, rtol, 6, &mut rhs) {
                Ok(err) if err <= 1.0 => {}
                Ok(err) => {
                    failure = Some(Failure {
                        kind: FailureKind::ErrorEstimate {
                            ratio: err,
                            steps_per_sample: ab.steps_per_sample,
                        },
                        t_s: t_new,
                        body,
                    });
                    break;
                }
                Err(e) => {
                    failure = Some(Failure::of_dynamics(e, t_new, body));
                    break;
                }
            }
            ab.steps += 1;
        }
        (ab.sample, ab.substep) = next;
    }
    // A burn at the window's last sample, which holds the state before it (as on the
    // Runge-Kutta path): applied here, the history restarting at the same point.
    if let (None, Some(hook)) = (&failure, w.impulses) {
        let t_here = times.at(ab.sample) + ab.substep as f64 * h;
        let due = |tb: f64| tb <= t_here && tb <= w.t_w;
        if w.burn_times.get(run.next_burn).is_some_and(|&tb| due(tb)) {
            let mut burns = AdamsBurns {
                att: &mut att,
                ab,
                next_burn: &mut run.next_burn,
                burns: &mut run.burns,
                scratch: &mut run.scratch,
                first: run.first,
                body,
            };
            failure = burns
                .apply(hook, eph, w.burn_times, t_here, t_here, due)
                .err();
        }
    }
    ab.t_s = times.at(ab.sample) + ab.substep as f64 * h;
    run.failure = failure;
    run.integrator = Some(att.map_system(|a| a.data));
}

/// What an Adams block needs to apply burns: its Runge-Kutta integrator (on the chief), its
/// stepper, and the block's burn bookkeeping.
struct AdamsBurns<'r, 'e> {
    att: &'r mut Integrator<AttachedBlock<'e>>,
    ab: &'r mut AdamsBlock,
    next_burn: &'r mut usize,
    burns: &'r mut Vec<Burn>,
    scratch: &'r mut Vec<f64>,
    first: usize,
    body: Body,
}

impl AdamsBurns<'_, '_> {
    /// From the stepper's grid point `t_here`: the Runge-Kutta integrator to each burn time
    /// `tb` with `due(tb)`, the burn applied there, then on to the grid point `t_new`, where
    /// the Adams history restarts (the burn changed the velocities, so the derivatives before
    /// it belong to another trajectory). The next `order - 1` grid points then come from the
    /// start-up, as at t = 0.
    fn apply(
        &mut self,
        hook: &dyn ImpulseHook,
        eph: &ChiefEphemeris,
        burn_times: &[f64],
        t_here: f64,
        t_new: f64,
        due: impl Fn(f64) -> bool,
    ) -> Result<(), Failure> {
        let body = self.body;
        let att = &mut *self.att;
        self.scratch.clear();
        self.scratch.extend_from_slice(self.ab.stepper.y());
        att.reset(t_here, self.scratch)
            .map_err(|o| Failure::of_outcome(&o, body))?;
        while let Some(&tb) = burn_times.get(*self.next_burn).filter(|&&tb| due(tb)) {
            while att.t() < tb {
                att.step(tb).map_err(|o| Failure::of_outcome(&o, body))?;
            }
            self.scratch.clear();
            self.scratch.extend_from_slice(att.y());
            apply_impulse(hook, eph, tb, self.first, self.scratch, self.burns).map_err(
                |(kind, deputy)| Failure {
                    kind,
                    t_s: tb,
                    body: body.with_deputy(deputy),
                },
            )?;
            att.reset_state(self.scratch)
                .map_err(|o| Failure::of_outcome(&o, body))?;
            *self.next_burn += 1;
        }
        while att.t() < t_new {
            att.step(t_new).map_err(|o| Failure::of_outcome(&o, body))?;
        }
        deputy_rhs(&att.system().data, eph, t_new, att.y(), &mut self.ab.f)
            .map_err(|e| Failure::of_dynamics(e, t_new, body))?;
        self.ab.stepper.clear();
        self.ab.stepper.push(att.y(), &self.ab.f);
        Ok(())
    }
}

/// True if the interval from sample `k` to `k + 1` has the grid's length `dt`, to 1e-9 of it
/// plus the rounding of the times themselves (`k dt` is rounded to about 1e-16 of itself).
fn uniform_interval(times: SampleTimes<'_>, k: usize, dt: f64) -> bool {
    let (t0, t1) = (times.at(k), times.at(k + 1));
    ((t1 - t0) - dt).abs() <= 1e-9 * dt + 1e-15 * t1.abs()
}

/// The step of a grid: its first interval (0 with a single sample).
fn grid_step(times: SampleTimes<'_>) -> f64 {
    if times.len() > 1 {
        times.at(1) - times.at(0)
    } else {
        0.0
    }
}

/// Checks that [`DeputyStepper::AdamsPece`] can run on `times`.
fn check_adams(
    order: usize,
    steps_per_sample: usize,
    times: SampleTimes<'_>,
) -> Result<AdamsPece, PropagationError> {
    let method = AdamsPece::new(order).map_err(PropagationError::Problem)?;
    if steps_per_sample == 0 {
        return Err(PropagationError::Problem(
            "adams steps_per_sample must be >= 1".into(),
        ));
    }
    let dt = grid_step(times);
    let n = times.len();
    let uniform = n >= 2
        && times.at(0) == 0.0
        && dt > 0.0
        && (0..n.saturating_sub(2)).all(|k| uniform_interval(times, k, dt))
        && times.at(n - 1) - times.at(n - 2) <= dt * (1.0 + 1e-9) + 1e-15 * times.at(n - 1).abs();
    if !uniform {
        return Err(PropagationError::Problem(
            "the Adams deputy stepper needs samples uniformly spaced from t = 0 (the last \
             interval may be shorter)"
                .into(),
        ));
    }
    Ok(method)
}
