//! The inertial truth model's acceleration: a spacecraft in ECI under two-body gravity, J2 and
//! drag in an atmosphere co-rotating with the Earth (`V_a = V - w_e x R`).

use super::drag::Drag;
use super::gravity::GravityField;
use super::DynamicsError;
use crate::atmosphere::nrlmsise00::MIN_ALTITUDE_KM;
use crate::atmosphere::Atmosphere;
use crate::constants::{OMEGA_EARTH_RAD_S, R_EARTH_M};
use crate::math;

/// The ECI acceleration [m/s^2] of a body at position `r` [m] and velocity `v` [m/s] in `field`,
/// `t_s` after the epoch (the time matters to NRLMSISE-00 alone), with `drag` if given.
///
/// # Errors
/// [`DynamicsError::BelowSurface`] with drag below the surface (or below NRLMSISE-00's lowest
/// altitude, 72.5 km).
#[inline]
pub fn acceleration_eci(
    field: &GravityField,
    t_s: f64,
    r: &[f64; 3],
    v: &[f64; 3],
    drag: Option<&Drag>,
) -> Result<[f64; 3], DynamicsError> {
    let rn = math::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
    let (eta2, zeta) = field.eta2_zeta(rn, r[2]);
    let mut a = [-eta2 * r[0], -eta2 * r[1], -eta2 * r[2] - zeta];
    if let Some(d) = drag {
        let alt = rn - R_EARTH_M;
        if alt < 0.0 {
            return Err(DynamicsError::BelowSurface { altitude_m: alt });
        }
        let rho = match &d.atmosphere {
            Atmosphere::Nrlmsise00(th) => {
                let at = th.density_eci(t_s, r);
                if at.alt_m.is_nan() || at.alt_m < MIN_ALTITUDE_KM * 1e3 {
                    return Err(DynamicsError::BelowSurface {
                        altitude_m: at.alt_m,
                    });
                }
                at.rho_kg_m3
            }
            table => table.density(alt).0,
        };
        let va = [
            v[0] + OMEGA_EARTH_RAD_S * r[1],
            v[1] - OMEGA_EARTH_RAD_S * r[0],
            v[2],
        ];
        let van = math::sqrt(va[0] * va[0] + va[1] * va[1] + va[2] * va[2]);
        let c = d.half_cd_a_over_m_m2_kg * rho * van;
        for k in 0..3 {
            a[k] -= c * va[k];
        }
    }
    Ok(a)
}

/// Specific energy `v^2/2 + U` of a body at ECI state `s = [r, v]` [m, m/s] [m^2/s^2], conserved
/// without drag.
#[inline]
pub fn energy_eci(field: &GravityField, s: &[f64; 6]) -> f64 {
    let rn = math::sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
    0.5 * (s[3] * s[3] + s[4] * s[4] + s[5] * s[5]) + field.potential(rn, s[2])
}
