//! Impulsive velocity changes applied by the propagator: the hook through which the
//! multi-burn guidance (`crate::guidance::schedule`) tells the propagator when to stop and
//! what velocity to give each deputy, and the record of each burn. The propagator knows no
//! guidance law.

use super::ephemeris::ChiefEphemeris;
use super::failure::FailureKind;
use crate::dynamics::{ChiefFrame, DynamicsError};

/// One impulsive burn of one deputy.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Burn {
    /// Time of the burn [s].
    pub t_s: f64,
    /// The deputy.
    pub deputy: usize,
    /// The chief's argument of latitude at the burn, in [0, 2 pi) [rad].
    pub chief_theta_rad: f64,
    /// The change of its LVLH velocity [m/s].
    pub delta_v_m_s: [f64; 3],
}

/// When the deputies' velocities jump, and to what.
///
/// The propagator integrates the chief ahead of the deputies and shows the hook every chief
/// step in order ([`ImpulseHook::scan_chief_step`]), so the hook places its impulses on the
/// chief's own trajectory; every deputy block then stops exactly at each impulse time and asks
/// for each deputy's new velocity ([`ImpulseHook::velocity_after`]).
pub trait ImpulseHook: Send + Sync {
    /// Appends to `out`, in increasing order, the impulse times within the chief step
    /// `[t0_s, t1_s]` (steps come in order; `chief` covers the step).
    ///
    /// # Errors
    /// The chief's state could not be read.
    fn scan_chief_step(
        &mut self,
        t0_s: f64,
        t1_s: f64,
        chief: &ChiefEphemeris,
        out: &mut Vec<f64>,
    ) -> Result<(), DynamicsError>;

    /// The time up to which the chief has been scanned [s].
    fn scanned_s(&self) -> f64;

    /// The LVLH velocity [m/s] of deputy `deputy` right after the impulse at `t_s`, at LVLH
    /// state `state` [m, m/s] before it, the chief being in frame state `chief`.
    ///
    /// # Errors
    /// The failure to report (e.g. [`FailureKind::NoFiniteBurn`]).
    fn velocity_after(
        &self,
        t_s: f64,
        chief: &ChiefFrame,
        deputy: usize,
        state: &[f64; 6],
    ) -> Result<[f64; 3], FailureKind>;
}
