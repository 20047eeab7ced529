//! The chief (reference) orbit in hybrid elements `[r, v_x, h, Omega, i, theta]` under J2 and
//! optional drag (Morgan et al., App. A, Eqs. 45-50 and 55-61), and the LVLH frame quantities
//! that the relative dynamics need: rotation rates `omega_x_rad_s`, `omega_z_rad_s` (Eqs. 51-53, 61) and
//! their time derivatives `alpha_x_rad_s2`, `alpha_z_rad_s2`, which the paper uses in Eq. 62 but never gives.
//! They are derived here by differentiating Eq. 61 and `omega_z_rad_s = h/r^2` exactly along the
//! chief's motion (chain rule through r, v_x, h, i, theta and the density); docs/MODELS.md.

use super::drag::Drag;
use super::gravity::GravityField;
use super::local_density::{nrlmsise00_local_density, LocalDensity};
use super::DynamicsError;
use crate::atmosphere::Atmosphere;
use crate::constants::{OMEGA_EARTH_RAD_S, R_EARTH_M};
use crate::math;

/// The chief's equations of motion.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ChiefDynamics {
    /// Gravity field (point mass or with J2).
    pub field: GravityField,
    /// The chief's drag, if any.
    pub drag: Option<Drag>,
}

/// The chief state with every derived quantity of its LVLH frame at one instant.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ChiefFrame {
    /// The hybrid elements `[r, v_x, h, Omega, i, theta]`.
    pub x: [f64; 6],
    /// Their time derivatives (Eqs. 45-50).
    pub xdot: [f64; 6],
    /// sin i.
    pub sin_i: f64,
    /// cos i.
    pub cos_i: f64,
    /// sin theta.
    pub sin_th: f64,
    /// cos theta.
    pub cos_th: f64,
    /// Earth's polar axis Z_hat in LVLH: `(sin th sin i, cos th sin i, cos i)` (Eq. 57).
    pub z_hat: [f64; 3],
    /// Rotation rate about x, omega_x_rad_s [rad/s] (Eq. 61).
    pub omega_x_rad_s: f64,
    /// Rotation rate about z, omega_z_rad_s = h/r^2 [rad/s] (Eq. 53).
    pub omega_z_rad_s: f64,
    /// d omega_x_rad_s / dt [rad/s^2].
    pub alpha_x_rad_s2: f64,
    /// d omega_z_rad_s / dt [rad/s^2].
    pub alpha_z_rad_s2: f64,
    /// eta^2 of the chief [1/s^2] (Eq. 63).
    pub eta2: f64,
    /// The J2 part of eta^2, `k_J2 / r^5 (1 - 5 sin^2 i sin^2 theta)` [1/s^2].
    pub eta2_j2: f64,
    /// `1 / r^3` [1/m^3].
    pub inv_r3: f64,
    /// zeta of the chief [m/s^2] (Eq. 63).
    pub zeta: f64,
    /// Chief velocity relative to the atmosphere in LVLH [m/s] (Eq. 58).
    pub v_atm_m_s: [f64; 3],
    /// `C |V_a|` of the chief [1/s] (Eq. 55 with `C = 1/2 C_d A/m rho`); 0 without drag.
    pub c_va: f64,
    /// The atmosphere at and around the chief (zero without drag).
    pub density: LocalDensity,
}

/// [`DynamicsError::Degenerate`] unless `r > 0` and `h > 0`.
#[inline(always)]
fn check_hybrid(x: &[f64; 6]) -> Result<(), DynamicsError> {
    let (r, h) = (x[0], x[2]);
    if r > 0.0 && h > 0.0 {
        Ok(())
    } else {
        Err(DynamicsError::Degenerate { r_m: r, h_m2_s: h })
    }
}

impl ChiefDynamics {
    /// Derivative and frame quantities at hybrid state `x` with an atmosphere that does not
    /// depend on time (every model but NRLMSISE-00, for which this is the frame at `t = 0`:
    /// use [`ChiefDynamics::frame_at`]).
    ///
    /// # Errors
    /// As [`ChiefDynamics::frame_at`].
    #[inline]
    pub fn frame(&self, x: &[f64; 6]) -> Result<ChiefFrame, DynamicsError> {
        self.frame_at(0.0, x)
    }

    /// Derivative and frame quantities at hybrid state `x`, `t_s` after the epoch (the time
    /// matters to NRLMSISE-00 alone).
    ///
    /// # Errors
    /// [`DynamicsError::BelowSurface`] when drag is on and the chief is below the surface (or
    /// below NRLMSISE-00's lowest altitude, 72.5 km); [`DynamicsError::Degenerate`] for
    /// r <= 0 or h <= 0.
    #[inline]
    pub fn frame_at(&self, t_s: f64, x: &[f64; 6]) -> Result<ChiefFrame, DynamicsError> {
        check_hybrid(x)?;
        let density = self.local_density(t_s, x, true)?;
        self.frame_with_density(x, density.as_ref())
    }

    /// The time derivative of hybrid state `x` `t_s` after the epoch (Eqs. 45-50): the
    /// `xdot` of [`ChiefDynamics::frame_at`], with NRLMSISE-00 evaluated once, at the chief
    /// (the frame's other quantities then lack the density's derivatives).
    ///
    /// # Errors
    /// As [`ChiefDynamics::frame_at`].
    #[inline]
    pub fn derivative_at(&self, t_s: f64, x: &[f64; 6]) -> Result<[f64; 6], DynamicsError> {
        Ok(self.rates_at(t_s, x)?.xdot)
    }

    /// [`ChiefDynamics::frame_at`] with NRLMSISE-00 evaluated once, at the chief: `xdot` and
    /// the rotation rates are exact, `alpha_x_rad_s2` lacks the density's rate of change and
    /// [`ChiefFrame::density`] its derivatives (the same frame as `frame_at` with the
    /// exponential tables).
    ///
    /// # Errors
    /// As [`ChiefDynamics::frame_at`].
    #[inline]
    pub fn rates_at(&self, t_s: f64, x: &[f64; 6]) -> Result<ChiefFrame, DynamicsError> {
        check_hybrid(x)?;
        let density = self.local_density(t_s, x, false)?;
        self.frame_with_density(x, density.as_ref())
    }

    /// The atmosphere at and around the chief (`None` without drag): with an exponential table
    /// its density and radial log-derivative at the chief's altitude; with NRLMSISE-00 the
    /// model of [`super::local_density`], with its derivatives if `full`.
    ///
    /// # Errors
    /// [`DynamicsError::BelowSurface`] below the surface or NRLMSISE-00's lowest altitude.
    #[inline]
    pub fn local_density(
        &self,
        t_s: f64,
        x: &[f64; 6],
        full: bool,
    ) -> Result<Option<LocalDensity>, DynamicsError> {
        let Some(d) = &self.drag else {
            return Ok(None);
        };
        let alt = x[0] - R_EARTH_M;
        if alt < 0.0 {
            return Err(DynamicsError::BelowSurface { altitude_m: alt });
        }
        match &d.atmosphere {
            Atmosphere::Nrlmsise00(th) => nrlmsise00_local_density(th, t_s, x, full)
                .map(Some)
                .map_err(|e| DynamicsError::BelowSurface {
                    altitude_m: e.alt_m,
                }),
            table => {
                let (rho, drho) = table.density(alt);
                let dln_rho_dr_per_m = drho / rho;
                Ok(Some(LocalDensity {
                    rho_kg_m3: rho,
                    dln_rho_dt_per_s: dln_rho_dr_per_m * x[1],
                    gradient_per_m: [dln_rho_dr_per_m, 0.0, 0.0],
                    hessian_per_m2: [0.0; 6],
                }))
            }
        }
    }

    /// Derivative and frame quantities at hybrid state `x` with the atmosphere `density` at
    /// the chief (`None` without drag; from [`ChiefDynamics::local_density`] or an
    /// interpolation of it along the chief's path).
    ///
    /// # Errors
    /// [`DynamicsError::Degenerate`] for r <= 0 or h <= 0.
    #[inline]
    pub fn frame_with_density(
        &self,
        x: &[f64; 6],
        density: Option<&LocalDensity>,
    ) -> Result<ChiefFrame, DynamicsError> {
        check_hybrid(x)?;
        let [r, vx, h, _raan, inc, th] = *x;
        let k = self.field.k_j2_m5_s2;
        let mu = self.field.mu_m3_s2;
        let (si, ci) = math::sin_cos(inc);
        let (st, ct) = math::sin_cos(th);
        let s2i = 2.0 * si * ci; // sin 2i
        let c2i = ci * ci - si * si; // cos 2i
        let s2t = 2.0 * st * ct; // sin 2theta
        let r2 = r * r;
        let r3 = r2 * r;
        let r4 = r2 * r2;
        let we = OMEGA_EARTH_RAD_S;

        // Velocity relative to the rotating atmosphere (Eq. 58) and drag factor C |V_a|.
        let v_atm_m_s = [vx, h / r - we * r * ci, we * r * ct * si];
        let va = math::sqrt(
            v_atm_m_s[0] * v_atm_m_s[0] + v_atm_m_s[1] * v_atm_m_s[1] + v_atm_m_s[2] * v_atm_m_s[2],
        );
        let (c_va, dln_rho_dt, b_rho) = match (&self.drag, density) {
            (Some(d), Some(l)) => {
                let b_rho = d.half_cd_a_over_m_m2_kg * l.rho_kg_m3;
                (b_rho * va, l.dln_rho_dt_per_s, b_rho)
            }
            _ => (0.0, 0.0, 0.0),
        };

        // Eqs. 45-50.
        let rdot = vx;
        let vxdot = -mu / r2 + h * h / r3 - k / r4 * (1.0 - 3.0 * si * si * st * st) - c_va * vx;
        let hdot = -k * si * si * s2t / r3 - c_va * (h - we * r2 * ci);
        let raandot = -2.0 * k * ci * st * st / (h * r3) - c_va * we * r2 * s2t / (2.0 * h);
        let incdot = -k * s2i * s2t / (2.0 * h * r3) - c_va * we * r2 * si * ct * ct / h;
        let thdot =
            h / r2 + 2.0 * k * ci * ci * st * st / (h * r3) + c_va * we * r2 * ci * s2t / (2.0 * h);

        // Frame rates (Eqs. 53, 61).
        let omega_z_rad_s = h / r2;
        let t1 = -k * s2i * st / (h * r3);
        let t2 = -c_va * we * r2 * ct * si / h;
        let omega_x_rad_s = t1 + t2;

        // Their derivatives along the motion.
        let alpha_z_rad_s2 = hdot / r2 - 2.0 * h * rdot / r3;
        let dt1 = -k / (h * r3) * (2.0 * c2i * incdot * st + s2i * ct * thdot)
            - t1 * (hdot / h + 3.0 * rdot / r);
        let dt2 = if self.drag.is_some() {
            // d|V_a|/dt from the LVLH components of V_a (Eq. 58).
            let dva = [
                vxdot,
                hdot / r - h * rdot / r2 - we * (rdot * ci - r * si * incdot),
                we * (rdot * ct * si - r * st * thdot * si + r * ct * ci * incdot),
            ];
            let dva_norm =
                (v_atm_m_s[0] * dva[0] + v_atm_m_s[1] * dva[1] + v_atm_m_s[2] * dva[2]) / va;
            // C|V_a| = b rho |V_a|, d/dt = b rho (d ln rho/dt |V_a| + d|V_a|/dt).
            let dc_va = b_rho * (dln_rho_dt * va + dva_norm);
            let g = r2 * ct * si / h; // t2 = -c_va * we * g
            let dg = (2.0 * r * rdot * ct * si - r2 * st * thdot * si + r2 * ct * ci * incdot) / h
                - g * hdot / h;
            -we * (dc_va * g + c_va * dg)
        } else {
            0.0
        };
        let alpha_x_rad_s2 = dt1 + dt2;

        let (eta2, zeta) = self.field.eta2_zeta(r, r * si * st);
        Ok(ChiefFrame {
            x: *x,
            xdot: [rdot, vxdot, hdot, raandot, incdot, thdot],
            sin_i: si,
            cos_i: ci,
            sin_th: st,
            cos_th: ct,
            z_hat: [st * si, ct * si, ci],
            omega_x_rad_s,
            omega_z_rad_s,
            alpha_x_rad_s2,
            alpha_z_rad_s2,
            eta2,
            eta2_j2: k / (r4 * r) * (1.0 - 5.0 * si * si * st * st),
            inv_r3: 1.0 / r3,
            zeta,
            v_atm_m_s,
            c_va,
            density: density.copied().unwrap_or_default(),
        })
    }

    /// Specific energy `v^2/2 + U` of the chief [m^2/s^2] (Morgan Eqs. 6 and 36).
    pub fn energy(&self, x: &[f64; 6]) -> f64 {
        let [r, vx, h, _, inc, th] = *x;
        let v2 = vx * vx + (h / r) * (h / r);
        0.5 * v2 + self.field.potential(r, r * math::sin(inc) * math::sin(th))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::drag::DragProperties;
    use crate::dynamics::gravity::Gravity;

    fn models() -> [ChiefDynamics; 4] {
        use crate::atmosphere::nrlmsise00::SpaceWeather;
        use crate::atmosphere::thermosphere::{EarthClock, Thermosphere};
        let j2 = GravityField::earth(Gravity::J2);
        [
            ChiefDynamics {
                field: GravityField::earth(Gravity::Kepler),
                drag: None,
            },
            ChiefDynamics {
                field: j2,
                drag: None,
            },
            ChiefDynamics {
                field: j2,
                drag: Some(Drag::new(
                    &DragProperties::MORGAN_FEMTOSAT,
                    Atmosphere::ExponentialSmooth,
                )),
            },
            ChiefDynamics {
                field: j2,
                drag: Some(Drag::new(
                    &DragProperties::MORGAN_FEMTOSAT,
                    Atmosphere::Nrlmsise00(Thermosphere {
                        weather: SpaceWeather::HIGH,
                        clock: EarthClock {
                            earth_rotation_angle0_rad: 0.4,
                            day_of_year0: 172.25,
                            days_in_year: 365.0,
                        },
                    }),
                )),
            },
        ]
    }

    /// alpha_x_rad_s2 and alpha_z_rad_s2 equal the derivatives of omega_x_rad_s, omega_z_rad_s along the flow, checked by
    /// central differences of the frame rates along `(t, x) +- dt * (1, xdot)` (second-order
    /// accurate; with NRLMSISE-00 the density's rate of change along the motion enters
    /// alpha_x).
    #[test]
    fn alpha_is_the_derivative_of_omega() {
        let x0 = [6.88e6, 12.0, 5.24e10, 0.3, 0.8, 0.7];
        let t0 = 1_000.0;
        for m in models() {
            let f = m.frame_at(t0, &x0).unwrap();
            let dt = 1e-2;
            let step = |s: f64| {
                let mut x = x0;
                for k in 0..6 {
                    x[k] += s * dt * f.xdot[k];
                }
                m.frame_at(t0 + s * dt, &x).unwrap()
            };
            let (fp, fm) = (step(1.0), step(-1.0));
            let ax = (fp.omega_x_rad_s - fm.omega_x_rad_s) / (2.0 * dt);
            let az = (fp.omega_z_rad_s - fm.omega_z_rad_s) / (2.0 * dt);
            assert!(
                (ax - f.alpha_x_rad_s2).abs() <= 1e-7 * f.alpha_x_rad_s2.abs() + 1e-22,
                "{ax} {}",
                f.alpha_x_rad_s2
            );
            assert!(
                (az - f.alpha_z_rad_s2).abs() <= 1e-7 * f.alpha_z_rad_s2.abs() + 1e-22,
                "{az} {}",
                f.alpha_z_rad_s2
            );
        }
    }

    /// With NRLMSISE-00 the frame's `d ln rho / dt` is the rate of the density along the
    /// motion: against a central difference over `(t, x) +- dt (1, xdot)` with dt = 1 s at
    /// eight places along the orbit. Measured: 2.6e-9 /s at most, of rates up to 1.4e-3 /s
    /// (2e-6 of the rate: the truncation of the gradient's central differences over 1 km).
    #[test]
    fn density_rate_follows_the_motion() {
        let m = models()[3];
        let mut worst = 0.0f64;
        for k in 0..8 {
            let x0 = [6.88e6, 12.0, 5.24e10, 0.3, 0.8, 0.8 * f64::from(k)];
            let t0 = 700.0 * f64::from(k);
            let f = m.frame_at(t0, &x0).unwrap();
            let dt = 1.0;
            let ln_rho = |s: f64| {
                let x: [f64; 6] = core::array::from_fn(|i| x0[i] + s * dt * f.xdot[i]);
                math::ln(m.rates_at(t0 + s * dt, &x).unwrap().density.rho_kg_m3)
            };
            let fd = (ln_rho(1.0) - ln_rho(-1.0)) / (2.0 * dt);
            worst = worst.max((fd - f.density.dln_rho_dt_per_s).abs());
        }
        assert!(worst < 5e-9, "{worst:e}");
    }

    /// omega_y = -i' sin th + Omega' cos th sin i vanishes (Eq. 52) and
    /// omega_x_rad_s = i' cos th + Omega' sin th sin i (Eq. 51), omega_z_rad_s = th' + Omega' cos i (Eq. 53).
    #[test]
    fn frame_rates_satisfy_eqs_51_to_53() {
        let x0 = [6.9e6, -3.0, 5.25e10, 1.0, 0.6, 2.2];
        for m in models() {
            let f = m.frame(&x0).unwrap();
            let [_, _, _, od, id, td] = f.xdot;
            let (si, st, ct, ci) = (f.sin_i, f.sin_th, f.cos_th, f.cos_i);
            assert!((-id * st + od * ct * si).abs() < 1e-20);
            assert!((id * ct + od * st * si - f.omega_x_rad_s).abs() < 1e-20);
            assert!((td + od * ci - f.omega_z_rad_s).abs() < 1e-18);
        }
    }

    #[test]
    fn below_surface_is_an_error_with_drag() {
        let m = models()[2];
        let x = [6.3e6, 0.0, 5.0e10, 0.0, 0.5, 0.0];
        assert!(matches!(
            m.frame(&x),
            Err(DynamicsError::BelowSurface { .. })
        ));
    }
}
