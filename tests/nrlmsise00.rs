//! NRLMSISE-00 (`swarm_model::atmosphere::nrlmsise00`) against NRL's Fortran as the PyPI
//! package pymsis runs it (version 0): `tests/reference/nrlmsise00_pymsis.csv`, written by
//! `tests/reference/nrlmsise00_pymsis.py`, altitudes 100-1000 km, latitudes -80 to 85 deg, the
//! local solar time around the day, four seasons, quiet to stormy activity.
//!
//! Tolerances: pymsis computes in single precision (7 digits), and the model's own inputs are
//! rounded there (the constants of its Fortran REAL code); a faithful implementation in double
//! precision therefore agrees to a few parts in 1e6, not to the last bit (measured: 3e-6 in
//! mass density, 5e-7 in temperature, 2e-5 in any species). The acceptance is 1 % in
//! total mass density; the test holds the mass density and temperature to 2e-5 and every
//! species to 1e-4 where it is above 1e-20 of the total (smaller ones are below single
//! precision's reach in the sum): 500 times tighter, so that a wrong term (0.6 % in He at
//! 200 km from one comparison written `<` instead of `<=`) fails it.

use swarm_model::atmosphere::nrlmsise00::{evaluate, Composition, Conditions};

struct Row {
    conditions: Conditions,
    reference: [f64; 10],
}

fn fixture() -> Vec<Row> {
    let text = include_str!("reference/nrlmsise00_pymsis.csv");
    let mut rows = Vec::new();
    for line in text.lines().filter(|l| !l.starts_with('#')).skip(1) {
        let v: Vec<f64> = line
            .split(',')
            .map(|x| x.parse().expect("a number"))
            .collect();
        assert_eq!(v.len(), 18, "{line}");
        let (ut_s, lon_deg) = (v[1], v[4]);
        rows.push(Row {
            conditions: Conditions {
                day_of_year: v[0],
                ut_s,
                alt_km: v[2],
                lat_deg: v[3],
                lon_deg,
                // pymsis's local solar time: universal time plus longitude, unwrapped.
                lst_h: ut_s / 3600.0 + lon_deg / 15.0,
                f107_sfu: v[5],
                f107a_sfu: v[6],
                ap: v[7],
            },
            reference: v[8..18].try_into().expect("ten outputs"),
        });
    }
    rows
}

fn outputs(c: &Composition) -> [f64; 10] {
    [
        c.mass_density_kg_m3,
        c.temperature_k,
        c.he_m3,
        c.o_m3,
        c.n2_m3,
        c.o2_m3,
        c.ar_m3,
        c.h_m3,
        c.n_m3,
        c.anomalous_o_m3,
    ]
}

const NAMES: [&str; 10] = [
    "mass density",
    "temperature",
    "He",
    "O",
    "N2",
    "O2",
    "Ar",
    "H",
    "N",
    "anomalous O",
];

#[test]
fn matches_pymsis_on_the_fixture_grid() {
    let rows = fixture();
    assert!(rows.len() > 1000);
    let mut worst = [(0.0f64, 0usize); 10];
    for (k, row) in rows.iter().enumerate() {
        let ours = outputs(&evaluate(&row.conditions));
        // Number density of the whole gas, for the species' floor.
        let total: f64 = row.reference[2..].iter().sum();
        for q in 0..10 {
            let (a, b) = (ours[q], row.reference[q]);
            if q >= 2 && b < 1e-20 * total {
                continue;
            }
            let rel = ((a - b) / b).abs();
            assert!(
                rel.is_finite(),
                "{} at {:?}: ours {a:e}, pymsis {b:e}",
                NAMES[q],
                row.conditions
            );
            if rel > worst[q].0 {
                worst[q] = (rel, k);
            }
        }
    }
    for q in 0..10 {
        let (rel, k) = worst[q];
        println!(
            "{:>12}: worst relative difference {rel:.2e} at {:?}",
            NAMES[q], rows[k].conditions
        );
        let tolerance = if q < 2 { 2e-5 } else { 1e-4 };
        assert!(
            rel < tolerance,
            "{}: {rel:e} at {:?}: ours {:e}, pymsis {:e}",
            NAMES[q],
            rows[k].conditions,
            outputs(&evaluate(&rows[k].conditions))[q],
            rows[k].reference[q]
        );
    }
}

/// `Conditions::at_eci` finds the geodetic point, the longitude in the turned Earth and the
/// mean local solar time the fixture's conditions were given as.
#[test]
fn conditions_from_an_inertial_position_are_the_geodetic_point_and_its_local_time() {
    use swarm_model::atmosphere::nrlmsise00::SpaceWeather;
    use swarm_model::geodetic::{geodetic_to_ecef, Geodetic};
    let (lat_deg, lon_deg, alt_km): (f64, f64, f64) = (38.0, -77.0, 420.0);
    let ecef = geodetic_to_ecef(&Geodetic {
        lat_rad: lat_deg.to_radians(),
        lon_rad: lon_deg.to_radians(),
        alt_m: alt_km * 1e3,
    });
    // The Earth turned by 1 rad: the inertial position is the Earth-fixed one turned back.
    let angle: f64 = 1.0;
    let (s, c) = angle.sin_cos();
    let eci = [
        c * ecef[0] - s * ecef[1],
        s * ecef[0] + c * ecef[1],
        ecef[2],
    ];
    let ut_s = 3.0 * 3600.0;
    let got = Conditions::at_eci(&eci, angle, 172.0, ut_s, &SpaceWeather::MODERATE);
    assert!((got.lat_deg - lat_deg).abs() < 1e-10, "{got:?}");
    assert!((got.lon_deg - (lon_deg + 360.0)).abs() < 1e-10, "{got:?}");
    assert!((got.alt_km - alt_km).abs() < 1e-9, "{got:?}");
    // 03:00 UT at 283 deg E: pymsis's local time, UT + longitude / 15 unreduced (21:52 local
    // mean solar time the day before).
    assert!((got.lst_h - (3.0 + 283.0 / 15.0)).abs() < 1e-12, "{got:?}");
    assert_eq!((got.f107_sfu, got.f107a_sfu, got.ap), (150.0, 150.0, 15.0));
    // The density there is NRLMSISE-00's at those conditions.
    let direct = evaluate(&Conditions {
        lat_deg,
        lon_deg: 283.0,
        alt_km,
        lst_h: 3.0 + 283.0 / 15.0,
        ..got
    });
    let rel = (evaluate(&got).mass_density_kg_m3 / direct.mass_density_kg_m3 - 1.0).abs();
    assert!(rel < 1e-12, "{rel:e}");
}
