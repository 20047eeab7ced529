//! The summary of a tracking run: the contents of `summary.json`, in a fixed key order.
//!
//! Conventions: delta-V per orbit is the sum of the applied impulses' Euclidean norms divided
//! by the orbits flown (the paper's sum-of-components convention is reported beside it); means
//! are over the deputies whose flight succeeded; "free drift" is the free flight of a deputy
//! placed by its guidance law (Eq. 41 for the J2 references, Eq. 14 for the HCW PRO), measured
//! against that reference. Timing keys end in `time_s`; every other value is a deterministic
//! function of the scenario.

use super::campaign::TrackingOutput;
use super::flight::FlightMetrics;
use super::j2_invariant::{Closure, FitQuality, OrbitDiagnostics};
use super::reference::ReferenceKind;
use super::scenario::{PreparedTracking, TrackingScenario};
use serde::Serialize;

/// The paper's values that the run is compared with (Morgan et al., Section V.C, Table 3).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PaperValues {
    /// "an ellipse can be fit to this trajectory, which will have difference between its start
    /// and end point of a few mm".
    pub closure: &'static str,
    /// The drift of the HCW-type concentric PRO swarm the controller would fight [m/orbit].
    pub drift_hcw_pro_m_per_orbit: f64,
    /// The drift of the J2-invariant swarm [m/orbit].
    pub drift_j2_invariant_m_per_orbit: f64,
}

/// Morgan et al.'s values.
pub const PAPER: PaperValues = PaperValues {
    closure: "a few mm",
    drift_hcw_pro_m_per_orbit: 20.41,
    drift_j2_invariant_m_per_orbit: 0.00755,
};

/// The chief.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ChiefSummary {
    /// `a - R_e` [km].
    pub altitude_km: f64,
    /// Eccentricity.
    pub eccentricity: f64,
    /// Inclination [deg].
    pub inclination_deg: f64,
    /// Argument of latitude at t = 0 [deg].
    pub argument_of_latitude_deg: f64,
    /// Period of the initial osculating orbit [s].
    pub period_s: f64,
}

/// The truth model.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TruthSummary {
    /// `j2` or `j2_drag`.
    pub model: String,
    /// Drag settings flown.
    pub drag_cases: Vec<bool>,
    /// Deputies' `1/2 C_d A / m` [m^2/kg].
    pub deputy_half_cd_a_over_m_m2_kg: f64,
    /// Chief's `1/2 C_d A / m` [m^2/kg].
    pub chief_half_cd_a_over_m_m2_kg: f64,
    /// Drag coefficient, area and mass of the deputies.
    pub cd: f64,
    /// [m^2].
    pub area_m2: f64,
    /// [kg].
    pub mass_kg: f64,
    /// Integration method.
    pub method: String,
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance [m, m/s].
    pub atol: f64,
    /// Chief tolerance.
    pub chief_tol: f64,
}

/// The controller.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ControllerSummary {
    /// What it is.
    pub kind: &'static str,
    /// Mean motion of its HCW model [rad/s].
    pub n_rad_s: f64,
    /// Time between impulses [s].
    pub dt_s: f64,
    /// Impulses per orbit.
    pub impulses_per_orbit: u32,
    /// Weights: position [m].
    pub position_weight_m: f64,
    /// Velocity [m/s].
    pub velocity_weight_m_s: f64,
    /// Impulse [m/s].
    pub delta_v_weight_m_s: f64,
    /// Dead band [m/s].
    pub deadband_m_s: f64,
    /// DARE relative residual.
    pub dare_residual_relative: f64,
    /// Doubling steps.
    pub dare_iterations: usize,
    /// Spectral radius of the closed loop on the HCW model.
    pub closed_loop_spectral_radius: f64,
    /// The gain K (rows: impulse x, y, z; columns: x, y, z [1/s], x', y', z' [-]).
    pub gain: [[f64; 6]; 3],
}

/// The errors of the cases with errors.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ErrorsSummary {
    /// Seed (deputy j: stream j).
    pub seed: u64,
    /// [m].
    pub navigation_position_sigma_m: f64,
    /// [m/s].
    pub navigation_velocity_sigma_m_s: f64,
    /// [-].
    pub actuator_magnitude_sigma: f64,
    /// [deg].
    pub actuator_direction_sigma_deg: f64,
}

/// One deputy's J2 reference.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DeputyReferenceSummary {
    /// Position at t = 0 [m].
    pub position_m: [f64; 3],
    /// Eq. 41's velocity [m/s].
    pub eq41_velocity_m_s: [f64; 3],
    /// Eq. 14's velocity [m/s].
    pub eq14_velocity_m_s: [f64; 3],
    /// Closure after one orbit of the argument of latitude.
    pub closure: Closure,
    /// Closure after `2 pi / omega_z(0)`.
    pub closure_at_period: Closure,
    /// Centre drift and ellipse rotation.
    pub diagnostics: OrbitDiagnostics,
    /// The Fourier fit.
    pub fit: FitQuality,
}

/// The J2 references.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ReferenceSummary {
    /// Harmonics.
    pub harmonics: usize,
    /// Fit samples per orbit.
    pub fit_samples_per_orbit: usize,
    /// Mean `|closure|` after one orbit of theta [m].
    pub mean_closure_position_error_m: f64,
    /// Mean `|closure|` of the velocity [m/s].
    pub mean_closure_velocity_error_m_s: f64,
    /// Mean `|closure|` after `2 pi / omega_z(0)` [m].
    pub mean_closure_at_period_position_error_m: f64,
    /// Mean `|centre drift|` per orbit [m].
    pub mean_centre_drift_m_per_orbit: f64,
    /// Mean in-plane phase shift per orbit [rad].
    pub mean_inplane_phase_shift_rad_per_orbit: f64,
    /// First-order apsidal rotation per orbit [rad].
    pub predicted_inplane_phase_shift_rad_per_orbit: f64,
    /// Mean departure of the closed reference from the natural orbit over the first orbit [m].
    pub mean_closed_reference_departure_m: f64,
    /// Per deputy.
    pub deputies: Vec<DeputyReferenceSummary>,
}

/// A free flight, averaged over the deputies.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FreeDriftSummary {
    /// Case index (history.csv).
    pub case: usize,
    /// Reference.
    pub reference: ReferenceKind,
    /// Drag on.
    pub drag: bool,
    /// Mean rate at which the deputy leaves the reference [m/orbit].
    pub deviation_rate_m_per_orbit: f64,
    /// Mean Eq. 1 drift [m/orbit].
    pub eq1_drift_m_per_orbit: f64,
    /// Mean largest distance from the reference [m].
    pub max_position_error_m: f64,
}

/// A controlled flight, averaged over the deputies.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TrackingCaseSummary {
    /// Case index (history.csv).
    pub case: usize,
    /// Reference.
    pub reference: ReferenceKind,
    /// Drag on.
    pub drag: bool,
    /// Errors on.
    pub errors: bool,
    /// Mean applied delta-V per orbit (Euclidean) [m/s].
    pub delta_v_per_orbit_m_s: f64,
    /// The same with `|dx'| + |dy'| + |dz'|` [m/s].
    pub delta_v_sum_abs_per_orbit_m_s: f64,
    /// Mean RMS tracking error [m].
    pub rms_position_error_m: f64,
    /// Mean largest tracking error [m].
    pub max_position_error_m: f64,
}

/// One case with every deputy.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CaseSummary {
    /// Index (history.csv).
    pub case: usize,
    /// Reference.
    pub reference: ReferenceKind,
    /// Drag on.
    pub drag: bool,
    /// Controlled.
    pub controlled: bool,
    /// Errors on.
    pub errors: bool,
    /// Flights that succeeded.
    pub flights_ok: usize,
    /// Mean over them.
    pub mean: FlightMetrics,
    /// Per deputy (null: failed).
    pub deputies: Vec<Option<FlightMetrics>>,
}

/// The whole summary.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TrackingSummary {
    /// `ok`, or `failed: ...` with the metrics of the flights that succeeded.
    pub status: String,
    /// Deputies.
    pub n_deputies: usize,
    /// Orbits flown.
    pub orbits: f64,
    /// Metric samples per orbit.
    pub samples_per_orbit: u32,
    /// The chief.
    pub chief: ChiefSummary,
    /// The truth model.
    pub truth: TruthSummary,
    /// The controller.
    pub controller: ControllerSummary,
    /// The errors.
    pub errors: ErrorsSummary,
    /// The J2 references.
    pub reference: ReferenceSummary,
    /// The paper's values.
    pub paper: PaperValues,
    /// Free drift per reference and drag setting.
    pub free_drift: Vec<FreeDriftSummary>,
    /// Delta-V per orbit per reference, drag and error setting.
    pub tracking: Vec<TrackingCaseSummary>,
    /// Every case with every deputy.
    pub cases: Vec<CaseSummary>,
    /// Failed flights.
    pub failures: Vec<String>,
    /// Wall time [s].
    pub wall_time_s: f64,
}

fn mean_of(v: impl Iterator<Item = f64>) -> f64 {
    let (s, n) = v.fold((0.0, 0usize), |(s, n), x| (s + x, n + 1));
    if n == 0 {
        f64::NAN
    } else {
        s / n as f64
    }
}

/// The field-wise mean of flight metrics.
pub fn mean_metrics<'a>(m: impl Iterator<Item = &'a FlightMetrics> + Clone) -> FlightMetrics {
    let f = |g: fn(&FlightMetrics) -> f64| mean_of(m.clone().map(g));
    FlightMetrics {
        delta_v_total_m_s: f(|x| x.delta_v_total_m_s),
        delta_v_per_orbit_m_s: f(|x| x.delta_v_per_orbit_m_s),
        delta_v_sum_abs_per_orbit_m_s: f(|x| x.delta_v_sum_abs_per_orbit_m_s),
        commanded_delta_v_per_orbit_m_s: f(|x| x.commanded_delta_v_per_orbit_m_s),
        impulses_fired: m.clone().map(|x| x.impulses_fired).sum::<usize>()
            / m.clone().count().max(1),
        rms_position_error_m: f(|x| x.rms_position_error_m),
        max_position_error_m: f(|x| x.max_position_error_m),
        final_position_error_m: f(|x| x.final_position_error_m),
        rms_velocity_error_m_s: f(|x| x.rms_velocity_error_m_s),
        deviation_rate_m_per_orbit: f(|x| x.deviation_rate_m_per_orbit),
        eq1_drift_m_per_orbit: f(|x| x.eq1_drift_m_per_orbit),
    }
}

impl TrackingSummary {
    /// The summary of `out`, a run of `s` prepared as `p`; `status` is `ok` or the failure.
    pub fn new(
        s: &TrackingScenario,
        p: &PreparedTracking,
        out: &TrackingOutput,
        status: String,
    ) -> Self {
        let el = s.chief.elements();
        let c = &out.controller;
        let d = s.drag.clone().unwrap_or_default();
        let deputies: Vec<DeputyReferenceSummary> = out
            .references
            .iter()
            .filter_map(|r| {
                let cl = r.closed()?;
                Some(DeputyReferenceSummary {
                    position_m: r.position_m,
                    eq41_velocity_m_s: [r.eq41_state[3], r.eq41_state[4], r.eq41_state[5]],
                    eq14_velocity_m_s: [r.eq14_state[3], r.eq14_state[4], r.eq14_state[5]],
                    closure: cl.closure,
                    closure_at_period: cl.closure_at_period,
                    diagnostics: cl.diagnostics,
                    fit: cl.fit,
                })
            })
            .collect();
        let dm = |g: fn(&DeputyReferenceSummary) -> f64| mean_of(deputies.iter().map(g));
        let cases: Vec<CaseSummary> = out
            .cases
            .iter()
            .enumerate()
            .map(|(i, cr)| {
                let ok: Vec<&FlightMetrics> =
                    cr.flights.iter().flatten().map(|f| &f.metrics).collect();
                CaseSummary {
                    case: i,
                    reference: cr.spec.reference,
                    drag: cr.spec.drag,
                    controlled: cr.spec.controlled,
                    errors: cr.spec.errors,
                    flights_ok: ok.len(),
                    mean: mean_metrics(ok.iter().copied()),
                    deputies: cr
                        .flights
                        .iter()
                        .map(|f| f.as_ref().map(|f| f.metrics))
                        .collect(),
                }
            })
            .collect();
        let free_drift = cases
            .iter()
            .filter(|c| !c.controlled)
            .map(|c| FreeDriftSummary {
                case: c.case,
                reference: c.reference,
                drag: c.drag,
                deviation_rate_m_per_orbit: c.mean.deviation_rate_m_per_orbit,
                eq1_drift_m_per_orbit: c.mean.eq1_drift_m_per_orbit,
                max_position_error_m: c.mean.max_position_error_m,
            })
            .collect();
        let tracking = cases
            .iter()
            .filter(|c| c.controlled)
            .map(|c| TrackingCaseSummary {
                case: c.case,
                reference: c.reference,
                drag: c.drag,
                errors: c.errors,
                delta_v_per_orbit_m_s: c.mean.delta_v_per_orbit_m_s,
                delta_v_sum_abs_per_orbit_m_s: c.mean.delta_v_sum_abs_per_orbit_m_s,
                rms_position_error_m: c.mean.rms_position_error_m,
                max_position_error_m: c.mean.max_position_error_m,
            })
            .collect();
        let k = &c.dare.k;
        TrackingSummary {
            status,
            n_deputies: out.references.len(),
            orbits: p.flight.orbits,
            samples_per_orbit: p.flight.samples_per_orbit,
            chief: ChiefSummary {
                altitude_km: (el.a_m - crate::constants::R_EARTH_M) * 1e-3,
                eccentricity: el.e,
                inclination_deg: el.inc_rad.to_degrees(),
                argument_of_latitude_deg: p.chief0[5].to_degrees(),
                period_s: p.flight.period_s,
            },
            truth: TruthSummary {
                model: s.dynamics.model.name().to_string(),
                drag_cases: p.truths.iter().map(|t| t.drag).collect(),
                deputy_half_cd_a_over_m_m2_kg: p.deputy_half_b_m2_kg,
                chief_half_cd_a_over_m_m2_kg: p.chief_half_b_m2_kg,
                cd: d.cd,
                area_m2: d.area_m2,
                mass_kg: d.mass_kg,
                method: p.flight.method.name().to_string(),
                rtol: p.flight.rtol,
                atol: p.flight.atol,
                chief_tol: p.chief_tol,
            },
            controller: ControllerSummary {
                kind: "impulsive discrete LQR on the HCW model (exact transition matrix)",
                n_rad_s: c.n_rad_s,
                dt_s: c.dt_s,
                impulses_per_orbit: p.flight.impulses_per_orbit,
                position_weight_m: c.weights.position_m,
                velocity_weight_m_s: c.weights.velocity_m_s,
                delta_v_weight_m_s: c.weights.delta_v_m_s,
                deadband_m_s: p.flight.deadband_m_s,
                dare_residual_relative: c.dare.residual_relative,
                dare_iterations: c.dare.iterations,
                closed_loop_spectral_radius: c.dare.spectral_radius,
                gain: std::array::from_fn(|i| std::array::from_fn(|j| k[(i, j)])),
            },
            errors: ErrorsSummary {
                seed: s.errors.seed,
                navigation_position_sigma_m: s.errors.navigation_position_sigma_m,
                navigation_velocity_sigma_m_s: s.errors.navigation_velocity_sigma_m_s,
                actuator_magnitude_sigma: s.errors.actuator_magnitude_sigma,
                actuator_direction_sigma_deg: s.errors.actuator_direction_sigma_deg,
            },
            reference: ReferenceSummary {
                harmonics: p.reference.harmonics,
                fit_samples_per_orbit: p.reference.fit_samples,
                mean_closure_position_error_m: dm(|r| r.closure.position_error_m),
                mean_closure_velocity_error_m_s: dm(|r| r.closure.velocity_error_m_s),
                mean_closure_at_period_position_error_m: dm(|r| {
                    r.closure_at_period.position_error_m
                }),
                mean_centre_drift_m_per_orbit: dm(|r| r.diagnostics.centre_drift_norm_m),
                mean_inplane_phase_shift_rad_per_orbit: dm(|r| {
                    r.diagnostics.inplane_phase_shift_rad
                }),
                predicted_inplane_phase_shift_rad_per_orbit: dm(|r| {
                    r.diagnostics.predicted_inplane_phase_shift_rad
                }),
                mean_closed_reference_departure_m: dm(|r| r.fit.max_position_residual_m),
                deputies,
            },
            paper: PAPER,
            free_drift,
            tracking,
            cases,
            failures: out.failures.iter().map(ToString::to_string).collect(),
            wall_time_s: out.wall_time_s,
        }
    }

    /// Pretty JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"))
    }
}
