//! One deputy flying a reference on the truth model: the nonlinear relative dynamics with J2
//! and (optionally) drag (Morgan et al., App. B, Eqs. 62-64) about a chief integrated once into
//! a [`ChiefEphemeris`] (App. A, with drag when the deputy has it), free or under the impulsive
//! LQR, with or without navigation and actuator errors.
//!
//! The loop: impulses at `t_k = k dt` (`dt = period / impulses_per_orbit`); at each, the
//! integrator has landed on `t_k` exactly, the controller measures the state (with navigation
//! errors), compares it with the reference at `t_k` (through the chief's frame), commands
//! `dv = -K e` (zero inside the dead band), the actuator applies it (with its errors) and
//! [`Integrator::reset_state`] restarts the integration from the new velocity. Between
//! impulses the metrics are sampled from dense output on their own grid, so they do not depend
//! on the impulse grid and do not change the step sequence.

use super::errors::{ErrorModel, ErrorStream};
use super::impulsive::ImpulsiveLqr;
use super::reference::{Reference, ReferenceError, ReferenceState};
use crate::dynamics::array6;
use crate::dynamics::{DynamicsError, RelativeModel};
use crate::error::ErrorKind;
use crate::integrate::{Integrator, IntegratorOptions, Method, OdeSystem, Outcome};
use crate::propagation::{Body, ChiefEphemeris, Failure};
use std::sync::atomic::{AtomicBool, Ordering};

/// The truth model of one deputy: its LVLH state relative to the chief of `eph`.
pub struct TruthDeputy<'a> {
    /// The chief's trajectory (and dynamics).
    pub eph: &'a ChiefEphemeris,
    /// The relative model (J2, with or without drag).
    pub model: RelativeModel,
    /// The deputy's `1/2 C_d A / m` [m^2/kg] (unused without drag).
    pub half_b_m2_kg: f64,
}

impl OdeSystem for TruthDeputy<'_> {
    type Error = DynamicsError;
    fn dim(&self) -> usize {
        6
    }
    #[inline]
    fn rhs(&self, t: f64, y: &[f64], d: &mut [f64]) -> Result<(), DynamicsError> {
        let f = self.eph.frame_at(t)?;
        let a = self.model.acceleration(&f, self.half_b_m2_kg, &array6(y))?;
        d[..3].copy_from_slice(&y[3..6]);
        d[3..].copy_from_slice(&a);
        Ok(())
    }
}

/// Time grid and integration settings of a flight.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FlightSettings {
    /// Length in periods of the initial osculating chief orbit.
    pub orbits: f64,
    /// That period [s].
    pub period_s: f64,
    /// Impulses (control instants) per orbit; also the rows of the history.
    pub impulses_per_orbit: u32,
    /// Metric samples per orbit (tracking error, Eq. 1 drift).
    pub samples_per_orbit: u32,
    /// Integration method.
    pub method: Method,
    /// Relative tolerance [-].
    pub rtol: f64,
    /// Absolute tolerance [m, m/s].
    pub atol: f64,
    /// Largest step [s] (also capped at the impulse interval).
    pub h_max_s: f64,
    /// Fixed step of RK4 [s].
    pub fixed_step_s: f64,
    /// Commanded impulses smaller than this are not fired [m/s].
    pub deadband_m_s: f64,
    /// Keep the history rows (memory: one row per control instant).
    pub keep_history: bool,
}

impl FlightSettings {
    /// End of the flight [s].
    pub fn t_final_s(&self) -> f64 {
        self.orbits * self.period_s
    }

    /// Number of impulse intervals (the last control instant is the end, where nothing fires).
    pub fn intervals(&self) -> usize {
        ((self.orbits * f64::from(self.impulses_per_orbit)).round() as usize).max(1)
    }
}

/// How the deputy is flown.
#[derive(Clone, Copy, Debug)]
pub struct Pilot<'a> {
    /// The controller (`None`: free flight).
    pub controller: Option<&'a ImpulsiveLqr>,
    /// Error sizes and the deputy's stream (`None`: perfect navigation and actuation).
    pub errors: Option<(&'a ErrorModel, u64, u64)>,
    /// When set (from any thread), the flight ends at its next control interval with
    /// [`FlightError::Cancelled`].
    pub stop: Option<&'a AtomicBool>,
}

/// One row of the history: the state at a control instant, before the impulse.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct HistoryRow {
    /// Time [s].
    pub t_s: f64,
    /// The chief's argument of latitude [rad].
    pub argl_rad: f64,
    /// The reference's state [m, m/s].
    pub reference: [f64; 6],
    /// The deputy's true state [m, m/s].
    pub deputy: [f64; 6],
    /// The impulse applied at this instant [m/s].
    pub delta_v_m_s: [f64; 3],
    /// Sum of the applied impulses' norms up to and including this one [m/s].
    pub cumulative_delta_v_m_s: f64,
}

/// What a flight measured.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct FlightMetrics {
    /// Sum of `|dv|` applied [m/s].
    pub delta_v_total_m_s: f64,
    /// `delta_v_total_m_s / orbits` [m/s per orbit].
    pub delta_v_per_orbit_m_s: f64,
    /// Per orbit, in the paper's convention `|dx'| + |dy'| + |dz'|` [m/s per orbit].
    pub delta_v_sum_abs_per_orbit_m_s: f64,
    /// Per orbit, of the commanded impulses [m/s per orbit].
    pub commanded_delta_v_per_orbit_m_s: f64,
    /// Impulses fired.
    pub impulses_fired: usize,
    /// RMS over the metric samples of `|l - l_d|` [m].
    pub rms_position_error_m: f64,
    /// Largest `|l - l_d|` [m].
    pub max_position_error_m: f64,
    /// `|l - l_d|` at the end [m].
    pub final_position_error_m: f64,
    /// RMS of `|l' - l_d'|` [m/s].
    pub rms_velocity_error_m_s: f64,
    /// Least-squares slope of `|l - l_d|` against the orbit number [m/orbit]: how fast the
    /// deputy leaves its reference.
    pub deviation_rate_m_per_orbit: f64,
    /// Morgan Eq. 1 per orbit: `(max_t |y| - max_{t <= T} |y|) / orbits` [m/orbit].
    pub eq1_drift_m_per_orbit: f64,
}

/// A flight's result.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FlightResult {
    /// The metrics.
    pub metrics: FlightMetrics,
    /// One row per control instant.
    pub history: Vec<HistoryRow>,
}

/// Why a flight failed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum FlightError {
    /// The integration failed.
    #[error("integration: {}", .0.describe())]
    Integration(Failure),
    /// The reference could not be evaluated.
    #[error("reference: {0}")]
    Reference(#[from] ReferenceError),
    /// Invalid settings.
    #[error("{0}")]
    Settings(String),
    /// Stopped by [`Pilot::stop`].
    #[error("cancelled")]
    Cancelled,
}

impl FlightError {
    /// The class of the error.
    pub fn kind(&self) -> ErrorKind {
        match self {
            FlightError::Integration(f) => f.kind.error_kind(),
            FlightError::Reference(e) => e.kind(),
            FlightError::Settings(_) => ErrorKind::Input,
            FlightError::Cancelled => ErrorKind::Cancelled,
        }
    }

    /// The integration failure, if the flight failed in one.
    pub fn failure(&self) -> Option<&Failure> {
        match self {
            FlightError::Integration(f) => Some(f),
            _ => None,
        }
    }
}

impl From<DynamicsError> for FlightError {
    fn from(e: DynamicsError) -> Self {
        FlightError::Reference(ReferenceError::Chief(e))
    }
}

/// Streaming metric accumulators.
#[derive(Default)]
struct Accumulator {
    n: usize,
    sum_e2: f64,
    sum_v2: f64,
    max_e: f64,
    last_e: f64,
    // Least squares of |e| on the orbit number.
    s_x: f64,
    s_y: f64,
    s_xx: f64,
    s_xy: f64,
    max_y_all: f64,
    max_y_first: f64,
    failure: Option<FlightError>,
}

impl Accumulator {
    fn add(&mut self, orbit: f64, first_orbit: bool, deputy: &[f64], r: &ReferenceState) {
        let e = norm3(&std::array::from_fn::<f64, 3, _>(|i| {
            deputy[i] - r.position_m[i]
        }));
        let ev = norm3(&std::array::from_fn::<f64, 3, _>(|i| {
            deputy[3 + i] - r.velocity_m_s[i]
        }));
        self.n += 1;
        self.sum_e2 += e * e;
        self.sum_v2 += ev * ev;
        self.max_e = self.max_e.max(e);
        self.last_e = e;
        self.s_x += orbit;
        self.s_y += e;
        self.s_xx += orbit * orbit;
        self.s_xy += orbit * e;
        let y = deputy[1].abs();
        self.max_y_all = self.max_y_all.max(y);
        if first_orbit {
            self.max_y_first = self.max_y_first.max(y);
        }
    }

    fn slope(&self) -> f64 {
        let n = self.n as f64;
        let d = n * self.s_xx - self.s_x * self.s_x;
        if d > 0.0 {
            (n * self.s_xy - self.s_x * self.s_y) / d
        } else {
            0.0
        }
    }
}

fn norm3(v: &[f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

/// Flies one deputy from `x0` [m, m/s] at t = 0 along `reference` on the truth model (chief
/// `eph`, relative `model`, `half_b_m2_kg`), as `pilot` says, over `settings`. `eph` must cover
/// `[0, t_final + h_max]`.
///
/// # Errors
/// [`FlightError`] for invalid settings, an integration failure (e.g. re-entry) or a reference
/// that cannot be evaluated.
pub fn fly(
    eph: &ChiefEphemeris,
    model: RelativeModel,
    half_b_m2_kg: f64,
    reference: &Reference,
    x0: &[f64; 6],
    pilot: &Pilot<'_>,
    settings: &FlightSettings,
) -> Result<FlightResult, FlightError> {
    let t_final = settings.t_final_s();
    let intervals = settings.intervals();
    let dt = t_final / intervals as f64;
    if !(t_final.is_finite() && t_final > 0.0 && settings.samples_per_orbit > 0) {
        return Err(FlightError::Settings(
            "a flight needs orbits > 0 and samples_per_orbit > 0".into(),
        ));
    }
    let mut opts = IntegratorOptions::new(settings.method, settings.rtol, settings.atol);
    opts.h_max_s = settings.h_max_s.min(dt);
    if settings.method == Method::Rk4 {
        opts.h_init_s = settings.fixed_step_s.min(opts.h_max_s);
    }
    let truth = TruthDeputy {
        eph,
        model,
        half_b_m2_kg,
    };
    let mut integ = Integrator::new(truth, settings.method, opts)
        .map_err(|e| FlightError::Settings(e.to_string()))?;
    let body = Body::Deputies {
        first: 0,
        end: 1,
        deputy: Some(0),
    };
    let fail = |o: Outcome<DynamicsError>| FlightError::Integration(Failure::of_outcome(&o, body));
    integ.reset(0.0, x0).map_err(fail)?;
    let chief = *eph.dynamics();
    // Computed per control interval, not kept: memory does not grow with the flight.
    let grid = crate::propagation::SampleGrid::new(
        settings.period_s,
        settings.orbits,
        settings.samples_per_orbit,
    );
    let mut samples: Vec<f64> = Vec::new();
    let first_orbit_end = settings.period_s * (1.0 + 1e-12);
    let mut acc = Accumulator::default();
    let mut next = 0;
    let mut errors = pilot
        .errors
        .map(|(m, seed, deputy)| (m, ErrorStream::new(seed, deputy)));
    let mut history = Vec::with_capacity(if settings.keep_history {
        intervals + 1
    } else {
        0
    });
    let (mut total, mut sum_abs, mut commanded, mut fired) = (0.0, 0.0, 0.0, 0usize);

    for k in 0..=intervals {
        if pilot.stop.is_some_and(|s| s.load(Ordering::Relaxed)) {
            return Err(FlightError::Cancelled);
        }
        let t_k = if k == intervals {
            t_final
        } else {
            k as f64 * dt
        };
        {
            let acc = &mut acc;
            let mut on_sample = |_i: usize, t: f64, y: &[f64]| {
                if acc.failure.is_some() {
                    return;
                }
                let r = eph
                    .frame_at(t)
                    .map_err(ReferenceError::from)
                    .and_then(|f| reference.state_at(t, &chief, &f));
                match r {
                    Ok(r) => acc.add(t / settings.period_s, t <= first_orbit_end, y, &r),
                    Err(e) => acc.failure = Some(e.into()),
                }
            };
            // The samples up to t_k not emitted yet.
            samples.clear();
            let mut end = next;
            while end < grid.len() && grid.at(end) <= t_k {
                samples.push(grid.at(end));
                end += 1;
            }
            let mut emitted = 0;
            let outcome = integ.advance(t_k, t_k, &samples, &mut emitted, &[], &mut on_sample);
            next += emitted;
            if outcome != Outcome::Finished {
                return Err(fail(outcome));
            }
        }
        if let Some(e) = acc.failure.take() {
            return Err(e);
        }
        let state: [f64; 6] = std::array::from_fn(|i| integ.y()[i]);
        let f = eph.frame_at(t_k)?;
        let r = reference.state_at(t_k, &chief, &f)?;
        let mut dv_applied = [0.0; 3];
        if let (Some(c), true) = (pilot.controller, k < intervals) {
            let measured = match &mut errors {
                Some((m, s)) => s.measure(m, &state),
                None => state,
            };
            let rs = r.state();
            let e: [f64; 6] = std::array::from_fn(|i| measured[i] - rs[i]);
            let mut dv = c.delta_v(&e);
            if norm3(&dv) < settings.deadband_m_s {
                dv = [0.0; 3];
            }
            commanded += norm3(&dv);
            dv_applied = match &mut errors {
                Some((m, s)) => s.actuate(m, &dv),
                None => dv,
            };
            if dv_applied != [0.0; 3] {
                fired += 1;
                total += norm3(&dv_applied);
                sum_abs += dv_applied.iter().map(|v| v.abs()).sum::<f64>();
                let mut y = state;
                for i in 0..3 {
                    y[3 + i] += dv_applied[i];
                }
                integ.reset_state(&y).map_err(fail)?;
            }
        }
        if settings.keep_history {
            history.push(HistoryRow {
                t_s: t_k,
                argl_rad: f.x[5],
                reference: r.state(),
                deputy: state,
                delta_v_m_s: dv_applied,
                cumulative_delta_v_m_s: total,
            });
        }
    }
    let n = acc.n.max(1) as f64;
    let orbits = settings.orbits;
    Ok(FlightResult {
        metrics: FlightMetrics {
            delta_v_total_m_s: total,
            delta_v_per_orbit_m_s: total / orbits,
            delta_v_sum_abs_per_orbit_m_s: sum_abs / orbits,
            commanded_delta_v_per_orbit_m_s: commanded / orbits,
            impulses_fired: fired,
            rms_position_error_m: (acc.sum_e2 / n).sqrt(),
            max_position_error_m: acc.max_e,
            final_position_error_m: acc.last_e,
            rms_velocity_error_m_s: (acc.sum_v2 / n).sqrt(),
            deviation_rate_m_per_orbit: acc.slope(),
            eq1_drift_m_per_orbit: (acc.max_y_all - acc.max_y_first) / orbits,
        },
        history,
    })
}
