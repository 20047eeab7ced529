//! The equations of the guidance laws.

use super::GuidanceLaw;
use crate::dynamics::{ChiefFrame, GravityField};
use crate::math;
use nalgebra::{Matrix3, Vector3};

/// The velocity change of a burn [m/s], in both conventions: the Euclidean norm, and the sum of
/// the absolute LVLH components (the convention that reproduces the paper's 0.9 / 1.1 /
/// 1.55 m/s).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DeltaV {
    /// The change of the LVLH velocity `[dx', dy', dz']` [m/s] (equal to the inertial change of
    /// an impulsive burn).
    pub vector_m_s: [f64; 3],
    /// `|dv|` [m/s].
    pub euclidean_m_s: f64,
    /// `|dx'| + |dy'| + |dz'|` [m/s].
    pub sum_abs_m_s: f64,
}

impl DeltaV {
    /// The burn from `before` to `after` [m/s].
    pub fn between(before: &[f64; 3], after: &[f64; 3]) -> Self {
        let d = [
            after[0] - before[0],
            after[1] - before[1],
            after[2] - before[2],
        ];
        DeltaV {
            vector_m_s: d,
            euclidean_m_s: math::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]),
            sum_abs_m_s: d[0].abs() + d[1].abs() + d[2].abs(),
        }
    }
}

/// The frame aligned with the J2 gravity gradient (Morgan Eqs. 24-28).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GradientFrame {
    /// grad U_J2 in LVLH [m/s^2] (Eq. 24).
    pub grad_m_s2: [f64; 3],
    /// alpha: rotation about z from LVLH to the intermediate frame [rad] (Eq. 25).
    pub alpha_rad: f64,
    /// beta: rotation about y' to the gradient-aligned frame [rad] (Eq. 26).
    pub beta_rad: f64,
    /// omega_z_rad_s'' = sqrt(|grad U_J2| / r) [rad/s] (Eq. 28).
    pub omega_z2_rad_s: f64,
}

/// The gradient frame of the chief (Eqs. 24-28).
pub fn gradient_frame(field: &GravityField, f: &ChiefFrame) -> GradientFrame {
    let r = f.x[0];
    let (si, ci, st, ct) = (f.sin_i, f.cos_i, f.sin_th, f.cos_th);
    let k_r4 = field.k_j2_m5_s2 / (r * r * r * r);
    let g = [
        field.mu_m3_s2 / (r * r) + k_r4 * (1.0 - 3.0 * si * si * st * st),
        k_r4 * si * si * 2.0 * st * ct,
        k_r4 * 2.0 * si * ci * st,
    ];
    let norm = math::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
    GradientFrame {
        grad_m_s2: g,
        alpha_rad: math::atan(g[1] / g[0]),
        beta_rad: math::atan(g[2] / math::sqrt(g[0] * g[0] + g[1] * g[1])),
        omega_z2_rad_s: math::sqrt(norm / r),
    }
}

/// The rotation LVLH -> gradient frame `R = R_beta R_alpha` (Eqs. 29-30).
fn gradient_rotation(gf: &GradientFrame) -> Matrix3<f64> {
    let (sa, ca) = math::sin_cos(gf.alpha_rad);
    let (sb, cb) = math::sin_cos(gf.beta_rad);
    let r_alpha = Matrix3::new(ca, sa, 0.0, -sa, ca, 0.0, 0.0, 0.0, 1.0);
    let r_beta = Matrix3::new(cb, 0.0, sb, 0.0, 1.0, 0.0, -sb, 0.0, cb);
    r_beta * r_alpha
}

/// The matrix of Eq. 22 for rate `w` and `tan(theta_0)`: `l' = M l`.
fn concentric_crosstrack_matrix(w: f64, tan_th: f64) -> Matrix3<f64> {
    Matrix3::new(0.0, 0.5 * w, 0.0, -2.0 * w, 0.0, 0.0, 0.0, 0.0, -w * tan_th)
}

/// The linear (HCW-type) relative velocity of a law at LVLH position `p` [m] -> [m/s]: Eq. 5,
/// 14, 22 or 34 itself, or the linear part of an energy law (Eqs. 13, 17, 41). `None` gives
/// zero. `tan(theta0)` of Eqs. 22 and 34 is limited to `+-tan_theta0_limit`.
pub fn linear_velocity(
    law: GuidanceLaw,
    field: &GravityField,
    f: &ChiefFrame,
    p: &[f64; 3],
    tan_theta0_limit: f64,
) -> [f64; 3] {
    // `f64::clamp`'s arithmetic without its assertion (a NaN limit leaves tan(theta0) as is).
    let mut tan_th = f.sin_th / f.cos_th;
    if tan_th < -tan_theta0_limit {
        tan_th = -tan_theta0_limit;
    }
    if tan_th > tan_theta0_limit {
        tan_th = tan_theta0_limit;
    }
    let r = f.x[0];
    let n = math::sqrt(field.mu_m3_s2 / (r * r * r));
    let [x, y, z] = *p;
    match law {
        GuidanceLaw::None => [0.0; 3],
        GuidanceLaw::HcwPeriodMatching | GuidanceLaw::EnergyPeriodMatching => {
            [0.0, -2.0 * n * x, 0.0]
        }
        GuidanceLaw::HcwConcentricPro | GuidanceLaw::EnergyConcentricPro => {
            [0.5 * n * y, -2.0 * n * x, 0.0]
        }
        GuidanceLaw::HcwConcentricProCrosstrack => [0.5 * n * y, -2.0 * n * x, -n * z * tan_th],
        GuidanceLaw::J2GradientConcentricPro | GuidanceLaw::J2EnergyMatching => {
            let gf = gradient_frame(field, f);
            let rot = gradient_rotation(&gf);
            let m = concentric_crosstrack_matrix(gf.omega_z2_rad_s, tan_th);
            // Eq. 33 applied to Eq. 32: l' = R^T M R l (Eq. 34).
            let v = rot.transpose() * m * rot * Vector3::new(x, y, z);
            [v.x, v.y, v.z]
        }
    }
}

/// The energy law's inertial-velocity scaling (Eqs. 9-12, 15, 35-40): the linear relative
/// velocity `v_lin` becomes the inertial velocity `V_L = V + v_lin + w x l`, is scaled to the
/// speed `|V_r|` that gives the deputy the chief's energy `|V|^2/2 + U(r)` in `energy_field`,
/// and is turned back into a relative velocity. Returns `None` if no real speed matches (the
/// deputy sits above the chief's energy, impossible for realistic swarms).
fn energy_matched(
    energy_field: &GravityField,
    f: &ChiefFrame,
    p: &[f64; 3],
    v_lin: [f64; 3],
    omega_x_rad_s: f64,
) -> Option<[f64; 3]> {
    let [r, vx, h, ..] = f.x;
    let [x, y, z] = *p;
    let (wx, wz) = (omega_x_rad_s, f.omega_z_rad_s);
    let v_chief = [vx, h / r, 0.0];
    // w x l with w = (wx, 0, wz) (Eq. 7).
    let wl = [-wz * y, wz * x - wx * z, wx * y];
    let v_lin_inertial = [
        v_chief[0] + v_lin[0] + wl[0],
        v_chief[1] + v_lin[1] + wl[1],
        v_chief[2] + v_lin[2] + wl[2],
    ];
    let u_chief = energy_field.potential(r, r * f.z_hat[0]);
    let rx = r + x;
    let rj = math::sqrt(rx * rx + y * y + z * z);
    let zj = rx * f.z_hat[0] + y * f.z_hat[1] + z * f.z_hat[2];
    let u_deputy = energy_field.potential(rj, zj);
    let v2 = v_chief[0] * v_chief[0] + v_chief[1] * v_chief[1];
    let vr2 = v2 + 2.0 * (u_chief - u_deputy);
    // NaN or non-positive: no real matching speed.
    if vr2.is_nan() || vr2 <= 0.0 {
        return None;
    }
    let vl = math::sqrt(
        math::powi(v_lin_inertial[0], 2)
            + math::powi(v_lin_inertial[1], 2)
            + math::powi(v_lin_inertial[2], 2),
    );
    let ratio = math::sqrt(vr2) / vl;
    Some([
        ratio * v_lin_inertial[0] - v_chief[0] - wl[0],
        ratio * v_lin_inertial[1] - v_chief[1] - wl[1],
        ratio * v_lin_inertial[2] - v_chief[2] - wl[2],
    ])
}

/// The frame rotation the Keplerian energy laws (Eqs. 13 and 17) use to turn relative
/// velocities into inertial ones.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum KeplerianEnergyFrame {
    /// `omega_x_rad_s = 0` in Eqs. 7, 11 and 16, as the paper prints them ("in the Keplerian dynamics,
    /// omega_x_rad_s = 0"): under J2 the deputy's energy then differs from the chief's by
    /// `V . (w_x x l)`, and the swarm drifts as with the linear laws (the paper's Tables).
    #[default]
    Paper,
    /// The LVLH frame's actual `omega_x_rad_s` (Eq. 61): the deputy's Keplerian energy equals the
    /// chief's exactly, in the J2 simulation too, and the J2 drift of Eqs. 13 and 17 falls by
    /// about a third (docs/REPRODUCTION.md).
    Actual,
}

/// Options of the guidance laws.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct GuidanceOptions {
    /// Frame rotation of Eqs. 13 and 17.
    pub keplerian_energy_frame: KeplerianEnergyFrame,
    /// Largest |tan(theta0)| used by Eqs. 22, 34 and 41; the paper recommends 1 when burning
    /// away from the equator (Section IV.A). Infinity (the default) uses tan(theta0) as it is.
    pub tan_theta0_limit: f64,
}

impl Default for GuidanceOptions {
    fn default() -> Self {
        GuidanceOptions {
            keplerian_energy_frame: KeplerianEnergyFrame::Paper,
            tan_theta0_limit: f64::INFINITY,
        }
    }
}

/// The deputy's LVLH velocity right after the burn of `law` [m/s], at LVLH position `p` [m]
/// with velocity `v_before` [m/s], for a chief in frame state `f` and the model's gravity
/// `field` (the J2 energy of Eq. 41 uses `field`; Eqs. 13 and 17 use its point mass only, with
/// the frame rotation `frame`). Returns `None` when an energy law has no real solution, or when
/// the velocity or its change from `v_before` ([`DeltaV::between`]) is not finite.
///
/// ```
/// use swarm_model::dynamics::{ChiefDynamics, Gravity, GravityField};
/// use swarm_model::frames::{elements_to_hybrid, ClassicalElements};
/// use swarm_model::guidance::{burn_velocity, GuidanceLaw, GuidanceOptions};
///
/// let field = GravityField::earth(Gravity::Kepler);
/// let circular = ClassicalElements {
///     a_m: 7_000_000.0,
///     e: 0.0,
///     inc_rad: 0.5,
///     raan_rad: 0.0,
///     argp_rad: 0.0,
///     nu_rad: 0.0,
/// };
/// let x = elements_to_hybrid(&circular, field.mu_m3_s2);
/// let chief = ChiefDynamics { field, drag: None }.frame(&x).unwrap();
/// // HCW period matching (Eq. 5): y' = -2 n x, the other components unchanged.
/// let v = burn_velocity(
///     GuidanceLaw::HcwPeriodMatching,
///     &field,
///     &chief,
///     &[100.0, 0.0, 0.0],
///     &[0.01, 0.0, 0.02],
///     &GuidanceOptions::default(),
/// )
/// .unwrap();
/// let n_rad_s = (field.mu_m3_s2 / 7_000_000f64.powi(3)).sqrt();
/// assert!((v[1] + 2.0 * n_rad_s * 100.0).abs() < 1e-12);
/// ```
pub fn burn_velocity(
    law: GuidanceLaw,
    field: &GravityField,
    f: &ChiefFrame,
    p: &[f64; 3],
    v_before: &[f64; 3],
    opts: &GuidanceOptions,
) -> Option<[f64; 3]> {
    let v = burn_velocity_unchecked(law, field, f, p, v_before, opts)?;
    // A finite velocity whose change from `v_before` overflows is no finite burn either (the
    // fuzzer's v_before = [0, 0, 1e155] m/s gave |dv| = inf).
    let finite =
        v.iter().all(|c| c.is_finite()) && DeltaV::between(v_before, &v).euclidean_m_s.is_finite();
    finite.then_some(v)
}

fn burn_velocity_unchecked(
    law: GuidanceLaw,
    field: &GravityField,
    f: &ChiefFrame,
    p: &[f64; 3],
    v_before: &[f64; 3],
    opts: &GuidanceOptions,
) -> Option<[f64; 3]> {
    let v_lin = linear_velocity(law, field, f, p, opts.tan_theta0_limit);
    match law {
        GuidanceLaw::None => Some(*v_before),
        GuidanceLaw::HcwPeriodMatching
        | GuidanceLaw::HcwConcentricPro
        | GuidanceLaw::HcwConcentricProCrosstrack
        | GuidanceLaw::J2GradientConcentricPro => Some(v_lin),
        GuidanceLaw::EnergyPeriodMatching | GuidanceLaw::EnergyConcentricPro => {
            let kepler = GravityField {
                mu_m3_s2: field.mu_m3_s2,
                k_j2_m5_s2: 0.0,
            };
            let omega_x_rad_s = match opts.keplerian_energy_frame {
                KeplerianEnergyFrame::Paper => 0.0,
                KeplerianEnergyFrame::Actual => f.omega_x_rad_s,
            };
            energy_matched(&kepler, f, p, v_lin, omega_x_rad_s)
        }
        GuidanceLaw::J2EnergyMatching => energy_matched(field, f, p, v_lin, f.omega_x_rad_s),
    }
}
