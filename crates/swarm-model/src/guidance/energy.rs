//! Specific orbital energies in the chief's LVLH frame (Morgan et al., Eqs. 6, 35-36): what the
//! energy-matching laws equalise, and what a test of them measures.

use crate::dynamics::{ChiefFrame, GravityField};
use crate::math;

/// Specific energy `|V_j|^2 / 2 + U(r_j)` [m^2/s^2] of a deputy at LVLH position `p` [m] with
/// velocity `v` [m/s] relative to the frame, its inertial velocity from Eq. 7 with the frame's
/// rotation `(omega_x, 0, omega_z)`, in the potential of `field` (Eq. 35's right side).
pub fn deputy_energy_m2_s2(
    field: &GravityField,
    f: &ChiefFrame,
    p: &[f64; 3],
    v: &[f64; 3],
) -> f64 {
    let [r, vx, h, ..] = f.x;
    let (wx, wz) = (f.omega_x_rad_s, f.omega_z_rad_s);
    let vj = [
        vx + v[0] - p[1] * wz,
        h / r + v[1] + p[0] * wz - p[2] * wx,
        v[2] + p[1] * wx,
    ];
    let rx = r + p[0];
    let rj = math::sqrt(rx * rx + p[1] * p[1] + p[2] * p[2]);
    let zj = rx * f.z_hat[0] + p[1] * f.z_hat[1] + p[2] * f.z_hat[2];
    0.5 * (vj[0] * vj[0] + vj[1] * vj[1] + vj[2] * vj[2]) + field.potential(rj, zj)
}

/// Specific energy of the chief [m^2/s^2] in the potential of `field` (Eq. 36).
pub fn chief_energy_m2_s2(field: &GravityField, f: &ChiefFrame) -> f64 {
    let [r, vx, h, ..] = f.x;
    0.5 * (vx * vx + (h / r) * (h / r)) + field.potential(r, r * f.z_hat[0])
}
