//! The chief's trajectory as a chain of dense-output segments of its own integration, so that
//! every deputy block reads the same chief at any time, and the chief is integrated once.
//!
//! Deputies are propagated relative to this chief; the chief quantities they need (frame rates,
//! their derivatives, J2 and drag terms) are recomputed from the interpolated hybrid state with
//! the chief's equations of motion ([`ChiefDynamics::frame`]); with NRLMSISE-00 the
//! atmosphere around the chief comes from a series fitted once per chief step
//! ([`DensitySeries`]).

use super::density_series::DensitySeries;
use crate::dynamics::{ChiefDynamics, ChiefFrame, DynamicsError};
use crate::integrate::solver::dense_eval_fixed;
use crate::integrate::{Integrator, IntegratorOptions, Method, Outcome, Stats, Tolerance};
use std::collections::VecDeque;

/// One accepted chief step: start, end and dense coefficients.
#[derive(Clone, Debug)]
struct Segment {
    t0: f64,
    t1: f64,
    coef: Vec<f64>,
    /// The atmosphere around the chief over the step (NRLMSISE-00 only).
    density: Option<DensitySeries>,
}

impl Segment {
    /// The chief's hybrid state at `t` [s] inside the segment.
    #[inline]
    fn state_at(&self, t: f64) -> [f64; 6] {
        dense_eval_fixed::<6>(&self.coef, (t - self.t0) / (self.t1 - self.t0))
    }

    /// The chief's frame at `t` [s] inside the segment.
    #[inline]
    fn frame_at(&self, dynamics: &ChiefDynamics, t: f64) -> Result<ChiefFrame, DynamicsError> {
        let x = self.state_at(t);
        match &self.density {
            None => dynamics.frame(&x),
            Some(series) => dynamics.frame_with_density(&x, Some(&series.at(t))),
        }
    }
}

/// The chief's dense trajectory over a sliding time range.
#[derive(Clone, Debug)]
pub struct ChiefEphemeris {
    dynamics: ChiefDynamics,
    segments: VecDeque<Segment>,
    /// Number of segments dropped from the front so far: segment `i` of `segments` has the
    /// global index `dropped + i`, which [`SegmentHint`]s hold.
    dropped: usize,
    /// Spare coefficient buffers, reused so that extending does not allocate in steady state.
    spare: Vec<Vec<f64>>,
}

/// The global index of the segment a caller used last, so that a caller moving forward in
/// time (an integrator's stages) finds its segment without a binary search. Any hint gives
/// the same segment as none.
#[derive(Clone, Debug, Default)]
pub struct SegmentHint(std::cell::Cell<usize>);

impl ChiefEphemeris {
    /// An empty ephemeris for `dynamics`.
    pub fn new(dynamics: ChiefDynamics) -> Self {
        ChiefEphemeris {
            dynamics,
            segments: VecDeque::new(),
            dropped: 0,
            spare: Vec::new(),
        }
    }

    /// The chief's equations of motion.
    pub fn dynamics(&self) -> &ChiefDynamics {
        &self.dynamics
    }

    /// Start of the covered range [s].
    pub fn start_s(&self) -> f64 {
        self.segments.front().map_or(f64::NAN, |s| s.t0)
    }

    /// End of the covered range [s].
    pub fn end_s(&self) -> f64 {
        self.segments.back().map_or(f64::NAN, |s| s.t1)
    }

    fn segment(&self, t: f64) -> Result<&Segment, DynamicsError> {
        self.segment_hinted(t, None)
    }

    /// The segment holding `t`: the last one starting at or before `t`, tried first at the
    /// hint and its neighbours, then by binary search.
    fn segment_hinted(
        &self,
        t: f64,
        hint: Option<&SegmentHint>,
    ) -> Result<&Segment, DynamicsError> {
        let n = self.segments.len();
        // True if segment i is the last one starting at or before t.
        let last_start =
            |i: usize| self.segments[i].t0 <= t && (i + 1 == n || self.segments[i + 1].t0 > t);
        let guess = hint.and_then(|h| h.0.get().checked_sub(self.dropped));
        let found = guess.and_then(|g| {
            [g, g + 1, g.wrapping_sub(1)]
                .into_iter()
                .find(|&i| i < n && last_start(i))
        });
        let p = found.unwrap_or_else(|| {
            self.segments
                .partition_point(|s| s.t0 <= t)
                .saturating_sub(1)
        });
        if let Some(h) = hint {
            h.0.set(self.dropped + p);
        }
        match self.segments.get(p) {
            Some(s) if t >= s.t0 && t <= s.t1 => Ok(s),
            _ => Err(DynamicsError::OutsideEphemeris { t_s: t }),
        }
    }

    /// [`ChiefEphemeris::frame_at`] with a hint of where the caller last was (same result).
    ///
    /// # Errors
    /// Outside the covered range, or the chief dynamics' error.
    #[inline]
    pub fn frame_at_hinted(&self, t: f64, hint: &SegmentHint) -> Result<ChiefFrame, DynamicsError> {
        self.segment_hinted(t, Some(hint))?
            .frame_at(&self.dynamics, t)
    }

    /// The chief's hybrid state at `t` [s].
    ///
    /// # Errors
    /// [`DynamicsError::OutsideEphemeris`] if `t` is not covered.
    #[inline]
    pub fn state_at(&self, t: f64) -> Result<[f64; 6], DynamicsError> {
        Ok(self.segment(t)?.state_at(t))
    }

    /// The chief's frame quantities at `t` [s].
    ///
    /// # Errors
    /// Outside the covered range, or the chief dynamics' error.
    #[inline]
    pub fn frame_at(&self, t: f64) -> Result<ChiefFrame, DynamicsError> {
        self.segment(t)?.frame_at(&self.dynamics, t)
    }

    /// The `(start, end)` times [s] of the covered steps that end after `t` [s], in order.
    pub fn steps_after(&self, t: f64) -> impl Iterator<Item = (f64, f64)> + '_ {
        let first = self.segments.partition_point(|s| s.t1 <= t);
        self.segments.range(first..).map(|s| (s.t0, s.t1))
    }

    /// Drops segments that end before `t` [s].
    pub fn drop_before(&mut self, t: f64) {
        while self.segments.len() > 1 && self.segments[0].t1 < t {
            if let Some(s) = self.segments.pop_front() {
                self.spare.push(s.coef);
                self.dropped += 1;
            }
        }
    }

    /// Appends the chief's step from `t0` to `t1` with dense coefficients `coef`.
    ///
    /// # Errors
    /// With NRLMSISE-00, the chief below the model inside the step.
    fn push(&mut self, t0: f64, t1: f64, coef: &[f64]) -> Result<(), DynamicsError> {
        let mut buf = self.spare.pop().unwrap_or_default();
        buf.clear();
        buf.extend_from_slice(coef);
        let mut segment = Segment {
            t0,
            t1,
            coef: buf,
            density: None,
        };
        segment.density = DensitySeries::fit(&self.dynamics, t0, t1, |t| segment.state_at(t))?;
        self.segments.push_back(segment);
        Ok(())
    }

    /// Removes every segment (e.g. before restarting the chief after an event).
    pub fn clear(&mut self) {
        while let Some(s) = self.segments.pop_front() {
            self.spare.push(s.coef);
            self.dropped += 1;
        }
    }
}

/// The chief's integrator, feeding an ephemeris.
pub struct ChiefPropagator {
    integrator: Integrator<ChiefDynamics>,
}

impl ChiefPropagator {
    /// A chief integrator with error scales chosen for the hybrid elements: the error of
    /// `r`, `v_x`, `h` is measured against `tol` times their initial magnitudes and that of the
    /// angles against `tol` rad, with no relative part, so that the growing argument of latitude
    /// does not loosen the control (docs/MODELS.md, "Step-size control").
    ///
    /// # Errors
    /// An invalid option.
    pub fn new(
        dynamics: ChiefDynamics,
        method: Method,
        tol: f64,
        x0: &[f64; 6],
        fixed_step_s: f64,
        h_max_s: f64,
    ) -> Result<Self, crate::integrate::OptionsError> {
        let v0 = x0[2] / x0[0];
        let scale = [x0[0], v0, x0[2], 1.0, 1.0, 1.0];
        let mut opts = IntegratorOptions::new(method, 0.0, 0.0);
        opts.rtol = Tolerance::PerComponent(vec![0.0; 6]);
        opts.atol = Tolerance::PerComponent(scale.iter().map(|s| tol * s).collect());
        opts.h_max_s = h_max_s;
        if method == Method::Rk4 {
            opts.h_init_s = fixed_step_s;
        }
        Ok(ChiefPropagator {
            integrator: Integrator::new(dynamics, method, opts)?,
        })
    }

    /// Starts the chief at `t0` with hybrid state `x0`, and seeds `eph` with it.
    ///
    /// # Errors
    /// The chief dynamics failing at the initial state.
    pub fn start(&mut self, t0: f64, x0: &[f64; 6]) -> Result<(), Outcome<DynamicsError>> {
        self.integrator.reset(t0, x0)
    }

    /// Current time of the chief integrator [s].
    pub fn t(&self) -> f64 {
        self.integrator.t()
    }

    /// Work counters.
    pub fn stats(&self) -> Stats {
        self.integrator.stats()
    }

    /// Steps the chief until `eph` covers `t_until` (or `t_stop` is reached exactly, whichever
    /// is first), appending each step's dense segment.
    ///
    /// # Errors
    /// The integrator's failure outcome.
    pub fn extend(
        &mut self,
        eph: &mut ChiefEphemeris,
        t_until: f64,
        t_stop: f64,
    ) -> Result<(), Outcome<DynamicsError>> {
        while self.integrator.t() < t_until.min(t_stop) {
            self.integrator.step(t_stop)?;
            let (t0, t1, coef) = self.integrator.dense_coefficients()?;
            eph.push(t0, t1, coef)
                .map_err(|error| Outcome::SystemError { t_s: t0, error })?;
        }
        Ok(())
    }

    /// The underlying integrator.
    pub fn integrator(&self) -> &Integrator<ChiefDynamics> {
        &self.integrator
    }
}

impl std::fmt::Debug for ChiefPropagator {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ChiefPropagator")
            .field("t", &self.integrator.t())
            .finish()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::{Gravity, GravityField};

    /// A hinted lookup gives the unhinted frame bit for bit, for times that move forward, back
    /// and jump (an integrator's stages and rejected steps), at segment boundaries, after
    /// segments are dropped, and outside the covered range.
    #[test]
    fn hinted_lookup_matches_the_binary_search() {
        let field = GravityField::earth(Gravity::J2);
        let dynamics = ChiefDynamics { field, drag: None };
        let x0 = [6.878e6, 0.0, 5.2e10, 0.0, 0.785, 0.785];
        let mut prop = ChiefPropagator::new(dynamics, Method::Dop853, 1e-12, &x0, 0.0, 1e3)
            .expect("valid options");
        prop.start(0.0, &x0).unwrap();
        let mut eph = ChiefEphemeris::new(dynamics);
        prop.extend(&mut eph, 20_000.0, 20_000.0).unwrap();
        let edges: Vec<f64> = eph.segments.iter().map(|s| s.t0).collect();
        let hint = SegmentHint::default();
        let mut times: Vec<f64> = (0..400).map(|k| 50.0 * f64::from(k)).collect();
        times.extend([7_000.0, 300.0, 19_999.0, 5.0, -1.0, 25_000.0]);
        times.extend(edges.iter().copied());
        for (k, &t) in times.iter().enumerate() {
            if k == 300 {
                eph.drop_before(6_000.0);
            }
            let plain = eph.frame_at(t).map(|f| f.x);
            let hinted = eph.frame_at_hinted(t, &hint).map(|f| f.x);
            match (plain, hinted) {
                (Ok(a), Ok(b)) => assert_eq!(a, b, "t = {t}"),
                (Err(_), Err(_)) => {}
                (a, b) => panic!("t = {t}: {a:?} vs {b:?}"),
            }
        }
    }
}
