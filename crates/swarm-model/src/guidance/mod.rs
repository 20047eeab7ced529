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
//! [`reburn`] decides, one chief state at a time, when a scheduled re-burn is due and what it
//! is (the multi-burn guidance of Section V.B); `swarm-core` locates the same burns on its
//! chief ephemeris.

pub mod energy;
mod laws;
pub mod reburn;

pub use energy::{chief_energy_m2_s2, deputy_energy_m2_s2};
pub use laws::{
    burn_velocity, gradient_frame, linear_velocity, DeltaV, GradientFrame, GuidanceOptions,
    KeplerianEnergyFrame,
};

use core::fmt;
use core::str::FromStr;

/// A guidance law.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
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

    /// The names accepted, for error messages: each law's name with its `eqN` alias.
    pub const ALLOWED_NAMES: &'static str = "none, hcw_period_matching (eq5), \
        energy_period_matching (eq13), hcw_concentric_pro (eq14), energy_concentric_pro (eq17), \
        hcw_concentric_pro_crosstrack (eq22), j2_gradient_concentric_pro (eq34), \
        j2_energy_matching (eq41)";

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

    /// The law named `s`: its name or `eqN` alias, ignoring ASCII case, surrounding
    /// whitespace, and `-` or ` ` in place of `_`.
    pub fn from_name(s: &str) -> Option<GuidanceLaw> {
        let key = s.trim();
        GuidanceLaw::ALL.iter().copied().find(|l| {
            same_name(key, l.name()) || l.equation_alias().is_some_and(|a| same_name(key, a))
        })
    }
}

/// `given` spells `name` (lowercase, `_`-separated) up to ASCII case and `-`/` ` for `_`.
fn same_name(given: &str, name: &str) -> bool {
    given.len() == name.len()
        && given.bytes().zip(name.bytes()).all(|(g, n)| {
            let g = match g.to_ascii_lowercase() {
                b'-' | b' ' => b'_',
                other => other,
            };
            g == n
        })
}

impl fmt::Display for GuidanceLaw {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A name that is no guidance law.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct UnknownLaw;

impl fmt::Display for UnknownLaw {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "unknown guidance law (allowed: {})",
            GuidanceLaw::ALLOWED_NAMES
        )
    }
}

impl core::error::Error for UnknownLaw {}

impl FromStr for GuidanceLaw {
    type Err = UnknownLaw;
    fn from_str(s: &str) -> Result<Self, UnknownLaw> {
        GuidanceLaw::from_name(s).ok_or(UnknownLaw)
    }
}

#[cfg(feature = "serde")]
impl serde::Serialize for GuidanceLaw {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

#[cfg(feature = "serde")]
impl<'de> serde::Deserialize<'de> for GuidanceLaw {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Name;
        impl serde::de::Visitor<'_> for Name {
            type Value = GuidanceLaw;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a guidance law name")
            }
            fn visit_str<E: serde::de::Error>(self, s: &str) -> Result<GuidanceLaw, E> {
                GuidanceLaw::from_name(s).ok_or_else(|| {
                    E::custom(format_args!(
                        "unknown guidance law '{s}' (allowed: {})",
                        GuidanceLaw::ALLOWED_NAMES
                    ))
                })
            }
        }
        d.deserialize_str(Name)
    }
}

#[cfg(test)]
mod tests;
