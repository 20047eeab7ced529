//! The chief of a swarm run, integrated once and ahead of the deputies: its propagator, its
//! ephemeris and, with re-burns, the impulse times found on it. The engine's deputies read it,
//! and so can anything that needs the engine's chief (an on-board loop's chief feed, a test).

use super::ephemeris::{ChiefEphemeris, ChiefPropagator};
use super::failure::{Body, Failure, PropagationError};
use super::impulse::ImpulseHook;
use super::problem::{PropagationSettings, SwarmProblem};
use crate::dynamics::DynamicsError;
use crate::integrate::Outcome;

/// The chief's integration over a run `[0, t_final]`, kept a step margin ahead of where it is
/// asked for.
pub struct ChiefTrack {
    propagator: ChiefPropagator,
    ephemeris: ChiefEphemeris,
    t_final: f64,
    margin: f64,
}

impl std::fmt::Debug for ChiefTrack {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ChiefTrack")
            .field("t_final", &self.t_final)
            .field("covered_s", &self.ephemeris.end_s())
            .finish()
    }
}

/// `settings` with the largest step capped to the run, as every integrator of the run uses
/// them: no step (nor the initial-step probe) may reach past the end of the run or beyond the
/// chief's coverage margin.
///
/// # Errors
/// A run that does not end after t = 0, or no finite positive largest step.
pub fn run_settings(
    settings: &PropagationSettings,
    t_final: f64,
) -> Result<PropagationSettings, PropagationError> {
    if t_final.is_nan() || t_final <= 0.0 {
        return Err(PropagationError::Problem(
            "the run must end after t = 0".into(),
        ));
    }
    let mut s = settings.clone();
    s.h_max_s = s.h_max_s.min(t_final);
    if !(s.h_max_s.is_finite() && s.h_max_s > 0.0) {
        return Err(PropagationError::Problem(
            "h_max_s must be finite and > 0".into(),
        ));
    }
    Ok(s)
}

fn chief_failure(o: &Outcome<DynamicsError>) -> PropagationError {
    Failure::of_outcome(o, Body::Chief).into()
}

impl ChiefTrack {
    /// Starts the chief of `problem` at t = 0 with the run's `settings` (from [`run_settings`])
    /// for a run ending at `t_final`, covering the first step margin.
    ///
    /// # Errors
    /// Invalid settings, or the chief failing in its first steps.
    pub fn start(
        problem: &SwarmProblem,
        settings: &PropagationSettings,
        t_final: f64,
    ) -> Result<Self, PropagationError> {
        let margin = settings.h_max_s;
        let mut propagator = ChiefPropagator::new(
            problem.chief_dynamics,
            settings.method,
            settings.chief_tol,
            &problem.chief0,
            settings.fixed_step_s,
            settings.h_max_s,
        )?;
        propagator
            .start(0.0, &problem.chief0)
            .map_err(|o| chief_failure(&o))?;
        let mut track = ChiefTrack {
            propagator,
            ephemeris: ChiefEphemeris::new(problem.chief_dynamics),
            t_final,
            margin,
        };
        // Cover the blocks' initial-step probes.
        track.cover(0.0)?;
        Ok(track)
    }

    /// Integrates the chief until it covers `t_s` plus the step margin (or the end of the run).
    ///
    /// # Errors
    /// The chief's integration failing.
    pub fn cover(&mut self, t_s: f64) -> Result<(), PropagationError> {
        self.propagator
            .extend(
                &mut self.ephemeris,
                (t_s + self.margin).min(self.t_final),
                self.t_final,
            )
            .map_err(|o| chief_failure(&o))
    }

    /// Shows `hook` the chief steps it has not seen yet and appends the impulse times found to
    /// `times`, dropping those at or after the end of the run (a burn there would change
    /// nothing that is output).
    ///
    /// # Errors
    /// The chief's state could not be read.
    pub fn scan_impulses(
        &self,
        hook: &mut dyn ImpulseHook,
        times: &mut Vec<f64>,
    ) -> Result<(), PropagationError> {
        for (t0, t1) in self.ephemeris.steps_after(hook.scanned_s()) {
            hook.scan_chief_step(t0, t1, &self.ephemeris, times)
                .map_err(|e| Failure::of_dynamics(e, t1, Body::Chief))?;
        }
        while times.last().is_some_and(|&t| t >= self.t_final) {
            times.pop();
        }
        Ok(())
    }

    /// The chief's ephemeris.
    pub fn ephemeris(&self) -> &ChiefEphemeris {
        &self.ephemeris
    }

    /// The chief's hybrid state at `t_s` [s], integrating further if needed.
    ///
    /// # Errors
    /// The chief's integration failing, or `t_s` before what the ephemeris still holds.
    pub fn state_at(&mut self, t_s: f64) -> Result<[f64; 6], PropagationError> {
        let end = self.ephemeris.end_s();
        if end.is_nan() || end < t_s {
            self.cover(t_s)?;
        }
        self.ephemeris
            .state_at(t_s)
            .map_err(|e| Failure::of_dynamics(e, t_s, Body::Chief).into())
    }

    /// Forgets the chief before `t_s` (memory stays bounded on long runs).
    pub fn drop_before(&mut self, t_s: f64) {
        self.ephemeris.drop_before(t_s);
    }

    /// The chief integrator's work.
    pub fn stats(&self) -> crate::integrate::Stats {
        self.propagator.stats()
    }
}
