//! The absolute time of a run: `[chief] epoch`, the instant of t = 0, in a named time scale,
//! and the Earth's rotation angle it implies.
//!
//! Parsing, time scales and leap seconds are hifitime's. A run's time `t_s` is elapsed SI
//! seconds (the dynamics' uniform time), so the instant of a sample is the epoch in TAI plus
//! `t_s`, written back in the epoch's own scale: a UTC run that spans a leap second keeps its
//! physical spacing and its labels show the leap.
//!
//! The Earth's rotation angle is Greenwich mean sidereal time (IAU 1982, Vallado 4th ed.,
//! Eq. 3-47) at the epoch, with UT1 taken as UTC (|UT1 - UTC| < 0.9 s, so up to 66 microradians
//! of rotation, about 0.4 km of longitude on the ground), advanced at the model's rotation
//! rate `OMEGA_EARTH_RAD_S`. Precession, nutation (the equation of the equinoxes) and polar
//! motion are neglected, as in the frame itself (docs/MODELS.md, "Epochs and time scales").

use crate::constants::OMEGA_EARTH_RAD_S;
use hifitime::{Duration, Epoch, TimeScale};
use std::str::FromStr;

/// The time scales an epoch may be given in, with the names CCSDS uses for them (OEM
/// `TIME_SYSTEM`).
pub const TIME_SCALES: [(TimeScale, &str); 5] = [
    (TimeScale::UTC, "UTC"),
    (TimeScale::TAI, "TAI"),
    (TimeScale::TT, "TT"),
    (TimeScale::TDB, "TDB"),
    (TimeScale::GPST, "GPS"),
];

/// Earliest year of an epoch: UTC has whole leap seconds from 1972.
pub const FIRST_YEAR: i32 = 1972;
/// Latest year of an epoch: the sidereal-time polynomial and the leap-second table are not
/// meant for centuries ahead.
pub const LAST_YEAR: i32 = 2199;

/// The epoch of t = 0 of a run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunEpoch {
    /// The instant of t = 0, in TAI.
    start_tai: Epoch,
    /// The scale the epoch was given in (and that times are written in).
    scale: TimeScale,
}

impl RunEpoch {
    /// The epoch written as `text`: ISO 8601 (`2025-03-01T12:00:00`, optional fraction and
    /// UTC offset) followed by a time scale (`UTC`, `TAI`, `TT`, `TDB` or `GPS`; UTC if none),
    /// or hifitime's `JD`/`MJD` forms (`MJD 60735.5 TAI`).
    ///
    /// # Errors
    /// A message (without the key) saying what is accepted.
    pub fn parse(text: &str) -> Result<Self, String> {
        let shown: String = text.chars().take(60).collect();
        let e = Epoch::from_str(text).map_err(|e| {
            format!(
                "cannot read {shown:?} as an epoch ({e}): give ISO 8601 with a time scale, \
                 e.g. \"2025-03-01T12:00:00 UTC\" (UTC, TAI, TT, TDB or GPS)"
            )
        })?;
        let Some((scale, _)) = TIME_SCALES.iter().find(|(s, _)| *s == e.time_scale) else {
            return Err(format!(
                "{shown:?} is in the {} time scale; allowed: UTC, TAI, TT, TDB, GPS",
                e.time_scale
            ));
        };
        let year = e.to_gregorian(TimeScale::UTC).0;
        if !(FIRST_YEAR..=LAST_YEAR).contains(&year) {
            return Err(format!(
                "{shown:?} is in the year {year}; allowed: {FIRST_YEAR} to {LAST_YEAR}"
            ));
        }
        Ok(RunEpoch {
            start_tai: e.to_time_scale(TimeScale::TAI),
            scale: *scale,
        })
    }

    /// The CCSDS name of the epoch's time scale (`UTC`, `TAI`, `TT`, `TDB`, `GPS`).
    pub fn time_system(&self) -> &'static str {
        TIME_SCALES
            .iter()
            .find(|(s, _)| *s == self.scale)
            .map_or("UTC", |(_, n)| n)
    }

    /// The instant `t_s` seconds after the epoch.
    pub fn at(&self, t_s: f64) -> Epoch {
        self.start_tai + Duration::from_seconds(t_s)
    }

    /// The instant `t_s` seconds after the epoch as ISO 8601 in the epoch's scale, to the
    /// nanosecond, without the scale's name: `2025-03-01T12:00:05.250000000`.
    pub fn iso(&self, t_s: f64) -> String {
        let (y, mo, d, h, mi, s, ns) = match self.scale {
            TimeScale::UTC => utc_label(self.at(t_s)),
            scale => self.at(t_s).to_gregorian(scale),
        };
        format!("{y:04}-{mo:02}-{d:02}T{h:02}:{mi:02}:{s:02}.{ns:09}")
    }

    /// The instant `t_s` seconds after the epoch as ISO 8601 in UTC with a `Z`, to the
    /// nanosecond (CZML's times): `2025-03-01T11:58:50.816000000Z` for 12:00:00 TT.
    pub fn iso_utc(&self, t_s: f64) -> String {
        let (y, mo, d, h, mi, s, ns) = utc_label(self.at(t_s));
        format!("{y:04}-{mo:02}-{d:02}T{h:02}:{mi:02}:{s:02}.{ns:09}Z")
    }

    /// The epoch as written in outputs: ISO 8601 and the scale, `2025-03-01T12:00:00.000000000
    /// UTC`; [`RunEpoch::parse`] reads it back to the same instant.
    pub fn text(&self) -> String {
        format!("{} {}", self.iso(0.0), self.time_system())
    }

    /// Greenwich mean sidereal time at the epoch [rad, 0..2 pi] (IAU 1982, Vallado Eq. 3-47,
    /// UT1 = UTC).
    pub fn gmst_at_epoch_rad(&self) -> f64 {
        gmst82_rad(self.start_tai.to_jde_utc_days())
    }

    /// The Earth's rotation angle (the angle from the frame's x axis to the Greenwich
    /// meridian) `t_s` after the epoch [rad, 0..2 pi]: GMST at the epoch plus the model's
    /// rotation rate times `t_s`.
    pub fn earth_rotation_angle_rad(&self, t_s: f64) -> f64 {
        (self.gmst_at_epoch_rad() + OMEGA_EARTH_RAD_S * t_s).rem_euclid(std::f64::consts::TAU)
    }
}

impl RunEpoch {
    /// The UTC day of the year (1 to 366) and the seconds of that day, `t_s` after the epoch:
    /// the date an atmosphere model such as NRLMSISE-00 takes (a leap second counts as second
    /// 86,400 of its day).
    pub fn utc_day_of_year_and_seconds(&self, t_s: f64) -> (u16, f64) {
        const DAYS_BEFORE_MONTH: [u16; 12] =
            [0, 31, 59, 90, 120, 151, 181, 212, 243, 273, 304, 334];
        let (y, mo, d, h, mi, s, ns) = utc_label(self.at(t_s));
        let leap_year = (y % 4 == 0 && y % 100 != 0) || y % 400 == 0;
        let month = usize::from(mo.clamp(1, 12)) - 1;
        let day = DAYS_BEFORE_MONTH[month] + u16::from(d) + u16::from(leap_year && mo > 2);
        let seconds =
            f64::from(h) * 3600.0 + f64::from(mi) * 60.0 + f64::from(s) + f64::from(ns) * 1e-9;
        (day, seconds)
    }

    /// Days of the epoch's UTC year (365 or 366).
    pub fn utc_days_in_year(&self) -> u16 {
        let (y, ..) = utc_label(self.at(0.0));
        if (y % 4 == 0 && y % 100 != 0) || y % 400 == 0 {
            366
        } else {
            365
        }
    }
}

/// The UTC calendar label of the instant `tai` (year, month, day, hour, minute, second,
/// nanosecond), with second 60 during a leap second.
///
/// hifitime 4.3's `to_gregorian(UTC)` looks the leap-second count up at the TAI label, so in
/// the 37 s before a leap second it writes UTC one second early; here the count is looked up at
/// the UTC label itself: `L1` at the TAI label, `L0` at `tai - L1`; the instant is before the
/// leap if `tai - L0` still counts `L0`, else inside it.
fn utc_label(tai: Epoch) -> (i32, u8, u8, u8, u8, u8, u32) {
    let count = |e: Epoch| e.leap_seconds(true).unwrap_or(0.0);
    let l1 = count(tai);
    let l0 = count(tai - Duration::from_seconds(l1));
    let label = |l: f64| (tai - Duration::from_seconds(l)).to_gregorian(TimeScale::TAI);
    if l0 == l1 || count(tai - Duration::from_seconds(l0)) == l0 {
        label(l0)
    } else {
        let (y, mo, d, h, mi, s, ns) = label(l1);
        (y, mo, d, h, mi, s + 1, ns)
    }
}

/// Greenwich mean sidereal time of the Julian date `jd_ut1` [rad, 0..2 pi] (IAU 1982; Vallado
/// 4th ed., Eq. 3-47).
pub fn gmst82_rad(jd_ut1: f64) -> f64 {
    let t = (jd_ut1 - 2_451_545.0) / 36_525.0;
    let seconds = 67_310.548_41 + (876_600.0 * 3600.0 + 8_640_184.812_866) * t + 0.093_104 * t * t
        - 6.2e-6 * t * t * t;
    (seconds.rem_euclid(86_400.0) / 86_400.0) * std::f64::consts::TAU
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn utc_day_of_year_counts_leap_years_and_follows_the_run() {
        let e = RunEpoch::parse("2025-03-01T12:00:00 UTC").unwrap();
        assert_eq!(e.utc_day_of_year_and_seconds(0.0), (60, 43_200.0));
        assert_eq!(e.utc_day_of_year_and_seconds(43_200.0 + 1.5), (61, 1.5));
        let leap = RunEpoch::parse("2024-12-31T23:59:59 UTC").unwrap();
        assert_eq!(leap.utc_day_of_year_and_seconds(0.0), (366, 86_399.0));
        assert_eq!(leap.utc_day_of_year_and_seconds(1.0), (1, 0.0));
        // An epoch in TT is the same instant 69.184 s earlier in UTC.
        let tt = RunEpoch::parse("2025-03-01T00:01:00 TT").unwrap();
        let (day, s) = tt.utc_day_of_year_and_seconds(0.0);
        assert_eq!(day, 59);
        assert!((s - (86_400.0 - 9.184)).abs() < 1e-6, "{s}");
    }

    #[test]
    fn gmst_matches_vallados_example_3_5() {
        // Vallado 4th ed., Example 3-5: 1992 August 20, 12:14 UT1 -> GMST 152.578787810 deg.
        let jd = Epoch::from_gregorian_utc(1992, 8, 20, 12, 14, 0, 0).to_jde_utc_days();
        let deg = gmst82_rad(jd).to_degrees();
        // JD in f64 is good to about 40 us, 2e-7 deg of rotation.
        assert!((deg - 152.578_787_810).abs() < 1e-6, "{deg}");
    }

    #[test]
    fn epochs_read_back_to_the_same_instant() {
        for text in [
            "2025-03-01T12:00:00 UTC",
            "2025-03-01T12:00:00",
            "2025-03-01T12:00:00.123456789 TAI",
            "2016-12-31T23:59:59.5 UTC",
            "2030-06-30T00:00:00 TT",
            "2024-01-01T00:00:00 TDB",
            "2024-01-01T00:00:00 GPS",
            "MJD 60735.5 TAI",
        ] {
            let e = RunEpoch::parse(text).unwrap();
            assert_eq!(
                RunEpoch::parse(&e.text()).unwrap(),
                e,
                "{text} -> {}",
                e.text()
            );
        }
        let utc = RunEpoch::parse("2025-03-01T12:00:00").unwrap();
        assert_eq!(utc.text(), "2025-03-01T12:00:00.000000000 UTC");
        assert_eq!(utc.iso(5.25), "2025-03-01T12:00:05.250000000");
        // TT = TAI + 32.184 s = UTC + 37 s + 32.184 s in 2025.
        let tt = RunEpoch::parse("2025-03-01T12:00:00 TT").unwrap();
        assert_eq!(tt.iso_utc(0.0), "2025-03-01T11:58:50.816000000Z");
    }

    #[test]
    fn times_across_a_leap_second_keep_their_spacing() {
        // 2016-12-31T23:59:60 UTC was a leap second: an hour after 23:59:29.5 is 00:59:28.5.
        let e = RunEpoch::parse("2016-12-31T23:59:29.5 UTC").unwrap();
        for (t_s, label) in [
            (0.0, "2016-12-31T23:59:29.500000000"),
            (29.0, "2016-12-31T23:59:58.500000000"),
            (30.0, "2016-12-31T23:59:59.500000000"),
            (31.0, "2016-12-31T23:59:60.500000000"),
            (32.0, "2017-01-01T00:00:00.500000000"),
            (3600.0, "2017-01-01T00:59:28.500000000"),
        ] {
            assert_eq!(e.iso(t_s), label, "{t_s}");
        }
        let later = RunEpoch::parse("2017-01-01T00:00:00.5 UTC").unwrap();
        assert_eq!(later.at(0.0), e.at(32.0));
    }

    #[test]
    fn bad_epochs_say_what_is_allowed() {
        for (text, says) in [
            ("yesterday", "ISO 8601"),
            ("2025-03-01T12:00:00 TCB", "allowed: UTC, TAI"),
            ("1900-01-01T00:00:00 UTC", "1972 to 2199"),
            ("2500-01-01T00:00:00 UTC", "1972 to 2199"),
        ] {
            let e = RunEpoch::parse(text).unwrap_err();
            assert!(e.contains(says), "{text}: {e}");
        }
    }

    #[test]
    fn the_earth_turns_at_the_models_rate() {
        let e = RunEpoch::parse("2025-03-01T00:00:00 UTC").unwrap();
        let day = std::f64::consts::TAU / OMEGA_EARTH_RAD_S;
        let a = e.earth_rotation_angle_rad(0.0);
        let b = e.earth_rotation_angle_rad(day);
        let turned = (b - a).rem_euclid(std::f64::consts::TAU);
        assert!(
            turned < 1e-9 || std::f64::consts::TAU - turned < 1e-9,
            "{a} {b}"
        );
        assert!((a - e.gmst_at_epoch_rad()).abs() < 1e-15);
    }
}
