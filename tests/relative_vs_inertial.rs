//! The relative models against the inertial truth (acceptance 1 of the core issue).
//!
//! Chief and 20 deputies are propagated in ECI with two-body + J2 (+ drag in the rotating
//! atmosphere) and differenced in the chief's LVLH frame; the same swarm is propagated with the
//! relative model. Deputies start uniformly within 2 km of the chief on HCW concentric PROs
//! (Eq. 14) with +-1 mm/s of random velocity, and, with drag, ballistic coefficients varied by
//! +-50 % around the femtosat's so that differential drag is exercised.
//!
//! Tolerances: the measured disagreement is about 1e-5 m in position and 1e-9 m/s in velocity
//! for every model (the floor is the truth model's own integration and its differencing of
//! 7e6 m vectors). The assertions sit 10x above that floor (1e-4 m, 1e-8 m/s), well inside
//! the 1 mm (J2) and 1 cm (J2 + drag).

use swarm_core::atmosphere::Atmosphere;
use swarm_core::constants::MU_EARTH_M3_S2;
use swarm_core::dynamics::DragVelocity;
use swarm_core::integrate::{DenseOutput, Method};
use swarm_core::propagation::{
    propagate_inertial, propagate_swarm, sample_times, DeputyStepper, PropagationSettings,
    Trajectory,
};
use swarm_tests::*;

const POSITION_TOL_M: f64 = 1e-4;
const VELOCITY_TOL_M_S: f64 = 1e-8;

/// Max position [m] and velocity [m/s] disagreement over 10 orbits, 60 samples per orbit.
fn disagreement(
    chief: [f64; 6],
    model: &str,
    velocity: DragVelocity,
    atmosphere: Atmosphere,
) -> (f64, f64) {
    disagreement_with(chief, model, velocity, atmosphere, &|period| {
        settings(Method::Dop853, 1e-12, 1e-9, period)
    })
}

/// [`disagreement`] with the relative model integrated with `relative(period_s)`.
fn disagreement_with(
    chief: [f64; 6],
    model: &str,
    velocity: DragVelocity,
    atmosphere: Atmosphere,
    relative: &dyn Fn(f64) -> PropagationSettings,
) -> (f64, f64) {
    try_disagreement_with(chief, model, velocity, atmosphere, relative).unwrap()
}

/// [`disagreement_with`], the relative propagation's error as text.
fn try_disagreement_with(
    chief: [f64; 6],
    model: &str,
    velocity: DragVelocity,
    atmosphere: Atmosphere,
    relative: &dyn Fn(f64) -> PropagationSettings,
) -> Result<(f64, f64), String> {
    let a = -MU_EARTH_M3_S2
        / (2.0
            * (0.5 * (chief[1].powi(2) + (chief[2] / chief[0]).powi(2))
                - MU_EARTH_M3_S2 / chief[0]));
    let period = period_s(a);
    let n = std::f64::consts::TAU / period;
    let deputies = random_deputies(20, 7, 2000.0, n, 1e-3);
    let p = problem_with(chief, model, velocity, atmosphere, deputies, true);
    let times = sample_times(period, 10.0, 60);
    let mut rel = Trajectory::default();
    propagate_swarm(&p, &relative(period), &times, &mut rel).map_err(|e| e.to_string())?;
    let mut truth = Trajectory::default();
    propagate_inertial(
        &p,
        &settings(Method::Dop853, 1e-14, 1e-9, period),
        &times,
        &mut truth,
    )
    .unwrap();
    let (mut dp, mut dv) = (0.0f64, 0.0f64);
    for k in 0..times.len() {
        for j in 0..20 {
            let (r, t) = (rel.deputy(k, j), truth.deputy(k, j));
            let d: Vec<f64> = (0..6).map(|i| r[i] - t[i]).collect();
            dp = dp.max((d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt());
            dv = dv.max((d[3] * d[3] + d[4] * d[4] + d[5] * d[5]).sqrt());
        }
    }
    Ok((dp, dv))
}

fn cases() -> [(&'static str, [f64; 6]); 3] {
    [
        (
            "(a) 500 km, e 0, i 45, theta0 45",
            chief_hybrid(500.0, 0.0, 45.0, 0.0, 0.0, 45.0),
        ),
        (
            "(b) 500 km, e 0.01, i 98",
            chief_hybrid(500.0, 0.01, 98.0, 30.0, 60.0, 20.0),
        ),
        (
            "(c) 500 km, e 0, i 0",
            chief_hybrid(500.0, 0.0, 0.0, 0.0, 0.0, 45.0),
        ),
    ]
}

fn check(model: &str) {
    let readme = readme_column(model);
    for (k, (label, chief)) in cases().into_iter().enumerate() {
        let (dp, dv) = disagreement(chief, model, DragVelocity::Exact, Atmosphere::default());
        println!("{model:8} {label}: position {dp:.2e} m, velocity {dv:.2e} m/s");
        assert!(dp < POSITION_TOL_M, "{model} {label}: position {dp} m");
        assert!(dv < VELOCITY_TOL_M_S, "{model} {label}: velocity {dv} m/s");
        // The README's table is what this test measures, to its two digits.
        assert_eq!(
            readme[k],
            format!("{dp:.1e} m"),
            "README.md's relative-vs-inertial table, {model} {label}: update it"
        );
    }
}

/// The `model` column of README.md's table of relative models against inertial truth, one
/// cell per case of [`cases`], in order.
fn readme_column(model: &str) -> Vec<String> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../README.md");
    let text = std::fs::read_to_string(path).unwrap();
    let column = match model {
        "kepler" => 2,
        "j2" => 3,
        _ => 4,
    };
    let rows: Vec<String> = text
        .lines()
        .skip_while(|l| !l.starts_with("| chief | Kepler | J2 | J2 + drag |"))
        .skip(2)
        .take_while(|l| l.starts_with('|'))
        .map(|l| l.split('|').nth(column).unwrap_or("").trim().to_string())
        .collect();
    assert_eq!(
        rows.len(),
        cases().len(),
        "README.md: the table has {rows:?}"
    );
    rows
}

#[test]
fn kepler_relative_model_matches_inertial_truth() {
    check("kepler");
}

#[test]
fn j2_relative_model_matches_inertial_truth() {
    check("j2");
}

#[test]
fn j2_drag_relative_model_matches_inertial_truth() {
    check("j2_drag");
}

/// The settings of a scenario run (`examples/nominal.toml`: rtol 1e-10, atol 1e-7, blocks of 64,
/// samples from the second-order Hermite dense output) against the truth, J2. Measured:
/// 1.3e-4 to 1.4e-4 m and 1.3e-6 to 1.4e-6 m/s; with DOP853's own dense output instead,
/// 6e-6 to 9e-6 m and 3e-9 to 4e-9 m/s. So the Hermite interpolant's error (about
/// `|r^(6)| h^6 / 46080` with `h ~ T / 17`) dominates for these 2 km swarms; it does not grow
/// with the length of the run. The assertions are the 1 mm and 10x the measured
/// velocity disagreement.
#[test]
fn scenario_settings_match_inertial_truth() {
    for (label, chief) in cases() {
        let (dp, dv) = disagreement_with(
            chief,
            "j2",
            DragVelocity::Exact,
            Atmosphere::default(),
            &|period| PropagationSettings {
                block_size: 64,
                dense_output: DenseOutput::SecondOrderHermite,
                chief_tol: 1e-13,
                ..settings(Method::Dop853, 1e-10, 1e-7, period)
            },
        );
        println!("scenario settings {label}: position {dp:.2e} m, velocity {dv:.2e} m/s");
        assert!(dp < 1e-3, "{label}: position {dp} m");
        assert!(dv < 1e-5, "{label}: velocity {dv} m/s");
    }
}

/// The fixed-step Adams PECE deputy stepper of `examples/nominal.toml` (order 10) with the
/// nominal scenario's tolerances (which bound its error estimate and the Runge-Kutta start-up),
/// J2 and J2 + drag, against the truth, at the steps per sample the scenario rule picks: one
/// (h = T / 60) for the circular chiefs, two for the e = 0.01 chief, whose perigee rate takes
/// h omega past 3/4 of the stability limit. Measured: 3.9e-6 to 2.1e-5 m and 4e-10 to 1e-9 m/s
/// (circular, one step), 4.5e-6 and 3.7e-5 m (eccentric, two steps; J2 and J2 + drag). The assertions are the models' own (1e-4 m,
/// 1e-8 m/s). At one step per sample the J2 + drag run about the eccentric chief stops with the
/// error estimate 8x the tolerance (the density's steep altitude profile): that guard is
/// asserted too.
#[test]
fn adams_stepper_matches_inertial_truth() {
    let adams = |steps_per_sample: usize| {
        move |period: f64| PropagationSettings {
            block_size: 64,
            chief_tol: 1e-13,
            deputy_stepper: DeputyStepper::AdamsPece {
                order: 10,
                steps_per_sample,
            },
            ..settings(Method::Dop853, 1e-10, 1e-7, period)
        }
    };
    for model in ["j2", "j2_drag"] {
        for (label, chief) in cases() {
            let circular = !label.contains("e 0.01");
            let (dp, dv) = disagreement_with(
                chief,
                model,
                DragVelocity::Exact,
                Atmosphere::default(),
                &adams(if circular { 1 } else { 2 }),
            );
            println!("adams {model:8} {label}: position {dp:.2e} m, velocity {dv:.2e} m/s");
            assert!(dp < POSITION_TOL_M, "{model} {label}: position {dp} m");
            assert!(dv < VELOCITY_TOL_M_S, "{model} {label}: velocity {dv} m/s");
        }
    }
    let (_, eccentric) = cases()[1];
    let err = try_disagreement_with(
        eccentric,
        "j2_drag",
        DragVelocity::Exact,
        Atmosphere::default(),
        &adams(1),
    )
    .unwrap_err();
    assert!(err.contains("estimated local error"), "{err}");
}

/// Morgan Eq. 70 as printed (no `- w_e x l` in the deputy's atmosphere-relative velocity) is
/// wrong by decimetres over 10 orbits for these swarms, against micrometres for the exact form.
#[test]
fn printed_eq_70_disagrees_with_the_truth() {
    for (label, chief) in cases() {
        let (dp, _) = disagreement(
            chief,
            "j2_drag",
            DragVelocity::PaperEq70,
            Atmosphere::default(),
        );
        println!("paper Eq. 70 {label}: position {dp:.2e} m");
        assert!(dp > 1e-2, "{label}: {dp}");
    }
}

/// With Vallado's table exactly as printed, the kinks of ln(rho) at band edges cost both
/// integrations errors their step control does not see: millimetres to centimetres over 10
/// orbits for the eccentric chief (measured 1.4 mm, 2.3 cm and 3.3 mm), which is why the
/// smoothed table is the default.
#[test]
fn sharp_table_costs_accuracy_at_band_edges() {
    let mut worst: f64 = 0.0;
    for (label, chief) in cases() {
        let (dp, _) = disagreement(
            chief,
            "j2_drag",
            DragVelocity::Exact,
            Atmosphere::Exponential,
        );
        println!("sharp table {label}: position {dp:.2e} m");
        worst = worst.max(dp);
    }
    assert!(worst > 1e-3 && worst < 5e-2, "{worst}");
}

/// NRLMSISE-00 from 2025-03-01 12:00 UTC (GMST 2.93 rad) under `weather`.
fn nrlmsise00(weather: swarm_core::atmosphere::nrlmsise00::SpaceWeather) -> Atmosphere {
    use swarm_core::atmosphere::thermosphere::{EarthClock, Thermosphere};
    Atmosphere::Nrlmsise00(Thermosphere {
        weather,
        clock: EarthClock {
            earth_rotation_angle0_rad: 2.93,
            day_of_year0: 60.5,
            days_in_year: 365.0,
        },
    })
}

/// With NRLMSISE-00 the deputies' density comes from the chief's second-order model of
/// `ln rho` (`swarm_model::dynamics::local_density`) and the truth evaluates the model at
/// every spacecraft. Cases (a) and (b), deputies within 2 km with ballistic coefficients
/// +-50 %, at low and high activity (F10.7 70 / 230). Measured (position, velocity):
/// (a) low 9.7e-6 m, 1.7e-9 m/s (the truth's floor); (a) high 5.2e-4 m, 7.3e-8 m/s;
/// (b) low 7.2e-4 m, 5.2e-8 m/s; (b) high 9.0e-3 m, 5.5e-7 m/s. What remains is the local
/// model's third-order error (6e-8 of the density 2 km from a 500 km chief at high activity,
/// `local_density`'s test), which the femtosat's large 1/2 C_d A/m turns into millimetres over
/// ten orbits; the eccentric chief's perigee, 70 km lower, sees steeper gradients. The bounds
/// sit 2.5x above the measurements (the floor's 1e-4 m, 1e-8 m/s for (a) low), and all within
/// the core issue's 1 cm for J2 + drag.
#[test]
fn nrlmsise00_relative_model_matches_inertial_truth() {
    use swarm_core::atmosphere::nrlmsise00::SpaceWeather;
    let bounds = [
        [(POSITION_TOL_M, VELOCITY_TOL_M_S), (1.3e-3, 2e-7)],
        [(1.8e-3, 1.3e-7), (2.2e-2, 1.4e-6)],
    ];
    for ((label, chief), bound) in cases()[..2].iter().zip(bounds) {
        for ((activity, weather), (max_dp, max_dv)) in
            [("low", SpaceWeather::LOW), ("high", SpaceWeather::HIGH)]
                .into_iter()
                .zip(bound)
        {
            let (dp, dv) =
                disagreement(*chief, "j2_drag", DragVelocity::Exact, nrlmsise00(weather));
            println!("nrlmsise00 {activity:4} {label}: position {dp:.2e} m, velocity {dv:.2e} m/s");
            assert!(dp < max_dp, "{activity} {label}: position {dp} m");
            assert!(dv < max_dv, "{activity} {label}: velocity {dv} m/s");
        }
    }
}
