//! Navigation and actuator errors, Gaussian and seeded.
//!
//! - **Navigation**: the controller sees the deputy's relative state plus independent
//!   `N(0, sigma_p)` on each position component [m] and `N(0, sigma_v)` on each velocity
//!   component [m/s], drawn anew at every measurement.
//! - **Actuator**: a commanded impulse `dv` is applied as `(1 + sigma_m e) R dv`, with `e` a
//!   standard normal (a proportional magnitude error) and `R` a rotation about an axis
//!   perpendicular to `dv` by the angle `|w_perp|`, `w ~ N(0, sigma_d^2 I)` [rad] projected
//!   perpendicular to `dv` (a pointing error; its mean size is `sigma_d sqrt(pi/2)`).
//!
//! The generator is ChaCha20 (`rand_chacha`), seeded with `seed_from_u64(seed)` and one
//! stream per deputy (`set_stream(deputy)`), normal variates from `rand_distr::StandardNormal`,
//! as in [`crate::deploy`]. Every measurement draws 6 variates and every impulse 4, whether or
//! not they are used (a zero impulse, zero sigmas), so the same seed gives the same error
//! sequence to every reference and every case of a deputy: the comparisons are paired.

use rand::SeedableRng;
use rand_chacha::ChaCha20Rng;
use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};

/// Navigation and actuator error sizes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ErrorModel {
    /// Standard deviation of each measured position component [m].
    pub navigation_position_sigma_m: f64,
    /// Standard deviation of each measured velocity component [m/s].
    pub navigation_velocity_sigma_m_s: f64,
    /// Standard deviation of the relative magnitude error of an impulse [-].
    pub actuator_magnitude_sigma: f64,
    /// Standard deviation of each component of the pointing-error rotation vector [rad].
    pub actuator_direction_sigma_rad: f64,
}

/// One deputy's stream of errors.
#[derive(Clone, Debug)]
pub struct ErrorStream {
    rng: ChaCha20Rng,
}

impl ErrorStream {
    /// The stream of deputy `deputy` for `seed`.
    pub fn new(seed: u64, deputy: u64) -> Self {
        let mut rng = ChaCha20Rng::seed_from_u64(seed);
        rng.set_stream(deputy);
        ErrorStream { rng }
    }

    fn normal(&mut self) -> f64 {
        StandardNormal.sample(&mut self.rng)
    }

    /// The measured state: `state` [m, m/s] plus navigation errors.
    pub fn measure(&mut self, m: &ErrorModel, state: &[f64; 6]) -> [f64; 6] {
        let mut out = *state;
        for (i, v) in out.iter_mut().enumerate() {
            let sigma = if i < 3 {
                m.navigation_position_sigma_m
            } else {
                m.navigation_velocity_sigma_m_s
            };
            *v += sigma * self.normal();
        }
        out
    }

    /// The applied impulse for the commanded `dv` [m/s].
    pub fn actuate(&mut self, m: &ErrorModel, dv: &[f64; 3]) -> [f64; 3] {
        let scale = 1.0 + m.actuator_magnitude_sigma * self.normal();
        let w: [f64; 3] = std::array::from_fn(|_| m.actuator_direction_sigma_rad * self.normal());
        let norm = (dv[0] * dv[0] + dv[1] * dv[1] + dv[2] * dv[2]).sqrt();
        if norm == 0.0 {
            return [0.0; 3];
        }
        let d = dv.map(|c| c / norm);
        let wd = w[0] * d[0] + w[1] * d[1] + w[2] * d[2];
        let wp: [f64; 3] = std::array::from_fn(|i| w[i] - wd * d[i]);
        let angle = (wp[0] * wp[0] + wp[1] * wp[1] + wp[2] * wp[2]).sqrt();
        let rotated = if angle > 0.0 {
            // Rodrigues with the axis k = wp / |wp| perpendicular to dv:
            // R dv = dv cos(a) + (k x dv) sin(a).
            let k = wp.map(|c| c / angle);
            let kxd = [
                k[1] * dv[2] - k[2] * dv[1],
                k[2] * dv[0] - k[0] * dv[2],
                k[0] * dv[1] - k[1] * dv[0],
            ];
            let (s, c) = angle.sin_cos();
            std::array::from_fn(|i| dv[i] * c + kxd[i] * s)
        } else {
            *dv
        };
        rotated.map(|v| v * scale)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn model() -> ErrorModel {
        ErrorModel {
            navigation_position_sigma_m: 0.1,
            navigation_velocity_sigma_m_s: 1e-4,
            actuator_magnitude_sigma: 0.02,
            actuator_direction_sigma_rad: 0.01,
        }
    }

    /// Same seed and deputy, same errors; another deputy, other errors; the statistics match
    /// the sigmas (20000 draws: 3 % on the standard deviations).
    #[test]
    fn streams_are_reproducible_and_have_the_stated_statistics() {
        let m = model();
        let (mut a, mut b, mut c) = (
            ErrorStream::new(7, 0),
            ErrorStream::new(7, 0),
            ErrorStream::new(7, 1),
        );
        let s = [1.0, 2.0, 3.0, 0.1, 0.2, 0.3];
        assert_eq!(a.measure(&m, &s), b.measure(&m, &s));
        assert_ne!(a.measure(&m, &s), c.measure(&m, &s));
        let n = 20_000;
        let (mut sp, mut sv, mut smag, mut sang) = (0.0, 0.0, 0.0, 0.0);
        let dv = [1e-3, -2e-3, 0.5e-3];
        let dvn = (1e-6f64 + 4e-6 + 0.25e-6).sqrt();
        for _ in 0..n {
            let y = a.measure(&m, &s);
            sp += (y[0] - s[0]).powi(2);
            sv += (y[4] - s[4]).powi(2);
            let out = a.actuate(&m, &dv);
            let on = (out[0] * out[0] + out[1] * out[1] + out[2] * out[2]).sqrt();
            smag += (on / dvn - 1.0).powi(2);
            let cos = (out[0] * dv[0] + out[1] * dv[1] + out[2] * dv[2]) / (on * dvn);
            sang += cos.clamp(-1.0, 1.0).acos().powi(2);
        }
        let nf = n as f64;
        assert!(((sp / nf).sqrt() / 0.1 - 1.0).abs() < 0.03);
        assert!(((sv / nf).sqrt() / 1e-4 - 1.0).abs() < 0.03);
        assert!(((smag / nf).sqrt() / 0.02 - 1.0).abs() < 0.03);
        // The pointing angle is Rayleigh(sigma): E[angle^2] = 2 sigma^2.
        assert!(((sang / nf / 2.0).sqrt() / 0.01 - 1.0).abs() < 0.03);
    }

    /// Zero sigmas change nothing; a zero impulse stays zero.
    #[test]
    fn zero_errors_are_exact() {
        let m = ErrorModel::default();
        let mut a = ErrorStream::new(1, 3);
        let s = [1.0, 2.0, 3.0, 0.1, 0.2, 0.3];
        assert_eq!(a.measure(&m, &s), s);
        assert_eq!(a.actuate(&m, &[1e-3, 0.0, -2e-3]), [1e-3, 0.0, -2e-3]);
        assert_eq!(a.actuate(&model(), &[0.0; 3]), [0.0; 3]);
    }
}
