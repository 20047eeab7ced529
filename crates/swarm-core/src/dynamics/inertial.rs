//! The inertial truth model: spacecraft propagated in ECI under two-body gravity, J2 and drag in
//! an atmosphere co-rotating with the Earth (`V_a = V - w_e x R`). All bodies share one state
//! vector `[r, v]` per body, so one step sequence serves them all and the truncation errors of
//! chief and deputies are correlated when they are differenced.

use super::drag::Drag;
use super::gravity::GravityField;
use super::DynamicsError;
use crate::constants::{OMEGA_EARTH_RAD_S, R_EARTH_M};
use crate::integrate::OdeSystem;

/// Several spacecraft in ECI, each with its own optional drag.
#[derive(Clone, Debug, PartialEq)]
pub struct InertialBodies {
    /// Gravity field.
    pub field: GravityField,
    /// Drag per body (`None`: no drag on that body). Its length is the number of bodies.
    pub drag: Vec<Option<Drag>>,
}

impl InertialBodies {
    /// The ECI acceleration [m/s^2] of a body at position `r` [m] and velocity `v` [m/s].
    ///
    /// # Errors
    /// [`DynamicsError::BelowSurface`] with drag below the surface.
    #[inline]
    pub fn acceleration(
        &self,
        r: &[f64],
        v: &[f64],
        drag: Option<&Drag>,
    ) -> Result<[f64; 3], DynamicsError> {
        let rn = (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]).sqrt();
        let (eta2, zeta) = self.field.eta2_zeta(rn, r[2]);
        let mut a = [-eta2 * r[0], -eta2 * r[1], -eta2 * r[2] - zeta];
        if let Some(d) = drag {
            let alt = rn - R_EARTH_M;
            if alt < 0.0 {
                return Err(DynamicsError::BelowSurface { altitude_m: alt });
            }
            let (rho, _) = d.atmosphere.density(alt);
            let va = [
                v[0] + OMEGA_EARTH_RAD_S * r[1],
                v[1] - OMEGA_EARTH_RAD_S * r[0],
                v[2],
            ];
            let van = (va[0] * va[0] + va[1] * va[1] + va[2] * va[2]).sqrt();
            let c = d.half_cd_a_over_m_m2_kg * rho * van;
            for k in 0..3 {
                a[k] -= c * va[k];
            }
        }
        Ok(a)
    }

    /// Specific energy `v^2/2 + U` of a body [m^2/s^2], conserved without drag.
    pub fn energy(&self, s: &[f64]) -> f64 {
        let rn = (s[0] * s[0] + s[1] * s[1] + s[2] * s[2]).sqrt();
        0.5 * (s[3] * s[3] + s[4] * s[4] + s[5] * s[5]) + self.field.potential(rn, s[2])
    }
}

impl OdeSystem for InertialBodies {
    type Error = DynamicsError;

    fn dim(&self) -> usize {
        6 * self.drag.len()
    }

    fn rhs(&self, _t: f64, y: &[f64], dydt: &mut [f64]) -> Result<(), DynamicsError> {
        for ((s, d), drag) in y
            .chunks_exact(6)
            .zip(dydt.chunks_exact_mut(6))
            .zip(&self.drag)
        {
            let a = self.acceleration(&s[..3], &s[3..], drag.as_ref())?;
            d[..3].copy_from_slice(&s[3..]);
            d[3..].copy_from_slice(&a);
        }
        Ok(())
    }
}
