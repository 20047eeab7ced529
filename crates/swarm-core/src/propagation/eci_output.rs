//! Trajectories in the inertial frame (`--frame eci`, Python `frame="eci"`): each sample's
//! chief hybrid elements and deputy LVLH states, converted to the Earth-centred inertial frame
//! the truth model integrates in (the `inertial` formulation), at output time only.
//!
//! The frame is the pseudo-inertial frame of the equations of motion: Earth-centred, axes
//! fixed, the z axis the Earth's rotation axis (the J2 symmetry axis), without precession,
//! nutation or polar motion. It stands for GCRF/J2000 to the extent those are neglected; with
//! no epoch, the x axis has no defined direction in the sky; with `[chief] epoch` it is read as
//! EME2000-like (crate::epoch).
//!
//! The conversion is the inverse of the one the inertial formulation applies to its samples:
//! the chief's ECI state from its hybrid elements (Morgan et al., App. A), the LVLH axes from
//! its RAAN, inclination and argument of latitude, and the frame's rotation rate from the
//! chief's force model (`omega_x` from J2, `omega_z = h / r^2` plus its J2 and drag terms,
//! Eqs. 51-53), so an ECI deputy state is `r + C l`, `v + C (l' + omega x l)`.

use super::failure::SinkError;
use crate::dynamics::ChiefDynamics;
use crate::frames::{hybrid_to_eci, lvlh_to_eci, lvlh_to_eci_rotation, CartesianState};
use nalgebra::{Matrix3, Vector3};

/// states.csv in ECI: one row per sample per deputy, its inertial state [m, m/s].
pub const STATE_COLUMNS_ECI: [&str; 8] = [
    "t_s",
    "deputy",
    "x_eci_m",
    "y_eci_m",
    "z_eci_m",
    "vx_eci_m_s",
    "vy_eci_m_s",
    "vz_eci_m_s",
];
/// chief.csv in ECI: one row per sample, the chief's inertial state [m, m/s].
pub const CHIEF_COLUMNS_ECI: [&str; 7] = [
    "t_s",
    "x_eci_m",
    "y_eci_m",
    "z_eci_m",
    "vx_eci_m_s",
    "vy_eci_m_s",
    "vz_eci_m_s",
];

/// The frame trajectories are written in.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum TrajectoryFrame {
    /// Deputies in the chief's LVLH frame, the chief as hybrid elements (as propagated).
    #[default]
    Lvlh,
    /// Chief and deputies as ECI states.
    Eci,
}

impl TrajectoryFrame {
    /// Every frame, in the order the CLI lists them.
    pub const ALL: [TrajectoryFrame; 2] = [TrajectoryFrame::Lvlh, TrajectoryFrame::Eci];

    /// The frame's name: `lvlh` or `eci`.
    pub fn name(self) -> &'static str {
        match self {
            TrajectoryFrame::Lvlh => "lvlh",
            TrajectoryFrame::Eci => "eci",
        }
    }

    /// The frame called `name`.
    pub fn of_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|f| f.name() == name)
    }
}

/// How a trajectory output writes its samples: as propagated, or in ECI through the frame of
/// the chief's force model.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FrameConversion {
    eci: Option<ChiefDynamics>,
}

/// One sample's conversion: nothing (LVLH), or the chief's ECI state, LVLH axes and frame rate.
pub enum SampleFrame {
    /// As propagated.
    Lvlh,
    /// To ECI.
    Eci {
        /// The chief's ECI state.
        chief: CartesianState,
        /// LVLH-to-ECI rotation.
        c: Matrix3<f64>,
        /// The LVLH frame's angular velocity in LVLH [rad/s].
        omega: Vector3<f64>,
    },
}

impl FrameConversion {
    /// Writing in `frame`, where ECI uses the frame of `chief_dynamics`.
    pub fn new(frame: TrajectoryFrame, chief_dynamics: ChiefDynamics) -> Self {
        FrameConversion {
            eci: (frame == TrajectoryFrame::Eci).then_some(chief_dynamics),
        }
    }

    /// The frame written.
    pub fn frame(&self) -> TrajectoryFrame {
        match self.eci {
            Some(_) => TrajectoryFrame::Eci,
            None => TrajectoryFrame::Lvlh,
        }
    }

    /// The header of states.csv.
    pub fn state_columns(&self) -> &'static [&'static str; 8] {
        match self.eci {
            Some(_) => &STATE_COLUMNS_ECI,
            None => &super::STATE_COLUMNS,
        }
    }

    /// The header of chief.csv.
    pub fn chief_columns(&self) -> &'static [&'static str; 7] {
        match self.eci {
            Some(_) => &CHIEF_COLUMNS_ECI,
            None => &super::CHIEF_COLUMNS,
        }
    }

    /// The conversion of a sample at `t_s` whose chief has hybrid elements `x` (the time
    /// matters to NRLMSISE-00's drag term of the frame's rotation).
    ///
    /// # Errors
    /// The chief has no LVLH frame there (`r <= 0` or `h <= 0`, or below the surface with drag).
    pub fn at(&self, t_s: f64, x: &[f64; 6]) -> Result<SampleFrame, SinkError> {
        let Some(dynamics) = &self.eci else {
            return Ok(SampleFrame::Lvlh);
        };
        let f = dynamics
            .rates_at(t_s, x)
            .map_err(|e| format!("cannot convert the sample to ECI: {e}"))?;
        Ok(SampleFrame::Eci {
            chief: hybrid_to_eci(x),
            c: lvlh_to_eci_rotation(x[3], x[4], x[5]),
            omega: Vector3::new(f.omega_x_rad_s, 0.0, f.omega_z_rad_s),
        })
    }
}

impl SampleFrame {
    /// The chief's row: its hybrid elements `x`, or its ECI state.
    pub fn chief_row(&self, x: &[f64; 6]) -> [f64; 6] {
        match self {
            SampleFrame::Lvlh => *x,
            SampleFrame::Eci { chief, .. } => chief.to_array(),
        }
    }

    /// A deputy's row: its LVLH state `rel` (six values), or its ECI state.
    pub fn deputy_row(&self, rel: &[f64]) -> [f64; 6] {
        let l: [f64; 6] = std::array::from_fn(|k| rel[k]);
        match self {
            SampleFrame::Lvlh => l,
            SampleFrame::Eci { chief, c, omega } => lvlh_to_eci(chief, c, omega, &l).to_array(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::GravityField;
    use crate::frames::eci_to_lvlh;

    #[test]
    fn eci_rows_invert_the_inertial_formulations_conversion() {
        let dynamics = ChiefDynamics {
            field: GravityField::earth(crate::dynamics::Gravity::J2),
            drag: None,
        };
        let r: f64 = 6.878e6;
        let x = [r, 3.0, (3.986_004_418e14 * r).sqrt(), 0.3, 0.8, 1.1];
        let conv = FrameConversion::new(TrajectoryFrame::Eci, dynamics);
        let at = conv.at(0.0, &x).unwrap();
        let rel = [120.0, -340.0, 55.0, 0.02, -0.15, 0.004];
        let eci = CartesianState::from_array(&at.deputy_row(&rel));
        let f = dynamics.frame(&x).unwrap();
        let omega = Vector3::new(f.omega_x_rad_s, 0.0, f.omega_z_rad_s);
        let chief = hybrid_to_eci(&x);
        let back = eci_to_lvlh(
            &chief,
            &lvlh_to_eci_rotation(x[3], x[4], x[5]),
            &omega,
            &eci,
        );
        for (a, b) in rel.iter().zip(&back) {
            assert!((a - b).abs() < 1e-8, "{rel:?} {back:?}");
        }
        assert_eq!(at.chief_row(&x), chief.to_array());
        let lvlh = FrameConversion::new(TrajectoryFrame::Lvlh, dynamics);
        assert_eq!(lvlh.at(0.0, &x).unwrap().deputy_row(&rel), rel);
        assert_eq!(lvlh.at(0.0, &x).unwrap().chief_row(&x), x);
        assert!(conv.at(0.0, &[0.0; 6]).is_err());
    }
}
