//! Reference motion (Vadali et al. Eqs. 50-52, 61) and feed-forward controls (Eqs. 53-55,
//! 59-60) of a PCO deputy whose phase rotates at a control-induced rate `alpha'`.
//!
//! With `phi(t) = lambda0(0) + alpha0 + (M0' + alpha') t`:
//! - radial thrust allowed: `x = rho/2 sin phi + x_off` (Eq. 50), `y = rho cos phi` (Eq. 51),
//!   `z = rho sin phi` (Eq. 52); `u_x = rho n0 alpha' sin phi` (Eq. 53),
//!   `u_y = -rho n0 alpha' cos phi` (Eq. 54);
//! - no radial thrust: `x = rho/2 (1 + alpha'/(2 n0)) sin phi + x_bias` (Eq. 61), `u_x = 0`
//!   (Eq. 59), `u_y = -rho n0 alpha'/2 cos phi` (Eq. 60);
//! - both: `u_z = 2 n0 (omega0' - alpha') rho sin phi + 2 rho k n0 sin^2 i0 cos alpha0 sin lambda0`
//!   (Eq. 55), `lambda0(t)` the chief's mean argument of latitude.
//!
//! The radial offset `x_off` is the averaged radial bias `x_bias` (Eq. 64) for the averaging
//! filter (Eq. 62), or the mean `da` (Eq. 31); see [`super::filter::ReferenceBias`]. Both are
//! proportional to `di = rho/a0 cos alpha0`, so the offset is stored as
//! `radial_offset_m + radial_offset_per_cos_m cos alpha`.
//!
//! **Which alpha.** Eqs. 55 and 64 use `alpha(0)`. Under control the deputy's inclination and
//! node differences rotate with the reference: its geometric phase relative to the node is
//! `alpha(t) = alpha0 + (alpha' - omega0') t` ([`super::fuel::geometric_phase_rad`]), and the
//! node forcing and the radial bias follow `cos alpha(t)`, not `cos alpha(0)`.
//! [`ForcingPhase::Initial`] keeps the printed equations (the feedback absorbs the difference);
//! [`ForcingPhase::Rotating`] uses `alpha(t)`.

use super::model::ChiefRates;
use serde::{Deserialize, Serialize};

/// The phase in the node forcing of Eq. 55 and the radial bias of Eqs. 61/64.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ForcingPhase {
    /// `alpha(0)`, as printed.
    #[default]
    Initial,
    /// `alpha(t) = alpha0 + (alpha' - omega0') t`.
    Rotating,
}

impl ForcingPhase {
    /// The name in scenario files.
    pub fn name(self) -> &'static str {
        match self {
            ForcingPhase::Initial => "initial",
            ForcingPhase::Rotating => "rotating",
        }
    }
}

/// The reference motion and feed-forward of one deputy.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReferenceMotion {
    /// PCO radius rho(0) [m].
    pub rho_m: f64,
    /// Initial phase alpha(0) [rad].
    pub alpha0_rad: f64,
    /// Control-induced phase rotation rate alpha' [rad/s].
    pub alpha_dot_rad_s: f64,
    /// Constant part of the radial offset [m].
    pub radial_offset_m: f64,
    /// Part of the radial offset proportional to `cos alpha` [m].
    pub radial_offset_per_cos_m: f64,
    /// Whether radial thrust is used (Eqs. 50, 53-54) or not (Eqs. 59-61).
    pub radial_thrust: bool,
    /// Which alpha enters Eqs. 55 and 64.
    pub forcing_phase: ForcingPhase,
}

impl ReferenceMotion {
    /// The alpha of the node forcing and the radial bias at `t_s` [rad].
    pub fn forcing_alpha_rad(&self, c: &ChiefRates, t_s: f64) -> f64 {
        match self.forcing_phase {
            ForcingPhase::Initial => self.alpha0_rad,
            ForcingPhase::Rotating => {
                self.alpha0_rad + (self.alpha_dot_rad_s - c.argp_dot_rad_s) * t_s
            }
        }
    }

    /// The radial offset and its rate at `t_s` [m, m/s].
    pub fn radial_offset_at(&self, c: &ChiefRates, t_s: f64) -> (f64, f64) {
        let a = self.forcing_alpha_rad(c, t_s);
        let rate = match self.forcing_phase {
            ForcingPhase::Initial => 0.0,
            ForcingPhase::Rotating => self.alpha_dot_rad_s - c.argp_dot_rad_s,
        };
        (
            self.radial_offset_m + self.radial_offset_per_cos_m * a.cos(),
            -self.radial_offset_per_cos_m * a.sin() * rate,
        )
    }

    /// The reference phase `phi(t) = lambda0(0) + alpha0 + (M0' + alpha') t` [rad].
    pub fn phase_rad(&self, c: &ChiefRates, t_s: f64) -> f64 {
        c.lambda0_rad + self.alpha0_rad + (c.m_dot_rad_s + self.alpha_dot_rad_s) * t_s
    }

    /// The radial amplitude: `rho/2` (Eq. 50) or `rho/2 (1 + alpha'/(2 n0))` (Eq. 61) [m].
    pub fn radial_amplitude_m(&self, c: &ChiefRates) -> f64 {
        if self.radial_thrust {
            0.5 * self.rho_m
        } else {
            0.5 * (1.0 + 0.5 * self.alpha_dot_rad_s / c.n0_rad_s) * self.rho_m
        }
    }

    /// The reference state `[x, y, z, x', y', z']` [m, m/s] at `t_s`.
    pub fn state(&self, c: &ChiefRates, t_s: f64) -> [f64; 6] {
        let (s, co) = self.phase_rad(c, t_s).sin_cos();
        let w = c.m_dot_rad_s + self.alpha_dot_rad_s;
        let (ax, r) = (self.radial_amplitude_m(c), self.rho_m);
        let (off, off_rate) = self.radial_offset_at(c, t_s);
        [
            ax * s + off,
            r * co,
            r * s,
            ax * w * co + off_rate,
            -r * w * s,
            r * w * co,
        ]
    }

    /// The reference acceleration `[x'', y'', z'']` [m/s^2] at `t_s`.
    pub fn acceleration(&self, c: &ChiefRates, t_s: f64) -> [f64; 3] {
        let (s, co) = self.phase_rad(c, t_s).sin_cos();
        let w2 = (c.m_dot_rad_s + self.alpha_dot_rad_s).powi(2);
        let (ax, r) = (self.radial_amplitude_m(c), self.rho_m);
        [-ax * w2 * s, -r * w2 * co, -r * w2 * s]
    }

    /// The feed-forward control `[u_x, u_y, u_z]` [m/s^2] at `t_s` (Eqs. 53-55 or 59-60, 55).
    pub fn feedforward(&self, c: &ChiefRates, t_s: f64) -> [f64; 3] {
        let (s, co) = self.phase_rad(c, t_s).sin_cos();
        let (n, r, ad) = (c.n0_rad_s, self.rho_m, self.alpha_dot_rad_s);
        let uz = 2.0 * n * (c.argp_dot_rad_s - ad) * r * s
            + 2.0
                * r
                * c.k_sin2_rad_s()
                * n
                * self.forcing_alpha_rad(c, t_s).cos()
                * c.lambda0_at_rad(t_s).sin();
        if self.radial_thrust {
            [r * n * ad * s, -r * n * ad * co, uz]
        } else {
            [0.0, -0.5 * n * r * ad * co, uz]
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::modified_hcw::{eq58_residual, modified_hcw_acceleration, PcoForcing};

    fn rates(inc_deg: f64) -> ChiefRates {
        crate::control::test_chief_rates(inc_deg, 0.3)
    }

    /// The reference motion driven by its feed-forward obeys the modified HCW equations
    /// (Eqs. 47-49, Eq. 49's sign corrected) up to terms second order in alpha' and J2, with and
    /// without radial thrust.
    #[test]
    fn feedforward_drives_the_reference_through_the_modified_hcw() {
        let ad = 4.0f64.to_radians() / 86400.0; // 4 deg/day
        for inc in [42.3, 49.11, 70.0] {
            let c = rates(inc);
            for radial in [true, false] {
                for alpha0 in [0.0f64, 0.6, 1.4] {
                    let da = 2.0;
                    let r = ReferenceMotion {
                        rho_m: 1000.0,
                        alpha0_rad: alpha0,
                        alpha_dot_rad_s: ad,
                        radial_offset_m: da,
                        radial_offset_per_cos_m: 0.0,
                        radial_thrust: radial,
                        forcing_phase: ForcingPhase::Initial,
                    };
                    let p = PcoForcing {
                        rho_m: 1000.0,
                        alpha0_rad: alpha0,
                        da_m: da,
                    };
                    for k in 0..10 {
                        // Within the first orbit, where lambda0 and phi differ by alpha0 only.
                        let t = 500.0 * f64::from(k);
                        let s = r.state(&c, t);
                        let u = r.feedforward(&c, t);
                        let model = modified_hcw_acceleration(&c, &p, &s, &u, t);
                        let want = r.acceleration(&c, t);
                        // Dropped second-order terms: rho (alpha'^2/2 + alpha' (M0' - n0)) ~ 7e-10
                        // and 3 (M0'^2 - n0^2) da ~ 6e-9 m/s^2 for da = 2 m (the natural offset
                        // is n0^2 da / M0'^2, 2 mm from da), against feed-forward terms of
                        // ~1e-6 m/s^2.
                        const SECOND_ORDER_M_S2: f64 = 1e-8;
                        for j in 0..3 {
                            assert!(
                                (model[j] - want[j]).abs() < SECOND_ORDER_M_S2,
                                "i {inc} radial {radial} axis {j}: {:e}",
                                model[j] - want[j]
                            );
                        }
                    }
                }
            }
        }
    }

    /// Eq. 60 with Eq. 51 satisfies the fourth-order along-track equation (Eq. 58).
    #[test]
    fn eq60_satisfies_eq58() {
        let c = rates(49.11);
        let ad = 2.0f64.to_radians() / 86400.0;
        let r = ReferenceMotion {
            rho_m: 1000.0,
            alpha0_rad: 0.2,
            alpha_dot_rad_s: ad,
            radial_offset_m: 0.0,
            radial_offset_per_cos_m: 0.0,
            radial_thrust: false,
            forcing_phase: ForcingPhase::Initial,
        };
        let w2 = (c.m_dot_rad_s + ad).powi(2);
        for k in 0..10 {
            let t = 700.0 * f64::from(k);
            let y = r.state(&c, t)[1];
            let uy = r.feedforward(&c, t)[1];
            let res = eq58_residual(&c, -w2 * y, w2 * w2 * y, uy, -w2 * uy);
            // The alpha' terms of Eq. 58 are ~4 M0'^3 alpha' rho ~ 1e-12 m/s^4; Eq. 60 is first
            // order in alpha' and in M0' - n0, so what is left is ~ M0'^2 rho (alpha'^2 +
            // 2 alpha' (M0' - n0)) ~ 8e-16, i.e. 1e-3 of them.
            let first_order = 4.0 * c.m_dot_rad_s.powi(3) * ad * 1000.0;
            const SECOND_ORDER: f64 = 2e-3;
            assert!(
                res.abs() < SECOND_ORDER * first_order,
                "{res:e} vs {first_order:e}"
            );
        }
    }
}
