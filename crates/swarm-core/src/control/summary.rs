//! The summary of a formation run (`summary.json` of `swarm-cli formation`): the inputs, the
//! theory's numbers for this chief (Eqs. 35, 37, 69-71) and the simulation's costs, in a fixed
//! key order. Angles in degrees and rates in deg/day, as the paper prints them; costs in
//! m^2/s^3 (the integral of u^2 over time) and m^2/s^3 per year. Timing keys end in `time_s`.

use super::fuel::{
    alpha_dot_formation_optimum_eq69_rad_s, optimal_inclination_eq71_rad,
    optimal_inclination_formation_rad,
};
use super::scenario::FormationScenario;
use super::simulation::SimulationResult;
use crate::constants::SECONDS_PER_DAY_S;
use crate::formation::frequency::special_inclinations_rad;
use serde::Serialize;

fn deg_day(rad_s: f64) -> f64 {
    rad_s.to_degrees() * SECONDS_PER_DAY_S
}

/// One deputy's line of the summary.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DeputyLine {
    /// Index in `formation.phases_deg`.
    pub deputy: usize,
    /// alpha(0) [deg].
    pub alpha0_deg: f64,
    /// The special inclination of Eq. 37 for this phase [deg].
    pub i_star_deg: f64,
    /// The optimal inclination of Eq. 71 for this phase [deg].
    pub i_double_star_deg: f64,
    /// The phase rate used [deg/day].
    pub alpha_dot_deg_day: f64,
    /// Cost over the run [m^2/s^3].
    pub cost_m2_s3: f64,
    /// Cost extrapolated to a year [m^2/s^3/yr].
    pub cost_per_year_m2_s3: f64,
    /// Eq. 66 with the rotating phase, per year [m^2/s^3/yr].
    pub predicted_per_year_m2_s3: f64,
    /// RMS filtered position error [m].
    pub rms_tracking_m: f64,
    /// Largest filtered position error [m].
    pub max_tracking_m: f64,
    /// Largest distance of the true (y, z) from the PCO circle, |sqrt(y^2 + z^2) - rho|, over
    /// the recorded samples [m].
    pub max_yz_circle_error_m: f64,
}

/// The summary.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FormationSummary {
    /// `"controlled"` or `"free"`.
    pub mode: String,
    /// Chief mean semi-major axis [km].
    pub chief_semi_major_axis_km: f64,
    /// Chief mean eccentricity.
    pub chief_eccentricity: f64,
    /// Chief mean inclination [deg].
    pub chief_inclination_deg: f64,
    /// PCO radius [m].
    pub radius_m: f64,
    /// Number of deputies.
    pub n_deputies: usize,
    /// Orbits run (mean periods).
    pub orbits: f64,
    /// The mean period 2 pi / n0 [s].
    pub period_s: f64,
    /// Length of the run [s].
    pub duration_s: f64,
    /// k of Eq. 35 [deg/day].
    pub k_deg_day: f64,
    /// The chief's perigee rate omega0' [deg/day].
    pub argp_rate_deg_day: f64,
    /// i* of Eq. 37 for alpha0 = 0 and 90 deg [deg].
    pub i_star_alpha0_0_deg: f64,
    /// i* for alpha0 = 90 deg [deg].
    pub i_star_alpha0_90_deg: f64,
    /// i** of Eq. 71 for a formation [deg].
    pub i_double_star_formation_deg: f64,
    /// The formation optimum of Eq. 69 for this chief [deg/day].
    pub alpha_dot_formation_optimum_deg_day: f64,
    /// Phase-rate choice.
    pub phase_rate: String,
    /// Filter.
    pub filter: String,
    /// Reference bias.
    pub reference_bias: String,
    /// Forcing phase.
    pub forcing_phase: String,
    /// Radial thrust used.
    pub radial_thrust: bool,
    /// Feed-forward used.
    pub feedforward: bool,
    /// Control updates per orbit.
    pub updates_per_orbit: u32,
    /// Relative residual of the Riccati solution.
    pub care_residual_relative: f64,
    /// Slowest closed-loop pole, real part [1/s].
    pub closed_loop_slowest_real_s: f64,
    /// Per deputy.
    pub deputies: Vec<DeputyLine>,
    /// Sum over the deputies of the yearly cost [m^2/s^3/yr].
    pub formation_cost_per_year_m2_s3: f64,
    /// Eq. 66's prediction of the same [m^2/s^3/yr].
    pub predicted_formation_cost_per_year_m2_s3: f64,
    /// Largest over smallest yearly cost of a deputy (1 = balanced).
    pub cost_balance_ratio: f64,
    /// Truth-model right-hand-side evaluations.
    pub rhs_evaluations: u64,
    /// Accepted integration steps.
    pub accepted_steps: u64,
    /// Wall time of the simulation loop [s].
    pub wall_time_s: f64,
}

impl FormationSummary {
    /// Builds the summary.
    pub fn new(s: &FormationScenario, r: &SimulationResult) -> Self {
        let rates = &r.rates;
        let control = s.control.as_ref();
        let deputies: Vec<DeputyLine> = r
            .deputies
            .iter()
            .enumerate()
            .map(|(j, d)| DeputyLine {
                deputy: j,
                // The phase as the scenario gives it (no degree-radian round trip).
                alpha0_deg: s
                    .formation
                    .phases_deg
                    .get(j)
                    .copied()
                    .unwrap_or_else(|| d.alpha0_rad.to_degrees()),
                i_star_deg: special_inclinations_rad(d.alpha0_rad).0.to_degrees(),
                i_double_star_deg: optimal_inclination_eq71_rad(d.alpha0_rad.cos().powi(2))
                    .to_degrees(),
                alpha_dot_deg_day: deg_day(d.alpha_dot_rad_s),
                cost_m2_s3: d.cost_m2_s3,
                cost_per_year_m2_s3: d.cost_per_year_m2_s3,
                predicted_per_year_m2_s3: d.predicted_per_year_m2_s3,
                rms_tracking_m: d.rms_tracking_m,
                max_tracking_m: d.max_tracking_m,
                max_yz_circle_error_m: d.max_yz_circle_error_m,
            })
            .collect();
        let (lo, hi) = deputies.iter().fold((f64::INFINITY, 0.0f64), |(a, b), d| {
            (a.min(d.cost_per_year_m2_s3), b.max(d.cost_per_year_m2_s3))
        });
        let chief = s.chief_mean();
        FormationSummary {
            mode: if control.is_some() {
                "controlled"
            } else {
                "free"
            }
            .into(),
            chief_semi_major_axis_km: chief.a_m * 1e-3,
            chief_eccentricity: chief.e,
            chief_inclination_deg: chief.inc_rad.to_degrees(),
            radius_m: s.formation.radius_m,
            n_deputies: deputies.len(),
            orbits: s.output.orbits,
            period_s: s.period_s(),
            duration_s: r.duration_s,
            k_deg_day: deg_day(rates.k_rad_s),
            argp_rate_deg_day: deg_day(rates.argp_dot_rad_s),
            i_star_alpha0_0_deg: special_inclinations_rad(0.0).0.to_degrees(),
            i_star_alpha0_90_deg: special_inclinations_rad(std::f64::consts::FRAC_PI_2)
                .0
                .to_degrees(),
            i_double_star_formation_deg: optimal_inclination_formation_rad().to_degrees(),
            alpha_dot_formation_optimum_deg_day: deg_day(alpha_dot_formation_optimum_eq69_rad_s(
                rates,
            )),
            phase_rate: control.map_or("none".into(), |c| {
                serde_json::to_value(c.phase_rate)
                    .ok()
                    .and_then(|v| v.as_str().map(String::from))
                    .unwrap_or_default()
            }),
            filter: control.map_or("none", |c| c.filter.name()).into(),
            reference_bias: control.map_or("none", |c| c.reference_bias.name()).into(),
            forcing_phase: control.map_or("none", |c| c.forcing_phase.name()).into(),
            radial_thrust: control.is_some_and(|c| c.radial_thrust),
            feedforward: control.is_some_and(|c| c.feedforward),
            updates_per_orbit: control.map_or(0, |c| c.updates_per_orbit),
            care_residual_relative: r.lqr.as_ref().map_or(0.0, |l| l.care.residual_relative),
            closed_loop_slowest_real_s: r.lqr.as_ref().map_or(0.0, |l| l.care.max_closed_loop_real),
            formation_cost_per_year_m2_s3: r.formation_cost_per_year_m2_s3(),
            predicted_formation_cost_per_year_m2_s3: r.predicted_formation_cost_per_year_m2_s3(),
            cost_balance_ratio: if lo > 0.0 { hi / lo } else { 0.0 },
            deputies,
            rhs_evaluations: r.stats.rhs_evaluations,
            accepted_steps: r.stats.accepted,
            wall_time_s: r.wall_time_s,
        }
    }

    /// Pretty JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::scenario::parse_formation_scenario;

    /// The summary of a short controlled run carries the theory's numbers for the chief and the
    /// per-deputy costs.
    #[test]
    fn summary_of_a_short_run() {
        let s = parse_formation_scenario(
            "[chief]\nsemi_major_axis_km = 7100.0\ninclination_deg = 49.11\n\
             [formation]\nradius_m = 1000.0\nphases_deg = [0.0, 90.0]\n[control]\n\
             [output]\norbits = 2.0\n",
        )
        .unwrap();
        let r = s.prepare().unwrap().run().unwrap();
        let sum = FormationSummary::new(&s, &r);
        // Eq. 69 at 49.11 deg: 1.84 deg/day (printed to 0.01).
        assert!((sum.alpha_dot_formation_optimum_deg_day - 1.84).abs() < 0.005);
        assert!((sum.i_star_alpha0_0_deg - 49.11).abs() < 0.005);
        assert_eq!(sum.deputies.len(), 2);
        assert!(sum.formation_cost_per_year_m2_s3 > 0.0);
        assert!(sum.care_residual_relative < 1e-9);
        let json = sum.to_json();
        assert!(
            json.contains("\"phase_rate\": \"formation_optimum\""),
            "{json}"
        );
    }
}
