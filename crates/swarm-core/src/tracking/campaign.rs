//! A tracking scenario run end to end: the chief of each truth model integrated once, the
//! references of every deputy, the controller designed, and every flight (case x deputy) flown
//! in parallel (rayon). Results are collected in case and deputy order and every flight is a
//! deterministic function of the scenario (its error stream is fixed by the seed and the
//! deputy), so the numbers do not depend on the thread count.

use super::flight::{fly, FlightError, FlightResult, Pilot};
use super::impulsive::{DareError, ImpulsiveLqr};
use super::j2_invariant::J2InvariantReference;
use super::natural::J2NaturalReference;
use super::reference::{guided_state, HcwProReference, Reference, ReferenceError, ReferenceKind};
use super::scenario::{CaseSpec, PreparedTracking};
use crate::error::ErrorKind;
use crate::integrate::Outcome;
use crate::propagation::{Body, ChiefEphemeris, ChiefPropagator, Failure};
use rayon::prelude::*;
use std::f64::consts::TAU;
use std::sync::atomic::{AtomicBool, Ordering};

/// The references of one deputy.
#[derive(Clone, Debug, PartialEq)]
pub struct DeputyReferences {
    /// LVLH position at t = 0 [m].
    pub position_m: [f64; 3],
    /// Eq. 41's state (where the J2 references start the deputy in free flight) [m, m/s].
    pub eq41_state: [f64; 6],
    /// Eq. 14's state [m, m/s].
    pub eq14_state: [f64; 6],
    /// The closed J2 reference, if a case uses it (it also carries the closure diagnostics,
    /// which are always computed).
    pub j2_invariant: Reference,
    /// The natural J2 reference, if a case uses it.
    pub j2_natural: Option<Reference>,
    /// The HCW PRO.
    pub hcw_pro: Reference,
}

impl DeputyReferences {
    /// The reference of `kind`.
    pub fn get(&self, kind: ReferenceKind) -> Option<&Reference> {
        match kind {
            ReferenceKind::J2Invariant => Some(&self.j2_invariant),
            ReferenceKind::J2Natural => self.j2_natural.as_ref(),
            ReferenceKind::HcwPro => Some(&self.hcw_pro),
        }
    }

    /// The closed J2 reference.
    pub fn closed(&self) -> Option<&J2InvariantReference> {
        match &self.j2_invariant {
            Reference::J2Invariant(r) => Some(r),
            _ => None,
        }
    }
}

/// The flights of one case.
#[derive(Clone, Debug, PartialEq)]
pub struct CaseRun {
    /// What was flown.
    pub spec: CaseSpec,
    /// One per deputy; `None` where the flight failed (see [`TrackingOutput::failures`]).
    pub flights: Vec<Option<FlightResult>>,
}

/// Everything a run produced.
#[derive(Clone, Debug, PartialEq)]
pub struct TrackingOutput {
    /// The controller.
    pub controller: ImpulsiveLqr,
    /// The references, per deputy.
    pub references: Vec<DeputyReferences>,
    /// The cases, in [`PreparedTracking::cases`] order.
    pub cases: Vec<CaseRun>,
    /// Failed flights.
    pub failures: Vec<FlightFailure>,
    /// Wall time [s].
    pub wall_time_s: f64,
}

/// A failed flight: which case, which deputy, why.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("case {case}, deputy {deputy}: {error}")]
pub struct FlightFailure {
    /// The case (index into [`PreparedTracking::cases`]).
    pub case: usize,
    /// The deputy.
    pub deputy: usize,
    /// Why.
    pub error: FlightError,
}

impl TrackingOutput {
    /// `ok`, or `failed: N flights failed, the first: ...` (summary.json's `status`).
    pub fn status(&self) -> String {
        match self.failures.first() {
            None => "ok".to_string(),
            Some(first) => format!(
                "failed: {} flights failed, the first: {first}",
                self.failures.len()
            ),
        }
    }
}

/// Why a run failed.
#[derive(Debug, thiserror::Error)]
pub enum TrackingError {
    /// A deputy's reference could not be built (a position without an Eq. 41 solution, say).
    #[error("reference.positions_m[{deputy}]: {error}")]
    Reference {
        /// The deputy.
        deputy: usize,
        /// The error.
        error: ReferenceError,
    },
    /// The controller could not be designed.
    #[error("controller: {0}")]
    Controller(#[from] DareError),
    /// A chief integration failed.
    #[error("chief ({}): {}", if *.drag { "with drag" } else { "without drag" }, .failure.describe())]
    Chief {
        /// Its truth model.
        drag: bool,
        /// What happened.
        failure: Failure,
    },
    /// Invalid integration settings.
    #[error("integrator: {0}")]
    Settings(String),
    /// Cancelled by the progress callback before every flight was flown.
    #[error("cancelled")]
    Cancelled,
    /// Some flights failed; the others are in `partial`.
    #[error("{} flights failed, the first: {}", .partial.failures.len(), .partial.failures.first().map_or(String::new(), ToString::to_string))]
    Incomplete {
        /// The run with the failed flights left out.
        partial: Box<TrackingOutput>,
    },
}

impl TrackingError {
    /// The class of the error: a reference without an Eq. 41 solution or a controller that
    /// cannot be designed is bad input; a failed chief or flight has its failure's kind.
    pub fn kind(&self) -> ErrorKind {
        match self {
            TrackingError::Reference { .. }
            | TrackingError::Controller(_)
            | TrackingError::Settings(_) => ErrorKind::Input,
            TrackingError::Chief { failure, .. } => failure.kind.error_kind(),
            TrackingError::Cancelled => ErrorKind::Cancelled,
            TrackingError::Incomplete { partial } => partial
                .failures
                .first()
                .map_or(ErrorKind::Internal, |f| f.error.kind()),
        }
    }

    /// The integration failure (what, when), if the run failed in one: the chief's, or the
    /// first failed flight's.
    pub fn failure(&self) -> Option<&Failure> {
        match self {
            TrackingError::Chief { failure, .. } => Some(failure),
            TrackingError::Incomplete { partial } => {
                partial.failures.first().and_then(|f| f.error.failure())
            }
            _ => None,
        }
    }
}

/// Integrates the chief of `truth` over `[0, t_end]`.
fn chief_ephemeris(
    p: &PreparedTracking,
    truth: &super::scenario::Truth,
    t_end: f64,
) -> Result<ChiefEphemeris, TrackingError> {
    let f = &p.flight;
    let mut eph = ChiefEphemeris::new(truth.chief);
    let mut prop = ChiefPropagator::new(
        truth.chief,
        f.method,
        p.chief_tol,
        &p.chief0,
        f.fixed_step_s,
        f.h_max_s,
    )
    .map_err(|e| TrackingError::Settings(e.to_string()))?;
    let outcome = |o: Outcome<_>| TrackingError::Chief {
        drag: truth.drag,
        failure: Failure::of_outcome(&o, Body::Chief),
    };
    prop.start(0.0, &p.chief0).map_err(outcome)?;
    prop.extend(&mut eph, t_end, t_end).map_err(outcome)?;
    Ok(eph)
}

/// Runs every case of `p`.
///
/// # Errors
/// [`TrackingError`]: a reference or the controller that cannot be built, a chief that cannot
/// be integrated, or failed flights ([`TrackingError::Incomplete`], with the others).
pub fn run_tracking(p: &PreparedTracking) -> Result<TrackingOutput, TrackingError> {
    run_tracking_with_progress(p, &|_, _| {}, &AtomicBool::new(false))
}

/// [`run_tracking`], calling `progress(flights_done, flights)` after each flight (a case
/// flown by one deputy), from whichever thread flew it. Setting `stop` (from any thread) ends
/// every flight at its next control interval and the run with [`TrackingError::Cancelled`].
///
/// # Errors
/// As [`run_tracking`], or [`TrackingError::Cancelled`].
pub fn run_tracking_with_progress(
    p: &PreparedTracking,
    progress: &(dyn Fn(usize, usize) + Sync),
    stop: &AtomicBool,
) -> Result<TrackingOutput, TrackingError> {
    let start = std::time::Instant::now();
    let f = &p.flight;
    let t_final = f.t_final_s();
    let dt = t_final / f.intervals() as f64;
    let controller = ImpulsiveLqr::design(TAU / f.period_s, dt, &p.weights)?;

    // The chiefs, to the end plus a step of margin.
    let t_end = t_final + f.h_max_s.min(dt);
    let ephemerides = p
        .truths
        .par_iter()
        .map(|t| chief_ephemeris(p, t, t_end))
        .collect::<Result<Vec<_>, _>>()?;
    let theta_max = ephemerides
        .iter()
        .map(|e| e.state_at(t_end).map_or(f64::NAN, |x| x[5]))
        .fold(p.chief0[5], f64::max)
        + 0.5;
    let need_natural = p
        .cases
        .iter()
        .any(|c| c.reference == ReferenceKind::J2Natural);

    // The references of every deputy.
    let references = p
        .positions_m
        .par_iter()
        .enumerate()
        .map(|(j, pos)| {
            if stop.load(Ordering::Relaxed) {
                return Err(TrackingError::Cancelled);
            }
            let e = |error| TrackingError::Reference { deputy: j, error };
            let closed =
                J2InvariantReference::build(p.field, &p.chief0, pos, &p.reference).map_err(e)?;
            let natural = if need_natural {
                Some(Reference::J2Natural(Box::new(
                    J2NaturalReference::build(p.field, &p.chief0, pos, theta_max, &p.reference)
                        .map_err(e)?,
                )))
            } else {
                None
            };
            let hcw = HcwProReference::new(p.field, &p.chief0, pos).map_err(e)?;
            let eq14_state = guided_state(
                ReferenceKind::HcwPro.guidance_law(),
                p.field,
                &p.chief0,
                pos,
            )
            .map_err(e)?;
            Ok(DeputyReferences {
                position_m: *pos,
                eq41_state: closed.eq41_state,
                eq14_state,
                j2_invariant: Reference::J2Invariant(Box::new(closed)),
                j2_natural: natural,
                hcw_pro: Reference::HcwPro(hcw),
            })
        })
        .collect::<Result<Vec<_>, TrackingError>>()?;

    // Every flight.
    let n = references.len();
    let jobs: Vec<(usize, usize)> = (0..p.cases.len())
        .flat_map(|c| (0..n).map(move |j| (c, j)))
        .collect();
    let done = std::sync::atomic::AtomicUsize::new(0);
    let flown = |r: Result<FlightResult, FlightError>| {
        let k = done.fetch_add(1, Ordering::Relaxed) + 1;
        progress(k, jobs.len());
        r
    };
    let fly_one = |c: usize, j: usize| -> Result<FlightResult, FlightError> {
        let spec = p.cases[c];
        let ti = p
            .truths
            .iter()
            .position(|t| t.drag == spec.drag)
            .ok_or_else(|| FlightError::Settings("no truth model for the case".into()))?;
        let (truth, eph) = (&p.truths[ti], &ephemerides[ti]);
        let refs = &references[j];
        let reference = refs
            .get(spec.reference)
            .ok_or_else(|| FlightError::Settings("reference not built".into()))?;
        let x0 = if spec.controlled {
            let f0 = eph.frame_at(0.0)?;
            reference.state_at(0.0, &truth.chief, &f0)?.state()
        } else {
            match spec.reference {
                ReferenceKind::HcwPro => refs.eq14_state,
                _ => refs.eq41_state,
            }
        };
        let pilot = Pilot {
            controller: spec.controlled.then_some(&controller),
            errors: spec.errors.then_some((&p.errors, p.seed, j as u64)),
            stop: Some(stop),
        };
        fly(
            eph,
            truth.relative,
            p.deputy_half_b_m2_kg,
            reference,
            &x0,
            &pilot,
            f,
        )
    };
    let results: Vec<Result<FlightResult, FlightError>> = jobs
        .par_iter()
        .map(|&(c, j)| flown(fly_one(c, j)))
        .collect();
    if stop.load(Ordering::Relaxed) {
        return Err(TrackingError::Cancelled);
    }

    let mut cases: Vec<CaseRun> = p
        .cases
        .iter()
        .map(|&spec| CaseRun {
            spec,
            flights: Vec::with_capacity(n),
        })
        .collect();
    let mut failures = Vec::new();
    for (&(c, j), r) in jobs.iter().zip(results) {
        match r {
            Ok(f) => cases[c].flights.push(Some(f)),
            Err(e) => {
                failures.push(FlightFailure {
                    case: c,
                    deputy: j,
                    error: e,
                });
                cases[c].flights.push(None);
            }
        }
    }
    let out = TrackingOutput {
        controller,
        references,
        cases,
        failures,
        wall_time_s: start.elapsed().as_secs_f64(),
    };
    if out.failures.is_empty() {
        Ok(out)
    } else {
        Err(TrackingError::Incomplete {
            partial: Box::new(out),
        })
    }
}
