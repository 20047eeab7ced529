//! Shared helpers of the end-to-end tests: chief orbits, random deputies, problem builders.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use swarm_core::atmosphere::Atmosphere;
use swarm_core::constants::{MU_EARTH_M3_S2, R_EARTH_M};
use swarm_core::dynamics::{
    ChiefDynamics, Drag, DragProperties, DragVelocity, Gravity, GravityField, RelativeDrag,
    RelativeModel,
};
use swarm_core::frames::{elements_to_hybrid, ClassicalElements};
use swarm_core::integrate::{DenseOutput, Method};
use swarm_core::propagation::{DeputyDynamics, PropagationSettings, SwarmProblem};

/// A chief orbit from the altitude of its semi-major axis [km], e, and i, RAAN, argp, nu [deg].
pub fn chief_hybrid(
    alt_km: f64,
    e: f64,
    inc_deg: f64,
    raan_deg: f64,
    argp_deg: f64,
    nu_deg: f64,
) -> [f64; 6] {
    let el = ClassicalElements {
        a_m: R_EARTH_M + alt_km * 1e3,
        e,
        inc_rad: inc_deg.to_radians(),
        raan_rad: raan_deg.to_radians(),
        argp_rad: argp_deg.to_radians(),
        nu_rad: nu_deg.to_radians(),
    };
    elements_to_hybrid(&el, MU_EARTH_M3_S2)
}

/// Orbital period of a semi-major axis [m].
pub fn period_s(a_m: f64) -> f64 {
    std::f64::consts::TAU * (a_m.powi(3) / MU_EARTH_M3_S2).sqrt()
}

/// `n` deputies uniformly inside a ball of `radius_m`, on HCW concentric PROs (Morgan Eq. 14)
/// for mean motion `n_rad_s`, plus a random velocity perturbation of up to `dv_m_s` per axis.
pub fn random_deputies(
    n: usize,
    seed: u64,
    radius_m: f64,
    n_rad_s: f64,
    dv_m_s: f64,
) -> Vec<[f64; 6]> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut out = Vec::with_capacity(n);
    while out.len() < n {
        let p: [f64; 3] = [
            rng.gen_range(-1.0..1.0),
            rng.gen_range(-1.0..1.0),
            rng.gen_range(-1.0..1.0),
        ];
        if p[0] * p[0] + p[1] * p[1] + p[2] * p[2] > 1.0 {
            continue;
        }
        let (x, y, z) = (p[0] * radius_m, p[1] * radius_m, p[2] * radius_m);
        let mut dv = || rng.gen_range(-dv_m_s..=dv_m_s);
        out.push([
            x,
            y,
            z,
            0.5 * n_rad_s * y + dv(),
            -2.0 * n_rad_s * x + dv(),
            dv(),
        ]);
    }
    out
}

/// The dynamics of one model name ("kepler", "j2", "j2_drag") with the default atmosphere.
pub fn models(model: &str, velocity: DragVelocity) -> (ChiefDynamics, DeputyDynamics) {
    models_with(model, velocity, Atmosphere::default())
}

/// The dynamics of one model name with a chosen atmosphere.
pub fn models_with(
    model: &str,
    velocity: DragVelocity,
    atmosphere: Atmosphere,
) -> (ChiefDynamics, DeputyDynamics) {
    let gravity = if model == "kepler" {
        Gravity::Kepler
    } else {
        Gravity::J2
    };
    let field = GravityField::earth(gravity);
    let drag = model == "j2_drag";
    let chief = ChiefDynamics {
        field,
        drag: drag.then(|| Drag::new(&DragProperties::MORGAN_FEMTOSAT, atmosphere)),
    };
    let rel = RelativeModel {
        field,
        drag: drag.then_some(RelativeDrag {
            atmosphere,
            velocity,
        }),
    };
    (chief, DeputyDynamics::Nonlinear(rel))
}

/// A swarm problem, every deputy with the femtosat's drag or with ballistic coefficients varied
/// from 0.5x to 1.5x of it.
pub fn problem(
    chief0: [f64; 6],
    model: &str,
    velocity: DragVelocity,
    deputies: Vec<[f64; 6]>,
    vary_ballistic: bool,
) -> SwarmProblem {
    problem_with(
        chief0,
        model,
        velocity,
        Atmosphere::default(),
        deputies,
        vary_ballistic,
    )
}

/// [`problem`] with a chosen atmosphere.
pub fn problem_with(
    chief0: [f64; 6],
    model: &str,
    velocity: DragVelocity,
    atmosphere: Atmosphere,
    deputies: Vec<[f64; 6]>,
    vary_ballistic: bool,
) -> SwarmProblem {
    let (chief_dynamics, deputy_dynamics) = models_with(model, velocity, atmosphere);
    let base = DragProperties::MORGAN_FEMTOSAT.half_cd_area_over_mass_m2_kg();
    let half_b = (0..deputies.len())
        .map(|j| {
            if vary_ballistic {
                base * (0.5 + (j % 5) as f64 * 0.25)
            } else {
                base
            }
        })
        .collect();
    SwarmProblem {
        chief0,
        chief_dynamics,
        deputy_dynamics,
        deputies0: deputies,
        deputy_half_cd_a_over_m_m2_kg: half_b,
    }
}

/// Integration settings.
pub fn settings(method: Method, rtol: f64, atol: f64, period_s: f64) -> PropagationSettings {
    PropagationSettings {
        method,
        rtol,
        atol,
        chief_tol: rtol,
        fixed_step_s: period_s / 200.0,
        h_max_s: period_s / 4.0,
        block_size: 32,
        dense_output: DenseOutput::Method,
        window_samples: 60,
        deputy_stepper: Default::default(),
    }
}

/// A multi-burn run of a scenario file's text, on its first `deputies` deputies, with its
/// plan's settings changed by `adjust` (the deputy stepper, the tolerances): every sample and
/// re-burn, and the integrators' work. The re-burns are the plan's own (`[maneuvers]`).
///
/// # Panics
/// On an invalid scenario or a failed propagation (a test's error).
pub fn run_with_reburns(
    scenario: &str,
    deputies: usize,
    adjust: impl FnOnce(&mut PropagationSettings),
) -> (
    swarm_core::propagation::Trajectory,
    swarm_core::propagation::PropagationReport,
) {
    use swarm_core::experiment::{initial_swarm, swarm_problem};
    use swarm_core::propagation::{propagate_swarm_with_impulses, ImpulseHook, Trajectory};
    let scenario = swarm_core::scenario::parse_scenario(scenario).expect("scenario");
    let plan = swarm_core::plan::RunPlan::new(&scenario).expect("plan");
    let initial = initial_swarm(&plan).expect("deployment");
    let mut problem = swarm_problem(&plan, &initial);
    problem.deputies0.truncate(deputies);
    problem.deputy_half_cd_a_over_m_m2_kg.truncate(deputies);
    let mut settings = plan.shared.settings.clone();
    adjust(&mut settings);
    let mut reburns = plan.reburn_hook();
    let mut t = Trajectory::default();
    let report = propagate_swarm_with_impulses(
        &problem,
        reburns.as_mut().map(|r| r as &mut dyn ImpulseHook),
        &settings,
        plan.shared.times,
        &mut t,
    )
    .expect("propagation");
    (t, report)
}

/// The largest distance [m] between the positions of two runs' deputies over all samples.
///
/// # Panics
/// If the runs have different sample counts or deputies.
pub fn max_position_gap_m(
    a: &swarm_core::propagation::Trajectory,
    b: &swarm_core::propagation::Trajectory,
) -> f64 {
    assert_eq!(a.t_s.len(), b.t_s.len());
    assert_eq!(a.n_deputies, b.n_deputies);
    a.deputies
        .chunks_exact(6)
        .zip(b.deputies.chunks_exact(6))
        .map(|(p, q)| {
            ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2)).sqrt()
        })
        .fold(0.0, f64::max)
}
