//! The chief quantities every control law of Vadali et al. uses: `n0`, `M0'`, `omega0'`, `k`,
//! `i0` and the chief's mean argument of latitude `lambda0(t)`.

use crate::formation::{k_rad_s, secular_rates, J2Model, OrbitElements};

/// The chief's mean-element rates and angles (circular reference orbit).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ChiefRates {
    /// Mean semi-major axis a0 [m].
    pub a0_m: f64,
    /// Mean inclination i0 [rad].
    pub inc0_rad: f64,
    /// Two-body mean motion n0 = sqrt(mu/a0^3) [rad/s].
    pub n0_rad_s: f64,
    /// Secular mean-anomaly rate M0' [rad/s].
    pub m_dot_rad_s: f64,
    /// Secular perigee rate omega0' [rad/s].
    pub argp_dot_rad_s: f64,
    /// Secular node rate Omega0' [rad/s].
    pub raan_dot_rad_s: f64,
    /// k of Eq. 35 [rad/s] (negative).
    pub k_rad_s: f64,
    /// The chief's mean argument of latitude at t = 0, lambda0(0) [rad].
    pub lambda0_rad: f64,
}

impl ChiefRates {
    /// From the chief's mean elements at t = 0.
    pub fn from_mean(chief: &OrbitElements, model: &J2Model) -> Self {
        let r = secular_rates(chief, model);
        ChiefRates {
            a0_m: chief.a_m,
            inc0_rad: chief.inc_rad,
            n0_rad_s: r.n_rad_s,
            m_dot_rad_s: r.mean_anomaly_rad_s,
            argp_dot_rad_s: r.argp_rad_s,
            raan_dot_rad_s: r.raan_rad_s,
            k_rad_s: k_rad_s(chief.a_m, model),
            lambda0_rad: chief.mean_argument_of_latitude_rad(),
        }
    }

    /// `k sin^2 i0` [rad/s], the recurring J2 coefficient of Eqs. 38-71.
    pub fn k_sin2_rad_s(&self) -> f64 {
        self.k_rad_s * self.inc0_rad.sin().powi(2)
    }

    /// The chief's mean argument of latitude `lambda0(t) = lambda0(0) + (M0' + omega0') t` [rad].
    pub fn lambda0_at_rad(&self, t_s: f64) -> f64 {
        self.lambda0_rad + (self.m_dot_rad_s + self.argp_dot_rad_s) * t_s
    }
}
