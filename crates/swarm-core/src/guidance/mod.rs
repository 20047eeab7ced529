//! Guidance laws: the deputy's LVLH velocity right after an impulsive burn, as a pure function of
//! the chief's state and the deputy's position (Morgan et al., Sections III-IV).
//!
//! | name | equation | idea |
//! |---|---|---|
//! | `none` | - | no burn |
//! | `hcw_period_matching` | Eq. 5 | HCW secular terms zero |
//! | `energy_period_matching` | Eq. 13 | Eq. 5's direction, Keplerian energy of the chief |
//! | `hcw_concentric_pro` | Eq. 14 | HCW PRO centred on the chief |
//! | `energy_concentric_pro` | Eq. 17 | Eq. 14's direction, Keplerian energy |
//! | `hcw_concentric_pro_crosstrack` | Eq. 22 | Eq. 14 plus the cross-track phase of Eq. 20 |
//! | `j2_gradient_concentric_pro` | Eq. 34 | Eq. 22 in the frame of the J2 gravity gradient (Eqs. 25-33) |
//! | `j2_energy_matching` | Eq. 41 | Eq. 34's direction, J2 energy of the chief (Eqs. 35-40) |
//!
//! Conventions (docs/MODELS.md, "Guidance"):
//! - The HCW conditions use the mean motion `n = sqrt(mu / r^3)` at the chief's current radius,
//!   as the paper states under Eq. 5; Eq. 34 uses `omega_z_rad_s'' = sqrt(|grad U_J2| / r)` (Eq. 28).
//! - The energy laws turn the linear relative velocity into an inertial one with the LVLH
//!   frame's rotation `(omega_x_rad_s, 0, h/r^2)` (Eq. 7 / Eq. 40), scale it to the energy of the
//!   chief (Eq. 9 or Eq. 38), and turn it back (Eqs. 12, 15, 39). Eq. 41 uses the frame's
//!   actual `omega_x_rad_s`, as printed, so the deputy's J2 energy equals the chief's exactly.
//!   Eqs. 13 and 17 use `omega_x_rad_s = 0` as printed ([`KeplerianEnergyFrame::Paper`], the default)
//!   or the actual `omega_x_rad_s` ([`KeplerianEnergyFrame::Actual`]); see that type.
//! - `theta_0` is the chief's argument of latitude at the burn.
//!
//! [`schedule`] re-applies a law at scheduled burns (the multi-burn guidance of Section V.B).

pub mod energy;
mod laws;
pub mod schedule;

pub use energy::{chief_energy_m2_s2, deputy_energy_m2_s2};
pub use laws::{
    burn_velocity, gradient_frame, linear_velocity, DeltaV, GradientFrame, GuidanceOptions,
    KeplerianEnergyFrame,
};
pub use schedule::{Burn, BurnClock, BurnSchedule, ManeuverPlan, BURN_TIME_TOL_S};

use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;

/// A guidance law.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(try_from = "String", into = "String")]
pub enum GuidanceLaw {
    /// No burn: the deputy keeps its deployment velocity.
    None,
    /// Eq. 5.
    HcwPeriodMatching,
    /// Eq. 13.
    EnergyPeriodMatching,
    /// Eq. 14.
    HcwConcentricPro,
    /// Eq. 17.
    EnergyConcentricPro,
    /// Eq. 22.
    HcwConcentricProCrosstrack,
    /// Eq. 34.
    J2GradientConcentricPro,
    /// Eq. 41.
    J2EnergyMatching,
}

impl GuidanceLaw {
    /// Every law, in the paper's order.
    pub const ALL: [GuidanceLaw; 8] = [
        GuidanceLaw::None,
        GuidanceLaw::HcwPeriodMatching,
        GuidanceLaw::EnergyPeriodMatching,
        GuidanceLaw::HcwConcentricPro,
        GuidanceLaw::EnergyConcentricPro,
        GuidanceLaw::HcwConcentricProCrosstrack,
        GuidanceLaw::J2GradientConcentricPro,
        GuidanceLaw::J2EnergyMatching,
    ];

    /// The name used in scenario files.
    pub fn name(self) -> &'static str {
        match self {
            GuidanceLaw::None => "none",
            GuidanceLaw::HcwPeriodMatching => "hcw_period_matching",
            GuidanceLaw::EnergyPeriodMatching => "energy_period_matching",
            GuidanceLaw::HcwConcentricPro => "hcw_concentric_pro",
            GuidanceLaw::EnergyConcentricPro => "energy_concentric_pro",
            GuidanceLaw::HcwConcentricProCrosstrack => "hcw_concentric_pro_crosstrack",
            GuidanceLaw::J2GradientConcentricPro => "j2_gradient_concentric_pro",
            GuidanceLaw::J2EnergyMatching => "j2_energy_matching",
        }
    }

    /// The alias `eqN` of the law's equation in Morgan et al. (`None` has none).
    pub fn equation_alias(self) -> Option<&'static str> {
        match self {
            GuidanceLaw::None => None,
            GuidanceLaw::HcwPeriodMatching => Some("eq5"),
            GuidanceLaw::EnergyPeriodMatching => Some("eq13"),
            GuidanceLaw::HcwConcentricPro => Some("eq14"),
            GuidanceLaw::EnergyConcentricPro => Some("eq17"),
            GuidanceLaw::HcwConcentricProCrosstrack => Some("eq22"),
            GuidanceLaw::J2GradientConcentricPro => Some("eq34"),
            GuidanceLaw::J2EnergyMatching => Some("eq41"),
        }
    }

    /// Whether the law's cross-track velocity carries Eq. 22's `-n z tan(theta)` term (Eqs. 22,
    /// 34 and 41): it diverges where the chief crosses theta = +-90 deg, so burns there need
    /// `GuidanceOptions::tan_theta0_limit`.
    pub fn uses_tan_theta(self) -> bool {
        matches!(
            self,
            GuidanceLaw::HcwConcentricProCrosstrack
                | GuidanceLaw::J2GradientConcentricPro
                | GuidanceLaw::J2EnergyMatching
        )
    }

    /// The names accepted, for error messages.
    pub fn allowed_names() -> String {
        GuidanceLaw::ALL
            .iter()
            .map(|l| match l.equation_alias() {
                Some(a) => format!("{} ({a})", l.name()),
                None => l.name().to_string(),
            })
            .collect::<Vec<_>>()
            .join(", ")
    }
}

impl fmt::Display for GuidanceLaw {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for GuidanceLaw {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        let key = s.trim().to_ascii_lowercase().replace(['-', ' '], "_");
        GuidanceLaw::ALL
            .iter()
            .copied()
            .find(|l| l.name() == key || l.equation_alias() == Some(key.as_str()))
            .ok_or_else(|| {
                format!(
                    "unknown guidance law '{s}' (allowed: {})",
                    GuidanceLaw::allowed_names()
                )
            })
    }
}

impl TryFrom<String> for GuidanceLaw {
    type Error = String;
    fn try_from(s: String) -> Result<Self, String> {
        s.parse()
    }
}

impl From<GuidanceLaw> for String {
    fn from(l: GuidanceLaw) -> String {
        l.name().to_string()
    }
}

#[cfg(test)]
mod tests;
