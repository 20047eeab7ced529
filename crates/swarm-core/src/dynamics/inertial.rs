//! The inertial truth model: spacecraft propagated in ECI under two-body gravity, J2 and drag in
//! an atmosphere co-rotating with the Earth (`V_a = V - w_e x R`). All bodies share one state
//! vector `[r, v]` per body, so one step sequence serves them all and the truncation errors of
//! chief and deputies are correlated when they are differenced.

use super::drag::Drag;
use super::gravity::GravityField;
use super::DynamicsError;
use crate::integrate::OdeSystem;
pub use swarm_model::dynamics::inertial::{acceleration_eci, energy_eci};

/// Several spacecraft in ECI, each with its own optional drag.
#[derive(Clone, Debug, PartialEq)]
pub struct InertialBodies {
    /// Gravity field.
    pub field: GravityField,
    /// Drag per body (`None`: no drag on that body). Its length is the number of bodies.
    pub drag: Vec<Option<Drag>>,
}

impl InertialBodies {
    /// The ECI acceleration [m/s^2] of a body at position `r` [m] and velocity `v` [m/s],
    /// `t_s` after the epoch ([`swarm_model::dynamics::inertial::acceleration_eci`]).
    ///
    /// # Errors
    /// [`DynamicsError::BelowSurface`] with drag below the surface.
    #[inline]
    pub fn acceleration(
        &self,
        t_s: f64,
        r: &[f64; 3],
        v: &[f64; 3],
        drag: Option<&Drag>,
    ) -> Result<[f64; 3], DynamicsError> {
        acceleration_eci(&self.field, t_s, r, v, drag)
    }

    /// Specific energy `v^2/2 + U` of a body at ECI state `s` [m^2/s^2], conserved without drag.
    pub fn energy(&self, s: &[f64; 6]) -> f64 {
        energy_eci(&self.field, s)
    }
}

impl OdeSystem for InertialBodies {
    type Error = DynamicsError;

    fn dim(&self) -> usize {
        6 * self.drag.len()
    }

    fn rhs(&self, t: f64, y: &[f64], dydt: &mut [f64]) -> Result<(), DynamicsError> {
        for ((s, d), drag) in y
            .as_chunks::<6>()
            .0
            .iter()
            .zip(dydt.chunks_exact_mut(6))
            .zip(&self.drag)
        {
            let a =
                self.acceleration(t, &[s[0], s[1], s[2]], &[s[3], s[4], s[5]], drag.as_ref())?;
            d[..3].copy_from_slice(&s[3..]);
            d[3..].copy_from_slice(&a);
        }
        Ok(())
    }
}
