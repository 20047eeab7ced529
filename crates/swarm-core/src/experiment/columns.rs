//! The output tables of a run, defined once: the column names (the CSV headers of the CLI's
//! files and the keys of the Python result) and every derived column (orbits, the collision
//! fraction under the scenario's check, delta-V in the scenario's convention, totals with the
//! re-burns, degrees). The CLI and the Python bindings format these; they compute nothing.

use super::{RunOutput, Summary};
use crate::metrics::CollisionCheck;
use crate::propagation::Burn;

/// collision_fraction.csv: CF under the scenario's check; with the continuous check a last
/// column adds the sampled CF (the paper's definition).
pub const COLLISION_FRACTION_COLUMNS: [&str; 3] = ["orbit", "t_s", "collision_fraction"];
/// The last column of collision_fraction.csv under the continuous check.
pub const COLLISION_FRACTION_SAMPLED_COLUMN: &str = "collision_fraction_sampled";
/// drift.csv: the mean drift after each sample.
pub const DRIFT_COLUMNS: [&str; 3] = ["orbit", "t_s", "mean_drift_m"];
/// deployment.csv: each deputy's position before the burn.
pub const DEPLOYMENT_COLUMNS: [&str; 4] = ["deputy", "x_m", "y_m", "z_m"];
/// deputies.csv: deployment, initial burn, drift, first collision, then the re-burns (count
/// and delta-V sum), the total delta-V and the drag parameter `1/2 C_d A/m`.
pub const DEPUTY_COLUMNS: [&str; 14] = [
    "deputy",
    "x0_m",
    "y0_m",
    "z0_m",
    "dvx_m_s",
    "dvy_m_s",
    "dvz_m_s",
    "delta_v_m_s",
    "drift_m",
    "first_collision_s",
    "reburns",
    "reburn_delta_v_m_s",
    "total_delta_v_m_s",
    "half_cd_a_over_m_m2_kg",
];
/// burns.csv: every re-burn of a multi-burn run (`[maneuvers]`).
pub const BURN_COLUMNS: [&str; 6] = [
    "t_s",
    "deputy",
    "chief_theta_deg",
    "dvx_m_s",
    "dvy_m_s",
    "dvz_m_s",
];
/// The metric columns of the sweep table after the swept keys ([`Summary::sweep_metrics`]):
/// the drift rate, the final collision fraction, the mean initial burn, the mean total
/// delta-V per deputy (initial burn plus re-burns), the re-burns of all deputies together, the
/// closest approach and the wall time.
pub const SWEEP_METRICS: [&str; 7] = [
    "drift_rate_m_per_orbit",
    "collision_fraction_final",
    "initial_delta_v_m_s",
    "total_delta_v_m_s",
    "reburns",
    "min_pair_distance_m",
    "wall_time_s",
];

/// A header line: `columns` joined by commas.
pub fn header(columns: &[&str]) -> String {
    columns.join(",")
}

/// The per-sample curves (collision_fraction.csv and drift.csv).
#[derive(Clone, Debug, PartialEq)]
pub struct Curves {
    /// Sample times [s].
    pub t_s: Vec<f64>,
    /// The same in orbits of the initial chief period.
    pub orbit: Vec<f64>,
    /// CF under the scenario's check.
    pub collision_fraction: Vec<f64>,
    /// CF at the samples (the paper's definition).
    pub collision_fraction_sampled: Vec<f64>,
    /// CF with the continuous check (`None` under the sampled check).
    pub collision_fraction_continuous: Option<Vec<f64>>,
    /// The mean drift after each sample [m].
    pub mean_drift_m: Vec<f64>,
}

/// The per-deputy values (deputies.csv), one entry per deputy, delta-V in the scenario's
/// `[metrics] delta_v` convention.
#[derive(Clone, Debug, PartialEq)]
pub struct DeputyColumns {
    /// The initial burn's LVLH velocity change [m/s].
    pub delta_v_vector_m_s: Vec<[f64; 3]>,
    /// Its size [m/s].
    pub initial_delta_v_m_s: Vec<f64>,
    /// Re-burns of each deputy.
    pub reburns: Vec<u32>,
    /// Their delta-V sum [m/s].
    pub reburn_delta_v_m_s: Vec<f64>,
    /// Initial burn plus re-burns [m/s].
    pub total_delta_v_m_s: Vec<f64>,
}

/// The re-burns (burns.csv), by time then deputy.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct BurnColumns {
    /// Times [s].
    pub t_s: Vec<f64>,
    /// Deputies.
    pub deputy: Vec<usize>,
    /// The chief's argument of latitude [deg], in [0, 360).
    pub chief_theta_deg: Vec<f64>,
    /// The LVLH velocity changes [m/s].
    pub delta_v_m_s: Vec<[f64; 3]>,
}

impl BurnColumns {
    /// The columns of `burns`.
    pub fn of(burns: &[Burn]) -> Self {
        let mut c = BurnColumns::default();
        c.extend(burns);
        c
    }

    /// The burn times in orbits of the initial chief period `period_s` [s].
    pub fn orbits(&self, period_s: f64) -> Vec<f64> {
        self.t_s.iter().map(|t| t / period_s).collect()
    }

    /// Appends `burns`.
    pub fn extend(&mut self, burns: &[Burn]) {
        for b in burns {
            self.t_s.push(b.t_s);
            self.deputy.push(b.deputy);
            self.chief_theta_deg.push(b.chief_theta_rad.to_degrees());
            self.delta_v_m_s.push(b.delta_v_m_s);
        }
    }
}

impl RunOutput {
    /// The per-sample curves.
    pub fn curves(&self) -> Curves {
        let period = self.summary.period_s;
        let cf = &self.collision_fraction;
        let continuous: Option<Vec<f64>> = (self.collision_check == CollisionCheck::Continuous)
            .then(|| {
                cf.iter()
                    .map(|p| p.continuous.unwrap_or(p.sampled))
                    .collect()
            });
        Curves {
            t_s: cf.iter().map(|p| p.t_s).collect(),
            orbit: cf.iter().map(|p| p.t_s / period).collect(),
            collision_fraction: continuous
                .clone()
                .unwrap_or_else(|| cf.iter().map(|p| p.sampled).collect()),
            collision_fraction_sampled: cf.iter().map(|p| p.sampled).collect(),
            collision_fraction_continuous: continuous,
            mean_drift_m: self.mean_drift_curve_m.clone(),
        }
    }

    /// The per-deputy values.
    pub fn deputy_columns(&self) -> DeputyColumns {
        let convention = self.delta_v_convention;
        let initial: Vec<f64> = self
            .initial
            .delta_v
            .iter()
            .map(|d| convention.of(d))
            .collect();
        let reburn = self.reburns.delta_v_m_s(convention).to_vec();
        DeputyColumns {
            delta_v_vector_m_s: self.initial.delta_v.iter().map(|d| d.vector_m_s).collect(),
            total_delta_v_m_s: initial.iter().zip(&reburn).map(|(a, b)| a + b).collect(),
            initial_delta_v_m_s: initial,
            reburns: self.reburns.count().to_vec(),
            reburn_delta_v_m_s: reburn,
        }
    }
}

impl Summary {
    /// The values of [`SWEEP_METRICS`] (`min_pair_distance_m` is `None` without a
    /// continuous check). Without `[maneuvers]` the total delta-V is the initial burn and the
    /// re-burn count 0.
    pub fn sweep_metrics(&self) -> [Option<f64>; 7] {
        let (total, reburns) = self
            .maneuvers
            .as_ref()
            .map_or((self.mean_delta_v_m_s, 0), |m| {
                (m.total_delta_v_per_deputy_mean_m_s, m.burns)
            });
        [
            Some(self.drift_rate_m_per_orbit),
            Some(self.collision_fraction_final),
            Some(self.mean_delta_v_m_s),
            Some(total),
            Some(reburns as f64),
            self.min_pair_distance_m,
            Some(self.wall_time_s),
        ]
    }
}
