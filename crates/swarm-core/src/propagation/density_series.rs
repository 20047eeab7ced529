//! NRLMSISE-00 along the chief's path, fitted once per chief step: the deputies' blocks read the
//! atmosphere around the chief at every right-hand side, and evaluating the model there
//! (fifteen evaluations of about 6 us for the density and its derivatives,
//! [`swarm_model::dynamics::local_density`]) would cost far more than the deputies themselves.
//!
//! Over each accepted step of the chief the ten quantities of [`LocalDensity`] that are not
//! derived (`ln rho`, its gradient and its Hessian) are interpolated by Chebyshev series of
//! degree [`NODES`]` - 1` through the Chebyshev points of the step; `d ln rho / dt` is the
//! derivative of the `ln rho` series, so that it is exactly the rate of the density the deputies
//! see. The series is smooth inside a step and continuous to its interpolation error across
//! steps (tested below against the model itself: 5.5e-10 relative in the density on a 500 km
//! chief, whose steps are up to 220 s). [`Conditions::with_continuous_angles`] is what makes
//! that possible: with NRL's rounded angle constants the density steps where the longitude or
//! the local time wraps, and a series through the step errs by 1e-6.
//!
//! [`Conditions::with_continuous_angles`]: crate::atmosphere::nrlmsise00::Conditions::with_continuous_angles

use crate::dynamics::{ChiefDynamics, DynamicsError, LocalDensity};

/// Chebyshev points per chief step (the series' degree plus one).
pub const NODES: usize = 8;

/// The interpolated quantities: `ln rho`, three gradient and six Hessian components.
const PARAMETERS: usize = 10;

/// The interpolated atmosphere around the chief over one chief step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DensitySeries {
    /// Chebyshev coefficients of `ln rho`, its gradient and its Hessian ([`LocalDensity`]'s
    /// order) on the step mapped to [-1, 1].
    coef: [[f64; NODES]; PARAMETERS],
    /// The step's start and end [s].
    t0_s: f64,
    t1_s: f64,
}

/// The Chebyshev points of [-1, 1] (`cos(pi (k + 1/2) / N)`, first kind).
fn chebyshev_points() -> [f64; NODES] {
    core::array::from_fn(|k| (std::f64::consts::PI * (k as f64 + 0.5) / NODES as f64).cos())
}

impl DensitySeries {
    /// The series of `dynamics`' atmosphere around the chief over the step from `t0_s` to
    /// `t1_s`, whose hybrid state at time `t` is `state_at(t)`; `None` unless the atmosphere
    /// is NRLMSISE-00.
    ///
    /// # Errors
    /// The chief below the model's lowest altitude at a node.
    pub fn fit(
        dynamics: &ChiefDynamics,
        t0_s: f64,
        t1_s: f64,
        state_at: impl Fn(f64) -> [f64; 6],
    ) -> Result<Option<Self>, DynamicsError> {
        match &dynamics.drag {
            Some(d) if !d.atmosphere.is_altitude_only() => {}
            _ => return Ok(None),
        }
        let (mid, half) = (0.5 * (t0_s + t1_s), 0.5 * (t1_s - t0_s));
        let points = chebyshev_points();
        let mut values = [[0.0; NODES]; PARAMETERS];
        for (k, u) in points.iter().enumerate() {
            let t = mid + half * u;
            let Some(l) = dynamics.local_density(t, &state_at(t), true)? else {
                return Ok(None);
            };
            let g = l.gradient_per_m;
            let h = l.hessian_per_m2;
            let p = [
                l.rho_kg_m3.ln(),
                g[0],
                g[1],
                g[2],
                h[0],
                h[1],
                h[2],
                h[3],
                h[4],
                h[5],
            ];
            for (v, pk) in values.iter_mut().zip(p) {
                v[k] = pk;
            }
        }
        // c_j = 2/N sum_k f_k T_j(u_k), the first halved.
        let mut coef = [[0.0; NODES]; PARAMETERS];
        for (c, v) in coef.iter_mut().zip(&values) {
            for (j, cj) in c.iter_mut().enumerate() {
                let s: f64 = (0..NODES)
                    .map(|k| {
                        let a = std::f64::consts::PI * j as f64 * (k as f64 + 0.5) / NODES as f64;
                        v[k] * a.cos()
                    })
                    .sum();
                *cj = s * 2.0 / NODES as f64;
            }
            c[0] *= 0.5;
        }
        Ok(Some(DensitySeries { coef, t0_s, t1_s }))
    }

    /// The atmosphere around the chief at `t_s` (inside the step).
    #[inline]
    pub fn at(&self, t_s: f64) -> LocalDensity {
        let half = 0.5 * (self.t1_s - self.t0_s);
        let u = (t_s - 0.5 * (self.t0_s + self.t1_s)) / half;
        // T_j(u) and T_j'(u) = j U_{j-1}(u).
        let mut t = [0.0; NODES];
        let mut dt = [0.0; NODES];
        let (mut u_prev, mut u_cur) = (0.0, 1.0); // U_{-1}, U_0
        t[0] = 1.0;
        t[1] = u;
        for j in 1..NODES {
            if j >= 2 {
                t[j] = 2.0 * u * t[j - 1] - t[j - 2];
            }
            dt[j] = j as f64 * u_cur;
            let next = 2.0 * u * u_cur - u_prev;
            (u_prev, u_cur) = (u_cur, next);
        }
        let value = |c: &[f64; NODES]| c.iter().zip(&t).map(|(a, b)| a * b).sum::<f64>();
        let ln_rho = value(&self.coef[0]);
        let dln_du: f64 = self.coef[0].iter().zip(&dt).map(|(a, b)| a * b).sum();
        LocalDensity {
            rho_kg_m3: ln_rho.exp(),
            dln_rho_dt_per_s: dln_du / half,
            gradient_per_m: core::array::from_fn(|k| value(&self.coef[1 + k])),
            hessian_per_m2: core::array::from_fn(|k| value(&self.coef[4 + k])),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::atmosphere::nrlmsise00::SpaceWeather;
    use crate::atmosphere::thermosphere::{EarthClock, Thermosphere};
    use crate::atmosphere::Atmosphere;
    use crate::dynamics::{Drag, DragProperties, Gravity, GravityField};
    use crate::integrate::Method;
    use crate::propagation::ephemeris::{ChiefEphemeris, ChiefPropagator};

    /// A 500 km chief under J2 and NRLMSISE-00 drag at high activity, from 2025-03-01 12:00
    /// UTC.
    pub(crate) fn nrlmsise_chief(weather: SpaceWeather) -> ChiefDynamics {
        ChiefDynamics {
            field: GravityField::earth(Gravity::J2),
            drag: Some(Drag::new(
                &DragProperties::MORGAN_FEMTOSAT,
                Atmosphere::Nrlmsise00(Thermosphere {
                    weather,
                    clock: EarthClock {
                        earth_rotation_angle0_rad: 1.2,
                        day_of_year0: 60.5,
                        days_in_year: 365.0,
                    },
                }),
            )),
        }
    }

    /// The series of each chief step reproduces the model's local density inside the step:
    /// the density and its derivatives at 41 times per step over two orbits (chief steps of
    /// up to 218 s), against [`ChiefDynamics::local_density`] at the interpolated chief state;
    /// the rate against 1e-3 /s, the derivatives against the radial gradient (its square for
    /// the curvature).
    #[test]
    fn series_reproduces_the_local_density() {
        let dynamics = nrlmsise_chief(SpaceWeather::HIGH);
        let x0 = [6.878e6, 0.0, 5.236e10, 0.0, 0.785, 0.785];
        let mut prop = ChiefPropagator::new(dynamics, Method::Dop853, 1e-13, &x0, 0.0, 1_400.0)
            .expect("valid options");
        prop.start(0.0, &x0).unwrap();
        let mut eph = ChiefEphemeris::new(dynamics);
        prop.extend(&mut eph, 11_400.0, 11_400.0).unwrap();
        let steps: Vec<(f64, f64)> = eph.steps_after(0.0).collect();
        let mut worst = [0.0f64; 4];
        for &(t0, t1) in &steps {
            for k in 0..=40 {
                let t = t0 + (t1 - t0) * f64::from(k) / 40.0;
                let got = eph.frame_at(t).unwrap().density;
                let x = eph.state_at(t).unwrap();
                let want = dynamics.local_density(t, &x, true).unwrap().unwrap();
                let g = want.gradient_per_m[0].abs();
                let off = |a: &[f64], b: &[f64], scale: f64| {
                    a.iter()
                        .zip(b)
                        .map(|(p, q)| (p - q).abs() / scale)
                        .fold(0.0, f64::max)
                };
                for (w, e) in worst.iter_mut().zip([
                    (got.rho_kg_m3 / want.rho_kg_m3 - 1.0).abs(),
                    (got.dln_rho_dt_per_s - want.dln_rho_dt_per_s).abs() / 1e-3,
                    off(&got.gradient_per_m, &want.gradient_per_m, g),
                    off(&got.hessian_per_m2, &want.hessian_per_m2, g * g),
                ]) {
                    *w = w.max(e);
                }
            }
        }
        let longest = steps.iter().map(|(a, b)| b - a).fold(0.0, f64::max);
        println!(
            "{} steps (longest {longest:.1} s); worst {worst:?}",
            steps.len()
        );
        // Measured: 5.5e-10 in the density, 3.3e-10 /s in its rate (against the model's
        // differences, themselves of that order), below 1e-9 of the radial gradient in every
        // derivative. The bounds: 4x.
        assert!(worst[0] < 2e-9, "density {worst:?}");
        assert!(worst[1] < 1.3e-6, "rate {worst:?}");
        assert!(worst[2] < 4e-9, "gradient {worst:?}");
        assert!(worst[3] < 4e-9, "Hessian {worst:?}");
    }
}
