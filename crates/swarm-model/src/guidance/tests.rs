use super::*;
use crate::constants::{MU_EARTH_M3_S2, R_EARTH_M};
use crate::dynamics::{ChiefDynamics, ChiefFrame, Gravity, GravityField};
use crate::frames::{elements_to_hybrid, ClassicalElements};

fn frame(gravity: Gravity, e: f64, argl_deg: f64) -> (GravityField, ChiefFrame) {
    let field = GravityField::earth(gravity);
    let x = elements_to_hybrid(
        &ClassicalElements {
            a_m: R_EARTH_M + 500e3,
            e,
            inc_rad: 45f64.to_radians(),
            raan_rad: 0.3,
            argp_rad: 0.0,
            nu_rad: argl_deg.to_radians(),
        },
        MU_EARTH_M3_S2,
    );
    let f = ChiefDynamics { field, drag: None }.frame(&x).unwrap();
    (field, f)
}

const POSITIONS: [[f64; 3]; 4] = [
    [120.0, -340.0, 75.0],
    [-800.0, 150.0, -420.0],
    [15.0, 900.0, 600.0],
    [-1.0, -2.0, 3.0],
];

use super::energy::{chief_energy_m2_s2 as chief_energy, deputy_energy_m2_s2 as deputy_energy};

#[test]
fn names_and_aliases_round_trip() {
    for law in GuidanceLaw::ALL {
        assert_eq!(law.name().parse::<GuidanceLaw>().unwrap(), law);
        if let Some(a) = law.equation_alias() {
            assert_eq!(a.parse::<GuidanceLaw>().unwrap(), law);
        }
    }
    assert_eq!(
        " J2-Energy Matching ".parse::<GuidanceLaw>().unwrap(),
        GuidanceLaw::J2EnergyMatching
    );
    assert_eq!(
        "EQ14".parse::<GuidanceLaw>(),
        Ok(GuidanceLaw::HcwConcentricPro)
    );
    let e = "eq99".parse::<GuidanceLaw>().unwrap_err().to_string();
    assert!(e.contains("j2_energy_matching (eq41)"), "{e}");
    // The list of allowed names is every law with its alias, in the paper's order.
    let listed: Vec<String> = GuidanceLaw::ALL
        .iter()
        .map(|l| match l.equation_alias() {
            Some(a) => format!("{} ({a})", l.name()),
            None => l.name().to_string(),
        })
        .collect();
    assert_eq!(GuidanceLaw::ALLOWED_NAMES, listed.join(", "));
}

/// Eq. 5 zeroes the secular term of y(t) in Eq. 4 (`-6 n x0 - 3 y0'`); Eq. 14 also zeroes the
/// constant offsets of x(t) (`4 x0 + 2 y0'/n`) and y(t) (`y0 - 2 x0'/n`).
#[test]
fn hcw_laws_satisfy_the_closed_form_conditions() {
    let (field, f) = frame(Gravity::J2, 0.0, 45.0);
    let n = (field.mu_m3_s2 / f.x[0].powi(3)).sqrt();
    for p in POSITIONS {
        let v5 = burn_velocity(
            GuidanceLaw::HcwPeriodMatching,
            &field,
            &f,
            &p,
            &[0.0; 3],
            &GuidanceOptions::default(),
        )
        .unwrap();
        assert!((-6.0 * n * p[0] - 3.0 * v5[1]).abs() < 1e-15);
        assert_eq!([v5[0], v5[2]], [0.0, 0.0]);
        let v14 = burn_velocity(
            GuidanceLaw::HcwConcentricPro,
            &field,
            &f,
            &p,
            &[0.0; 3],
            &GuidanceOptions::default(),
        )
        .unwrap();
        assert!((-6.0 * n * p[0] - 3.0 * v14[1]).abs() < 1e-15);
        assert!((4.0 * p[0] + 2.0 * v14[1] / n).abs() < 1e-10);
        assert!((p[1] - 2.0 * v14[0] / n).abs() < 1e-10);
        assert_eq!(v14[2], 0.0);
        // Eq. 22: z(t) = B cos(theta(t)) needs z0' = -n z0 tan(theta0) (Eqs. 20-21).
        let v22 = burn_velocity(
            GuidanceLaw::HcwConcentricProCrosstrack,
            &field,
            &f,
            &p,
            &[0.0; 3],
            &GuidanceOptions::default(),
        )
        .unwrap();
        assert_eq!(&v22[..2], &v14[..2]);
        assert!((v22[2] + n * p[2] * f.sin_th / f.cos_th).abs() < 1e-15);
    }
}

/// Eqs. 13 and 17 give the deputy the chief's Keplerian energy and Eq. 41 its J2 energy, to
/// rounding: |E| ~ 2.9e7 m^2/s^2, so 1e-7 m^2/s^2 is a few units of the last place. The energy
/// is evaluated with the deputy's inertial velocity of Eq. 7 in the frame the law assumes: the
/// actual frame rotation for Eq. 41 and for Eqs. 13/17 with `Actual`, `omega_x_rad_s = 0` for
/// Eqs. 13/17 as printed (`Paper`; with a Keplerian chief the two coincide).
#[test]
fn energy_laws_match_the_chiefs_energy() {
    const ENERGY_TOL_M2_S2: f64 = 1e-7;
    let cases = [
        (Gravity::Kepler, 0.0, 45.0),
        (Gravity::J2, 0.0, 45.0),
        (Gravity::J2, 0.01, 120.0),
    ];
    for (gravity, e, th) in cases {
        let (field, f) = frame(gravity, e, th);
        let kepler = GravityField {
            mu_m3_s2: field.mu_m3_s2,
            k_j2_m5_s2: 0.0,
        };
        let mut paper_frame = f;
        paper_frame.omega_x_rad_s = 0.0;
        for p in POSITIONS {
            for law in [
                GuidanceLaw::EnergyPeriodMatching,
                GuidanceLaw::EnergyConcentricPro,
            ] {
                let actual = &GuidanceOptions {
                    keplerian_energy_frame: KeplerianEnergyFrame::Actual,
                    ..Default::default()
                };
                let v = burn_velocity(law, &field, &f, &p, &[0.0; 3], actual).unwrap();
                let d = deputy_energy(&kepler, &f, &p, &v) - chief_energy(&kepler, &f);
                assert!(d.abs() < ENERGY_TOL_M2_S2, "{law} (actual frame): {d}");
                let paper = &GuidanceOptions::default();
                let v = burn_velocity(law, &field, &f, &p, &[0.0; 3], paper).unwrap();
                let d = deputy_energy(&kepler, &paper_frame, &p, &v) - chief_energy(&kepler, &f);
                assert!(d.abs() < ENERGY_TOL_M2_S2, "{law} (paper frame): {d}");
            }
            let law = GuidanceLaw::J2EnergyMatching;
            let v =
                burn_velocity(law, &field, &f, &p, &[0.0; 3], &GuidanceOptions::default()).unwrap();
            let d = deputy_energy(&field, &f, &p, &v) - chief_energy(&field, &f);
            assert!(d.abs() < ENERGY_TOL_M2_S2, "eq41: {d}");
        }
    }
}

/// Under J2 the printed Eqs. 13/17 miss the chief's true energy by `V . (w_x x l)`, of order
/// 1e-2 m^2/s^2 for a few hundred metres of cross-track offset; the actual-frame form does not.
#[test]
fn printed_keplerian_energy_laws_ignore_omega_x() {
    let (field, f) = frame(Gravity::J2, 0.0, 45.0);
    let kepler = GravityField {
        mu_m3_s2: field.mu_m3_s2,
        k_j2_m5_s2: 0.0,
    };
    let p = POSITIONS[1];
    let law = GuidanceLaw::EnergyConcentricPro;
    let v = burn_velocity(law, &field, &f, &p, &[0.0; 3], &GuidanceOptions::default()).unwrap();
    let d = deputy_energy(&kepler, &f, &p, &v) - chief_energy(&kepler, &f);
    assert!(d.abs() > 1e-3, "{d}");
}

/// The energy laws keep the direction of their linear velocity in the inertial frame and stay
/// close to it in the relative frame (a correction of order |l| / r of the linear velocity).
#[test]
fn energy_laws_are_small_corrections_of_their_linear_laws() {
    let (field, f) = frame(Gravity::J2, 0.0, 45.0);
    for p in POSITIONS {
        let pairs = [
            (
                GuidanceLaw::EnergyPeriodMatching,
                GuidanceLaw::HcwPeriodMatching,
            ),
            (
                GuidanceLaw::EnergyConcentricPro,
                GuidanceLaw::HcwConcentricPro,
            ),
            (
                GuidanceLaw::J2EnergyMatching,
                GuidanceLaw::J2GradientConcentricPro,
            ),
        ];
        for (energy, linear) in pairs {
            let a = burn_velocity(
                energy,
                &field,
                &f,
                &p,
                &[0.0; 3],
                &GuidanceOptions::default(),
            )
            .unwrap();
            let b = burn_velocity(
                linear,
                &field,
                &f,
                &p,
                &[0.0; 3],
                &GuidanceOptions::default(),
            )
            .unwrap();
            let d = ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt();
            let l = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
            assert!(d < 0.02 * (1.0 + l * 1e-3), "{energy}: {d} m/s");
        }
    }
}

/// Eq. 34 reduces to Eq. 22 as J2 -> 0: exactly with k_J2 = 0, and linearly in k_J2.
#[test]
fn eq34_reduces_to_eq22_without_j2() {
    let (field, f) = frame(Gravity::J2, 0.0, 45.0);
    let p = POSITIONS[1];
    let e22 = linear_velocity(
        GuidanceLaw::HcwConcentricProCrosstrack,
        &field,
        &f,
        &p,
        f64::INFINITY,
    );
    let kepler = GravityField {
        mu_m3_s2: field.mu_m3_s2,
        k_j2_m5_s2: 0.0,
    };
    let e34_0 = linear_velocity(
        GuidanceLaw::J2GradientConcentricPro,
        &kepler,
        &f,
        &p,
        f64::INFINITY,
    );
    for k in 0..3 {
        assert!((e34_0[k] - e22[k]).abs() < 1e-15, "{k}");
    }
    let gap = |scale: f64| {
        let g = GravityField {
            mu_m3_s2: field.mu_m3_s2,
            k_j2_m5_s2: field.k_j2_m5_s2 * scale,
        };
        let v = linear_velocity(
            GuidanceLaw::J2GradientConcentricPro,
            &g,
            &f,
            &p,
            f64::INFINITY,
        );
        (0..3).map(|k| (v[k] - e22[k]).abs()).fold(0.0, f64::max)
    };
    let full = gap(1.0);
    assert!(full > 1e-5, "J2 should change Eq. 34 measurably: {full}");
    for scale in [0.1, 0.01, 0.001] {
        // First order in k_J2: the gap shrinks with the scale, within 10 %.
        let ratio = gap(scale) / (full * scale);
        assert!((ratio - 1.0).abs() < 0.1, "scale {scale}: ratio {ratio}");
    }
}

/// The composition R^T M'' R used for Eq. 34 equals the paper's printed matrix of Eq. 34.
#[test]
fn eq34_matches_the_printed_matrix() {
    let (field, f) = frame(Gravity::J2, 0.0, 30.0);
    let gf = gradient_frame(&field, &f);
    let (sa, ca) = gf.alpha_rad.sin_cos();
    let (sb, cb) = gf.beta_rad.sin_cos();
    let t = f.sin_th / f.cos_th;
    let w = gf.omega_z2_rad_s;
    let m = [
        [
            1.5 * ca * sa * cb - ca * ca * sb * sb * t,
            0.5 * ca * ca * cb + 2.0 * sa * sa * cb - ca * sa * sb * sb * t,
            2.0 * sa * sb + ca * cb * sb * t,
        ],
        [
            -2.0 * ca * ca * cb - 0.5 * sa * sa * cb - ca * sa * sb * sb * t,
            -1.5 * ca * sa * cb - sa * sa * sb * sb * t,
            -2.0 * ca * sb + sa * cb * sb * t,
        ],
        [
            -0.5 * sa * sb + ca * cb * sb * t,
            0.5 * ca * sb + sa * cb * sb * t,
            -cb * cb * t,
        ],
    ];
    for p in POSITIONS {
        let v = linear_velocity(
            GuidanceLaw::J2GradientConcentricPro,
            &field,
            &f,
            &p,
            f64::INFINITY,
        );
        for i in 0..3 {
            let printed = w * (m[i][0] * p[0] + m[i][1] * p[1] + m[i][2] * p[2]);
            assert!(
                (v[i] - printed).abs() < 1e-12 * (1.0 + printed.abs()),
                "row {i}: {} vs {printed}",
                v[i]
            );
        }
    }
    // J2 tilts the gradient by about 1e-3 rad: alpha, beta small but not zero.
    assert!(gf.alpha_rad.abs() > 1e-4 && gf.alpha_rad.abs() < 1e-2);
    assert!(gf.beta_rad.abs() > 1e-4 && gf.beta_rad.abs() < 1e-2);
}

#[test]
fn delta_v_conventions() {
    let d = DeltaV::between(&[0.0; 3], &[3.0, -4.0, 0.0]);
    assert_eq!(d.euclidean_m_s, 5.0);
    assert_eq!(d.sum_abs_m_s, 7.0);
    let none = burn_velocity(
        GuidanceLaw::None,
        &GravityField::earth(Gravity::J2),
        &frame(Gravity::J2, 0.0, 45.0).1,
        &[1.0; 3],
        &[0.1, 0.2, 0.3],
        &GuidanceOptions::default(),
    );
    assert_eq!(none, Some([0.1, 0.2, 0.3]));
}

/// theta0 at a pole: Eq. 22's `z0' = -n z0 tan(theta0)` diverges and the law has no finite
/// answer (None); with the paper's recommended cap |tan(theta0)| <= 1 it is finite and equals
/// the law at theta0 = 45 deg in its cross-track part.
#[test]
fn polar_theta0_is_refused_or_capped() {
    let (field, f) = frame(Gravity::J2, 0.0, 90.0);
    let p = POSITIONS[0];
    let law = GuidanceLaw::HcwConcentricProCrosstrack;
    let mut exact = f;
    exact.cos_th = 0.0;
    assert_eq!(
        burn_velocity(
            law,
            &field,
            &exact,
            &p,
            &[0.0; 3],
            &GuidanceOptions::default()
        ),
        None
    );
    let capped = GuidanceOptions {
        tan_theta0_limit: 1.0,
        ..Default::default()
    };
    let v = burn_velocity(law, &field, &exact, &p, &[0.0; 3], &capped).unwrap();
    let n = (field.mu_m3_s2 / f.x[0].powi(3)).sqrt();
    assert!((v[2] + n * p[2]).abs() < 1e-15);
}
