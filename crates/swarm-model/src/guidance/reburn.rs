//! Multi-burn guidance (Morgan et al., Section V.B) as pure steps: a guidance law re-applied
//! where the chief crosses scheduled arguments of latitude (the paper: Eq. 41 once per orbit at
//! theta = k pi, where the cross-track velocity, and so the propellant, is smallest).
//!
//! - [`CrossingTarget`]: the next crossing of one scheduled argument of latitude, and which
//!   crossings burn (every m-th). The engine (`swarm-core`'s `BurnClock`) locates these
//!   crossings on its chief ephemeris; an on-board loop locates them on its own propagation.
//! - [`ReburnSchedule`]: a fixed-capacity set of targets, stepped with the chief's argument of
//!   latitude: "is a burn due between the last state and this one?".
//! - [`BurnLaw`]: a law with its options and gravity field, and the burn it gives a deputy.
//!
//! Nothing here allocates or panics; a schedule holds at most `N` arguments of latitude.

use super::laws::{burn_velocity, DeltaV, GuidanceOptions};
use super::GuidanceLaw;
use crate::dynamics::{ChiefFrame, GravityField};
use crate::math;
use core::f64::consts::{PI, TAU};
use core::fmt;

/// The next crossing of one scheduled argument of latitude by the chief.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CrossingTarget {
    /// Unwrapped argument of latitude of the next crossing [rad].
    pub next_rad: f64,
    /// Crossings of this target so far.
    pub count: u64,
}

impl CrossingTarget {
    /// The first crossing of `theta_rad` (in [0, 2 pi)) strictly after the unwrapped argument
    /// of latitude `theta0_rad` (finite): a crossing at the start itself is not a re-burn, the
    /// initial burn happens there.
    pub fn first_after(theta_rad: f64, theta0_rad: f64) -> Self {
        let mut next = theta_rad + TAU * math::floor((theta0_rad - theta_rad) / TAU);
        // At most two passes for finite inputs; the bound also ends the loop for others.
        for _ in 0..4 {
            if next > theta0_rad {
                break;
            }
            next += TAU;
        }
        CrossingTarget {
            next_rad: next,
            count: 0,
        }
    }

    /// Records the crossing of [`CrossingTarget::next_rad`] and moves on to the next orbit's;
    /// true if this crossing is a burn (every `every`-th crossing, `every >= 1`).
    pub fn pass(&mut self, every: u64) -> bool {
        self.count += 1;
        self.next_rad += TAU;
        self.count.is_multiple_of(every)
    }
}

/// The unwrapped argument of latitude [rad] that continues `previous_rad` (unwrapped) to the
/// angle `theta_rad` (any branch, e.g. in [0, 2 pi) from [`crate::frames::eci_to_hybrid`]),
/// assuming the chief moved by less than half a turn in between.
pub fn unwrap_angle(previous_rad: f64, theta_rad: f64) -> f64 {
    let mut step = math::rem_euclid(theta_rad - previous_rad, TAU);
    if step > PI {
        step -= TAU;
    }
    previous_rad + step
}

/// A schedule that cannot be built.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ScheduleError {
    /// No argument of latitude, or more than the schedule's capacity.
    Count {
        /// Arguments of latitude given.
        given: usize,
        /// The capacity.
        max: usize,
    },
    /// An argument of latitude outside [0, 2 pi) or not finite.
    Theta {
        /// Its index.
        index: usize,
    },
    /// `every` is 0.
    Every,
    /// The initial argument of latitude is not finite.
    Start,
}

impl fmt::Display for ScheduleError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ScheduleError::Count { given, max } => {
                write!(f, "{given} arguments of latitude (allowed: 1 to {max})")
            }
            ScheduleError::Theta { index } => {
                write!(f, "theta[{index}] is not in [0, 2 pi)")
            }
            ScheduleError::Every => f.write_str("every must be >= 1"),
            ScheduleError::Start => f.write_str("the initial argument of latitude is not finite"),
        }
    }
}

impl core::error::Error for ScheduleError {}

/// One crossing found by [`ReburnSchedule::next_crossing`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Crossing {
    /// Which target (index into the schedule's arguments of latitude).
    pub target: usize,
    /// The unwrapped argument of latitude crossed [rad].
    pub theta_rad: f64,
}

/// Re-burns at the chief's crossings of up to `N` arguments of latitude, on every `every`-th
/// crossing of each: the decision of an on-board loop, without allocation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReburnSchedule<const N: usize> {
    targets: [CrossingTarget; N],
    len: usize,
    every: u64,
}

impl<const N: usize> ReburnSchedule<N> {
    /// A schedule burning where the chief's argument of latitude crosses each of `theta_rad`
    /// (each in [0, 2 pi)), on every `every`-th crossing, for a chief starting at the unwrapped
    /// argument of latitude `theta0_rad`.
    ///
    /// # Errors
    /// No or more than `N` arguments of latitude, one out of range, `every = 0`, or a
    /// non-finite `theta0_rad`.
    pub fn new(theta_rad: &[f64], every: u32, theta0_rad: f64) -> Result<Self, ScheduleError> {
        if theta_rad.is_empty() || theta_rad.len() > N {
            return Err(ScheduleError::Count {
                given: theta_rad.len(),
                max: N,
            });
        }
        if every == 0 {
            return Err(ScheduleError::Every);
        }
        if !theta0_rad.is_finite() {
            return Err(ScheduleError::Start);
        }
        let mut targets = [CrossingTarget {
            next_rad: f64::INFINITY,
            count: 0,
        }; N];
        for (index, (slot, &th)) in targets.iter_mut().zip(theta_rad).enumerate() {
            if !(0.0..TAU).contains(&th) {
                return Err(ScheduleError::Theta { index });
            }
            *slot = CrossingTarget::first_after(th, theta0_rad);
        }
        Ok(ReburnSchedule {
            targets,
            len: theta_rad.len(),
            every: u64::from(every),
        })
    }

    /// A schedule resumed from its targets (as [`ReburnSchedule::targets`] gave them), e.g.
    /// kept by a caller across calls in its own storage.
    ///
    /// # Errors
    /// No or more than `N` targets, a target whose next crossing is NaN, or `every = 0`.
    pub fn from_targets(targets: &[CrossingTarget], every: u32) -> Result<Self, ScheduleError> {
        if targets.is_empty() || targets.len() > N {
            return Err(ScheduleError::Count {
                given: targets.len(),
                max: N,
            });
        }
        if every == 0 {
            return Err(ScheduleError::Every);
        }
        let mut all = [CrossingTarget {
            next_rad: f64::INFINITY,
            count: 0,
        }; N];
        for (index, (slot, t)) in all.iter_mut().zip(targets).enumerate() {
            if t.next_rad.is_nan() {
                return Err(ScheduleError::Theta { index });
            }
            *slot = *t;
        }
        Ok(ReburnSchedule {
            targets: all,
            len: targets.len(),
            every: u64::from(every),
        })
    }

    /// The targets, one per scheduled argument of latitude.
    pub fn targets(&self) -> &[CrossingTarget] {
        self.targets.get(..self.len).unwrap_or(&[])
    }

    /// The earliest pending crossing at or before the unwrapped argument of latitude
    /// `theta_rad`: the chief crossed it since the last crossing passed, so a loop stepping
    /// from `theta_prev` to `theta_rad` crossed it within that step.
    pub fn next_crossing(&self, theta_rad: f64) -> Option<Crossing> {
        self.targets()
            .iter()
            .enumerate()
            .filter(|(_, t)| t.next_rad <= theta_rad)
            .min_by(|a, b| a.1.next_rad.total_cmp(&b.1.next_rad))
            .map(|(target, t)| Crossing {
                target,
                theta_rad: t.next_rad,
            })
    }

    /// Records `crossing` as passed; true if it is a burn (every `every`-th crossing of its
    /// argument of latitude).
    pub fn pass(&mut self, crossing: &Crossing) -> bool {
        let every = self.every;
        match self.targets.get_mut(crossing.target) {
            Some(t) if crossing.target < self.len => t.pass(every),
            _ => false,
        }
    }
}

/// A guidance law with its options and the model's gravity field: what one burn applies.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BurnLaw {
    /// The law.
    pub law: GuidanceLaw,
    /// Its options.
    pub options: GuidanceOptions,
    /// The gravity field the law uses (the model's).
    pub field: GravityField,
}

/// The outcome of one burn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BurnOutcome {
    /// The deputy's LVLH velocity right after the burn [m/s].
    pub velocity_m_s: [f64; 3],
    /// The burn.
    pub delta_v: DeltaV,
}

/// A law that gives no finite burn for a deputy (an energy law with no real matching speed, or
/// `tan(theta)` diverging at theta = +-90 deg for Eqs. 22, 34 and 41).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NoFiniteBurn {
    /// The law.
    pub law: GuidanceLaw,
    /// The deputy's position [m].
    pub position_m: [f64; 3],
}

impl fmt::Display for NoFiniteBurn {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} gives no finite burn at position {:?} m",
            self.law, self.position_m
        )
    }
}

impl core::error::Error for NoFiniteBurn {}

impl BurnLaw {
    /// The burn of this law for a deputy at LVLH state `deputy` `[x, y, z, x', y', z']`
    /// [m, m/s], the chief being in frame state `chief` (Eqs. 5-41; [`burn_velocity`]).
    ///
    /// # Errors
    /// [`NoFiniteBurn`] when the law has no finite solution there.
    pub fn burn(&self, chief: &ChiefFrame, deputy: &[f64; 6]) -> Result<BurnOutcome, NoFiniteBurn> {
        let p = [deputy[0], deputy[1], deputy[2]];
        let before = [deputy[3], deputy[4], deputy[5]];
        match burn_velocity(self.law, &self.field, chief, &p, &before, &self.options) {
            Some(v) => Ok(BurnOutcome {
                velocity_m_s: v,
                delta_v: DeltaV::between(&before, &v),
            }),
            None => Err(NoFiniteBurn {
                law: self.law,
                position_m: p,
            }),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn first_crossing_is_strictly_after_the_start() {
        let t = CrossingTarget::first_after(0.0, 0.0);
        assert_eq!(t.next_rad, TAU);
        let t = CrossingTarget::first_after(PI, 0.25 * PI + 10.0 * TAU);
        assert!((t.next_rad - (PI + 10.0 * TAU)).abs() < 1e-12);
        // A non-finite start ends too.
        let _ = CrossingTarget::first_after(0.0, f64::INFINITY);
    }

    #[test]
    fn schedule_steps_every_second_crossing() {
        let mut s = ReburnSchedule::<4>::new(&[0.0, PI], 2, 0.25 * PI).unwrap();
        let mut burns = 0;
        let mut crossed = 0;
        // Step the argument of latitude through three orbits in 0.1 rad steps.
        let mut theta = 0.25 * PI;
        while theta < 0.25 * PI + 3.0 * TAU {
            theta += 0.1;
            while let Some(c) = s.next_crossing(theta) {
                crossed += 1;
                if s.pass(&c) {
                    burns += 1;
                }
            }
        }
        assert_eq!(crossed, 6);
        assert_eq!(burns, 2);
        assert_eq!(s.targets()[0].count, 3);
    }

    #[test]
    fn schedule_errors() {
        assert_eq!(
            ReburnSchedule::<2>::new(&[0.0, 1.0, 2.0], 1, 0.0),
            Err(ScheduleError::Count { given: 3, max: 2 })
        );
        assert_eq!(
            ReburnSchedule::<2>::new(&[7.0], 1, 0.0),
            Err(ScheduleError::Theta { index: 0 })
        );
        assert_eq!(
            ReburnSchedule::<2>::new(&[0.0], 0, 0.0),
            Err(ScheduleError::Every)
        );
        assert_eq!(
            ReburnSchedule::<2>::new(&[0.0], 1, f64::NAN),
            Err(ScheduleError::Start)
        );
    }

    #[test]
    fn unwrapping_follows_the_chief() {
        let mut u = 6.0;
        for wrapped in [6.2, 0.1, 0.3, 3.0, 6.0, 0.05] {
            u = unwrap_angle(u, wrapped);
            assert!((math::rem_euclid(u, TAU) - wrapped).abs() < 1e-12);
        }
        assert!((u - (2.0 * TAU + 0.05)).abs() < 1e-12);
    }
}
