//! The NRLMSISE-00 empirical atmosphere (J. M. Picone, A. E. Hedin, D. P. Drob and A. C.
//! Aikin, "NRLMSISE-00 empirical model of the atmosphere: Statistical comparisons and
//! scientific issues", J. Geophys. Res. 107(A12), 1468, 2002), thermospheric branch: number
//! densities of the eight species, the total mass density including anomalous oxygen (the one
//! the Fortran GTD7D gives for drag) and the temperature, from 72.5 km up
//! ([`MIN_ALTITUDE_KM`]).
//!
//! This is an independent Rust implementation of the published model with its published
//! coefficients ([`coefficients`], generated from NRL's block data): every switch on, the
//! geomagnetic term driven by the daily Ap (switch 9 = 1; the 3-hour Ap history is not
//! offered). It allocates nothing and has no panicking path, so it builds without `std`.
//! Validated against the PyPI package `pymsis` (version 0, NRL's Fortran) over altitudes
//! 200-1000 km, latitudes, local times and low to high activity (`tests/nrlmsise00.rs` in the
//! workspace; fixture and its script in `tests/reference/`).
//!
//! One evaluation computes nine thermospheric expansions of about ten cosines each (five
//! lower-thermosphere ones more below 300 km) and a few dozen exponentials and powers: 6.2 us
//! at 500 km and 8.6 us at 200 km on the project's machine (docs/BENCHMARKS.md section 15),
//! too much for every deputy at every right-hand side of a large swarm: the dynamics evaluate
//! it around the chief instead ([`crate::dynamics::local_density`]; docs/MODELS.md,
//! "NRLMSISE-00 in the dynamics").

#[rustfmt::skip]
mod coefficients;
mod expansion;
mod profile;

use crate::math;
use coefficients::{PD, PDL, PDM, PMA_TGN1, PS, PT, PTL, PTM};
use expansion::{lower, upper, Basis};
use profile::{chemistry, chemistry2, surface_gravity, turbopause, Profile};

/// The lowest altitude of the thermospheric branch [km]; below it NRLMSISE-00 switches to its
/// mesospheric and stratospheric profile, which is not implemented.
pub const MIN_ALTITUDE_KM: f64 = 72.5;

/// Atomic mass unit as the model rounds it [kg].
const AMU_KG: f64 = 1.66e-27;

/// Where, when and under which solar and geomagnetic activity the atmosphere is evaluated.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Conditions {
    /// Day of the year, 1 to 366 (the published model takes whole days).
    pub day_of_year: f64,
    /// Universal time of day [s].
    pub ut_s: f64,
    /// Geodetic altitude [km], at least [`MIN_ALTITUDE_KM`].
    pub alt_km: f64,
    /// Geodetic latitude [deg].
    pub lat_deg: f64,
    /// East longitude [deg].
    pub lon_deg: f64,
    /// Local solar time [h] (see [`Conditions::at_eci`]).
    pub lst_h: f64,
    /// F10.7 solar radio flux of the previous day [sfu, 1e-22 W/m^2/Hz].
    pub f107_sfu: f64,
    /// 81-day centred mean of F10.7 [sfu].
    pub f107a_sfu: f64,
    /// Daily geomagnetic Ap index.
    pub ap: f64,
}

/// Solar and geomagnetic activity: NRLMSISE-00's drivers, held constant over a run.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SpaceWeather {
    /// F10.7 solar radio flux of the previous day [sfu].
    pub f107_sfu: f64,
    /// 81-day centred mean of F10.7 [sfu].
    pub f107a_sfu: f64,
    /// Daily geomagnetic Ap index.
    pub ap: f64,
}

impl SpaceWeather {
    /// Quiet Sun at solar minimum (F10.7 = F10.7a = 70, Ap = 4).
    pub const LOW: SpaceWeather = SpaceWeather {
        f107_sfu: 70.0,
        f107a_sfu: 70.0,
        ap: 4.0,
    };
    /// Moderate activity (150, 150, Ap 15), NRLMSISE-00's reference conditions.
    pub const MODERATE: SpaceWeather = SpaceWeather {
        f107_sfu: 150.0,
        f107a_sfu: 150.0,
        ap: 15.0,
    };
    /// Solar maximum (F10.7 = 230, F10.7a = 200, Ap = 30).
    pub const HIGH: SpaceWeather = SpaceWeather {
        f107_sfu: 230.0,
        f107a_sfu: 200.0,
        ap: 30.0,
    };
}

impl Conditions {
    /// The conditions at the inertial position `r_eci_m` when the Earth has turned by
    /// `earth_rotation_angle_rad` ([`crate::geodetic`]), on `day_of_year` at `ut_s` of UTC,
    /// under `weather`: geodetic latitude, longitude (0 to 360 deg east) and altitude on
    /// WGS-84, and the local solar time `UT + longitude / 15 deg` (the mean solar time
    /// NRLMSISE-00's documentation asks for, which its coefficients were fitted with; the
    /// equation of time, up to 16 minutes, is not added). The local time is not reduced to 24 h,
    /// as pymsis passes it: the model's hour angle (0.2618 rad/h) is not exactly 2 pi / 24 h, so
    /// reducing it would move the density by up to 1e-5.
    pub fn at_eci(
        r_eci_m: &[f64; 3],
        earth_rotation_angle_rad: f64,
        day_of_year: f64,
        ut_s: f64,
        weather: &SpaceWeather,
    ) -> Self {
        let g = crate::geodetic::ecef_to_geodetic(&crate::geodetic::eci_to_ecef_position(
            r_eci_m,
            earth_rotation_angle_rad,
        ));
        let lon_deg = math::rem_euclid(g.lon_rad.to_degrees(), 360.0);
        Conditions {
            day_of_year,
            ut_s,
            alt_km: g.alt_m * 1e-3,
            lat_deg: g.lat_rad.to_degrees(),
            lon_deg,
            lst_h: ut_s / 3600.0 + lon_deg / 15.0,
            f107_sfu: weather.f107_sfu,
            f107a_sfu: weather.f107a_sfu,
            ap: weather.ap,
        }
    }
}

impl Conditions {
    /// The same conditions with the longitude, the local time and the universal time reduced
    /// to one turn and rescaled so that the model's rounded radians per unit (1.74533E-2 per
    /// degree, 0.2618 per hour, 7.2722E-5 per second) take one turn to exactly 2 pi: the
    /// density is then continuous where the longitude, the local time or the time of day
    /// wraps, as a propagation needs. With NRL's constants each wrap is a step of up to
    /// 1.5e-5 rad in the diurnal phase (a few parts in 1e6 of the density, which an
    /// integrator's error estimate sees); the rescaling moves the density from NRL's by as
    /// much (tested).
    pub fn with_continuous_angles(self) -> Self {
        use core::f64::consts::TAU;
        let lst_h = math::rem_euclid(self.lst_h, 24.0);
        let ut_s = math::rem_euclid(self.ut_s, 86_400.0);
        let lon_deg = math::rem_euclid(self.lon_deg, 360.0);
        Conditions {
            lon_deg: lon_deg * (TAU / 360.0) / expansion::DEG_TO_RAD,
            lst_h: lst_h * (TAU / 24.0) / expansion::HOUR_TO_RAD,
            ut_s: ut_s * (TAU / 86_400.0) / expansion::SECOND_TO_RAD,
            ..self
        }
    }
}

/// The atmosphere's composition and temperature at one point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Composition {
    /// Number densities [1/m^3]: He, O, N2, O2, Ar, H, N and anomalous (hot) O.
    pub he_m3: f64,
    /// Atomic oxygen [1/m^3].
    pub o_m3: f64,
    /// Molecular nitrogen [1/m^3].
    pub n2_m3: f64,
    /// Molecular oxygen [1/m^3].
    pub o2_m3: f64,
    /// Argon [1/m^3].
    pub ar_m3: f64,
    /// Atomic hydrogen [1/m^3].
    pub h_m3: f64,
    /// Atomic nitrogen [1/m^3].
    pub n_m3: f64,
    /// Anomalous oxygen [1/m^3].
    pub anomalous_o_m3: f64,
    /// Total mass density including anomalous oxygen [kg/m^3] (GTD7D's, the one for drag).
    pub mass_density_kg_m3: f64,
    /// Temperature at the altitude [K].
    pub temperature_k: f64,
    /// Exospheric temperature [K].
    pub exospheric_temperature_k: f64,
}

/// Thermal-diffusion coefficients: He, O, N2, O2, Ar, H, N, anomalous O.
const ALPHA: [f64; 8] = [-0.38, 0.0, 0.0, 0.0, 0.17, -0.38, 0.0, 0.0];

/// Altitudes [km] below which each species is blended toward full mixing: He, O, N2, O2, Ar,
/// H, N.
const MIXING_TOP_KM: [f64; 7] = [200.0, 300.0, 160.0, 250.0, 240.0, 320.0, 450.0];

/// The species' lower-boundary density [1/cm^3] in diffusive equilibrium: the species
/// constant `PDM[row][0]` times its expansion's `exp(G(L))` and the expansion's first
/// coefficient.
fn boundary_density(pdm_row: usize, pd_row: usize, b: &Basis) -> f64 {
    PDM[pdm_row][0] * math::exp(upper(&PD[pd_row], b)) * PD[pd_row][0]
}

/// NRLMSISE-00 at `c` (GTS7 with GTD7D's mass density; see the module's documentation).
pub fn evaluate(c: &Conditions) -> Composition {
    let b = Basis::new(c);
    let z = c.alt_km;
    let (g_surface_cm_s2, radius_km) = surface_gravity(c.lat_deg);
    let z_top = PDL[1][15];

    // The temperature profile: exospheric and lower-boundary temperatures, the gradient at
    // the lower boundary, and the lower thermosphere's nodes (their variations matter to the
    // density only below 300 km).
    let t_inf_k = PTM[0] * PT[0] * if z > z_top { 1.0 + upper(&PT, &b) } else { 1.0 };
    let gradient = PTM[3]
        * PS[0]
        * if z > MIN_ALTITUDE_KM {
            1.0 + upper(&PS, &b)
        } else {
            1.0
        };
    let t_lb_k = PTM[1] * (1.0 + upper(&PD[3], &b)) * PD[3][0];
    let node_variation = |p: &[f64; 100]| if z < 300.0 { lower(p, &b) } else { 0.0 };
    let node_t_k = [
        0.0,
        PTM[6] * PTL[0][0] / (1.0 - node_variation(&PTL[0])),
        PTM[2] * PTL[1][0] / (1.0 - node_variation(&PTL[1])),
        PTM[7] * PTL[2][0] / (1.0 - node_variation(&PTL[2])),
        PTM[4] * PTL[3][0] / (1.0 - node_variation(&PTL[3])),
    ];
    let bottom_mean = PTM[4] * PTL[3][0];
    let bottom_gradient_k_km =
        PTM[8] * PMA_TGN1[0] * (1.0 + node_variation(&PMA_TGN1)) * node_t_k[4] * node_t_k[4]
            / (bottom_mean * bottom_mean);
    let profile = Profile {
        g_surface_cm_s2,
        radius_km,
        t_inf_k,
        t_lb_k,
        shape_per_km: gradient / (t_inf_k - t_lb_k),
        z_lb_km: PTM[5],
        nodes_km: [z_top, 110.0, 100.0, 90.0, MIN_ALTITUDE_KM],
        node_t_k,
        bottom_gradient_k_km,
    };

    // Turbopause: its height varies with latitude and season; the mixed air's mean mass.
    let z_turbopause = PDL[1][24]
        * (1.0
            + PDL[0][24]
                * math::sin(expansion::DEG_TO_RAD * c.lat_deg)
                * math::cos(expansion::DAY_TO_RAD * (c.day_of_year - PT[13])));
    let mean_mass = PDM[2][4];
    let zhm = PDM[2][3] * PDL[1][5];
    // A species' fully mixed density at z and at its turbopause height zh, from its
    // lower-boundary density.
    let mixed = |density_lb: f64, zh: f64, mass: f64, alpha: f64| {
        let at_zh = profile.diffusive(zh, density_lb, mass - mean_mass, alpha - 1.0);
        (profile.diffusive(z, at_zh, mean_mass, 0.0), at_zh)
    };

    // N2, whose mixed density at its turbopause sets the others' ground mixing ratios.
    let db28 = boundary_density(2, 2, &b);
    let mut n2 = profile.diffusive(z, db28, 28.0, ALPHA[2]);
    let (dm28, b28) = mixed(db28, PDM[2][2] * z_turbopause, 28.0, ALPHA[2]);
    if z <= MIXING_TOP_KM[2] {
        n2 = turbopause(n2, dm28, zhm, mean_mass, 28.0);
    }

    // He (blended at and below 200 km, as NRL's Fortran: pymsis differs by 0.6 % at 200 km
    // from a strict comparison there).
    let db04 = boundary_density(0, 0, &b);
    let mut he = profile.diffusive(z, db04, 4.0, ALPHA[0]);
    if z <= MIXING_TOP_KM[0] {
        let (dm, at_zh) = mixed(db04, PDM[0][2], 4.0, ALPHA[0]);
        he = turbopause(he, dm, zhm, mean_mass, 4.0);
        let r = math::ln(b28 * PDM[0][1] / at_zh);
        he *= chemistry(z, r, PDM[0][5] * PDL[1][1], PDM[0][4] * PDL[1][0]);
    }

    // O.
    let db16 = boundary_density(1, 1, &b);
    let mut o = profile.diffusive(z, db16, 16.0, ALPHA[1]);
    if z <= MIXING_TOP_KM[1] {
        let (dm, _) = mixed(db16, PDM[1][2], 16.0, ALPHA[1]);
        o = turbopause(o, dm, zhm, mean_mass, 16.0);
        let r = PDM[1][1] * PDL[1][16] * (1.0 + PDL[0][23] * (c.f107a_sfu - 150.0));
        o *= chemistry2(
            z,
            r,
            PDM[1][5] * PDL[1][3],
            PDM[1][4] * PDL[1][2],
            PDM[1][5] * PDL[1][4],
        );
        o *= chemistry(
            z,
            PDM[1][3] * PDL[1][14],
            PDM[1][7] * PDL[1][13],
            PDM[1][6] * PDL[1][12],
        );
    }

    // O2, with a departure from diffusive equilibrium above the lower boundary too.
    let db32 = boundary_density(3, 4, &b);
    let mut o2 = profile.diffusive(z, db32, 32.0, ALPHA[3]);
    if z <= MIXING_TOP_KM[3] {
        let (dm, at_zh) = mixed(db32, PDM[3][2], 32.0, ALPHA[3]);
        o2 = turbopause(o2, dm, zhm, mean_mass, 32.0);
        let r = math::ln(b28 * PDM[3][1] / at_zh);
        o2 *= chemistry(z, r, PDM[3][5] * PDL[1][7], PDM[3][4] * PDL[1][6]);
    }
    let r32 = PDM[3][3] * PDL[1][23] * (1.0 + PDL[0][23] * (c.f107a_sfu - 150.0));
    o2 *= chemistry2(
        z,
        r32,
        PDM[3][7] * PDL[1][22],
        PDM[3][6] * PDL[1][21],
        PDM[3][7] * PDL[0][22],
    );

    // Ar.
    let db40 = boundary_density(4, 5, &b);
    let mut ar = profile.diffusive(z, db40, 40.0, ALPHA[4]);
    if z <= MIXING_TOP_KM[4] {
        let (dm, at_zh) = mixed(db40, PDM[4][2], 40.0, ALPHA[4]);
        ar = turbopause(ar, dm, zhm, mean_mass, 40.0);
        let r = math::ln(b28 * PDM[4][1] / at_zh);
        ar *= chemistry(z, r, PDM[4][5] * PDL[1][9], PDM[4][4] * PDL[1][8]);
    }

    // H.
    let db01 = boundary_density(5, 6, &b);
    let mut h = profile.diffusive(z, db01, 1.0, ALPHA[5]);
    if z <= MIXING_TOP_KM[5] {
        let (dm, at_zh) = mixed(db01, PDM[5][2], 1.0, ALPHA[5]);
        h = turbopause(h, dm, zhm, mean_mass, 1.0);
        let r = math::ln(b28 * PDM[5][1] * PDL[1][17].abs() / at_zh);
        h *= chemistry(z, r, PDM[5][5] * PDL[1][11], PDM[5][4] * PDL[1][10]);
        h *= chemistry(
            z,
            PDM[5][3] * PDL[1][20],
            PDM[5][7] * PDL[1][19],
            PDM[5][6] * PDL[1][18],
        );
    }

    // N.
    let db14 = boundary_density(6, 7, &b);
    let mut n = profile.diffusive(z, db14, 14.0, ALPHA[6]);
    if z <= MIXING_TOP_KM[6] {
        let (dm, at_zh) = mixed(db14, PDM[6][2], 14.0, ALPHA[6]);
        n = turbopause(n, dm, zhm, mean_mass, 14.0);
        let r = math::ln(b28 * PDM[6][1] * PDL[0][2].abs() / at_zh);
        n *= chemistry(z, r, PDM[6][5] * PDL[0][1], PDM[6][4] * PDL[0][0]);
        n *= chemistry(
            z,
            PDM[6][3] * PDL[0][5],
            PDM[6][7] * PDL[0][4],
            PDM[6][6] * PDL[0][3],
        );
    }

    // Anomalous oxygen: isothermal at its own temperature, with a scale height that shrinks
    // below its reference altitude.
    let db16h = boundary_density(7, 8, &b);
    let t_hot = PDM[7][9] * PDL[0][6];
    let hot_base = profile.diffusive_isothermal(z, db16h, t_hot, 16.0, ALPHA[7]);
    let (z_shape, z_ref) = (PDM[7][5], PDM[7][4]);
    let h_ref = profile.scale_height_km(z_ref, 16.0, t_hot);
    let hot = hot_base * math::exp(-z_shape / h_ref * (math::exp(-(z - z_ref) / z_shape) - 1.0));

    // 1/cm^3 to 1/m^3.
    let per_m3 = 1.0e6;
    let (he, o, n2, o2, ar, h, n, hot) = (
        he * per_m3,
        o * per_m3,
        n2 * per_m3,
        o2 * per_m3,
        ar * per_m3,
        h * per_m3,
        n * per_m3,
        hot * per_m3,
    );
    Composition {
        he_m3: he,
        o_m3: o,
        n2_m3: n2,
        o2_m3: o2,
        ar_m3: ar,
        h_m3: h,
        n_m3: n,
        anomalous_o_m3: hot,
        mass_density_kg_m3: AMU_KG
            * (4.0 * he + 16.0 * o + 28.0 * n2 + 32.0 * o2 + 40.0 * ar + h + 14.0 * n + 16.0 * hot),
        temperature_k: profile.temperature_k(z),
        exospheric_temperature_k: t_inf_k,
    }
}
