//! NRLMSISE-00 in a propagation: the space weather of the run and the clock that places a time
//! `t_s` after the run's epoch on the rotating Earth and in the calendar, so that the density is
//! a function of the inertial position and `t_s` alone.

use super::nrlmsise00::{evaluate, Conditions, SpaceWeather};
use crate::constants::{OMEGA_EARTH_RAD_S, SECONDS_PER_DAY_S};
use crate::math;

/// Where the Earth and the calendar are at `t_s` after a run's epoch.
///
/// The Earth turns at the model's [`OMEGA_EARTH_RAD_S`] from its rotation angle at the epoch
/// (GMST there; the co-rotating atmosphere of every drag model turns at the same rate), and the
/// UTC day advances by `t_s / 86,400`: a leap second inside the run, and the difference between
/// the model's rate and the sidereal rate (2e-6 rad in 30 days), are neglected.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct EarthClock {
    /// The Earth's rotation angle at the epoch [rad].
    pub earth_rotation_angle0_rad: f64,
    /// The UTC day of the year at the epoch, with its fraction: 1.0 is 1 January 00:00 UTC.
    pub day_of_year0: f64,
    /// Days of the epoch's year (365 or 366); later years are taken to have as many.
    pub days_in_year: f64,
}

/// The instant a [`EarthClock`] gives for one `t_s`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EarthInstant {
    /// The Earth's rotation angle [rad] (not reduced to 2 pi).
    pub earth_rotation_angle_rad: f64,
    /// The UTC day of the year with its fraction (1.0 to `days_in_year + 1`).
    pub day_of_year: f64,
    /// UTC seconds of the day [s].
    pub ut_s: f64,
}

impl EarthClock {
    /// The Earth's rotation angle, the day of the year and the time of day `t_s` after the
    /// epoch.
    ///
    /// The day of the year is passed to NRLMSISE-00 with its fraction, so that the density is
    /// continuous at midnight (NRL's code takes the whole day; its annual and semiannual terms
    /// then move by at most one day's worth, measured in docs/MODELS.md).
    #[inline]
    pub fn at(&self, t_s: f64) -> EarthInstant {
        let days = self.day_of_year0 - 1.0 + t_s / SECONDS_PER_DAY_S;
        let days = math::rem_euclid(days, self.days_in_year);
        let whole = math::floor(days);
        EarthInstant {
            earth_rotation_angle_rad: self.earth_rotation_angle0_rad + OMEGA_EARTH_RAD_S * t_s,
            day_of_year: days + 1.0,
            ut_s: (days - whole) * SECONDS_PER_DAY_S,
        }
    }
}

/// NRLMSISE-00 as a run's atmosphere: constant space weather and the run's clock.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Thermosphere {
    /// F10.7, its 81-day mean and Ap, held over the run.
    pub weather: SpaceWeather,
    /// The run's epoch on the Earth and in the calendar.
    pub clock: EarthClock,
}

/// A density and the geodetic altitude it was evaluated at.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DensityAt {
    /// Total mass density [kg/m^3] (with anomalous oxygen, as NRL's GTD7D).
    pub rho_kg_m3: f64,
    /// Geodetic altitude [m].
    pub alt_m: f64,
}

impl Thermosphere {
    /// The NRLMSISE-00 mass density at the inertial position `r_eci_m` [m], `t_s` after the
    /// epoch ([`Conditions::at_eci`]: WGS-84 geodetic position, mean local solar time), with
    /// the angles made continuous ([`Conditions::with_continuous_angles`]).
    #[inline]
    pub fn density_eci(&self, t_s: f64, r_eci_m: &[f64; 3]) -> DensityAt {
        let now = self.clock.at(t_s);
        let c = Conditions::at_eci(
            r_eci_m,
            now.earth_rotation_angle_rad,
            now.day_of_year,
            now.ut_s,
            &self.weather,
        )
        .with_continuous_angles();
        DensityAt {
            rho_kg_m3: evaluate(&c).mass_density_kg_m3,
            alt_m: c.alt_km * 1e3,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The clock's day and time of day follow the elapsed time, wrap at the year's end, and
    /// the rotation angle grows at the model's rate.
    #[test]
    fn clock_advances_and_wraps() {
        let clock = EarthClock {
            earth_rotation_angle0_rad: 1.0,
            day_of_year0: 365.75,
            days_in_year: 365.0,
        };
        let a = clock.at(0.0);
        assert_eq!(a.day_of_year, 365.75);
        assert!((a.ut_s - 64_800.0).abs() < 1e-9);
        let b = clock.at(0.5 * SECONDS_PER_DAY_S);
        assert!((b.day_of_year - 1.25).abs() < 1e-12, "{}", b.day_of_year);
        assert!((b.ut_s - 21_600.0).abs() < 1e-6);
        assert_eq!(
            b.earth_rotation_angle_rad,
            1.0 + OMEGA_EARTH_RAD_S * 43_200.0
        );
    }
}
