//! Equations of motion: the models of `swarm-model` ([`swarm_model::dynamics`], re-exported
//! here under their old paths) as [`crate::integrate::OdeSystem`]s, and the many-body inertial
//! truth model:
//! - [`chief`]: the chief in hybrid elements with J2 and drag (Morgan et al. App. A);
//! - [`relative`]: nonlinear relative motion of deputies (Keplerian, J2, J2 + drag; App. B);
//! - [`hcw`]: the HCW equations and their closed form (Eq. 4);
//! - [`inertial`]: the ECI truth model (two-body + J2 + rotating-atmosphere drag);
//! - [`gravity`], [`drag`]: the force models they share;
//! - [`model`]: the models a scenario chooses between.

pub mod inertial;
pub mod model;

pub use inertial::InertialBodies;
pub use model::Model;
pub use swarm_model::dynamics::{
    chief, drag, gravity, hcw, hcw_closed_form, relative, ChiefDynamics, ChiefFrame, Drag,
    DragProperties, DragVelocity, DynamicsError, Gravity, GravityField, Hcw, LocalDensity,
    RelativeDrag, RelativeModel,
};

use crate::integrate::OdeSystem;
use core::convert::Infallible;

impl OdeSystem for ChiefDynamics {
    type Error = DynamicsError;

    fn dim(&self) -> usize {
        6
    }

    #[inline]
    fn rhs(&self, t: f64, y: &[f64], dydt: &mut [f64]) -> Result<(), DynamicsError> {
        let x: &[f64; 6] = y.try_into().map_err(|_| DynamicsError::Dimension)?;
        dydt.copy_from_slice(&self.derivative_at(t, x)?);
        Ok(())
    }
}

impl OdeSystem for Hcw {
    type Error = Infallible;

    fn dim(&self) -> usize {
        6 * self.n_deputies
    }

    fn rhs(&self, _t: f64, y: &[f64], dydt: &mut [f64]) -> Result<(), Infallible> {
        for (s, d) in y.as_chunks::<6>().0.iter().zip(dydt.chunks_exact_mut(6)) {
            let a = self.acceleration(s);
            d[..3].copy_from_slice(&s[3..]);
            d[3..].copy_from_slice(&a);
        }
        Ok(())
    }
}

/// The first six values of `s` as an array (a state `[x, y, z, x', y', z']`); `s` holds at least
/// six by construction at every call site (chunks of six, or a state vector's leading part).
#[inline(always)]
pub(crate) fn array6(s: &[f64]) -> [f64; 6] {
    std::array::from_fn(|k| s[k])
}
