//! Nonlinear relative dynamics of a deputy in the chief's LVLH frame: Keplerian, J2 (Xu & Wang,
//! Morgan et al. Eqs. 62-63 without drag) and J2 + drag (Eqs. 62-64), each deputy with its
//! own `1/2 C_d A/m`.
//!
//! The equations are evaluated in the vector form they come from,
//! `l'' = a_j(R_j) - a(r) - 2 w x l' - alpha x l - w x (w x l)` with `R_j = r x_hat + l`,
//! `w = (omega_x_rad_s, 0, omega_z_rad_s)`, `alpha = (alpha_x_rad_s2, 0, alpha_z_rad_s2)`: expanding it term by term gives
//! Eq. 62 exactly (docs/MODELS.md). Two corrections to the printed paper, both proven against the
//! inertial truth model in `tests/relative_vs_inertial.rs`:
//! - `eta_j^2` has `5 k_J2 r_jZ^2 / r_j^7`, not `/ r_j^5` (see [`super::gravity`]);
//! - the deputy's velocity relative to the atmosphere is
//!   `V_aj = V_a + l' + w x l - w_e x l` (Eq. 70 omits `- w_e x l`; [`DragVelocity::PaperEq70`]
//!   keeps the printed form for comparison).

use super::chief::ChiefFrame;
use super::gravity::GravityField;
use super::DynamicsError;
use crate::atmosphere::{
    hermite_density, in_smooth_table, smooth_table_knots, smooth_table_node, Atmosphere,
};
use crate::constants::{OMEGA_EARTH_RAD_S, R_EARTH_M};
use crate::math;

/// Which deputy velocity relative to the atmosphere the drag term uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum DragVelocity {
    /// `V_aj = V_a + l' + w x l - w_e x l`: the deputy's inertial velocity minus the
    /// atmosphere's velocity at the deputy (the default).
    #[default]
    Exact,
    /// Morgan Eq. 70 as printed: `V_aj = V_a + l' + w x l` (the atmosphere's velocity is taken
    /// at the chief, not at the deputy).
    PaperEq70,
}

/// Drag settings of the relative model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RelativeDrag {
    /// Density model (the same one the chief uses). With NRLMSISE-00 a deputy's density comes
    /// from the chief frame's [`ChiefFrame::density`] ([`super::local_density`]).
    pub atmosphere: Atmosphere,
    /// Form of the deputy's atmosphere-relative velocity.
    pub velocity: DragVelocity,
}

/// The nonlinear relative model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RelativeModel {
    /// Gravity field.
    pub field: GravityField,
    /// Differential drag, if any (the chief then has drag too; see [`ChiefFrame::c_va`]).
    pub drag: Option<RelativeDrag>,
}

impl RelativeModel {
    /// The relative acceleration `l''` [m/s^2] of a deputy at LVLH state `s = [x, y, z, x', y', z']`
    /// [m, m/s] with `1/2 C_d A/m = half_b` [m^2/kg] (ignored without drag), given the chief's
    /// frame `f`.
    ///
    /// # Errors
    /// [`DynamicsError::BelowSurface`] if drag is on and the deputy is below the surface.
    #[inline(always)]
    pub fn acceleration(
        &self,
        f: &ChiefFrame,
        half_b: f64,
        s: &[f64; 6],
    ) -> Result<[f64; 3], DynamicsError> {
        let (mut a, rj) = self.conservative_acceleration(f, s);
        if let Some(d) = &self.drag {
            self.add_drag(d, f, half_b, s, rj, &mut a)?;
        }
        Ok(a)
    }

    /// The derivatives `[x', y', z', x'', y'', z'']` of a block of deputies, `y` holding their
    /// LVLH states one after another and `half_b` their `1/2 C_d A/m`; the same numbers, bit for
    /// bit, as [`RelativeModel::acceleration`] deputy by deputy.
    ///
    /// The deputies are evaluated [`LANES`] at a time in structure-of-arrays form, so that the
    /// compiler keeps them (square root and division included) in SIMD registers across deputies
    /// (AVX2 where the CPU has it): gravity and frame terms, and with drag the smoothed
    /// atmosphere's density (a table lookup without branches or `exp`) and Eq. 64. A group with
    /// a deputy outside the density table (below the surface, above 1100 km, the unsmoothed
    /// table, or NRLMSISE-00's local model) takes its drag deputy by deputy. `y` and `dydt` hold `6 * half_b.len()` values;
    /// deputies beyond the shortest of the three are left alone.
    ///
    /// # Errors
    /// [`DynamicsError::BelowSurface`] if drag is on and a deputy is below the surface (the
    /// first such deputy).
    #[inline(always)]
    pub fn block_derivative(
        &self,
        f: &ChiefFrame,
        half_b: &[f64],
        y: &[f64],
        dydt: &mut [f64],
    ) -> Result<(), DynamicsError> {
        match &self.drag {
            None => {
                conservative_block(self, f, y, dydt);
                Ok(())
            }
            Some(drag) => drag_block(self, drag, f, half_b, y, dydt),
        }
    }

    /// [`RelativeModel::block_derivative`] with drag (the baseline copy of `drag_block`).
    #[inline(always)]
    fn drag_block_portable(
        &self,
        d: &RelativeDrag,
        f: &ChiefFrame,
        half_b: &[f64],
        y: &[f64],
        dydt: &mut [f64],
    ) -> Result<(), DynamicsError> {
        let n = half_b.len().min(y.len() / 6).min(dydt.len() / 6);
        let (y, dydt, half_b) = (&y[..6 * n], &mut dydt[..6 * n], &half_b[..n]);
        let mut ys = y.chunks_exact(6 * LANES);
        let mut ds = dydt.chunks_exact_mut(6 * LANES);
        let mut bs = half_b.chunks_exact(LANES);
        for ((yc, dc), bc) in (&mut ys).zip(&mut ds).zip(&mut bs) {
            self.drag_lanes(d, f, bc, yc, dc)?;
        }
        for ((s, dd), b) in ys
            .remainder()
            .chunks_exact(6)
            .zip(ds.into_remainder().chunks_exact_mut(6))
            .zip(bs.remainder())
        {
            let state = [s[0], s[1], s[2], s[3], s[4], s[5]];
            let a = self.acceleration(f, *b, &state)?;
            dd[..3].copy_from_slice(&s[3..]);
            dd[3..].copy_from_slice(&a);
        }
        Ok(())
    }

    /// [`LANES`] deputies' derivatives with drag: as [`RelativeModel::conservative_lanes`],
    /// then the density from the smooth table and Eq. 64 lane by lane when every deputy of the
    /// group is inside the table, deputy by deputy through [`RelativeModel::add_drag`] when not.
    #[inline(always)]
    fn drag_lanes(
        &self,
        d: &RelativeDrag,
        f: &ChiefFrame,
        half_b: &[f64],
        y: &[f64],
        dydt: &mut [f64],
    ) -> Result<(), DynamicsError> {
        let s = to_lanes(y);
        let mut a = [[0.0; LANES]; 3];
        let mut rj = [0.0; LANES];
        for l in 0..LANES {
            let state = [s[0][l], s[1][l], s[2][l], s[3][l], s[4][l], s[5][l]];
            let (al, r) = self.conservative_acceleration(f, &state);
            a[0][l] = al[0];
            a[1][l] = al[1];
            a[2][l] = al[2];
            rj[l] = r;
        }
        // The altitude as `add_drag` and `Atmosphere::density` compute it.
        let alt_km = rj.map(|r| (r - R_EARTH_M) * 1e-3);
        let tabled = d.atmosphere == Atmosphere::ExponentialSmooth
            && alt_km.iter().all(|&h| in_smooth_table(h));
        if tabled {
            // Three loops, so that the first and last vectorise: the table position, the
            // lookup (a gather, lane by lane), then the density and Eq. 64.
            let mut node = [0; LANES];
            let mut frac = [0.0; LANES];
            for l in 0..LANES {
                (node[l], frac[l]) = smooth_table_node(alt_km[l]);
            }
            let mut knots = [[0.0; LANES]; 4];
            for l in 0..LANES {
                let k = smooth_table_knots(node[l]);
                for c in 0..4 {
                    knots[c][l] = k[c];
                }
            }
            if d.velocity == DragVelocity::Exact {
                tabled_drag_lanes(true, f, half_b, &s, &frac, &knots, &mut a);
            } else {
                tabled_drag_lanes(false, f, half_b, &s, &frac, &knots, &mut a);
            }
        } else {
            for l in 0..LANES {
                let state = [s[0][l], s[1][l], s[2][l], s[3][l], s[4][l], s[5][l]];
                let mut al = [a[0][l], a[1][l], a[2][l]];
                self.add_drag(d, f, half_b[l], &state, rj[l], &mut al)?;
                a[0][l] = al[0];
                a[1][l] = al[1];
                a[2][l] = al[2];
            }
        }
        from_lanes(&s, &a, dydt);
        Ok(())
    }

    /// [`RelativeModel::block_derivative`] without drag (the baseline copy of
    /// `conservative_block`).
    #[inline(always)]
    fn conservative_block_portable(&self, f: &ChiefFrame, y: &[f64], dydt: &mut [f64]) {
        let mut ys = y.chunks_exact(6 * LANES);
        let mut ds = dydt.chunks_exact_mut(6 * LANES);
        for (yc, dc) in (&mut ys).zip(&mut ds) {
            self.conservative_lanes(f, yc, dc);
        }
        for (s, d) in ys
            .remainder()
            .chunks_exact(6)
            .zip(ds.into_remainder().chunks_exact_mut(6))
        {
            let state = [s[0], s[1], s[2], s[3], s[4], s[5]];
            let (a, _) = self.conservative_acceleration(f, &state);
            d[..3].copy_from_slice(&s[3..]);
            d[3..].copy_from_slice(&a);
        }
    }

    /// [`LANES`] deputies' derivatives without drag: the states are transposed into one array
    /// per component, the scalar law is applied lane by lane (a loop the compiler vectorises),
    /// and the result is transposed back.
    #[inline(always)]
    fn conservative_lanes(&self, f: &ChiefFrame, y: &[f64], dydt: &mut [f64]) {
        let s = to_lanes(y);
        let mut a = [[0.0; LANES]; 3];
        for l in 0..LANES {
            let state = [s[0][l], s[1][l], s[2][l], s[3][l], s[4][l], s[5][l]];
            let (al, _) = self.conservative_acceleration(f, &state);
            a[0][l] = al[0];
            a[1][l] = al[1];
            a[2][l] = al[2];
        }
        from_lanes(&s, &a, dydt);
    }

    /// Gravity difference and frame terms of Eq. 62 (everything but drag) for one deputy state,
    /// with the deputy's distance `r_j` [m] from the Earth's centre.
    #[inline(always)]
    fn conservative_acceleration(&self, f: &ChiefFrame, s: &[f64; 6]) -> ([f64; 3], f64) {
        let (x, y, z) = (s[0], s[1], s[2]);
        let (xd, yd, zd) = (s[3], s[4], s[5]);
        let r = f.x[0];
        let (wx, wz, ax, az) = (
            f.omega_x_rad_s,
            f.omega_z_rad_s,
            f.alpha_x_rad_s2,
            f.alpha_z_rad_s2,
        );

        // Deputy position from the Earth's centre, in LVLH.
        let rx = r + x;
        let (dr2, rj2, rj) = deputy_distance(r, x, y, z);
        // One division gives both 1/r_j and 1/(r_j + r).
        let q = 1.0 / (rj * (rj + r));
        let inv_rj = (rj + r) * q;
        let inv_sum = rj * q;
        let inv_rj2 = inv_rj * inv_rj;
        let inv_rj3 = inv_rj2 * inv_rj;
        let inv_rj5 = inv_rj3 * inv_rj2;
        let zj = rx * f.z_hat[0] + y * f.z_hat[1] + z * f.z_hat[2];
        let (mu, k) = (self.field.mu_m3_s2, self.field.k_j2_m5_s2);
        // Eq. 63 with r_j^7 (see the module doc).
        let eta2_j_j2 = k * inv_rj5 * (1.0 - 5.0 * zj * zj * inv_rj2);
        let eta2_j = mu * inv_rj3 + eta2_j_j2;
        let zeta_j = 2.0 * k * zj * inv_rj5;

        // Point-mass part of eta_j^2 - eta^2 without cancellation:
        // mu (1/rj^3 - 1/r^3) = -mu (rj - r)(rj^2 + rj r + r^2) / (r^3 rj^3), rj - r = dr2 / (rj + r).
        let d_mu = -mu * dr2 * inv_sum * (rj2 + rj * r + r * r) * f.inv_r3 * inv_rj3;
        // J2 part of eta_j^2 - eta^2 (1e-3 of the total; a direct difference loses nothing).
        let d_eta2 = d_mu + (eta2_j_j2 - f.eta2_j2);
        let d_zeta = zeta_j - f.zeta;

        // Gravity difference -(eta_j^2 R_j + zeta_j Z) + (eta^2 r x_hat + zeta Z).
        let mut a = [
            -eta2_j * x - d_eta2 * r - d_zeta * f.z_hat[0],
            -eta2_j * y - d_zeta * f.z_hat[1],
            -eta2_j * z - d_zeta * f.z_hat[2],
        ];

        // Frame terms -2 w x l' - alpha x l - w x (w x l).
        a[0] += 2.0 * wz * yd + az * y - wx * wz * z + wz * wz * x;
        a[1] += -2.0 * wz * xd + 2.0 * wx * zd - az * x + ax * z + (wx * wx + wz * wz) * y;
        a[2] += -2.0 * wx * yd - ax * y - wx * wz * x + wx * wx * z;
        (a, rj)
    }

    /// Adds the differential drag of Eq. 64 to `a` for a deputy at state `s`, distance `rj` [m].
    #[inline(always)]
    fn add_drag(
        &self,
        d: &RelativeDrag,
        f: &ChiefFrame,
        half_b: f64,
        s: &[f64; 6],
        rj: f64,
        a: &mut [f64; 3],
    ) -> Result<(), DynamicsError> {
        let alt = rj - R_EARTH_M;
        if alt < 0.0 {
            return Err(DynamicsError::BelowSurface { altitude_m: alt });
        }
        let rho = if d.atmosphere.is_altitude_only() {
            d.atmosphere.density(alt).0
        } else {
            // NRLMSISE-00: the chief's local model of ln rho at the deputy's offset.
            f.density.at_offset(rj - f.x[0], s[1], s[2])
        };
        drag_difference(d.velocity == DragVelocity::Exact, f, half_b, s, rho, a);
        Ok(())
    }
}

/// Adds Eq. 64 to the accelerations `a` of [`LANES`] deputies with states `s` (one array per
/// component) whose densities come from the smooth table at positions `frac` of the
/// intervals with `knots` (one array per knot value): [`drag_difference`] lane by lane, a loop the compiler vectorises
/// (`exact` is a constant at each call).
#[inline(always)]
fn tabled_drag_lanes(
    exact: bool,
    f: &ChiefFrame,
    half_b: &[f64],
    s: &[[f64; LANES]; 6],
    frac: &[f64; LANES],
    knots: &[[f64; LANES]; 4],
    a: &mut [[f64; LANES]; 3],
) {
    for l in 0..LANES.min(half_b.len()) {
        let k = [knots[0][l], knots[1][l], knots[2][l], knots[3][l]];
        let rho = hermite_density(frac[l], &k);
        let state = [s[0][l], s[1][l], s[2][l], s[3][l], s[4][l], s[5][l]];
        let mut al = [a[0][l], a[1][l], a[2][l]];
        drag_difference(exact, f, half_b[l], &state, rho, &mut al);
        a[0][l] = al[0];
        a[1][l] = al[1];
        a[2][l] = al[2];
    }
}

/// Adds the differential drag of Eq. 64, `-1/2 C_d A/m rho_j |V_aj| V_aj + C |V_a| V_a`, to `a`
/// for a deputy at state `s` with `1/2 C_d A/m = half_b` [m^2/kg] in air of density `rho`
/// [kg/m^3], with the exact atmosphere-relative velocity or Eq. 70's (`exact = false`).
#[inline(always)]
fn drag_difference(
    exact: bool,
    f: &ChiefFrame,
    half_b: f64,
    s: &[f64; 6],
    rho: f64,
    a: &mut [f64; 3],
) {
    let (x, y, z) = (s[0], s[1], s[2]);
    let (xd, yd, zd) = (s[3], s[4], s[5]);
    let (wx, wz) = (f.omega_x_rad_s, f.omega_z_rad_s);
    // V_aj = V_a + l' + w x l (- w_e x l).
    let mut v = [
        f.v_atm_m_s[0] + xd - wz * y,
        f.v_atm_m_s[1] + yd + wz * x - wx * z,
        f.v_atm_m_s[2] + zd + wx * y,
    ];
    if exact {
        let we = [
            OMEGA_EARTH_RAD_S * f.z_hat[0],
            OMEGA_EARTH_RAD_S * f.z_hat[1],
            OMEGA_EARTH_RAD_S * f.z_hat[2],
        ];
        v[0] -= we[1] * z - we[2] * y;
        v[1] -= we[2] * x - we[0] * z;
        v[2] -= we[0] * y - we[1] * x;
    }
    let vn = math::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    let cj = half_b * rho * vn;
    for k in 0..3 {
        a[k] += -cj * v[k] + f.c_va * f.v_atm_m_s[k];
    }
}

crate::avx2_dispatch! {
    /// [`RelativeModel::block_derivative`] without drag, in AVX2 registers where the CPU has them.
    fn conservative_block(m: &RelativeModel, f: &ChiefFrame, y: &[f64], dydt: &mut [f64])
        = RelativeModel::conservative_block_portable;
}

crate::avx2_dispatch! {
    /// [`RelativeModel::block_derivative`] with drag, in AVX2 registers where the CPU has them.
    fn drag_block(
        m: &RelativeModel,
        d: &RelativeDrag,
        f: &ChiefFrame,
        half_b: &[f64],
        y: &[f64],
        dydt: &mut [f64],
    ) -> Result<(), DynamicsError> = RelativeModel::drag_block_portable;
}

/// The first [`LANES`] deputy states of `y` (one after another) as one array per component.
#[inline(always)]
fn to_lanes(y: &[f64]) -> [[f64; LANES]; 6] {
    let mut s = [[0.0; LANES]; 6];
    for l in 0..LANES {
        for c in 0..6 {
            s[c][l] = y[6 * l + c];
        }
    }
    s
}

/// The derivatives `[l', a]` of [`LANES`] deputies with states `s` and accelerations `a` (one
/// array per component) into `dydt`, one deputy after another.
#[inline(always)]
fn from_lanes(s: &[[f64; LANES]; 6], a: &[[f64; LANES]; 3], dydt: &mut [f64]) {
    for l in 0..LANES {
        for c in 0..3 {
            dydt[6 * l + c] = s[3 + c][l];
            dydt[6 * l + 3 + c] = a[c][l];
        }
    }
}

/// `(r_j^2 - r^2, r_j^2, r_j)` for a deputy at LVLH `(x, y, z)` [m] from a chief at radius `r`
/// [m], with `r_j^2 - r^2 = 2 r x + |l|^2` computed without cancellation.
#[inline(always)]
fn deputy_distance(r: f64, x: f64, y: f64, z: f64) -> (f64, f64, f64) {
    let l2 = x * x + y * y + z * z;
    let dr2 = 2.0 * r * x + l2;
    let rj2 = r * r + dr2;
    (dr2, rj2, math::sqrt(rj2))
}

/// Deputies per SIMD group of [`RelativeModel::block_derivative`]: four f64 lanes fill an AVX2
/// register, two SSE2 registers.
pub const LANES: usize = 4;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::chief::ChiefDynamics;
    use crate::dynamics::gravity::Gravity;

    /// Eq. 62 of the paper, transcribed term by term (with the corrected r_j^7 and without drag),
    /// agrees with the vector form used here.
    #[test]
    fn matches_eq_62_transcribed() {
        let field = GravityField::earth(Gravity::J2);
        let chief = ChiefDynamics { field, drag: None };
        let f = chief.frame(&[6.9e6, 3.0, 5.25e10, 0.2, 0.9, 1.3]).unwrap();
        let model = RelativeModel { field, drag: None };
        let s = [120.0, -340.0, 75.0, 0.05, -0.2, 0.1];
        let a = model.acceleration(&f, 0.0, &s).unwrap();

        let (x, y, z, xd, yd, zd) = (s[0], s[1], s[2], s[3], s[4], s[5]);
        let (r, si, ci, st, ct) = (f.x[0], f.sin_i, f.cos_i, f.sin_th, f.cos_th);
        let k = field.k_j2_m5_s2;
        let mu = field.mu_m3_s2;
        let rj = ((r + x).powi(2) + y * y + z * z).sqrt();
        let rjz = (r + x) * si * st + y * si * ct + z * ci;
        let zeta = 2.0 * k * si * st / r.powi(4);
        let zeta_j = 2.0 * k * rjz / rj.powi(5);
        let eta2 = mu / r.powi(3) + k / r.powi(5) - 5.0 * k * si * si * st * st / r.powi(5);
        let eta2_j = mu / rj.powi(3) + k / rj.powi(5) - 5.0 * k * rjz * rjz / rj.powi(7);
        let (wx, wz, ax, az) = (
            f.omega_x_rad_s,
            f.omega_z_rad_s,
            f.alpha_x_rad_s2,
            f.alpha_z_rad_s2,
        );
        let xdd = 2.0 * yd * wz - x * (eta2_j - wz * wz) + y * az
            - z * wx * wz
            - (zeta_j - zeta) * si * st
            - r * (eta2_j - eta2);
        let ydd = -2.0 * xd * wz + 2.0 * zd * wx - x * az - y * (eta2_j - wz * wz - wx * wx)
            + z * ax
            - (zeta_j - zeta) * si * ct;
        let zdd =
            -2.0 * yd * wx - x * wx * wz - y * ax - z * (eta2_j - wx * wx) - (zeta_j - zeta) * ci;
        // The transcription differences r (eta_j^2 - eta^2) directly and so carries a rounding
        // error of about 1e-16 * mu / r^2 ~ 1e-15 m/s^2; the vector form avoids that cancellation.
        for (got, want) in a.iter().zip([xdd, ydd, zdd]) {
            assert!(
                (got - want).abs() < 1e-12 * want.abs() + 1e-14,
                "{got} vs {want}"
            );
        }
    }

    /// `n` deputy states spread over +-800 m and +-0.4 m/s, from the residues of
    /// `i * mult + add` (no random generator in this crate).
    fn spread_states(n: usize, mult: usize, add: usize) -> Vec<f64> {
        (0..6 * n)
            .map(|i| {
                let u = ((i * mult + add) % 1000) as f64 / 500.0 - 1.0;
                if i % 6 < 3 {
                    800.0 * u
                } else {
                    0.4 * u
                }
            })
            .collect()
    }

    /// The block derivative (SIMD lanes, AVX2 where the CPU has it, scalar remainder) gives
    /// `[l', acceleration]` deputy by deputy bit for bit, with and without drag, for a block
    /// that is not a multiple of [`LANES`].
    #[test]
    fn block_derivative_equals_acceleration_bit_for_bit() {
        let x = [6.9e6, 3.0, 5.25e10, 0.2, 0.9, 1.3];
        let n = 4 * LANES + 3;
        let y = spread_states(n, 7919, 13);
        let half_b: Vec<f64> = (0..n).map(|j| 0.01 + 1e-3 * j as f64).collect();
        for (gravity, drag) in [
            (Gravity::Kepler, None),
            (Gravity::J2, None),
            (
                Gravity::J2,
                Some(RelativeDrag {
                    atmosphere: Atmosphere::default(),
                    velocity: DragVelocity::Exact,
                }),
            ),
        ] {
            let field = GravityField::earth(gravity);
            let chief = ChiefDynamics { field, drag: None };
            let f = chief.frame(&x).unwrap();
            let model = RelativeModel { field, drag };
            let mut d = vec![0.0; 6 * n];
            model.block_derivative(&f, &half_b, &y, &mut d).unwrap();
            for j in 0..n {
                let s: &[f64; 6] = y[6 * j..6 * j + 6].try_into().unwrap();
                let a = model.acceleration(&f, half_b[j], s).unwrap();
                let want = [s[3], s[4], s[5], a[0], a[1], a[2]];
                for c in 0..6 {
                    assert_eq!(d[6 * j + c].to_bits(), want[c].to_bits(), "deputy {j}");
                }
            }
        }
    }

    /// With drag, groups of [`LANES`] deputies that leave the smooth density table (a chief
    /// 400 m below its 1100 km top, deputies within 800 m), the unsmoothed table and both
    /// velocity forms give the deputy-by-deputy numbers bit for bit; a deputy below the
    /// surface gives the error the deputy-by-deputy loop meets first.
    #[test]
    fn drag_block_equals_acceleration_outside_the_table_and_below_the_surface() {
        let n = 4 * LANES + 1;
        let y = spread_states(n, 4513, 7);
        let half_b: Vec<f64> = (0..n).map(|j| 0.02 + 1e-3 * j as f64).collect();
        let field = GravityField::earth(Gravity::J2);
        let chief = ChiefDynamics { field, drag: None };
        let near_top = R_EARTH_M + 1_099_600.0;
        for (r, atmosphere, velocity) in [
            (near_top, Atmosphere::ExponentialSmooth, DragVelocity::Exact),
            (
                near_top,
                Atmosphere::ExponentialSmooth,
                DragVelocity::PaperEq70,
            ),
            (
                R_EARTH_M + 4e5,
                Atmosphere::Exponential,
                DragVelocity::Exact,
            ),
            (
                R_EARTH_M + 4e5,
                Atmosphere::ExponentialSmooth,
                DragVelocity::PaperEq70,
            ),
        ] {
            let f = chief.frame(&[r, 3.0, 5.3e10, 0.2, 0.9, 1.3]).unwrap();
            let drag = Some(RelativeDrag {
                atmosphere,
                velocity,
            });
            let model = RelativeModel { field, drag };
            let in_table = (0..n)
                .filter(|j| {
                    let s = &y[6 * j..6 * j + 3];
                    let rj = ((r + s[0]).powi(2) + s[1] * s[1] + s[2] * s[2]).sqrt();
                    in_smooth_table((rj - R_EARTH_M) * 1e-3)
                })
                .count();
            if r == near_top {
                assert!(
                    in_table > 0 && in_table < n,
                    "{in_table} of {n} in the table"
                );
            }
            let mut d = vec![0.0; 6 * n];
            model.block_derivative(&f, &half_b, &y, &mut d).unwrap();
            for j in 0..n {
                let s: &[f64; 6] = y[6 * j..6 * j + 6].try_into().unwrap();
                let a = model.acceleration(&f, half_b[j], s).unwrap();
                for c in 0..3 {
                    assert_eq!(d[6 * j + 3 + c].to_bits(), a[c].to_bits(), "deputy {j}");
                }
            }
        }
        // Deputy 6 (second group) 1000 km down from a chief at 500 km.
        let f = chief
            .frame(&[R_EARTH_M + 5e5, 3.0, 5.3e10, 0.2, 0.9, 1.3])
            .unwrap();
        let model = RelativeModel {
            field,
            drag: Some(RelativeDrag {
                atmosphere: Atmosphere::default(),
                velocity: DragVelocity::Exact,
            }),
        };
        let mut low = y.clone();
        low[6 * 6] = -1e6;
        let mut d = vec![0.0; 6 * n];
        let e = model
            .block_derivative(&f, &half_b, &low, &mut d)
            .unwrap_err();
        let s: &[f64; 6] = low[36..42].try_into().unwrap();
        assert_eq!(Err(e), model.acceleration(&f, half_b[6], s));
        assert!(matches!(e, DynamicsError::BelowSurface { .. }));
    }
}
