//! Secular J2 rates of the mean elements (first order; Brouwer, Vadali et al. ref. [38]) and the
//! constant `k` of Vadali et al. Eq. 35.
//!
//! With `p = a (1 - e^2)`, `eta = sqrt(1 - e^2)` and the two-body mean motion `n = sqrt(mu/a^3)`:
//! - `Omega' = -3/2 J2 (R_e/p)^2 n cos i`,
//! - `omega' = 3/4 J2 (R_e/p)^2 n (5 cos^2 i - 1)`,
//! - `M' = n + 3/4 J2 (R_e/p)^2 n eta (3 cos^2 i - 1)`.
//!
//! For a circular orbit `omega' = -k (2 - 5/2 sin^2 i)` (Eq. 33) and `Omega' = k cos i`, so
//! `dOmega'/di = -k sin i` (Eq. 34), with `k = -3/2 J2 (R_e/a)^2 n` (Eq. 35).

use super::brouwer::J2Model;
use super::elements::OrbitElements;

/// Secular rates of the mean elements [rad/s].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SecularRates {
    /// Two-body mean motion n [rad/s].
    pub n_rad_s: f64,
    /// Node rate Omega' [rad/s].
    pub raan_rad_s: f64,
    /// Perigee rate omega' [rad/s].
    pub argp_rad_s: f64,
    /// Mean-anomaly rate M' [rad/s] (the anomalistic mean motion).
    pub mean_anomaly_rad_s: f64,
}

impl SecularRates {
    /// The rate of the mean argument of latitude `lambda' = M' + omega'` [rad/s].
    pub fn lambda_rad_s(&self) -> f64 {
        self.mean_anomaly_rad_s + self.argp_rad_s
    }

    /// Propagates mean elements by `dt_s` [s] along the secular rates (a, e, i constant).
    pub fn propagate(&self, mean: &OrbitElements, dt_s: f64) -> OrbitElements {
        OrbitElements {
            raan_rad: mean.raan_rad + self.raan_rad_s * dt_s,
            argp_rad: mean.argp_rad + self.argp_rad_s * dt_s,
            mean_anomaly_rad: mean.mean_anomaly_rad + self.mean_anomaly_rad_s * dt_s,
            ..*mean
        }
    }
}

/// The first-order secular J2 rates of mean elements `mean`.
pub fn secular_rates(mean: &OrbitElements, model: &J2Model) -> SecularRates {
    let a = mean.a_m;
    let eta2 = 1.0 - mean.e * mean.e;
    let p = a * eta2;
    let n = model.mean_motion_rad_s(a);
    let q = 0.75 * model.j2 * (model.radius_m / p).powi(2) * n;
    let c = mean.inc_rad.cos();
    SecularRates {
        n_rad_s: n,
        raan_rad_s: -2.0 * q * c,
        argp_rad_s: q * (5.0 * c * c - 1.0),
        mean_anomaly_rad_s: n + q * eta2.sqrt() * (3.0 * c * c - 1.0),
    }
}

/// `k = -3/2 J2 (R_e/a)^2 n0` [rad/s] (Vadali et al. Eq. 35), negative for the Earth; `n0` is
/// the chief's two-body mean motion.
pub fn k_rad_s(a_m: f64, model: &J2Model) -> f64 {
    -1.5 * model.j2 * (model.radius_m / a_m).powi(2) * model.mean_motion_rad_s(a_m)
}

/// The perigee rate of a circular orbit, `omega'_0 = -k (2 - 5/2 sin^2 i0)` (Eq. 33) [rad/s].
pub fn argp_rate_eq33_rad_s(a_m: f64, inc_rad: f64, model: &J2Model) -> f64 {
    -k_rad_s(a_m, model) * (2.0 - 2.5 * inc_rad.sin().powi(2))
}

/// The differential node rate `dOmega' = -k sin i0 di` (Eq. 34) [rad/s] for an inclination
/// difference `di_rad` [rad].
pub fn differential_raan_rate_eq34_rad_s(
    a_m: f64,
    inc_rad: f64,
    di_rad: f64,
    model: &J2Model,
) -> f64 {
    -k_rad_s(a_m, model) * inc_rad.sin() * di_rad
}

#[cfg(test)]
mod tests {
    use super::*;

    fn circular(inc_deg: f64) -> OrbitElements {
        OrbitElements::circular(7.1e6, inc_deg.to_radians())
    }

    /// Eqs. 33-35 are the circular-orbit forms of the secular rates.
    #[test]
    fn eqs_33_to_35_are_the_circular_rates() {
        // Round-off of rates ~1e-6 rad/s.
        const RATE_RAD_S: f64 = 1e-20;
        let m = J2Model::EARTH;
        for inc in [20.0, 49.11, 70.0, 98.0] {
            let el = circular(inc);
            let r = secular_rates(&el, &m);
            let i = el.inc_rad;
            assert!((r.argp_rad_s - argp_rate_eq33_rad_s(el.a_m, i, &m)).abs() < RATE_RAD_S);
            assert!((r.raan_rad_s - k_rad_s(el.a_m, &m) * i.cos()).abs() < RATE_RAD_S);
            // Eq. 34 is the derivative of Omega' with respect to i (central difference).
            let h: f64 = 1e-6;
            let up = secular_rates(&circular(inc + h.to_degrees()), &m).raan_rad_s;
            let dn = secular_rates(&circular(inc - h.to_degrees()), &m).raan_rad_s;
            let fd = (up - dn) / (2.0 * h);
            let eq34 = differential_raan_rate_eq34_rad_s(el.a_m, i, 1.0, &m);
            // Central-difference truncation, relative (h^2 ~ 1e-12) and round-off ~1e-10.
            assert!((fd - eq34).abs() < 1e-8 * eq34.abs().max(1e-9));
        }
    }

    /// The node regresses for prograde orbits, and the sun-synchronous inclination of a
    /// 7100 km orbit (98.2 deg) gives 360 deg per 365.2422 days.
    #[test]
    fn node_rate_matches_sun_synchronous_inclination() {
        let m = J2Model::EARTH;
        let target = 360f64.to_radians() / (365.2422 * 86400.0);
        // Bisection on i in (90, 120) deg.
        let (mut lo, mut hi) = (90.0, 120.0);
        for _ in 0..60 {
            let mid: f64 = 0.5 * (lo + hi);
            if secular_rates(&circular(mid), &m).raan_rad_s < target {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        // Textbook value for a = 7100 km (altitude 722 km): 98.27 deg (Vallado Fig. 11-16
        // reads 98.2-98.3); 0.05 deg covers the chart reading.
        assert!((lo - 98.27).abs() < 0.05, "sun-synchronous i = {lo}");
        assert!(secular_rates(&circular(49.11), &m).raan_rad_s < 0.0);
    }
}
