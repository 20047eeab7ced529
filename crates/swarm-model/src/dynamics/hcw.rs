//! The Hill-Clohessy-Wiltshire equations (circular reference orbit of mean motion `n`):
//! `x'' = 3 n^2 x + 2 n y'`, `y'' = -2 n x'`, `z'' = -n^2 z`, and their closed-form solution
//! (Morgan et al. Eq. 4, with `omega_z_rad_s = n`).

use crate::math;

/// The HCW equations for `n_deputies` deputies, state `[x, y, z, x', y', z']` per deputy.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hcw {
    /// Mean motion of the reference orbit n [rad/s].
    pub n_rad_s: f64,
    /// Number of deputies in the state.
    pub n_deputies: usize,
}

impl Hcw {
    /// The HCW acceleration [m/s^2] at relative state `s` [m, m/s].
    #[inline]
    pub fn acceleration(&self, s: &[f64; 6]) -> [f64; 3] {
        let n = self.n_rad_s;
        [
            3.0 * n * n * s[0] + 2.0 * n * s[4],
            -2.0 * n * s[3],
            -n * n * s[2],
        ]
    }
}

/// The HCW state at time `t_s` [s] from the state `s0` [m, m/s] at t = 0, for mean motion
/// `n_rad_s` [rad/s] (Morgan Eq. 4).
pub fn hcw_closed_form(n_rad_s: f64, s0: &[f64; 6], t_s: f64) -> [f64; 6] {
    let (n, t) = (n_rad_s, t_s);
    let (s, c) = math::sin_cos(n * t);
    let [x0, y0, z0, xd0, yd0, zd0] = *s0;
    [
        (4.0 - 3.0 * c) * x0 + s / n * xd0 + 2.0 * (1.0 - c) / n * yd0,
        (6.0 * s - 6.0 * n * t) * x0
            + y0
            + 2.0 * (c - 1.0) / n * xd0
            + (4.0 * s / n - 3.0 * t) * yd0,
        c * z0 + s / n * zd0,
        3.0 * n * s * x0 + c * xd0 + 2.0 * s * yd0,
        6.0 * n * (c - 1.0) * x0 - 2.0 * s * xd0 + (4.0 * c - 3.0) * yd0,
        -n * s * z0 + c * zd0,
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The closed form satisfies the ODE (its time derivative by central differences).
    #[test]
    fn closed_form_satisfies_the_ode() {
        let n = 1.1e-3;
        let s0 = [100.0, -250.0, 40.0, 0.01, -0.22, 0.03];
        let sys = Hcw {
            n_rad_s: n,
            n_deputies: 1,
        };
        for t in [0.0, 1000.0, 4321.0] {
            let dt = 0.01;
            let sp = hcw_closed_form(n, &s0, t + dt);
            let sm = hcw_closed_form(n, &s0, t - dt);
            let s = hcw_closed_form(n, &s0, t);
            let a = sys.acceleration(&s);
            let d = [s[3], s[4], s[5], a[0], a[1], a[2]];
            for k in 0..6 {
                let fd = (sp[k] - sm[k]) / (2.0 * dt);
                assert!(
                    (fd - d[k]).abs() < 1e-8 * (1.0 + d[k].abs()),
                    "{k}: {fd} vs {}",
                    d[k]
                );
            }
        }
        assert_eq!(hcw_closed_form(n, &s0, 0.0), s0);
    }
}
