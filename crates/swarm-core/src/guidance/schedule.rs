//! Multi-burn guidance (Morgan et al., Section V.B): a guidance law re-applied at scheduled
//! times after the initial burn, and the schedule's burn times located on the chief's
//! trajectory.
//!
//! The paper re-applies Eq. 41 once per orbit where the chief crosses the equator
//! (`theta = k pi`), because the cross-track velocity, and so the propellant, is smallest there.
//! A schedule is either a set of arguments of latitude (every crossing, or every m-th) or a
//! fixed interval of time.

use super::{GuidanceLaw, GuidanceOptions};
use crate::dynamics::{ChiefFrame, DynamicsError, GravityField};
use crate::integrate::brent_root;
use crate::propagation::{ChiefEphemeris, FailureKind, ImpulseHook};
use swarm_model::guidance::reburn::{BurnLaw, CrossingTarget};

pub use crate::propagation::Burn;

/// Half-width of the bracket that locates a crossing of the chief's argument of latitude [s].
/// The chief's theta' is about 1.1e-3 rad/s in LEO, so the burn lands within 1e-10 rad of the
/// scheduled argument of latitude; the time itself is resolved down to the double-precision
/// spacing of t (6e-10 s at 500 orbits).
pub const BURN_TIME_TOL_S: f64 = 1e-7;

/// When re-burns happen.
#[derive(Clone, Debug, PartialEq)]
pub enum BurnSchedule {
    /// At the chief's crossings of the arguments of latitude `theta_rad` (each in [0, 2 pi)),
    /// burning on every `every`-th crossing of each (`every = 1`: every orbit).
    ArgumentOfLatitude {
        /// Arguments of latitude [rad], sorted, in [0, 2 pi).
        theta_rad: Vec<f64>,
        /// Burn on every m-th crossing (>= 1).
        every: u32,
    },
    /// Every `interval_s` after t = 0.
    Interval {
        /// The interval [s] (> 0).
        interval_s: f64,
    },
}

/// A multi-burn plan: the law re-applied at the burns of `schedule`.
#[derive(Clone, Debug, PartialEq)]
pub struct ManeuverPlan {
    /// The law of the re-burns.
    pub law: GuidanceLaw,
    /// Its options.
    pub options: GuidanceOptions,
    /// The gravity field the law uses (the model's).
    pub field: GravityField,
    /// When the burns happen.
    pub schedule: BurnSchedule,
}

impl ManeuverPlan {
    /// The law the re-burns apply, with its options and field.
    pub fn burn_law(&self) -> BurnLaw {
        BurnLaw {
            law: self.law,
            options: self.options,
            field: self.field,
        }
    }
}

/// Finds a schedule's burn times on the chief's trajectory as it is integrated, one chief step
/// at a time ([`BurnClock::scan_step`]), in increasing order.
#[derive(Clone, Debug)]
pub struct BurnClock {
    schedule: BurnSchedule,
    targets: Vec<CrossingTarget>,
    /// The chief has been examined up to this time [s].
    scanned_s: f64,
    /// Interval schedule: index of the next burn.
    next_interval: u64,
}

impl BurnClock {
    /// A clock for `schedule`, for a chief starting at t = 0 with argument of latitude
    /// `theta0_rad` (unwrapped, as in the hybrid state). A crossing at t = 0 itself is not a
    /// re-burn: the initial burn happens there.
    pub fn new(schedule: &BurnSchedule, theta0_rad: f64) -> Self {
        let targets = match schedule {
            BurnSchedule::ArgumentOfLatitude { theta_rad, .. } => theta_rad
                .iter()
                .map(|&th| CrossingTarget::first_after(th, theta0_rad))
                .collect(),
            BurnSchedule::Interval { .. } => Vec::new(),
        };
        BurnClock {
            schedule: schedule.clone(),
            targets,
            scanned_s: 0.0,
            next_interval: 1,
        }
    }

    /// The chief has been examined up to this time [s].
    pub fn scanned_s(&self) -> f64 {
        self.scanned_s
    }

    /// Examines one step `[t0_s, t1_s]` of the chief's integration (steps are passed in order;
    /// those ending before [`BurnClock::scanned_s`] are skipped) and appends the burn times found
    /// in it to `out`. `theta_at(t)` is the chief's unwrapped argument of latitude on the step's
    /// dense output; it must increase with time (true of any chief whose orbit is not
    /// retrograde in theta). A crossing is located by Brent's method inside the step that
    /// contains it, so the burn times depend on the chief's steps only, not on how the run is
    /// cut into windows.
    ///
    /// # Errors
    /// The error of `theta_at`.
    pub fn scan_step<E>(
        &mut self,
        t0_s: f64,
        t1_s: f64,
        mut theta_at: impl FnMut(f64) -> Result<f64, E>,
        out: &mut Vec<f64>,
    ) -> Result<(), E> {
        if t1_s <= self.scanned_s {
            return Ok(());
        }
        match &self.schedule {
            BurnSchedule::Interval { interval_s } => loop {
                let t = self.next_interval as f64 * interval_s;
                if t > t1_s {
                    break;
                }
                out.push(t);
                self.next_interval += 1;
            },
            BurnSchedule::ArgumentOfLatitude { every, .. } => {
                let every = u64::from(*every);
                let (a, b) = (t0_s, t1_s);
                let theta_a = theta_at(a)?;
                let theta_b = theta_at(b)?;
                // The earliest pending target, while the step reaches it.
                while let Some((k, target)) = self
                    .targets
                    .iter()
                    .enumerate()
                    .map(|(k, t)| (k, t.next_rad))
                    .min_by(|x, y| x.1.total_cmp(&y.1))
                    .filter(|&(_, target)| target <= theta_b)
                {
                    let mut failure = None;
                    let t = brent_root(
                        |t| match theta_at(t) {
                            Ok(th) => th - target,
                            Err(e) => {
                                failure.get_or_insert(e);
                                0.0
                            }
                        },
                        a,
                        b,
                        theta_a - target,
                        theta_b - target,
                        BURN_TIME_TOL_S,
                    );
                    if let Some(e) = failure {
                        return Err(e);
                    }
                    if self.targets[k].pass(every) {
                        out.push(t);
                    }
                }
            }
        }
        self.scanned_s = t1_s;
        Ok(())
    }
}

/// The re-burns of a [`ManeuverPlan`] as the propagator's [`ImpulseHook`]: the plan's schedule
/// located on the chief's trajectory by a [`BurnClock`], and its law applied at each burn.
#[derive(Clone, Debug)]
pub struct Reburns {
    law: BurnLaw,
    clock: BurnClock,
}

impl Reburns {
    /// The re-burns of `plan` for a chief starting at the unwrapped argument of latitude
    /// `theta0_rad`.
    pub fn new(plan: &ManeuverPlan, theta0_rad: f64) -> Self {
        Reburns {
            law: plan.burn_law(),
            clock: BurnClock::new(&plan.schedule, theta0_rad),
        }
    }
}

impl ImpulseHook for Reburns {
    fn scan_chief_step(
        &mut self,
        t0_s: f64,
        t1_s: f64,
        chief: &ChiefEphemeris,
        out: &mut Vec<f64>,
    ) -> Result<(), DynamicsError> {
        self.clock
            .scan_step(t0_s, t1_s, |t| chief.state_at(t).map(|x| x[5]), out)
    }

    fn scanned_s(&self) -> f64 {
        self.clock.scanned_s()
    }

    fn velocity_after(
        &self,
        _t_s: f64,
        chief: &ChiefFrame,
        _deputy: usize,
        state: &[f64; 6],
    ) -> Result<[f64; 3], FailureKind> {
        self.law
            .burn(chief, state)
            .map(|b| b.velocity_m_s)
            .map_err(|e| FailureKind::NoFiniteBurn {
                law: e.law.name(),
                position_m: e.position_m,
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::TAU;

    /// theta(t) = theta0 + w t: crossings at (k pi - theta0) / w.
    #[test]
    fn equator_crossings_of_a_uniform_chief() {
        let w = 1.1e-3;
        let theta0 = 45f64.to_radians();
        let s = BurnSchedule::ArgumentOfLatitude {
            theta_rad: vec![0.0, std::f64::consts::PI],
            every: 1,
        };
        let mut clock = BurnClock::new(&s, theta0);
        let mut out = Vec::new();
        let f = |t: f64| Ok::<f64, ()>(theta0 + w * t);
        // Uneven steps.
        let mut t0 = 0.0;
        for t1 in [100.0, 3000.0, 3001.0, 12000.0, 20000.0] {
            clock.scan_step(t0, t1, f, &mut out).unwrap();
            t0 = t1;
        }
        let period = TAU / w;
        let expect: Vec<f64> = (1..)
            .map(|k| (k as f64 * std::f64::consts::PI - theta0) / w)
            .take_while(|t| *t <= 20000.0)
            .collect();
        assert_eq!(out.len(), expect.len());
        for (a, b) in out.iter().zip(&expect) {
            assert!((a - b).abs() < 2.0 * BURN_TIME_TOL_S, "{a} {b}");
        }
        assert!(out[1] - out[0] - period / 2.0 < 1e-6);
    }

    #[test]
    fn every_second_crossing_and_no_reburn_at_t0() {
        let w = 1e-3;
        // The chief starts on the equator: its crossing at t = 0 is the initial burn's.
        let s = BurnSchedule::ArgumentOfLatitude {
            theta_rad: vec![0.0],
            every: 2,
        };
        let mut clock = BurnClock::new(&s, 0.0);
        let mut out = Vec::new();
        clock
            .scan_step(0.0, 5.5 * TAU / w, |t| Ok::<f64, ()>(w * t), &mut out)
            .unwrap();
        let expect = [2.0, 4.0].map(|k| k * TAU / w);
        assert_eq!(out.len(), 2);
        for (a, b) in out.iter().zip(&expect) {
            assert!((a - b).abs() < 1e-6, "{a} {b}");
        }
    }

    #[test]
    fn interval_schedule() {
        let s = BurnSchedule::Interval { interval_s: 10.0 };
        let mut clock = BurnClock::new(&s, 0.0);
        let mut out = Vec::new();
        clock
            .scan_step(0.0, 25.0, |_| Ok::<f64, ()>(0.0), &mut out)
            .unwrap();
        clock
            .scan_step(25.0, 40.0, |_| Ok::<f64, ()>(0.0), &mut out)
            .unwrap();
        assert_eq!(out, vec![10.0, 20.0, 30.0, 40.0]);
    }
}
